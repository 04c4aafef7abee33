#pragma once
/// @file episode_builder.h
/// An Episode for a method by name (in-process agents).

#include <memory>
#include <string>
#include <vector>

#include "dexplore/planners/method_params.h"
#include "dexplore/world/episode.h"

namespace dexplore {

/// @throws std::invalid_argument for an unknown method or invalid parameters.
std::unique_ptr<Episode> MakeEpisode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts,
                                     const EpisodeParams& params, const std::string& method,
                                     const MethodParams& method_params, uint64_t seed);

}  // namespace dexplore
