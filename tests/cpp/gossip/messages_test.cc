#include "dexplore/gossip/messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <dexplore_msgs/goal_result_t.hpp>
#include <dexplore_msgs/map_patch_t.hpp>
#include <dexplore_msgs/scan_t.hpp>
#include <limits>

#include "dexplore/common/rng.h"

namespace dexplore {
namespace {

GridGeometry Map() {
  GridGeometry g;
  g.width = 50;
  g.height = 40;
  g.resolution = 0.5;
  g.origin = Eigen::Vector2d(-5.0, 1.0);
  return g;
}

template <typename Msg>
std::vector<uint8_t> Bytes(const Msg& msg) {
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

dexplore_msgs::scan_t Scan(int n) {
  dexplore_msgs::scan_t s;
  s.utime = 5;
  s.robot_id = 1;
  s.x = 0.0;
  s.y = 5.0;
  s.yaw = 0.1;
  s.angle_min = 0.0;
  s.angle_increment = 0.1;
  s.range_min = 0.0f;
  s.range_max = 8.0f;
  s.num_ranges = n;
  s.ranges.assign(static_cast<size_t>(n), 2.0f);
  return s;
}

dexplore_msgs::goal_result_t GoalResult() {
  dexplore_msgs::goal_result_t r;
  r.utime = 7;
  r.robot_id = 1;
  r.sequence = 12;
  r.outcome = dexplore_msgs::goal_result_t::OUTCOME_UNREACHABLE;
  r.x = 3.1;
  r.y = 4.0;
  r.error_code = 9000;
  r.reason = "no valid path";
  return r;
}

TEST(Messages, PatchRoundTripKeepsEveryCell) {
  Rng rng(7);
  OccupancyGrid grid(Map());
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, static_cast<Cell>(rng.UniformInt(3)));
  std::vector<uint8_t> bytes;
  EncodePatch(grid, 3, 5, 17, 9, 2, 11, 1234, &bytes);
  EXPECT_LT(bytes.size(), 200u);
  PatchInput patch;
  ASSERT_EQ(DecodePatch(bytes.data(), bytes.size(), Map(), 1024, &patch), Reject::kNone);
  EXPECT_EQ(patch.robot_id, 2);
  EXPECT_EQ(patch.sequence, 11);
  EXPECT_EQ(patch.utime, 1234);
  OccupancyGrid copy(Map());
  const int64_t newly = MergePatch(patch, &copy);
  int64_t known = 0;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      const bool inside = x >= 3 && x < 20 && y >= 5 && y < 14;
      EXPECT_EQ(copy.at(x, y), inside ? grid.at(x, y) : Cell::kUnknown);
      known += inside && grid.at(x, y) != Cell::kUnknown;
    }
  EXPECT_EQ(newly, known);
  EXPECT_THROW(EncodePatch(grid, 40, 0, 20, 2, 0, 0, 0, &bytes), std::invalid_argument);
}

// EncodePatch's bytes are the LCM encoding of the message packed by hand: cell i of the
// rectangle (row by row) in bits 2 (i % 4) of byte i / 4, the unused bits of the last byte zero.
TEST(Messages, EncodedPatchIsTheMessagePackedByHand) {
  Rng rng(31);
  OccupancyGrid grid(Map());
  for (int i = 0; i < grid.size(); ++i) grid.Set(i, static_cast<Cell>(rng.UniformInt(3)));
  for (int trial = 0; trial < 300; ++trial) {
    const int width = 1 + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(Map().width)));
    const int height = 1 + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(Map().height)));
    const int ix0 = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(Map().width - width + 1)));
    const int iy0 = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(Map().height - height + 1)));
    dexplore_msgs::map_patch_t m;
    m.utime = 77 + trial;
    m.robot_id = trial % 9;
    m.sequence = 1000 + trial;
    m.resolution = Map().resolution;
    m.map_origin_x = Map().origin.x();
    m.map_origin_y = Map().origin.y();
    m.map_width = Map().width;
    m.map_height = Map().height;
    m.ix0 = ix0;
    m.iy0 = iy0;
    m.width = width;
    m.height = height;
    m.encoding = dexplore_msgs::map_patch_t::ENCODING_PACKED2;
    m.num_bytes = (width * height + 3) / 4;
    m.data.assign(static_cast<size_t>(m.num_bytes), 0);
    int i = 0;
    for (int y = iy0; y < iy0 + height; ++y)
      for (int x = ix0; x < ix0 + width; ++x, ++i)
        m.data[static_cast<size_t>(i / 4)] |= static_cast<uint8_t>(static_cast<uint8_t>(grid.at(x, y)) << (2 * (i % 4)));
    std::vector<uint8_t> bytes;
    EncodePatch(grid, ix0, iy0, width, height, m.robot_id, m.sequence, m.utime, &bytes);
    ASSERT_EQ(bytes, Bytes(m)) << "trial " << trial << ": " << width << " x " << height << " at (" << ix0 << ", "
                               << iy0 << ")";
  }
}

