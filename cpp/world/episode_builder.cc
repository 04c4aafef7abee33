#include "dexplore/world/episode_builder.h"

#include "dexplore/gossip/comms_factory.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore {

std::unique_ptr<Episode> MakeEpisode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts,
                                     const EpisodeParams& params, const std::string& method,
                                     const MethodParams& method_params, uint64_t seed) {
  MakePlanner(method, method_params, params.robot, 0);  // fail fast on unknown methods / bad parameters
  const int n = static_cast<int>(starts.size());
  CommsOptions options;
  options.map = &truth.geometry();  // received waypoints outside the world are rejected
  auto comms = MakeComms(method, method_params.gossip, n, seed, options);
  const RobotParams robot = params.robot;
  EpisodeParams episode_params = params;
  if (TraitsOf(method).global_maps) episode_params.share_maps_globally = true;
  return std::make_unique<Episode>(
      std::move(truth), std::move(starts), episode_params,
      [method, method_params, robot](int id) { return MakePlanner(method, method_params, robot, id); },
      std::move(comms), seed);
}

}  // namespace dexplore
