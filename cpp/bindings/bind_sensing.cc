// Sensing (cpp/sensing): the lidar and the line-of-sight radio. LidarParams is
// a common type (bind_common.cc).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/sensing/lidar.h"
#include "dexplore/sensing/radio.h"

namespace dexplore::bindings {

namespace {
void AddLidarBindings(py::module_& m) {
  py::class_<Lidar>(m, "Lidar", "Lidar with precomputed rays for one grid geometry")
      .def(py::init<const LidarParams&, const GridGeometry&>(), py::arg("params"), py::arg("geometry"),
           "rays for this geometry; raises ValueError for beams < 1 or range_m <= 0")
      .def_property_readonly("params", &Lidar::params, "the lidar's parameters")
      .def(
          "scan",
          [](const Lidar& lidar, const OccupancyGrid& truth, const Eigen::Vector2d& position, OccupancyGrid& belief) {
            return lidar.Scan(truth, position, &belief);
          },
          py::arg("truth"), py::arg("position"), py::arg("belief"),
          "cast a scan from position (m) on truth into belief (in place); returns cells newly known")
      .def(
          "scan_observed",
          [](const Lidar& lidar, const OccupancyGrid& truth, const Eigen::Vector2d& position, OccupancyGrid& belief) {
            std::vector<int32_t> observed;
            const int64_t gained = lidar.Scan(truth, position, &belief, &observed);
            py::array_t<int32_t> indices(static_cast<py::ssize_t>(observed.size()));
            std::copy(observed.begin(), observed.end(), indices.mutable_data());
            return py::make_tuple(gained, indices);
          },
          py::arg("truth"), py::arg("position"), py::arg("belief"),
          "like scan (position in m); returns (cells newly known, int32 linear indices iy*width+ix of observed cells)")
      .def(
          "ranges",
          [](const Lidar& lidar, const OccupancyGrid& truth, const Eigen::Vector2d& position) {
            std::vector<double> ranges;
            lidar.Ranges(truth, position, &ranges);
            py::array_t<double> out(static_cast<py::ssize_t>(ranges.size()));
            std::copy(ranges.begin(), ranges.end(), out.mutable_data());
            return out;
          },
          py::arg("truth"), py::arg("position"),
          "per-beam distance (m) from the sensor cell centre to the first occupied cell, range_m if none");
}

void AddRadioBindings(py::module_& m) {
  py::class_<RadioParams> radio(m, "RadioParams", "Line-of-sight radio: maximum link distance (m)");
  radio.def(py::init([](double range_m) { return RadioParams{range_m}; }), py::arg("range_m") = 15.0,
            "maximum link distance, metres");
  BindFields(radio);

  m.def(
      "can_talk",
      [](const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double range_m) {
        return CanTalk(truth, a, b, RadioParams{range_m});
      },
      py::arg("truth"), py::arg("a"), py::arg("b"), py::arg("range_m") = 15.0,
      "True iff points a, b (m) are within range_m (m) and their segment crosses no occupied truth cell");
}
}  // namespace

void AddSensingBindings(py::module_& m) {
  AddLidarBindings(m);
  AddRadioBindings(m);
}

}  // namespace dexplore::bindings
