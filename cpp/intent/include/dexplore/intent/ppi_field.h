#pragma once
/// @file ppi_field.h
/// Probabilistic Peer Intent (docs/design.md section 2): peers' communicated
/// trajectories as a continuous spatial field P(x) in [0, 1], used to penalise
/// candidate trajectories that run through where peers intend to go.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "dexplore/common/param_list.h"
#include "dexplore/common/peer_plan.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Parameters of the PPI field and penalty (defaults of docs/design.md section 2).
struct PpiParams {
  bool enabled = false;         ///< apply R = IG - lambda_ppi * C in MCTS rollouts
  double lambda_ppi = 1.0;      ///< weight of the exposure penalty (known-fraction units per unit exposure)
  double sigma_m = 1.0;         ///< Gaussian width sigma, metres
  double lambda_s = 0.02;       ///< future-step decay: weight exp(-lambda_s * k) for segment k (1/segment)
  double spacing_m = 0.10;      ///< interpolation spacing dp along each plan, metres
  double fresh_s = 5.0;         ///< plans older than this (T_c) are ignored, seconds
  double truncate_sigmas = 3.5; ///< rasterisation cut-off radius, in sigmas (error <= exp(-t^2/2))
  /// Support from the plan's start too: the segment from the peer's position at
  /// generation (waypoint 0) to its first future waypoint. false: the seed's
  /// rule, support points between *future* waypoints only.
  bool from_start = false;
  /// Rollout steps C sums P over: "trajectory" = every simulated step after the
  /// root (the descent, the new node and the random rollout: the steps IG is
  /// measured over, as in DMCE), "rollout" = only the random steps after the new node.
  std::string exposure_steps = "trajectory";

  /// The member list (common/param_list.h); config group "ppi". `enabled` is
  /// not listed: the method sets it (bound on its own for Python).
  template <class V>
  static void Fields(V&& v) {
    v("lambda_ppi", &PpiParams::lambda_ppi, "known fraction per unit exposure", "R = IG - lambda_ppi * C",
      AtLeast(0));
    v("sigma_m", &PpiParams::sigma_m, "metres", "Gaussian width sigma", Positive());
    v("lambda_s", &PpiParams::lambda_s, "per segment", "future-step decay exp(-lambda_s k)", AtLeast(0));
    v("spacing_m", &PpiParams::spacing_m, "metres", "interpolation spacing dp along plans", Positive());
    v("fresh_s", &PpiParams::fresh_s, "seconds", "plans older than this (T_c) are ignored", AtLeast(0));
    v("truncate_sigmas", &PpiParams::truncate_sigmas, "sigmas", "rasterisation cut-off radius", InRange(1, 10));
    v("from_start", &PpiParams::from_start, "bool",
      "support also from the peer's start position (false: future waypoints only, the seed)", Any());
    v("exposure_steps", &PpiParams::exposure_steps, "",
      "C sums P over: trajectory (every simulated step after the root, as IG) or rollout (the random steps only)",
      OneOf({"trajectory", "rollout"}, "trajectory or rollout"));
  }
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const { ValidateFields(*this, "ppi"); }
};

/// One interpolated point of a plan: position and the index k of the segment
/// (waypoints k, k+1) it lies on.
struct PpiSupportPoint {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();  ///< metres
  int segment = 0;                               ///< k >= 0
};

/// Support points of one trajectory: each segment k (waypoints k -> k+1) is
/// sampled at arc lengths 0, dp, 2 dp, ... below its length; the final
/// waypoint closes the last segment. A single waypoint gives one point, k = 0.
/// With `from_start` false, waypoint 0 (the peer's position when it planned)
/// is left out: the points lie between future waypoints 1, 2, ... and keep
/// their segment index k (a plan of its start alone has none). Appends to `out`.
void PlanSupportPoints(const std::vector<Eigen::Vector2d>& waypoints, double spacing_m,
                       std::vector<PpiSupportPoint>* out, bool from_start = true);

