#pragma once
/// @file grid_traversal.h
/// The one walk over the grid cells a ray or a segment crosses (supercover,
/// after Amanatides & Woo). The lidar and the MCTS rollout sensor build their
/// ray tables with it; range-scan insertion, segment clearance (radio, MCTS
/// feasibility) and RRT edge checks run it. docs/design.md section 1, "Grid
/// traversal".
///
/// Corner rule. Where the ray passes exactly through a cell corner (its x and
/// y boundary crossings lie within kCornerTolerance cells of each other), it
/// touches both side cells of that corner and then enters the diagonal cell.
/// The walk yields the side cell across the x boundary first, then the one
/// across the y boundary, then the diagonal cell, all entered at the corner.
/// A user that stops at the first blocking cell therefore treats a ray
/// through a corner as blocked if EITHER side cell blocks: a beam never slips
/// between two cells that touch at a corner, nor grazes past one. This is the
/// lidar's rule, so whatever the simulator counts as observed is what every
/// other user of a ray sees.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// How the walk got into a cell.
enum class CellEntry : uint8_t {
  kStart,       ///< the cell containing the ray's origin
  kEdge,        ///< across one cell edge
  kCornerSide,  ///< touched at a corner the ray passes exactly through (enter == exit)
  kDiagonal,    ///< through that corner, after both its side cells
};

/// One cell of a walk. Distances are values of the ray parameter (see
/// GridTraversal): metres for Ray() and Segment().
struct TraversedCell {
  int x = 0;           ///< cell column; may lie outside the grid
  int y = 0;           ///< cell row; may lie outside the grid
  double enter = 0.0;  ///< where the ray enters the cell (0 for the start cell)
  double exit = 0.0;   ///< where it leaves it, whether or not that is beyond the walk's end
  CellEntry entry = CellEntry::kStart;

  /// True for the cells of a step through an exact corner: its two side cells and the diagonal cell.
  bool corner() const { return entry == CellEntry::kCornerSide || entry == CellEntry::kDiagonal; }
};

/// A walk along a ray over grid cells, one cell per Next(), in order of entry
/// distance (non-decreasing). Cell (i, j) covers [i, i + 1) x [j, j + 1) in
/// cell coordinates, so a ray starting exactly on a boundary starts in the
/// cell above/right of it and, heading down/left, enters the neighbour at 0.
/// Cells entered at up to the walk's end (plus the corner tolerance) are
/// yielded, so a segment ending exactly on a cell boundary includes the cell
/// beyond it, which contains the end point. Bounds are the user's business.
/// Everything is inline: the walk is on the hot paths of its users.
class GridTraversal {
 public:
  /// Two boundary crossings closer than this, in cell lengths along the ray,
  /// are one exact corner. Near a corner the crossings are recomputed from
  /// their counts (one rounding, a few 1e-12 cells at 30000 cells from the
  /// origin), so the tolerance absorbs rounding and nothing more.
  static constexpr double kCornerTolerance = 1e-9;

  /// A walk in cell coordinates: the ray is origin + t * direction for t in
  /// [0, max_t]; `direction` is in cells per unit of t (its length sets the
  /// unit of every distance the walk reports). A zero direction yields only
  /// the start cell. An origin that is not finite or lies beyond 1e9 cells,
  /// or a NaN max_t, yields nothing.
  GridTraversal(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, double max_t);

  /// The ray from `origin` (metres, map frame) at `angle` (radians, CCW from
  /// the x axis) for `length` metres; distances in metres.
  static GridTraversal Ray(const GridGeometry& g, const Eigen::Vector2d& origin, double angle, double length);

