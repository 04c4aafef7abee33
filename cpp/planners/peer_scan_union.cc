#include "dexplore/planners/peer_scan_union.h"

#include <algorithm>
#include <cmath>

namespace dexplore {

void PeerScanUnion::Forget() {
  active_.clear();
  tile_sensor_begin_.clear();
  tile_sensors_.clear();
  slot_.clear();
  scans_.clear();
  free_slots_.clear();
  idle_ = 0;
  tile_done_.clear();
  obstacle_tile_time_.clear();
  width_ = height_ = 0;
}

void PeerScanUnion::Resize(const PredictedMap& map) {
  const GridGeometry& g = map.geometry();
  if (g.width == width_ && g.height == height_) return;
  Forget();
  width_ = g.width;
  height_ = g.height;
  tiles_x_ = (width_ + kTileCells - 1) / kTileCells;
  tiles_y_ = (height_ + kTileCells - 1) / kTileCells;
  // Every cell a scan reaches lies within range_m of its sensor (plus a cell of slack).
  reach_cells_ = static_cast<int>(std::ceil(map.range_m() / g.resolution)) + 2;
  slot_.assign(static_cast<size_t>(width_) * static_cast<size_t>(height_), -1);
  tile_done_.assign(static_cast<size_t>(tiles_x_ * tiles_y_), 0);
  obstacle_tile_time_.assign(tile_done_.size(), 0);
}

PeerScanUnion::Scan& PeerScanUnion::SlotFor(int32_t sensor) {
  int32_t& slot = slot_[static_cast<size_t>(sensor)];
  if (slot < 0) {
    if (free_slots_.empty()) {
      slot = static_cast<int32_t>(scans_.size());
      scans_.emplace_back();
    } else {
      slot = free_slots_.back();
      free_slots_.pop_back();
    }
    scans_[static_cast<size_t>(slot)].sensor = sensor;
  }
  return scans_[static_cast<size_t>(slot)];
}

void PeerScanUnion::Unmark(PredictedMap* map, Scan* scan) {
  if (!scan->marked) return;
  map->RemovePeerScan(scan->cells);
  scan->marked = false;
}

void PeerScanUnion::InvalidateTilesNear(int32_t sensor) {
  const int sx = sensor % width_, sy = sensor / width_;
  const int tx0 = std::max(0, sx - reach_cells_) / kTileCells, tx1 = std::min(width_ - 1, sx + reach_cells_) / kTileCells;
  const int ty0 = std::max(0, sy - reach_cells_) / kTileCells, ty1 = std::min(height_ - 1, sy + reach_cells_) / kTileCells;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) tile_done_[static_cast<size_t>(ty * tiles_x_ + tx)] = 0;
}

bool PeerScanUnion::Fresh(const Scan& scan) const {
  if (!scan.computed) return false;
  const int sx = scan.sensor % width_, sy = scan.sensor / width_;
  const int tx0 = std::max(0, sx - reach_cells_) / kTileCells, tx1 = std::min(width_ - 1, sx + reach_cells_) / kTileCells;
  const int ty0 = std::max(0, sy - reach_cells_) / kTileCells, ty1 = std::min(height_ - 1, sy + reach_cells_) / kTileCells;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx)
      if (obstacle_tile_time_[static_cast<size_t>(ty * tiles_x_ + tx)] > scan.computed_at) return false;
  return true;
}

void PeerScanUnion::Update(PredictedMap* map, const std::vector<int32_t>& wanted) {
  Resize(*map);
  const std::vector<int32_t>& blocked = map->newly_occupied();
  if (!blocked.empty()) {
    ++obstacle_clock_;
    for (const int32_t c : blocked) obstacle_tile_time_[static_cast<size_t>(Tile(c % width_, c / width_))] = obstacle_clock_;
  }
  next_.assign(wanted.begin(), wanted.end());
  std::sort(next_.begin(), next_.end());
  next_.erase(std::unique(next_.begin(), next_.end()), next_.end());

  // One walk over both sorted lists: sensors that left, stayed or joined.
  size_t a = 0, b = 0;
  while (a < active_.size() || b < next_.size()) {
    const bool left = b == next_.size() || (a < active_.size() && active_[a] < next_[b]);
    const bool joined = a == active_.size() || (b < next_.size() && next_[b] < active_[a]);
    if (left) {  // its marks go; a tile it was done for stays done (one sensor fewer to mark)
      Scan& scan = scans_[static_cast<size_t>(slot_[static_cast<size_t>(active_[a++])])];
      Unmark(map, &scan);
      scan.active = false;
      ++idle_;
    } else if (joined) {  // tiles within its reach now lack it
      const int32_t s = next_[b++];
      const bool known = slot_[static_cast<size_t>(s)] >= 0;
      Scan& scan = SlotFor(s);
      if (known) --idle_;
      scan.active = true;
      InvalidateTilesNear(s);
    } else {  // stayed: a new obstacle within its range may shadow part of its scan
      Scan& scan = scans_[static_cast<size_t>(slot_[static_cast<size_t>(active_[a])])];
      if (scan.marked && !blocked.empty() && !Fresh(scan)) {
        Unmark(map, &scan);
        InvalidateTilesNear(scan.sensor);
      }
      ++a, ++b;
    }
  }
  active_.swap(next_);
  if (idle_ > kMaxIdleScans) DropIdle();
  // The active sensors by tile (counting sort, so each tile's list stays sorted).
  const size_t tiles = tile_done_.size();
  tile_sensor_begin_.assign(tiles + 1, 0);
  for (const int32_t sensor : active_)
    ++tile_sensor_begin_[static_cast<size_t>(Tile(sensor % width_, sensor / width_)) + 1];
  for (size_t t = 0; t < tiles; ++t) tile_sensor_begin_[t + 1] += tile_sensor_begin_[t];
  tile_sensors_.resize(active_.size());
  fill_.assign(tile_sensor_begin_.begin(), tile_sensor_begin_.end() - 1);
  for (const int32_t sensor : active_)
    tile_sensors_[static_cast<size_t>(fill_[static_cast<size_t>(Tile(sensor % width_, sensor / width_))]++)] = sensor;
}

