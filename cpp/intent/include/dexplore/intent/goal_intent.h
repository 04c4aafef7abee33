#pragma once
/// @file goal_intent.h
/// Goal-level intent (docs/design.md, "Goal-level intent"; methods dmce+gi and
/// dmce+gi+mh): besides its plan, a robot shares the region it expects to
/// explore after the plan ends, as discs around frontier points. A receiver
/// counts the unknown cells of a fresh peer's claim as seen by that peer in
/// its rollouts, on top of what replaying the peer's plan already marks, so
/// its candidate trajectories gain nothing (hard claim) or less (soft) there.
/// Passing near a peer's path costs nothing: only unknown cells are claimed.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dexplore/common/param_list.h"
#include "dexplore/common/peer_plan.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Parameters of goal-level intent, config group "gi". The sender's fields
/// (claim_radius_m, reach_m, max_points) shape the intent it sends; the
/// receiver's (mode, weight, relayed_weight, region, yield_rule, fresh_s) how
/// it counts what it receives. `enabled` is set by the method.
struct GoalIntentParams {
  bool enabled = false;
  /// "hard": a claimed cell is seen by its claimant in every rollout; "soft":
  /// in a fraction `weight` of them (an expected discount of weight).
  std::string mode = "hard";
  double weight = 0.5;
  /// A relayed intent (hop_count >= 1) counts with this factor of a direct one's
  /// probability (1: as much as direct; 0: direct intents only).
  double relayed_weight = 1.0;
  /// "disc": the unknown cells within claim_radius_m of the claimed points count
  /// as seen in rollouts; "frontier": no cell is claimed for the rollouts, the
  /// claimed frontier cells (within half a radius of a point) are struck from
  /// the robot's frontier root actions and its fallback (frontier bidding).
  /// "frontier" was selected on seeds 1-10 (docs/results/intent/).
  std::string region = "frontier";
  double claim_radius_m = 0.0;  ///< radius of each claimed disc, metres; 0 = the robot's lidar range
  /// The frontier clusters claimed: those with a cell within this of a waypoint
  /// of the plan (after the robot's position), metres; 0 = the robot's lidar range.
  double reach_m = 0.0;
  int max_points = 16;  ///< claimed points sent at most (thinned to half a radius apart)
  /// "closer": a peer's claimed point counts only if the peer's plan passes
  /// closer to it than this robot is (the nearer robot keeps a contested
  /// region); "always": every claimed point counts.
  std::string yield_rule = "closer";
  double fresh_s = 5.0;  ///< intents of plans older than this (T_c) are ignored, seconds

  template <class V>
  static void Fields(V&& v) {
    using P = GoalIntentParams;
    v("mode", &P::mode, "", "hard (a claim holds in every rollout) or soft (in a fraction weight of them)",
      OneOf({"hard", "soft"}, "hard or soft"));
    v("weight", &P::weight, "unitless", "soft claims: share of rollouts a claim holds in", InRange(0, 1, "(]"));
    v("relayed_weight", &P::relayed_weight, "unitless",
      "a relayed intent counts with this factor of a direct one (0: direct only)", InRange(0, 1));
    v("region", &P::region, "", "disc (unknown cells within claim_radius_m of the points count as seen) or "
      "frontier (claimed frontier cells are struck from frontier actions and the fallback)",
      OneOf({"disc", "frontier"}, "disc or frontier"));
    v("claim_radius_m", &P::claim_radius_m, "metres", "radius of the disc each claimed point claims; 0 = lidar range",
      InRange(0, 100).Because("0 = lidar range"));
    v("reach_m", &P::reach_m, "metres",
      "clusters with a cell this close to a waypoint of the plan are claimed; 0 = lidar range",
      InRange(0, 100).Because("0 = lidar range"));
    v("max_points", &P::max_points, "count", "claimed points sent at most", InRange(1, 64));
    v("yield_rule", &P::yield_rule, "",
      "closer (a point counts if the claimant's plan passes nearer to it than this robot is) or always",
      OneOf({"closer", "always"}, "closer or always"));
    v("fresh_s", &P::fresh_s, "seconds", "intents of plans older than this (T_c) are ignored", AtLeast(0));
  }
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const { ValidateFields(*this, "gi"); }
};

/// The share of rollouts in which a receiver counts an intent that arrived
/// after `hop_count` relays: 1 (hard) or weight (soft), times relayed_weight
/// if relayed.
double ClaimProbability(const GoalIntentParams& params, int hop_count);

/// Distance from `p` to the nearest waypoint of `plan` after waypoint 0 (the
/// robot's position; a plan of one point: that point), metres; infinite for
/// an empty plan.
double DistanceToPlan(const std::vector<Eigen::Vector2d>& plan, const Eigen::Vector2d& p);

/// The intent a robot sends with `plan`: the cells of `frontier_cells` (grid
/// indices of its belief) that belong to a claimed cluster, i.e.
/// `cluster_of[k]` is the cluster of frontier_cells[k], and a cluster is
/// claimed if any of its cells lies within `reach_m` of the plan
/// (DistanceToPlan): the frontier the plan heads into, all of it, also
/// where the plan's own scans will not reach. Points are taken nearest to the
/// plan first, each at least `spacing_m` from the points before it, up to
/// `max_points`. Radius: `radius_m`.
GoalIntent MakeGoalIntent(const GridGeometry& geometry, const std::vector<int>& frontier_cells,
                          const std::vector<int>& cluster_of, const std::vector<Eigen::Vector2d>& plan,
                          double reach_m, double radius_m, double spacing_m, int max_points);

/// The cells a received intent claims in `belief`, appended to `cells` as grid
/// indices (each at most once per call; `scratch` is a per-cell stamp the
/// caller keeps, resized as needed): cells unknown in `belief` within
/// intent.radius_m of a claimed point (radius 0: the point's cell and its 8
/// neighbours).
void ClaimedCells(const OccupancyGrid& belief, const GoalIntent& intent, std::vector<uint32_t>* scratch,
                  uint32_t stamp, std::vector<int32_t>* cells);

}  // namespace dexplore
