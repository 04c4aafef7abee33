#pragma once
/// @file method_params.h
/// Every method's parameters in one value, so a config can address them as
/// "<group>.<field>" (e.g. "mcts.gamma"). Each group is declared with its method.

#include "dexplore/common/gossip_params.h"
#include "dexplore/intent/goal_intent.h"
#include "dexplore/intent/ppi_field.h"
#include "dexplore/planners/frontier_planner.h"
#include "dexplore/planners/marvel_params.h"
#include "dexplore/planners/mcts_planner.h"
#include "dexplore/planners/mmpf_planner.h"
#include "dexplore/planners/rrt_planner.h"

namespace dexplore {

struct MethodParams {
  FrontierParams frontier;
  RrtParams rrt;
  MmpfParams mmpf;
  MctsParams mcts;      ///< MCTS / DMCE planner (every DMCE method)
  PpiParams ppi;        ///< PPI penalty (enabled by the +ppi methods; ppi.enabled is set by the method)
  GoalIntentParams gi;  ///< goal-level intent (enabled by the +gi methods)
  MarvelParams marvel;  ///< learned baseline (policy file, candidate graph)
  GossipParams gossip;  ///< plan exchange of the DMCE methods

  /// Every group, as a config addresses it (common/param_table.h): v(name, params).
  template <class V>
  void Groups(V&& v) {
    v("frontier", frontier);
    v("gi", gi);
    v("gossip", gossip);
    v("marvel", marvel);
    v("mcts", mcts);
    v("mmpf", mmpf);
    v("ppi", ppi);
    v("rrt", rrt);
  }
};

}  // namespace dexplore
