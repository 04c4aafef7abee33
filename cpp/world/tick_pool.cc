#include "dexplore/world/tick_pool.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dexplore {

namespace {
std::atomic<int> g_threads{0};
}  // namespace

int EpisodeThreads() {
  const int set = g_threads.load();
  if (set > 0) return set;
  if (const char* env = std::getenv("DEXPLORE_THREADS")) {
    const int v = std::atoi(env);
    if (v > 0) return v;
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(hw == 0 ? 1u : hw, 1u, 8u));
}

void SetEpisodeThreads(int threads) {
  if (threads < 0) throw std::invalid_argument("episode threads must be >= 0 (0 = automatic), got " +
                                               std::to_string(threads));
  g_threads.store(threads);
}

TickPool::TickPool(int threads) {
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this] { Work(); });
}

TickPool::~TickPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void TickPool::Drain() {
  // Takes indices until none is left; called with mutex_ unlocked.
  while (true) {
    int i;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (next_ >= n_) return;
      i = next_++;
    }
    try {
      (*fn_)(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void TickPool::Work() {
  unsigned seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++busy_;
    }
    Drain();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

void TickPool::Run(int n, const std::function<void(int)>& fn) {
  if (helpers_.empty() || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    n_ = n;
    next_ = 0;
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  Drain();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return next_ >= n_ && busy_ == 0; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace dexplore
