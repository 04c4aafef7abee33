#include "dexplore/navigation/path_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "field_search.h"

namespace dexplore {

namespace {

using field_search::CutsNoCorner;
using field_search::kDx;
using field_search::kDy;
using field_search::kFreeValue;
using field_search::kSideX;
using field_search::kSideY;
using field_search::kSqrt2;
using field_search::kUnknownValue;
using field_search::StepCosts;

using field_search::CellIndexOf;

using Packed = unsigned __int128;

// Orders by (key, h, index) with one integer compare; key and h are >= 0, so
// their IEEE bit patterns order like their values.
Packed Pack(double key, float h, int32_t index) {
  uint64_t key_bits;
  uint32_t h_bits;
  std::memcpy(&key_bits, &key, sizeof key_bits);
  std::memcpy(&h_bits, &h, sizeof h_bits);
  return (static_cast<Packed>(key_bits) << 64) | (static_cast<Packed>(h_bits) << 32) | static_cast<uint32_t>(index);
}

int32_t IndexOf(Packed e) { return static_cast<int32_t>(static_cast<uint32_t>(e)); }

void HeapPush(std::vector<Packed>& heap, Packed x) {
  size_t i = heap.size();
  heap.push_back(x);
  while (i > 0) {
    const size_t parent = (i - 1) / 2;
    if (heap[parent] <= x) break;
    heap[i] = heap[parent];
    i = parent;
  }
  heap[i] = x;
}

Packed HeapPop(std::vector<Packed>& heap) {
  const Packed top = heap[0];
  const Packed x = heap.back();
  heap.pop_back();
  const size_t n = heap.size();
  if (n > 0) {
    size_t i = 0;
    for (;;) {
      size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && heap[child + 1] < heap[child]) ++child;
      if (x <= heap[child]) break;
      heap[i] = heap[child];
      i = child;
    }
    heap[i] = x;
  }
  return top;
}

}  // namespace

int32_t PathPlanner::Begin(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                           const Eigen::Vector2d& start, const PathOptions& options) {
  const int32_t s = field_search::CheckedStart(belief, inflated, start, options);
  const int n = belief.size();
  if (g_.size() != static_cast<size_t>(n)) {
    g_.assign(static_cast<size_t>(n), 0.0);
    parent_.assign(static_cast<size_t>(n), -1);
    stamp_.assign(static_cast<size_t>(n), 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped: old stamps could alias the new epoch
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    epoch_ = 1;
  }
  return s;
}

bool PathPlanner::Search(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, int32_t start,
                         int32_t goal, const PathOptions& options) {
  const GridGeometry& geo = belief.geometry();
  const int w = geo.width;
  const int h = geo.height;
  const double res = geo.resolution;
  const double step_len[8] = {res, res, res, res, kSqrt2 * res, kSqrt2 * res, kSqrt2 * res, kSqrt2 * res};
  const double inflated_factor = 1.0 + options.inflation_penalty;
  const uint8_t* cells = belief.cells().data();
  const uint8_t* infl = inflated.empty() ? nullptr : inflated.data();
  const bool unknown_ok = options.unknown_passable;
  auto enterable = [&](int i) {
    const uint8_t c = cells[i];
    return c == kFreeValue || (unknown_ok && c == kUnknownValue);
  };
  const int gx = goal >= 0 ? goal % w : 0;
  const int gy = goal >= 0 ? goal / w : 0;
  auto heuristic = [&](int ix, int iy) {
    if (goal < 0) return 0.0;
    const int dx = std::abs(ix - gx);
    const int dy = std::abs(iy - gy);
    return res * (std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy));
  };

  heap_.clear();
  g_[start] = 0.0;
  parent_[start] = -1;
  stamp_[start] = epoch_;
  const double h0 = heuristic(start % w, start / w);
  heap_.push_back(Pack(h0, static_cast<float>(h0), start));
  while (!heap_.empty()) {
    const Packed e = HeapPop(heap_);
    const int32_t u = IndexOf(e);
    const int ix = u % w;
    const int iy = u / w;
    const double gu = g_[u];
    const double hu = heuristic(ix, iy);
    // Stale duplicate: the entry is rebuilt with the same operations as at push time.
    if (e != Pack(gu + hu, static_cast<float>(hu), u)) continue;
    if (u == goal) return true;
    if (goal < 0 && gu > options.max_cost_m) return false;  // every cell within max_cost_m is final
    bool open_axis[4];  // E, W, N, S enterable, for the corner rule
    for (int k = 0; k < 8; ++k) {
      const int nx = ix + kDx[k];
      const int ny = iy + kDy[k];
      const bool in = nx >= 0 && ny >= 0 && nx < w && ny < h;
      const int32_t v = ny * w + nx;
      const bool ok = in && enterable(v);
      if (k < 4) {
        open_axis[k] = ok;
      } else if (!CutsNoCorner(open_axis, k)) {
        continue;
      }
      if (!ok) continue;
      const double cost = (infl != nullptr && infl[v] != 0) ? step_len[k] * inflated_factor : step_len[k];
      const double ng = gu + cost;
      if (stamp_[v] == epoch_ && ng >= g_[v]) continue;
      stamp_[v] = epoch_;
      g_[v] = ng;
      parent_[v] = u;
      const double hv = heuristic(nx, ny);
      HeapPush(heap_, Pack(ng + hv, static_cast<float>(hv), v));
    }
  }
  return false;
}

