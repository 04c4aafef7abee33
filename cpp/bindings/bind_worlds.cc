#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.h"
#include "dexplore/world/world_generators.h"

namespace dexplore::bindings {

void BindWorlds(py::module_& m) {
  py::class_<GeneratedWorld>(m, "GeneratedWorld", "A generated ground truth with the defaults that suit it")
      .def_readonly("kind", &GeneratedWorld::kind, "'open', 'forest', 'urban' or 'tunnel'")
      .def_readonly("truth", &GeneratedWorld::truth, "ground-truth OccupancyGrid (free/occupied only, border occupied)")
      .def_readonly("default_start", &GeneratedWorld::default_start, "centre of the default start area, metres")
      .def_readonly("suggested_speed_mps", &GeneratedWorld::suggested_speed_mps, "robot speed, m/s")
      .def_readonly("suggested_diameter_m", &GeneratedWorld::suggested_diameter_m, "robot diameter, metres")
      .def_readonly("stats", &GeneratedWorld::stats, "what the generator built, by name (tunnel: junctions, "
                    "tunnels, loops, caverns), counts")
      .def("__repr__", [](const GeneratedWorld& w) {
        std::ostringstream os;
        os << "<GeneratedWorld " << w.kind << " " << w.truth.width() << "x" << w.truth.height() << " cells at "
           << w.truth.resolution() << " m>";
        return os.str();
      });

  m.def("generate_world", &GenerateWorld, py::arg("kind"), py::arg("seed"), py::arg("resolution_m") = 0.0,
        "deterministic procedural world; resolution_m in metres (<= 0: default_resolution(kind))");
  m.def("world_kinds", &WorldKinds, "names accepted by generate_world");
  m.def("default_resolution", &DefaultResolution, py::arg("kind"),
        "default planning resolution for a kind, metres (0.25 urban, else 0.5)");
}

}  // namespace dexplore::bindings
