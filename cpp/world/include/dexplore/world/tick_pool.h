#pragma once
/// @file tick_pool.h
/// Runs the robots' ticks of one step on several threads. The agents of a
/// step are independent (each reads its own input and writes its own
/// state; the world routes their messages afterwards, in id order), so the
/// episode is the same whatever the thread count: only wall time changes.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dexplore {

/// The process-wide number of threads episodes tick their robots on: 0 (the
/// default) = DEXPLORE_THREADS from the environment if set, else the cores
/// this process may run on (its CPU affinity when first asked, at most 8).
/// Sweep workers use 1 (their processes already fill the cores).
int EpisodeThreads();
/// Sets it (0 = the default above). @throws std::invalid_argument if negative.
void SetEpisodeThreads(int threads);

class TickPool {
 public:
  /// `threads` - 1 helper threads; the caller's thread works too.
  explicit TickPool(int threads);
  ~TickPool();
  TickPool(const TickPool&) = delete;
  TickPool& operator=(const TickPool&) = delete;

  /// fn(0) .. fn(n - 1), each exactly once, spread over the threads; returns
  /// when all are done. The first exception thrown by fn is rethrown here.
  /// Thread k starts on the k-th of `threads` equal blocks of indices, in order, and
  /// then helps with the others' rest from their ends: a robot mostly runs on the same
  /// thread every step, so its memory stays in that core's cache and is freed by the
  /// thread that allocated it.
  void Run(int n, const std::function<void(int)>& fn);
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

 private:
  void Work(int self);
  void Drain(int self);

  /// One thread's block of indices: the range [front, back) as (front << 32) | back.
  struct alignas(64) Block {
    std::atomic<uint64_t> range{0};
  };
  /// The next index of `block`: its front for its owner, its back for a helper; -1 if empty.
  static int Take(Block& block, bool own);

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* fn_ = nullptr;
  std::vector<Block> blocks_;  // one per thread
  std::atomic<int> busy_{0};  // helpers inside Drain (changed under mutex_, read by Run's spin too)
  std::atomic<unsigned> generation_{0};  // Runs so far (changed under mutex_, read by the helpers' spin too)
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace dexplore