// MergePatch tests eight cells at a time: the same grid, changes and count as
// Observe() cell by cell, for rectangles of every width (the row ends included)
// and grids that know little or most of what the patch holds.
TEST(Messages, PatchMergeEqualsObservingEachCell) {
  Rng rng(23);
  for (int trial = 0; trial < 200; ++trial) {
    OccupancyGrid mine(Map()), theirs(Map());
    const double mine_known = rng.Uniform();
    for (int i = 0; i < mine.size(); ++i) {
      theirs.Set(i, static_cast<Cell>(rng.UniformInt(3)));
      if (rng.Uniform() < mine_known) mine.Set(i, static_cast<Cell>(rng.UniformInt(3)));
    }
    const int w = 1 + static_cast<int>(rng.UniformInt(20)), h = 1 + static_cast<int>(rng.UniformInt(10));
    const int ix0 = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(mine.width() - w + 1)));
    const int iy0 = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(mine.height() - h + 1)));
    std::vector<uint8_t> bytes;
    EncodePatch(theirs, ix0, iy0, w, h, 1, trial, 0, &bytes);
    PatchInput patch;
    ASSERT_EQ(DecodePatch(bytes.data(), bytes.size(), Map(), 1024, &patch), Reject::kNone);
    OccupancyGrid expected = mine;
    std::vector<int32_t> expected_changed;
    int64_t expected_newly = 0;
    for (int y = iy0; y < iy0 + h; ++y)
      for (int x = ix0; x < ix0 + w; ++x) {
        const int i = mine.geometry().Index(x, y);
        const Cell before = expected.at(i);
        expected_newly += expected.Observe(i, theirs.at(i));
        if (expected.at(i) != before) expected_changed.push_back(i);
      }
    std::vector<int32_t> changed;
    EXPECT_EQ(MergePatch(patch, &mine, &changed), expected_newly);
    EXPECT_EQ(changed, expected_changed);
    EXPECT_EQ(mine.cells(), expected.cells());
  }
}

TEST(Messages, PatchMergeIsConservative) {
  OccupancyGrid mine(Map()), theirs(Map());
  mine.Set(0, Cell::kOccupied);
  mine.Set(1, Cell::kFree);
  theirs.Set(0, Cell::kFree);
  theirs.Set(1, Cell::kOccupied);
  theirs.Set(2, Cell::kFree);
  std::vector<uint8_t> bytes;
  EncodePatch(theirs, 0, 0, 4, 1, 1, 1, 0, &bytes);
  PatchInput patch;
  ASSERT_EQ(DecodePatch(bytes.data(), bytes.size(), Map(), 1024, &patch), Reject::kNone);
  std::vector<int32_t> changed;
  EXPECT_EQ(MergePatch(patch, &mine, &changed), 1);
  EXPECT_EQ(mine.at(0), Cell::kOccupied);  // never cleared
  EXPECT_EQ(mine.at(1), Cell::kOccupied);  // occupied overrides free
  EXPECT_EQ(mine.at(2), Cell::kFree);
  EXPECT_EQ(changed, (std::vector<int32_t>{1, 2}));
}

