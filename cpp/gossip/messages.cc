#include "dexplore/gossip/messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <dexplore_msgs/goal_result_t.hpp>
#include <dexplore_msgs/map_patch_t.hpp>
#include <dexplore_msgs/pose_t.hpp>
#include <dexplore_msgs/scan_t.hpp>
#include <dexplore_msgs/status_t.hpp>
#include <stdexcept>
#include <string>

#include "big_endian.h"

namespace dexplore {

static_assert(kNumRejects == dexplore_msgs::status_t::REJECT_COUNT, "Reject must mirror status_t REJECT_");
static_assert(static_cast<int>(Reject::kBadGeometry) == dexplore_msgs::status_t::REJECT_BAD_GEOMETRY, "");
static_assert(static_cast<int>(Reject::kStale) == dexplore_msgs::status_t::REJECT_STALE, "");
static_assert(static_cast<int>(Reject::kOversized) == dexplore_msgs::status_t::REJECT_OVERSIZED, "");
static_assert(static_cast<int>(Reject::kReplayed) == dexplore_msgs::status_t::REJECT_REPLAYED, "");
static_assert(static_cast<int>(Reject::kImplausible) == dexplore_msgs::status_t::REJECT_IMPLAUSIBLE, "");
static_assert(static_cast<int>(Reject::kWrongSide) == dexplore_msgs::status_t::REJECT_WRONG_SIDE, "");
static_assert(static_cast<int>(GoalOutcome::kReached) == dexplore_msgs::goal_result_t::OUTCOME_REACHED, "");
static_assert(static_cast<int>(GoalOutcome::kUnreachable) == dexplore_msgs::goal_result_t::OUTCOME_UNREACHABLE, "");
static_assert(static_cast<int>(GoalOutcome::kCanceled) == dexplore_msgs::goal_result_t::OUTCOME_CANCELED, "");

const char* RadioKindName(RadioKind kind) {
  switch (kind) {
    case RadioKind::kPlan: return "PLAN";
    case RadioKind::kMap: return "MAP";
    case RadioKind::kBeacon: return "BEACON";
  }
  return "?";
}

namespace {

constexpr size_t kPoseSize = 8 + 8 + 4 + 3 * 8;
constexpr size_t kScanHeader = 8 + 8 + 4 + 5 * 8 + 2 * 4 + 4;
constexpr size_t kPatchHeader = 8 + 8 + 4 + 8 + 3 * 8 + 6 * 4 + 1 + 4;
// Up to and including the reason's length (strlen + 1); then its bytes and a NUL.
constexpr size_t kGoalResultHeader = 8 + 8 + 4 + 8 + 8 + 1 + 2 * 8 + 4 + 4;  // ... sequence, instance_id, ...

using big_endian::ReadF64, big_endian::ReadI32, big_endian::ReadI64, big_endian::ReadU32;

template <typename Msg>
bool FingerprintMatches(const uint8_t* data, size_t size) {
  return FingerprintIs(data, size, Msg::getHash());
}

template <typename Msg>
bool LcmDecode(const uint8_t* data, size_t size, Msg* msg) {
  try {
    return msg->decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
  } catch (...) {
    return false;
  }
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

bool FingerprintIs(const uint8_t* data, size_t size, int64_t hash) noexcept {
  if (data == nullptr || size < 8) return false;
  const uint64_t h = static_cast<uint64_t>(hash);
  for (int i = 0; i < 8; ++i)
    if (data[i] != static_cast<uint8_t>(h >> (56 - 8 * i))) return false;
  return true;
}

const char* RejectName(Reject reason) {
  switch (reason) {
    case Reject::kNone: return "none";
    case Reject::kMalformed: return "malformed";
    case Reject::kBadCount: return "bad_count";
    case Reject::kNonFinite: return "non_finite";
    case Reject::kOutOfMap: return "out_of_map";
    case Reject::kBadHopCount: return "bad_hop_count";
    case Reject::kBadId: return "bad_id";
    case Reject::kFromFuture: return "from_future";
    case Reject::kStale: return "stale";
    case Reject::kOversized: return "oversized";
    case Reject::kBadGeometry: return "bad_geometry";
    case Reject::kUnauthenticated: return "unauthenticated";
    case Reject::kWrongKey: return "wrong_key";
    case Reject::kReplayed: return "replayed";
    case Reject::kImplausible: return "implausible";
    case Reject::kWrongSide: return "wrong_side";
  }
  return "unknown";
}

Reject FromPlanReject(PlanReject reason) {
  switch (reason) {
    case PlanReject::kNone: return Reject::kNone;
    case PlanReject::kMalformed: return Reject::kMalformed;
    case PlanReject::kBadCount: return Reject::kBadCount;
    case PlanReject::kNonFinite: return Reject::kNonFinite;
    case PlanReject::kOutOfMap: return Reject::kOutOfMap;
    case PlanReject::kBadHopCount: return Reject::kBadHopCount;
    case PlanReject::kBadId: return Reject::kBadId;
    case PlanReject::kFromFuture: return Reject::kFromFuture;
    case PlanReject::kStale: return Reject::kStale;
  }
  return Reject::kMalformed;
}

Reject DecodePose(const uint8_t* data, size_t size, const GridGeometry& map, PoseInput* out) noexcept {
  if (data == nullptr || !FingerprintMatches<dexplore_msgs::pose_t>(data, size) || size != kPoseSize)
    return Reject::kMalformed;
  dexplore_msgs::pose_t msg;
  if (!LcmDecode(data, size, &msg)) return Reject::kMalformed;
  if (!Finite(msg.x) || !Finite(msg.y) || !Finite(msg.yaw)) return Reject::kNonFinite;
  if (!map.Contains({msg.x, msg.y})) return Reject::kOutOfMap;
  out->utime = msg.utime;
  out->robot_id = msg.robot_id;
  out->position = {msg.x, msg.y};
  out->yaw = msg.yaw;
  return Reject::kNone;
}

Reject DecodeGoalResult(const uint8_t* data, size_t size, const GridGeometry& map, GoalResultInput* out) noexcept {
  if (data == nullptr || !FingerprintMatches<dexplore_msgs::goal_result_t>(data, size) || size < kGoalResultHeader)
    return Reject::kMalformed;
  const uint32_t reason_length = ReadU32(data + kGoalResultHeader - 4);
  if (reason_length < 1 || size != kGoalResultHeader + reason_length) return Reject::kMalformed;
  dexplore_msgs::goal_result_t msg;
  if (!LcmDecode(data, size, &msg)) return Reject::kMalformed;
  if (msg.outcome != dexplore_msgs::goal_result_t::OUTCOME_REACHED &&
      msg.outcome != dexplore_msgs::goal_result_t::OUTCOME_UNREACHABLE &&
      msg.outcome != dexplore_msgs::goal_result_t::OUTCOME_CANCELED)
    return Reject::kMalformed;
  if (!Finite(msg.x) || !Finite(msg.y)) return Reject::kNonFinite;
  if (!map.Contains({msg.x, msg.y})) return Reject::kOutOfMap;
  std::string& reason = msg.reason;
  if (reason.size() > kMaxGoalResultReason) {
    // Cut at a character boundary: back over UTF-8 continuation bytes (10xxxxxx).
    size_t cut = kMaxGoalResultReason;
    while (cut > 0 && (static_cast<uint8_t>(reason[cut]) & 0xC0u) == 0x80u) --cut;
    reason.resize(cut);
  }
  for (char& c : reason)
    if (static_cast<uint8_t>(c) < 0x20u || c == 0x7f) c = '?';
  out->reason = std::move(reason);
  out->utime = msg.utime;
  out->robot_id = msg.robot_id;
  out->sequence = msg.sequence;
  out->instance_id = msg.instance_id;
  out->outcome = static_cast<GoalOutcome>(msg.outcome);
  out->goal = {msg.x, msg.y};
  out->error_code = msg.error_code;
  return Reject::kNone;
}

std::vector<uint8_t> EncodePose(int64_t utime, int robot_id, const Eigen::Vector2d& position, double yaw) {
  dexplore_msgs::pose_t msg;
  msg.utime = utime;
  msg.robot_id = robot_id;
  msg.x = position.x();
  msg.y = position.y();
  msg.yaw = yaw;
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

double MaxScanRangeM(const GridGeometry& map) noexcept {
  return std::hypot(static_cast<double>(map.width), static_cast<double>(map.height)) * map.resolution +
         2.0 * map.resolution;
}

Reject DecodeScan(const uint8_t* data, size_t size, const GridGeometry& map, int max_beams, ScanInput* out) noexcept {
  if (data == nullptr || !FingerprintMatches<dexplore_msgs::scan_t>(data, size) || size < kScanHeader)
    return Reject::kMalformed;
  const int32_t n = static_cast<int32_t>(ReadU32(data + kScanHeader - 4));
  if (n < 1 || n > max_beams) return Reject::kBadCount;
  if (size != kScanHeader + 4 * static_cast<size_t>(n)) return Reject::kMalformed;
  dexplore_msgs::scan_t msg;
  if (!LcmDecode(data, size, &msg)) return Reject::kMalformed;
  if (!Finite(msg.x) || !Finite(msg.y) || !Finite(msg.yaw) || !Finite(msg.angle_min) ||
      !Finite(msg.angle_increment) || !Finite(msg.range_min) || !Finite(msg.range_max))
    return Reject::kNonFinite;
  if (!(msg.range_max > 0.0f) || msg.range_min < 0.0f || (n > 1 && msg.angle_increment == 0.0))
    return Reject::kBadCount;
  if (!map.Contains({msg.x, msg.y})) return Reject::kOutOfMap;
  try {
    out->ranges = std::move(msg.ranges);
  } catch (...) {
    return Reject::kMalformed;
  }
  out->utime = msg.utime;
  out->robot_id = msg.robot_id;
  out->scan.origin = {msg.x, msg.y};
  out->scan.yaw = msg.yaw;
  out->scan.angle_min = msg.angle_min;
  out->scan.angle_increment = msg.angle_increment;
  out->scan.range_min = msg.range_min;
  // No beam from inside the map travels farther than its diagonal within it, so
  // a longer range_max (up to FLT_MAX on the wire) says nothing more: clamped
  // to it, insertion marks the same cells and its cell arithmetic stays bounded.
  out->scan.range_max = std::min(static_cast<double>(msg.range_max), MaxScanRangeM(map));
  out->scan.ranges = out->ranges.data();
  out->scan.num_ranges = out->ranges.size();
  return Reject::kNone;
}

namespace {
// The four 2-bit cells of a packed byte, lowest bits first, as four bytes.
struct Unpacked4Table {
  uint8_t cells[256][4];
  constexpr Unpacked4Table() : cells() {
    for (int v = 0; v < 256; ++v)
      for (int k = 0; k < 4; ++k) cells[v][k] = static_cast<uint8_t>((v >> (2 * k)) & 3);
  }
};
constexpr Unpacked4Table kUnpacked4;
}  // namespace

Reject DecodePatchHeader(const uint8_t* data, size_t size, const GridGeometry& map, int max_cells, PatchInput* out,
                         const uint8_t** packed, size_t* packed_size) noexcept {
  if (data == nullptr || !FingerprintMatches<dexplore_msgs::map_patch_t>(data, size) || size < kPatchHeader)
    return Reject::kMalformed;
  const int32_t num_bytes = static_cast<int32_t>(ReadU32(data + kPatchHeader - 4));
  if (num_bytes < 1 || num_bytes > (max_cells + 3) / 4) return Reject::kBadCount;
  if (size != kPatchHeader + static_cast<size_t>(num_bytes)) return Reject::kMalformed;
  // Every field before data has a fixed size and the total size is checked, so
  // the fields are read in place (what the LCM decoder would read), and the
  // cells unpacked straight from the message: a robot decodes every peer's
  // tiles, and the decoder's copy of the data was a tenth of an episode.
  struct {
    int64_t utime, sequence;
    int32_t robot_id, map_width, map_height, ix0, iy0, width, height;
    double resolution, map_origin_x, map_origin_y;
    int8_t encoding;
  } msg;
  msg.utime = ReadI64(data + 8);
  msg.robot_id = ReadI32(data + 16);
  msg.sequence = ReadI64(data + 20);
  msg.resolution = ReadF64(data + 28);
  msg.map_origin_x = ReadF64(data + 36);
  msg.map_origin_y = ReadF64(data + 44);
  msg.map_width = ReadI32(data + 52);
  msg.map_height = ReadI32(data + 56);
  msg.ix0 = ReadI32(data + 60);
  msg.iy0 = ReadI32(data + 64);
  msg.width = ReadI32(data + 68);
  msg.height = ReadI32(data + 72);
  msg.encoding = static_cast<int8_t>(data[76]);
  static_assert(kPatchHeader == 81, "map_patch_t's fixed fields end at byte 81");
  if (!Finite(msg.resolution) || !Finite(msg.map_origin_x) || !Finite(msg.map_origin_y)) return Reject::kNonFinite;
  if (msg.map_width != map.width || msg.map_height != map.height || std::abs(msg.resolution - map.resolution) > 1e-9 ||
      std::abs(msg.map_origin_x - map.origin.x()) > 1e-6 || std::abs(msg.map_origin_y - map.origin.y()) > 1e-6)
    return Reject::kBadGeometry;
  if (msg.encoding != dexplore_msgs::map_patch_t::ENCODING_PACKED2) return Reject::kMalformed;
  if (msg.width < 1 || msg.height < 1 || int64_t{msg.width} * msg.height > max_cells) return Reject::kBadCount;
  if (msg.ix0 < 0 || msg.iy0 < 0 || int64_t{msg.ix0} + msg.width > map.width ||
      int64_t{msg.iy0} + msg.height > map.height)
    return Reject::kOutOfMap;
  if (num_bytes != (msg.width * msg.height + 3) / 4) return Reject::kBadCount;
  out->utime = msg.utime;
  out->robot_id = msg.robot_id;
  out->sequence = msg.sequence;
  out->ix0 = msg.ix0;
  out->iy0 = msg.iy0;
  out->width = msg.width;
  out->height = msg.height;
  *packed = data + kPatchHeader;
  *packed_size = static_cast<size_t>(num_bytes);
  return Reject::kNone;
}

Reject UnpackPatchCells(const uint8_t* packed, PatchInput* out) noexcept {
  const int cells = out->width * out->height;
  try {
    out->cells.resize(static_cast<size_t>(cells));
  } catch (...) {
    return Reject::kMalformed;
  }
  uint8_t* unpacked = out->cells.data();
  const int whole = cells / 4;  // bytes of four cells; the last may hold fewer
  // A cell of value 3 has both bits set: eight bytes (32 cells) tested at once.
  int b = 0;
  for (; b + 8 <= whole; b += 8) {
    uint64_t v;
    std::memcpy(&v, packed + b, sizeof v);
    if (v & (v >> 1) & 0x5555555555555555ull) return Reject::kMalformed;
  }
  for (; b < whole; ++b)
    if (packed[b] & (packed[b] >> 1) & 0x55u) return Reject::kMalformed;
  for (b = 0; b < whole; ++b) std::memcpy(unpacked + 4 * b, kUnpacked4.cells[packed[b]], 4);
  for (int i = 4 * whole; i < cells; ++i) {
    const uint8_t v = static_cast<uint8_t>((packed[i / 4] >> (2 * (i % 4))) & 3u);
    if (v == 3) return Reject::kMalformed;
    unpacked[i] = v;
  }
  return Reject::kNone;
}

Reject DecodePatch(const uint8_t* data, size_t size, const GridGeometry& map, int max_cells, PatchInput* out) noexcept {
  const uint8_t* packed = nullptr;
  size_t packed_size = 0;
  const Reject r = DecodePatchHeader(data, size, map, max_cells, out, &packed, &packed_size);
  return r != Reject::kNone ? r : UnpackPatchCells(packed, out);
}

void EncodePatch(const OccupancyGrid& grid, int ix0, int iy0, int width, int height, int robot_id, int64_t sequence,
                 int64_t utime, std::vector<uint8_t>* out) {
  const GridGeometry& g = grid.geometry();
  if (width < 1 || height < 1 || ix0 < 0 || iy0 < 0 || ix0 + width > g.width || iy0 + height > g.height)
    throw std::invalid_argument("EncodePatch: the rectangle must lie inside the grid");
  dexplore_msgs::map_patch_t msg;
  msg.utime = utime;
  msg.robot_id = robot_id;
  msg.sequence = sequence;
  msg.resolution = g.resolution;
  msg.map_origin_x = g.origin.x();
  msg.map_origin_y = g.origin.y();
  msg.map_width = g.width;
  msg.map_height = g.height;
  msg.ix0 = ix0;
  msg.iy0 = iy0;
  msg.width = width;
  msg.height = height;
  msg.encoding = dexplore_msgs::map_patch_t::ENCODING_PACKED2;
  const int cells = width * height;
  msg.num_bytes = (cells + 3) / 4;
  // The rectangle's cells in a row (zero-padded to whole bytes), then four cells a byte, the
  // first in the low bits: a copy per row and a loop without shifts by position.
  std::vector<uint8_t> flat(static_cast<size_t>(msg.num_bytes) * 4, 0);
  const uint8_t* state = grid.cells().data();
  for (int y = 0; y < height; ++y)
    std::memcpy(flat.data() + static_cast<size_t>(y) * width, state + g.Index(ix0, iy0 + y), static_cast<size_t>(width));
  msg.data.resize(static_cast<size_t>(msg.num_bytes));
  for (size_t b = 0; b < msg.data.size(); ++b) {
    const uint8_t* c = flat.data() + 4 * b;
    msg.data[b] = static_cast<uint8_t>(c[0] | (c[1] << 2) | (c[2] << 4) | (c[3] << 6));
  }
  out->resize(static_cast<size_t>(msg.getEncodedSize()));
  if (msg.encode(out->data(), 0, static_cast<int>(out->size())) != static_cast<int>(out->size()))
    throw std::runtime_error("EncodePatch: lcm encode failed");
}

int64_t MergePatch(const PatchInput& patch, OccupancyGrid* grid, std::vector<int32_t>* changed) {
  const GridGeometry& g = grid->geometry();
  int64_t newly = 0;
  size_t i = 0;
  const uint8_t* now = grid->cells().data();
  const uint8_t* in = patch.cells.data();
  const auto merge = [&](int index, uint8_t v) {
    if (v <= now[index]) return;  // nothing new: Observe keeps the larger state
    if (grid->Observe(index, static_cast<Cell>(v))) ++newly;
    if (changed != nullptr) changed->push_back(index);
  };
  // Peers' tiles mostly repeat what a robot knows: eight cells at a time, find
  // whether any of them raises its cell. Cell states are 0..2, so in each byte
  // of (patch | 0x80) - grid - 1 the high bit is set iff the patch's cell is
  // larger, and no byte borrows from the next.
  constexpr uint64_t kHigh = 0x8080808080808080ull, kOnes = 0x0101010101010101ull;
  for (int y = patch.iy0; y < patch.iy0 + patch.height; ++y) {
    const int row = g.Index(patch.ix0, y);
    int k = 0;
    for (; k + 8 <= patch.width; k += 8, i += 8) {
      uint64_t p, q;
      std::memcpy(&p, in + i, sizeof p);
      std::memcpy(&q, now + row + k, sizeof q);
      if ((((p | kHigh) - q - kOnes) & kHigh) == 0) continue;
      for (int e = 0; e < 8; ++e) merge(row + k + e, in[i + static_cast<size_t>(e)]);
    }
    for (; k < patch.width; ++k, ++i) merge(row + k, in[i]);
  }
  return newly;
}

}  // namespace dexplore