void PeerScanUnion::DropIdle() {  // bounded memory: idle scans are recomputed when they return
  for (size_t i = 0; i < scans_.size(); ++i) {
    Scan& scan = scans_[i];
    if (scan.sensor < 0 || scan.active) continue;
    slot_[static_cast<size_t>(scan.sensor)] = -1;
    scan = Scan{};
    free_slots_.push_back(static_cast<int32_t>(i));
  }
  idle_ = 0;
}

void PeerScanUnion::EnsureAround(PredictedMap* map, int x0, int y0, int x1, int y1) {
  if (active_.empty()) return;
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, width_ - 1), y1 = std::min(y1, height_ - 1);
  if (x0 > x1 || y0 > y1) return;
  for (int ty = y0 / kTileCells; ty <= y1 / kTileCells; ++ty)
    for (int tx = x0 / kTileCells; tx <= x1 / kTileCells; ++tx) {
      const int tile = ty * tiles_x_ + tx;
      if (!tile_done_[static_cast<size_t>(tile)]) MarkTile(map, tile);
    }
}

void PeerScanUnion::MarkTile(PredictedMap* map, int tile) {
  const int tx = tile % tiles_x_, ty = tile / tiles_x_;
  const int lo_x = tx * kTileCells, lo_y = ty * kTileCells;
  const int hi_x = std::min(lo_x + kTileCells, width_) - 1, hi_y = std::min(lo_y + kTileCells, height_) - 1;
  // Sensors within reach of the tile lie in the tiles within reach of it (any order
  // will do: each scan is marked once, and marks are counted per cell).
  const int tx0 = std::max(lo_x - reach_cells_, 0) / kTileCells, tx1 = std::min(hi_x + reach_cells_, width_ - 1) / kTileCells;
  const int ty0 = std::max(lo_y - reach_cells_, 0) / kTileCells, ty1 = std::min(hi_y + reach_cells_, height_ - 1) / kTileCells;
  for (int nty = ty0; nty <= ty1; ++nty)
    for (int ntx = tx0; ntx <= tx1; ++ntx) {
      const size_t nt = static_cast<size_t>(nty * tiles_x_ + ntx);
      for (int32_t k = tile_sensor_begin_[nt]; k < tile_sensor_begin_[nt + 1]; ++k)
        MarkIfNear(map, tile_sensors_[static_cast<size_t>(k)], lo_x, lo_y, hi_x, hi_y);
    }
  tile_done_[static_cast<size_t>(tile)] = 1;
}

void PeerScanUnion::MarkIfNear(PredictedMap* map, int32_t s, int lo_x, int lo_y, int hi_x, int hi_y) {
  const int sx = s % width_, sy = s / width_;
  if (sx < lo_x - reach_cells_ || sx > hi_x + reach_cells_ || sy < lo_y - reach_cells_ || sy > hi_y + reach_cells_)
    return;
  Scan& scan = scans_[static_cast<size_t>(slot_[static_cast<size_t>(s)])];
  if (scan.marked) return;
  if (!Fresh(scan)) {
    // Into scratch, then one allocation of the right size (growing each scan's own
    // list by doubling was most of the planner's allocations).
    reached_.clear();
    map->BeginReach();
    map->Reach(map->geometry().CellCenter(s), &reached_);
    scan.cells.assign(reached_.begin(), reached_.end());
    scan.computed_at = obstacle_clock_;
    scan.computed = true;
  }
  map->AddPeerScan(scan.cells);
  scan.marked = true;
}

}  // namespace dexplore
