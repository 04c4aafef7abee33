#pragma once
// numpy arrays that several area files return.
#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "bindings.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore::bindings {

/// Points as an (n, 2) float64 array, metres.
inline py::array_t<double> PointsArray(const std::vector<Eigen::Vector2d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    a(static_cast<py::ssize_t>(i), 0) = points[i].x();
    a(static_cast<py::ssize_t>(i), 1) = points[i].y();
  }
  return out;
}

/// A per-cell field as a (height, width) float32 array, row 0 = lowest y (map
/// frame), like OccupancyGrid.cells(); zeros if `values` is empty.
inline py::array_t<float> FieldArray(const GridGeometry& g, const std::vector<float>& values) {
  py::array_t<float> out({g.height, g.width});
  if (values.empty()) std::fill(out.mutable_data(), out.mutable_data() + out.size(), 0.0f);
  else std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace dexplore::bindings
