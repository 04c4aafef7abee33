#include "dexplore/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dexplore {

Eigen::Vector2i GridGeometry::WorldToCell(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution)),
          static_cast<int>(std::floor((p.y() - origin.y()) / resolution))};
}

OccupancyGrid::OccupancyGrid(const GridGeometry& geometry, Cell fill) : geometry_(geometry) {
  if (geometry.width <= 0 || geometry.height <= 0)
    throw std::invalid_argument("grid size must be positive, got " + std::to_string(geometry.width) +
                                "x" + std::to_string(geometry.height) + " cells");
  if (!(geometry.resolution > 0.0) || !std::isfinite(geometry.resolution))
    throw std::invalid_argument("grid resolution must be a positive number of metres");
  cells_.assign(static_cast<size_t>(geometry.size()), static_cast<uint8_t>(fill));
  known_count_ = fill == Cell::kUnknown ? 0 : geometry.size();
}

int64_t OccupancyGrid::MergeFrom(const OccupancyGrid& peer) {
  if (!(peer.geometry_ == geometry_))
    throw std::invalid_argument("MergeFrom: peer map has a different geometry");
  int64_t gained = 0;
  uint8_t* own = cells_.data();
  const uint8_t* other = peer.cells_.data();
  const int n = size();
  for (int i = 0; i < n; ++i) {
    const uint8_t a = own[i], b = other[i];
    gained += (a == 0) & (b != 0);
    own[i] = a > b ? a : b;
  }
  known_count_ += gained;
  return gained;
}

int64_t OccupancyGrid::CountKnownIn(const std::vector<uint8_t>& mask) const {
  if (mask.size() != cells_.size()) throw std::invalid_argument("CountKnownIn: mask size differs");
  int64_t count = 0;
  for (size_t i = 0; i < cells_.size(); ++i) count += (mask[i] != 0) & (cells_[i] != 0);
  return count;
}

void OccupancyGrid::Assign(const std::vector<uint8_t>& cells) {
  if (cells.size() != cells_.size())
    throw std::invalid_argument("Assign: expected " + std::to_string(cells_.size()) + " cells, got " +
                                std::to_string(cells.size()));
  int64_t known = 0;
  for (uint8_t v : cells) {
    if (v > 2) throw std::invalid_argument("Assign: cell values must be 0 (unknown), 1 (free) or 2 (occupied)");
    known += v != 0;
  }
  cells_ = cells;
  known_count_ = known;
}

std::vector<uint8_t> InflateObstacles(const OccupancyGrid& grid, double radius_m) {
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m))
    throw std::invalid_argument("InflateObstacles: radius_m must be finite and >= 0 (metres), got " +
                                std::to_string(radius_m));
  const GridGeometry& g = grid.geometry();
  const size_t n = static_cast<size_t>(g.size()), width = static_cast<size_t>(g.width);
  std::vector<uint8_t> out(n, 0);
  const int r = static_cast<int>(std::floor(radius_m / g.resolution + 1e-9));
  // The disc's cells (dx, dy) with (dx^2 + dy^2) res^2 <= radius^2, as one span per row:
  // dx in [-half[dy + r], half[dy + r]], or none if half < 0 (the condition shrinks with |dx|).
  std::vector<int> half(static_cast<size_t>(2 * r + 1), -1);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = 0; dx <= r; ++dx)
      if ((dx * dx + dy * dy) * g.resolution * g.resolution <= radius_m * radius_m + 1e-12)
        half[static_cast<size_t>(dy + r)] = dx;
  // So the mask is, for each row offset dy, the occupied cells widened along their rows by
  // half[dy] and moved by dy rows, all OR-ed: whole-row byte operations, which vectorise
  // (stamping a disc around each occupied cell cost 25 instructions per cell of the map).
  std::vector<uint8_t> occupied(n), widened(n);
  const uint8_t* cells = grid.cells().data();
  for (size_t i = 0; i < n; ++i) occupied[i] = cells[i] == static_cast<uint8_t>(Cell::kOccupied);
  for (int w = 0; w <= r; ++w) {
    if (std::find(half.begin(), half.end(), w) == half.end()) continue;
    widened = occupied;
    for (size_t y = 0; y < static_cast<size_t>(g.height); ++y) {
      const uint8_t* src = occupied.data() + y * width;
      uint8_t* dst = widened.data() + y * width;
      for (size_t k = 1; k <= static_cast<size_t>(w) && k < width; ++k) {
        for (size_t x = 0; x + k < width; ++x) dst[x] |= src[x + k];
        for (size_t x = k; x < width; ++x) dst[x] |= src[x - k];
      }
    }
    for (int dy = -r; dy <= r; ++dy) {
      if (half[static_cast<size_t>(dy + r)] != w) continue;
      // Row y of the mask takes source row y - dy.
      const int y0 = std::max(0, dy), y1 = std::min(g.height, g.height + dy);
      for (int y = y0; y < y1; ++y) {
        const uint8_t* src = widened.data() + static_cast<size_t>(y - dy) * width;
        uint8_t* dst = out.data() + static_cast<size_t>(y) * width;
        for (size_t x = 0; x < width; ++x) dst[x] |= src[x];
      }
    }
  }
  return out;
}

}  // namespace dexplore
