#include "dexplore/navigation/frontiers.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "byte_words.h"
#include "field_search.h"

namespace dexplore {

namespace {
using byte_words::Load8;
using field_search::kDx;
using field_search::kDy;
}  // namespace

std::vector<int> FindFrontierCells(const OccupancyGrid& belief) {
  std::vector<int> out;
  const size_t w = static_cast<size_t>(belief.width()), h = static_cast<size_t>(belief.height());
  const uint8_t* cells = belief.cells().data();
  constexpr uint8_t kFreeValue = static_cast<uint8_t>(Cell::kFree);
  constexpr uint8_t kUnknownValue = static_cast<uint8_t>(Cell::kUnknown);
  // A free cell with an unknown one among its neighbours inside the grid: the unknown cells
  // widened by one cell along their rows, OR-ed over the row and the rows below and above,
  // AND-ed with the free cells. Whole-row byte operations, which vectorise.
  std::vector<uint8_t> widened(w * h), unknown(w), frontier(w);
  for (size_t y = 0; y < h; ++y) {
    const uint8_t* row = cells + y * w;
    uint8_t* wide = widened.data() + y * w;
    for (size_t x = 0; x < w; ++x) unknown[x] = row[x] == kUnknownValue;
    wide[0] = static_cast<uint8_t>(unknown[0] | (w > 1 ? unknown[1] : 0));
    for (size_t x = 1; x + 1 < w; ++x) wide[x] = static_cast<uint8_t>(unknown[x - 1] | unknown[x] | unknown[x + 1]);
    if (w > 1) wide[w - 1] = static_cast<uint8_t>(unknown[w - 2] | unknown[w - 1]);
  }
  for (size_t y = 0; y < h; ++y) {
    const uint8_t* row = cells + y * w;
    const uint8_t* here = widened.data() + y * w;
    const uint8_t* below = y > 0 ? here - w : here;
    const uint8_t* above = y + 1 < h ? here + w : here;
    for (size_t x = 0; x < w; ++x)
      frontier[x] = static_cast<uint8_t>((row[x] == kFreeValue) & (below[x] | here[x] | above[x]));
    // Frontier cells are few: eight bytes at a time where there are none.
    size_t x = 0;
    for (; x + 8 <= w; x += 8)
      if (Load8(frontier.data() + x) != 0)
        for (size_t k = x; k < x + 8; ++k)
          if (frontier[k]) out.push_back(static_cast<int>(y * w + k));
    for (; x < w; ++x)
      if (frontier[x]) out.push_back(static_cast<int>(y * w + x));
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
      if (ix > 0 && iy > 0 && ix + 1 < w && iy + 1 < h) {  // all eight neighbours inside: no bounds checks
        for (int k = 0; k < 8; ++k) {
          const int v = u + kDy[k] * w + kDx[k];
          if (state[v] != 1) continue;
          state[v] = 2;
          stack.push_back(v);
        }
        continue;
      }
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
  const uint8_t* cells = belief.cells().data();
  constexpr uint8_t kUnknownValue = static_cast<uint8_t>(Cell::kUnknown);
  constexpr uint8_t kOccupiedValue = static_cast<uint8_t>(Cell::kOccupied);
  // Off the grid counts as occupied.
  const auto state = [&](int x, int y) {
    return x < 0 || y < 0 || x >= w || y >= h ? kOccupiedValue : cells[static_cast<ptrdiff_t>(y) * w + x];
  };
  std::vector<int> open;
  open.reserve(frontier_cells.size());
  for (const int c : frontier_cells) {
    const int x = c % w, y = c / w;
    bool reachable;
    if (x > 0 && y > 0 && x + 1 < w && y + 1 < h) {  // all eight neighbours inside: no bounds checks
      const uint8_t* p = cells + c;
      const uint8_t e = p[1], west = p[-1], n = p[w], s = p[-w];
      reachable = e == kUnknownValue || west == kUnknownValue || n == kUnknownValue || s == kUnknownValue ||
                  (p[w + 1] == kUnknownValue && !(e == kOccupiedValue && n == kOccupiedValue)) ||
                  (p[w - 1] == kUnknownValue && !(west == kOccupiedValue && n == kOccupiedValue)) ||
                  (p[1 - w] == kUnknownValue && !(e == kOccupiedValue && s == kOccupiedValue)) ||
                  (p[-1 - w] == kUnknownValue && !(west == kOccupiedValue && s == kOccupiedValue));
    } else {
      reachable = state(x + 1, y) == kUnknownValue || state(x - 1, y) == kUnknownValue ||
                  state(x, y + 1) == kUnknownValue || state(x, y - 1) == kUnknownValue;
      for (int dy = -1; dy <= 1 && !reachable; dy += 2)
        for (int dx = -1; dx <= 1 && !reachable; dx += 2)
          reachable = state(x + dx, y + dy) == kUnknownValue &&
                      !(state(x + dx, y) == kOccupiedValue && state(x, y + dy) == kOccupiedValue);
    }
    if (reachable) open.push_back(c);
  }
  return open;
}

}  // namespace dexplore
