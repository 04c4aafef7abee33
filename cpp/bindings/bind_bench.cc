// Micro-benchmarks (cpp/bench).
#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/bench/benchmarks.h"

namespace dexplore::bindings {
void AddBenchBindings(py::module_& m) {
  m.def("bench_scan", &BenchScan, py::arg("seconds") = 2.0,
        "lidar scans/s into a 0.1 m grid vs OctoMap insertPointCloud (dict of figures)");
  m.def("bench_mcts", &BenchMcts, py::arg("seconds") = 2.0, py::call_guard<py::gil_scoped_release>(),
        "DMCE MCTS iterations per second (0.5 m forest, 90 beams, depth 5, 4 peers, PPI on; dict of figures)");
  m.def("bench_auth", &BenchAuth, py::arg("seconds") = 2.0, py::call_guard<py::gil_scoped_release>(),
        "authenticating a plan message: the team key's HMAC-SHA256 vs per-robot Ed25519 (dict of figures)");
}
}  // namespace dexplore::bindings
