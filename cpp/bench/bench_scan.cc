#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "dexplore/bench/benchmarks.h"
#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/sensing/lidar.h"

namespace dexplore {

namespace {

constexpr double kResolution = 0.1;   // m
constexpr double kSideM = 60.0;       // m
constexpr double kRangeM = 8.0;       // m
constexpr int kBeams = 360;
constexpr int kPositions = 256;
constexpr int kResetEvery = 64;       // scans between map resets
constexpr double kSensorZ = 0.05;     // m, mid-height of the single voxel layer

int64_t CountOccupied(const OccupancyGrid& grid) {
  int64_t n = 0;
  for (uint8_t v : grid.cells()) n += v == static_cast<uint8_t>(Cell::kOccupied);
  return n;
}

// Forest-like truth: trunks (discs of 0.15-0.5 m) and thickets (clumps of
// small discs) until about 20 % of the cells are occupied.
OccupancyGrid ForestTruth(Rng& rng) {
  GridGeometry g;
  g.width = g.height = static_cast<int>(std::lround(kSideM / kResolution));
  g.resolution = kResolution;
  OccupancyGrid truth(g, Cell::kFree);
  auto disc = [&](double cx, double cy, double r) {
    const int x0 = std::max(0, static_cast<int>((cx - r) / kResolution));
    const int x1 = std::min(g.width - 1, static_cast<int>((cx + r) / kResolution));
    const int y0 = std::max(0, static_cast<int>((cy - r) / kResolution));
    const int y1 = std::min(g.height - 1, static_cast<int>((cy + r) / kResolution));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Eigen::Vector2d c = g.CellCenter(ix, iy);
        if ((c.x() - cx) * (c.x() - cx) + (c.y() - cy) * (c.y() - cy) <= r * r)
          truth.Set(g.Index(ix, iy), Cell::kOccupied);
      }
  };
  const int64_t occupied_target = static_cast<int64_t>(0.2 * g.size());
  while (CountOccupied(truth) < occupied_target) {
    for (int k = 0; k < 200; ++k) {
      const double x = rng.Uniform(0.0, kSideM), y = rng.Uniform(0.0, kSideM);
      if (rng.Uniform() < 0.85) {
        disc(x, y, rng.Uniform(0.15, 0.5));
      } else {
        const int n = 4 + static_cast<int>(rng.UniformInt(8));
        for (int j = 0; j < n; ++j) disc(x + rng.Uniform(-1.2, 1.2), y + rng.Uniform(-1.2, 1.2), rng.Uniform(0.1, 0.3));
      }
    }
  }
  return truth;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::map<std::string, double> BenchScan(double seconds) {
  const double budget = std::max(0.02, seconds) / 2.0;  // half for each contender
  Rng rng(20240607);
  const OccupancyGrid truth = ForestTruth(rng);
  const GridGeometry& g = truth.geometry();
  std::vector<Eigen::Vector2d> positions;
  while (static_cast<int>(positions.size()) < kPositions) {
    const Eigen::Vector2d p(rng.Uniform(0.0, kSideM), rng.Uniform(0.0, kSideM));
    const Eigen::Vector2i c = g.WorldToCell(p);
    if (!truth.IsOccupied(g.Index(c.x(), c.y()))) positions.push_back(g.CellCenter(c.x(), c.y()));
  }

  LidarParams params;
  params.beams = kBeams;
  params.range_m = kRangeM;
  const Lidar lidar(params, g);
  const OccupancyGrid empty(g);

  // Dense grid.
  OccupancyGrid belief = empty;
  int64_t scans = 0, gained = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double lidar_s = 0.0;
  do {
    for (int i = 0; i < kResetEvery; ++i, ++scans) {
      if (scans % kResetEvery == 0) belief = empty;
      gained += lidar.Scan(truth, positions[scans % kPositions], &belief);
    }
    lidar_s = Seconds(t0);
  } while (lidar_s < budget);

  // OctoMap, same scans: beam endpoints at the hit distance or beyond range
  // (insertPointCloud then clears up to maxrange and marks no endpoint).
  std::vector<octomap::Pointcloud> clouds(kPositions);
  std::vector<double> ranges;
  for (int p = 0; p < kPositions; ++p) {
    lidar.Ranges(truth, positions[p], &ranges);
    for (int b = 0; b < kBeams; ++b) {
      const double angle = 2.0 * M_PI * b / kBeams;
      const bool hit = ranges[b] < kRangeM;
      // Half a cell past the entry point, so the endpoint voxel is the hit cell.
      const double r = hit ? ranges[b] + 0.5 * kResolution : kRangeM + kResolution;
      clouds[p].push_back(static_cast<float>(positions[p].x() + r * std::cos(angle)),
                          static_cast<float>(positions[p].y() + r * std::sin(angle)), static_cast<float>(kSensorZ));
    }
  }
  octomap::OcTree tree(kResolution);
  int64_t octo_scans = 0;
  const auto t1 = std::chrono::steady_clock::now();
  double octo_s = 0.0;
  do {
    for (int i = 0; i < 4; ++i, ++octo_scans) {
      if (octo_scans % kResetEvery == 0) tree.clear();
      const Eigen::Vector2d& p = positions[octo_scans % kPositions];
      tree.insertPointCloud(clouds[octo_scans % kPositions],
                            octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                             static_cast<float>(kSensorZ)),
                            kRangeM);
    }
    octo_s = Seconds(t1);
  } while (octo_s < budget);

  std::map<std::string, double> out;
  out["scan_per_s"] = static_cast<double>(scans) / lidar_s;
  out["octomap_scan_per_s"] = static_cast<double>(octo_scans) / octo_s;
  out["scan_speedup"] = out["scan_per_s"] / out["octomap_scan_per_s"];
  out["scans"] = static_cast<double>(scans);
  out["octomap_scans"] = static_cast<double>(octo_scans);
  out["cells_newly_known_per_scan"] = static_cast<double>(gained) / static_cast<double>(scans);
  out["truth_occupied_fraction"] = static_cast<double>(CountOccupied(truth)) / g.size();
  return out;
}

}  // namespace dexplore
