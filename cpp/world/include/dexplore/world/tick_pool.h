#pragma once
/// @file tick_pool.h
/// Runs the robots' ticks of one step on several threads. The agents of a
/// step are independent (each reads its own input and writes its own
/// state; the world routes their messages afterwards, in id order), so the
/// episode is the same whatever the thread count: only wall time changes.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dexplore {

/// The process-wide number of threads episodes tick their robots on: 0 (the
/// default) = DEXPLORE_THREADS from the environment if set, else the
/// hardware's concurrency (at most 8). Sweep workers use 1 (their processes
/// already fill the cores).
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
  void Run(int n, const std::function<void(int)>& fn);
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

 private:
  void Work();
  void Drain();

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0, next_ = 0, busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace dexplore
