// The team's LCM channel names (gossip/channels.h): the one place they are built and read.
#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/gossip/channels.h"

namespace dexplore::bindings {

namespace {
RadioKind KindNamed(const std::string& name) {
  for (int k = 0; k < kNumRadioKinds; ++k)
    if (name == RadioKindName(static_cast<RadioKind>(k))) return static_cast<RadioKind>(k);
  throw py::value_error("radio kind must be PLAN, MAP or BEACON, got '" + name + "'");
}
}  // namespace

void BindChannels(py::module_& m) {
  m.attr("DEFAULT_CHANNEL_PREFIX") = ChannelNames::kDefaultPrefix;
  m.attr("ANY_CHANNEL_PREFIX") = ChannelNames::kAnyPrefix;
  py::class_<ChannelNames>(m, "ChannelNames", "a team's LCM channel names, <prefix><robot>_<NAME>")
      .def(py::init([](const std::string& prefix) { return ChannelNames{prefix}; }),
           py::arg("prefix") = ChannelNames::kDefaultPrefix)
      .def_readonly("prefix", &ChannelNames::prefix)
      .def("pose", &ChannelNames::Pose, py::arg("robot"))
      .def("scan", &ChannelNames::Scan, py::arg("robot"))
      .def("local_map", &ChannelNames::LocalMap, py::arg("robot"))
      .def("goal", &ChannelNames::Goal, py::arg("robot"))
      .def("goal_result", &ChannelNames::GoalResult, py::arg("robot"))
      .def("status", &ChannelNames::Status, py::arg("robot"))
      .def("belief", &ChannelNames::Belief, py::arg("robot"))
      .def(
          "tx", [](const ChannelNames& c, int robot, const std::string& kind) { return c.Tx(robot, KindNamed(kind)); },
          py::arg("robot"), py::arg("kind"), "<prefix><robot>_TX_<KIND>, kind PLAN, MAP or BEACON")
      .def(
          "rx",
          [](const ChannelNames& c, int receiver, int transmitter, const std::string& kind) {
            return c.Rx(receiver, transmitter, KindNamed(kind));
          },
          py::arg("receiver"), py::arg("transmitter"), py::arg("kind"),
          "<prefix><receiver>_RX<transmitter>_<KIND>: the transmission as the receiver got it")
      .def("tx_pattern", &ChannelNames::TxPattern, "LCM subscription pattern of every robot's TX channels")
      .def("rx_pattern", &ChannelNames::RxPattern, "LCM subscription pattern of every robot's RX channels")
      .def("goal_pattern", &ChannelNames::GoalPattern)
      .def("status_pattern", &ChannelNames::StatusPattern)
      .def("belief_pattern", &ChannelNames::BeliefPattern)
      .def_static(
          "parse",
          [](const std::string& channel) -> py::object {
            const auto p = ChannelNames::Parse(channel);
            if (!p) return py::none();
            py::dict d;
            d["prefix"] = p->prefix;
            d["robot"] = p->robot;
            d["name"] = p->name;
            d["transmitter"] = p->transmitter;
            return std::move(d);
          },
          py::arg("channel"),
          "any team's channel as {prefix, robot, name, transmitter} (name POSE, ..., TX_PLAN, RX_PLAN, ...; "
          "transmitter -1 unless RX), or None");
}

}  // namespace dexplore::bindings
