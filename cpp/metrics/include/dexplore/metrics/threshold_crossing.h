#pragma once
/// @file threshold_crossing.h
/// The exact time a coverage series first reaches a threshold (T90, T95):
/// the series is sampled once per step and the crossing instant is
/// interpolated linearly within the step (docs/design.md section 4). The
/// simulator and the swarm world both use it.

namespace dexplore {

class ThresholdCrossing {
 public:
  /// @throws std::invalid_argument unless 0 < threshold <= 1.
  explicit ThresholdCrossing(double threshold);

  /// Coverage went from `before` to `after` over the step ending at `time_s`
  /// (length `dt_s`). Returns true the first time it reaches the threshold;
  /// time_s() then holds the interpolated instant.
  bool Update(double before, double after, double time_s, double dt_s);

  double threshold() const { return threshold_; }
  bool reached() const { return time_s_ >= 0.0; }
  /// The crossing instant, seconds; negative while not reached.
  double time_s() const { return time_s_; }

 private:
  double threshold_;
  double time_s_ = -1.0;
};

}  // namespace dexplore
