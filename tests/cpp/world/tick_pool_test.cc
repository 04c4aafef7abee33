#include "dexplore/world/tick_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace dexplore {
namespace {

TEST(TickPool, RunsEveryIndexOnceAndRethrows) {
  for (int threads : {1, 2, 4}) {
    TickPool pool(threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> hits(37);
      pool.Run(37, [&](int i) { ++hits[static_cast<size_t>(i)]; });
      for (auto& h : hits) ASSERT_EQ(h.load(), 1);
    }
    EXPECT_THROW(pool.Run(10, [](int i) { if (i == 7) throw std::runtime_error("tick 7"); }), std::runtime_error);
    std::atomic<int> after{0};
    pool.Run(5, [&](int) { ++after; });  // still usable after an exception
    EXPECT_EQ(after.load(), 5);
  }
}

TEST(TickPool, RunsOfChangingSizesNeverMix) {
  // A helper may wake only after a Run has returned; it must never take an index of
  // the last Run, or one outside the current Run's size.
  for (int threads : {2, 3}) {
    TickPool pool(threads);
    constexpr int kRounds = 400;
    std::vector<std::atomic<int>> hits(static_cast<size_t>(kRounds) * 64);
    for (int round = 0; round < kRounds; ++round) {
      const int n = 1 + (round * 7) % 64;
      pool.Run(n, [&, round, n](int i) {
        ASSERT_LT(i, n);
        if (i % 5 == 0) std::this_thread::yield();  // uneven items
        ++hits[static_cast<size_t>(round) * 64 + static_cast<size_t>(i)];
      });
      for (int i = 0; i < 64; ++i)
        ASSERT_EQ(hits[static_cast<size_t>(round) * 64 + static_cast<size_t>(i)].load(), i < n ? 1 : 0)
            << "round " << round << " index " << i;
    }
  }
}

TEST(TickPool, HelpersTakeTheRestOfABusyThreadsBlock) {
  // Two threads: indices 0..9 are the caller's block, 10..19 the helper's. Index 0
  // waits until every other index of its block ran: only the helper can run them.
  TickPool pool(2);
  std::atomic<int> others_done{0};
  std::atomic<bool> waited_out{false};
  pool.Run(20, [&](int i) {
    if (i == 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (others_done.load() < 9)
        if (std::chrono::steady_clock::now() > deadline) {
          waited_out = true;
          return;
        }
    } else if (i < 10) {
      ++others_done;
    }
  });
  EXPECT_FALSE(waited_out.load());
  EXPECT_EQ(others_done.load(), 9);
}

TEST(TickPool, ThreadCountSetting) {
  SetEpisodeThreads(3);
  EXPECT_EQ(EpisodeThreads(), 3);
  SetEpisodeThreads(0);
  EXPECT_GE(EpisodeThreads(), 1);
  EXPECT_THROW(SetEpisodeThreads(-1), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
