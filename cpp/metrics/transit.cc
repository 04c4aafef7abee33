#include "dexplore/metrics/transit.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dexplore {

namespace {
constexpr double kInf = 1e20;

/// One dimension of the exact transform: d[q] = min_p (q - p)^2 + f[p] over p in [0, n) with
/// f[p] finite; with `outside`, p = -1 and p = n are sources too (f = 0). The lower envelope of
/// the parabolas: v their positions, left[k] where parabola k starts to be the lowest.
void Transform1d(const double* f, int n, bool outside, double* d, std::vector<int>* v_buf,
                 std::vector<double>* left_buf) {
  std::vector<int>& v = *v_buf;
  std::vector<double>& left = *left_buf;
  v.clear();
  left.clear();
  const auto value = [&](int p) { return p < 0 || p >= n ? 0.0 : f[p]; };
  const auto meet = [&](int p, int q) {  // where the parabolas of p < q cross
    return ((value(q) + static_cast<double>(q) * q) - (value(p) + static_cast<double>(p) * p)) / (2.0 * (q - p));
  };
  for (int q = outside ? -1 : 0; q <= (outside ? n : n - 1); ++q) {
    if (value(q) >= kInf) continue;
    double s = -kInf;
    while (!v.empty()) {
      s = meet(v.back(), q);
      if (s > left.back()) break;
      v.pop_back();  // q's parabola is lower wherever v.back()'s was the lowest
      left.pop_back();
      s = -kInf;
    }
    v.push_back(q);
    left.push_back(s);
  }
  size_t k = 0;
  for (int q = 0; q < n; ++q) {
    if (v.empty()) {
      d[q] = kInf;
      continue;
    }
    while (k + 1 < v.size() && left[k + 1] < q) ++k;
    const int p = v[k];
    d[q] = static_cast<double>(q - p) * (q - p) + value(p);
  }
}
}  // namespace

std::vector<double> SquaredDistanceToSources(const GridGeometry& geometry, const std::vector<uint8_t>& source,
                                             bool outside_is_source) {
  const int w = geometry.width, h = geometry.height;
  std::vector<double> grid(static_cast<size_t>(w) * static_cast<size_t>(h));
  for (size_t i = 0; i < grid.size(); ++i) grid[i] = source[i] ? 0.0 : kInf;
  std::vector<int> v;
  std::vector<double> z, f(static_cast<size_t>(std::max(w, h))), d(static_cast<size_t>(std::max(w, h)));
  for (int x = 0; x < w; ++x) {  // columns
    for (int y = 0; y < h; ++y) f[static_cast<size_t>(y)] = grid[static_cast<size_t>(y) * w + x];
    Transform1d(f.data(), h, outside_is_source, d.data(), &v, &z);
    for (int y = 0; y < h; ++y) grid[static_cast<size_t>(y) * w + x] = d[static_cast<size_t>(y)];
  }
  for (int y = 0; y < h; ++y) {  // rows
    double* row = grid.data() + static_cast<size_t>(y) * w;
    std::copy(row, row + w, f.begin());
    Transform1d(f.data(), w, outside_is_source, row, &v, &z);
  }
  return grid;
}

std::vector<uint8_t> TransitCells(const OccupancyGrid& truth, double passage_width_m) {
  const GridGeometry& g = truth.geometry();
  const size_t n = static_cast<size_t>(g.size());
  std::vector<uint8_t> blocked(n);
  for (size_t i = 0; i < n; ++i) blocked[i] = truth.at(static_cast<int>(i)) != Cell::kFree;
  // A disc of radius r centred on a free cell is free iff no blocked cell centre lies within r.
  const double r_cells = 0.5 * passage_width_m / g.resolution;
  const std::vector<double> to_blocked = SquaredDistanceToSources(g, blocked, /*outside_is_source=*/true);
  std::vector<uint8_t> centre(n);
  for (size_t i = 0; i < n; ++i) centre[i] = !blocked[i] && to_blocked[i] > r_cells * r_cells;
  // The opening: every cell within r of such a centre; the free rest is transit.
  const std::vector<double> to_centre = SquaredDistanceToSources(g, centre, /*outside_is_source=*/false);
  std::vector<uint8_t> transit(n);
  for (size_t i = 0; i < n; ++i) transit[i] = !blocked[i] && !(to_centre[i] <= r_cells * r_cells);
  return transit;
}

}  // namespace dexplore
