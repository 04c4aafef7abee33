#pragma once
/// @file occupancy_grid.h
/// Dense ternary occupancy grid: the ground truth and every robot's belief map.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace dexplore {

/// Cell states, ordered so that merging two truthful observations is max():
/// unknown < free < occupied (a known cell never returns to unknown and a
/// cell seen occupied is never cleared by a merge).
enum class Cell : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Geometry of a grid. Frame: x right, y up, metres. Cell (0, 0) is the
/// lower-left cell; its lower-left corner is `origin`. Cell (ix, iy) has
/// linear index iy * width + ix.
struct GridGeometry {
  int width = 0;            ///< cells along x
  int height = 0;           ///< cells along y
  double resolution = 0.5;  ///< cell side, metres
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< lower-left corner, metres

  int size() const { return width * height; }
  int Index(int ix, int iy) const { return iy * width + ix; }
  bool InBounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  /// Cell containing a point (may be out of bounds).
  Eigen::Vector2i WorldToCell(const Eigen::Vector2d& p) const;
  /// Centre of a cell, metres.
  Eigen::Vector2d CellCenter(int ix, int iy) const {
    return {origin.x() + (ix + 0.5) * resolution, origin.y() + (iy + 0.5) * resolution};
  }
  Eigen::Vector2d CellCenter(int index) const { return CellCenter(index % width, index / width); }
  /// True iff the point lies inside the grid's extent. (In doubles: casting a
  /// far-away or NaN coordinate to int is undefined.)
  bool Contains(const Eigen::Vector2d& p) const {
    const double fx = (p.x() - origin.x()) / resolution, fy = (p.y() - origin.y()) / resolution;
    return fx >= 0.0 && fy >= 0.0 && fx < width && fy < height;
  }
  bool operator==(const GridGeometry& o) const {
    return width == o.width && height == o.height && resolution == o.resolution && origin == o.origin;
  }
};

/// A dense grid of Cell values with the known-cell count kept incrementally.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// @throws std::invalid_argument for non-positive sizes or resolution.
  explicit OccupancyGrid(const GridGeometry& geometry, Cell fill = Cell::kUnknown);

  const GridGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  int size() const { return geometry_.size(); }
  double resolution() const { return geometry_.resolution; }

  Cell at(int index) const { return static_cast<Cell>(cells_[index]); }
  Cell at(int ix, int iy) const { return at(geometry_.Index(ix, iy)); }
  bool IsOccupied(int index) const { return cells_[index] == static_cast<uint8_t>(Cell::kOccupied); }
  bool IsKnown(int index) const { return cells_[index] != 0; }

  /// Overwrites a cell (ground-truth construction, tests).
  void Set(int index, Cell value) {
    known_count_ += (value != Cell::kUnknown) - (cells_[index] != 0);
    cells_[index] = static_cast<uint8_t>(value);
  }
  /// Conservative update from a truthful observation: keeps the larger state.
  /// Returns true if the cell was unknown before.
  bool Observe(int index, Cell value) {
    const uint8_t v = static_cast<uint8_t>(value);
    const uint8_t old = cells_[index];
    if (v > old) {
      cells_[index] = v;
      known_count_ += (old == 0);
      return old == 0;
    }
    return false;
  }

  /// Observe() over many cells in one hot loop: `observe(cells)` gets the cells, may only raise
  /// them as Observe() does, and returns how many it raised from unknown (the known count adds it).
  /// Through a pointer of its own, the loop can keep the grid's fields in registers.
  template <typename ObserveFn>
  void ObserveAll(ObserveFn&& observe) {
    known_count_ += observe(cells_.data());
  }

  /// Merges a peer's belief of the same geometry (unknown takes the peer's
  /// value; the peer's occupied overrides free). Returns cells newly known.
  /// @throws std::invalid_argument if the geometries differ.
  int64_t MergeFrom(const OccupancyGrid& peer);

  int64_t known_count() const { return known_count_; }
  /// Known fraction of all cells, V(M) = 1 - H_rel(M) of docs/design.md.
  double known_fraction() const { return size() > 0 ? double(known_count_) / size() : 0.0; }
  /// Number of cells in `mask` (nonzero entries) that are known here.
  int64_t CountKnownIn(const std::vector<uint8_t>& mask) const;

  const std::vector<uint8_t>& cells() const { return cells_; }
  /// Replaces all cells (values 0/1/2) and recounts.
  /// @throws std::invalid_argument on wrong size or a value > 2.
  void Assign(const std::vector<uint8_t>& cells);

 private:
  GridGeometry geometry_;
  std::vector<uint8_t> cells_;
  int64_t known_count_ = 0;
};

/// Obstacle inflation: 1 for every cell within `radius_m` (centre to centre)
/// of an occupied cell, else 0. Unknown cells are not obstacles.
std::vector<uint8_t> InflateObstacles(const OccupancyGrid& grid, double radius_m);

}  // namespace dexplore
