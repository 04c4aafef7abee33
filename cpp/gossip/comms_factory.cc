#include "dexplore/gossip/comms_factory.h"

#include "dexplore/common/method_traits.h"
#include "dexplore/gossip/plan_gossip.h"

namespace dexplore {

std::unique_ptr<CommsLayer> MakeComms(const std::string& method, const GossipParams& g, int num_robots,
                                      uint64_t /*seed*/, const CommsOptions& options) {
  const MethodTraits& traits = TraitsOf(method);
  if (!traits.shares_plans) return nullptr;
  g.Validate();
  std::shared_ptr<RelayPolicy> relay = options.relay;
  if (!relay)
    relay = MakeRelayPolicy(!g.relay_policy.empty() ? g.relay_policy : std::string(traits.default_relay),
                            g.hop_limit, g.bytes_per_s);
  auto comms = std::make_unique<PlanGossip>(
      g, traits.latest_per_source ? StoreMode::kLatestPerSource : StoreMode::kBufferPerSource, traits.global_plans,
      num_robots, std::move(relay));
  if (options.map != nullptr) comms->SetMapGeometry(*options.map);
  return comms;
}

}  // namespace dexplore
