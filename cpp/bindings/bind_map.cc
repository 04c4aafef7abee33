// Grids (cpp/map): cells, geometry, the occupancy grid, and OctoMap files.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/map/octomap_io.h"

namespace dexplore::bindings {

namespace {
// Grid cells as a (height, width) uint8 array, row 0 = lowest y (map frame).
py::array_t<uint8_t> CellsArray(const OccupancyGrid& grid) {
  py::array_t<uint8_t> out({grid.height(), grid.width()});
  std::copy(grid.cells().begin(), grid.cells().end(), out.mutable_data());
  return out;
}

OccupancyGrid GridFromArray(py::array_t<uint8_t, py::array::c_style | py::array::forcecast> cells,
                            double resolution, const Eigen::Vector2d& origin) {
  if (cells.ndim() != 2) throw std::invalid_argument("cells must be a 2-D array (height, width)");
  GridGeometry g;
  g.height = static_cast<int>(cells.shape(0));
  g.width = static_cast<int>(cells.shape(1));
  g.resolution = resolution;
  g.origin = origin;
  OccupancyGrid grid(g);
  grid.Assign(std::vector<uint8_t>(cells.data(), cells.data() + cells.size()));
  return grid;
}

void AddGridBindings(py::module_& m) {
  py::enum_<Cell>(m, "Cell", "Ternary cell state; merge is max()")
      .value("UNKNOWN", Cell::kUnknown)
      .value("FREE", Cell::kFree)
      .value("OCCUPIED", Cell::kOccupied);

  py::class_<GridGeometry>(m, "GridGeometry", "Grid size (cells), resolution (m) and lower-left origin (m)")
      .def(py::init<>())
      .def_readwrite("width", &GridGeometry::width, "cells along x")
      .def_readwrite("height", &GridGeometry::height, "cells along y")
      .def_readwrite("resolution", &GridGeometry::resolution, "cell side, metres")
      .def_readwrite("origin", &GridGeometry::origin, "lower-left corner, metres")
      .def("world_to_cell", &GridGeometry::WorldToCell, py::arg("p"), "cell (ix, iy) containing point p (m)")
      .def("cell_center", py::overload_cast<int, int>(&GridGeometry::CellCenter, py::const_), py::arg("ix"),
           py::arg("iy"), "centre of cell (ix, iy), metres")
      .def("contains", &GridGeometry::Contains, py::arg("p"), "True iff point p (m) lies in the grid");

  py::class_<OccupancyGrid>(m, "OccupancyGrid", "Dense ternary occupancy grid (0 unknown, 1 free, 2 occupied)")
      .def(py::init([](py::array_t<uint8_t, py::array::c_style | py::array::forcecast> cells, double resolution,
                       const Eigen::Vector2d& origin) { return GridFromArray(cells, resolution, origin); }),
           py::arg("cells"), py::arg("resolution"), py::arg("origin") = Eigen::Vector2d::Zero(),
           "from a (height, width) uint8 array, row 0 = lowest y; resolution in m, origin in m")
      .def_property_readonly("geometry", &OccupancyGrid::geometry, "grid geometry")
      .def_property_readonly("width", &OccupancyGrid::width, "cells along x")
      .def_property_readonly("height", &OccupancyGrid::height, "cells along y")
      .def_property_readonly("resolution", &OccupancyGrid::resolution, "cell side, metres")
      .def_property_readonly("known_count", &OccupancyGrid::known_count, "number of known cells")
      .def_property_readonly("known_fraction", &OccupancyGrid::known_fraction, "known fraction of all cells")
      .def("cells", &CellsArray, "copy of the cells as a (height, width) uint8 array, row 0 = lowest y")
      .def("merge_from", &OccupancyGrid::MergeFrom, py::arg("peer"), "merge a peer's map; returns cells newly known")
      .def("inflate", [](const OccupancyGrid& g, double radius_m) {
             auto mask = InflateObstacles(g, radius_m);
             py::array_t<uint8_t> out({g.height(), g.width()});
             std::copy(mask.begin(), mask.end(), out.mutable_data());
             return out;
           }, py::arg("radius_m"), "cells within radius_m (m) of an occupied cell, as a (height, width) array");
}

void AddOctomapBindings(py::module_& m) {
  m.def("export_octomap", &ExportOctomap, py::arg("grid"), py::arg("path"), py::arg("z_min") = 0.0,
        py::arg("z_max") = 0.5, "write a belief map as a binary OctoMap .bt (z band in metres)");
  py::class_<OctomapSlice>(m, "OctomapSlice", "height band (m) and output resolution (m; <= 0: the octree's)")
      .def(py::init<>())
      .def_readwrite("z_min", &OctomapSlice::z_min, "lower edge of the band, metres")
      .def_readwrite("z_max", &OctomapSlice::z_max, "upper edge of the band, metres")
      .def_readwrite("resolution", &OctomapSlice::resolution, "output cell size, metres");
  m.def("import_octomap", &ImportOctomap, py::arg("path"), py::arg("slice") = OctomapSlice{},
        "read a .bt/.ot OctoMap and slice a height band into a 2-D grid");
}
}  // namespace

void AddMapBindings(py::module_& m) {
  AddGridBindings(m);
  AddOctomapBindings(m);
}

}  // namespace dexplore::bindings