// DecodePatch reads the fixed fields in place: what LCM's decoder reads, for
// every field, with high bits set too (negative times, large counters), and
// every cell of odd-sized patches (a partly filled last byte).
TEST(Messages, PatchFieldsAreWhatLcmDecodes) {
  Rng rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    dexplore_msgs::map_patch_t m;
    m.utime = static_cast<int64_t>(rng.UniformInt(1u << 30)) * (trial % 2 ? -977 : 1000003);
    m.robot_id = static_cast<int32_t>(rng.UniformInt(128));
    m.sequence = (int64_t{1} << 40) + static_cast<int64_t>(rng.UniformInt(1u << 30));
    m.resolution = Map().resolution;
    m.map_origin_x = Map().origin.x();
    m.map_origin_y = Map().origin.y();
    m.map_width = Map().width;
    m.map_height = Map().height;
    m.width = 1 + static_cast<int32_t>(rng.UniformInt(13));
    m.height = 1 + static_cast<int32_t>(rng.UniformInt(11));
    m.ix0 = static_cast<int32_t>(rng.UniformInt(static_cast<uint64_t>(Map().width - m.width + 1)));
    m.iy0 = static_cast<int32_t>(rng.UniformInt(static_cast<uint64_t>(Map().height - m.height + 1)));
    m.encoding = dexplore_msgs::map_patch_t::ENCODING_PACKED2;
    const int cells = m.width * m.height;
    m.num_bytes = (cells + 3) / 4;
    m.data.assign(static_cast<size_t>(m.num_bytes), 0);
    std::vector<uint8_t> want(static_cast<size_t>(cells));
    for (int i = 0; i < cells; ++i) {
      want[static_cast<size_t>(i)] = static_cast<uint8_t>(rng.UniformInt(3));
      m.data[static_cast<size_t>(i / 4)] |= static_cast<uint8_t>(want[static_cast<size_t>(i)] << (2 * (i % 4)));
    }
    const std::vector<uint8_t> bytes = Bytes(m);
    PatchInput patch;
    ASSERT_EQ(DecodePatch(bytes.data(), bytes.size(), Map(), 1024, &patch), Reject::kNone) << trial;
    EXPECT_EQ(patch.utime, m.utime);
    EXPECT_EQ(patch.robot_id, m.robot_id);
    EXPECT_EQ(patch.sequence, m.sequence);
    EXPECT_EQ(patch.ix0, m.ix0);
    EXPECT_EQ(patch.iy0, m.iy0);
    EXPECT_EQ(patch.width, m.width);
    EXPECT_EQ(patch.height, m.height);
    EXPECT_EQ(patch.cells, want) << trial;
    if (cells % 4 != 0) {  // a value 3 in the last byte's unused bits is padding, not a cell
      std::vector<uint8_t> padded = bytes;
      padded.back() |= 0xC0;
      EXPECT_EQ(DecodePatch(padded.data(), padded.size(), Map(), 1024, &patch), Reject::kNone);
    }
    std::vector<uint8_t> bad = bytes;  // a value 3 in any cell is refused
    const int at = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(cells)));
    bad[bad.size() - static_cast<size_t>(m.num_bytes) + static_cast<size_t>(at / 4)] |= static_cast<uint8_t>(3u << (2 * (at % 4)));
    EXPECT_EQ(DecodePatch(bad.data(), bad.size(), Map(), 1024, &patch), Reject::kMalformed) << trial;
    // In two steps: the header passes, the cells' check is the second step's.
    PatchInput header;
    const uint8_t* packed = nullptr;
    size_t packed_size = 0;
    ASSERT_EQ(DecodePatchHeader(bad.data(), bad.size(), Map(), 1024, &header, &packed, &packed_size), Reject::kNone);
    EXPECT_EQ(packed, bad.data() + bad.size() - static_cast<size_t>(m.num_bytes));
    EXPECT_EQ(packed_size, static_cast<size_t>(m.num_bytes));
    EXPECT_EQ(header.ix0, m.ix0);
    EXPECT_EQ(header.height, m.height);
    EXPECT_TRUE(header.cells.empty());
    EXPECT_EQ(UnpackPatchCells(packed, &header), Reject::kMalformed) << trial;
    ASSERT_EQ(DecodePatchHeader(bytes.data(), bytes.size(), Map(), 1024, &header, &packed, &packed_size), Reject::kNone);
    ASSERT_EQ(UnpackPatchCells(packed, &header), Reject::kNone);
    EXPECT_EQ(header.cells, want) << trial;
  }
}

