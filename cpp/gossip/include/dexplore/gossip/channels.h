#pragma once
/// @file channels.h
/// LCM channel names of a team. With prefix "DX" and robot i:
///
///   DX<i>_POSE        pose_t       robot -> daemon   (odometry / localisation)
///   DX<i>_SCAN        scan_t       robot -> daemon   (lidar)
///   DX<i>_LOCAL_MAP   map_patch_t  robot -> daemon   (ready-made map, input = "map")
///   DX<i>_GOAL        goal_t       daemon -> robot   (navigation goal)
///   DX<i>_GOAL_RESULT goal_result_t robot -> daemon  (what the navigation stack made of a goal)
///   DX<i>_STATUS      status_t     daemon -> anyone  (heartbeat, counters)
///   DX<i>_BELIEF      map_patch_t  daemon -> world   (lockstep only: changed belief tiles)
///   DX<i>_TX_PLAN     plan_t       daemon -> radio   (own and relayed plans; plan_intent_t
///                                                    for the goal-intent methods)
///   DX<i>_TX_MAP      map_patch_t  daemon -> radio   (belief tiles)
///   DX<i>_TX_BEACON   pose_t       daemon -> radio   (who is in range)
///   DX<j>_RX<i>_PLAN / _MAP / _BEACON   radio -> daemon j: robot i's
///                     transmission as robot j received it (radio simulator)
///   DX<j>_RADIO_TICK  pose_t       radio -> daemon j  (lockstep only: the radio simulator has
///                     delivered everything for robot j's tick at utime)
///
/// Two sides: the robot's own I/O (POSE, SCAN, LOCAL_MAP, GOAL, GOAL_RESULT,
/// STATUS, BELIEF) travels on a host-local LCM; the radio (TX, RX,
/// RADIO_TICK) on the team's network. RobotNode rejects a robot channel that
/// arrives through the radio.
///
/// All names are well under LCM's 63-character limit. This is the one place
/// they are built: the daemon, the world's radio and (bound) every Python
/// harness use it.

#include <optional>
#include <string>

#include "dexplore/gossip/messages.h"

namespace dexplore {

/// A channel name read back: <prefix><robot>_<name>, name one of POSE, SCAN,
/// LOCAL_MAP, GOAL, GOAL_RESULT, STATUS, BELIEF, TX_PLAN|MAP|BEACON, or
/// RX<transmitter>_PLAN|MAP|BEACON (name "RX_<KIND>").
struct ParsedChannel {
  std::string prefix;
  int robot = -1;
  std::string name;
  int transmitter = -1;  ///< the sender of an RX channel (-1 otherwise)
};

struct ChannelNames {
  static constexpr const char* kDefaultPrefix = "DX";
  /// A prefix that matches any team's in the patterns below (prefixes are letters).
  static constexpr const char* kAnyPrefix = "[A-Za-z]+";

  std::string prefix = kDefaultPrefix;

  std::string Pose(int robot) const { return Robot(robot) + "_POSE"; }
  std::string Scan(int robot) const { return Robot(robot) + "_SCAN"; }
  std::string LocalMap(int robot) const { return Robot(robot) + "_LOCAL_MAP"; }
  std::string Goal(int robot) const { return Robot(robot) + "_GOAL"; }
  std::string GoalResult(int robot) const { return Robot(robot) + "_GOAL_RESULT"; }
  std::string Status(int robot) const { return Robot(robot) + "_STATUS"; }
  std::string Belief(int robot) const { return Robot(robot) + "_BELIEF"; }
  std::string Tx(int robot, RadioKind kind) const { return Robot(robot) + "_TX_" + RadioKindName(kind); }
  std::string Rx(int receiver, int transmitter, RadioKind kind) const {
    return Robot(receiver) + "_RX" + std::to_string(transmitter) + "_" + RadioKindName(kind);
  }
  std::string RadioTick(int receiver) const { return Robot(receiver) + "_RADIO_TICK"; }

  /// LCM subscription patterns (regular expressions) over every robot of the team.
  std::string TxPattern() const { return prefix + "[0-9]+_TX_(PLAN|MAP|BEACON)"; }
  std::string RxPattern() const { return prefix + "[0-9]+_RX[0-9]+_(PLAN|MAP|BEACON)"; }
  std::string GoalPattern() const { return prefix + "[0-9]+_GOAL"; }
  std::string StatusPattern() const { return prefix + "[0-9]+_STATUS"; }
  std::string BeliefPattern() const { return prefix + "[0-9]+_BELIEF"; }
  /// Every robot's own channels (POSE, SCAN, LOCAL_MAP, GOAL, GOAL_RESULT): a rogue's forgeries on the radio.
  std::string RobotIoPattern() const { return prefix + "[0-9]+_(POSE|SCAN|LOCAL_MAP|GOAL|GOAL_RESULT)"; }

  /// Any team's channel (the prefix is read, letters only), or nothing for another name.
  static std::optional<ParsedChannel> Parse(const std::string& channel);

  /// <prefix><i>_TX_<KIND>: true, with the transmitter and kind.
  bool ParseTx(const std::string& channel, int* transmitter, RadioKind* kind) const;
  /// <prefix><j>_RX<i>_<KIND>: true, with receiver j, transmitter i and kind.
  bool ParseRx(const std::string& channel, int* receiver, int* transmitter, RadioKind* kind) const;

 private:
  std::string Robot(int robot) const { return prefix + std::to_string(robot); }
};

}  // namespace dexplore
