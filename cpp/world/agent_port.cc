#include "dexplore/world/agent_port.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dexplore/sensing/scan_insertion.h"

namespace dexplore {

LocalAgentPort::LocalAgentPort(std::unique_ptr<RobotAgent> agent) : agent_(std::move(agent)) {
  if (!agent_) throw std::invalid_argument("LocalAgentPort: no agent");
}

void LocalAgentPort::Send(const TickInput& input) {
  // A large team's messages are read by every robot in turn and are out of cache by the next
  // one: load a few messages ahead, so that the loads overlap the decoding.
  constexpr size_t kAhead = 4;
  const std::vector<Delivery>& inbox = input.inbox;
  for (size_t k = 0; k < inbox.size(); ++k) {
    if (k + kAhead < inbox.size()) {
      const Delivery& next = inbox[k + kAhead];
      for (size_t at = 0; at < std::min<size_t>(next.size, 256); at += 64) __builtin_prefetch(next.data + at);
    }
    const Delivery& d = inbox[k];
    agent_->ReceiveRadio(d.transmitter, d.kind, d.data, d.size);
  }
  if (!input.ranges.empty()) {
    RangeScan scan;
    scan.origin = input.scan_origin;
    scan.yaw = input.scan_yaw;
    scan.angle_increment = input.angle_increment;
    scan.range_min = input.range_min;
    scan.range_max = input.range_max;
    scan.ranges = input.ranges.data();
    scan.num_ranges = input.ranges.size();
    agent_->InsertScan(scan);
  }
  agent_->Tick(input.utime, input.position, input.heading_rad);
  output_.outbox = agent_->TakeOutbox();
  output_.goal = agent_->goal();
}

TickOutput LocalAgentPort::Collect() {
  TickOutput out = std::move(output_);
  output_ = TickOutput{};
  return out;
}

AgentReport LocalAgentPort::Report() const { return ReportOf(*agent_); }

AgentReport ReportOf(const RobotAgent& agent) {
  AgentReport r;
  r.decisions = agent.counters().decisions;
  if (const GossipCounters* g = agent.gossip_counters()) {
    r.plans_accepted = g->accepted_new;
    r.plans_accepted_relayed = g->accepted_relayed;
    r.plans_rejected = g->rejects.total();
  }
  const auto& rejects = agent.counters().rejects;
  r.auth_unauthenticated = rejects[static_cast<size_t>(Reject::kUnauthenticated)];
  r.auth_wrong_key = rejects[static_cast<size_t>(Reject::kWrongKey)];
  r.auth_replayed = rejects[static_cast<size_t>(Reject::kReplayed)];
  r.diagnostics = agent.planner().Diagnostics();
  return r;
}

}  // namespace dexplore