TEST(Messages, PatchRejectsHostileFields) {
  OccupancyGrid grid(Map());
  std::vector<uint8_t> good;
  EncodePatch(grid, 0, 0, 8, 8, 0, 1, 0, &good);
  dexplore_msgs::map_patch_t msg;
  ASSERT_EQ(msg.decode(good.data(), 0, static_cast<int>(good.size())), static_cast<int>(good.size()));
  PatchInput out;
  const auto verdict = [&](const dexplore_msgs::map_patch_t& m) {
    const std::vector<uint8_t> b = Bytes(m);
    return DecodePatch(b.data(), b.size(), Map(), 1024, &out);
  };
  EXPECT_EQ(verdict(msg), Reject::kNone);
  auto m = msg;
  m.resolution = 0.25;
  EXPECT_EQ(verdict(m), Reject::kBadGeometry);
  m = msg;
  m.map_origin_x = 0.0;
  EXPECT_EQ(verdict(m), Reject::kBadGeometry);
  m = msg;
  m.map_width = 51;
  EXPECT_EQ(verdict(m), Reject::kBadGeometry);
  m = msg;
  m.resolution = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(verdict(m), Reject::kNonFinite);
  m = msg;
  m.ix0 = 45;  // 45 + 8 > 50
  EXPECT_EQ(verdict(m), Reject::kOutOfMap);
  m = msg;
  m.iy0 = -1;
  EXPECT_EQ(verdict(m), Reject::kOutOfMap);
  m = msg;
  m.width = 9;  // 72 cells need 18 bytes, not 16
  EXPECT_EQ(verdict(m), Reject::kBadCount);
  m = msg;
  m.data[3] = 0xFF;  // cell value 3
  EXPECT_EQ(verdict(m), Reject::kMalformed);
  m = msg;
  m.encoding = 5;
  EXPECT_EQ(verdict(m), Reject::kMalformed);
  // Counts that would make lcm allocate are refused before decoding.
  std::vector<uint8_t> huge = good;
  const size_t count_at = 8 + 73 - 4;
  huge[count_at] = 0x7F;
  EXPECT_EQ(DecodePatch(huge.data(), huge.size(), Map(), 1024, &out), Reject::kBadCount);
  huge[count_at] = 0xFF;  // negative
  EXPECT_EQ(DecodePatch(huge.data(), huge.size(), Map(), 1024, &out), Reject::kBadCount);
  // Truncated, trailing bytes, wrong fingerprint.
  EXPECT_EQ(DecodePatch(good.data(), good.size() - 1, Map(), 1024, &out), Reject::kMalformed);
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_EQ(DecodePatch(longer.data(), longer.size(), Map(), 1024, &out), Reject::kMalformed);
  std::vector<uint8_t> wrong = good;
  wrong[0] ^= 1;
  EXPECT_EQ(DecodePatch(wrong.data(), wrong.size(), Map(), 1024, &out), Reject::kMalformed);
  EXPECT_EQ(DecodePatch(nullptr, 0, Map(), 1024, &out), Reject::kMalformed);
}

TEST(Messages, PoseAndScanValidation) {
  PoseInput pose;
  std::vector<uint8_t> p = EncodePose(10, 1, {0.0, 5.0}, 0.5);
  ASSERT_EQ(DecodePose(p.data(), p.size(), Map(), &pose), Reject::kNone);
  EXPECT_EQ(pose.robot_id, 1);
  EXPECT_DOUBLE_EQ(pose.yaw, 0.5);
  p = EncodePose(10, 1, {100.0, 5.0}, 0.5);
  EXPECT_EQ(DecodePose(p.data(), p.size(), Map(), &pose), Reject::kOutOfMap);
  p = EncodePose(10, 1, {0.0, std::numeric_limits<double>::infinity()}, 0.5);
  EXPECT_EQ(DecodePose(p.data(), p.size(), Map(), &pose), Reject::kNonFinite);
  p = EncodePose(10, 1, {0.0, 5.0}, 0.5);
  EXPECT_EQ(DecodePose(p.data(), p.size() - 1, Map(), &pose), Reject::kMalformed);

  ScanInput scan;
  std::vector<uint8_t> s = Bytes(Scan(90));
  ASSERT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kNone);
  EXPECT_EQ(scan.scan.num_ranges, 90u);
  EXPECT_EQ(scan.scan.ranges, scan.ranges.data());
  EXPECT_EQ(DecodeScan(s.data(), s.size(), Map(), 50, &scan), Reject::kBadCount);
  EXPECT_EQ(DecodeScan(p.data(), p.size(), Map(), 1000, &scan), Reject::kMalformed);  // a pose is not a scan
  auto bad = Scan(4);
  bad.angle_increment = std::numeric_limits<double>::quiet_NaN();
  s = Bytes(bad);
  EXPECT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kNonFinite);
  bad = Scan(4);
  bad.range_max = -1.0f;
  s = Bytes(bad);
  EXPECT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kBadCount);
  bad = Scan(4);
  bad.x = -50.0;
  s = Bytes(bad);
  EXPECT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kOutOfMap);
  s = Bytes(Scan(4));
  s[72 - 4] = 0x80;  // num_ranges negative: refused before lcm would resize
  EXPECT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kBadCount);
}

