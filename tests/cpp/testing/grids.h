#pragma once
/// @file grids.h
/// Grids for C++ tests: geometries, grids drawn as ASCII pictures, random
/// truths and standard layouts. Header-only; every test executable can
/// include "testing/grids.h".

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {
namespace fixtures {

/// A width x height geometry of `resolution` metres with its lower-left corner at `origin`.
inline GridGeometry Geometry(int width, int height, double resolution = 1.0,
                             const Eigen::Vector2d& origin = Eigen::Vector2d::Zero()) {
  GridGeometry g;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.origin = origin;
  return g;
}

/// The state a picture character stands for: '.' free, '#' occupied, '?' unknown.
inline Cell CellOf(char ch) {
  switch (ch) {
    case '.': return Cell::kFree;
    case '#': return Cell::kOccupied;
    case '?': return Cell::kUnknown;
    default: throw std::invalid_argument(std::string("grid picture: unknown character '") + ch + "'");
  }
}

inline char CharOf(Cell cell) { return cell == Cell::kFree ? '.' : (cell == Cell::kOccupied ? '#' : '?'); }

/// A grid drawn as it looks on screen: rows top (largest y) to bottom, so
/// {"#..", ".#."} has cell (0, 1) and cell (1, 0) occupied.
/// @throws std::invalid_argument for an empty picture, ragged rows or unknown characters.
inline OccupancyGrid FromAscii(const std::vector<std::string>& rows, double resolution = 1.0,
                               const Eigen::Vector2d& origin = Eigen::Vector2d::Zero()) {
  if (rows.empty() || rows[0].empty()) throw std::invalid_argument("grid picture: empty");
  const GridGeometry g = Geometry(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), resolution, origin);
  OccupancyGrid grid(g);
  for (int r = 0; r < g.height; ++r) {
    const std::string& row = rows[static_cast<size_t>(r)];
    if (static_cast<int>(row.size()) != g.width) throw std::invalid_argument("grid picture: ragged rows");
    for (int x = 0; x < g.width; ++x) grid.Set(g.Index(x, g.height - 1 - r), CellOf(row[static_cast<size_t>(x)]));
  }
  return grid;
}

/// The picture of a grid (FromAscii's inverse), one row per line, for failure messages.
inline std::string ToAscii(const OccupancyGrid& grid) {
  std::string out;
  for (int y = grid.height() - 1; y >= 0; --y) {
    for (int x = 0; x < grid.width(); ++x) out += CharOf(grid.at(x, y));
    out += '\n';
  }
  return out;
}

/// Free everywhere except cells occupied independently with probability `p_occupied`.
inline OccupancyGrid RandomGrid(const GridGeometry& g, double p_occupied, Rng& rng) {
  OccupancyGrid grid(g, Cell::kFree);
  for (int i = 0; i < g.size(); ++i)
    if (rng.Uniform() < p_occupied) grid.Set(i, Cell::kOccupied);
  return grid;
}

/// A box: the outermost ring of cells occupied, every other cell `inside`.
inline OccupancyGrid WalledBox(const GridGeometry& g, Cell inside = Cell::kFree) {
  OccupancyGrid grid(g, inside);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1) grid.Set(g.Index(x, y), Cell::kOccupied);
  return grid;
}

/// The same grid with every unknown cell set to `value`.
inline OccupancyGrid FillUnknown(OccupancyGrid grid, Cell value) {
  for (int i = 0; i < grid.size(); ++i)
    if (!grid.IsKnown(i)) grid.Set(i, value);
  return grid;
}

}  // namespace fixtures
}  // namespace dexplore
