// Gossip (cpp/gossip): what robots exchange. Channel names, radio messages, the LCM plan
// codec, relay policies (with a trampoline so Python can implement
// RelayPolicy) and the PlanGossip layer. What an episode's robots exchanged is
// bound with the episode (bind_world.cc).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/trampoline_self_life_support.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "dexplore/gossip/channels.h"
#include "dexplore/gossip/messages.h"
#include "dexplore/gossip/plan_codec.h"
#include "dexplore/gossip/plan_gossip.h"
#include "dexplore/gossip/relay_policy.h"

namespace dexplore::bindings {

namespace {

void AddRadioMessageBindings(py::module_& m) {
  py::enum_<RadioKind>(m, "RadioKind", "what travels over the robots' radio")
      .value("PLAN", RadioKind::kPlan)
      .value("MAP", RadioKind::kMap)
      .value("BEACON", RadioKind::kBeacon);
  m.def("merge_map_patch", [](OccupancyGrid& grid, const py::bytes& data) {
          const std::string s = data;
          PatchInput patch;
          const Reject r = DecodePatch(reinterpret_cast<const uint8_t*>(s.data()), s.size(), grid.geometry(),
                                       grid.geometry().size(), &patch);
          if (r != Reject::kNone) throw std::invalid_argument(std::string("map patch rejected: ") + RejectName(r));
          return MergePatch(patch, &grid);
        }, py::arg("grid"), py::arg("data"), "merge an encoded map_patch_t into grid; returns cells newly known");
}

void AddPlanCodecBindings(py::module_& m) {
  m.def("encoded_plan_size", &EncodedPlanSize, py::arg("num_waypoints"),
        "LCM-encoded size of a plan_t with that many waypoints, bytes (48 + 8 n)");
  m.def("encoded_plan_intent_size", &EncodedPlanIntentSize, py::arg("num_waypoints"), py::arg("num_claims"),
        "LCM-encoded size of a plan_intent_t, bytes (56 + 8 n + 8 m)");
  m.def("encode_plan", [](const PeerPlan& plan, double now_s) {
          const std::vector<uint8_t> b = EncodePlan(plan, now_s);
          return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
        }, py::arg("plan"), py::arg("now_s"),
        "LCM bytes of a plan sent at now_s (the sender's clock, s): a plan_intent_t if plan.has_intent, else a "
        "plan_t; utime = source_utime, age_us = now_s - generation_time_s, float metres");
  m.def("decode_plan", [](const py::bytes& data, int num_robots, double now_s, const GridGeometry* map,
                          int max_waypoints, int max_hop_count, int transmitter) -> py::tuple {
          const std::string s = data;
          PlanLimits limits;
          limits.num_robots = num_robots;
          limits.max_waypoints = max_waypoints;
          limits.max_hop_count = max_hop_count;
          if (map != nullptr) {
            limits.check_map = true;
            limits.map = *map;
          }
          PeerPlan plan;
          const PlanReject r = DecodePlan(reinterpret_cast<const uint8_t*>(s.data()), s.size(), limits, now_s, &plan,
                                          transmitter);
          if (r != PlanReject::kNone) return py::make_tuple(PlanRejectName(r), py::none());
          return py::make_tuple("none", plan);
        }, py::arg("data"), py::arg("num_robots"), py::arg("now_s"), py::arg("map") = nullptr,
        py::arg("max_waypoints") = 64, py::arg("max_hop_count") = 64, py::arg("transmitter") = -1,
        "validate and decode plan_t or plan_intent_t bytes received at now_s (s): (\"none\", PeerPlan) or "
        "(reason, None); never raises");
  m.def("relay_copy", &RelayCopy, py::arg("plan"), py::arg("relayer"),
        "the copy `relayer` forwards: same source, sequence and time; hop_count + 1");
}

// Lets a Python subclass of RelayPolicy implement select(ctx) (and name()).
// select may return a RelayChoice, or an iterable of indices into
// ctx.stored (the own plan is then sent if there is one).
class PyRelayPolicy : public RelayPolicy, public py::trampoline_self_life_support {
 public:
  std::string name() const override {
    py::gil_scoped_acquire gil;
    if (py::function f = py::get_override(static_cast<const RelayPolicy*>(this), "name")) return py::str(f());
    return "python";
  }
  RelayChoice Select(const RelayContext& ctx) override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const RelayPolicy*>(this), "select");
    if (!f) throw std::runtime_error("relay policy: a RelayPolicy subclass must implement select(ctx)");
    py::object result = f(py::cast(&ctx, py::return_value_policy::reference));
    if (py::isinstance<RelayChoice>(result)) return result.cast<RelayChoice>();
    if (result.is_none()) return {ctx.has_own_plan, {}};
    return {ctx.has_own_plan, result.cast<std::vector<int>>()};
  }
};