TEST(Messages, AScanRangeMaxBeyondTheMapIsClampedToItsDiagonal) {
  // 50 x 40 cells at 0.5 m: diagonal 32.0 m, plus two cells.
  const double bound = std::hypot(25.0, 20.0) + 1.0;
  EXPECT_DOUBLE_EQ(MaxScanRangeM(Map()), bound);
  ScanInput scan;
  for (const float range_max : {std::numeric_limits<float>::max(), 3e38f, 1e9f, 40.0f}) {
    auto msg = Scan(8);
    msg.range_max = range_max;
    msg.ranges[1] = range_max;                            // "no return" at the sender's range_max
    msg.ranges[2] = std::numeric_limits<float>::max();    // a reading past the map
    const std::vector<uint8_t> s = Bytes(msg);
    ASSERT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kNone) << range_max;
    EXPECT_DOUBLE_EQ(scan.scan.range_max, bound) << range_max;
    EXPECT_GE(scan.ranges[1], scan.scan.range_max);  // still no return after the clamp
    EXPECT_GE(scan.ranges[2], scan.scan.range_max);
  }
  // A range inside the bound is kept as sent.
  const std::vector<uint8_t> s = Bytes(Scan(8));
  ASSERT_EQ(DecodeScan(s.data(), s.size(), Map(), 1000, &scan), Reject::kNone);
  EXPECT_DOUBLE_EQ(scan.scan.range_max, 8.0);
}

TEST(Messages, GoalResultValidation) {
  GoalResultInput result;
  std::vector<uint8_t> b = Bytes(GoalResult());
  ASSERT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNone);
  EXPECT_EQ(result.utime, 7);
  EXPECT_EQ(result.robot_id, 1);
  EXPECT_EQ(result.sequence, 12);
  EXPECT_EQ(result.outcome, GoalOutcome::kUnreachable);
  EXPECT_EQ(result.goal, Eigen::Vector2d(3.1, 4.0));
  EXPECT_EQ(result.error_code, 9000);
  EXPECT_EQ(result.reason, "no valid path");
  for (const int8_t outcome : {dexplore_msgs::goal_result_t::OUTCOME_REACHED, dexplore_msgs::goal_result_t::OUTCOME_CANCELED}) {
    auto r = GoalResult();
    r.outcome = outcome;
    b = Bytes(r);
    ASSERT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNone);
    EXPECT_EQ(static_cast<int>(result.outcome), outcome);
  }
  for (const int8_t outcome : {int8_t{3}, int8_t{-1}, int8_t{127}}) {
    auto r = GoalResult();
    r.outcome = outcome;
    b = Bytes(r);
    EXPECT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kMalformed) << int{outcome};
  }
  auto r = GoalResult();
  r.y = std::numeric_limits<double>::quiet_NaN();
  b = Bytes(r);
  EXPECT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNonFinite);
  r = GoalResult();
  r.x = -std::numeric_limits<double>::infinity();
  b = Bytes(r);
  EXPECT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNonFinite);
  r = GoalResult();
  r.x = 30.0;  // the map spans x in [-5, 20) m
  b = Bytes(r);
  EXPECT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kOutOfMap);
  // Truncated, trailing bytes, another type, a hostile reason length (0 would make lcm-gen's
  // code assign length - 1 = SIZE_MAX bytes), null data.
  b = Bytes(GoalResult());
  EXPECT_EQ(DecodeGoalResult(b.data(), b.size() - 1, Map(), &result), Reject::kMalformed);
  std::vector<uint8_t> longer = b;
  longer.push_back(0);
  EXPECT_EQ(DecodeGoalResult(longer.data(), longer.size(), Map(), &result), Reject::kMalformed);
  const std::vector<uint8_t> pose = EncodePose(10, 1, {0.0, 5.0}, 0.5);
  EXPECT_EQ(DecodeGoalResult(pose.data(), pose.size(), Map(), &result), Reject::kMalformed);
  const size_t length_at = b.size() - GoalResult().reason.size() - 1 - 4;
  for (const uint32_t length : {0u, 0x7fffffffu, 0x80000000u, 0xffffffffu}) {
    std::vector<uint8_t> hostile = b;
    for (int k = 0; k < 4; ++k) hostile[length_at + static_cast<size_t>(k)] = static_cast<uint8_t>(length >> (24 - 8 * k));
    EXPECT_EQ(DecodeGoalResult(hostile.data(), hostile.size(), Map(), &result), Reject::kMalformed) << length;
  }
  EXPECT_EQ(DecodeGoalResult(nullptr, 0, Map(), &result), Reject::kMalformed);
}

