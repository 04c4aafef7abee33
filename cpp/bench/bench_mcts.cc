#include <chrono>
#include <cmath>
#include <vector>

#include "dexplore/bench/benchmarks.h"
#include "dexplore/common/rng.h"
#include "dexplore/planners/mcts_planner.h"
#include "dexplore/sensing/lidar.h"
#include "dexplore/world/world_generators.h"

namespace dexplore {

namespace {
constexpr int kPeers = 4;
constexpr int kPlansPerPeer = 10;  // a full DMCE buffer, sampled every iteration
constexpr int kWaypoints = 6;
constexpr int kItersPerThink = 10;       // the default budget: 100 iterations/s in 0.1 s steps
constexpr int kThinksPerDecision = 70;   // about one 6 m action at 1 m/s (7 s) between decisions
}  // namespace

std::map<std::string, double> BenchMcts(double seconds) {
  Rng rng(1);
  const GeneratedWorld world = GenerateWorld("forest", 1, 0.5);
  const OccupancyGrid& truth = world.truth;
  const GridGeometry& g = truth.geometry();
  RobotParams robot;
  robot.speed_mps = world.suggested_speed_mps;
  robot.diameter_m = world.suggested_diameter_m;
  const Lidar lidar(robot.lidar, g);

  // A belief after the team has spread out a little: scans around the start.
  OccupancyGrid belief(g);
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector2d p = world.default_start + Eigen::Vector2d(rng.Uniform(-8, 8), rng.Uniform(-8, 8));
    const Eigen::Vector2i c = g.WorldToCell(p);
    if (g.InBounds(c.x(), c.y()) && truth.at(c.x(), c.y()) == Cell::kFree) lidar.Scan(truth, p, &belief);
  }
  const std::vector<uint8_t> inflated = InflateObstacles(belief, robot.inflation_radius_m());

  // Four synthetic peers, each with a buffer of ten 6-waypoint plans (6 m steps).
  const double now = 20.0;
  std::vector<PeerPlan> plans;
  for (int peer = 1; peer <= kPeers; ++peer) {
    for (int k = 0; k < kPlansPerPeer; ++k) {
      PeerPlan p;
      p.source_id = p.sender_id = peer;
      p.sequence = k + 1;
      p.generation_time_s = now - 0.5 * (kPlansPerPeer - 1 - k);
      Eigen::Vector2d w = world.default_start + Eigen::Vector2d(rng.Uniform(-6, 6), rng.Uniform(-6, 6));
      double heading = rng.Uniform(-M_PI, M_PI);
      for (int j = 0; j < kWaypoints; ++j) {
        p.waypoints.push_back(w);
        heading += rng.Uniform(-1.0, 1.0);
        const Eigen::Vector2d next = w + 6.0 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        if (g.Contains(next)) w = next;
      }
      plans.push_back(std::move(p));
    }
  }

  MctsParams params;  // DMCE defaults: 90 rollout beams, depth 5, 6 m actions at 0.5 m
  PpiParams ppi;
  ppi.enabled = true;
  MctsPlanner planner(params, ppi, PeerPlanUse::kSampleBuffer, robot, 0, "dmce+ppi");
  Rng planner_rng(7);
  const std::vector<Eigen::Vector2d> no_neighbors;
  PlannerContext ctx;
  ctx.robot_id = 0;
  ctx.num_robots = kPeers + 1;
  ctx.time_s = now;
  ctx.position = world.default_start;
  ctx.belief = &belief;
  ctx.inflated = &inflated;
  ctx.robot = &robot;
  ctx.neighbor_positions = &no_neighbors;
  ctx.peer_plans = &plans;
  ctx.rng = &planner_rng;

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  double elapsed = 0.0;
  int64_t decisions = 0;
  while (elapsed < seconds) {
    for (int t = 0; t < kThinksPerDecision; ++t) planner.Think(ctx, kItersPerThink);
    const Decision d = planner.Decide(ctx);
    ++decisions;
    // Keep the robot near the explored area: alternate between the start and the goal.
    ctx.position = d.has_goal && decisions % 4 != 0 ? d.goal : world.default_start;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  const auto diag = planner.Diagnostics();
  const double iterations = diag.at("iterations");
  return {
      {"mcts_iter_per_s", iterations / elapsed},
      {"mcts_iterations", iterations},
      {"mcts_fresh_peer_plans_mean", diag.at("fresh_peer_plans_sum") / std::max(iterations, 1.0)},
      {"mcts_ppi_nonzero_fraction", diag.at("ppi_nonzero_rollouts") / std::max(diag.at("ppi_rollouts"), 1.0)},
  };
}

}  // namespace dexplore
