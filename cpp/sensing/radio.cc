#include "dexplore/sensing/radio.h"

#include <algorithm>
#include <cmath>

#include "dexplore/map/grid_traversal.h"

namespace dexplore {

bool CanTalk(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             const RadioParams& params) {
  const GridGeometry& g = truth.geometry();
  if (!a.allFinite() || !b.allFinite() || !g.Contains(a) || !g.Contains(b)) return false;
  if (!((a - b).norm() <= params.range_m)) return false;
  return SegmentClear(g, a, b, [&truth](int index) { return truth.IsOccupied(index); });
}

int WallsCrossed(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, int max_walls) {
  const GridGeometry& g = truth.geometry();
  GridTraversal walk = GridTraversal::Segment(g, a, b);
  TraversedCell cell;
  int walls = 0;
  bool inside = false;  // the previous cell was occupied: the same wall goes on
  while (walk.Next(&cell)) {
    const bool occupied = g.InBounds(cell.x, cell.y) && truth.IsOccupied(g.Index(cell.x, cell.y));
    if (occupied && !inside && ++walls > max_walls) return walls;
    inside = occupied;
  }
  return walls;
}

double WifiLossAtSnr(double snr_db, const RadioParams& params) {
  // exp overflows to inf far above the threshold: the loss is then exactly 0.
  return 1.0 / (1.0 + std::exp((snr_db - params.wifi_snr_threshold_db) / params.wifi_snr_width_db));
}

WifiLink WifiLinkBudget(const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const RadioParams& params) {
  WifiLink link;
  const GridGeometry& g = truth.geometry();
  if (!a.allFinite() || !b.allFinite() || !g.Contains(a) || !g.Contains(b)) return link;
  link.distance_m = (a - b).norm();
  // The log-distance model holds from d0 on; nearer links lose what d0 does.
  const double d = std::max(link.distance_m, params.wifi_ref_distance_m);
  const double distance_loss_db =
      params.wifi_ref_loss_db + 10.0 * params.wifi_path_loss_exponent * std::log10(d / params.wifi_ref_distance_m);
  const double clear_snr_db = params.wifi_tx_power_dbm - distance_loss_db - params.wifi_noise_floor_dbm;
  // The SNR at which the loss reaches the cutoff: walls beyond what the margin
  // above it pays for cannot be routed, so the walk stops counting there.
  const double cutoff = params.wifi_cutoff_loss;
  const double cutoff_snr_db = params.wifi_snr_threshold_db + params.wifi_snr_width_db * std::log((1 - cutoff) / cutoff);
  const double margin_db = clear_snr_db - cutoff_snr_db;
  const bool in_reach = link.distance_m <= params.wifi_max_range_m && margin_db > 0.0;
  if (in_reach) {
    int max_walls = std::numeric_limits<int>::max() - 1;
    if (params.wifi_wall_loss_db > 0.0)
      max_walls = static_cast<int>(std::min(std::floor(margin_db / params.wifi_wall_loss_db), 1e9));
    link.walls = WallsCrossed(truth, a, b, max_walls);
  }
  link.path_loss_db = distance_loss_db + link.walls * params.wifi_wall_loss_db;
  link.snr_db = params.wifi_tx_power_dbm - link.path_loss_db - params.wifi_noise_floor_dbm;
  link.loss = WifiLossAtSnr(link.snr_db, params);
  link.routed = in_reach && link.loss < cutoff;
  return link;
}

}  // namespace dexplore