TEST(Messages, GoalResultReasonIsTruncatedAtACharacterBoundaryAndCannotForgeLogLines) {
  GoalResultInput result;
  auto r = GoalResult();
  r.reason = std::string(kMaxGoalResultReason - 1, 'a') + "\xc3\xa9 and more";  // an e-acute across the limit
  std::vector<uint8_t> b = Bytes(r);
  ASSERT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNone);
  EXPECT_EQ(result.reason, std::string(kMaxGoalResultReason - 1, 'a'));
  r.reason = std::string(kMaxGoalResultReason, 'b') + "tail";
  b = Bytes(r);
  ASSERT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNone);
  EXPECT_EQ(result.reason, std::string(kMaxGoalResultReason, 'b'));
  r.reason = "planner failed\n[forged] line\x1b[2J\x7f";
  b = Bytes(r);
  ASSERT_EQ(DecodeGoalResult(b.data(), b.size(), Map(), &result), Reject::kNone);
  EXPECT_EQ(result.reason, "planner failed?[forged] line?[2J?");
}

TEST(Messages, RandomBytesNeverCrashTheDecoders) {
  Rng rng(99);
  PoseInput pose;
  ScanInput scan;
  PatchInput patch;
  GoalResultInput result;
  const std::vector<uint8_t> valid[4] = {EncodePose(1, 0, {0.0, 5.0}, 0.0), Bytes(Scan(10)), [] {
                                           std::vector<uint8_t> b;
                                           EncodePatch(OccupancyGrid(Map()), 0, 0, 8, 8, 0, 1, 0, &b);
                                           return b;
                                         }(), Bytes(GoalResult())};
  int accepted = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<uint8_t> bytes = valid[trial % 4];
    const int mode = static_cast<int>(rng.UniformInt(3));
    if (mode == 0) bytes.resize(rng.UniformInt(bytes.size() + 1));      // truncation
    else if (mode == 1) for (int k = 0; k < 4; ++k) bytes[rng.UniformInt(bytes.size())] = static_cast<uint8_t>(rng.NextU64());
    else { bytes.resize(rng.UniformInt(300)); for (auto& b : bytes) b = static_cast<uint8_t>(rng.NextU64()); }
    accepted += DecodePose(bytes.data(), bytes.size(), Map(), &pose) == Reject::kNone;
    accepted += DecodeScan(bytes.data(), bytes.size(), Map(), 1000, &scan) == Reject::kNone;
    accepted += DecodePatch(bytes.data(), bytes.size(), Map(), 1024, &patch) == Reject::kNone;
    accepted += DecodeGoalResult(bytes.data(), bytes.size(), Map(), &result) == Reject::kNone;
  }
  EXPECT_LT(accepted, 2000);  // flipped payload bytes may still be valid; random headers never are
}

}  // namespace
}  // namespace dexplore
