#pragma once
/// @file planner_inputs.h
/// What a planner reads in one call (PlannerContext), owned by the test: set
/// the belief, peer plans and neighbours, then ask for a context. Header-only,
/// for tests that link dexplore::planners (dexplore_planner_fixtures).

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "dexplore/common/peer_plan.h"
#include "dexplore/common/rng.h"
#include "dexplore/common/robot_params.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/planners/planner.h"

namespace dexplore {
namespace fixtures {

struct PlannerInputs {
  explicit PlannerInputs(uint64_t seed, OccupancyGrid initial_belief = OccupancyGrid())
      : belief(std::move(initial_belief)), rng(seed) {}

  int robot_id = 0;
  int num_robots = 1;
  OccupancyGrid belief;
  std::vector<uint8_t> inflated;  ///< as Inflate() or the test last set it
  RobotParams robot;
  std::vector<Eigen::Vector2d> neighbors;
  std::vector<PeerPlan> plans;
  Rng rng;

  /// The belief's obstacles grown by the robot's inflation radius, as the agent computes them.
  void Inflate() { inflated = InflateObstacles(belief, robot.inflation_radius_m()); }

  /// A decision's context at `position` (m) and `time_s` (s): the belief inflated now, as
  /// the agent does before every decision.
  PlannerContext Context(const Eigen::Vector2d& position, double time_s = 0.0) {
    Inflate();
    return ContextKeepingInflated(position, time_s);
  }

  /// The same with `inflated` left as it is (e.g. stale after the test changed the belief).
  PlannerContext ContextKeepingInflated(const Eigen::Vector2d& position, double time_s = 0.0) {
    PlannerContext ctx;
    ctx.robot_id = robot_id;
    ctx.num_robots = num_robots;
    ctx.time_s = time_s;
    ctx.position = position;
    ctx.belief = &belief;
    ctx.inflated = &inflated;
    ctx.robot = &robot;
    ctx.neighbor_positions = &neighbors;
    ctx.peer_plans = &plans;
    ctx.rng = &rng;
    return ctx;
  }
};

}  // namespace fixtures
}  // namespace dexplore
