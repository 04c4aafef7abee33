// The learned baseline's C++ side: .npz files, the candidate-viewpoint graph,
// Eigen inference and the planner's external control.
#include "dexplore/planners/marvel_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <zip.h>

#include "dexplore/planners/npz.h"
#include "dexplore/planners/planner_factory.h"
#include "testing/grids.h"
#include "testing/planner_inputs.h"

namespace dexplore {
namespace {

// 30 x 20 m at 0.5 m: walls around, known free for x < 12 m, unknown beyond.
OccupancyGrid HalfKnownRoom() {
  GridGeometry g;
  g.width = 60;
  g.height = 40;
  g.resolution = 0.5;
  OccupancyGrid grid(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.CellCenter(x, y);
      Cell v = c.x() > 12.0 ? Cell::kUnknown : Cell::kFree;
      if (x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1) v = Cell::kOccupied;
      grid.Set(g.Index(x, y), v);
    }
  return grid;
}

std::string TempPath(const std::string& name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) + name;
}

// A small random network in the policy file layout.
std::map<std::string, NpyArray> RandomPolicy(int hidden, uint64_t seed, int features = kViewpointFeatures) {
  Rng rng(seed);
  const auto matrix = [&](int rows, int cols) {
    NpyArray a;
    a.shape = {rows, cols};
    for (int i = 0; i < rows * cols; ++i) a.data.push_back(static_cast<float>(rng.Uniform(-0.5, 0.5)));
    return a;
  };
  const auto vec = [&](int n) {
    NpyArray a;
    a.shape = {n};
    for (int i = 0; i < n; ++i) a.data.push_back(static_cast<float>(rng.Uniform(-0.1, 0.1)));
    return a;
  };
  std::map<std::string, NpyArray> p;
  p["format"] = NpyArray{{1}, {1.0f}};
  p["features"] = NpyArray{{1}, {static_cast<float>(features)}};
  p["enc1_w"] = matrix(features, hidden);
  p["enc1_b"] = vec(hidden);
  for (const char* name : {"enc2_w", "att_q", "att_k", "att_v", "att_o", "head1_w"}) p[name] = matrix(hidden, hidden);
  for (const char* name : {"enc2_b", "att_o_b", "head1_b"}) p[name] = vec(hidden);
  p["head2_w"] = matrix(hidden, 1);
  p["head2_b"] = vec(1);
  return p;
}

struct Fixture : fixtures::PlannerInputs {
  Fixture() : PlannerInputs(/*seed=*/3, HalfKnownRoom()) {}
};

TEST(Npz, RoundTripsFloatArrays) {
  const std::string path = TempPath("dexplore_npz_roundtrip.npz");
  std::map<std::string, NpyArray> arrays;
  arrays["m"] = NpyArray{{2, 3}, {1, 2, 3, 4, 5, 6}};
  arrays["s"] = NpyArray{{1}, {7.5f}};
  WriteNpz(path, arrays);
  const auto back = ReadNpz(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.at("m").shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(back.at("m").data, arrays["m"].data);
  EXPECT_FLOAT_EQ(back.at("s").data[0], 7.5f);
  std::remove(path.c_str());
}

TEST(Npz, MissingAndCorruptFilesNameTheProblem) {
  try {
    ReadNpz("/nonexistent/policy.npz");
    FAIL() << "no error for a missing file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be opened"), std::string::npos) << e.what();
  }
  const std::string path = TempPath("dexplore_npz_corrupt.npz");
  std::ofstream(path) << "this is not a zip archive";
  try {
    ReadNpz(path);
    FAIL() << "no error for a corrupt file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a .npz"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

// A .npz whose one member is a hand-made .npy: any header, `payload_bytes` zero bytes of data.
void WriteRawNpy(const std::string& path, const std::string& header_dict, size_t payload_bytes) {
  std::string header = header_dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string npy = std::string("\x93NUMPY\x01\x00", 8);
  npy += static_cast<char>(header.size() & 0xFF);
  npy += static_cast<char>(header.size() >> 8);
  npy += header;
  npy += std::string(payload_bytes, '\0');
  const std::string raw = path + ".npy";
  std::ofstream(raw, std::ios::binary) << npy;
  // The zip: a one-member archive written by libzip from that file.
  int error = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  ASSERT_NE(z, nullptr);
  zip_source_t* src = zip_source_file(z, raw.c_str(), 0, -1);
  ASSERT_NE(src, nullptr);
  ASSERT_GE(zip_file_add(z, "enc1_w.npy", src, ZIP_FL_OVERWRITE), 0);
  ASSERT_EQ(zip_close(z), 0);
  std::remove(raw.c_str());
}

TEST(Npz, HostileShapesAreErrorsNotCrashes) {
  const std::string path = TempPath("dexplore_npz_hostile.npz");
  for (const char* shape : {"(4294967296, 2147483648)", "(9223372036854775807, 9223372036854775807)", "(3, 3)",
                            "(-1,)"}) {
    WriteRawNpy(path, std::string("{'descr': '<f4', 'fortran_order': False, 'shape': ") + shape + ", }", 8);
    EXPECT_THROW(ReadNpz(path), std::invalid_argument) << shape;
  }
  WriteRawNpy(path, "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", 8);
  EXPECT_EQ(ReadNpz(path).at("enc1_w").data.size(), 2u);
  std::remove(path.c_str());
}

TEST(MarvelPolicy, RejectsAWrongFeatureCountAndMissingArrays) {
  const std::string path = TempPath("dexplore_policy_bad.npz");
  WriteNpz(path, RandomPolicy(8, 1, kViewpointFeatures + 1));
  try {
    MarvelPolicy::Load(path);
    FAIL() << "no error for a wrong feature count";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("node features"), std::string::npos) << e.what();
  }
  auto arrays = RandomPolicy(8, 1);
  arrays.erase("att_v");
  WriteNpz(path, arrays);
  EXPECT_THROW(MarvelPolicy::Load(path), std::invalid_argument);
  std::remove(path.c_str());
}

TEST(MarvelPolicy, LogitsIgnorePaddingAndChooseTheArgmax) {
  const std::string path = TempPath("dexplore_policy_ok.npz");
  WriteNpz(path, RandomPolicy(16, 5));
  const MarvelPolicy policy = MarvelPolicy::Load(path);
  std::remove(path.c_str());
  const int k = 6;
  std::vector<float> features(static_cast<size_t>(k * kViewpointFeatures));
  Rng rng(2);
  for (float& f : features) f = static_cast<float>(rng.Uniform(0.0, 1.0));
  std::vector<uint8_t> mask = {1, 1, 1, 1, 0, 0};
  const std::vector<float> a = policy.Logits(features.data(), mask.data(), k);
  // Padded rows hold garbage: the real nodes' logits must not change.
  for (int f = 4 * kViewpointFeatures; f < k * kViewpointFeatures; ++f) features[static_cast<size_t>(f)] = 99.0f;
  const std::vector<float> b = policy.Logits(features.data(), mask.data(), k);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(a[static_cast<size_t>(i)], b[static_cast<size_t>(i)]);
  EXPECT_TRUE(std::isinf(a[4]) && a[4] < 0);
  ViewpointGraph graph;
  graph.max_nodes = k;
  graph.num_nodes = 4;
  graph.features = features;
  graph.mask = mask;
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (a[static_cast<size_t>(i)] > a[static_cast<size_t>(best)]) best = i;
  EXPECT_EQ(policy.Choose(graph), best);
}

TEST(ViewpointGraph, NodesAreReachableFrontierViewpointsAndRingNodesWithBoundedFeatures) {
  Fixture fx;
  MarvelParams params;
  ViewpointGraphBuilder builder(params, fx.robot.lidar.range_m);
  ViewpointGraph graph;
  std::vector<Eigen::Vector2d> trajectory = {{3.0, 10.0}};
  ViewpointHistory history;
  history.own_trajectory = &trajectory;
  builder.Build(fx.Context({4.0, 10.0}), history, &graph);
  ASSERT_GT(graph.num_nodes, params.ring_nodes / 2);
  ASSERT_LE(graph.num_nodes, params.max_nodes);
  int frontier = 0;
  for (int k = 0; k < graph.max_nodes; ++k) {
    EXPECT_EQ(graph.mask[static_cast<size_t>(k)], k < graph.num_nodes ? 1 : 0);
    for (int f = 0; f < kViewpointFeatures; ++f) {
      const float v = graph.feature(k, f);
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_GE(v, -1.0f);
      EXPECT_LE(v, 3.0f);
      if (k >= graph.num_nodes) {
        EXPECT_EQ(v, 0.0f);
      }
    }
    if (k < graph.num_nodes) {
      const Eigen::Vector2d p = graph.positions[static_cast<size_t>(k)];
      EXPECT_LE(p.x(), 12.5) << "node in unknown space";
      EXPECT_GE(graph.path_m[static_cast<size_t>(k)], 1.0);
      EXPECT_GT(graph.gain_m2[static_cast<size_t>(k)], 0.0) << "every node sees something unknown";
      if (graph.feature(k, 2) > 0.5f) {
        ++frontier;
        EXPECT_GT(graph.gain_m2[static_cast<size_t>(k)], 0.0) << "a frontier viewpoint sees unknown space";
      }
    }
  }
  EXPECT_GT(frontier, 0);
  // No teammates or plans known: their distance features say "far".
  EXPECT_EQ(graph.feature(0, 3), 1.0f);
  EXPECT_EQ(graph.feature(0, 4), 1.0f);
}

TEST(ViewpointGraph, TeammatesNearANodeLowerItsTeammateDistance) {
  Fixture fx;
  MarvelParams params;
  ViewpointGraphBuilder builder(params, fx.robot.lidar.range_m);
  ViewpointGraph alone, shared;
  builder.Build(fx.Context({4.0, 10.0}), ViewpointHistory{}, &alone);
  PeerPlan plan;
  plan.source_id = 1;
  plan.waypoints = {alone.positions[0], alone.positions[0] + Eigen::Vector2d(0.5, 0.0)};
  fx.plans.push_back(plan);
  builder.Build(fx.Context({4.0, 10.0}), ViewpointHistory{}, &shared);
  ASSERT_EQ(shared.num_nodes, alone.num_nodes);
  EXPECT_LT(shared.feature(0, 3), 0.05f);
  EXPECT_LT(shared.feature(0, 4), 0.05f);
}

TEST(MarvelPlanner, ExternalControlDefersUntilAnActionThenDrivesThere) {
  Fixture fx;
  MarvelParams params;  // no weights: external control only
  MarvelPlanner planner(params, fx.robot, 0, /*external=*/true);
  PlannerContext ctx = fx.Context({4.0, 10.0});
  const Decision wait = planner.Decide(ctx);
  EXPECT_TRUE(wait.deferred);
  EXPECT_FALSE(wait.has_goal);
  ASSERT_TRUE(planner.awaiting());
  EXPECT_TRUE(planner.Decide(ctx).deferred) << "still waiting without an action";
  EXPECT_THROW(planner.SetAction(planner.graph().num_nodes), std::out_of_range);
  planner.SetAction(1);
  const Decision go = planner.Decide(ctx);
  EXPECT_FALSE(go.deferred);
  ASSERT_TRUE(go.has_goal);
  EXPECT_EQ(go.goal, planner.graph().positions[1]);
  ASSERT_FALSE(go.path.empty()) << "the graph's distance field gives the path";
  EXPECT_LT((go.path.back() - go.goal).norm(), 1e-9);
  EXPECT_FALSE(planner.awaiting());
  EXPECT_THROW(planner.SetAction(0), std::logic_error);
}

TEST(MarvelPlanner, WithAPolicyFileDecidesAtOnceAndTwoPlannersAgree) {
  const std::string path = TempPath("dexplore_policy_planner.npz");
  WriteNpz(path, RandomPolicy(16, 9));
  Fixture fx;
  MarvelParams params;
  params.weights = path;
  MethodParams method;
  method.marvel = params;
  auto a = MakePlanner("marvel", method, fx.robot, 0);
  auto b = MakePlanner("marvel", method, fx.robot, 0);
  std::remove(path.c_str());
  const Decision da = a->Decide(fx.Context({4.0, 10.0}));
  const Decision db = b->Decide(fx.Context({4.0, 10.0}));
  ASSERT_TRUE(da.has_goal);
  EXPECT_FALSE(da.deferred);
  EXPECT_EQ(da.goal, db.goal);
  EXPECT_EQ(a->DecisionLog().back().kind, "viewpoint");
}

TEST(MarvelPlanner, AnEmptyWeightsPathFailsAtTheFirstDecisionWithTheFix) {
  Fixture fx;
  MarvelPlanner planner(MarvelParams{}, fx.robot);
  try {
    planner.Decide(fx.Context({4.0, 10.0}));
    FAIL() << "decided without a policy";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("marvel.weights"), std::string::npos) << e.what();
  }
}

TEST(MarvelParams, RingNodesMustLeaveRoomForFrontierViewpoints) {
  MarvelParams p;
  p.ring_nodes = p.max_nodes;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
