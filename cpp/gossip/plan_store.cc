#include "dexplore/gossip/plan_store.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexplore {

namespace {
bool Newer(const PeerPlan& a, const PeerPlan& b) {
  return a.generation_time_s > b.generation_time_s ||
         (a.generation_time_s == b.generation_time_s && a.sequence > b.sequence);
}
constexpr double kEps = 1e-9;
}  // namespace

PlanStore::PlanStore(int owner, int num_robots, StoreMode mode, int buffer_per_source, double fresh_s)
    : owner_(owner), mode_(mode), capacity_(buffer_per_source), fresh_s_(fresh_s) {
  if (num_robots < 1) throw std::invalid_argument("PlanStore: num_robots must be >= 1");
  if (owner < 0 || owner >= num_robots)
    throw std::invalid_argument("PlanStore: owner " + std::to_string(owner) + " is outside the team of " +
                                std::to_string(num_robots));
  if (buffer_per_source < 1) throw std::invalid_argument("PlanStore: buffer_per_peer must be >= 1");
  if (!(fresh_s >= 0.0)) throw std::invalid_argument("PlanStore: fresh_s must be >= 0 seconds");
  by_source_.resize(static_cast<size_t>(num_robots));
}

OfferResult PlanStore::Offer(const PeerPlan& plan, double now_s) {
  if (plan.source_id == owner_) return OfferResult::kOwn;
  if (plan.source_id < 0 || plan.source_id >= static_cast<int>(by_source_.size())) return OfferResult::kOlder;
  if (mode_ == StoreMode::kLatestPerSource && now_s - plan.generation_time_s > fresh_s_ + kEps)
    return OfferResult::kStale;
  std::vector<PeerPlan>& held = by_source_[static_cast<size_t>(plan.source_id)];
  for (const PeerPlan& h : held)
    // The same plan by its identity (two copies' generation times on this clock differ by their transit)
    if (h.sequence == plan.sequence && h.source_utime == plan.source_utime) return OfferResult::kDuplicate;
  if (!held.empty() && !Newer(plan, held.back())) return OfferResult::kOlder;
  if (mode_ == StoreMode::kLatestPerSource && held.size() == 1) {
    held.front() = plan;  // in place: the waypoints keep their storage
    ++version_;
    return OfferResult::kNew;
  }
  if (mode_ == StoreMode::kLatestPerSource) {
    held.clear();
  } else if (static_cast<int>(held.size()) >= capacity_) {
    held.erase(held.begin());
  }
  held.push_back(plan);
  ++version_;
  return OfferResult::kNew;
}

int PlanStore::DropStale(double now_s) {
  if (mode_ != StoreMode::kLatestPerSource) return 0;
  int dropped = 0;
  for (auto& held : by_source_) {
    if (!held.empty() && now_s - held.back().generation_time_s > fresh_s_ + kEps) {
      dropped += static_cast<int>(held.size());
      held.clear();
    }
  }
  if (dropped > 0) ++version_;
  return dropped;
}

const std::vector<PeerPlan>& PlanStore::Plans(double now_s) {
  DropStale(now_s);
  if (flat_version_ != version_) {
    // Element by element, so that the copies reuse the last flattening's storage.
    size_t n = 0;
    for (const auto& held : by_source_) n += held.size();
    flat_.resize(n);
    size_t i = 0;
    for (const auto& held : by_source_)
      for (const PeerPlan& p : held) flat_[i++] = p;
    flat_version_ = version_;
  }
  return flat_;
}

std::vector<const PeerPlan*> PlanStore::Latest(double now_s) {
  DropStale(now_s);
  std::vector<const PeerPlan*> out;
  for (const auto& held : by_source_)
    if (!held.empty() && !(now_s - held.back().generation_time_s > fresh_s_ + kEps)) out.push_back(&held.back());
  return out;
}

const PeerPlan* PlanStore::NewestFrom(int source) const {
  if (source < 0 || source >= static_cast<int>(by_source_.size())) return nullptr;
  const auto& held = by_source_[static_cast<size_t>(source)];
  return held.empty() ? nullptr : &held.back();
}

int PlanStore::size() const {
  int n = 0;
  for (const auto& held : by_source_) n += static_cast<int>(held.size());
  return n;
}

}  // namespace dexplore
