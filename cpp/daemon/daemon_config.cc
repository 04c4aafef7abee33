#include "dexplore/daemon/daemon_config.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "dexplore/common/method_traits.h"

namespace dexplore {

namespace {

enum class Kind { kInt, kU64, kDouble, kBool, kString };

struct Field {
  const char* key;
  Kind kind;
  void* (*ref)(DaemonConfig&);
};

#define DX_FIELD(key, kind, member) \
  Field { key, Kind::kind, [](DaemonConfig& c) -> void* { return &c.member; } }

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = {
      DX_FIELD("robot_id", kInt, robot_id),
      DX_FIELD("num_robots", kInt, num_robots),
      DX_FIELD("method", kString, method),
      DX_FIELD("seed", kU64, seed),
      DX_FIELD("map.width", kInt, map.width),
      DX_FIELD("map.height", kInt, map.height),
      DX_FIELD("map.resolution", kDouble, map.resolution),
      DX_FIELD("map.origin_x", kDouble, map.origin.x()),
      DX_FIELD("map.origin_y", kDouble, map.origin.y()),
      DX_FIELD("robot.speed_mps", kDouble, robot.speed_mps),
      DX_FIELD("robot.diameter_m", kDouble, robot.diameter_m),
      DX_FIELD("robot.inflation_factor", kDouble, robot.inflation_factor),
      DX_FIELD("lidar.beams", kInt, robot.lidar.beams),
      DX_FIELD("lidar.range_m", kDouble, robot.lidar.range_m),
      DX_FIELD("status_period_s", kDouble, status_period_s),
      DX_FIELD("goal_repeat_s", kDouble, goal_repeat_s),
      DX_FIELD("max_message_bytes", kInt, max_message_bytes),
      DX_FIELD("max_clock_jump_s", kDouble, max_clock_jump_s),
      DX_FIELD("lcm_url", kString, lcm_url),
      DX_FIELD("channel_prefix", kString, channel_prefix),
      DX_FIELD("radio", kString, radio),
      DX_FIELD("input", kString, input),
      DX_FIELD("verbose", kInt, verbose),
      DX_FIELD("lockstep", kBool, lockstep),
      // the agent's loop and exchange: the same [agent] keys as a `dexplore run` config
      DX_FIELD("agent.iterations_per_s", kInt, agent.iterations_per_s),
      DX_FIELD("agent.iterations_per_decision", kInt, agent.iterations_per_decision),
      DX_FIELD("agent.stuck_timeout_s", kDouble, agent.stuck_timeout_s),
      DX_FIELD("agent.idle_retry_s", kDouble, agent.idle_retry_s),
      DX_FIELD("agent.goal_tolerance_m", kDouble, agent.goal_tolerance_m),
      DX_FIELD("agent.map_share_period_s", kDouble, agent.map_share_period_s),
      DX_FIELD("agent.beacon_period_s", kDouble, agent.beacon_period_s),
      DX_FIELD("agent.neighbor_timeout_s", kDouble, agent.neighbor_timeout_s),
      DX_FIELD("agent.tile_cells", kInt, agent.tile_cells),
      DX_FIELD("agent.refresh_tiles", kInt, agent.refresh_tiles),
      DX_FIELD("agent.max_path_points", kInt, agent.max_path_points),
      // method parameters
      DX_FIELD("frontier.min_cluster_cells", kInt, method_params.frontier.min_cluster_cells),
      DX_FIELD("frontier.replan_period_s", kDouble, method_params.frontier.replan_period_s),
      DX_FIELD("mcts.gamma", kDouble, method_params.mcts.gamma),
      DX_FIELD("mcts.exploration_c", kDouble, method_params.mcts.exploration_c),
      DX_FIELD("mcts.actions_per_node", kInt, method_params.mcts.actions_per_node),
      DX_FIELD("mcts.action_length_m", kDouble, method_params.mcts.action_length_m),
      DX_FIELD("mcts.sibling_min_sep_deg", kDouble, method_params.mcts.sibling_min_sep_deg),
      DX_FIELD("mcts.max_turn_deg", kDouble, method_params.mcts.max_turn_deg),
      DX_FIELD("mcts.frontier_actions", kInt, method_params.mcts.frontier_actions),
      DX_FIELD("mcts.rollout_depth", kInt, method_params.mcts.rollout_depth),
      DX_FIELD("mcts.rollout_beams", kInt, method_params.mcts.rollout_beams),
      DX_FIELD("mcts.rollout_range_m", kDouble, method_params.mcts.rollout_range_m),
      DX_FIELD("mcts.gain_discount", kDouble, method_params.mcts.gain_discount),
      DX_FIELD("mcts.action_overhead_s", kDouble, method_params.mcts.action_overhead_s),
      DX_FIELD("mcts.min_root_visits", kInt, method_params.mcts.min_root_visits),
      DX_FIELD("mcts.value_area_m2", kDouble, method_params.mcts.value_area_m2),
      DX_FIELD("mcts.min_gain_m2", kDouble, method_params.mcts.min_gain_m2),
      DX_FIELD("mcts.max_plan_waypoints", kInt, method_params.mcts.max_plan_waypoints),
      DX_FIELD("mcts.reuse_tolerance_m", kDouble, method_params.mcts.reuse_tolerance_m),
      DX_FIELD("mcts.peer_fresh_s", kDouble, method_params.mcts.peer_fresh_s),
      DX_FIELD("mcts.sample_attempts", kInt, method_params.mcts.sample_attempts),
      DX_FIELD("mcts.fallback_min_distance_m", kDouble, method_params.mcts.fallback_min_distance_m),
      DX_FIELD("mcts.reachable_root_actions", kBool, method_params.mcts.reachable_root_actions),
      DX_FIELD("mcts.min_displacement_fraction", kDouble, method_params.mcts.min_displacement_fraction),
      DX_FIELD("mcts.replan_exhausted_goals", kBool, method_params.mcts.replan_exhausted_goals),
      DX_FIELD("ppi.lambda_ppi", kDouble, method_params.ppi.lambda_ppi),
      DX_FIELD("ppi.sigma_m", kDouble, method_params.ppi.sigma_m),
      DX_FIELD("ppi.lambda_s", kDouble, method_params.ppi.lambda_s),
      DX_FIELD("ppi.spacing_m", kDouble, method_params.ppi.spacing_m),
      DX_FIELD("ppi.fresh_s", kDouble, method_params.ppi.fresh_s),
      DX_FIELD("ppi.truncate_sigmas", kDouble, method_params.ppi.truncate_sigmas),
      DX_FIELD("gossip.publish_period_s", kDouble, method_params.gossip.publish_period_s),
      DX_FIELD("gossip.buffer_per_peer", kInt, method_params.gossip.buffer_per_peer),
      DX_FIELD("gossip.fresh_s", kDouble, method_params.gossip.fresh_s),
      DX_FIELD("gossip.relay_policy", kString, method_params.gossip.relay_policy),
      DX_FIELD("gossip.hop_limit", kInt, method_params.gossip.hop_limit),
      DX_FIELD("gossip.bytes_per_s", kDouble, method_params.gossip.bytes_per_s),
      DX_FIELD("gossip.max_waypoints", kInt, method_params.gossip.max_waypoints),
      DX_FIELD("gossip.max_hop_count", kInt, method_params.gossip.max_hop_count),
      DX_FIELD("gossip.future_tolerance_s", kDouble, method_params.gossip.future_tolerance_s),
      DX_FIELD("rrt.local_eta_m", kDouble, method_params.rrt.local_eta_m),
      DX_FIELD("rrt.global_eta_m", kDouble, method_params.rrt.global_eta_m),
      DX_FIELD("rrt.decide_iterations", kInt, method_params.rrt.decide_iterations),
      DX_FIELD("rrt.bucket_m", kDouble, method_params.rrt.bucket_m),
      DX_FIELD("rrt.bandwidth_m", kDouble, method_params.rrt.bandwidth_m),
      DX_FIELD("rrt.info_radius_m", kDouble, method_params.rrt.info_radius_m),
      DX_FIELD("rrt.info_multiplier", kDouble, method_params.rrt.info_multiplier),
      DX_FIELD("rrt.hysteresis_radius_m", kDouble, method_params.rrt.hysteresis_radius_m),
      DX_FIELD("rrt.hysteresis_gain", kDouble, method_params.rrt.hysteresis_gain),
      DX_FIELD("rrt.drop_radius_m", kDouble, method_params.rrt.drop_radius_m),
      DX_FIELD("rrt.drop_gain_m2", kDouble, method_params.rrt.drop_gain_m2),
      DX_FIELD("rrt.replan_period_s", kDouble, method_params.rrt.replan_period_s),
      DX_FIELD("rrt.inflation_penalty", kDouble, method_params.rrt.inflation_penalty),
      DX_FIELD("rrt.goal_tolerance_m", kDouble, method_params.rrt.goal_tolerance_m),
      DX_FIELD("rrt.max_raw_points", kInt, method_params.rrt.max_raw_points),
      DX_FIELD("mmpf.cluster_radius_m", kDouble, method_params.mmpf.cluster_radius_m),
      DX_FIELD("mmpf.gain_k", kDouble, method_params.mmpf.gain_k),
      DX_FIELD("mmpf.min_distance_m", kDouble, method_params.mmpf.min_distance_m),
      DX_FIELD("mmpf.interference_radius_m", kDouble, method_params.mmpf.interference_radius_m),
      DX_FIELD("mmpf.revisit_penalty", kDouble, method_params.mmpf.revisit_penalty),
      DX_FIELD("mmpf.revisit_radius_m", kDouble, method_params.mmpf.revisit_radius_m),
      DX_FIELD("mmpf.revisit_window_s", kDouble, method_params.mmpf.revisit_window_s),
      DX_FIELD("mmpf.descent_length_m", kDouble, method_params.mmpf.descent_length_m),
      DX_FIELD("mmpf.eight_connected_wavefront", kBool, method_params.mmpf.eight_connected_wavefront),
      DX_FIELD("mmpf.replan_period_s", kDouble, method_params.mmpf.replan_period_s),
      DX_FIELD("mmpf.goal_tolerance_m", kDouble, method_params.mmpf.goal_tolerance_m),
  };
  return fields;
}
#undef DX_FIELD

const Field* Find(const std::string& key) {
  for (const Field& f : Fields())
    if (key == f.key) return &f;
  return nullptr;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string Unquote(const std::string& v) {
  if (v.size() >= 2 && ((v.front() == '"' && v.back() == '"') || (v.front() == '\'' && v.back() == '\'')))
    return v.substr(1, v.size() - 2);
  return v;
}

// Strips a trailing "# comment" that is not inside quotes.
std::string StripComment(const std::string& line) {
  char quote = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    }
  }
  return line;
}

