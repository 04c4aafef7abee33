#include "dexplore/navigation/lazy_distance_field.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "byte_words.h"
#include "field_search.h"

namespace dexplore {

struct LazyDistanceField::Scratch {
  PathPlanner::PaddedField field;
  PathPlanner::FieldQueues queues;
  std::vector<uint8_t> reachable;  // per padded cell: in the start's component
  std::vector<int32_t> flood;      // Reset()'s seeds
  std::vector<uint32_t> wanted;    // SettleNearest()'s count of cells per padded cell (zero between calls)
  uint64_t generation = 0;         // Reset()s on this thread so far
};

namespace {
// Not inlined: inlined, GCC recomputes a thread_local's address (a call into the dynamic
// linker, from a shared library) inside the loops instead of keeping it in a register.
__attribute__((noinline)) LazyDistanceField::Scratch& ThreadScratch() {
  static thread_local LazyDistanceField::Scratch scratch;
  return scratch;
}

// Whether reachable padded cell p's cost is final: the search has settled a cell costing at
// least as much, and every later step adds a positive cost to a settled one.
bool Final(const LazyDistanceField::Scratch& scratch, int32_t p) {
  return scratch.field.cost[static_cast<size_t>(p)] <= scratch.queues.settled_cost;
}
}  // namespace

bool LazyDistanceField::ready() const {
  // Queried for every cell a planner looks at: the thread's id, not its thread_local (whose
  // address costs a call into the dynamic linker from a shared library).
  return scratch_ != nullptr && owner_ == std::this_thread::get_id() && scratch_->generation == generation_;
}

LazyDistanceField::Scratch& LazyDistanceField::Owned() const {
  if (scratch_ == nullptr) throw std::logic_error("LazyDistanceField: Reset() it before asking for distances");
  if (!ready())
    throw std::logic_error("LazyDistanceField: the field was Reset() on another thread, or another field on this "
                           "thread was Reset() since; Reset() it again");
  return *scratch_;
}

void LazyDistanceField::Reset(const OccupancyGrid& belief, const std::vector<uint8_t>& inflated,
                              const Eigen::Vector2d& start, const PathOptions& options) {
  const int32_t s = field_search::CheckedStart(belief, inflated, start, options);
  if (std::isfinite(options.max_cost_m))
    throw std::invalid_argument("LazyDistanceField: max_cost_m must be infinite (a bounded field is "
                                "PathPlanner::DistanceField's)");
  Scratch& scratch = ThreadScratch();
  scratch_ = &scratch;
  owner_ = std::this_thread::get_id();
  generation_ = ++scratch.generation;  // any other field of this thread stops answering
  scratch.generation = generation_ + 1;  // and this one until the flood is done (the search below may throw)
  PathPlanner::PaddedField& field = scratch.field;
  const int32_t ps = field_search::BeginSearch(belief, inflated, s, options, field, scratch.queues);
  // The start's component, 4-connected through enterable cells (step class nonzero; the border
  // is blocked, so the flood needs no bounds checks), a row run at a time: each seed's run is
  // filled, and the runs beside it in the rows above and below become seeds.
  const int pw = belief.geometry().width + 2;
  scratch.reachable.assign(field.step_class.size(), 0);
  const uint8_t* cls = field.step_class.data();
  uint8_t* seen = scratch.reachable.data();
  std::vector<int32_t>& flood = scratch.flood;
  using byte_words::Load8, byte_words::NoZeroByte;  // step classes and seen flags are bytes
  auto open = [&](int32_t c) { return cls[c] != 0 && seen[c] == 0; };
  // Eight cells from c, all open / all closed (blocked, or all seen): open areas and walls
  // are crossed a word at a time (a cell at a time, the flood was 3 % of a 50-robot episode).
  const int32_t size = static_cast<int32_t>(field.step_class.size());
  auto all_open8 = [&](int32_t c) { return NoZeroByte(Load8(cls + c)) && Load8(seen + c) == 0; };
  auto all_closed8 = [&](int32_t c) { return Load8(cls + c) == 0 || Load8(seen + c) == 0x0101010101010101ull; };
  flood.clear();
  seen[ps] = 1;  // the start is left even if it is blocked
  for (const int32_t d : {1, -1, pw, -pw})
    if (open(ps + d)) flood.push_back(ps + d);
  while (!flood.empty()) {
    const int32_t seed = flood.back();
    flood.pop_back();
    if (seen[seed] != 0) continue;
    int32_t lo = seed, hi = seed;
    while (lo >= 8 && all_open8(lo - 8)) lo -= 8;
    while (open(lo - 1)) --lo;
    while (hi + 9 <= size && all_open8(hi + 1)) hi += 8;
    while (open(hi + 1)) ++hi;
    std::fill(seen + lo, seen + hi + 1, uint8_t{1});
    for (const int32_t row : {-pw, pw}) {
      const int32_t end = hi + row + 1;  // one past the run's last cell in this row
      for (int32_t c = lo + row; c < end;) {
        if (c + 8 <= end && all_closed8(c)) {
          c += 8;
        } else if (open(c)) {  // one seed per run
          flood.push_back(c);
          ++c;
          while (c + 8 <= end && all_open8(c)) c += 8;
          while (c < end && open(c)) ++c;
        } else {
          ++c;
        }
      }
    }
  }
  scratch.generation = generation_;
  geometry_ = belief.geometry();
  inflation_penalty_ = options.inflation_penalty;
}

int32_t LazyDistanceField::PaddedIndex(int32_t cell) const {
  if (cell < 0 || cell >= geometry_.size())
    throw std::out_of_range("LazyDistanceField: cell " + std::to_string(cell) + " lies outside the grid (0.." +
                            std::to_string(geometry_.size() - 1) + ")");
  return field_search::Padded(cell, geometry_.width);
}

bool LazyDistanceField::Reachable(int32_t cell) const { return Owned().reachable[PaddedIndex(cell)] != 0; }

bool LazyDistanceField::Settled(int32_t cell) const {
  const Scratch& scratch = Owned();
  const int32_t p = PaddedIndex(cell);
  return scratch.reachable[p] == 0 || Final(scratch, p);
}

float LazyDistanceField::Distance(int32_t cell) {
  Scratch& scratch = Owned();
  const int32_t p = PaddedIndex(cell);
  if (scratch.reachable[p] == 0) return PathPlanner::kUnreachable;
  const double* g = scratch.field.cost.data();
  if (!Final(scratch, p)) {
    const field_search::StepCosts steps(geometry_.resolution, inflation_penalty_);
    field_search::ContinueSearch(scratch.field, scratch.queues, steps, field_search::kInf,
                                 [&](int32_t, double cost) { return g[p] <= cost; });
  }
  return static_cast<float>(g[p]);
}

bool LazyDistanceField::SettleMore(const PathPlanner::SettleFn& settle) {
  if (!settle) throw std::invalid_argument("LazyDistanceField::SettleMore: settle must not be empty");
  Scratch& scratch = Owned();
  const field_search::StepCosts steps(geometry_.resolution, inflation_penalty_);
  const int w = geometry_.width;
  return field_search::ContinueSearch(scratch.field, scratch.queues, steps, field_search::kInf,
                                      [&](int32_t padded, double cost) {
                                        return settle(field_search::Unpadded(padded, w), cost);
                                      });
}

void LazyDistanceField::SettleNearest(const std::vector<int32_t>& cells, size_t k) {
  Scratch& scratch = Owned();
  if (k == 0 || cells.empty()) return;
  std::vector<int32_t> padded;  // all in the grid (PaddedIndex throws), before anything changes
  padded.reserve(cells.size());
  for (const int32_t cell : cells) padded.push_back(PaddedIndex(cell));
  if (scratch.wanted.size() != scratch.reachable.size()) scratch.wanted.assign(scratch.reachable.size(), 0);
  uint32_t* wanted = scratch.wanted.data();
  const double* g = scratch.field.cost.data();
  // The reachable cells settled already are counted now, the rest as the search settles them,
  // in nondecreasing cost. Unreachable ones are settled, and never among the nearest while a
  // reachable one is left.
  std::vector<float> known;
  size_t pending = 0;
  for (const int32_t p : padded) {
    if (scratch.reachable[p] == 0) continue;
    if (Final(scratch, p)) {
      known.push_back(static_cast<float>(g[p]));
    } else {
      ++wanted[p];
      ++pending;
    }
  }
  size_t settled = known.size();
  const size_t total = settled + pending;
  bool have_last = settled >= k;
  float last = 0.0f;  // the k-th nearest distance, once known
  if (have_last) {
    std::nth_element(known.begin(), known.begin() + static_cast<std::ptrdiff_t>(k - 1), known.end());
    last = known[k - 1];
  }
  if (settled < total) {
    // Settled in cost order, so the k-th counted is the k-th nearest. Past it, go on until the
    // search passes its distance as a float: a cell settled later could round to the same float
    // and tie. Once every cell is settled nothing is left to find.
    const field_search::StepCosts steps(geometry_.resolution, inflation_penalty_);
    field_search::ContinueSearch(scratch.field, scratch.queues, steps, field_search::kInf,
                                 [&](int32_t padded, double cost) {
                                   uint32_t& count = wanted[padded];
                                   if (count != 0) {
                                     settled += count;
                                     count = 0;
                                     if (settled == total) return true;
                                     if (!have_last && settled >= k) {
                                       have_last = true;
                                       last = static_cast<float>(cost);
                                       return false;
                                     }
                                   }
                                   return have_last && static_cast<float>(cost) > last;
                                 });
  }
  for (const int32_t p : padded) wanted[p] = 0;
}

}  // namespace dexplore
