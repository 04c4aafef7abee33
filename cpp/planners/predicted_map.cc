#include "dexplore/planners/predicted_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "dexplore/map/grid_traversal.h"

namespace dexplore {

namespace {
// Cells a beam from the centre of cell (0, 0) crosses within `reach` cell
// lengths, the start cell first: the lidar's cells (GridTraversal), so a
// rollout sees what the real sensor would, corners included.
std::vector<TraversedCell> RayCells(double angle, double reach) {
  std::vector<TraversedCell> cells;
  GridTraversal walk({0.5, 0.5}, {std::cos(angle), std::sin(angle)}, reach);
  for (TraversedCell cell; walk.Next(&cell);) cells.push_back(cell);
  return cells;
}
}  // namespace

PredictedMap::PredictedMap(const GridGeometry& geometry, int beams, double range_m)
    : geometry_(geometry), beams_(beams), range_m_(range_m) {
  if (beams < 1) throw std::invalid_argument("PredictedMap: rollout beams must be >= 1");
  if (!(range_m > 0.0) || !std::isfinite(range_m)) throw std::invalid_argument("PredictedMap: range must be positive (metres)");
  if (geometry.width <= 0 || geometry.height <= 0 || !(geometry.resolution > 0.0))
    throw std::invalid_argument("PredictedMap: empty grid geometry");
  const double reach = range_m / geometry.resolution;
  if (reach > 30000.0) throw std::invalid_argument("PredictedMap: range too large for the resolution");

  struct Tmp {
    int dx, dy;
    bool first_side;  // the first side cell of a corner in some beam
    std::vector<int> children;
  };
  std::vector<Tmp> tmp{{0, 0, false, {}}};
  for (int b = 0; b < beams; ++b) {
    const std::vector<TraversedCell> cells = RayCells(2.0 * M_PI * b / beams, reach);
    ray_cells_ += static_cast<int>(cells.size());
    int cur = 0;
    for (size_t i = 1; i < cells.size(); ++i) {
      const TraversedCell& cell = cells[i];
      int next = -1;
      for (int c : tmp[static_cast<size_t>(cur)].children)
        if (tmp[static_cast<size_t>(c)].dx == cell.x && tmp[static_cast<size_t>(c)].dy == cell.y) next = c;
      if (next < 0) {
        next = static_cast<int>(tmp.size());
        tmp.push_back({cell.x, cell.y, false, {}});
        tmp[static_cast<size_t>(cur)].children.push_back(next);
      }
      tmp[static_cast<size_t>(next)].first_side |=
          cell.entry == CellEntry::kCornerSide && cells[i - 1].entry != CellEntry::kCornerSide;
      cur = next;
    }
  }
  // Pre-order flattening; `skip` jumps over a subtree (a blocked beam prefix).
  nodes_.reserve(tmp.size());
  std::vector<std::pair<int, int>> deltas;  // (dx, dy) per node
  std::vector<int> todo{0};
  std::vector<size_t> flat_of(tmp.size());
  while (!todo.empty()) {
    const int t = todo.back();
    todo.pop_back();
    flat_of[static_cast<size_t>(t)] = nodes_.size();
    const Tmp& n = tmp[static_cast<size_t>(t)];
    nodes_.push_back({0, 0});
    deltas.push_back({n.dx, n.dy});
    first_side_.push_back(n.first_side ? 1 : 0);
    reach_ = std::max({reach_, std::abs(n.dx), std::abs(n.dy)});
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) todo.push_back(*it);
  }
  // The state is padded by a margin no beam crosses, so a scan never leaves the array.
  pad_ = reach_ + 1;
  padded_width_ = geometry_.width + 2 * pad_;
  const size_t padded_size = static_cast<size_t>(padded_width_) * static_cast<size_t>(geometry_.height + 2 * pad_);
  // Subtree sizes bottom-up: in pre-order a node's subtree is contiguous.
  std::vector<int> subtree(tmp.size(), 1);
  for (size_t t = tmp.size(); t-- > 0;)
    for (int c : tmp[t].children) subtree[t] += subtree[static_cast<size_t>(c)];
  for (size_t t = 0; t < tmp.size(); ++t) {
    const size_t f = flat_of[t];
    nodes_[f].skip = static_cast<int32_t>(f + static_cast<size_t>(subtree[t]));
    static_assert(sizeof(Stamp) == 2, "TrieNode::offset() halves byte_offset");
    nodes_[f].byte_offset = 2 * (deltas[f].second * padded_width_ + deltas[f].first);
  }
  // Row runs of the distinct cells (a cell several beams cross is listed once).
  std::vector<std::pair<int, int>> cells;  // (dy, dx)
  cells.reserve(deltas.size());
  for (const auto& d : deltas) cells.emplace_back(d.second, d.first);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (size_t i = 0; i < cells.size();) {
    size_t j = i + 1;
    while (j < cells.size() && cells[j].first == cells[i].first && cells[j].second == cells[j - 1].second + 1) ++j;
    runs_.push_back({cells[i].first * padded_width_ + cells[i].second, static_cast<int32_t>(j - i)});
    i = j;
  }
  obstacle_tiles_x_ = (geometry_.width + kObstacleTile - 1) / kObstacleTile;
  obstacle_count_.assign(
      static_cast<size_t>(obstacle_tiles_x_) * static_cast<size_t>((geometry_.height + kObstacleTile - 1) / kObstacleTile), 0u);
  unknown_count_.assign(obstacle_count_.size(), 0u);  // all unknown, as base_ below says
  for (int y = 0; y < geometry_.height; ++y)
    for (int x = 0; x < geometry_.width; ++x) ++unknown_count_[static_cast<size_t>((y / kObstacleTile) * obstacle_tiles_x_ + x / kObstacleTile)];
  state_.assign(padded_size, kOutside);
  for (int y = 0; y < geometry_.height; ++y)
    std::fill_n(state_.begin() + IdOf(y * geometry_.width), geometry_.width, Stamp{0});
  base_.assign(static_cast<size_t>(geometry_.size()), 0u);  // all unknown, as state_ says
  peer_refs_.assign(padded_size, 0u);
  reach_stamp_.assign(padded_size, 0u);
}

