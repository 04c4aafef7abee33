#include "dexplore/world/episode_builder.h"

namespace dexplore {

std::unique_ptr<Episode> MakeEpisode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts,
                                     const EpisodeParams& params, const std::string& method,
                                     const MethodParams& method_params, uint64_t seed) {
  return std::make_unique<Episode>(std::move(truth), std::move(starts), params, method, method_params, seed);
}

}  // namespace dexplore
