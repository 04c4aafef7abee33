#include "dexplore/intent/ppi_field.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dexplore/common/rng.h"

namespace dexplore {
namespace {

PeerPlan Plan(int source, double generation_s, std::vector<Eigen::Vector2d> waypoints, int64_t sequence = 1) {
  PeerPlan p;
  p.source_id = p.sender_id = source;
  p.sequence = sequence;
  p.generation_time_s = generation_s;
  p.waypoints = std::move(waypoints);
  return p;
}

// The formula of docs/design.md section 2, written out independently: points every
// dp along each segment (from its start), the last waypoint closing the plan; with
// first = 1 (the seed's rule) the segment from the plan's start is left out.
double Reference(const std::vector<Eigen::Vector2d>& w, const Eigen::Vector2d& x, double sigma, double lambda_s,
                 double dp, size_t first = 0) {
  double best = 0.0;
  auto contribute = [&](const Eigen::Vector2d& q, int k) {
    best = std::max(best, std::exp(-lambda_s * k) * std::exp(-(x - q).squaredNorm() / (2 * sigma * sigma)));
  };
  if (w.size() <= first) return 0.0;
  for (size_t k = first; k + 1 < w.size(); ++k) {
    const double length = (w[k + 1] - w[k]).norm();
    for (double s = 0.0; s < length - 1e-9; s += dp) contribute(w[k] + (w[k + 1] - w[k]) * (s / length), int(k));
  }
  contribute(w.back(), std::max(int(w.size()) - 2, int(first)));
  return best;
}

PpiParams FromStart() {
  PpiParams p;
  p.from_start = true;
  return p;
}

TEST(PpiSupportPoints, SpacingAndSegmentIndex) {
  std::vector<PpiSupportPoint> pts;
  PlanSupportPoints({{0, 0}, {1, 0}, {1, 0.5}}, 0.1, &pts);
  ASSERT_EQ(pts.size(), 10u + 5u + 1u);
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(pts[j].q.x(), 0.1 * j, 1e-12);
    EXPECT_EQ(pts[j].segment, 0);
  }
  for (int j = 10; j < 16; ++j) EXPECT_EQ(pts[j].segment, 1);
  EXPECT_EQ(pts.back().q, Eigen::Vector2d(1, 0.5));
  pts.clear();
  PlanSupportPoints({{2, 3}}, 0.1, &pts);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].segment, 0);
}

// The seed: support points lie between the peer's *future* waypoints, so the start
// (its position when it planned) and the first leg carry none; k keeps the plan's index.
TEST(PpiSupportPoints, FutureWaypointsOnly) {
  std::vector<PpiSupportPoint> pts;
  PlanSupportPoints({{0, 0}, {1, 0}, {1, 0.5}}, 0.1, &pts, /*from_start=*/false);
  ASSERT_EQ(pts.size(), 5u + 1u);
  for (const PpiSupportPoint& p : pts) {
    EXPECT_EQ(p.segment, 1);
    EXPECT_NEAR(p.q.x(), 1.0, 1e-12);
  }
  pts.clear();
  PlanSupportPoints({{0, 0}, {3, 4}}, 0.1, &pts, false);  // one future waypoint: itself, k = 1
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].q, Eigen::Vector2d(3, 4));
  EXPECT_EQ(pts[0].segment, 1);
  pts.clear();
  PlanSupportPoints({{2, 3}}, 0.1, &pts, false);  // only the start: no intent at all
  EXPECT_TRUE(pts.empty());

  const PpiParams seed;  // the default is the seed's rule
  EXPECT_FALSE(seed.from_start);
  const std::vector<Eigen::Vector2d> w = {{0, 0}, {3, 0}, {3, 3}, {0, 3}};
  const std::vector<PeerPlan> plans = {Plan(1, 10.0, w)};
  EXPECT_LT(EvaluatePpi(plans, 0, 10.0, seed, {0, 0}), 0.02);  // the peer's position: 3 m from any support
  EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, seed, {3, 0}), std::exp(-0.02), 1e-12);
  EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, FromStart(), {0, 0}), 1.0, 1e-12);
  Rng rng(5);
  GridGeometry g;
  g.width = g.height = 40;
  g.resolution = 0.25;
  g.origin = {-2, -2};
  PpiField field(seed);
  ASSERT_EQ(field.Build(g, plans, 0, 10.0), 1);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d x(rng.Uniform(-2, 6), rng.Uniform(-2, 6));
    EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, seed, x), Reference(w, x, 1.0, 0.02, 0.1, 1), 1e-12);
    const Eigen::Vector2i c = g.WorldToCell(x);
    if (g.InBounds(c.x(), c.y())) {
      const double exact = EvaluatePpi(plans, 0, 10.0, seed, g.CellCenter(c.x(), c.y()));
      EXPECT_NEAR(field.At(x), exact, exact > 0.01 ? 1e-6 : 0.01);
    }
  }
}

