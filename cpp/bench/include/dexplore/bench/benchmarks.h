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

/// mcts_iter_per_s: MCTS iterations per second of one DMCE planner (0.5 m
/// forest belief, 90 rollout beams, rollout depth 5, 4 peers with buffers of
/// ten 6-waypoint plans sampled every iteration, PPI on), thinking in 10-
/// iteration steps and deciding every 700 iterations; also mcts_iterations,
/// mcts_fresh_peer_plans_mean, mcts_ppi_nonzero_fraction. Runs roughly
/// `seconds` of wall time.
std::map<std::string, double> BenchMcts(double seconds = 2.0);

/// What authenticating a 16-waypoint plan message costs: auth_hmac_* (the
/// team key's HMAC-SHA256, seal and open, as the robots do) and
/// auth_ed25519_* (per-robot Ed25519 signatures via OpenSSL, sign and verify:
/// what per-robot keys would cost), with each one's bytes on the wire and
/// auth_ed25519_vs_hmac_time. Runs roughly `seconds` of wall time.
std::map<std::string, double> BenchAuth(double seconds = 2.0);

}  // namespace dexplore