[[noreturn]] void BadValue(const std::string& key, const std::string& value, const char* what) {
  throw std::invalid_argument("config key '" + key + "': cannot parse '" + value + "' as " + what);
}

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }

}  // namespace

void DaemonConfig::Set(const std::string& key_in, const std::string& value_in) {
  const std::string key = Trim(key_in);
  const std::string value = Unquote(Trim(value_in));
  const Field* f = Find(key);
  if (f == nullptr) {
    throw std::invalid_argument("unknown config key '" + key +
                                "'; keys are robot_id, num_robots, method, seed, map.*, robot.*, lidar.*, the "
                                "loop/exchange/transport keys and method groups frontier.*, mcts.*, ppi.*, "
                                "gossip.*, rrt.*, mmpf.* (see dexplored --print-config)");
  }
  void* p = f->ref(*this);
  errno = 0;
  char* end = nullptr;
  switch (f->kind) {
    case Kind::kInt: {
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || errno != 0 || v < -2147483647L || v > 2147483647L)
        BadValue(key, value, "an integer");
      *static_cast<int*>(p) = static_cast<int>(v);
      break;
    }
    case Kind::kU64: {
      const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || value[0] == '-' || *end != '\0' || errno != 0) BadValue(key, value, "an unsigned integer");
      *static_cast<uint64_t*>(p) = static_cast<uint64_t>(v);
      break;
    }
    case Kind::kDouble: {
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) BadValue(key, value, "a finite number");
      *static_cast<double*>(p) = v;
      break;
    }
    case Kind::kBool: {
      std::string v = value;
      std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (v == "true" || v == "1" || v == "on" || v == "yes") *static_cast<bool*>(p) = true;
      else if (v == "false" || v == "0" || v == "off" || v == "no") *static_cast<bool*>(p) = false;
      else BadValue(key, value, "a boolean (true/false)");
      break;
    }
    case Kind::kString:
      *static_cast<std::string*>(p) = value;
      break;
  }
}

