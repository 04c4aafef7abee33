#pragma once
/// @file peer_scan_union.h
/// What the peers' freshest plans will see, kept marked in a PredictedMap for
/// every MCTS rollout. Every rollout replays the same plans, so their scans
/// are marked once, not per rollout. Marks persist across planner syncs: only
/// the scans of sensor cells that joined or left the plans, or that a new
/// obstacle may shadow, change. And they are lazy: a scan is marked only once
/// a rollout looks at a tile within its range (EnsureAround), so the plans of
/// peers far away cost nothing.

#include <cstdint>
#include <vector>

#include "dexplore/planners/predicted_map.h"

namespace dexplore {

class PeerScanUnion {
 public:
  /// Makes the plans' scans those from `sensors` (cell indices of their
  /// waypoints; duplicates and any order allowed). Call right after
  /// map->Reset(): its newly_occupied() cells mark the scans that may have
  /// shrunk. Every call must pass the same map (or Forget() first).
  void Update(PredictedMap* map, const std::vector<int32_t>& sensors);
  /// Marks every scan that can reach a cell of the box (cell coordinates,
  /// inclusive; clipped to the grid). After it, the map's cells in the box are
  /// known in every rollout exactly where some plan's scan reaches them.
  void EnsureAround(PredictedMap* map, int x0, int y0, int x1, int y1);
  /// Drops everything without touching a map (the map was replaced).
  void Forget();
  /// Sensor cells of the plans now (sorted, unique).
  const std::vector<int32_t>& active() const { return active_; }

 private:
  // What a scan from one sensor cell reaches (unknown in the base when computed): exact
  // until an obstacle appears within its range.
  struct Scan {
    std::vector<int32_t> cells;
    uint64_t computed_at = 0;  // obstacle_clock_ when Reach ran
    int32_t sensor = -1;       // -1: a free slot
    bool computed = false;
    bool active = false;  // in the plans now
    bool marked = false;  // its cells are added to the map (AddPeerScan)
  };
  static constexpr int kTileCells = 16;
  // Scans of sensors no longer in any plan are kept for when they return, up to this many
  // (about 3 MB at 8 m and 0.5 m).
  static constexpr size_t kMaxIdleScans = 1024;

  void Resize(const PredictedMap& map);
  int Tile(int x, int y) const { return (y / kTileCells) * tiles_x_ + x / kTileCells; }
  void InvalidateTilesNear(int32_t sensor);
  void MarkTile(PredictedMap* map, int tile);
  // Marks sensor `s`'s scan if it is within reach of the cell box (inclusive).
  void MarkIfNear(PredictedMap* map, int32_t s, int lo_x, int lo_y, int hi_x, int hi_y);
  void Unmark(PredictedMap* map, Scan* scan);
  bool Fresh(const Scan& scan) const;
  Scan& SlotFor(int32_t sensor);
  void DropIdle();

  int width_ = 0, height_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  int reach_cells_ = 0;  // a scan reaches at most this many cells from its sensor, per axis
  std::vector<int32_t> active_;  // sorted, unique
  std::vector<int32_t> slot_;    // per cell: index into scans_, or -1
  std::vector<Scan> scans_;
  std::vector<int32_t> free_slots_;
  size_t idle_ = 0;
  // Per tile: every active sensor within reach of it is marked (fresh as of the last Update).
  std::vector<uint8_t> tile_done_;
  // Per tile: obstacle_clock_ when an obstacle last appeared in it.
  std::vector<uint64_t> obstacle_tile_time_;
  uint64_t obstacle_clock_ = 0;
  std::vector<int32_t> next_;
  std::vector<int32_t> reached_;  // MarkTile's scratch for one scan
  // The active sensors by tile: tile t's are tile_sensors_[tile_sensor_begin_[t] .. [t + 1]).
  std::vector<int32_t> tile_sensor_begin_, tile_sensors_, fill_;
};

}  // namespace dexplore
