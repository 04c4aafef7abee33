#pragma once
/// @file predicted_map.h
/// The predicted belief map of MCTS rollouts: the robot's belief plus what
/// optimistic simulated scans would add. It is an overlay on a per-cell stamp
/// array, never a copy: starting a new rollout clears the overlay in O(1).

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// Optimistic simulated lidar on a predicted map. A beam passes free and
/// unknown cells (unknown is assumed free), stops at the first cell known
/// occupied in the belief, and marks every cell it reaches as known in the
/// prediction. Its beams cross the cells the Lidar's beams cross (both walk
/// GridTraversal from the sensor cell's centre): through an exact cell corner
/// a beam stops at either side cell known occupied, so with the same beams,
/// range and grid a rollout predicts what the lidar would observe. The beams
/// of a scan share their common prefixes (a ray trie walked as one flat
/// array), so a cell near the sensor is tested once.
class PredictedMap {
 public:
  /// Rays for `beams` beams (beam 0 along +x) of `range_m` metres on the
  /// given geometry. @throws std::invalid_argument if beams < 1, range_m <= 0
  /// or the geometry is empty.
  PredictedMap(const GridGeometry& geometry, int beams, double range_m);

  /// Takes a new belief (same geometry) as the base and clears the overlay;
  /// peer scans (AddPeerScan) stay. Only cells whose belief value changed since
  /// the last Reset are touched: O(cells / 8) to find them, plus the changes.
  /// @throws std::invalid_argument if the geometry differs.
  void Reset(const OccupancyGrid& belief);

  /// Clears the overlay (the prediction equals the base again). O(1).
  void BeginRollout() {
    if (++epoch_ >= kPeer) RestartEpochs();
  }

  /// Optimistic scan from `position` (metres) into the overlay. Returns the
  /// number of cells that became known in the prediction. A sensor outside
  /// the grid or on a cell known occupied observes nothing.
  int Sense(const Eigen::Vector2d& position);

  /// Starts a new Reach() collection (cells are reported once per collection).
  void BeginReach() {
    if (++reach_epoch_ == 0) {
      std::fill(reach_stamp_.begin(), reach_stamp_.end(), 0u);
      reach_epoch_ = 1;
    }
  }
  /// Appends to `cells` every cell an optimistic scan from `position` would
  /// reach that is unknown in the base, not yet reported since BeginReach().
  /// MarkKnown() of the collected cells then equals Sense() at each position
  /// (marks never block beams), so a replayed plan can be cached as a list.
  /// Cells are this map's cell ids (see IdOf), for MarkKnown and AddPeerScan.
  void Reach(const Eigen::Vector2d& position, std::vector<int32_t>* cells);
  /// True iff no cell of the base is occupied in the grid's 8 x 8-cell tiles that
  /// cover the box of cells [x0, x1] x [y0, y1] (inclusive; it must lie on the grid).
  /// O(tiles), from the counts Reset() keeps.
  bool BaseClearIn(int x0, int y0, int x1, int y1) const;
  /// True iff Reach() from `position` after a BeginReach() would report a cell:
  /// some cell an optimistic scan reaches is unknown in the base. Stops at the
  /// first such cell; leaves the Reach() collection alone.
  bool ReachesUnknown(const Eigen::Vector2d& position) const;
  /// Marks cells (ids from Reach) known in the overlay (cells known in the base are left alone)
  /// and returns how many became known: with the Reach() list of one position, exactly what
  /// Sense() there would mark and return, as long as the list is valid (see Reach).
  int MarkKnown(const std::vector<int32_t>& cells) {
    Stamp* s = state_.data();
    const Stamp epoch = epoch_;
    int gained = 0;
    for (const int32_t c : cells) {
      const Stamp v = s[c];
      gained += v < epoch;
      s[c] = v < epoch ? epoch : v;
    }
    return gained;
  }
  /// Consecutive cell ids [first, first + length), for MarkRuns.
  struct IdRun {
    int32_t first;
    int32_t length;
  };
  /// The cells of Reach() lists (ids, any order, repeats allowed) as runs of consecutive
  /// ids, for MarkRuns(): sorted, and bridged over short gaps of cells known in the base
  /// (marks leave a known cell alone, and a known cell never becomes unknown again), so
  /// that marking them vectorises as a clear scan does. Sorts `cells` in place.
  void ToRuns(std::vector<int32_t>* cells, std::vector<IdRun>* runs) const;
  /// MarkKnown() of the cells that ToRuns() made `runs` from: the same marks and count.
  int MarkRuns(const std::vector<IdRun>& runs) {
    int gained = 0;
    for (const IdRun& run : runs) gained += MarkSpan(state_.data() + run.first, run.length, epoch_);
    return gained;
  }
  /// Marks cells known for every rollout until RemovePeerScan() of the same
  /// list: a set every rollout would mark anyway (a scan of a peer's freshest
  /// plan), so rollouts start with it in O(1). Scans are reference-counted per
  /// cell: a cell stays marked while any added scan holds it. Reach() still
  /// treats marked cells as unknown in the base (it answers for the belief alone).
  void AddPeerScan(const std::vector<int32_t>& cells) {
    Stamp* s = state_.data();
    uint16_t* refs = peer_refs_.data();
    for (const int32_t c : cells)
      if (refs[c]++ == 0 && s[c] < kPeer) s[c] = kPeer;
  }
  /// Undoes one AddPeerScan() of the same list.
  void RemovePeerScan(const std::vector<int32_t>& cells) {
    Stamp* s = state_.data();
    uint16_t* refs = peer_refs_.data();
    for (const int32_t c : cells)
      if (--refs[c] == 0 && s[c] == kPeer) s[c] = 0;
  }
  /// Cells (grid indices) that became occupied in the last Reset() (a cached
  /// Reach() list stays exact unless one of them lies within its scans' range).
  const std::vector<int32_t>& newly_occupied() const { return newly_occupied_; }

