#include "dexplore/planners/planner_factory.h"

#include "dexplore/planners/marvel_planner.h"

#include <stdexcept>

namespace dexplore {

std::unique_ptr<Planner> MakePlanner(const std::string& method, const MethodParams& params, const RobotParams& robot,
                                     int robot_id) {
  const MethodTraits& traits = TraitsOf(method);
  switch (traits.planner) {
    case PlannerKind::kFrontier:
      return std::make_unique<FrontierPlanner>(params.frontier, robot);
    case PlannerKind::kRrt:
      return std::make_unique<RrtPlanner>(params.rrt, robot);
    case PlannerKind::kMmpf:
      return std::make_unique<MmpfPlanner>(params.mmpf, robot);
    case PlannerKind::kMarvel:
      return std::make_unique<MarvelPlanner>(params.marvel, robot, robot_id);
    case PlannerKind::kMcts: {
      // The DMCE family: one planner, differing in peer-plan use, the PPI penalty and goal intent.
      PpiParams ppi = params.ppi;
      ppi.enabled = traits.ppi;
      GoalIntentParams gi = params.gi;
      gi.enabled = traits.goal_intent;
      return std::make_unique<MctsPlanner>(params.mcts, ppi, PeerReplayOf(traits, params.mcts.peer_replay), robot, robot_id,
                                           std::string(traits.name), gi);
    }
  }
  throw std::logic_error("MakePlanner: no planner for kind of method '" + method + "'");
}

}  // namespace dexplore