/// The plans the field uses: for every source other than `self_id`, its most
/// recent plan (by generation time, then sequence) if that plan's age at
/// `now_s` is at most `fresh_s`. Returned sorted by source id.
std::vector<const PeerPlan*> FreshestPeerPlans(const std::vector<PeerPlan>& plans, int self_id, double now_s,
                                               double fresh_s);

/// Direct evaluation of P(x) = max over fresh peer plans and their support
/// points q of exp(-lambda_s k) exp(-|x - q|^2 / (2 sigma^2)); 0 without plans.
/// Reference implementation (O(points)); PpiField is the fast one.
double EvaluatePpi(const std::vector<PeerPlan>& plans, int self_id, double now_s, const PpiParams& params,
                   const Eigen::Vector2d& x);

/// P rasterised at the cell centres of a grid, for O(1) lookups in rollouts.
/// The Gaussian is truncated at truncate_sigmas * sigma, so a raster value is
/// never above the exact one and at most exp(-truncate_sigmas^2 / 2) below.
/// The raster is filled lazily, cell by cell at its first lookup after a
/// Build, from the segments listed for its tile of kTileCells x kTileCells
/// cells: rollouts look at a few cells near their robot, so with many peers
/// a Build costs O(segments) and a lookup O(segments near it), instead of
/// the whole map; every value equals the eager raster's.
class PpiField {
 public:
  /// @throws std::invalid_argument if params are invalid.
  explicit PpiField(const PpiParams& params = {});

  /// Recomputes the field over `geometry` from the fresh peer plans (see
  /// FreshestPeerPlans). Returns the number of plans used.
  int Build(const GridGeometry& geometry, const std::vector<PeerPlan>& plans, int self_id, double now_s);

  static constexpr int kTileCells = 16;

  /// P at the cell containing `p` (metres); 0 outside the grid or if empty.
  float At(const Eigen::Vector2d& p) const {
    if (plans_used_ == 0) return 0.0f;
    const double fx = (p.x() - geometry_.origin.x()) / geometry_.resolution;
    const double fy = (p.y() - geometry_.origin.y()) / geometry_.resolution;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return 0.0f;
    return Cell(static_cast<int>(fx), static_cast<int>(fy));
  }
  /// P at a cell index of the geometry (0 if empty).
  float AtIndex(int index) const {
    return plans_used_ ? Cell(index % geometry_.width, index / geometry_.width) : 0.0f;
  }

  const PpiParams& params() const { return params_; }
  const GridGeometry& geometry() const { return geometry_; }
  /// One value per cell (row-major from the lower-left cell), empty before Build; fills every tile.
  const std::vector<float>& values() const;
  int plans_used() const { return plans_used_; }
  /// Cells computed since the last Build (for benchmarks and tests).
  int cells_filled() const { return cells_filled_; }

 private:
  struct Segment {
    Eigen::Vector2d a, u;  // start and unit direction (u = 0 for a single point)
    double dp;
    int count;             // support points on it
    double weight;         // exp(-lambda_s k)
    int x0, x1, y0, y1;    // cells within the cut-off radius (inclusive)
  };
  float Cell(int x, int y) const {
    const size_t i = static_cast<size_t>(y) * static_cast<size_t>(geometry_.width) + static_cast<size_t>(x);
    if (cell_built_[i] != epoch_) FillCell(x, y);
    return values_[i];
  }
  void FillCell(int x, int y) const;

  PpiParams params_;
  GridGeometry geometry_;
  int plans_used_ = 0;
  std::vector<Segment> segments_;
  int tiles_x_ = 0, tiles_y_ = 0;
  // Per tile t: the segments that reach into it, in order, are tile_ids_[tile_begin_[t] .. tile_begin_[t + 1]).
  std::vector<int32_t> tile_begin_, tile_ids_, fill_;
  // The lazily filled raster (logically const: every value is determined by the last Build).
  mutable std::vector<float> values_;
  mutable std::vector<uint32_t> cell_built_;  // == epoch_: the cell holds this Build's value
  mutable int cells_filled_ = 0;
  uint32_t epoch_ = 0;
};

/// Exposure C = sum of P over trajectory positions (metres).
double Exposure(const PpiField& field, const std::vector<Eigen::Vector2d>& positions);

}  // namespace dexplore