  /// True iff cell `index` is known in the prediction (base or overlay).
  bool IsKnown(int index) const {
    const Stamp v = state_[static_cast<size_t>(IdOf(index))];
    return v >= kPeer || v == epoch_;
  }
  /// True iff cell `index` is occupied in the base belief.
  bool IsOccupied(int index) const { return state_[static_cast<size_t>(IdOf(index))] == kOccupied; }
  /// The id (Reach, MarkKnown) of the cell with grid index `index`: the state is
  /// stored with a margin around the grid that scans never cross, so that a scan
  /// near the border needs no bounds checks.
  int32_t IdOf(int index) const {
    const int y = index / geometry_.width;
    return index + y * 2 * pad_ + pad_ * padded_width_ + pad_;
  }
  /// The grid index of a cell id (the inverse of IdOf).
  int GridIndexOf(int32_t id) const {
    const int y = id / padded_width_ - pad_, x = id % padded_width_ - pad_;
    return y * geometry_.width + x;
  }

  const GridGeometry& geometry() const { return geometry_; }
  int beams() const { return beams_; }
  double range_m() const { return range_m_; }
  /// The farthest a scan reaches from its sensor cell along x or y, cells: only a cell
  /// that turns occupied within this many cells of a position can change its Reach() list.
  int reach_cells() const { return reach_; }
  /// Cells in the ray trie (distinct cells one scan can visit).
  int trie_size() const { return static_cast<int>(nodes_.size()); }
  /// Cells the rays of beam-by-beam marching would visit (for comparison).
  int ray_cells() const { return ray_cells_; }