void AddRelayPolicyBindings(py::module_& m) {
  py::class_<RelayContext>(m, "RelayContext", "what a relay policy sees when a robot publishes")
      .def(py::init<>())
      .def_readwrite("robot_id", &RelayContext::robot_id, "the publishing robot")
      .def_readwrite("time_s", &RelayContext::time_s, "sim time, seconds")
      .def_readwrite("publish_period_s", &RelayContext::publish_period_s, "time since the previous publish, seconds")
      .def_readwrite("has_own_plan", &RelayContext::has_own_plan, "False before the robot's first decision")
      .def_readwrite("own_plan", &RelayContext::own_plan, "this publish's own plan (hop_count 0)")
      .def_readwrite("stored", &RelayContext::stored,
                     "newest held plan per other source (list of PeerPlan, source order); indices for RelayChoice")
      .def_readwrite("neighbors", &RelayContext::neighbors, "robots that will receive this publish");

  py::class_<RelayChoice>(m, "RelayChoice", "send_own: send the own plan; relay: indices into RelayContext.stored")
      .def(py::init([](bool send_own, std::vector<int> relay) { return RelayChoice{send_own, std::move(relay)}; }),
           py::arg("send_own") = true, py::arg("relay") = std::vector<int>{})
      .def_readwrite("send_own", &RelayChoice::send_own, "send the own plan")
      .def_readwrite("relay", &RelayChoice::relay, "indices into RelayContext.stored to forward, in order");

  py::class_<RelayPolicy, PyRelayPolicy, py::smart_holder>(
      m, "RelayPolicy", "relay policy base class: subclass it and implement select(ctx) (and optionally name())")
      .def(py::init<>())
      .def("name", &RelayPolicy::name, "policy name")
      .def("select", &RelayPolicy::Select, py::arg("ctx"),
           "RelayChoice (or a list of indices into ctx.stored) for one robot's publish");
  py::class_<OneHopRelay, RelayPolicy, py::smart_holder>(m, "OneHopRelay", "own plan only (dmce, dmce+ppi)")
      .def(py::init<>());
  py::class_<FloodLatestRelay, RelayPolicy, py::smart_holder>(m, "FloodLatestRelay",
                                                              "own plan and every stored plan (the paper's MH)")
      .def(py::init<>());
  py::class_<HopLimitedRelay, RelayPolicy, py::smart_holder>(
      m, "HopLimitedRelay", "own plan and stored plans with hop_count < hop_limit (at most hop_limit relays)")
      .def(py::init<int>(), py::arg("hop_limit"))
      .def_property_readonly("hop_limit", &HopLimitedRelay::hop_limit, "maximum relays of a plan, count");
  py::class_<ByteBudgetRelay, RelayPolicy, py::smart_holder>(
      m, "ByteBudgetRelay", "token bucket of bytes_per_s per robot: own plan first, then the freshest stored plans")
      .def(py::init<double>(), py::arg("bytes_per_s"))
      .def_property_readonly("bytes_per_s", &ByteBudgetRelay::bytes_per_s, "broadcast budget, bytes per second");
  py::class_<AdaptiveGossipRelay, RelayPolicy, py::smart_holder>(
      m, "AdaptiveGossipRelay",
      "own plan, and each stored plan with probability min(1, relayers / neighbours) (a hash of robot, source and "
      "sequence): dense clusters relay each plan about `relayers` times, sparse chains flood")
      .def(py::init<double>(), py::arg("relayers"))
      .def_property_readonly("relayers", &AdaptiveGossipRelay::relayers, "expected relays per neighbourhood, count")
      .def_static("draw", &AdaptiveGossipRelay::Draw, py::arg("robot"), py::arg("source"), py::arg("sequence"),
                  "the draw in [0, 1) for `robot` relaying `sequence` of `source` (relayed if < the probability)");
  m.def("make_relay_policy", [](const std::string& name, int hop_limit, double bytes_per_s, double relayers) {
          return std::shared_ptr<RelayPolicy>(MakeRelayPolicy(name, hop_limit, bytes_per_s, relayers));
        }, py::arg("name"), py::arg("hop_limit") = 2, py::arg("bytes_per_s") = 2000.0, py::arg("relayers") = 12.0,
        "a built-in relay policy by name (hop_limit: relays; bytes_per_s: bytes per second; relayers: expected "
        "relays per neighbourhood)");
  m.def("relay_policy_names", &RelayPolicyNames, "names accepted by make_relay_policy");
}

