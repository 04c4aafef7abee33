// Sensing (cpp/sensing): the lidar, range-scan insertion, the line-of-sight radio and the Wi-Fi
// link budget. LidarParams is a common type (bind_common.cc).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/sensing/lidar.h"
#include "dexplore/sensing/radio.h"
#include "dexplore/sensing/scan_insertion.h"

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

void AddScanInsertionBindings(py::module_& m) {
  py::class_<ScanInsertStats>(m, "ScanInsertStats", "What insert_scan did")
      .def_readonly("newly_known", &ScanInsertStats::newly_known, "cells that were unknown before")
      .def_readonly("changed", &ScanInsertStats::changed, "cells whose state changed (newly known, or free -> occupied)")
      .def_readonly("beams_used", &ScanInsertStats::beams_used, "beams that contributed")
      .def_readonly("beams_skipped", &ScanInsertStats::beams_skipped, "NaN, below range_min, or negative readings");

  // The robots' own insertion (RobotAgent::InsertScan, dexplored's scan_t), for scans that come from
  // elsewhere: real laser logs (dexplore replay). Ranges go through float, as scan_t carries them.
  m.def(
      "insert_scan",
      [](OccupancyGrid& belief, const py::array_t<float, py::array::c_style | py::array::forcecast>& ranges,
         const Eigen::Vector2d& origin, double yaw, double angle_min, double angle_increment, double range_min,
         double range_max) {
        if (ranges.ndim() != 1) throw std::invalid_argument("insert_scan: ranges must be a 1-D array");
        RangeScan scan;
        scan.origin = origin;
        scan.yaw = yaw;
        scan.angle_min = angle_min;
        scan.angle_increment = angle_increment;
        scan.range_min = range_min;
        scan.range_max = range_max;
        scan.ranges = ranges.data();
        scan.num_ranges = static_cast<size_t>(ranges.size());
        return InsertScan(scan, &belief);
      },
      py::arg("belief"), py::arg("ranges"), py::arg("origin"), py::arg("yaw"), py::arg("angle_min"),
      py::arg("angle_increment"), py::arg("range_min") = 0.0, py::arg("range_max") = 8.0,
      "insert one planar scan into belief (in place), as the robots do: beam i along yaw + angle_min + "
      "i * angle_increment (rad) from origin (m); ranges in m, NaN = no reading, >= range_max or +inf = no return "
      "(free up to range_max), below range_min skipped; returns ScanInsertStats");
}

void AddRadioBindings(py::module_& m) {
  py::class_<RadioParams> radio(m, "RadioParams", "The radio: its model (disk: line of sight within range_m; wifi: the link budget of the wifi_* fields), loss and delay");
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

  py::class_<WifiLink>(m, "WifiLink", "one Wi-Fi link's budget on the ground truth (radio.model = wifi)")
      .def_readonly("distance_m", &WifiLink::distance_m, "link distance, metres")
      .def_readonly("walls", &WifiLink::walls,
                    "runs of occupied truth cells on the straight ray (counted while the link could still be "
                    "routed: 0 out of reach, at most one more than it can take)")
      .def_readonly("path_loss_db", &WifiLink::path_loss_db, "log-distance path loss plus the walls, dB")
      .def_readonly("snr_db", &WifiLink::snr_db, "transmit power - path loss - noise floor, dB")
      .def_readonly("loss", &WifiLink::loss, "probability that a copy is lost, from the SNR")
      .def_readonly("routed", &WifiLink::routed, "on the grid, within wifi_max_range_m and loss < wifi_cutoff_loss")
      .def("__repr__", [](const WifiLink& l) {
        return "WifiLink(distance_m=" + std::to_string(l.distance_m) + ", walls=" + std::to_string(l.walls) +
               ", snr_db=" + std::to_string(l.snr_db) + ", loss=" + std::to_string(l.loss) +
               ", routed=" + (l.routed ? "True" : "False") + ")";
      });
  m.def("wifi_link", &WifiLinkBudget, py::arg("truth"), py::arg("a"), py::arg("b"), py::arg("params") = RadioParams{},
        "the Wi-Fi link budget between points a, b (m) on truth, by the radio.wifi_* parameters of params");
  m.def(
      "walls_crossed",
      [](const OccupancyGrid& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return WallsCrossed(truth, a, b);
      },
      py::arg("truth"), py::arg("a"), py::arg("b"),
      "runs of consecutive occupied truth cells the segment a-b (m) crosses, each counted as one wall");
}
}  // namespace

void AddSensingBindings(py::module_& m) {
  AddLidarBindings(m);
  AddScanInsertionBindings(m);
  AddRadioBindings(m);
}

}  // namespace dexplore::bindings