 private:
  // 16-bit stamps keep the state of a 200 x 200 map in L2 (epochs restart every 65532 rollouts).
  using Stamp = uint16_t;
  static constexpr Stamp kOutside = 0xFFFF;  // the margin around the grid
  static constexpr Stamp kOccupied = 0xFFFE;
  static constexpr Stamp kFree = 0xFFFD;
  static constexpr Stamp kPeer = 0xFFFC;  // unknown in the base, known in every rollout (AddPeerScan)
  // Marks `length` consecutive cells seen in rollout `epoch`; returns how many were not yet
  // (SenseClear's rows and MarkRuns' runs). Branch-free, so it vectorises.
  static int MarkSpan(Stamp* cells, int32_t length, Stamp epoch) {
    int gained = 0;
    for (int32_t k = 0; k < length; ++k) {
      const Stamp v = cells[k];
      gained += v < epoch;
      cells[k] = v < epoch ? epoch : v;
    }
    return gained;
  }
  struct TrieNode {
    int32_t byte_offset;  // the cell's offset from the sensor cell in bytes of state_ (saves the walks a scaling)
    int32_t skip;         // index of the first node after this node's subtree
    // In cell ids (byte_offset is even; >> is arithmetic on every compiler we build with, and C++20's).
    int32_t offset() const { return byte_offset >> 1; }
  };
  // The trie's distinct cells as runs along rows: with no obstacle near the sensor no beam
  // is blocked, and a scan visits exactly these cells (SenseClear, ReachClear).
  struct RowRun {
    int32_t offset;  // id offset of the run's first cell from the sensor cell
    int32_t length;
  };
  // Occupancy is counted per kObstacleTile x kObstacleTile cells to find clear footprints.
  static constexpr int kObstacleTile = 8;
  void RestartEpochs();
  void TakeBaseCell(size_t i, uint8_t value);
  // Sense() from the sensor cell (the ray trie); out of line, so the loop gets the registers.
  [[gnu::noinline]] int SenseFrom(int cx, int cy);
  // No cell of the base is occupied in the grid's tiles around the sensor cell (cx, cy).
  bool FootprintClear(int cx, int cy) const { return FootprintNone(obstacle_count_, cx, cy); }
  // No cell of the base is unknown there: a scan from (cx, cy) gains and reaches nothing.
  bool FootprintKnown(int cx, int cy) const { return FootprintNone(unknown_count_, cx, cy); }
  bool FootprintNone(const std::vector<uint16_t>& count, int cx, int cy) const;
  // Sense() and Reach() from a sensor cell with a clear footprint, run by run.
  int SenseClear(int cx, int cy);
  template <bool kFirstOnly>
  bool ReachClear(int cx, int cy, std::vector<int32_t>* cells) const;
  // Reach() from the sensor cell, `kFirstOnly`: stop at the first base-unknown
  // cell (ReachesUnknown) and report nothing; returns whether one was found.
  template <bool kFirstOnly>
  bool ReachFrom(int cx, int cy, std::vector<int32_t>* cells) const;
  // The sensor cell of `position`, false if it lies outside the grid.
  bool SensorCell(const Eigen::Vector2d& position, int* cx, int* cy) const;

  GridGeometry geometry_;
  int beams_;
  double range_m_;
  int reach_ = 0;
  int ray_cells_ = 0;
  int pad_ = 0;           // margin around the grid in the state, cells (> reach_)
  int padded_width_ = 0;  // row length of the state
  std::vector<TrieNode> nodes_;
  // Per node: 1 if it is the first side cell of a corner in some beam. Off the
  // grid a node's subtree is skipped (a beam that left the grid never comes
  // back), except after such a cell: at a corner on the border the second
  // side may still be inside. Read only off the grid, so kept apart.
  std::vector<uint8_t> first_side_;
  std::vector<RowRun> runs_;
  int obstacle_tiles_x_ = 0;
  std::vector<uint16_t> obstacle_count_;  // per obstacle tile: cells occupied in the base
  std::vector<uint16_t> unknown_count_;   // per obstacle tile: cells unknown in the base
  // Per id (padded grid): kOutside, kOccupied / kFree from the base, kPeer, else the epoch it was last seen in.
  std::vector<Stamp> state_;
  std::vector<uint8_t> base_;       // the belief's cells at the last Reset (to find what changed)
  std::vector<uint16_t> peer_refs_;  // per id: added peer scans that hold it (AddPeerScan)
  Stamp epoch_ = 1;
  mutable std::vector<uint32_t> reach_stamp_;  // written by ReachFrom (only when collecting)
  uint32_t reach_epoch_ = 0;
  std::vector<int32_t> newly_occupied_;
};

}  // namespace dexplore
