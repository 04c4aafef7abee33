#include "dexplore/navigation/frontiers.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "field_search.h"

namespace dexplore {

namespace {
using field_search::kDx;
using field_search::kDy;

uint64_t Load8(const uint8_t* p) {
  uint64_t word;
  std::memcpy(&word, p, sizeof word);
  return word;
}

// Whether any of the eight bytes equals `value` (the classic zero-byte test on word ^ value).
bool HasByte(uint64_t word, uint8_t value) {
  const uint64_t x = word ^ (0x0101010101010101ull * value);
  return ((x - 0x0101010101010101ull) & ~x & 0x8080808080808080ull) != 0;
}
}  // namespace

std::vector<int> FindFrontierCells(const OccupancyGrid& belief) {
  std::vector<int> out;
  const int w = belief.width();
  const int h = belief.height();
  const uint8_t* cells = belief.cells().data();
  constexpr uint8_t kFreeValue = static_cast<uint8_t>(Cell::kFree);
  constexpr uint8_t kUnknownValue = static_cast<uint8_t>(Cell::kUnknown);
  // A cell at the border: only its neighbours inside the grid count.
  auto border_cell = [&](int ix, int iy) {
    for (int k = 0; k < 8; ++k) {
      const int nx = ix + kDx[k];
      const int ny = iy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      if (cells[ny * w + nx] == kUnknownValue) return true;
    }
    return false;
  };
  for (int iy = 0; iy < h; ++iy) {
    const uint8_t* row = cells + static_cast<ptrdiff_t>(iy) * w;
    if (iy == 0 || iy == h - 1 || w < 3) {
      for (int ix = 0; ix < w; ++ix)
        if (row[ix] == kFreeValue && border_cell(ix, iy)) out.push_back(iy * w + ix);
      continue;
    }
    const uint8_t* below = row - w;
    const uint8_t* above = row + w;
    if (row[0] == kFreeValue && border_cell(0, iy)) out.push_back(iy * w);
    for (int ix = 1; ix < w - 1;) {
      // Skip eight cells at once where none can be a frontier cell: none is free (unexplored
      // space, walls), or no unknown cell touches any of them (explored space).
      if (ix + 9 <= w) {
        if (!HasByte(Load8(row + ix), kFreeValue)) {
          ix += 8;
          continue;
        }
        bool unknown_near = false;
        for (const uint8_t* r : {below, row, above})
          unknown_near = unknown_near || HasByte(Load8(r + ix - 1), kUnknownValue) ||
                         HasByte(Load8(r + ix + 1), kUnknownValue);
        if (!unknown_near) {
          ix += 8;
          continue;
        }
      }
      if (row[ix] == kFreeValue &&
          (row[ix - 1] == kUnknownValue || row[ix + 1] == kUnknownValue || below[ix - 1] == kUnknownValue ||
           below[ix] == kUnknownValue || below[ix + 1] == kUnknownValue || above[ix - 1] == kUnknownValue ||
           above[ix] == kUnknownValue || above[ix + 1] == kUnknownValue))
        out.push_back(iy * w + ix);
      ++ix;
    }
    if (w - 1 > 0 && row[w - 1] == kFreeValue && border_cell(w - 1, iy)) out.push_back(iy * w + w - 1);
  }
  return out;
}

std::vector<FrontierCluster> ClusterFrontiers(const OccupancyGrid& belief, const std::vector<int>& frontier_cells,
                                              int min_size) {
  const GridGeometry& geo = belief.geometry();
  const int n = belief.size();
  const int w = geo.width;
  const int h = geo.height;
  // 0 = not a frontier cell, 1 = unvisited member, 2 = already clustered.
  std::vector<uint8_t> state(static_cast<size_t>(n), 0);
  std::vector<int> seeds;
  seeds.reserve(frontier_cells.size());
  for (int c : frontier_cells) {
    if (c < 0 || c >= n)
      throw std::invalid_argument("ClusterFrontiers: frontier cell index " + std::to_string(c) +
                                  " is outside the grid (0.." + std::to_string(n - 1) + ")");
    if (state[c] == 0) {
      state[c] = 1;
      seeds.push_back(c);
    }
  }
  std::sort(seeds.begin(), seeds.end());

  std::vector<FrontierCluster> clusters;
  std::vector<int> stack;
  for (int seed : seeds) {
    if (state[seed] != 1) continue;
    FrontierCluster cluster;
    state[seed] = 2;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      cluster.cells.push_back(u);
      const int ix = u % w;
      const int iy = u / w;
      for (int k = 0; k < 8; ++k) {
        const int nx = ix + kDx[k];
        const int ny = iy + kDy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int v = ny * w + nx;
        if (state[v] != 1) continue;
        state[v] = 2;
        stack.push_back(v);
      }
    }
    if (static_cast<int>(cluster.cells.size()) < min_size) continue;
    std::sort(cluster.cells.begin(), cluster.cells.end());
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int c : cluster.cells) sum += geo.CellCenter(c);
    cluster.centroid = sum / static_cast<double>(cluster.cells.size());
    double best = 0.0;
    for (int c : cluster.cells) {  // ascending, so ties keep the smallest index
      const double d = (geo.CellCenter(c) - cluster.centroid).squaredNorm();
      if (cluster.nearest_cell_to_centroid < 0 || d < best) {
        best = d;
        cluster.nearest_cell_to_centroid = c;
      }
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

std::vector<int> OpenFrontierCells(const OccupancyGrid& belief, const std::vector<int>& frontier_cells) {
  const int w = belief.width(), h = belief.height();
  const auto state = [&](int x, int y) {
    return x < 0 || y < 0 || x >= w || y >= h ? Cell::kOccupied : belief.at(x, y);
  };
  std::vector<int> open;
  open.reserve(frontier_cells.size());
  for (const int c : frontier_cells) {
    const int x = c % w, y = c / w;
    bool reachable = state(x + 1, y) == Cell::kUnknown || state(x - 1, y) == Cell::kUnknown ||
                     state(x, y + 1) == Cell::kUnknown || state(x, y - 1) == Cell::kUnknown;
    for (int dy = -1; dy <= 1 && !reachable; dy += 2)
      for (int dx = -1; dx <= 1 && !reachable; dx += 2)
        reachable = state(x + dx, y + dy) == Cell::kUnknown &&
                    !(state(x + dx, y) == Cell::kOccupied && state(x, y + dy) == Cell::kOccupied);
    if (reachable) open.push_back(c);
  }
  return open;
}

}  // namespace dexplore