namespace {
// FieldWithoutPaths's working arrays: the padded grid, (width + 2) x (height + 2), with
// each cell's step class (0 blocked, 1 plain, 2 inflated) and best cost (infinity: not
// reached), and the queues. Nothing survives a call, so the planners on one thread share
// them: a large team's fields then start from cache, not from each robot's own copy.
struct FieldScratch {
  bool busy = false;  // a search is running on it (a settle callback may not start another)
  PathPlanner::PaddedField field;
  field_search::Queues queues;
};

// Not inlined: inlined, GCC recomputes a thread_local's address (a call into the dynamic
// linker, from a shared library) inside the search loops instead of keeping it in a register.
__attribute__((noinline)) FieldScratch& ThreadFieldScratch() {
  static thread_local FieldScratch scratch;
  return scratch;
}

// A whole field search (field_search::BeginSearch and ContinueSearch) on the padded grid
// `field` (the thread's scratch, or a planner's own when its paths are traced later), with
// the thread's queues. Calls on_settle(padded cell, cost) for each cell as it is settled;
// on_settle returns true to stop there. Returns whether it stopped so.
template <typename OnSettle>
bool PaddedFieldSearch(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, int32_t start,
                       const PathOptions& options, PathPlanner::PaddedField& field, OnSettle&& on_settle) {
  FieldScratch& scratch = ThreadFieldScratch();
  if (scratch.busy)
    throw std::logic_error("PathPlanner: a SettleInOrder callback started another search on its thread");
  struct Busy {
    bool& flag;
    ~Busy() { flag = false; }
  } busy{scratch.busy = true};
  field_search::BeginSearch(belief, inflated, start, options, field, scratch.queues);
  const StepCosts steps(belief.geometry().resolution, options.inflation_penalty);
  return field_search::ContinueSearch(field, scratch.queues, steps, options.max_cost_m, on_settle);
}

}  // namespace

namespace {
// A padded field's costs as DistanceField() reports them: float metres, kUnreachable beyond
// max_cost_m (and outside the search's box, where the arrays hold older searches).
void WriteDistances(const PathPlanner::PaddedField& field, double max_cost, std::vector<float>* dist) {
  const int w = field.width, pw = w + 2;
  const double* g = field.cost.data();
  dist->assign(static_cast<size_t>(w) * static_cast<size_t>(field.height), PathPlanner::kUnreachable);
  float* out = dist->data();
  for (int y = field.y0; y <= field.y1; ++y) {
    const double* row = g + static_cast<size_t>(y + 1) * pw + 1;
    float* o = out + static_cast<size_t>(y) * w;
    for (int x = field.x0; x <= field.x1; ++x)
      o[x] = row[x] <= max_cost ? static_cast<float>(row[x]) : PathPlanner::kUnreachable;
  }
}
}  // namespace

void PathPlanner::FieldWithoutPaths(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, int32_t start,
                                    const PathOptions& options, std::vector<float>* dist) {
  FieldScratch& scratch = ThreadFieldScratch();
  PaddedFieldSearch(belief, inflated, start, options, scratch.field, [](int32_t, double) { return false; });
  WriteDistances(scratch.field, options.max_cost_m, dist);
}

bool PathPlanner::Plan(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                       const Eigen::Vector2d& start, const Eigen::Vector2d& goal, const PathOptions& options,
                       std::vector<Eigen::Vector2d>* path) {
  if (path == nullptr) throw std::invalid_argument("PathPlanner::Plan: path must not be null");
  path->clear();
  const int32_t s = Begin(belief, inflated, start, options);
  const int32_t t = CellIndexOf(belief.geometry(), goal);
  if (t < 0) return false;
  if (t == s) return true;
  const uint8_t c = belief.cells()[t];
  if (c != kFreeValue && !(options.unknown_passable && c == kUnknownValue)) return false;
  field_start_ = -1;
  if (!Search(belief, inflated, s, t, options)) return false;
  for (int32_t v = t; v != s; v = parent_[v]) path->push_back(belief.geometry().CellCenter(v));
  std::reverse(path->begin(), path->end());
  return true;
}

