// Metrics (cpp/metrics): team coverage and overlap, and threshold crossings.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "dexplore/metrics/coverage_tracker.h"
#include "dexplore/metrics/threshold_crossing.h"
#include "dexplore/metrics/transit.h"

namespace dexplore::bindings {

namespace {
void AddCoverageTrackerBindings(py::module_& m) {
  py::class_<CoverageTracker>(m, "CoverageTracker",
                              "exact team coverage and lifetime overlap on the truth's explorable cells")
      .def(py::init([](const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& explorable,
                       int num_robots) {
             return CoverageTracker(std::vector<uint8_t>(explorable.data(), explorable.data() + explorable.size()),
                                    num_robots);
           }), py::arg("explorable"), py::arg("num_robots"), "explorable: (height, width) mask, row 0 = lowest y")
      .def("mark", [](CoverageTracker& t, const py::array_t<int32_t, py::array::c_style | py::array::forcecast>& cells,
                      int robot) {
             if (robot < 0 || robot >= t.num_robots())
               throw std::out_of_range("robot id " + std::to_string(robot) + " outside the team [0, " +
                                       std::to_string(t.num_robots()) + ")");
             const auto n = static_cast<int64_t>(t.explorable().size());
             for (py::ssize_t k = 0; k < cells.size(); ++k) {
               const int32_t c = cells.data()[k];
               if (c < 0 || c >= n) throw std::out_of_range("cell index outside the map");
               t.Mark(c, robot);
             }
           }, py::arg("cells"), py::arg("robot"), "count cells (flat indices) robot's own sensor observed")
      .def_property_readonly("coverage", &CoverageTracker::coverage, "covered fraction of the explorable cells")
      .def_property_readonly("overlap", &CoverageTracker::overlap,
                             "fraction of covered cells observed by two or more robots")
      .def_property_readonly("covered_count", &CoverageTracker::covered_count, "cells covered")
      .def_property_readonly("explorable_count", &CoverageTracker::explorable_count, "explorable cells")
      .def("first_count", &CoverageTracker::first_count, py::arg("robot"),
           "explorable cells the robot observed before any other robot")
      .def("late_count", &CoverageTracker::late_count, py::arg("robot"),
           "explorable cells the robot observed after another robot had (its overlap)")
      .def("first_late_counts", [](const CoverageTracker& t, int num_robots) {
             py::array_t<int64_t> out({2, num_robots});
             for (int i = 0; i < num_robots; ++i) {
               out.mutable_at(0, i) = t.first_count(i);
               out.mutable_at(1, i) = t.late_count(i);
             }
             return out;
           }, py::arg("num_robots"), "(2, num_robots) array: first_count and late_count of robots 0..num_robots-1");
}

void AddThresholdCrossingBindings(py::module_& m) {
  py::class_<ThresholdCrossing>(m, "ThresholdCrossing",
                                "the first time a coverage series reaches a threshold, interpolated within the step")
      .def(py::init<double>(), py::arg("threshold"), "threshold: fraction in (0, 1]")
      .def("update", &ThresholdCrossing::Update, py::arg("before"), py::arg("after"), py::arg("time_s"),
           py::arg("dt_s"), "coverage went from before to after over the step ending at time_s (s) of length dt_s; "
           "True the first time the threshold is reached")
      .def_property_readonly("threshold", &ThresholdCrossing::threshold, "fraction")
      .def_property_readonly("reached", &ThresholdCrossing::reached, "reached yet")
      .def_property_readonly("time_s", [](const ThresholdCrossing& c) -> py::object {
             return c.reached() ? py::cast(c.time_s()) : py::none();
           }, "the crossing instant, seconds, or None");
}

void AddTransitBindings(py::module_& m) {
  m.def("transit_cells", [](const OccupancyGrid& truth, double passage_width_m) {
          if (!(passage_width_m > 0.0))
            throw std::invalid_argument("passage_width_m must be > 0 (metres), got " + std::to_string(passage_width_m));
          const std::vector<uint8_t> transit = TransitCells(truth, passage_width_m);
          const GridGeometry& g = truth.geometry();
          py::array_t<uint8_t> out({g.height, g.width});
          std::copy(transit.begin(), transit.end(), out.mutable_data());
          return out;
        }, py::arg("truth"), py::arg("passage_width_m") = kTransitPassageWidthM,
        "transit cells of a ground truth (free cells in no free disc of diameter passage_width_m, metres): "
        "(height, width) uint8 mask, 1 = transit, row 0 = lowest y (metrics/transit.h)");
}
}  // namespace

void AddMetricsBindings(py::module_& m) {
  AddCoverageTrackerBindings(m);
  AddThresholdCrossingBindings(m);
  AddTransitBindings(m);
}

}  // namespace dexplore::bindings
