#pragma once
/// @file daemon_config.h
/// Configuration of one robot's daemon (dexplored): identity, the shared map
/// frame, the method and its parameters, the exchange periods, and transport.
/// Its keys are one ParamTable (common/param_table.h): the daemon's own, the
/// map grid, and the same groups as a `dexplore run` config. Loaded from a
/// file in the table's text (what `dexplored --print-config`, the swarm
/// launcher and `dexplore run --dump-config` write), then overridden by flags.

#include <cstdint>
#include <string>
#include <vector>

#include "dexplore/agent/robot_agent.h"
#include "dexplore/common/param_table.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner.h"

namespace dexplore {

struct DaemonConfig {
  // -- identity --------------------------------------------------------------
  int robot_id = 0;             ///< this robot's index in the team, [0, num_robots)
  int num_robots = 1;           ///< team size (valid peer ids are [0, num_robots))
  std::string method = "frontier";  ///< exploration method (MethodNames())
  uint64_t seed = 1;            ///< the planner's stream is Rng::Derive(seed, robot_id)

  // -- the shared map frame (every robot of the team uses the same grid) ------
  GridGeometry map;             ///< width/height (cells), resolution (m), origin (m); required

  // -- the robot and its method ----------------------------------------------
  RobotParams robot;
  MethodParams method_params;

  // -- the agent: decision loop and exchange, the same as in `dexplore run` ----
  AgentParams agent;

  // -- daemon --------------------------------------------------------------------
  /// Lockstep with a world process (`dexplore swarm --lockstep`): after every
  /// tick also publish the belief tiles that changed on <prefix><id>_BELIEF,
  /// so the world measures knowledge on the real belief.
  bool lockstep = false;
  double status_period_s = 0.0;     ///< status period, seconds; 0 = after every sensor tick
  double goal_repeat_s = 1.0;       ///< the current goal is republished this often, seconds
  int max_message_bytes = 65000;    ///< larger incoming messages are rejected unread, bytes
  /// The clock the daemon runs on (daemon/sensor_clock.h): "wall" on a robot
  /// (the first own stamp must be within max_clock_jump_s of the system
  /// clock; between ticks, "now" is the last stamp plus the monotonic time
  /// elapsed), "sim" in simulation (any first stamp; now = the last tick).
  std::string clock = "wall";
  /// An own pose/scan stamped more than this after the previous one, or
  /// before it, is rejected (from_future / stale) unless three consecutive
  /// inputs agree on the new time over clock_resync_span_s (a real clock
  /// step, either way): one forged stamp cannot stall the daemon's clock, seconds.
  double max_clock_jump_s = 5.0;
  double clock_resync_span_s = 1.0;  ///< how much time the agreeing stamps must span, seconds
  /// Where the daemon keeps its state across restarts: the boot epoch of
  /// authenticated gossip (boot_epoch.robot<ID>, incremented at every start).
  /// "" = $XDG_STATE_HOME/dexplore, else ~/.local/state/dexplore.
  std::string state_dir;

  // -- transport -----------------------------------------------------------------
  /// The radio's LCM provider URL: peers' plans, map tiles and beacons (TX,
  /// RX). On real robots the team's network, e.g. udpm://239.255.76.67:7667?ttl=1
  /// ("" = LCM's default / $LCM_DEFAULT_URL).
  std::string lcm_url;
  /// The robot's own I/O: pose, scan, local map, goal, goal result, status,
  /// belief. Host-local (ttl=0, its own group, routed via lo): nothing on the
  /// network can feed the daemon sensor data or steer the robot. Must differ
  /// from lcm_url.
  std::string robot_lcm_url = kDefaultRobotLcmUrl;
  static constexpr const char* kDefaultRobotLcmUrl = "udpm://239.255.76.68:7668?ttl=0";
  std::string channel_prefix = "DX";///< channels are <prefix><id>_<NAME>
  /// "world": peers' messages arrive as <prefix><me>_RX<peer>_<KIND> (forwarded
  /// by a radio simulator); "direct": the daemon listens to every peer's
  /// <prefix><peer>_TX_<KIND> (real radios: every robot hears the multicast).
  std::string radio = "world";
  /// "scan": pose_t + scan_t inputs, the daemon maps; "map": pose_t + a
  /// ready-made occupancy map as map_patch_t (e.g. a ROS /map), ticking on poses.
  std::string input = "scan";
  int verbose = 0;                  ///< 0: warnings (rate limited), 1: decisions, 2: every message
  /// Every decision of the planner is appended to this file as it is made
  /// (decisions.csv's format, flushed per line, so a killed daemon's file is
  /// whole up to its last decision); "" = none.
  std::string decisions_csv;

  // -- test hooks ------------------------------------------------------------------
  /// Test only (key test.throw_at_decision): > 0 makes the planner's n-th
  /// Decide() throw, to exercise the daemon's error containment. 0 = off.
  int test_throw_at_decision = 0;

  /// @throws std::invalid_argument naming the first invalid field and the fix.
  void Validate() const;

  /// Every key, over this object (valid while it lives where it is).
  ParamTable Table();

  /// Sets one key from its text value ("map.width", "mcts.gamma", "robot_id",
  /// ...). @throws std::invalid_argument for an unknown key (the message lists
  /// the groups) or an unparsable value.
  void Set(const std::string& key, const std::string& value);

  /// Applies a config file. @throws std::runtime_error if it cannot be read,
  /// std::invalid_argument naming file:line for a bad line or key.
  void LoadFile(const std::string& path);

  /// Every key and its current value, as a loadable file.
  std::string Dump() const;

  /// Every settable key, sorted.
  static std::vector<std::string> Keys();
};

}  // namespace dexplore
