#pragma once
/// @file messages.h
/// Validating decoders of the daemon's inputs (pose_t, scan_t, map_patch_t, goal_result_t),
/// the map-patch encoder, and the reject reasons counted in status_t. The
/// decoders read array counts before lcm-gen code allocates, and never throw.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dexplore/gossip/plan_codec.h"
#include "dexplore/map/occupancy_grid.h"
#include "dexplore/sensing/scan_insertion.h"

namespace dexplore {

/// What travels over the robots' radio.
enum class RadioKind { kPlan = 0, kMap = 1, kBeacon = 2 };
constexpr int kNumRadioKinds = 3;

/// "PLAN", "MAP", "BEACON".
const char* RadioKindName(RadioKind kind);

/// Why an input message was dropped; the values are status_t's REJECT_ indices.
enum class Reject : int8_t {
  kNone = -1,
  kMalformed = 0,  ///< truncated, trailing bytes, wrong fingerprint; a goal result for an idle goal or another point
  kBadCount,       ///< an array count out of its limits
  kNonFinite,      ///< NaN / infinite value
  kOutOfMap,       ///< position or cell outside the map
  kBadHopCount,
  kBadId,          ///< robot id outside the team / not the transmitter / not this robot
  kFromFuture,     ///< a plan's negative age; an own sensor stamp jumping ahead, not yet confirmed
  kStale,          ///< too old (plans, goal results for goals no longer remembered), or own sensor time going back
  kOversized,      ///< above the daemon's message size limit
  kBadGeometry,    ///< map patch of another grid
  kUnauthenticated,  ///< authentication on, and the message is not sealed (auth.h)
  kWrongKey,         ///< sealed with an unknown key, or a tag that does not match
  kReplayed,         ///< authentic, but from an earlier boot epoch or a sequence seen before
  kImplausible,      ///< authentic, but its sequence or epoch ran ahead faster than a robot sends
  kWrongSide,        ///< a robot channel (pose, scan, local map, goal, goal result) that came through the radio
};
constexpr int kNumRejects = 15;

/// Short name, e.g. "malformed", "bad_geometry".
const char* RejectName(Reject reason);
/// The daemon reason of a plan decoder verdict.
Reject FromPlanReject(PlanReject reason);

/// True iff `data` starts with the 8-byte LCM fingerprint `hash` (Msg::getHash()).
bool FingerprintIs(const uint8_t* data, size_t size, int64_t hash) noexcept;

/// A decoded pose_t.
struct PoseInput {
  int64_t utime = 0;
  int robot_id = -1;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< metres, map frame
  double yaw = 0.0;                                    ///< radians
};
/// Exact size and fingerprint, finite values, position inside `map`.
Reject DecodePose(const uint8_t* data, size_t size, const GridGeometry& map, PoseInput* out) noexcept;
/// Encodes a pose_t.
std::vector<uint8_t> EncodePose(int64_t utime, int robot_id, const Eigen::Vector2d& position, double yaw);

/// What the navigation stack made of a goal: goal_result_t's OUTCOME_ values.
enum class GoalOutcome : int8_t { kReached = 0, kUnreachable = 1, kCanceled = 2 };

/// Longest goal_result_t.reason kept, bytes.
constexpr size_t kMaxGoalResultReason = 256;

/// A decoded goal_result_t.
struct GoalResultInput {
  int64_t utime = 0;
  int robot_id = -1;
  int64_t sequence = 0;  ///< the goal_t sequence it answers
  int64_t instance_id = 0;  ///< the goal_t instance_id of that goal (the daemon instance that sent it)
  GoalOutcome outcome = GoalOutcome::kReached;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  ///< metres, map frame, as the daemon sent it
  int32_t error_code = 0;                          ///< the navigation stack's own code, 0 if none
  std::string reason;  ///< at most kMaxGoalResultReason bytes, control characters replaced by '?'
};
/// Exact size and fingerprint, outcome one of the OUTCOME_ values (else
/// kMalformed), finite goal inside `map`. The reason is only ever logged, so
/// a longer one is truncated rather than costing the result, and control
/// characters (newlines, escapes) cannot forge log lines.
Reject DecodeGoalResult(const uint8_t* data, size_t size, const GridGeometry& map, GoalResultInput* out) noexcept;

/// A decoded scan_t; `scan.ranges` points into `ranges`.
struct ScanInput {
  int64_t utime = 0;
  int robot_id = -1;
  RangeScan scan;
  std::vector<float> ranges;
};
/// The longest range_max a decoded scan keeps: the map's diagonal plus two
/// cells, metres (no beam from inside the map travels farther within it).
double MaxScanRangeM(const GridGeometry& map) noexcept;
/// Size consistent with num_ranges in [1, max_beams], finite pose and
/// angles, angle_increment != 0 unless one beam, range_max > 0, origin inside `map`.
/// range_max is clamped to MaxScanRangeM(map) (readings at or above it: no return).
Reject DecodeScan(const uint8_t* data, size_t size, const GridGeometry& map, int max_beams, ScanInput* out) noexcept;

/// A decoded map_patch_t: cells row by row, values 0/1/2.
struct PatchInput {
  int64_t utime = 0;
  int robot_id = -1;
  int64_t sequence = 0;
  int ix0 = 0, iy0 = 0, width = 0, height = 0;
  std::vector<uint8_t> cells;
};
/// Size consistent with num_bytes, the grid equal to `map` (resolution and
/// origin within 1e-6 m), the rectangle inside it with at most max_cells
/// cells, num_bytes = ceil(w h / 4), no cell value 3, known encoding.
Reject DecodePatch(const uint8_t* data, size_t size, const GridGeometry& map, int max_cells, PatchInput* out) noexcept;
/// DecodePatch in two steps. First every check but the cells': on success the
/// header fields are in `out` (its cells untouched) and `*packed` points at the
/// message's `*packed_size` bytes of packed cells. Then UnpackPatchCells checks
/// those bytes (no cell value 3) and unpacks them into out->cells, for out's
/// rectangle. A robot that merged the very same bytes for the same rectangle
/// before need not unpack them again: its belief only grows, so they hold nothing
/// new.
Reject DecodePatchHeader(const uint8_t* data, size_t size, const GridGeometry& map, int max_cells, PatchInput* out,
                         const uint8_t** packed, size_t* packed_size) noexcept;
Reject UnpackPatchCells(const uint8_t* packed, PatchInput* out) noexcept;

/// Encodes the rectangle [ix0, ix0 + width) x [iy0, iy0 + height) of `grid`
/// (2 bits per cell). @throws std::invalid_argument if it leaves the grid.
void EncodePatch(const OccupancyGrid& grid, int ix0, int iy0, int width, int height, int robot_id, int64_t sequence,
                 int64_t utime, std::vector<uint8_t>* out);

/// Merges a decoded patch into `grid` (Observe(): unknown takes the patch's
/// value, occupied overrides free). Appends changed cells to `changed` (in
/// index order) if given; returns the number of cells newly known. The
/// patch's cells must be Cell values (0..2), as DecodePatch gives them.
int64_t MergePatch(const PatchInput& patch, OccupancyGrid* grid, std::vector<int32_t>* changed = nullptr);

}  // namespace dexplore