void PathPlanner::DistanceField(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                                const Eigen::Vector2d& start, const PathOptions& options,
                                std::vector<float>* dist) {
  if (dist == nullptr) throw std::invalid_argument("PathPlanner::DistanceField: dist must not be null");
  const int32_t s = field_search::CheckedStart(belief, inflated, start, options);  // A*'s arrays are not needed
  if (!options.keep_paths) {
    field_start_ = -1;
    FieldWithoutPaths(belief, inflated, s, options, dist);
    return;
  }
  // The same search into this planner's own arrays, which PathInField() traces back.
  field_start_ = -1;  // until the field is complete (the search may throw)
  PaddedFieldSearch(belief, inflated, s, options, field_, [](int32_t, double) { return false; });
  field_start_ = s;
  field_geometry_ = belief.geometry();
  field_max_cost_m_ = options.max_cost_m;
  field_inflation_penalty_ = options.inflation_penalty;
  WriteDistances(field_, options.max_cost_m, dist);
}

bool PathPlanner::SettleInOrder(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                                const Eigen::Vector2d& start, const PathOptions& options, const SettleFn& settle) {
  if (!settle) throw std::invalid_argument("PathPlanner::SettleInOrder: settle must not be empty");
  const int32_t s = field_search::CheckedStart(belief, inflated, start, options);
  field_start_ = -1;  // stopped early: no field for PathInField
  const int w = belief.geometry().width;
  FieldScratch& scratch = ThreadFieldScratch();
  return PaddedFieldSearch(belief, inflated, s, options, scratch.field, [&](int32_t padded, double cost) {
    return settle(field_search::Unpadded(padded, w), cost);
  });
}

bool PathPlanner::PathInField(const GridGeometry& geometry, const Eigen::Vector2d& goal,
                              std::vector<Eigen::Vector2d>* path) const {
  if (path == nullptr) throw std::invalid_argument("PathPlanner::PathInField: path must not be null");
  if (field_start_ < 0 || !(geometry == field_geometry_)) return false;
  const int32_t t = CellIndexOf(geometry, goal);
  if (t < 0) return false;
  const int w = geometry.width, pw = w + 2;
  // Outside the search's box the arrays hold older searches. Inside it, a path within reach
  // and its cells' neighbours are the search's own.
  if (t % w < field_.x0 || t % w > field_.x1 || t / w < field_.y0 || t / w > field_.y1) return false;
  const double* g = field_.cost.data();
  const uint8_t* cls = field_.step_class.data();
  int32_t v = field_search::Padded(t, w);
  if (!(g[v] < std::numeric_limits<double>::infinity()) || g[v] > field_max_cost_m_) return false;
  const StepCosts steps(geometry.resolution, field_inflation_penalty_);
  const int32_t off[8] = {1, -1, pw, -pw, pw + 1, pw - 1, -pw + 1, -pw - 1};  // E W N S NE NW SE SW
  const int32_t ps = field_search::Padded(field_start_, w);
  path->clear();
  while (v != ps) {
    path->push_back(geometry.CellCenter(field_search::Unpadded(v, w)));
    // The predecessor a search keeping parents would have recorded: of the neighbours u
    // whose step reaches v at exactly v's cost (the same addition the search made), the
    // one of lowest (cost, index). Each such u was settled before v and relaxed v, and
    // the first of them popped wins a tie. (Padded indices order cells as grid indices do.)
    const int band = cls[v] >> 1;
    int32_t best = -1;
    for (int k = 0; k < 8; ++k) {
      const int32_t u = v - off[k];
      const double gu = g[u];
      if (!(gu < g[v])) continue;  // also unreached (infinite) and the border
      if (k >= 4 && !(cls[u + off[kSideX[k]]] != 0 && cls[u + off[kSideY[k]]] != 0)) continue;  // the corner rule at u
      if (gu + steps.cost[(k >= 4 ? 1 : 0) + 2 * band] != g[v]) continue;
      if (best < 0 || gu < g[best] || (gu == g[best] && u < best)) best = u;
    }
    if (best < 0) throw std::logic_error("PathPlanner::PathInField: a settled cell has no predecessor");
    v = best;
  }
  std::reverse(path->begin(), path->end());
  return true;
}

}  // namespace dexplore