void DaemonConfig::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read config file '" + path + "'; check the path");
  std::string line, group;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = Trim(StripComment(line));
    if (text.empty()) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (text.front() == '[') {
      Require(text.back() == ']', where + "a group header looks like [group]");
      group = Trim(text.substr(1, text.size() - 2));
      continue;
    }
    const size_t eq = text.find('=');
    Require(eq != std::string::npos, where + "expected key = value, got '" + text + "'");
    const std::string key = Trim(text.substr(0, eq));
    try {
      Set(group.empty() ? key : group + "." + key, text.substr(eq + 1));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + e.what());
    }
  }
}

std::string DaemonConfig::Dump() const {
  std::ostringstream out;
  out.precision(17);
  DaemonConfig& self = const_cast<DaemonConfig&>(*this);
  for (const Field& f : Fields()) {
    const std::string key = f.key;
    if (key.rfind("episode.", 0) == 0) continue;  // aliases
    const void* p = f.ref(self);
    out << key << " = ";
    switch (f.kind) {
      case Kind::kInt: out << *static_cast<const int*>(p); break;
      case Kind::kU64: out << *static_cast<const uint64_t*>(p); break;
      case Kind::kDouble: out << *static_cast<const double*>(p); break;
      case Kind::kBool: out << (*static_cast<const bool*>(p) ? "true" : "false"); break;
      case Kind::kString: out << '"' << *static_cast<const std::string*>(p) << '"'; break;
    }
    out << "\n";
  }
  return out.str();
}

