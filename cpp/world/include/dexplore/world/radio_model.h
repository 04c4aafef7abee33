#pragma once
/// @file radio_model.h
/// How broadcasts travel between robots in the simulated world: who receives
/// each one, which copies are lost and how long each takes. The Episode
/// routes every broadcast through one Radio, the one `radio.model` names
/// (MakeRadio): LineOfSightRadio ("disk", the default) or IndoorWifiRadio.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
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

/// One directed link's memory across copies (sender -> receiver). The
/// receiver keeps one per sender and only its thread touches them, so Fate()
/// may run for several receivers at once.
struct LinkState {
  bool bad = false;  ///< Gilbert-Elliott: the link is in its bad (bursty) state
  /// The link budget last computed and where for: the copies of one step share it.
  const OccupancyGrid* budget_truth = nullptr;
  Eigen::Vector2d budget_from = Eigen::Vector2d::Zero(), budget_to = Eigen::Vector2d::Zero();
  double budget_loss = 1.0;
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
  /// The fate of the copy of a `kind` broadcast from `sender` to `receiver`
  /// (bodies at `positions`, as Route saw them). `link` is the directed
  /// link's state and `rng` the receiver's own stream (one thread per
  /// receiver at a time).
  virtual CopyFate Fate(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
                        int receiver, RadioKind kind, LinkState& link, Rng& rng) const = 0;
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
  CopyFate Fate(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender, int receiver,
                RadioKind kind, LinkState& link, Rng& rng) const override;

 private:
  RadioParams params_;
  bool global_plans_, global_maps_;
};

/// Indoor Wi-Fi (radio.model = "wifi"): a link is routed while its loss from
/// the link budget (WifiLinkBudget: log-distance path loss plus the walls on
/// the straight ray, SNR, logistic loss) is below params.wifi_cutoff_loss and
/// it is within wifi_max_range_m; radio.range_m does not apply. A copy is lost
/// with 1 - (1 - link loss)(1 - params.loss)(1 - burst loss), where the burst
/// loss is wifi_burst_loss while the link's Gilbert-Elliott chain is bad
/// (bursts on: wifi_burst_start > 0; the chain steps once per copy, after its
/// loss draw). Draws per copy: one, two with bursts on. The method's global
/// kinds reach everyone and are lost only with params.loss, as on the disk.
class IndoorWifiRadio final : public Radio {
 public:
  /// @throws std::invalid_argument naming the bad "radio.*" parameter.
  IndoorWifiRadio(const RadioParams& params, bool global_plans, bool global_maps);
  void Route(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
             uint8_t* row) const override;
  bool Global(RadioKind kind) const override {
    return (kind == RadioKind::kPlan && global_plans_) || (kind == RadioKind::kMap && global_maps_);
  }
  bool Perfect() const override { return false; }  // every copy's loss depends on where the robots are
  CopyFate Fate(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender, int receiver,
                RadioKind kind, LinkState& link, Rng& rng) const override;
  const RadioParams& params() const { return params_; }
  bool bursts() const { return params_.wifi_burst_start > 0.0; }

 private:
  RadioParams params_;
  bool global_plans_, global_maps_;
};

/// The radio params.model names ("disk": LineOfSightRadio, "wifi":
/// IndoorWifiRadio) over the method's global kinds.
/// @throws std::invalid_argument for an unknown model or a bad parameter.
std::shared_ptr<const Radio> MakeRadio(const RadioParams& params, bool global_plans, bool global_maps);

}  // namespace dexplore
