#include "dexplore/world/agent_port.h"

#include <cmath>
#include <stdexcept>

#include "dexplore/sensing/scan_insertion.h"

namespace dexplore {

LocalAgentPort::LocalAgentPort(std::unique_ptr<RobotAgent> agent) : agent_(std::move(agent)) {
  if (!agent_) throw std::invalid_argument("LocalAgentPort: no agent");
}

void LocalAgentPort::Send(const TickInput& input) {
  for (const Delivery& d : input.inbox) agent_->ReceiveRadio(d.transmitter, d.kind, d.bytes->data(), d.bytes->size());
  if (!input.ranges.empty()) {
    RangeScan scan;
    scan.origin = input.scan_origin;
    scan.angle_increment = input.angle_increment;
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
