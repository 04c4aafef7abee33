#pragma once
/// @file radio_model.h
/// How broadcasts travel between robots in the simulated world: who receives
/// each one, which copies are lost and how long each takes. The Episode
/// routes every broadcast through one Radio; LineOfSightRadio is the default.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/gossip/messages.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/sensing/radio.h"

namespace dexplore {

/// What happens to one copy of a broadcast (the copy to one receiver).
struct CopyFate {
  bool lost = false;
  double delay_s = 0.0;  ///< sim seconds after the sending tick; <= 0: at the receiver's next tick
};

class Radio {
 public:
  virtual ~Radio() = default;
  /// Who hears `sender`'s (non-global) broadcasts now: row[j] = 1 iff robot j
  /// does, row[sender] = 0. Runs for several senders at once on the episode's
  /// threads: it may only read shared state.
  virtual void Route(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
                     uint8_t* row) const = 0;
  /// True iff a broadcast of `kind` reaches every robot, in range or not.
  virtual bool Global(RadioKind kind) const = 0;
  /// True iff no copy is ever lost or delayed: the episode then never asks
  /// Fate() (so a perfect radio draws no random number).
  virtual bool Perfect() const = 0;
  /// The fate of the copy of a `kind` broadcast from `sender` to `receiver`.
  /// `rng` is the receiver's own stream (one thread per receiver at a time).
  virtual CopyFate Fate(int sender, int receiver, RadioKind kind, Rng& rng) const = 0;
};

/// Line of sight within range (CanTalk), or everyone for the method's global
/// kinds; each copy lost with probability params.loss and delayed by
/// params.delay_s.
class LineOfSightRadio final : public Radio {
 public:
  LineOfSightRadio(const RadioParams& params, bool global_plans, bool global_maps)
      : params_(params), global_plans_(global_plans), global_maps_(global_maps) {}
  void Route(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
             uint8_t* row) const override;
  bool Global(RadioKind kind) const override {
    return (kind == RadioKind::kPlan && global_plans_) || (kind == RadioKind::kMap && global_maps_);
  }
  bool Perfect() const override { return params_.loss <= 0.0 && params_.delay_s <= 0.0; }
  CopyFate Fate(int sender, int receiver, RadioKind kind, Rng& rng) const override;

 private:
  RadioParams params_;
  bool global_plans_, global_maps_;
};

}  // namespace dexplore
