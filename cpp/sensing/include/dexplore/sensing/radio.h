#pragma once
/// @file radio.h
/// The radio between robots: line of sight within range (the disk), and the
/// indoor Wi-Fi link budget.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "dexplore/common/param_list.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// The radio models of `radio.model`.
inline constexpr const char* kDiskRadio = "disk";
inline constexpr const char* kWifiRadio = "wifi";

struct RadioParams {
  double range_m = 15.0;  ///< maximum link distance of the disk model, metres
  double loss = 0.0;      ///< probability that one copy (one receiver) of a broadcast is lost
  double delay_s = 0.0;   ///< latency, seconds of sim time (0: at the receiver's next tick)
  std::string model = kDiskRadio;  ///< "disk" (line of sight within range_m) or "wifi" (IndoorWifiRadio)

  // The wifi model's link budget (docs/design.md, "The Wi-Fi radio", has the sources).
  double wifi_tx_power_dbm = 20.0;
  double wifi_ref_distance_m = 1.0;
  double wifi_ref_loss_db = 40.0;
  double wifi_path_loss_exponent = 3.0;
  double wifi_wall_loss_db = 5.0;
  double wifi_noise_floor_dbm = -90.0;
  double wifi_snr_threshold_db = 6.0;
  double wifi_snr_width_db = 1.0;
  double wifi_cutoff_loss = 0.99;
  double wifi_max_range_m = 200.0;
  // Gilbert-Elliott bursts per directed link (off while wifi_burst_start is 0).
  double wifi_burst_start = 0.0;
  double wifi_burst_end = 0.25;
  double wifi_burst_loss = 1.0;

  bool wifi() const { return model == kWifiRadio; }

  /// The member list (common/param_list.h); config group "radio".
  template <class V>
  static void Fields(V&& v) {
    v("model", &RadioParams::model, "",
      "radio model: disk = line of sight within range_m; wifi = indoor Wi-Fi link budget (log-distance path "
      "loss, walls on the straight ray, loss from SNR; range_m does not apply)",
      OneOf({kDiskRadio, kWifiRadio}, "disk or wifi"));
    v("range_m", &RadioParams::range_m, "metres", "maximum link distance (disk model)", Positive());
    v("loss", &RadioParams::loss, "probability",
      "probability that one copy of a broadcast (one receiver) is lost, drawn from a seeded stream per receiver "
      "(wifi: on top of the link's own loss)",
      InRange(0, 1, "[)"));
    v("delay_s", &RadioParams::delay_s, "seconds", "latency in sim time; 0 = at the receiver's next tick",
      AtLeast(0));
    v("wifi_tx_power_dbm", &RadioParams::wifi_tx_power_dbm, "dBm",
      "wifi: transmit power; 20 dBm = 100 mW, the 2.4 GHz EIRP limit of ETSI EN 300 328 and the order of a "
      "TurtleBot3's Raspberry Pi Wi-Fi",
      InRange(-30, 40));
    v("wifi_ref_distance_m", &RadioParams::wifi_ref_distance_m, "metres",
      "wifi: reference distance d0 of the log-distance path loss", Positive());
    v("wifi_ref_loss_db", &RadioParams::wifi_ref_loss_db, "dB",
      "wifi: path loss PL(d0) at the reference distance; 40 dB = free space (Friis) at 1 m and 2.4 GHz",
      InRange(0, 200));
    v("wifi_path_loss_exponent", &RadioParams::wifi_path_loss_exponent, "unitless",
      "wifi: n of PL(d) = PL(d0) + 10 n log10(d/d0); ~3 for offices (Rappaport, Wireless Communications, "
      "indoor propagation; ITU-R P.1238's N = 30 for offices at 2.4 GHz)",
      InRange(1, 6));
    v("wifi_wall_loss_db", &RadioParams::wifi_wall_loss_db, "dB",
      "wifi: attenuation per wall (run of occupied truth cells) on the straight ray; 3-6 dB per interior wall "
      "(Seidel & Rappaport 1992; ITU-R P.1238)",
      InRange(0, 100));
    v("wifi_noise_floor_dbm", &RadioParams::wifi_noise_floor_dbm, "dBm",
      "wifi: receiver noise floor; -90 dBm = thermal noise over 20 MHz (-101 dBm) plus a ~10 dB noise figure",
      InRange(-150, 0));
    v("wifi_snr_threshold_db", &RadioParams::wifi_snr_threshold_db, "dB",
      "wifi: SNR at which half the copies are lost, the logistic loss curve's centre (the lowest 802.11 rates "
      "need ~5-10 dB: 6 Mbit/s OFDM's -82 dBm sensitivity at 10 % packet error is 8 dB over a -90 dBm floor, "
      "where the default curve loses 12 %)",
      Finite());
    v("wifi_snr_width_db", &RadioParams::wifi_snr_width_db, "dB",
      "wifi: width of the logistic loss curve, loss = 1 / (1 + exp((SNR - threshold) / width)) (a model choice)",
      Positive());
    v("wifi_cutoff_loss", &RadioParams::wifi_cutoff_loss, "probability",
      "wifi: links whose loss from the SNR is at least this are not routed (no copy, no draw)",
      InRange(0, 1, "()"));
    v("wifi_max_range_m", &RadioParams::wifi_max_range_m, "metres",
      "wifi: hard cap on the link distance, only to bound the wall walk (the default budget loses half the "
      "copies at ~136 m and reaches the cutoff at ~193 m in the clear)",
      Positive());
    v("wifi_burst_start", &RadioParams::wifi_burst_start, "probability",
      "wifi: Gilbert-Elliott, per copy, probability that a link in the good state turns bad; 0 = no bursts",
      InRange(0, 1));
    v("wifi_burst_end", &RadioParams::wifi_burst_end, "probability",
      "wifi: Gilbert-Elliott, per copy, probability that a link in the bad state turns good (mean burst "
      "1 / this copies)",
      InRange(0, 1, "(]"));
    v("wifi_burst_loss", &RadioParams::wifi_burst_loss, "probability",
      "wifi: Gilbert-Elliott, loss probability of a copy while its link is bad (on top of the SNR's)",
      InRange(0, 1));
  }
};

