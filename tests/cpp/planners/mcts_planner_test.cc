#include "dexplore/planners/mcts_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dexplore/planners/planner_factory.h"
#include "dexplore/sensing/lidar.h"
#include "dexplore/sensing/radio.h"
#include "testing/planner_inputs.h"

namespace dexplore {
namespace {

// A 50 x 50 m world at 0.5 m: border walls and (optionally) a few blocks.
OccupancyGrid Truth(bool blocks = true) {
  GridGeometry g;
  g.width = g.height = 100;
  g.resolution = 0.5;
  OccupancyGrid t(g, Cell::kFree);
  for (int i = 0; i < 100; ++i) {
    t.Set(g.Index(i, 0), Cell::kOccupied);
    t.Set(g.Index(i, 99), Cell::kOccupied);
    t.Set(g.Index(0, i), Cell::kOccupied);
    t.Set(g.Index(99, i), Cell::kOccupied);
  }
  if (!blocks) return t;
  for (int y = 30; y < 40; ++y)
    for (int x = 60; x < 64; ++x) t.Set(g.Index(x, y), Cell::kOccupied);
  for (int y = 62; y < 66; ++y)
    for (int x = 20; x < 45; ++x) t.Set(g.Index(x, y), Cell::kOccupied);
  return t;
}

// Robot 0 of 5, alone in radio range, at `position` and `time_s`.
struct Fixture : fixtures::PlannerInputs {
  OccupancyGrid truth;
  Eigen::Vector2d position{25.25, 25.25};  // a cell centre, as in episodes
  double time_s = 10.0;

