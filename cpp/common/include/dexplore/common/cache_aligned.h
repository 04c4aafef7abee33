#pragma once

#include <cstddef>

namespace dexplore {

/// The cache line size of the machines dexplore runs on (x86-64 and the ARM cores of
/// onboard computers).
inline constexpr std::size_t kCacheLineBytes = 64;

/// One element of a per-robot array that the episode threads write side by side, on
/// a cache line of its own. Without it, two robots' vector headers share a line, and
/// every push_back of one thread's robot evicts that line from the other thread's core
/// (false sharing: a 50-robot episode's lidar scans cost three times as much on two
/// threads as on one).
template <typename T>
struct alignas(kCacheLineBytes) CacheAligned {
  T value;
};

}  // namespace dexplore
