#pragma once
// The padded-grid Dijkstra behind PathPlanner's distance fields and LazyDistanceField
// (internal to the navigation area). One implementation, so that every field settles its
// cells in the same order with the same additions: a lazy field's answers are then the
// full field's bit for bit.

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexplore/map/occupancy_grid.h"
#include "dexplore/navigation/path_planner.h"

namespace dexplore::field_search {

constexpr uint8_t kFreeValue = static_cast<uint8_t>(Cell::kFree);
constexpr uint8_t kUnknownValue = static_cast<uint8_t>(Cell::kUnknown);
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The eight steps: orthogonal first (E, W, N, S), then diagonal (NE, NW, SE, SW).
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
// For diagonal step k (4..7): the orthogonal steps it passes between.
constexpr int kSideX[8] = {0, 0, 0, 0, 0, 1, 0, 1};
constexpr int kSideY[8] = {0, 0, 0, 0, 2, 2, 3, 3};
constexpr bool SidesMatchSteps() {
  for (int k = 4; k < 8; ++k)
    if (kSideX[k] != (kDx[k] > 0 ? 0 : 1) || kSideY[k] != (kDy[k] > 0 ? 2 : 3)) return false;
  return true;
}
static_assert(SidesMatchSteps(), "kSideX/kSideY must name the orthogonal steps beside each diagonal of kDx/kDy");

// The corner rule: diagonal step k (4..7) may be taken only if both orthogonal
// steps it passes between are open (open_axis: E, W, N, S enterable), so a path
// never cuts the corner of a blocked cell. (So a diagonal step never reaches a cell
// that two orthogonal steps do not: reachability is 4-connected.)
inline bool CutsNoCorner(const bool open_axis[4], int k) { return open_axis[kSideX[k]] && open_axis[kSideY[k]]; }

// The step costs of Search() and of the field (the same products), by queue: orthogonal,
// diagonal, then the same into the inflation band.
struct StepCosts {
  double cost[4];
  StepCosts(double res, double inflation_penalty) {
    const double inflated_factor = 1.0 + inflation_penalty;
    cost[0] = res;
    cost[1] = kSqrt2 * res;
    cost[2] = res * inflated_factor;
    cost[3] = kSqrt2 * res * inflated_factor;
  }
};

using Queues = PathPlanner::FieldQueues;

// Cell index of a point, or -1 if outside. Compares in floating point before
// casting, so NaN and huge coordinates are rejected instead of overflowing.
inline int32_t CellIndexOf(const GridGeometry& g, const Eigen::Vector2d& p) {
  const double fx = std::floor((p.x() - g.origin.x()) / g.resolution);
  const double fy = std::floor((p.y() - g.origin.y()) / g.resolution);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height)) return -1;
  return g.Index(static_cast<int>(fx), static_cast<int>(fy));
}

// The checks every search makes of its inputs (std::invalid_argument naming the problem);
// returns the start's cell index.
inline int32_t CheckedStart(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                            const Eigen::Vector2d& start, const PathOptions& options) {
  const int n = belief.size();
  if (n <= 0) throw std::invalid_argument("PathPlanner: the belief map is empty; construct it with a geometry");
  if (!inflated.empty() && inflated.size() != static_cast<size_t>(n))
    throw std::invalid_argument("PathPlanner: inflated has " + std::to_string(inflated.size()) +
                                " entries, expected one per cell (" + std::to_string(n) + ") or none");
  if (!(options.inflation_penalty >= 0.0) || !std::isfinite(options.inflation_penalty))
    throw std::invalid_argument("PathPlanner: inflation_penalty must be a finite number >= 0");
  if (!(options.max_cost_m > 0.0))
    throw std::invalid_argument("PathPlanner: max_cost_m must be > 0 metres (infinity: no limit)");
  const int32_t s = CellIndexOf(belief.geometry(), start);
  if (s < 0)
    throw std::invalid_argument("PathPlanner: start (" + std::to_string(start.x()) + ", " +
                                std::to_string(start.y()) + ") m lies outside the grid");
  return s;
}

// The padded index of grid cell `cell` in a grid `width` cells wide.
inline int32_t Padded(int32_t cell, int width) { return (cell / width + 1) * (width + 2) + cell % width + 1; }
// The grid index of padded cell `padded`.
inline int32_t Unpadded(int32_t padded, int width) {
  return (padded / (width + 2) - 1) * width + padded % (width + 2) - 1;
}

