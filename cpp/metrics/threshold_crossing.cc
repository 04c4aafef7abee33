#include "dexplore/metrics/threshold_crossing.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dexplore {

ThresholdCrossing::ThresholdCrossing(double threshold) : threshold_(threshold) {
  if (!(threshold > 0.0 && threshold <= 1.0))
    throw std::invalid_argument("a coverage threshold must be in (0, 1], got " + std::to_string(threshold));
}

bool ThresholdCrossing::Update(double before, double after, double time_s, double dt_s) {
  if (reached() || after < threshold_) return false;
  const double f = after > before ? (threshold_ - before) / (after - before) : 1.0;
  time_s_ = time_s - dt_s + std::clamp(f, 0.0, 1.0) * dt_s;
  return true;
}

}  // namespace dexplore
