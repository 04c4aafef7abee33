#pragma once
/// @file method_params.h
/// Every method's parameters in one value, so a config can address them as
/// "<group>.<field>" (e.g. "mcts.gamma"). Each group is declared with its method.

#include "dexplore/planners/frontier_planner.h"
#include "dexplore/planners/mmpf_planner.h"
#include "dexplore/planners/rrt_planner.h"

namespace dexplore {

struct MethodParams {
  FrontierParams frontier;
  RrtParams rrt;
  MmpfParams mmpf;
};

}  // namespace dexplore
