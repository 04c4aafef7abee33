#include "dexplore/common/method_traits.h"

#include <algorithm>
#include <stdexcept>

namespace dexplore {

namespace {
using P = PlannerKind;
using U = PeerPlanUse;

// name, planner, peer plans, ppi, shares plans, latest per source, default relay, global plans, global maps,
// goal intent
constexpr MethodTraits kMethods[] = {
    {"frontier", P::kFrontier, U::kNone, false, false, false, "", false, false},
    {"rrt", P::kRrt, U::kNone, false, false, false, "", false, false},
    {"mmpf", P::kMmpf, U::kNone, false, false, false, "", false, false},
    // The learned baseline: shares its intent ([position, chosen node]) one hop, freshest per source.
    {"marvel", P::kMarvel, U::kNone, false, true, true, "one-hop", false, false},
    {"mcts", P::kMcts, U::kNone, false, false, false, "", false, false},
    {"dmce", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", false, false},
    // DMCE's unrestricted reference: every publish reaches everyone, every map merges with every other's.
    {"dmce-global", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", true, true},
    {"dmce-global-plans", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", true, false},
    // PPI keeps DMCE's replay: "communicated peer trajectories continue to serve their original
    // role in DMCE" (the seed); only the PPI field takes each source's freshest plan within T_c.
    {"dmce+ppi", P::kMcts, U::kSampleBuffer, true, true, false, "one-hop", false, false},
    // MH retains "only the most recent received plan" per source, stale ones dropped by T_c (the seed).
    {"dmce+mh", P::kMcts, U::kFreshest, false, true, true, "adaptive-gossip", false, false},
    {"dmce+ppi+mh", P::kMcts, U::kFreshest, true, true, true, "adaptive-gossip", false, false},
    // Goal-level intent (beyond the seed): DMCE's replay plus peers' claimed regions; +mh as dmce+mh.
    {"dmce+gi", P::kMcts, U::kSampleBuffer, false, true, false, "one-hop", false, false, true},
    {"dmce+gi+mh", P::kMcts, U::kFreshest, false, true, true, "adaptive-gossip", false, false, true},
};
}  // namespace

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const MethodTraits& m : kMethods) names.emplace_back(m.name);
  std::sort(names.begin(), names.end());
  return names;
}

PeerPlanUse PeerReplayOf(const MethodTraits& method, const std::string& replay) {
  if (method.peer_plans == PeerPlanUse::kNone || replay.empty()) return method.peer_plans;
  if (replay == "buffer") return PeerPlanUse::kSampleBuffer;
  if (replay == "freshest") return PeerPlanUse::kFreshest;
  throw std::invalid_argument("mcts.peer_replay must be \"\" (the method's own), \"buffer\" or \"freshest\", got '" +
                              replay + "'");
}

bool StoresLatestPerSource(const MethodTraits& method, const std::string& replay) {
  if (method.peer_plans == PeerPlanUse::kNone) return method.latest_per_source;
  return PeerReplayOf(method, replay) == PeerPlanUse::kFreshest;
}

const MethodTraits& TraitsOf(const std::string& method) {
  for (const MethodTraits& m : kMethods)
    if (m.name == method) return m;
  std::string known;
  for (const auto& name : MethodNames()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown method '" + method + "'; choose one of: " + known);
}

}  // namespace dexplore