py::dict StatsDict(const PlanGossip& g) {
  const CommsStats s = g.stats();
  py::dict d;
  d["messages_sent"] = s.messages_sent;
  d["bytes_sent"] = s.bytes_sent;
  d["accepted_new"] = s.accepted_new;
  d["accepted_relayed"] = s.accepted_relayed;
  d["rejected"] = s.rejected;
  d["publishes"] = g.publishes();
  py::dict reasons;
  for (int r = 1; r < kNumPlanRejects; ++r)
    reasons[PlanRejectName(static_cast<PlanReject>(r))] = g.reject_counts().by_reason[static_cast<size_t>(r)];
  d["rejected_by_reason"] = reasons;
  d["relay_policy"] = g.relay_policy().name();
  return d;
}

void AddPlanGossipBindings(py::module_& m) {
  py::enum_<StoreMode>(m, "StoreMode", "storage rule of received plans")
      .value("BUFFER_PER_SOURCE", StoreMode::kBufferPerSource)
      .value("LATEST_PER_SOURCE", StoreMode::kLatestPerSource);

  py::class_<PlanGossip>(m, "PlanGossip", "in-process plan exchange of the DMCE family (real LCM bytes)")
      .def(py::init([](const GossipParams& params, StoreMode store, bool global_delivery, int num_robots,
                       std::shared_ptr<RelayPolicy> relay, const GridGeometry* map) {
             auto g = std::make_unique<PlanGossip>(params, store, global_delivery, num_robots, std::move(relay));
             if (map != nullptr) g->SetMapGeometry(*map);
             return g;
           }), py::arg("params"), py::arg("store"), py::arg("global_delivery"), py::arg("num_robots"),
           py::arg("relay") = nullptr, py::arg("map") = nullptr,
           "params: GossipParams; relay: a RelayPolicy (None: one-hop); map: reject waypoints outside it")
      .def("exchange", &PlanGossip::Exchange, py::arg("time_s"), py::arg("neighbors"), py::arg("own_plans"),
           "publish if a period has elapsed: neighbors[i] = robots i hears, own_plans[i] = list of (x, y) metres")
      .def("plans_for", &PlanGossip::PlansFor, py::arg("robot"), py::arg("time_s"),
           "the plans robot holds at time_s (s) under the store rule (list of PeerPlan)")
      .def("receive", [](PlanGossip& g, int receiver, int transmitter, const py::bytes& data, double time_s) {
             const std::string s = data;
             return std::string(PlanRejectName(
                 g.Receive(receiver, transmitter, reinterpret_cast<const uint8_t*>(s.data()), s.size(), time_s)));
           }, py::arg("receiver"), py::arg("transmitter"), py::arg("data"), py::arg("time_s"),
           "hand raw bytes to a robot as if transmitter sent them at time_s (s); returns the reject reason or \"none\"")
      .def("set_relay_policy", &PlanGossip::SetRelayPolicy, py::arg("relay"), "replace the relay policy (None: one-hop)")
      .def("set_map_geometry", &PlanGossip::SetMapGeometry, py::arg("map"), "reject received waypoints outside map")
      .def("stats", &StatsDict, "totals: messages, bytes, accepted (new / relayed), rejected by reason")
      .def_property_readonly("relay_policy_name", [](const PlanGossip& g) { return g.relay_policy().name(); },
                             "name of the relay policy in use");
}

RadioKind KindNamed(const std::string& name) {
  for (int k = 0; k < kNumRadioKinds; ++k)
    if (name == RadioKindName(static_cast<RadioKind>(k))) return static_cast<RadioKind>(k);
  throw py::value_error("radio kind must be PLAN, MAP or BEACON, got '" + name + "'");
}

// The team's LCM channel names: the one place they are built and read.
void AddChannelNamesBindings(py::module_& m) {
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
      .def("radio_tick", &ChannelNames::RadioTick, py::arg("receiver"),
           "<prefix><receiver>_RADIO_TICK: lockstep, the radio delivered everything for the receiver's tick")
      .def("tx_pattern", &ChannelNames::TxPattern, "LCM subscription pattern of every robot's TX channels")
      .def("rx_pattern", &ChannelNames::RxPattern, "LCM subscription pattern of every robot's RX channels")
      .def("goal_pattern", &ChannelNames::GoalPattern)
      .def("status_pattern", &ChannelNames::StatusPattern)
      .def("belief_pattern", &ChannelNames::BeliefPattern)
      .def("robot_io_pattern", &ChannelNames::RobotIoPattern,
           "every robot's own POSE, SCAN, LOCAL_MAP, GOAL and GOAL_RESULT (robot side only)")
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

}  // namespace

void AddGossipBindings(py::module_& m) {
  AddChannelNamesBindings(m);
  AddRadioMessageBindings(m);
  AddPlanCodecBindings(m);
  AddRelayPolicyBindings(m);
  AddPlanGossipBindings(m);
}

}  // namespace dexplore::bindings
