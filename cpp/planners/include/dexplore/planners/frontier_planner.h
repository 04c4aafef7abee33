#pragma once
/// @file frontier_planner.h
/// Greedy nearest-frontier exploration (explore_lite-style sanity baseline).

#include <vector>

#include "dexplore/common/param_list.h"
#include "dexplore/navigation/path_planner.h"
#include "dexplore/planners/planner.h"

namespace dexplore {

struct FrontierParams {
  int min_cluster_cells = 2;   ///< ignore frontier clusters smaller than this
  double replan_period_s = 2.0;///< re-choose the goal this often (s) even if not reached

  /// The member list (common/param_list.h); config group "frontier". No
  /// limits are enforced here (the checks are Any(), as before).
  template <class V>
  static void Fields(V&& v) {
    v("min_cluster_cells", &FrontierParams::min_cluster_cells, "cells", "ignore frontier clusters smaller than this",
      Any());
    v("replan_period_s", &FrontierParams::replan_period_s, "seconds", "re-choose the goal this often", Any());
  }
};

/// Drives to the nearest frontier cell reachable through known-free space
/// (path length on the inflated belief map); no coordination beyond the maps
/// the world merges between robots in radio range. A frontier cell the robot
/// has stood on is never chosen again: its unknown neighbour cannot be seen
/// from there (e.g. a cell hidden diagonally behind two obstacles), and
/// choosing it again would stall the robot in place.
class FrontierPlanner final : public Planner {
 public:
  FrontierPlanner(const FrontierParams& params, const RobotParams& robot);
  std::string name() const override { return "frontier"; }
  Decision Decide(const PlannerContext& ctx) override;
  double replan_period_s() const override { return params_.replan_period_s; }

 private:
  FrontierParams params_;
  PathPlanner paths_;
  std::vector<float> dist_;
  std::vector<uint8_t> exhausted_;  // per cell: the robot decided while standing there
};

}  // namespace dexplore
