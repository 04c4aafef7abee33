#include "dexplore/planners/planner_factory.h"

#include <algorithm>
#include <functional>
#include <map>
#include <stdexcept>

namespace dexplore {

namespace {
using Maker = std::function<std::unique_ptr<Planner>(const MethodParams&, const RobotParams&, int)>;

// The DMCE family: one planner, differing in peer-plan use and the PPI penalty.
Maker MctsMaker(const std::string& name, PeerPlanUse peers, bool ppi) {
  return [name, peers, ppi](const MethodParams& p, const RobotParams& r, int id) {
    PpiParams ppi_params = p.ppi;
    ppi_params.enabled = ppi;
    return std::make_unique<MctsPlanner>(p.mcts, ppi_params, peers, r, id, name);
  };
}

const std::map<std::string, Maker>& Registry() {
  static const std::map<std::string, Maker> registry = {
      {"frontier",
       [](const MethodParams& p, const RobotParams& r, int) { return std::make_unique<FrontierPlanner>(p.frontier, r); }},
      {"rrt", [](const MethodParams& p, const RobotParams& r, int) { return std::make_unique<RrtPlanner>(p.rrt, r); }},
      {"mmpf", [](const MethodParams& p, const RobotParams& r, int) { return std::make_unique<MmpfPlanner>(p.mmpf, r); }},
      {"mcts", MctsMaker("mcts", PeerPlanUse::kNone, false)},
      {"dmce", MctsMaker("dmce", PeerPlanUse::kSampleBuffer, false)},
      {"dmce-global", MctsMaker("dmce-global", PeerPlanUse::kSampleBuffer, false)},
      {"dmce-global-plans", MctsMaker("dmce-global-plans", PeerPlanUse::kSampleBuffer, false)},
      {"dmce+ppi", MctsMaker("dmce+ppi", PeerPlanUse::kFreshest, true)},
      {"dmce+mh", MctsMaker("dmce+mh", PeerPlanUse::kFreshest, false)},
      {"dmce+ppi+mh", MctsMaker("dmce+ppi+mh", PeerPlanUse::kFreshest, true)},
  };
  return registry;
}
}  // namespace

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const auto& [name, _] : Registry()) names.push_back(name);
  return names;
}

std::unique_ptr<Planner> MakePlanner(const std::string& method, const MethodParams& params, const RobotParams& robot,
                                     int robot_id) {
  const auto it = Registry().find(method);
  if (it == Registry().end()) {
    std::string known;
    for (const auto& name : MethodNames()) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument("unknown method '" + method + "'; choose one of: " + known);
  }
  return it->second(params, robot, robot_id);
}

}  // namespace dexplore
