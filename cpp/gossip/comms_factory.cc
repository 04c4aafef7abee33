#include "dexplore/gossip/comms_factory.h"

#include "dexplore/gossip/plan_gossip.h"

namespace dexplore {

MethodComms CommsOf(const std::string& method) {
  MethodComms c;
  if (method == "mcts" || method == "rrt" || method == "mmpf" || method == "frontier") return c;
  c.shares_plans = true;
  if (method == "dmce") return c;
  if (method == "dmce-global" || method == "dmce-global-plans") {
    c.global_plans = true;
    c.global_maps = method == "dmce-global";
    return c;
  }
  c.latest_per_source = true;
  if (method == "dmce+ppi") return c;
  c.multihop = true;
  if (method == "dmce+mh" || method == "dmce+ppi+mh") return c;
  throw std::invalid_argument("unknown method '" + method + "'");
}

bool MethodSharesPlans(const std::string& method) {
  try {
    return CommsOf(method).shares_plans;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const GossipParams& gossip, int num_robots,
                                      uint64_t seed) {
  return MakeComms(method, gossip, num_robots, seed, CommsOptions{});
}

std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const GossipParams& gossip, int num_robots,
                                      uint64_t /*seed*/, const CommsOptions& options) {
  if (!MethodSharesPlans(method)) return nullptr;
  const MethodComms traits = CommsOf(method);
  const GossipParams& g = gossip;
  g.Validate();
  const bool latest = traits.latest_per_source;
  const bool multihop = traits.multihop;
  std::shared_ptr<RelayPolicy> relay = options.relay;
  if (!relay) relay = MakeRelayPolicy(!g.relay_policy.empty() ? g.relay_policy : multihop ? "flood-latest" : "one-hop",
                                      g.hop_limit, g.bytes_per_s);
  auto comms = std::make_unique<PlanGossip>(g, latest ? StoreMode::kLatestPerSource : StoreMode::kBufferPerSource,
                                            traits.global_plans, num_robots, std::move(relay));
  if (options.map != nullptr) comms->SetMapGeometry(*options.map);
  return comms;
}

}  // namespace dexplore
