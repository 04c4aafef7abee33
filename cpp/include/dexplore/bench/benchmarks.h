#pragma once
/// @file benchmarks.h
/// Throughput benchmarks behind `dexplore bench`. Each returns measured
/// figures (name -> value); none is asserted in tests.

#include <map>
#include <string>

namespace dexplore {

/// scan_per_s: 360-beam, 8 m lidar scans per second into a 0.1 m belief map;
/// octomap_scan_per_s: OctoMap insertPointCloud of the same scans, same run;
/// scan_speedup: their ratio. Runs roughly `seconds` of wall time.
std::map<std::string, double> BenchScan(double seconds = 2.0);

}  // namespace dexplore