void PredictedMap::Reset(const OccupancyGrid& belief) {
  if (!(belief.geometry() == geometry_)) throw std::invalid_argument("PredictedMap::Reset: belief geometry differs");
  // Between two Resets a belief changes in a few cells (the last tick's scans and patches):
  // compare eight cells at a time and take only those that differ (in index order).
  const uint8_t* now = belief.cells().data();
  const uint8_t* was = base_.data();
  const size_t n = base_.size();
  newly_occupied_.clear();
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t a, b;
    std::memcpy(&a, now + i, sizeof a);
    std::memcpy(&b, was + i, sizeof b);
    if (a == b) continue;
    for (size_t k = i; k < i + 8; ++k)
      if (now[k] != was[k]) TakeBaseCell(k, now[k]);
  }
  for (; i < n; ++i)
    if (now[i] != was[i]) TakeBaseCell(i, now[i]);
  BeginRollout();  // the overlay of the last rollout is gone
}

void PredictedMap::TakeBaseCell(size_t i, uint8_t value) {
  const size_t id = static_cast<size_t>(IdOf(static_cast<int>(i)));
  const Stamp v = value == 0 ? (peer_refs_[id] != 0 ? kPeer : Stamp{0}) : (value == 1 ? kFree : kOccupied);
  const int x = static_cast<int>(i % static_cast<size_t>(geometry_.width)), y = static_cast<int>(i / static_cast<size_t>(geometry_.width));
  const size_t tile = static_cast<size_t>((y / kObstacleTile) * obstacle_tiles_x_ + x / kObstacleTile);
  if ((value == 0) != (base_[i] == 0)) value == 0 ? ++unknown_count_[tile] : --unknown_count_[tile];
  if ((v == kOccupied) != (state_[id] == kOccupied)) {
    uint16_t& count = obstacle_count_[tile];
    if (v == kOccupied) {
      newly_occupied_.push_back(static_cast<int32_t>(i));
      ++count;
    } else {
      --count;
    }
  }
  state_[id] = v;
  base_[i] = value;
}

void PredictedMap::RestartEpochs() {
  for (Stamp& v : state_)
    if (v < kPeer) v = 0;
  epoch_ = 1;
}