TEST(PpiField, FormulaAtPoints) {
  PpiParams params = FromStart();  // sigma 1, lambda_s 0.02, dp 0.1, every waypoint
  const std::vector<Eigen::Vector2d> w = {{0, 0}, {3, 0}, {3, 3}, {0, 3}, {0, 6}};
  const std::vector<PeerPlan> plans = {Plan(1, 10.0, w)};
  // On the first waypoint P = 1; one sigma beside it, exp(-1/2).
  EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, params, {0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, params, {-1, 0}), std::exp(-0.5), 1e-12);
  // On segment 3 only the decay exp(-0.02 * 3) remains.
  EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, params, {0, 4.5}), std::exp(-0.06), 1e-12);
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d x(rng.Uniform(-3, 6), rng.Uniform(-3, 9));
    EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, params, x), Reference(w, x, 1.0, 0.02, 0.1), 1e-12);
  }
  params.sigma_m = 0.5;
  params.lambda_s = 0.3;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d x(rng.Uniform(-3, 6), rng.Uniform(-3, 9));
    EXPECT_NEAR(EvaluatePpi(plans, 0, 10.0, params, x), Reference(w, x, 0.5, 0.3, 0.1), 1e-12);
  }
}

TEST(PpiField, MaxAggregationNotSum) {
  const PpiParams params = FromStart();
  const PeerPlan a = Plan(1, 0.0, {{0, 0}, {4, 0}});
  const PeerPlan b = Plan(2, 0.0, {{0, 0.5}, {4, 0.5}});
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d x(rng.Uniform(-2, 6), rng.Uniform(-2, 3));
    const double pa = EvaluatePpi({a}, 0, 0.0, params, x), pb = EvaluatePpi({b}, 0, 0.0, params, x);
    const double both = EvaluatePpi({a, b}, 0, 0.0, params, x);
    EXPECT_DOUBLE_EQ(both, std::max(pa, pb));
    EXPECT_LE(both, 1.0);
  }
  // Between two parallel plans both contribute strongly, yet P stays the max.
  const Eigen::Vector2d mid(2.0, 0.25);
  EXPECT_GT(EvaluatePpi({a}, 0, 0.0, params, mid), 0.9);
  EXPECT_GT(EvaluatePpi({b}, 0, 0.0, params, mid), 0.9);
  EXPECT_LE(EvaluatePpi({a, b}, 0, 0.0, params, mid), 1.0);
}