  explicit Fixture(bool blocks = true) : PlannerInputs(/*seed=*/42), truth(Truth(blocks)) {
    num_robots = 5;
    belief = OccupancyGrid(truth.geometry());
    Sense(position);
  }
  void Sense(const Eigen::Vector2d& p) {
    Lidar(robot.lidar, truth.geometry()).Scan(truth, p, &belief);
    Inflate();
  }
  // Inflated as last sensed: some tests change the belief and keep the old inflation.
  PlannerContext Context() { return ContextKeepingInflated(position, time_s); }
};

PeerPlan Plan(int source, double t, std::vector<Eigen::Vector2d> w, int64_t seq = 1) {
  PeerPlan p;
  p.source_id = p.sender_id = source;
  p.sequence = seq;
  p.generation_time_s = t;
  p.waypoints = std::move(w);
  return p;
}

MctsParams Params() { return MctsParams{}; }

// Runs `decisions` think/decide cycles, moving the robot to each goal.
std::vector<Decision> Drive(MctsPlanner& planner, Fixture& f, int decisions) {
  std::vector<Decision> out;
  for (int d = 0; d < decisions; ++d) {
    for (int s = 0; s < 30; ++s) {
      planner.Think(f.Context(), 10);
      f.time_s += 0.1;
    }
    out.push_back(planner.Decide(f.Context()));
    if (out.back().has_goal) {
      f.position = out.back().goal;
      f.Sense(f.position);
    }
  }
  return out;
}

TEST(MctsPlanner, SameSeedSameDecisions) {
  Fixture f1, f2;
  f1.plans = f2.plans = {Plan(1, 9.0, {{30, 30}, {36, 30}, {36, 36}}), Plan(1, 9.5, {{30, 31}, {36, 31}}, 2),
                         Plan(2, 9.8, {{10, 10}, {10, 16}})};
  PpiParams ppi;
  ppi.enabled = true;
  MctsPlanner a(Params(), ppi, PeerPlanUse::kSampleBuffer, f1.robot, 0, "dmce");
  MctsPlanner b(Params(), ppi, PeerPlanUse::kSampleBuffer, f2.robot, 0, "dmce");
  const auto da = Drive(a, f1, 6), db = Drive(b, f2, 6);
  ASSERT_EQ(da.size(), db.size());
  for (size_t i = 0; i < da.size(); ++i) {
    EXPECT_EQ(da[i].has_goal, db[i].has_goal);
    EXPECT_EQ(da[i].goal, db[i].goal);
    EXPECT_EQ(da[i].plan, db[i].plan);
  }
  EXPECT_EQ(a.Diagnostics(), b.Diagnostics());
  EXPECT_EQ(a.CurrentPlan(), b.CurrentPlan());
  // A different stream explores differently.
  Fixture f3;
  f3.rng = Rng(43);
  f3.plans = f1.plans;
  MctsPlanner c(Params(), ppi, PeerPlanUse::kSampleBuffer, f3.robot, 0, "dmce");
  Drive(c, f3, 1);
  Fixture f4;
  f4.plans = f1.plans;
  MctsPlanner d(Params(), ppi, PeerPlanUse::kSampleBuffer, f4.robot, 0, "dmce");
  Drive(d, f4, 1);
  EXPECT_NE(c.Diagnostics().at("ppi_exposure_sum"), d.Diagnostics().at("ppi_exposure_sum"));
}

TEST(MctsPlanner, DecideTopsUpToTheMinimumRootVisitsAndReusesTheSubtree) {
  Fixture f;
  MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  const Decision d = p.Decide(f.Context());  // no Think before: all 48 visits come from Decide
  ASSERT_TRUE(d.has_goal);
  EXPECT_EQ(p.Diagnostics().at("iterations"), 48.0);
  // Re-rooted at the goal, with the chosen child's statistics and subtree.
  ASSERT_NE(p.root(), nullptr);
  EXPECT_EQ(p.root()->position, d.goal);
  EXPECT_EQ(p.root()->parent, nullptr);
  const int64_t kept = p.root()->visits;
  EXPECT_GT(kept, 0);
  EXPECT_GT(SubtreeSize(*p.root()), 1);
  EXPECT_EQ(d.plan.front(), f.position);
  EXPECT_EQ(d.plan[1], d.goal);
  EXPECT_EQ(p.CurrentPlan(), d.plan);
  // At the goal, the next decision reuses the tree; the root's candidates are
  // drawn again from the belief there and get a full 48 new visits.
  f.position = d.goal;
  p.Decide(f.Context());
  EXPECT_EQ(p.Diagnostics().at("iterations"), 96.0);
  // Far from the root the tree is rebuilt: a full 48 again.
  const double before = p.Diagnostics().at("iterations");
  f.position = {10.0, 40.0};
  f.Sense(f.position);
  p.Decide(f.Context());
  EXPECT_EQ(p.Diagnostics().at("iterations"), before + 48.0);
  EXPECT_EQ(p.Diagnostics().at("decisions"), 3.0);
}

TEST(MctsPlanner, AGoalWhoseSurroundingsBecameKnownIsExhausted) {
  for (bool replan : {true, false}) {
    Fixture f;
    MctsParams params = Params();
    params.replan_exhausted_goals = replan;
    MctsPlanner p(params, PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
    const Decision d = p.Decide(f.Context());
    ASSERT_TRUE(d.has_goal);
    p.Think(f.Context(), 1);
    EXPECT_FALSE(p.GoalExhausted(f.Context()));  // unknown space is still in sensor range of the goal
    // The whole world becomes known (e.g. a teammate's merged map).
    for (int i = 0; i < f.truth.geometry().size(); ++i) f.belief.Set(i, f.truth.at(i));
    p.Think(f.Context(), 1);
    EXPECT_EQ(p.GoalExhausted(f.Context()), replan);
    EXPECT_EQ(p.Diagnostics().at("goals_exhausted"), replan ? 1.0 : 0.0);
    EXPECT_FALSE(p.GoalExhausted(f.Context()));  // reported once per goal
  }
}

// Everything is known but two 3 x 3 cell pockets on the robot's row: one 8 m west
// (kWestPocketCells), one 15 m east.
constexpr int kWestPocketCells = 16, kEastPocketCells = 30;
Fixture TwoPockets() {
  Fixture f(false);
  const GridGeometry& g = f.truth.geometry();
  for (int i = 0; i < g.size(); ++i) f.belief.Set(i, f.truth.at(i));
  const Eigen::Vector2i here = g.WorldToCell(f.position);
  for (const int cx : {here.x() - kWestPocketCells, here.x() + kEastPocketCells})
    for (int y = here.y() - 1; y <= here.y() + 1; ++y)
      for (int x = cx - 1; x <= cx + 1; ++x) f.belief.Set(g.Index(x, y), Cell::kUnknown);
  f.Inflate();
  return f;
}

TEST(MctsPlanner, FallbackSkipsTheFrontierAPeersPlanWillSee) {
  const Fixture f = TwoPockets();
  const GridGeometry& g = f.truth.geometry();
  const Eigen::Vector2i here = g.WorldToCell(f.position);
  const int west = here.x() - kWestPocketCells;
  const auto goal_x = [&](bool peer) {
    Fixture run = f;
    if (peer) run.plans = {Plan(1, run.time_s, {g.CellCenter(west, here.y()), g.CellCenter(west, here.y() + 2)})};
    MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kFreshest, run.robot, 0, "dmce+mh");
    const Decision d = p.Decide(run.Context());
    EXPECT_EQ(p.Diagnostics().at("fallbacks"), 1.0);
    EXPECT_TRUE(d.has_goal);
    return g.WorldToCell(d.goal).x();
  };
  EXPECT_LT(goal_x(false), here.x());  // alone: the nearer, western pocket
  EXPECT_GT(goal_x(true), here.x());   // the peer will see the western one: go east
}

TEST(MctsPlanner, DmceReferenceRuleTopsUpOnlyTheMissingRootVisits) {
  Fixture f;
  MctsParams params = Params();
  params.reachable_root_actions = false;
  MctsPlanner p(params, PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  const Decision d = p.Decide(f.Context());
  ASSERT_TRUE(d.has_goal);
  const int64_t kept = p.root()->visits;
  f.position = d.goal;
  p.Decide(f.Context());
  EXPECT_EQ(p.Diagnostics().at("iterations"), 48.0 + static_cast<double>(std::max<int64_t>(0, 48 - kept)));
}

TEST(MctsPlanner, RootActionsEndOnReachableKnownFreeCellsWithPathDurations) {
  Fixture f;
  MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  p.Think(f.Context(), 300);
  ASSERT_NE(p.root(), nullptr);
  const GridGeometry& g = f.belief.geometry();
  int checked = 0;
  for (const auto& c : p.root()->children) {
    const Eigen::Vector2i cell = g.WorldToCell(c->position);
    ASSERT_TRUE(g.InBounds(cell.x(), cell.y()));
    EXPECT_EQ(f.belief.at(cell.x(), cell.y()), Cell::kFree);
    const double length = (c->position - p.root()->position).norm();
    if (!c->frontier) {
      EXPECT_GE(length, 0.5 * 6.0 - 1e-9);  // cut short where known free space ends, never below half
      EXPECT_LE(length, 6.0 + 1e-9);
    }
    // Path length through known free space is never shorter than the straight line.
    EXPECT_GE(c->duration_s, 1.0 + length / f.robot.speed_mps - 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

TEST(MctsPlanner, ActionsRespectLengthSpreadTurnsAndObstacles) {
  Fixture f;
  MctsParams params = Params();
  params.reachable_root_actions = false;  // DMCE's rule at every node, the root included
  MctsPlanner p(params, PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  p.Think(f.Context(), 600);
  ASSERT_NE(p.root(), nullptr);
  EXPECT_DOUBLE_EQ(p.action_length_m(), 6.0);  // auto: 12 cells of 0.5 m
  const GridGeometry& g = f.belief.geometry();
  int checked = 0, frontier = 0;
  std::vector<const MctsNode*> stack{p.root()};
  while (!stack.empty()) {
    const MctsNode* n = stack.back();
    stack.pop_back();
    std::vector<double> sibling_angles;
    for (const auto& c : n->children) {
      stack.push_back(c.get());
      if (c->frontier) {
        ++frontier;
        EXPECT_EQ(n, p.root());
        continue;
      }
      ++checked;
      const Eigen::Vector2d d = c->position - n->position;
      EXPECT_NEAR(d.norm(), 6.0, 1e-9);
      EXPECT_TRUE(g.Contains(c->position));
      EXPECT_TRUE(SegmentClear(g, n->position, c->position, [&](int i) { return f.belief.IsOccupied(i); }));
      EXPECT_NEAR(c->duration_s, 1.0 + 6.0 / f.robot.speed_mps, 1e-9);
      const double a = std::atan2(d.y(), d.x());
      for (double s : sibling_angles) EXPECT_GE(std::abs(std::remainder(a - s, 2 * M_PI)), 15.0 * M_PI / 180 - 1e-9);
      sibling_angles.push_back(a);
      if (n->parent != nullptr) {
        EXPECT_LE(std::abs(std::remainder(a - n->heading_rad, 2 * M_PI)), M_PI / 2 + 1e-9);
      }
    }
    EXPECT_LE(static_cast<int>(sibling_angles.size()), 6);
  }
  EXPECT_GT(checked, 100);
  EXPECT_GE(frontier, 1);
  EXPECT_LE(frontier, 3);
}

TEST(MctsPlanner, PeerReplayAndPpiSteerAwayFromPeers) {
  // The robot sits at the centre of an empty, unknown world; a peer plans to sweep the east.
  std::vector<Eigen::Vector2d> east;
  for (double y = 5; y <= 45; y += 5) east.push_back({y < 25 ? 32.0 : 38.0, y});
  east.push_back({44, 45});
  struct Variant {
    PeerPlanUse use;
    bool ppi;
  };
  std::vector<int> west;
  for (const Variant& v : {Variant{PeerPlanUse::kNone, false}, Variant{PeerPlanUse::kFreshest, false},
                           Variant{PeerPlanUse::kSampleBuffer, false}, Variant{PeerPlanUse::kNone, true}}) {
    west.push_back(0);
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      Fixture f(/*blocks=*/false);
      f.rng = Rng(seed);
      f.plans = {Plan(3, 9.5, east)};
      PpiParams ppi;
      ppi.enabled = v.ppi;
      MctsPlanner p(Params(), ppi, v.use, f.robot, 0);
      p.Think(f.Context(), 400);
      const Decision d = p.Decide(f.Context());
      ASSERT_TRUE(d.has_goal);
      west.back() += d.goal.x() < f.position.x() - 1.0;
      const auto diag = p.Diagnostics();
      if (v.ppi) {
        EXPECT_GT(diag.at("ppi_exposure_sum"), 0.0);
        EXPECT_GT(diag.at("ppi_nonzero_rollouts"), 0.0);
        EXPECT_EQ(diag.at("ppi_rollouts") + diag.at("failed_iterations"), diag.at("iterations"));
      } else {
        EXPECT_EQ(diag.at("ppi_rollouts"), 0.0);
      }
      EXPECT_EQ(diag.at("fresh_peer_plans_sum"), diag.at("iterations"));
    }
  }
  EXPECT_LE(west[0], 7) << "without peer plans the choice is not biased west";
  EXPECT_GE(west[1], 9) << "freshest-plan replay";
  EXPECT_GE(west[2], 9) << "buffer-sampling replay";
  EXPECT_GE(west[3], 9) << "PPI penalty alone";
}

TEST(MctsPlanner, StalePeerPlansAreNotFreshAndOwnPlansIgnored) {
  Fixture f;
  f.plans = {Plan(1, 1.0, {{30, 30}}), Plan(0, 10.0, {{30, 30}}), Plan(2, 9.0, {{5, 5}})};
  MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kFreshest, f.robot, 0, "dmce+mh");
  p.Think(f.Context(), 10);
  EXPECT_EQ(p.Diagnostics().at("fresh_peer_plans_sum"), 10.0);  // only robot 2's plan is a fresh peer plan
}

TEST(MctsPlanner, FallsBackToTheNearestFrontierWithoutGain) {
  Fixture f;
  // Everything known except an unknown pocket in the far corner, behind walls MCTS cannot see past.
  for (int i = 0; i < f.belief.size(); ++i) f.belief.Set(i, f.truth.at(i));
  const GridGeometry& g = f.belief.geometry();
  for (int y = 90; y < 98; ++y)
    for (int x = 90; x < 98; ++x) f.belief.Set(g.Index(x, y), Cell::kUnknown);
  f.Inflate();
  MctsParams params = Params();
  params.frontier_actions = 0;  // only displacements, which gain nothing near the start
  MctsPlanner p(params, PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  const Decision d = p.Decide(f.Context());
  ASSERT_TRUE(d.has_goal);
  EXPECT_EQ(p.Diagnostics().at("fallbacks"), 1.0);
  const Eigen::Vector2i c = g.WorldToCell(d.goal);
  EXPECT_GE(c.x(), 89);
  EXPECT_GE(c.y(), 89);
  EXPECT_EQ(d.plan.size(), 2u);
  // Nothing left to explore at all: no goal.
  for (int i = 0; i < f.belief.size(); ++i) f.belief.Set(i, f.truth.at(i));
  EXPECT_FALSE(p.Decide(f.Context()).has_goal);
}

TEST(MctsPlanner, BoxedInIterationsFailAndBackUpMinusOne) {
  Fixture f;
  const GridGeometry& g = f.belief.geometry();
  const Eigen::Vector2i c = g.WorldToCell(f.position);
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      if (std::max(std::abs(dx), std::abs(dy)) == 2) f.belief.Set(g.Index(c.x() + dx, c.y() + dy), Cell::kOccupied);
  MctsParams params = Params();
  params.frontier_actions = 0;
  MctsPlanner p(params, PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  p.Think(f.Context(), 20);
  EXPECT_EQ(p.Diagnostics().at("failed_iterations"), 20.0);
  EXPECT_LT(p.root()->Mean(), -0.99);
}

// The seed's value: V(M) = the known fraction of the robot's own map, so by default
// a value of 1 is the belief map's area (50 x 50 m here); a fixed area overrides it.
TEST(MctsPlanner, ValuesAreFractionsOfTheOwnMapByDefault) {
  Fixture f;
  MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  p.Think(f.Context(), 5);
  EXPECT_DOUBLE_EQ(p.value_area_m2(), 2500.0);
  MctsParams fixed = Params();
  fixed.value_area_m2 = 10000.0;
  MctsPlanner q(fixed, PpiParams{}, PeerPlanUse::kNone, f.robot, 0);
  q.Think(f.Context(), 5);
  EXPECT_DOUBLE_EQ(q.value_area_m2(), 10000.0);
  fixed.value_area_m2 = -1.0;
  EXPECT_THROW(MctsPlanner(fixed, PpiParams{}, PeerPlanUse::kNone, f.robot, 0), std::invalid_argument);
}

// A peer's plan runs along the only unexplored side (the east). The penalty makes every
// eastward branch worth less than the gainless west: "chosen" (DMCE) falls back, "best"
// goes east on the best-valued branch with enough gain. Each decision records its root
// branches, the best gain, the penalties, and whether PPI changed the choice.
TEST(MctsPlanner, DecisionRecordsExplainThePpiChoiceAndTheFallbackRule) {
  std::vector<Eigen::Vector2d> line;
  for (double y = 2; y <= 48; y += 2) line.push_back({31.0, y});
  for (const char* rule : {"chosen", "best"}) {
    Fixture f;
    const GridGeometry& g = f.belief.geometry();
    for (int i = 0; i < f.belief.size(); ++i)
      if (g.CellCenter(i).x() < 32.0) f.belief.Set(i, f.truth.at(i));
    f.Inflate();
    f.plans = {Plan(3, 9.5, line)};
    MctsParams params = Params();
    params.frontier_actions = 0;
    params.fallback_gain = rule;
    PpiParams ppi;
    ppi.enabled = true;
    MctsPlanner p(params, ppi, PeerPlanUse::kNone, f.robot, 0, "dmce+ppi");
    p.Think(f.Context(), 300);
    const Decision d = p.Decide(f.Context());
    ASSERT_TRUE(d.has_goal) << rule;
    ASSERT_EQ(p.DecisionLog().size(), 1u);
    const DecisionRecord& r = p.DecisionLog().back();
    ASSERT_FALSE(r.branches.empty());
    double best = 0.0;
    for (const auto& b : r.branches) {
      best = std::max(best, b.gain_m2);
      EXPECT_GE(b.penalty_m2, 0.0);
      EXPECT_GT(b.visits, 0);
    }
    EXPECT_DOUBLE_EQ(r.best_gain_m2, best);
    EXPECT_GT(r.best_gain_m2, params.min_gain_m2);
    EXPECT_GT(r.best_penalty_m2, r.best_gain_m2) << "the penalty outweighs the gain";
    EXPECT_TRUE(r.ppi_changed);
    if (std::string(rule) == "chosen") {
      EXPECT_EQ(r.kind, "fallback");
      EXPECT_EQ(r.reason, "low_gain");
    } else {
      EXPECT_EQ(r.kind, "displacement");
      EXPECT_GE(r.gain_m2, params.min_gain_m2);
      EXPECT_GT(d.goal.x(), f.position.x());
    }
  }
}

// ppi.exposure_steps: "rollout" sums P over the random rollout steps only, "trajectory"
// (the default) over every simulated step, the new node's included.
TEST(MctsPlanner, ExposureStepsChooseWhatThePenaltyCounts) {
  for (const char* steps : {"trajectory", "rollout"}) {
    Fixture f(/*blocks=*/false);
    f.plans = {Plan(3, 9.5, {{25, 25}, {31, 25}, {31, 31}, {25, 31}, {19, 31}, {19, 25}, {19, 19}, {25, 19}})};
    MctsParams params = Params();
    params.rollout_depth = 0;  // no random steps at all
    params.rollout_log_limit = 1000;
    PpiParams ppi;
    ppi.enabled = true;
    ppi.exposure_steps = steps;
    MctsPlanner p(params, ppi, PeerPlanUse::kNone, f.robot, 0);
    p.Think(f.Context(), 100);
    const double exposure = p.Diagnostics().at("ppi_exposure_sum");
    if (std::string(steps) == "rollout") {
      EXPECT_EQ(exposure, 0.0);
    } else {
      EXPECT_GT(exposure, 0.0);
    }
    ASSERT_EQ(p.RolloutLog().size(), 100u);
    double logged = 0.0;
    for (const RolloutRecord& r : p.RolloutLog()) {
      logged += r.exposure;
      EXPECT_NEAR(r.penalty_m2, ppi.lambda_ppi * r.exposure * p.value_area_m2(), 1e-6);
    }
    EXPECT_NEAR(logged, exposure, 1e-9);
  }
  PpiParams bad;
  bad.exposure_steps = "everywhere";
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(MctsPlanner, FactoryBuildsTheDmceFamily) {
  MethodParams params;
  RobotParams robot;
  for (const char* m : {"mcts", "dmce", "dmce-global", "dmce+ppi", "dmce+mh", "dmce+ppi+mh"}) {
    auto planner = MakePlanner(m, params, robot, 1);
    auto* mcts = dynamic_cast<MctsPlanner*>(planner.get());
    ASSERT_NE(mcts, nullptr) << m;
    EXPECT_EQ(planner->name(), m);
    const std::string name = m;
    EXPECT_EQ(mcts->ppi_params().enabled, name.find("ppi") != std::string::npos) << m;
    // PPI keeps DMCE's replay; MH keeps each source's freshest plan (the seed).
    const PeerPlanUse want = name == "mcts" ? PeerPlanUse::kNone
                             : name.find("mh") != std::string::npos ? PeerPlanUse::kFreshest
                                                                    : PeerPlanUse::kSampleBuffer;
    EXPECT_EQ(mcts->peer_plan_use(), want) << m;
  }
  params.mcts.peer_replay = "freshest";
  EXPECT_EQ(dynamic_cast<MctsPlanner*>(MakePlanner("dmce+ppi", params, robot, 1).get())->peer_plan_use(),
            PeerPlanUse::kFreshest);
  params.mcts.peer_replay = "sometimes";
  EXPECT_THROW(MakePlanner("dmce", params, robot, 0), std::invalid_argument);
  params.mcts.peer_replay = "";
  params.mcts.gamma = 1.5;
  EXPECT_THROW(MakePlanner("dmce", params, robot, 0), std::invalid_argument);
}

// ---------------------------------------------------------------- goal-level intent (dmce+gi)

GoalIntentParams Gi(const char* region = "disc", const char* yield = "always") {
  GoalIntentParams gi;
  gi.enabled = true;
  gi.region = region;
  gi.yield_rule = yield;
  return gi;
}

PeerPlan WithClaims(PeerPlan p, std::vector<Eigen::Vector2d> points, double radius_m) {
  p.has_intent = true;
  p.intent.points = std::move(points);
  p.intent.radius_m = radius_m;
  return p;
}

// A peer stands far east; its plan's replay covers only its own surroundings, but it
// claims the region between it and the robot. Plan replay alone leaves the choice
// unbiased; the claim steers the robot west. Under the "closer" yield rule the robot,
// nearer to the claimed points than the peer's plan passes, keeps them: no claim counts.
TEST(MctsPlanner, GoalIntentSteersAwayFromTheRegionAPeerClaimsBeyondItsPlan) {
  const std::vector<Eigen::Vector2d> claimed = {{35, 25}, {35, 17}, {35, 33}};
  int west_plan_only = 0, west_claimed = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    for (int with_intent = 0; with_intent < 2; ++with_intent) {
      Fixture f(/*blocks=*/false);
      f.rng = Rng(seed);
      PeerPlan peer = Plan(3, 9.5, {{47, 25}, {47.5, 26}});
      if (with_intent) peer = WithClaims(peer, claimed, 8.0);
      f.plans = {peer};
      MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kSampleBuffer, f.robot, 0, "dmce+gi", Gi());
      p.Think(f.Context(), 400);
      const Decision d = p.Decide(f.Context());
      ASSERT_TRUE(d.has_goal);
      (with_intent ? west_claimed : west_plan_only) += d.goal.x() < f.position.x() - 1.0;
      const auto diag = p.Diagnostics();
      if (with_intent) {
        EXPECT_EQ(diag.at("gi_claims_sum"), diag.at("iterations"));  // one claim in force in every rollout
        EXPECT_GT(diag.at("gi_claimed_area_sum_m2"), 0.0);
        // Claimed: unknown cells within 8 m of a point, none known to the robot.
        const std::vector<int> cells = p.ClaimedCells();
        ASSERT_FALSE(cells.empty());
        for (int c : cells) {
          EXPECT_FALSE(f.belief.IsKnown(c));
          double nearest = 1e9;
          for (const auto& q : claimed) nearest = std::min(nearest, (f.truth.geometry().CellCenter(c) - q).norm());
          EXPECT_LE(nearest, 8.0 + 1e-9);
        }
      } else {
        EXPECT_EQ(diag.at("gi_claims_sum"), 0.0);
      }
    }
  }
  EXPECT_LE(west_plan_only, 7) << "the peer's plan alone does not bias the choice";
  EXPECT_GE(west_claimed, 9) << "the claimed region does";

  Fixture f(/*blocks=*/false);
  f.plans = {WithClaims(Plan(3, 9.5, {{47, 25}, {47.5, 26}}), claimed, 8.0)};
  MctsPlanner closer(Params(), PpiParams{}, PeerPlanUse::kSampleBuffer, f.robot, 0, "dmce+gi", Gi("disc", "closer"));
  closer.Think(f.Context(), 50);
  EXPECT_TRUE(closer.ClaimedCells().empty()) << "the robot is nearer to every claimed point than the peer";
  // Stale intents (older than gi.fresh_s) count for nothing.
  f.plans = {WithClaims(Plan(3, 1.0, {{47, 25}, {47.5, 26}}), claimed, 8.0)};
  MctsPlanner stale(Params(), PpiParams{}, PeerPlanUse::kSampleBuffer, f.robot, 0, "dmce+gi", Gi());
  stale.Think(f.Context(), 50);
  EXPECT_TRUE(stale.ClaimedCells().empty());
  EXPECT_EQ(stale.Diagnostics().at("gi_claims_sum"), 0.0);
}

// Region "frontier": a claim takes the claimed frontier out of the fallback's (and the
// root's frontier actions') choice, and discounts no rollout gain.
TEST(MctsPlanner, AFrontierClaimTakesTheClaimedPocketOutOfTheFallback) {
  const Fixture f = TwoPockets();
  const GridGeometry& g = f.truth.geometry();
  const Eigen::Vector2i here = g.WorldToCell(f.position);
  const int west = here.x() - kWestPocketCells;
  const Eigen::Vector2d west_point = g.CellCenter(west + 2, here.y());  // a frontier cell of the pocket
  const auto goal_x = [&](bool claimed) {
    Fixture run = f;
    // The peer is far from both pockets: its plan's replay sees neither, only its claim counts.
    PeerPlan peer = Plan(1, run.time_s, {{5.25, 25.25}, {8.25, 25.25}});
    if (claimed) peer = WithClaims(peer, {west_point}, 8.0);
    run.plans = {peer};
    MctsPlanner p(Params(), PpiParams{}, PeerPlanUse::kFreshest, run.robot, 0, "dmce+gi+mh", Gi("frontier"));
    const Decision d = p.Decide(run.Context());
    EXPECT_EQ(p.Diagnostics().at("fallbacks"), 1.0);
    EXPECT_TRUE(p.ClaimedCells().empty()) << "region frontier claims no cells for the rollouts";
    EXPECT_TRUE(d.has_goal);
    return g.WorldToCell(d.goal).x();
  };
  EXPECT_LT(goal_x(false), here.x());  // unclaimed: the nearer, western pocket
  EXPECT_GT(goal_x(true), here.x());   // claimed by the peer: go east
}

// The robot's own intent: the frontier cluster(s) its plan heads into, thinned to half a
// radius apart; none unless the method shares intent.
TEST(MctsPlanner, TheOwnIntentIsTheFrontierThePlanEndsAt) {
  Fixture f(false);
  MctsPlanner gi(Params(), PpiParams{}, PeerPlanUse::kSampleBuffer, f.robot, 0, "dmce+gi", Gi());
  EXPECT_TRUE(gi.SharesIntent());
  const Decision d = gi.Decide(f.Context());
  ASSERT_TRUE(d.has_goal);
  const GoalIntent intent = gi.CurrentIntent();
  ASSERT_FALSE(intent.empty());
  EXPECT_EQ(intent.radius_m, f.robot.lidar.range_m);  // gi.claim_radius_m = 0: the lidar's range
  EXPECT_LE(intent.points.size(), 16u);
  const GridGeometry& g = f.belief.geometry();
  const std::vector<Eigen::Vector2d> plan = gi.CurrentPlan();
  ASSERT_FALSE(plan.empty());
  for (size_t i = 0; i < intent.points.size(); ++i) {
    const Eigen::Vector2i c = g.WorldToCell(intent.points[i]);
    const int index = g.Index(c.x(), c.y());
    EXPECT_EQ(f.belief.at(index), Cell::kFree) << "a frontier cell";
    for (size_t j = 0; j < i; ++j) EXPECT_GE((intent.points[i] - intent.points[j]).norm(), 0.5 * intent.radius_m - 1e-9);
  }
  // The nearest point lies within reach (the lidar's range) of the plan.
  double nearest = 1e9;
  for (const auto& q : intent.points) nearest = std::min(nearest, DistanceToPlan(plan, q));
  EXPECT_LE(nearest, f.robot.lidar.range_m + 1e-9);
  MctsPlanner plain(Params(), PpiParams{}, PeerPlanUse::kSampleBuffer, f.robot, 0, "dmce");
  EXPECT_FALSE(plain.SharesIntent());
  plain.Decide(f.Context());
  EXPECT_TRUE(plain.CurrentIntent().empty());
}

TEST(GoalIntent, ClaimProbabilityFollowsModeAndRelay) {
  GoalIntentParams gi = Gi();
  EXPECT_EQ(ClaimProbability(gi, 0), 1.0);
  EXPECT_EQ(ClaimProbability(gi, 2), 1.0);
  gi.relayed_weight = 0.0;
  EXPECT_EQ(ClaimProbability(gi, 1), 0.0);  // direct intents only
  gi.mode = "soft";
  gi.weight = 0.4;
  gi.relayed_weight = 0.5;
  EXPECT_DOUBLE_EQ(ClaimProbability(gi, 0), 0.4);
  EXPECT_DOUBLE_EQ(ClaimProbability(gi, 1), 0.2);
  gi.mode = "medium";
  EXPECT_THROW(gi.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace dexplore