int PredictedMap::Sense(const Eigen::Vector2d& position) {
  const double fx = (position.x() - geometry_.origin.x()) / geometry_.resolution;
  const double fy = (position.y() - geometry_.origin.y()) / geometry_.resolution;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return 0;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  if (FootprintKnown(cx, cy)) return 0;  // every cell it could see is free or occupied in the base
  return FootprintClear(cx, cy) ? SenseClear(cx, cy) : SenseFrom(cx, cy);
}

bool PredictedMap::FootprintNone(const std::vector<uint16_t>& count, int cx, int cy) const {
  // Tiles of the grid only: beyond it lies the margin, which stops beams as the
  // grid's edge does (a straight beam that left the grid never comes back).
  const int tx0 = std::max(cx - reach_, 0) / kObstacleTile, tx1 = std::min(cx + reach_, geometry_.width - 1) / kObstacleTile;
  const int ty0 = std::max(cy - reach_, 0) / kObstacleTile, ty1 = std::min(cy + reach_, geometry_.height - 1) / kObstacleTile;
  for (int ty = ty0; ty <= ty1; ++ty) {
    const uint16_t* row = count.data() + static_cast<ptrdiff_t>(ty) * obstacle_tiles_x_;
    for (int tx = tx0; tx <= tx1; ++tx)
      if (row[tx] != 0) return false;
  }
  return true;
}

bool PredictedMap::BaseClearIn(int x0, int y0, int x1, int y1) const {
  for (int ty = y0 / kObstacleTile; ty <= y1 / kObstacleTile; ++ty) {
    const uint16_t* row = obstacle_count_.data() + static_cast<ptrdiff_t>(ty) * obstacle_tiles_x_;
    for (int tx = x0 / kObstacleTile; tx <= x1 / kObstacleTile; ++tx)
      if (row[tx] != 0) return false;
  }
  return true;
}

int PredictedMap::SenseClear(int cx, int cy) {
  Stamp* const base = state_.data() + IdOf(cy * geometry_.width + cx);
  const Stamp epoch = epoch_;
  int gained = 0;
  for (const RowRun& run : runs_) gained += MarkSpan(base + run.offset, run.length, epoch);
  return gained;
}

// A beam stops at a cell known occupied (its subtree is skipped). Off the grid
// (the padding) it stops too, except after the first side cell of a corner: at a
// corner on the border the second side may still be inside.
int PredictedMap::SenseFrom(int cx, int cy) {
  char* base = reinterpret_cast<char*>(state_.data() + IdOf(cy * geometry_.width + cx));
#if defined(__GNUC__)
  // One register for the base: else GCC keeps the array and the sensor's offset apart and
  // adds both to every node's offset (two instructions of the walk's eleven).
  asm("" : "+r"(base));
#endif
  const Stamp epoch = epoch_;
  const TrieNode* const nodes = nodes_.data();
  const TrieNode* const end = nodes + nodes_.size();
  const uint8_t* const first_side = first_side_.data();
  int gained = 0;
  for (const TrieNode* node = nodes; node < end;) {
    Stamp& v = *reinterpret_cast<Stamp*>(base + node->byte_offset);
    if (v >= kOccupied) {
      node = v == kOutside && first_side[node - nodes] ? node + 1 : nodes + node->skip;
      continue;
    }
    gained += v < epoch;
    v = v < epoch ? epoch : v;
    ++node;
  }
  return gained;
}

}  // namespace dexplore

namespace dexplore {

bool PredictedMap::SensorCell(const Eigen::Vector2d& position, int* cx, int* cy) const {
  const double fx = (position.x() - geometry_.origin.x()) / geometry_.resolution;
  const double fy = (position.y() - geometry_.origin.y()) / geometry_.resolution;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < geometry_.width && fy < geometry_.height)) return false;
  *cx = static_cast<int>(fx);
  *cy = static_cast<int>(fy);
  return true;
}

void PredictedMap::Reach(const Eigen::Vector2d& position, std::vector<int32_t>* cells) {
  int cx, cy;
  if (!SensorCell(position, &cx, &cy) || FootprintKnown(cx, cy)) return;  // it reports base-unknown cells only
  if (FootprintClear(cx, cy))
    ReachClear<false>(cx, cy, cells);
  else
    ReachFrom<false>(cx, cy, cells);
}