TEST(PpiField, FreshPlansOnly) {
  const PpiParams params = FromStart();  // T_c = 5 s
  const Eigen::Vector2d x(0, 0);
  EXPECT_NEAR(EvaluatePpi({Plan(1, 5.0, {{0, 0}, {1, 0}})}, 0, 10.0, params, x), 1.0, 1e-12);  // age 5: fresh
  EXPECT_EQ(EvaluatePpi({Plan(1, 4.9, {{0, 0}, {1, 0}})}, 0, 10.0, params, x), 0.0);            // age 5.1: stale
  EXPECT_EQ(EvaluatePpi({Plan(0, 10.0, {{0, 0}, {1, 0}})}, 0, 10.0, params, x), 0.0);           // own plan
  // Only a source's newest plan counts: the older one here passes through x.
  const std::vector<PeerPlan> two = {Plan(1, 9.0, {{0, 0}, {1, 0}}, 4), Plan(1, 9.5, {{20, 20}, {21, 20}}, 5)};
  EXPECT_LT(EvaluatePpi(two, 0, 10.0, params, x), 1e-12);
  // ... and a stale newest plan is not replaced by an older fresh one.
  const std::vector<PeerPlan> stale = {Plan(1, 4.0, {{20, 20}}, 7), Plan(1, 3.0, {{0, 0}}, 6)};
  EXPECT_EQ(FreshestPeerPlans(stale, 0, 10.0, 5.0).size(), 0u);
  // Sources in any order come back sorted by id, each its newest plan (by time, then
  // sequence; of equal ones the first listed), stale newest plans and the own left out.
  const std::vector<PeerPlan> mixed = {Plan(3, 8.0, {{0, 0}}, 1), Plan(2, 9.0, {{0, 0}}, 1),
                                       Plan(3, 9.0, {{0, 0}}, 2), Plan(3, 9.0, {{1, 1}}, 2),
                                       Plan(0, 9.0, {{0, 0}}, 9), Plan(2, 9.0, {{0, 0}}, 3),
                                       Plan(5, 1.0, {{0, 0}}, 1), Plan(3, 9.0, {{2, 2}}, 1)};
  const std::vector<const PeerPlan*> freshest = FreshestPeerPlans(mixed, 0, 10.0, 5.0);
  ASSERT_EQ(freshest.size(), 2u);
  EXPECT_EQ(freshest[0], &mixed[5]);  // source 2: sequence 3 beats 1 at the same time
  EXPECT_EQ(freshest[1], &mixed[2]);  // source 3: the first of the two equal newest

  GridGeometry g;
  g.width = g.height = 40;
  g.resolution = 0.5;
  g.origin = {-10, -10};
  PpiField field(params);
  EXPECT_EQ(field.Build(g, {Plan(1, 4.9, {{0, 0}, {1, 0}}), Plan(2, 6.0, {{0, 0}})}, 0, 10.0), 1);
  EXPECT_GT(field.At({0.1, 0.1}), 0.9f);
  EXPECT_EQ(field.Build(g, {Plan(1, 4.9, {{0, 0}, {1, 0}})}, 0, 10.0), 0);
  EXPECT_EQ(field.At({0.1, 0.1}), 0.0f);
}

TEST(PpiField, RasterMatchesDirectEvaluation) {
  for (const bool from_start : {false, true}) {
  PpiParams params;
  params.from_start = from_start;
  GridGeometry g;
  g.width = 80;
  g.height = 60;
  g.resolution = 0.5;
  g.origin = {-5, -3};
  Rng rng(11);
  std::vector<PeerPlan> plans;
  for (int s = 1; s <= 4; ++s) {
    std::vector<Eigen::Vector2d> w = {{rng.Uniform(0, 30), rng.Uniform(0, 25)}};
    for (int k = 0; k < 5; ++k) {
      const double a = rng.Uniform(-M_PI, M_PI);
      w.push_back(w.back() + 6.0 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    plans.push_back(Plan(s, 1.0, w));
  }
  plans.push_back(Plan(5, 1.0, {{10, 10}}));                    // a lone waypoint
  plans.push_back(Plan(6, 1.0, {{20, 5}, {20, 5}, {24, 5.3}}));  // a zero-length segment
  PpiField field(params);
  ASSERT_EQ(field.Build(g, plans, 0, 2.0), 6);
  const double cutoff = std::exp(-params.truncate_sigmas * params.truncate_sigmas / 2.0);
  int nonzero = 0, exact_cells = 0;
  for (int i = 0; i < g.size(); ++i) {
    const double exact = EvaluatePpi(plans, 0, 2.0, params, g.CellCenter(i));
    const double raster = field.AtIndex(i);
    EXPECT_LE(raster, exact + 1e-6) << i;
    EXPECT_GE(raster, exact - cutoff - 1e-6) << i;
    // Above the cut-off the strongest support point lies within the radius: exact up to float rounding.
    if (exact > cutoff + 1e-6) {
      EXPECT_NEAR(raster, exact, 1e-6) << i;
      ++exact_cells;
    }
    nonzero += raster > 0.0;
  }
  EXPECT_GT(nonzero, 100);
  EXPECT_GT(exact_cells, 100);
  // Exposure = sum over positions.
  const std::vector<Eigen::Vector2d> traj = {g.CellCenter(100), g.CellCenter(2000), {-100, -100}};
  EXPECT_NEAR(Exposure(field, traj), field.AtIndex(100) + field.AtIndex(2000), 1e-6);
  }
}

TEST(PpiParams, ValidateNamesTheField) {
  PpiParams p;
  p.sigma_m = 0.0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace dexplore
