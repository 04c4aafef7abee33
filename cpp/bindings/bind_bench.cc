#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/bench/benchmarks.h"

namespace dexplore::bindings {
void BindBench(py::module_& m) {
  m.def("bench_scan", &BenchScan, py::arg("seconds") = 2.0,
        "lidar scans/s into a 0.1 m grid vs OctoMap insertPointCloud (dict of figures)");
}
}  // namespace dexplore::bindings
