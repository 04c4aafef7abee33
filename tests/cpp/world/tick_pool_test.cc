#include "dexplore/world/tick_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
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

TEST(TickPool, ThreadCountSetting) {
  SetEpisodeThreads(3);
  EXPECT_EQ(EpisodeThreads(), 3);
  SetEpisodeThreads(0);
  EXPECT_GE(EpisodeThreads(), 1);
  EXPECT_THROW(SetEpisodeThreads(-1), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
