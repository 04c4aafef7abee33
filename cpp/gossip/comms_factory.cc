#include "dexplore/gossip/comms_factory.h"

#include "dexplore/gossip/plan_gossip.h"

namespace dexplore {

bool MethodSharesPlans(const std::string& method) {
  return method == "dmce" || method == "dmce-global" || method == "dmce+ppi" || method == "dmce+mh" ||
         method == "dmce+ppi+mh";
}

std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const MethodParams& params, int num_robots,
                                      uint64_t seed) {
  return MakeComms(method, params, num_robots, seed, CommsOptions{});
}

std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const MethodParams& params, int num_robots,
                                      uint64_t /*seed*/, const CommsOptions& options) {
  if (!MethodSharesPlans(method)) return nullptr;
  const GossipParams& g = params.gossip;
  g.Validate();
  const bool latest = method != "dmce" && method != "dmce-global";
  const bool multihop = method == "dmce+mh" || method == "dmce+ppi+mh";
  std::shared_ptr<RelayPolicy> relay = options.relay;
  if (!relay) relay = MakeRelayPolicy(!g.relay_policy.empty() ? g.relay_policy : multihop ? "flood-latest" : "one-hop",
                                      g.hop_limit, g.bytes_per_s);
  auto comms = std::make_unique<PlanGossip>(g, latest ? StoreMode::kLatestPerSource : StoreMode::kBufferPerSource,
                                            method == "dmce-global", num_robots, std::move(relay));
  if (options.map != nullptr) comms->SetMapGeometry(*options.map);
  return comms;
}

}  // namespace dexplore