// Lays `field` out for the belief's grid and (re)initialises the box of cells a search from
// `start` within options.max_cost_m can touch: every step costs at least one resolution, so a
// cell it settles lies within ceil(max_cost_m / resolution) cells of the start (one more against
// rounding), and a cell it reaches one further. Outside the box the arrays keep earlier searches'
// values. Empties `queues` and queues the start. Returns the start's padded index.
inline int32_t BeginSearch(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated, int32_t start,
                           const PathOptions& options, PathPlanner::PaddedField& field, Queues& queues) {
  const GridGeometry& geo = belief.geometry();
  const int w = geo.width, h = geo.height;
  const int pw = w + 2;  // padded row length
  if (field.width != w || field.height != h) {  // a new layout: the border, and everything else, afresh
    const size_t padded = static_cast<size_t>(pw) * static_cast<size_t>(h + 2);
    field.step_class.assign(padded, 0);
    field.cost.assign(padded, kInf);
    field.width = w;
    field.height = h;
  }
  const int sx = start % w, sy = start / w;
  field.x0 = 0, field.y0 = 0, field.x1 = w - 1, field.y1 = h - 1;
  const double reach = std::ceil(options.max_cost_m / geo.resolution) + 2.0;  // infinity: the whole grid
  if (reach < static_cast<double>(std::max(w, h))) {
    const int r = static_cast<int>(reach);
    field.x0 = std::max(sx - r, 0), field.y0 = std::max(sy - r, 0);
    field.x1 = std::min(sx + r, w - 1), field.y1 = std::min(sy + r, h - 1);
  }
  const uint8_t* cells = belief.cells().data();
  const uint8_t* infl = inflated.empty() ? nullptr : inflated.data();
  const uint8_t unknown_class = options.unknown_passable ? 1 : 0;
  // A cell's class: 1 if enterable (free, or unknown when passable), else 0; doubled in the
  // inflation band. Byte operations without branches, so that the loops vectorise (every
  // unbounded search lays out the whole grid).
  const auto enterable = [unknown_class](uint8_t c) {
    return static_cast<uint8_t>((c == kFreeValue) | ((c == kUnknownValue) & unknown_class));
  };
  const int x0 = field.x0, x1 = field.x1;  // locals: the byte stores below could alias the fields
  for (int y = field.y0; y <= field.y1; ++y) {
    const uint8_t* row = cells + static_cast<size_t>(y) * w;
    const size_t padded_row = static_cast<size_t>(y + 1) * pw + 1;
    uint8_t* out = field.step_class.data() + padded_row;
    if (infl != nullptr) {
      const uint8_t* band = infl + static_cast<size_t>(y) * w;
      for (int x = x0; x <= x1; ++x) {
        const uint8_t open = enterable(row[x]);
        out[x] = static_cast<uint8_t>(open + (open & static_cast<uint8_t>(band[x] != 0)));
      }
    } else {
      for (int x = x0; x <= x1; ++x) out[x] = enterable(row[x]);
    }
    std::fill_n(field.cost.data() + padded_row + x0, x1 - x0 + 1, kInf);
  }
  for (int q = 0; q < 4; ++q) {
    if (queues.cost[q].size() < 1024) {
      queues.cost[q].resize(1024);
      queues.cell[q].resize(1024);
    }
    queues.head[q] = queues.tail[q] = 0;
  }
  const int32_t ps = Padded(start, w);
  field.cost[static_cast<size_t>(ps)] = 0.0;
  queues.cost[0][0] = 0.0;
  queues.cell[0][0] = ps;
  queues.tail[0] = 1;
  queues.settled_cost = -1.0;
  queues.done = false;
  return ps;
}

// Grows queue q's arrays (by doubling) until `room` more entries fit after its tail. Out of
// line: the search loop then keeps its values in registers.
__attribute__((noinline)) inline void GrowQueue(Queues& queues, int q, size_t tail, size_t room) {
  size_t cap = std::max<size_t>(queues.cost[q].size(), 1);
  while (tail + room > cap) cap *= 2;
  queues.cost[q].resize(cap);
  queues.cell[q].resize(cap);
}