/// One Wi-Fi link on the ground truth, by the straight ray (docs/design.md, "The Wi-Fi radio").
struct WifiLink {
  double distance_m = 0.0;
  /// Runs of consecutive occupied truth cells the segment crosses, counted
  /// only while the link could still be routed: 0 out of reach, at most one
  /// more than the link can take.
  int walls = 0;
  double path_loss_db = 0.0;  ///< PL(d0) + 10 n log10(max(d, d0) / d0) + walls x wall loss
  double snr_db = 0.0;        ///< transmit power - path loss - noise floor
  double loss = 1.0;          ///< probability that a copy is lost, from the SNR
  bool routed = false;        ///< on the grid, within wifi_max_range_m and loss < wifi_cutoff_loss
};

/// The walls (runs of consecutive occupied cells, GridTraversal::Segment
/// order, so a corner's side cells count) along a-b; stops counting once
/// there are more than `max_walls`. Cells off the grid count as free.
int WallsCrossed(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 int max_walls = std::numeric_limits<int>::max());

/// The loss probability of a copy at `snr_db`: the logistic of the params.
double WifiLossAtSnr(double snr_db, const RadioParams& params);

/// The link budget a -> b (symmetric). Points off the grid or not finite are not routed.
WifiLink WifiLinkBudget(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const RadioParams& params);

/// True iff |a - b| <= range and the straight segment a-b crosses no occupied
/// cell of `truth` (every cell the segment touches is checked, supercover).
/// Points outside the grid cannot talk.
bool CanTalk(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             const RadioParams& params);

/// True iff the straight segment a-b crosses no cell for which `blocked` is
/// true and stays on the grid (GridTraversal::Segment, endpoints included;
/// through an exact corner either side cell blocks). Shared by the radio and
/// by planners that test straight-line feasibility.
template <typename Blocked>
bool SegmentClear(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Blocked blocked);

}  // namespace dexplore

#include "dexplore/sensing/internal/segment_clear_inl.h"
