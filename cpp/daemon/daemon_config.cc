#include "dexplore/daemon/daemon_config.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "dexplore/common/method_traits.h"

namespace dexplore {

namespace {

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }

// What LCM opens for an empty URL.
std::string LcmDefaultUrl() {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return env != nullptr && *env != '\0' ? env : "udpm://239.255.76.67:7667?ttl=0";
}
// The bus a URL names: its options (ttl, recv_buf_size) do not make another one.
std::string Bus(const std::string& url) { return url.substr(0, url.find('?')); }

}  // namespace

ParamTable DaemonConfig::Table() {
  ParamTable t;
  t.Add("", "robot_id", robot_id, "", "this robot's index in the team, [0, num_robots)");
  t.Add("", "num_robots", num_robots, "count", "team size (valid peer ids are [0, num_robots))");
  t.Add("", "method", method, "", "exploration method (dexplored --list-methods)");
  t.Add("", "seed", seed, "", "the planner's stream is derived from (seed, robot_id)");
  t.Add("", "lockstep", lockstep, "", "lockstep with a world process: also publish changed belief tiles");
  t.Add("", "status_period_s", status_period_s, "seconds", "status period; 0 = after every sensor tick");
  t.Add("", "goal_repeat_s", goal_repeat_s, "seconds", "the current goal is republished this often");
  t.Add("", "max_message_bytes", max_message_bytes, "bytes", "larger incoming messages are rejected unread");
  t.Add("", "clock", clock, "", "wall (a robot: the system clock) or sim (a simulator's clock)");
  t.Add("", "clock_resync_span_s", clock_resync_span_s, "seconds",
        "a clock step is followed once three agreeing stamps span this long");
  t.Add("", "state_dir", state_dir, "",
        "state kept across restarts (the boot epoch); \"\" = $XDG_STATE_HOME/dexplore or ~/.local/state/dexplore");
  t.Add("", "max_clock_jump_s", max_clock_jump_s, "seconds",
        "an own input stamped this much after the previous one is rejected unless three agree");
  t.Add("", "lcm_url", lcm_url, "", "the radio's LCM URL: peers' TX/RX (\"\" = LCM's default / $LCM_DEFAULT_URL)");
  t.Add("", "robot_lcm_url", robot_lcm_url, "",
        "the robot's own I/O (pose, scan, goal, status, ...): a host-local LCM URL, not lcm_url");
  t.Add("", "channel_prefix", channel_prefix, "", "channels are <prefix><id>_<NAME>");
  t.Add("", "radio", radio, "", "world (a radio simulator forwards) or direct (real radios)");
  t.Add("", "input", input, "", "scan (pose + scan_t) or map (pose + map_patch_t)");
  t.Add("", "verbose", verbose, "", "0: warnings, 1: decisions, 2: every message");
  t.Add("", "decisions_csv", decisions_csv, "", "append every decision to this CSV file (\"\" = none)");
  t.Add("test", "throw_at_decision", test_throw_at_decision, "",
        "TEST ONLY: the planner's n-th decision throws (0 = off); never set it on a robot");
  t.Add("map", "width", map.width, "cells", "the team's shared map grid: width");
  t.Add("map", "height", map.height, "cells", "the team's shared map grid: height");
  t.Add("map", "resolution", map.resolution, "metres", "the team's shared map grid: cell size");
  t.Add("map", "origin_x", map.origin.x(), "metres", "the team's shared map grid: origin x");
  t.Add("map", "origin_y", map.origin.y(), "metres", "the team's shared map grid: origin y");
  // The robot's body, loop and method: the same groups and keys as a `dexplore run` config.
  t.AddGroup("agent", agent);
  t.AddGroup("robot", robot);
  t.AddGroup("lidar", robot.lidar);
  method_params.Groups([&t](const char* group, auto& params) { t.AddGroup(group, params); });
  // A `dexplore run --dump-config` file is a robot's config too: its team size
  // is num_robots, and what only the world uses is not the robot's.
  t.AddAlias("robots", "num_robots");
  t.AddAlias("relay_policy", "gossip.relay_policy");
  for (const char* world_side : {"env", "duration_s", "start", "resolution_m", "height_band_m", "world_size_m",
                                 "profile", "episode", "radio", "base", "localization"})
    t.Ignore(world_side);
  return t;
}

void DaemonConfig::Set(const std::string& key, const std::string& value) { Table().SetText(key, value); }

void DaemonConfig::LoadFile(const std::string& path) { Table().LoadFile(path); }

std::string DaemonConfig::Dump() const { return const_cast<DaemonConfig&>(*this).Table().ToText(); }

std::vector<std::string> DaemonConfig::Keys() {
  DaemonConfig scratch;
  const ParamTable table = scratch.Table();
  std::vector<std::string> keys;
  for (const ParamTable::Entry& e : table.entries())
    if (!e.alias) keys.push_back(e.Key());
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
  Require(clock == "wall" || clock == "sim", "clock must be 'wall' (a robot) or 'sim' (a simulator's clock)");
  Require(clock_resync_span_s >= 0.0 && std::isfinite(clock_resync_span_s),
          "clock_resync_span_s must be >= 0 (seconds)");
  Require(!method_params.gossip.authenticate || !method_params.gossip.key_file.empty(),
          "gossip.authenticate needs gossip.key_file: a robot never uses the public simulation key; create a "
          "team key with `dexplore keygen team.key` and pass --set gossip.key_file=team.key");
  Require(!channel_prefix.empty() && channel_prefix.size() <= 16 &&
              channel_prefix.find_first_of("0123456789_.*+?()[]{}|^$\\ ") == std::string::npos,
          "channel_prefix must be 1-16 characters without digits, '_', spaces or regex characters");
  Require(!robot_lcm_url.empty() && Bus(robot_lcm_url) != Bus(lcm_url.empty() ? LcmDefaultUrl() : lcm_url),
          "robot_lcm_url must be set and name another bus (group and port) than lcm_url: the robot's own pose, "
          "scans and goals must not travel on the radio (e.g. robot_lcm_url = " + std::string(kDefaultRobotLcmUrl) + ")");
  Require(radio == "world" || radio == "direct", "radio must be 'world' (radio simulator) or 'direct' (real radios)");
  Require(input == "scan" || input == "map", "input must be 'scan' (pose + scan_t) or 'map' (pose + map_patch_t)");
  method_params.gossip.Validate();
  method_params.marvel.Validate();
  Require(test_throw_at_decision >= 0, "test.throw_at_decision must be >= 0 (0 = off)");
}

}  // namespace dexplore
