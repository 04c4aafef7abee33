#include "dexplore/gossip/relay_policy.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "dexplore/gossip/plan_codec.h"

namespace dexplore {

RelayChoice OneHopRelay::Select(const RelayContext& ctx) { return {ctx.has_own_plan, {}}; }

RelayChoice FloodLatestRelay::Select(const RelayContext& ctx) {
  RelayChoice choice{ctx.has_own_plan, {}};
  choice.relay.resize(ctx.stored.size());
  std::iota(choice.relay.begin(), choice.relay.end(), 0);
  return choice;
}

HopLimitedRelay::HopLimitedRelay(int hop_limit) : hop_limit_(hop_limit) {
  if (hop_limit < 0) throw std::invalid_argument("hop-limited relay: hop_limit must be >= 0");
}

RelayChoice HopLimitedRelay::Select(const RelayContext& ctx) {
  RelayChoice choice{ctx.has_own_plan, {}};
  for (size_t i = 0; i < ctx.stored.size(); ++i)
    if (ctx.stored[i].hop_count < hop_limit_) choice.relay.push_back(static_cast<int>(i));
  return choice;
}

AdaptiveGossipRelay::AdaptiveGossipRelay(double relayers) : relayers_(relayers) {
  if (!(relayers > 0.0) || !std::isfinite(relayers))
    throw std::invalid_argument("adaptive-gossip relay: relayers must be a finite number > 0");
}

double AdaptiveGossipRelay::Draw(int robot, int source, int64_t sequence) {
  // splitmix64 of the three ids: well mixed, the same on every platform.
  uint64_t z = static_cast<uint64_t>(static_cast<uint32_t>(robot)) * 0x9E3779B97F4A7C15ull ^
               static_cast<uint64_t>(static_cast<uint32_t>(source)) * 0xC2B2AE3D27D4EB4Full ^
               static_cast<uint64_t>(sequence) * 0x165667B19E3779F9ull;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

RelayChoice AdaptiveGossipRelay::Select(const RelayContext& ctx) {
  RelayChoice choice{ctx.has_own_plan, {}};
  const double p = std::min(1.0, relayers_ / static_cast<double>(std::max<size_t>(ctx.neighbors.size(), 1)));
  for (size_t i = 0; i < ctx.stored.size(); ++i) {
    const PeerPlan& plan = ctx.stored[i];
    if (p >= 1.0 || Draw(ctx.robot_id, plan.source_id, plan.sequence) < p) choice.relay.push_back(static_cast<int>(i));
  }
  return choice;
}

ByteBudgetRelay::ByteBudgetRelay(double bytes_per_s) : bytes_per_s_(bytes_per_s) {
  if (!(bytes_per_s >= 0.0) || !std::isfinite(bytes_per_s))
    throw std::invalid_argument("byte-budget relay: bytes_per_s must be a finite number >= 0");
}

RelayChoice ByteBudgetRelay::Select(const RelayContext& ctx) {
  if (ctx.robot_id < 0) throw std::invalid_argument("byte-budget relay: negative robot id");
  if (tokens_.size() <= static_cast<size_t>(ctx.robot_id)) tokens_.resize(static_cast<size_t>(ctx.robot_id) + 1, 0.0);
  double& tokens = tokens_[static_cast<size_t>(ctx.robot_id)];
  const double refill = bytes_per_s_ * std::max(ctx.publish_period_s, 0.0);
  tokens = std::min(tokens + refill, 2.0 * refill);
  RelayChoice choice{false, {}};
  const auto size_of = [](const PeerPlan& p) { return static_cast<double>(EncodedSizeOf(p)); };
  if (ctx.has_own_plan && size_of(ctx.own_plan) <= tokens) {
    choice.send_own = true;
    tokens -= size_of(ctx.own_plan);
  }
  std::vector<int> order(ctx.stored.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const PeerPlan& pa = ctx.stored[static_cast<size_t>(a)];
    const PeerPlan& pb = ctx.stored[static_cast<size_t>(b)];
    if (pa.generation_time_s != pb.generation_time_s) return pa.generation_time_s > pb.generation_time_s;
    if (pa.hop_count != pb.hop_count) return pa.hop_count < pb.hop_count;
    return pa.source_id < pb.source_id;
  });
  for (int i : order) {
    const double bytes = size_of(ctx.stored[static_cast<size_t>(i)]);
    if (bytes > tokens) continue;
    tokens -= bytes;
    choice.relay.push_back(i);
  }
  return choice;
}

std::vector<std::string> RelayPolicyNames() {
  return {"adaptive-gossip", "byte-budget", "flood-latest", "hop-limited", "one-hop"};
}

std::unique_ptr<RelayPolicy> MakeRelayPolicy(const std::string& spec, int hop_limit, double bytes_per_s,
                                             double relayers) {
  std::string name;
  if (!ParseRelayPolicySpec(spec, &name, &hop_limit, &bytes_per_s, &relayers)) {
    std::string known;
    for (const auto& n : RelayPolicyNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown relay policy '" + spec + "'; choose one of: " + known +
                                " (hop-limited:K, byte-budget:BYTES_PER_S and adaptive-gossip:RELAYERS take an "
                                "argument)");
  }
  if (name == "adaptive-gossip") return std::make_unique<AdaptiveGossipRelay>(relayers);
  if (name == "one-hop") return std::make_unique<OneHopRelay>();
  if (name == "flood-latest") return std::make_unique<FloodLatestRelay>();
  if (name == "hop-limited") return std::make_unique<HopLimitedRelay>(hop_limit);
  return std::make_unique<ByteBudgetRelay>(bytes_per_s);
}

}  // namespace dexplore
