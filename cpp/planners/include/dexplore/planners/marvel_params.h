#pragma once
/// @file marvel_params.h
/// Parameters of the learned baseline `marvel` (config group "marvel"):
/// the policy file, the decision period and how the candidate graph is drawn.

#include <string>

#include "dexplore/common/param_list.h"

namespace dexplore {

struct MarvelParams {
  /// Policy file (.npz). Empty: the policy shipped with the package (the
  /// Python layer and dexplored fill in its path).
  std::string weights;
  double replan_period_s = 1.0; ///< decide again this often even before the node is reached, seconds
  int max_nodes = 32;           ///< K: padded graph size (the observation's first dimension)
  int ring_nodes = 8;           ///< local nodes on a circle around the robot (the rest are frontier viewpoints)
  double ring_radius_m = 4.0;   ///< radius of that circle, metres
  double node_spacing_m = 2.0;  ///< frontier viewpoints at least this far apart, metres
  int min_cluster_cells = 2;    ///< frontier clusters smaller than this give no viewpoint
  int gain_beams = 90;          ///< beams of the optimistic scan that counts a node's unknown area
  /// Viewpoints are searched within this path length first, and on the
  /// whole map only when no frontier lies that close (a local graph: the
  /// search dominates a decision's cost), metres.
  double local_radius_m = 20.0;

  /// The member list (common/param_list.h); config group "marvel".
  template <class V>
  static void Fields(V&& v) {
    v("weights", &MarvelParams::weights, "path", "policy file (.npz); empty = the shipped policy", Any());
    v("replan_period_s", &MarvelParams::replan_period_s, "seconds", "decide again this often", Positive());
    v("max_nodes", &MarvelParams::max_nodes, "count", "padded size K of the candidate graph", InRange(2, 256));
    v("ring_nodes", &MarvelParams::ring_nodes, "count", "local nodes on a circle around the robot", InRange(0, 64));
    v("ring_radius_m", &MarvelParams::ring_radius_m, "metres", "radius of the local circle", Positive());
    v("node_spacing_m", &MarvelParams::node_spacing_m, "metres", "minimum spacing of frontier viewpoints",
      Positive());
    v("min_cluster_cells", &MarvelParams::min_cluster_cells, "cells",
      "frontier clusters smaller than this give no viewpoint", AtLeast(1));
    v("gain_beams", &MarvelParams::gain_beams, "count", "beams of the scan that counts a node's unknown area",
      InRange(8, 3600));
    v("local_radius_m", &MarvelParams::local_radius_m, "metres",
      "viewpoints are searched within this path length first (the whole map if no frontier is that close)",
      Positive());
  }
  /// @throws std::invalid_argument naming the first invalid field and the fix.
  void Validate() const {
    ValidateFields(*this, "marvel");
    if (ring_nodes >= max_nodes)
      throw std::invalid_argument("marvel.ring_nodes (" + std::to_string(ring_nodes) +
                                  ") must be < marvel.max_nodes (" + std::to_string(max_nodes) +
                                  "): frontier viewpoints need room");
  }
};

}  // namespace dexplore
