#pragma once
/// @file relay_policy.h
/// Which plans a robot forwards to its radio neighbours at each publish.
/// Pluggable: C++ built-ins below, or a Python subclass (dexplore.relay).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/common/gossip_params.h"
#include "dexplore/common/peer_plan.h"

namespace dexplore {

/// What a policy sees when robot `robot_id` publishes.
struct RelayContext {
  int robot_id = 0;
  double time_s = 0.0;            ///< sim time, seconds
  double publish_period_s = 0.5;  ///< time since the previous publish, seconds
  bool has_own_plan = false;      ///< false before the robot's first decision
  PeerPlan own_plan;              ///< this publish's own plan (hop_count 0), if has_own_plan
  /// The newest plan of every other source the robot holds, if it is at most
  /// T_c (gossip.fresh_s) old, in source order, as stored (not yet relayed: a
  /// forwarded copy gets hop_count + 1 and sender = robot_id).
  std::vector<PeerPlan> stored;
  std::vector<int> neighbors;     ///< robots that will receive this publish (non-empty)
};

/// A policy's answer: whether to send the own plan, and which stored plans
/// (indices into RelayContext::stored) to forward, in sending order.
struct RelayChoice {
  bool send_own = true;
  std::vector<int> relay;
};

/// Decides what one robot broadcasts at each publish. Called once per publish
/// for every robot that has at least one neighbour, robots in id order, so a
/// stateful policy is deterministic. One policy object serves the whole team.
class RelayPolicy {
 public:
  virtual ~RelayPolicy() = default;
  virtual std::string name() const = 0;
  virtual RelayChoice Select(const RelayContext& ctx) = 0;
  /// True if one instance may serve several robots' Select() at the same
  /// time (no state of its own). The simulator ticks robots in parallel only then.
  virtual bool stateless() const { return false; }
};

/// One-hop: the own plan only (DMCE, DMCE+PPI).
class OneHopRelay final : public RelayPolicy {
 public:
  std::string name() const override { return "one-hop"; }
  RelayChoice Select(const RelayContext& ctx) override;
  bool stateless() const override { return true; }
};

/// Flood-latest (the paper's MH): the own plan and every stored plan.
class FloodLatestRelay final : public RelayPolicy {
 public:
  std::string name() const override { return "flood-latest"; }
  RelayChoice Select(const RelayContext& ctx) override;
  bool stateless() const override { return true; }
};

/// Hop-limited(k): the own plan and the stored plans with hop_count < k, so
/// a plan makes at most k relays (k = 0 is one-hop).
class HopLimitedRelay final : public RelayPolicy {
 public:
  /// @throws std::invalid_argument if hop_limit < 0.
  explicit HopLimitedRelay(int hop_limit);
  std::string name() const override { return "hop-limited"; }
  RelayChoice Select(const RelayContext& ctx) override;
  bool stateless() const override { return true; }
  int hop_limit() const { return hop_limit_; }

 private:
  int hop_limit_;
};

/// Adaptive gossip: the own plan, and each stored plan with probability
/// min(1, relayers / neighbours). A dense cluster then relays each plan about
/// `relayers` times per neighbourhood instead of once per robot (flooding's
/// copies grow as N^2 per robot there); a sparse chain, where a robot has at
/// most `relayers` neighbours, floods. The draw is a hash of (robot, source,
/// sequence): deterministic, the policy stateless, and each new plan of a
/// source is drawn afresh, so a plan one robot did not relay goes on through
/// another, or in the next publish.
class AdaptiveGossipRelay final : public RelayPolicy {
 public:
  /// @throws std::invalid_argument unless relayers is finite and > 0.
  explicit AdaptiveGossipRelay(double relayers);
  std::string name() const override { return "adaptive-gossip"; }
  RelayChoice Select(const RelayContext& ctx) override;
  bool stateless() const override { return true; }
  double relayers() const { return relayers_; }
  /// The draw in [0, 1) for `robot` relaying `sequence` of `source`.
  static double Draw(int robot, int source, int64_t sequence);

 private:
  double relayers_;
};

/// Byte budget: each robot may broadcast `bytes_per_s` on average (a token
/// bucket refilled at that rate, holding at most two publishes' worth). The
/// own plan goes first, then stored plans, newest generation time first (ties:
/// fewer hops, then lower source id), while they fit. Sizes are LCM-encoded
/// bytes of one broadcast (not multiplied by the number of neighbours).
class ByteBudgetRelay final : public RelayPolicy {
 public:
  /// @throws std::invalid_argument if bytes_per_s is negative or not finite.
  explicit ByteBudgetRelay(double bytes_per_s);
  std::string name() const override { return "byte-budget"; }
  RelayChoice Select(const RelayContext& ctx) override;
  double bytes_per_s() const { return bytes_per_s_; }

 private:
  double bytes_per_s_;
  std::vector<double> tokens_;  // per robot, bytes
};

/// A built-in by its spec: "one-hop", "flood-latest", "hop-limited" (hop_limit),
/// "byte-budget" (bytes_per_s), "adaptive-gossip" (relayers), where a spec's
/// argument ("hop-limited:3", common/gossip_params.h ParseRelayPolicySpec)
/// replaces the matching default. @throws std::invalid_argument for an unknown
/// name or a bad argument (the message lists the known names).
std::unique_ptr<RelayPolicy> MakeRelayPolicy(const std::string& spec, int hop_limit = 2,
                                             double bytes_per_s = 2000.0, double relayers = 12.0);

/// Names accepted by MakeRelayPolicy.
std::vector<std::string> RelayPolicyNames();

}  // namespace dexplore
