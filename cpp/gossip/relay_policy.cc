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
  const auto size_of = [](const PeerPlan& p) { return static_cast<double>(EncodedPlanSize(static_cast<int>(p.waypoints.size()))); };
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

std::vector<std::string> RelayPolicyNames() { return {"byte-budget", "flood-latest", "hop-limited", "one-hop"}; }

std::unique_ptr<RelayPolicy> MakeRelayPolicy(const std::string& name, int hop_limit, double bytes_per_s) {
  if (name == "one-hop") return std::make_unique<OneHopRelay>();
  if (name == "flood-latest") return std::make_unique<FloodLatestRelay>();
  if (name == "hop-limited") return std::make_unique<HopLimitedRelay>(hop_limit);
  if (name == "byte-budget") return std::make_unique<ByteBudgetRelay>(bytes_per_s);
  std::string known;
  for (const auto& n : RelayPolicyNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown relay policy '" + name + "'; choose one of: " + known);
}

}  // namespace dexplore