void PredictedMap::ToRuns(std::vector<int32_t>* cells, std::vector<IdRun>* runs) const {
  // A gap of known cells longer than this costs the marks more than a new run does.
  constexpr int32_t kMaxBridge = 16;
  runs->clear();
  std::sort(cells->begin(), cells->end());
  const Stamp* const state = state_.data();
  for (size_t i = 0; i < cells->size();) {
    int32_t first = (*cells)[i], last = first;
    size_t j = i + 1;
    for (; j < cells->size(); ++j) {
      const int32_t next = (*cells)[j];
      if (next == last) continue;  // a repeat
      if (next - last - 1 > kMaxBridge) break;
      bool known = true;
      for (int32_t c = last + 1; c < next && known; ++c) known = state[c] >= kFree;
      if (!known) break;
      last = next;
    }
    runs->push_back({first, last - first + 1});
    i = j;
  }
}

bool PredictedMap::ReachesUnknown(const Eigen::Vector2d& position) const {
  int cx, cy;
  if (!SensorCell(position, &cx, &cy) || FootprintKnown(cx, cy)) return false;
  return FootprintClear(cx, cy) ? ReachClear<true>(cx, cy, nullptr) : ReachFrom<true>(cx, cy, nullptr);
}

template <bool kFirstOnly>
bool PredictedMap::ReachClear(int cx, int cy, std::vector<int32_t>* cells) const {
  const int32_t center = IdOf(cy * geometry_.width + cx);
  const Stamp* const state = state_.data();
  uint32_t* const stamp = reach_stamp_.data();
  const uint32_t reach_epoch = reach_epoch_;
  const auto visit = [&](int32_t c) {
    if (state[c] >= kFree) return false;
    if (kFirstOnly) return true;
    if (stamp[c] != reach_epoch) {
      stamp[c] = reach_epoch;
      cells->push_back(c);
    }
    return false;
  };
  // Most of a scan's cells are known in the base: four stamps at a time, skipped when all
  // are (>= kFree, that is ~v is 0, 1 or 2: no bit above the lowest two, and not both).
  static_assert(sizeof(Stamp) == 2 && kFree == 0xFFFD, "the four-cell test reads 16-bit stamps >= 0xFFFD");
  constexpr uint64_t kHigh14 = 0xFFFCFFFCFFFCFFFCull, kLowBit = 0x0001000100010001ull;
  for (const RowRun& run : runs_) {
    int32_t c = center + run.offset;
    const int32_t end = c + run.length;
    for (; c + 4 <= end; c += 4) {
      uint64_t w;
      std::memcpy(&w, state + c, sizeof w);
      const uint64_t v = ~w;
      if ((v & kHigh14) == 0 && (v & (v >> 1) & kLowBit) == 0) continue;
      for (int k = 0; k < 4; ++k)
        if (visit(c + k)) return true;
    }
    for (; c < end; ++c)
      if (visit(c)) return true;
  }
  return false;
}

// The walk of SenseFrom (same skips at occupied cells and off the grid), reading only.
template <bool kFirstOnly>
bool PredictedMap::ReachFrom(int cx, int cy, std::vector<int32_t>* cells) const {
  const int32_t center = IdOf(cy * geometry_.width + cx);
  const Stamp* const state = state_.data();
  uint32_t* const stamp = reach_stamp_.data();
  const uint32_t reach_epoch = reach_epoch_;
  const TrieNode* const nodes = nodes_.data();
  const TrieNode* const end = nodes + nodes_.size();
  const uint8_t* const first_side = first_side_.data();
  const char* const base = reinterpret_cast<const char*>(state + center);
  for (const TrieNode* node = nodes; node < end;) {
    const Stamp v = *reinterpret_cast<const Stamp*>(base + node->byte_offset);
    if (v >= kOccupied) {
      node = v == kOutside && first_side[node - nodes] ? node + 1 : nodes + node->skip;
      continue;
    }
    if (v < kFree) {
      if (kFirstOnly) return true;
      const int32_t c = center + node->offset();
      if (stamp[c] != reach_epoch) {
        stamp[c] = reach_epoch;
        cells->push_back(c);
      }
    }
    ++node;
  }
  return false;
}

}  // namespace dexplore
