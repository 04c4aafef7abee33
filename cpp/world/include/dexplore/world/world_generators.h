#pragma once
/// @file world_generators.h
/// Seeded procedural worlds (docs/design.md section 3). Deterministic: the same
/// kind, seed and resolution give the same grid on any machine.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// A generated ground truth with the defaults that suit it.
struct GeneratedWorld {
  std::string kind;                 ///< "open", "forest", "urban", "tunnel" or "indoor"
  OccupancyGrid truth;              ///< only kFree / kOccupied cells; the border is occupied
  Eigen::Vector2d default_start;    ///< centre of the default start area, metres (known free)
  double suggested_speed_mps = 1.0; ///< 2 m/s in open worlds, 0.22 m/s indoor (TurtleBot3), else 1 m/s
  double suggested_diameter_m = 1.0;///< 0.5 m in urban worlds, 0.21 m indoor (TurtleBot3)
  double suggested_duration_s = 450.0;  ///< episode length that suits the world: SuggestedDurationS
  /// What the generator built, by name (tunnel: junctions, tunnels, loops,
  /// caverns; indoor: free_area_m2, rooms, doors, door_width_min_m,
  /// door_width_max_m, loops, corridors, corridor_length_m, dead_ends, furniture).
  std::map<std::string, double> stats;
};

/// Names accepted by GenerateWorld.
std::vector<std::string> WorldKinds();

/// The default planning resolution for a kind: 0.25 m urban, 0.05 m indoor, else 0.5 m.
double DefaultResolution(const std::string& kind);

/// The kind's size (width, height), metres: open and tunnel 100 x 100,
/// forest 60 x 60, urban 75 x 50, indoor 30 x 20 (the only kind that takes
/// another size).
Eigen::Vector2d DefaultWorldSize(const std::string& kind);

/// Checks a requested size (width, height, metres; (0, 0) = the kind's
/// default): only indoor worlds take one, each side 10..200 m.
/// @throws std::invalid_argument naming the problem and the fix.
void CheckWorldSize(const std::string& kind, const Eigen::Vector2d& size_m);

/// The episode length that suits a world, seconds: 450 s, and for indoor
/// worlds of W x H metres max(450, k W H / (5 robots x 0.22 m/s x 2 x 1.5 m))
/// rounded up to a multiple of 50 s, k = 3 (docs/worlds.md). `size_m` as in
/// CheckWorldSize.
double SuggestedDurationS(const std::string& kind, const Eigen::Vector2d& size_m = Eigen::Vector2d::Zero());

/// Generates a world. `resolution_m` <= 0 selects DefaultResolution(kind)
/// (indoor worlds need 0.1 m or finer: their walls are 0.12-0.2 m thick).
/// Sizes: open ~100x100 m (empty), forest ~60x60 m (~20 % occupied),
/// urban ~75x50 m (~65 %), tunnel ~100x100 m (~60 %, branching tunnels),
/// indoor `size_m` (default 30x20 m; rooms, corridors, doors, furniture).
/// Every free cell is connected to the default start.
/// @throws std::invalid_argument for an unknown kind (message lists the kinds),
/// a resolution out of range or a size CheckWorldSize rejects.
GeneratedWorld GenerateWorld(const std::string& kind, uint64_t seed, double resolution_m = 0.0,
                             const Eigen::Vector2d& size_m = Eigen::Vector2d::Zero());

}  // namespace dexplore
