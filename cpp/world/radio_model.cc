#include "dexplore/world/radio_model.h"

namespace dexplore {

void LineOfSightRadio::Route(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& positions, int sender,
                             uint8_t* row) const {
  const Eigen::Vector2d& from = positions[static_cast<size_t>(sender)];
  for (size_t j = 0; j < positions.size(); ++j)
    row[j] = static_cast<int>(j) != sender && CanTalk(truth, from, positions[j], params_);
}

CopyFate LineOfSightRadio::Fate(int, int, RadioKind, Rng& rng) const {
  CopyFate fate;
  fate.lost = params_.loss > 0.0 && rng.Uniform() < params_.loss;  // no draw without loss
  fate.delay_s = params_.delay_s;
  return fate;
}

}  // namespace dexplore