std::vector<std::string> DaemonConfig::Keys() {
  std::vector<std::string> keys;
  for (const Field& f : Fields()) keys.emplace_back(f.key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

void DaemonConfig::Validate() const {
  Require(num_robots >= 1 && num_robots <= 1024, "num_robots must be in [1, 1024], got " + std::to_string(num_robots));
  Require(robot_id >= 0 && robot_id < num_robots,
          "robot_id must be in [0, num_robots), got " + std::to_string(robot_id) + " with num_robots " +
              std::to_string(num_robots));
  TraitsOf(method);  // @throws std::invalid_argument for an unknown method, listing the known ones
  Require(map.width >= 1 && map.height >= 1 && int64_t{map.width} * map.height <= 100000000,
          "map.width and map.height (cells) must be set, >= 1 and their product <= 1e8; pass the shared map "
          "grid, e.g. --set map.width=120 --set map.height=120");
  Require(Positive(map.resolution), "map.resolution must be a positive number of metres");
  Require(std::isfinite(map.origin.x()) && std::isfinite(map.origin.y()), "map.origin_x/y must be finite metres");
  Require(Positive(robot.speed_mps), "robot.speed_mps must be positive (m/s)");
  Require(Positive(robot.diameter_m), "robot.diameter_m must be positive (metres)");
  Require(robot.inflation_factor >= 0.0, "robot.inflation_factor must be >= 0");
  Require(robot.lidar.beams >= 1 && robot.lidar.beams <= 100000, "lidar.beams must be in [1, 100000]");
  Require(Positive(robot.lidar.range_m), "lidar.range_m must be positive (metres)");
  agent.Validate();
  Require(status_period_s >= 0.0, "status_period_s must be >= 0 (seconds; 0 = every tick)");
  Require(Positive(goal_repeat_s), "goal_repeat_s must be positive (seconds)");
  Require(max_message_bytes >= 1024 && max_message_bytes <= (1 << 24), "max_message_bytes must be in [1024, 2^24]");
  Require(Positive(max_clock_jump_s), "max_clock_jump_s must be positive (seconds)");
  Require(!channel_prefix.empty() && channel_prefix.size() <= 16 &&
              channel_prefix.find_first_of("0123456789_.*+?()[]{}|^$\\ ") == std::string::npos,
          "channel_prefix must be 1-16 characters without digits, '_', spaces or regex characters");
  Require(radio == "world" || radio == "direct", "radio must be 'world' (radio simulator) or 'direct' (real radios)");
  Require(input == "scan" || input == "map", "input must be 'scan' (pose + scan_t) or 'map' (pose + map_patch_t)");
  method_params.gossip.Validate();
}

}  // namespace dexplore
