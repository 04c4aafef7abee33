#include "dexplore/metrics/threshold_crossing.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace dexplore {
namespace {

TEST(ThresholdCrossing, InterpolatesWithinTheStepOnce) {
  ThresholdCrossing t95(0.95);
  EXPECT_FALSE(t95.reached());
  EXPECT_LT(t95.time_s(), 0.0);
  EXPECT_FALSE(t95.Update(0.80, 0.90, 1.0, 0.1));
  // 0.90 -> 1.00 over [1.0, 1.1]: 0.95 is reached half way.
  EXPECT_TRUE(t95.Update(0.90, 1.00, 1.1, 0.1));
  EXPECT_NEAR(t95.time_s(), 1.05, 1e-12);
  EXPECT_FALSE(t95.Update(1.00, 1.00, 1.2, 0.1));  // only the first crossing counts
  EXPECT_NEAR(t95.time_s(), 1.05, 1e-12);
}

TEST(ThresholdCrossing, AFlatStepCrossesAtItsEnd) {
  ThresholdCrossing t90(0.90);
  EXPECT_TRUE(t90.Update(0.95, 0.95, 0.0, 0.1));  // already above at the first sample
  EXPECT_NEAR(t90.time_s(), 0.0, 1e-12);
  EXPECT_THROW(ThresholdCrossing(0.0), std::invalid_argument);
  EXPECT_THROW(ThresholdCrossing(1.5), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