  /// The segment a -> b (metres); distances in metres from a, up to |b - a|.
  /// If a == b only a's cell is yielded; a non-finite point yields nothing.
  static GridTraversal Segment(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

  /// Writes the next cell and returns true, or returns false once the walk
  /// has passed its end. The first call yields the start cell.
  bool Next(TraversedCell* cell);

 private:
  enum class Phase : uint8_t { kStart, kWalk, kSecondSide, kDiagonal, kDone };

  // Crossings closer than this (cells) are recomputed exactly before the
  // step is decided: running sums drift by less over 30000-cell walks.
  static constexpr double kRecomputeBelow = 1e-5;

  // `speed` = |direction|, when the caller knows it without a square root.
  GridTraversal(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, double speed, double max_t);

  bool NextSpecial(TraversedCell* cell);               // the start cell, corners and the end
  bool StepAcrossEdge(TraversedCell* cell, double t);  // the common step

  int x_ = 0, y_ = 0;              // the current cell (before a corner: the cell the corner is left from)
  int start_x_ = 0, start_y_ = 0;  // the start cell
  int step_x_ = 0, step_y_ = 0;    // -1, 0 or +1 per axis
  double next_x_ = 0.0, next_y_ = 0.0;    // t of the next x / y boundary crossing (running sums)
  double first_x_ = 0.0, first_y_ = 0.0;  // t of the first x / y boundary crossing
  double delta_x_ = 0.0, delta_y_ = 0.0;  // t between two x / y boundary crossings
  double end_t_ = 0.0;             // last t at which a cell may be entered
  // end_t_ while walking, else -infinity, which sends Next() to NextSpecial().
  double walk_end_t_ = -std::numeric_limits<double>::infinity();
  double corner_eps_ = 0.0;        // kCornerTolerance in units of t
  double recompute_eps_ = 0.0;     // kRecomputeBelow in units of t
  double corner_t_ = 0.0;          // t of the corner being passed
  Phase phase_ = Phase::kDone;
};

inline GridTraversal::GridTraversal(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, double max_t)
    : GridTraversal(origin, direction, direction.norm(), max_t) {}

inline GridTraversal::GridTraversal(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, double speed,
                                    double max_t) {
  const double inf = std::numeric_limits<double>::infinity();
  walk_end_t_ = -inf;
  constexpr double kMaxCoordinate = 1e9;  // keeps every cell index an int
  if (!(std::abs(origin.x()) < kMaxCoordinate && std::abs(origin.y()) < kMaxCoordinate)) return;  // also NaN
  if (std::isnan(max_t)) return;
  x_ = start_x_ = static_cast<int>(std::floor(origin.x()));
  y_ = start_y_ = static_cast<int>(std::floor(origin.y()));
  const double dx = direction.x(), dy = direction.y();
  step_x_ = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
  step_y_ = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
  delta_x_ = step_x_ != 0 ? 1.0 / std::abs(dx) : inf;
  delta_y_ = step_y_ != 0 ? 1.0 / std::abs(dy) : inf;
  first_x_ = step_x_ > 0 ? (x_ + 1 - origin.x()) * delta_x_ : (step_x_ < 0 ? (origin.x() - x_) * delta_x_ : inf);
  first_y_ = step_y_ > 0 ? (y_ + 1 - origin.y()) * delta_y_ : (step_y_ < 0 ? (origin.y() - y_) * delta_y_ : inf);
  next_x_ = first_x_;
  next_y_ = first_y_;
  const double units_per_cell = speed > 0.0 ? 1.0 / speed : 0.0;  // t per cell length along the ray
  corner_eps_ = kCornerTolerance * units_per_cell;
  recompute_eps_ = kRecomputeBelow * units_per_cell;
  end_t_ = max_t + corner_eps_;
  phase_ = Phase::kStart;
}

inline GridTraversal GridTraversal::Ray(const GridGeometry& g, const Eigen::Vector2d& origin, double angle,
                                        double length) {
  const Eigen::Vector2d start = (origin - g.origin) / g.resolution;
  const Eigen::Vector2d direction = Eigen::Vector2d(std::cos(angle), std::sin(angle)) / g.resolution;
  return GridTraversal(start, direction, 1.0 / g.resolution, length);
}

inline GridTraversal GridTraversal::Segment(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d start = (a - g.origin) / g.resolution;
  const Eigen::Vector2d offset = b - a;
  const double length = offset.norm();
  if (!(length > 0.0 && length < std::numeric_limits<double>::infinity()))  // a == b, or not finite
    return GridTraversal(start, Eigen::Vector2d::Zero(), 0.0, length == 0.0 ? 0.0 : std::nan(""));
  return GridTraversal(start, offset / (length * g.resolution), 1.0 / g.resolution, length);
}

inline bool GridTraversal::Next(TraversedCell* cell) {
  // The common case in as few instructions as the walk allows: nowhere near a
  // corner, walking, and the nearer crossing within the end.
  if (!(std::abs(next_x_ - next_y_) < recompute_eps_)) {
    if (next_x_ < next_y_) {
      if (next_x_ <= walk_end_t_) return StepAcrossEdge(cell, next_x_);
    } else if (next_y_ <= walk_end_t_) {
      return StepAcrossEdge(cell, next_y_);
    }
  }
  return NextSpecial(cell);
}

inline bool GridTraversal::StepAcrossEdge(TraversedCell* cell, double t) {
  if (next_x_ < next_y_) {
    x_ += step_x_;
    next_x_ += delta_x_;
  } else {
    y_ += step_y_;
    next_y_ += delta_y_;
  }
  *cell = {x_, y_, t, std::min(next_x_, next_y_), CellEntry::kEdge};
  return true;
}

inline bool GridTraversal::NextSpecial(TraversedCell* cell) {
  const double inf = std::numeric_limits<double>::infinity();
  switch (phase_) {
    case Phase::kWalk:
      break;
    case Phase::kStart:
      phase_ = Phase::kWalk;
      walk_end_t_ = end_t_;
      *cell = {x_, y_, 0.0, std::min(next_x_, next_y_), CellEntry::kStart};
      return true;
    case Phase::kSecondSide:
      phase_ = Phase::kDiagonal;
      *cell = {x_, y_ + step_y_, corner_t_, corner_t_, CellEntry::kCornerSide};
      return true;
    case Phase::kDiagonal:
      phase_ = Phase::kWalk;
      walk_end_t_ = end_t_;
      x_ += step_x_;
      y_ += step_y_;
      next_x_ += delta_x_;
      next_y_ += delta_y_;
      *cell = {x_, y_, corner_t_, std::min(next_x_, next_y_), CellEntry::kDiagonal};
      return true;
    case Phase::kDone:
      return false;
  }
  if (std::abs(next_x_ - next_y_) < recompute_eps_) {
    // Near a corner: crossing k lies at first + k * delta; the running sums
    // could have drifted across the tolerance on a long walk.
    next_x_ = first_x_ + std::abs(x_ - start_x_) * delta_x_;
    next_y_ = first_y_ + std::abs(y_ - start_y_) * delta_y_;
  }
  const double t = std::min(next_x_, next_y_);
  if (!(t <= end_t_)) {  // also stops a walk with no crossing at all (t infinite)
    phase_ = Phase::kDone;
    walk_end_t_ = -inf;
    return false;
  }
  if (!(std::abs(next_x_ - next_y_) < corner_eps_)) return StepAcrossEdge(cell, t);
  // Exactly through a corner: the x side now, the y side and the diagonal next.
  corner_t_ = t;
  phase_ = Phase::kSecondSide;
  walk_end_t_ = -inf;
  *cell = {x_ + step_x_, y_, t, t, CellEntry::kCornerSide};
  return true;
}

}  // namespace dexplore