// Continues the search begun by BeginSearch(): settles cells in nondecreasing cost, relaxing
// each one's neighbours and then calling on_settle(padded cell, cost), until on_settle returns
// true (returns true; a later call goes on from the next cell) or every cell within max_cost is
// settled (returns false, and sets queues.done).
template <typename OnSettle>
bool ContinueSearch(PathPlanner::PaddedField& field, Queues& queues, const StepCosts& steps, double max_cost,
                    OnSettle&& on_settle) {
  if (queues.done) return false;
  const int pw = field.width + 2;
  const uint8_t* cls = field.step_class.data();
  double* g = field.cost.data();
  // A step's cost by its kind and the class of the cell it enters (0 never read: blocked).
  const double orth_cost[3] = {0.0, steps.cost[0], steps.cost[2]};
  const double diag_cost[3] = {0.0, steps.cost[1], steps.cost[3]};
  // The queues in the vectors' storage: local pointers and counts. Their room is checked
  // once per kRoomCells cells settled, not per push.
  double* qcost[4];
  int32_t* qcell[4];
  size_t head[4], tail[4];
  for (int q = 0; q < 4; ++q) {
    qcost[q] = queues.cost[q].data();
    qcell[q] = queues.cell[q].data();
    head[q] = queues.head[q];
    tail[q] = queues.tail[q];
  }
  // Each queue's cheapest entry (kInf: empty), kept as entries come and go instead of read
  // from all four queues for every cell settled.
  double front[4];
  for (int q = 0; q < 4; ++q) front[q] = head[q] < tail[q] ? qcost[q][head[q]] : kInf;
  double settled = queues.settled_cost;
  bool stopped = false;
  constexpr size_t kRoomCells = 256;  // cells whose pushes fit without a check, at least
  size_t room = 0;                    // cells that can be settled before the next check
  for (;;) {
    // The cheapest front, without branches (which queue wins is unpredictable).
    const int a = front[1] < front[0] ? 1 : 0;
    const int b = front[3] < front[2] ? 3 : 2;
    const int best = front[b] < front[a] ? b : a;
    const double best_cost = front[best];
    if (best_cost == kInf) break;
    const int32_t u = qcell[best][head[best]++];
    front[best] = head[best] < tail[best] ? qcost[best][head[best]] : kInf;
    const double gu = g[u];
    if (best_cost != gu) continue;  // stale: a cheaper entry for u came later
    if (gu > max_cost) break;       // every cell within max_cost_m is final
    if (room == 0) {  // a cell pushes at most four entries into each queue
      room = std::numeric_limits<size_t>::max();
      for (int q = 0; q < 4; ++q) {
        if (tail[q] + kRoomCells * 4 > queues.cost[q].size()) {
          GrowQueue(queues, q, tail[q], kRoomCells * 4);
          qcost[q] = queues.cost[q].data();
          qcell[q] = queues.cell[q].data();
        }
        room = std::min(room, (queues.cost[q].size() - tail[q]) / 4);
      }
    }
    --room;
    // Orthogonal steps go to queue 0 (plain) or 2 (into the band), diagonal ones to 1 or 3.
    // A queue's entries never get cheaper, so its front is the cheaper of front and entry.
    const auto relax = [&](int32_t v, uint8_t c, const double* cost_by_class, int q_plain) {
      const double ng = gu + cost_by_class[c];
      if (!(ng < g[v])) return;
      g[v] = ng;
      const int q = q_plain + 2 * (c >> 1);
      front[q] = std::min(front[q], ng);
      qcost[q][tail[q]] = ng;
      qcell[q][tail[q]++] = v;
    };
    const uint8_t ce = cls[u + 1], cw = cls[u - 1], cn = cls[u + pw], cs = cls[u - pw];
    if (ce != 0) relax(u + 1, ce, orth_cost, 0);
    if (cw != 0) relax(u - 1, cw, orth_cost, 0);
    if (cn != 0) relax(u + pw, cn, orth_cost, 0);
    if (cs != 0) relax(u - pw, cs, orth_cost, 0);
    // The corner rule (CutsNoCorner): a diagonal only between two open orthogonal steps.
    if (ce != 0 && cn != 0) {
      const uint8_t c = cls[u + pw + 1];
      if (c != 0) relax(u + pw + 1, c, diag_cost, 1);
    }
    if (cw != 0 && cn != 0) {
      const uint8_t c = cls[u + pw - 1];
      if (c != 0) relax(u + pw - 1, c, diag_cost, 1);
    }
    if (ce != 0 && cs != 0) {
      const uint8_t c = cls[u - pw + 1];
      if (c != 0) relax(u - pw + 1, c, diag_cost, 1);
    }
    if (cw != 0 && cs != 0) {
      const uint8_t c = cls[u - pw - 1];
      if (c != 0) relax(u - pw - 1, c, diag_cost, 1);
    }
    settled = gu;
    if (on_settle(u, gu)) {
      stopped = true;
      break;
    }
  }
  for (int q = 0; q < 4; ++q) {
    queues.head[q] = head[q];
    queues.tail[q] = tail[q];
  }
  queues.settled_cost = settled;
  queues.done = !stopped;
  return stopped;
}

}  // namespace dexplore::field_search
