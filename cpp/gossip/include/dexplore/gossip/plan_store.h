#pragma once
/// @file plan_store.h
/// The peer plans one robot holds, under its method's storage rule.

#include <cstdint>
#include <vector>

#include "dexplore/common/peer_plan.h"

namespace dexplore {

/// Storage rule of a method.
enum class StoreMode {
  /// DMCE: the last `buffer_per_source` plans received from each peer, no expiry.
  kBufferPerSource,
  /// PPI / MH: only the most recent plan per source (by generation time, then
  /// sequence); plans older than fresh_s are dropped.
  kLatestPerSource,
};

/// What Offer() did with a plan.
enum class OfferResult {
  kNew,        ///< stored: newer than anything held from its source
  kDuplicate,  ///< same source and sequence as a held plan (already known)
  kOlder,      ///< older than the newest plan held from its source
  kStale,      ///< older than fresh_s (kLatestPerSource only)
  kOwn,        ///< the owner's own plan (echoed back by a relay), ignored
};

/// Plans held by robot `owner`, keyed by source. Deterministic: no hashing,
/// sources in id order.
class PlanStore {
 public:
  /// @throws std::invalid_argument if num_robots < 1, owner is outside the
  /// team, buffer_per_source < 1, or fresh_s < 0.
  PlanStore(int owner, int num_robots, StoreMode mode, int buffer_per_source = 10, double fresh_s = 5.0);

  /// Offers a received plan at `now_s` (seconds). The source id must be in
  /// [0, num_robots) (validated by the decoder); others are ignored as kOlder.
  OfferResult Offer(const PeerPlan& plan, double now_s);

  /// kLatestPerSource: drops plans older than fresh_s at `now_s`. Returns
  /// the number dropped. (kBufferPerSource never expires plans.)
  int DropStale(double now_s);

  /// Every plan held (after DropStale(now_s)): grouped by source in id order,
  /// oldest first within a source. The reference stays valid until the next
  /// non-const call.
  const std::vector<PeerPlan>& Plans(double now_s);

  /// The newest plan of every source, if it is at most fresh_s old at `now_s`
  /// (after DropStale(now_s)), in source order: what a robot may relay. A
  /// kBufferPerSource store keeps older plans for DMCE's replay, but never offers them here.
  std::vector<const PeerPlan*> Latest(double now_s);

  /// The newest plan held from `source`, or null.
  const PeerPlan* NewestFrom(int source) const;

  int owner() const { return owner_; }
  StoreMode mode() const { return mode_; }
  double fresh_s() const { return fresh_s_; }
  /// Total plans held.
  int size() const;
  /// Increases whenever the held set changes.
  int64_t version() const { return version_; }

 private:
  int owner_;
  StoreMode mode_;
  int capacity_;
  double fresh_s_;
  std::vector<std::vector<PeerPlan>> by_source_;  // oldest first
  std::vector<PeerPlan> flat_;
  int64_t version_ = 0;
  int64_t flat_version_ = -1;
};

}  // namespace dexplore
