// Navigation (cpp/navigation): path search on a belief map and frontiers.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "bindings.h"
#include "dexplore/navigation/frontiers.h"
#include "dexplore/navigation/path_planner.h"

namespace dexplore::bindings {

namespace {
using MaskArray = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>;

// The inflation mask as one byte per cell; a (height, width) array, row 0 = lowest y.
std::vector<uint8_t> MaskFromArray(const OccupancyGrid& belief, const MaskArray& inflated) {
  if (inflated.ndim() != 2 || inflated.shape(0) != belief.height() || inflated.shape(1) != belief.width())
    throw std::invalid_argument("inflated must be a (height, width) = (" + std::to_string(belief.height()) + ", " +
                                std::to_string(belief.width()) + ") uint8 array, e.g. belief.inflate(radius_m)");
  return std::vector<uint8_t>(inflated.data(), inflated.data() + inflated.size());
}

void AddPathPlannerBindings(py::module_& m) {
  py::class_<PathOptions>(m, "PathOptions", "Traversability options for path search")
      .def(py::init([](bool unknown_passable, double inflation_penalty) {
             PathOptions o;
             o.unknown_passable = unknown_passable;
             o.inflation_penalty = inflation_penalty;
             return o;
           }),
           py::arg("unknown_passable") = PathOptions{}.unknown_passable,
           py::arg("inflation_penalty") = PathOptions{}.inflation_penalty,
           "unknown_passable: unknown cells traversable; inflation_penalty: extra cost factor (>= 0, unitless)")
      .def_readwrite("unknown_passable", &PathOptions::unknown_passable, "unknown cells are traversable")
      .def_readwrite("inflation_penalty", &PathOptions::inflation_penalty,
                     "a step into an inflated cell costs (1 + inflation_penalty) x its length (unitless)")
      .def_readwrite("max_cost_m", &PathOptions::max_cost_m,
                     "distance_field only: cells farther than this path length (m) are reported unreachable")
      .def_readwrite("keep_paths", &PathOptions::keep_paths,
                     "distance_field only: keep predecessors (False: the same distances, faster)")
      .def("__repr__", [](const PathOptions& o) {
        return "PathOptions(unknown_passable=" + std::string(o.unknown_passable ? "True" : "False") +
               ", inflation_penalty=" + std::to_string(o.inflation_penalty) + ")";
      });

  py::class_<PathPlanner>(m, "PathPlanner", "A*/Dijkstra on an 8-connected belief map; reuses buffers across calls")
      .def(py::init<>())
      .def(
          "plan",
          [](PathPlanner& self, const OccupancyGrid& belief, const MaskArray& inflated, const Eigen::Vector2d& start,
             const Eigen::Vector2d& goal,
             const PathOptions& options) -> std::optional<std::vector<std::pair<double, double>>> {
            const std::vector<uint8_t> mask = MaskFromArray(belief, inflated);
            std::vector<Eigen::Vector2d> path;
            if (!self.Plan(belief, mask, start, goal, options, &path)) return std::nullopt;
            std::vector<std::pair<double, double>> out;
            out.reserve(path.size());
            for (const Eigen::Vector2d& p : path) out.emplace_back(p.x(), p.y());
            return out;
          },
          py::arg("belief"), py::arg("inflated"), py::arg("start"), py::arg("goal"), py::arg("options") = PathOptions{},
          "A* from start to goal (m): list of (x, y) cell centres (m) after the start cell, or None if unreachable")
      .def(
          "distance_field",
          [](PathPlanner& self, const OccupancyGrid& belief, const MaskArray& inflated, const Eigen::Vector2d& start,
             const PathOptions& options) {
            const std::vector<uint8_t> mask = MaskFromArray(belief, inflated);
            std::vector<float> dist;
            self.DistanceField(belief, mask, start, options, &dist);
            py::array_t<float> out({belief.height(), belief.width()});
            std::copy(dist.begin(), dist.end(), out.mutable_data());
            return out;
          },
          py::arg("belief"), py::arg("inflated"), py::arg("start"), py::arg("options") = PathOptions{},
          "Dijkstra cost-to-go (m) from start (m) as a (height, width) float32 array, row 0 = lowest y; inf = "
          "unreachable");
}

void AddFrontierBindings(py::module_& m) {
  m.def("find_frontier_cells", &FindFrontierCells, py::arg("belief"),
        "linear indices (iy * width + ix) of free cells with an unknown 8-neighbour, ascending");

  py::class_<FrontierCluster>(m, "FrontierCluster", "An 8-connected component of frontier cells")
      .def_readonly("cells", &FrontierCluster::cells, "linear cell indices, ascending")
      .def_readonly("centroid", &FrontierCluster::centroid, "mean of the cell centres, metres")
      .def_readonly("nearest_cell_to_centroid", &FrontierCluster::nearest_cell_to_centroid,
                    "linear index of the member cell closest to the centroid")
      .def("__repr__", [](const FrontierCluster& c) {
        return "FrontierCluster(size=" + std::to_string(c.cells.size()) + ", centroid=(" +
               std::to_string(c.centroid.x()) + ", " + std::to_string(c.centroid.y()) + ") m)";
      });

  m.def("cluster_frontiers", &ClusterFrontiers, py::arg("belief"), py::arg("frontier_cells"), py::arg("min_size") = 1,
        "8-connected clusters of frontier cells ordered by smallest index; drops clusters under min_size cells");
}
}  // namespace

void AddNavigationBindings(py::module_& m) {
  AddPathPlannerBindings(m);
  AddFrontierBindings(m);
}

}  // namespace dexplore::bindings
