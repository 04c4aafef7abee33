#include "dexplore/daemon/daemon_config.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "dexplore/common/method_traits.h"

namespace dexplore {

namespace {

enum class Kind { kInt, kU64, kDouble, kBool, kString };

struct Field {
  std::string key;
  Kind kind;
  std::function<void*(DaemonConfig&)> ref;
};

template <class T>
constexpr Kind KindOf() {
  if constexpr (std::is_same_v<T, int>) return Kind::kInt;
  else if constexpr (std::is_same_v<T, uint64_t>) return Kind::kU64;
  else if constexpr (std::is_same_v<T, double>) return Kind::kDouble;
  else if constexpr (std::is_same_v<T, bool>) return Kind::kBool;
  else {
    static_assert(std::is_same_v<T, std::string>, "a config key is an int, uint64, double, bool or string");
    return Kind::kString;
  }
}

/// One explicit daemon key (not part of a parameter struct).
template <class T>
void Own(std::vector<Field>* fields, const char* key, T& (*get)(DaemonConfig&)) {
  fields->push_back({key, KindOf<T>(), [get](DaemonConfig& c) -> void* { return &get(c); }});
}

/// Every field of a parameter struct's member list (common/param_list.h), as "<group>.<name>".
template <class S>
void Group(std::vector<Field>* fields, const std::string& group, S& (*get)(DaemonConfig&)) {
  S::Fields([&](const char* name, auto member, const char*, const char*, const Check&) {
    using T = std::remove_reference_t<decltype(std::declval<S&>().*member)>;
    fields->push_back({group + "." + name, KindOf<T>(), [get, member](DaemonConfig& c) -> void* {
                         return &(get(c).*member);
                       }});
  });
}

// The daemon's own keys, then the parameter groups (their keys come from the structs' member lists).
const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = [] {
    std::vector<Field> f;
    using C = DaemonConfig&;
    Own<int>(&f, "robot_id", [](C c) -> int& { return c.robot_id; });
    Own<int>(&f, "num_robots", [](C c) -> int& { return c.num_robots; });
    Own<std::string>(&f, "method", [](C c) -> std::string& { return c.method; });
    Own<uint64_t>(&f, "seed", [](C c) -> uint64_t& { return c.seed; });
    Own<int>(&f, "map.width", [](C c) -> int& { return c.map.width; });
    Own<int>(&f, "map.height", [](C c) -> int& { return c.map.height; });
    Own<double>(&f, "map.resolution", [](C c) -> double& { return c.map.resolution; });
    Own<double>(&f, "map.origin_x", [](C c) -> double& { return c.map.origin.x(); });
    Own<double>(&f, "map.origin_y", [](C c) -> double& { return c.map.origin.y(); });
    Group<RobotParams>(&f, "robot", [](C c) -> RobotParams& { return c.robot; });
    Group<LidarParams>(&f, "lidar", [](C c) -> LidarParams& { return c.robot.lidar; });
    Own<double>(&f, "status_period_s", [](C c) -> double& { return c.status_period_s; });
    Own<double>(&f, "goal_repeat_s", [](C c) -> double& { return c.goal_repeat_s; });
    Own<int>(&f, "max_message_bytes", [](C c) -> int& { return c.max_message_bytes; });
    Own<double>(&f, "max_clock_jump_s", [](C c) -> double& { return c.max_clock_jump_s; });
    Own<std::string>(&f, "lcm_url", [](C c) -> std::string& { return c.lcm_url; });
    Own<std::string>(&f, "channel_prefix", [](C c) -> std::string& { return c.channel_prefix; });
    Own<std::string>(&f, "radio", [](C c) -> std::string& { return c.radio; });
    Own<std::string>(&f, "input", [](C c) -> std::string& { return c.input; });
    Own<int>(&f, "verbose", [](C c) -> int& { return c.verbose; });
    Own<bool>(&f, "lockstep", [](C c) -> bool& { return c.lockstep; });
    // the agent's loop and exchange: the same [agent] keys as a `dexplore run` config
    Group<AgentParams>(&f, "agent", [](C c) -> AgentParams& { return c.agent; });
    // method parameters
    Group<FrontierParams>(&f, "frontier", [](C c) -> FrontierParams& { return c.method_params.frontier; });
    Group<MctsParams>(&f, "mcts", [](C c) -> MctsParams& { return c.method_params.mcts; });
    Group<PpiParams>(&f, "ppi", [](C c) -> PpiParams& { return c.method_params.ppi; });
    Group<GossipParams>(&f, "gossip", [](C c) -> GossipParams& { return c.method_params.gossip; });
    Group<RrtParams>(&f, "rrt", [](C c) -> RrtParams& { return c.method_params.rrt; });
    Group<MmpfParams>(&f, "mmpf", [](C c) -> MmpfParams& { return c.method_params.mmpf; });
    Group<MarvelParams>(&f, "marvel", [](C c) -> MarvelParams& { return c.method_params.marvel; });
    return f;
  }();
  return fields;
}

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
                                "loop/exchange/transport keys and method groups frontier.*, marvel.*, mcts.*, ppi.*, "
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
  robot.Validate();  // robot.*, lidar.*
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
  method_params.marvel.Validate();
}

}  // namespace dexplore
