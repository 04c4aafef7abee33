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
  std::string kind;                 ///< "open", "forest", "urban" or "tunnel"
  OccupancyGrid truth;              ///< only kFree / kOccupied cells; the border is occupied
  Eigen::Vector2d default_start;    ///< centre of the default start area, metres (known free)
  double suggested_speed_mps = 1.0; ///< 2 m/s in open worlds, else 1 m/s
  double suggested_diameter_m = 1.0;///< 0.5 m in urban worlds
  /// What the generator built, by name (tunnel: junctions, tunnels, loops, caverns).
  std::map<std::string, double> stats;
};

/// Names accepted by GenerateWorld.
std::vector<std::string> WorldKinds();

/// The default planning resolution for a kind: 0.25 m urban, else 0.5 m.
double DefaultResolution(const std::string& kind);

/// Generates a world. `resolution_m` <= 0 selects DefaultResolution(kind).
/// Sizes: open ~100x100 m (empty), forest ~60x60 m (~20 % occupied),
/// urban ~75x50 m (~65 %), tunnel ~100x100 m (~60 %, branching tunnels).
/// Every free cell is connected to the default start.
/// @throws std::invalid_argument for an unknown kind (message lists the kinds).
GeneratedWorld GenerateWorld(const std::string& kind, uint64_t seed, double resolution_m = 0.0);

}  // namespace dexplore
