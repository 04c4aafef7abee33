// Parameters of the baselines `rrt` and `mmpf` (the planners themselves are
// built through the episode by method name).
#include <string>

#include "bindings.h"
#include "dexplore/planners/method_params.h"

namespace dexplore::bindings {

void BindBaselines(py::module_& m) {
  py::class_<RrtParams>(m, "RrtParams", "RRT frontier exploration (Umari & Mukhopadhyay 2017)")
      .def(py::init<>())
      .def_readwrite("local_eta_m", &RrtParams::local_eta_m, "local tree step eta, metres")
      .def_readwrite("global_eta_m", &RrtParams::global_eta_m, "global tree step eta, metres")
      .def_readwrite("decide_iterations", &RrtParams::decide_iterations,
                     "extra iterations (local + global extension) per decision, count")
      .def_readwrite("bucket_m", &RrtParams::bucket_m, "nearest-vertex bucket size of the trees, metres")
      .def_readwrite("bandwidth_m", &RrtParams::bandwidth_m, "mean-shift bandwidth of the point filter, metres")
      .def_readwrite("info_radius_m", &RrtParams::info_radius_m, "information gain = unknown area within this, metres")
      .def_readwrite("info_multiplier", &RrtParams::info_multiplier,
                     "revenue = gain [m^2] x this - path cost [m], unitless")
      .def_readwrite("hysteresis_radius_m", &RrtParams::hysteresis_radius_m,
                     "points this close to the current goal get the hysteresis gain, metres")
      .def_readwrite("hysteresis_gain", &RrtParams::hysteresis_gain, "gain multiplier near the current goal, unitless")
      .def_readwrite("drop_radius_m", &RrtParams::drop_radius_m,
                     "a point is dropped when the unknown area within this falls below drop_gain_m2, metres")
      .def_readwrite("drop_gain_m2", &RrtParams::drop_gain_m2, "see drop_radius_m, square metres")
      .def_readwrite("replan_period_s", &RrtParams::replan_period_s, "decide again at least this often, seconds")
      .def_readwrite("inflation_penalty", &RrtParams::inflation_penalty,
                     "path cost factor inside the inflation band, unitless (>= 0)")
      .def_readwrite("goal_tolerance_m", &RrtParams::goal_tolerance_m, "a goal this close counts as reached, metres")
      .def_readwrite("max_raw_points", &RrtParams::max_raw_points, "cap on detections between two filter runs, count")
      .def("validate", &RrtParams::Validate, "raises ValueError naming the first out-of-range field");

  py::class_<MmpfParams>(m, "MmpfParams", "multi-robot multi-target potential field (SMMR-Explore), metric units")
      .def(py::init<>())
      .def_readwrite("cluster_radius_m", &MmpfParams::cluster_radius_m,
                     "frontier cells within this of a seed form one target, metres")
      .def_readwrite("gain_k", &MmpfParams::gain_k, "K, attraction weight of -K gain / d, unitless")
      .def_readwrite("min_distance_m", &MmpfParams::min_distance_m, "wave-front distance d clamped to >= this, metres")
      .def_readwrite("interference_radius_m", &MmpfParams::interference_radius_m,
                     "teammates within this add (r - d) to the potential, metres")
      .def_readwrite("revisit_penalty", &MmpfParams::revisit_penalty,
                     "weight of one recent own position, potential units")
      .def_readwrite("revisit_radius_m", &MmpfParams::revisit_radius_m,
                     "a recent position penalises cells within this (linear fall-off), metres")
      .def_readwrite("revisit_window_s", &MmpfParams::revisit_window_s, "own positions are remembered this long, seconds")
      .def_readwrite("descent_length_m", &MmpfParams::descent_length_m,
                     "descend round(this / resolution) 4-neighbour steps, metres")
      .def_readwrite("eight_connected_wavefront", &MmpfParams::eight_connected_wavefront,
                     "wave-front over 8 instead of 4 neighbours, bool")
      .def_readwrite("replan_period_s", &MmpfParams::replan_period_s, "decision period, seconds")
      .def_readwrite("goal_tolerance_m", &MmpfParams::goal_tolerance_m,
                     "a committed target this close counts as reached, metres")
      .def("validate", &MmpfParams::Validate, "raises ValueError naming the first out-of-range field");

  // The groups on MethodParams (bound in bind_planners.cc), unless bound there.
  auto method_params = py::reinterpret_borrow<py::class_<MethodParams>>(m.attr("MethodParams"));
  if (!py::hasattr(method_params, "rrt"))
    method_params.def_readwrite("rrt", &MethodParams::rrt, "rrt baseline (RrtParams)");
  if (!py::hasattr(method_params, "mmpf"))
    method_params.def_readwrite("mmpf", &MethodParams::mmpf, "mmpf baseline (MmpfParams)");
}

}  // namespace dexplore::bindings
