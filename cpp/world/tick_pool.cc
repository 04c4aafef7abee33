#include "dexplore/world/tick_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef __linux__
#include <sched.h>
#endif

namespace dexplore {

namespace {
std::atomic<int> g_threads{0};

// The cores this process may run on (its CPU affinity, so a process pinned to one core
// ticks on one thread), at most 8. Read once: std::thread::hardware_concurrency() opens
// /sys/devices/system/cpu/online on every call, and episodes ask before every robot loop.
int AutomaticThreads() {
  static const int threads = [] {
    int cores = 0;
#ifdef __linux__
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
#endif
    if (cores <= 0) cores = static_cast<int>(std::thread::hardware_concurrency());
    return std::clamp(cores, 1, 8);
  }();
  return threads;
}
}  // namespace

int EpisodeThreads() {
  const int set = g_threads.load();
  if (set > 0) return set;
  if (const char* env = std::getenv("DEXPLORE_THREADS")) {
    const int v = std::atoi(env);
    if (v > 0) return v;
  }
  return AutomaticThreads();
}

void SetEpisodeThreads(int threads) {
  if (threads < 0) throw std::invalid_argument("episode threads must be >= 0 (0 = automatic), got " +
                                               std::to_string(threads));
  g_threads.store(threads);
}

TickPool::TickPool(int threads) : blocks_(static_cast<size_t>(std::max(threads, 1))) {
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this, k] { Work(k); });
}

TickPool::~TickPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

namespace {
// A block's range [front, back) in one word, so that the owner (from the front) and
// helpers (from the back) never take the same index.
constexpr uint64_t Pack(uint32_t front, uint32_t back) { return (static_cast<uint64_t>(front) << 32) | back; }
}  // namespace

int TickPool::Take(Block& block, bool own) {
  uint64_t range = block.range.load();
  while (true) {
    const uint32_t front = static_cast<uint32_t>(range >> 32), back = static_cast<uint32_t>(range);
    if (front >= back) return -1;
    const uint64_t rest = own ? Pack(front + 1, back) : Pack(front, back - 1);
    if (block.range.compare_exchange_weak(range, rest)) return static_cast<int>(own ? front : back - 1);
  }
}

void TickPool::Drain(int self) {
  // Own block from its front, then the others' from their backs, until none is
  // left; called with mutex_ unlocked.
  const size_t count = blocks_.size();
  for (size_t k = 0; k < count; ++k) {
    Block& block = blocks_[(static_cast<size_t>(self) + k) % count];
    for (int i = Take(block, k == 0); i >= 0; i = Take(block, k == 0)) {
      try {
        (*fn_)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }
}

namespace {
// How long a thread spins for the next Run() (a helper) or for the helpers to finish (Run)
// before it sleeps on the condition variable: a step's robot loops come tens to hundreds of
// microseconds apart, and a wake-up through the kernel costs several of them (the 5-robot
// episode on two threads ran about 4 % faster so). The spin is bounded: an idle pool sleeps.
constexpr std::chrono::microseconds kSpin{200};

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins until done() or kSpin has passed; returns done().
template <typename Done>
bool SpinUntil(Done&& done) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int k = 0;; ++k) {
    if (done()) return true;
    if ((k & 63) == 63 && std::chrono::steady_clock::now() >= until) return false;
    CpuRelax();
  }
}
}  // namespace

void TickPool::Work(int self) {
  unsigned seen = 0;
  while (true) {
    SpinUntil([&] { return generation_.load(std::memory_order_acquire) != seen; });
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++busy_;
    }
    Drain(self);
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
    const size_t count = blocks_.size();
    for (size_t k = 0; k < count; ++k)
      blocks_[k].range.store(Pack(static_cast<uint32_t>(static_cast<size_t>(n) * k / count),
                                  static_cast<uint32_t>(static_cast<size_t>(n) * (k + 1) / count)));
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  Drain(0);
  SpinUntil([&] { return busy_.load(std::memory_order_acquire) == 0; });
  std::unique_lock<std::mutex> lock(mutex_);
  // Every index is taken (this thread's Drain found all blocks empty); wait for the
  // helpers still running one. A helper that wakes only after this Run returned finds
  // the blocks empty, or takes indices of the next Run (a block's range changes in one
  // atomic word, so never a mix of two): it is counted busy there.
  done_.wait(lock, [&] { return busy_ == 0; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace dexplore
