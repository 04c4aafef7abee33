#include "dexplore/common/gossip_params.h"

#include <cmath>
#include <stdexcept>

namespace dexplore {

namespace {
void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
}  // namespace

void GossipParams::Validate() const {
  Require(publish_period_s > 0.0 && std::isfinite(publish_period_s), "gossip.publish_period_s must be positive (seconds)");
  Require(buffer_per_peer >= 1 && buffer_per_peer <= 10000, "gossip.buffer_per_peer must be in [1, 10000]");
  Require(fresh_s >= 0.0 && std::isfinite(fresh_s), "gossip.fresh_s must be >= 0 (seconds)");
  Require(hop_limit >= 0, "gossip.hop_limit must be >= 0");
  Require(bytes_per_s >= 0.0 && std::isfinite(bytes_per_s), "gossip.bytes_per_s must be >= 0 (bytes/s)");
  Require(max_waypoints >= 1 && max_waypoints <= 100000, "gossip.max_waypoints must be in [1, 100000]");
  Require(max_hop_count >= 0, "gossip.max_hop_count must be >= 0");
  Require(future_tolerance_s >= 0.0 && std::isfinite(future_tolerance_s),
          "gossip.future_tolerance_s must be >= 0 (seconds)");
  static const char* kPolicies[] = {"", "one-hop", "flood-latest", "hop-limited", "byte-budget"};
  bool known = false;
  for (const char* p : kPolicies) known = known || relay_policy == p;
  Require(known, "gossip.relay_policy '" + relay_policy +
                     "' is unknown; use \"\" (method default), one-hop, flood-latest, hop-limited or byte-budget");
}

}  // namespace dexplore
