"""Goal-level intent (dmce+gi, dmce+gi+mh): plans travel as plan_intent_t with the
frontier region their source will explore next, receivers hold the intent, and the
episode stays deterministic. The planner's rules are tested in C++
(tests/cpp/planners/mcts_planner_test.cc, tests/cpp/intent/goal_intent_test.cc)."""
import numpy as np
import pytest

import dexplore
from dexplore import _core, msgs
from dexplore.episode import build_episode


def config(method="dmce+gi", **kw):
    base = dict(env="forest", robots=3, method=method, seed=2, duration_s=60.0)
    base.update(kw)
    return dexplore.EpisodeConfig(**base)


def strip_wall(metrics):
    return {k: v for k, v in metrics.items() if k not in ("wall_s", "python_share")}


def test_the_goal_intent_methods_are_dmce_with_intent():
    for method, replay in (("dmce+gi", _core.PeerPlanUse.SAMPLE_BUFFER), ("dmce+gi+mh", _core.PeerPlanUse.FRESHEST)):
        t = _core.method_traits(method)
        assert t.goal_intent and t.shares_plans and t.peer_plans == replay
        assert t.planner == _core.PlannerKind.MCTS and not t.ppi
    assert not any(_core.method_traits(m).goal_intent for m in _core.method_names() if "+gi" not in m)
    assert "gi" in _core.method_param_groups()


def test_robots_send_and_hold_intents_and_the_episode_is_deterministic():
    episode, _ = build_episode(config())
    held_with_intent, own_intents = 0, 0
    for _ in range(40):
        episode.run_until(episode.time_s + 1.0)
        for i in range(3):
            intent = _core.goal_intent(episode, i)
            if not intent.empty():
                own_intents += 1
                assert intent.radius_m == pytest.approx(8.0)  # the default lidar's range
                assert 1 <= len(intent.points) <= 16
            for p in episode.peer_plans(i):
                assert p.has_intent, "every plan of a goal-intent team travels as a plan_intent_t"
                held_with_intent += not p.intent.empty()
    assert own_intents > 20 and held_with_intent > 20
    a = dexplore.run_episode(config())
    b = dexplore.run_episode(config())
    assert strip_wall(a.metrics) == strip_wall(b.metrics)
    assert a.metrics["plan_messages"] > 0
    # The true encoding is measured: each copy is at least the plan_intent_t header.
    assert a.metrics["plan_bytes"] >= a.metrics["plan_messages"] * _core.encoded_plan_intent_size(1, 0)
    # Claims were in force: by default (gi.region = "frontier") claimed frontier cells were struck from
    # the robots' choices; with disc claims, claimed cells counted as seen in their rollouts. A method
    # without intent reports none.
    assert a.metrics["gi_claims_mean"] > 0 and a.metrics["gi_frontier_skips"] > 0
    disc = config()
    disc.set("gi.region", "disc")
    d = dexplore.run_episode(disc).metrics
    assert d["gi_claims_mean"] > 0 and d["gi_claimed_area_mean_m2"] > 0 and d["gi_frontier_skips"] == 0
    assert "gi_claims_mean" not in dexplore.run_episode(config("dmce")).metrics


def test_the_codec_reads_both_plan_types_and_rejects_bad_intents():
    plan = _core.PeerPlan()
    plan.source_id = plan.sender_id = 1
    plan.sequence = 3
    plan.waypoints = np.array([[1.0, 2.0], [3.0, 4.0]])
    old = _core.encode_plan(plan, 0.0)
    assert isinstance(msgs.decode_plan(old), msgs.plan_t)
    plan.has_intent = True
    intent = _core.GoalIntent()
    intent.points = np.array([[5.0, 5.0], [6.0, 5.5]])
    intent.radius_m = 4.0
    plan.intent = intent
    new = _core.encode_plan(plan, 0.0)
    assert len(new) == _core.encoded_plan_intent_size(2, 2)
    decoded = msgs.decode_plan(new)
    assert isinstance(decoded, msgs.plan_intent_t) and decoded.num_claims == 2
    assert decoded.claim_radius_m == pytest.approx(4.0)
    reason, got = _core.decode_plan(new, 3, 1.0)
    assert reason == "none" and got.has_intent and got.intent == intent
    reason, got = _core.decode_plan(old, 3, 1.0)
    assert reason == "none" and not got.has_intent
    decoded.claim_radius_m = float("nan")
    assert _core.decode_plan(decoded.encode(), 3, 1.0)[0] == "non_finite"
    with pytest.raises(ValueError):
        msgs.decode_plan(b"\x00" * 60)


def test_the_recording_scene_carries_the_intent():
    from dexplore.viz.from_episode import EpisodeSampler

    episode, _ = build_episode(config("dmce+gi+mh"))
    sampler = EpisodeSampler(episode)
    frames = []
    for t in range(5, 45, 5):  # robots hold peers' plans only while in range: look at several moments
        episode.run_until(float(t))
        frames.append(sampler.frame(full=True))
    intents = [p for f in frames for p in f.own_plans.values() if p.intent is not None and len(p.intent)]
    assert intents and all(p.intent_radius_m > 0 for p in intents)
    held = [p for f in frames for plans in f.held_plans.values() for p in plans]
    assert held and all(p.intent is not None for p in held)


def test_transit_cells_are_the_narrow_passages_not_the_rooms():
    # Two 10 m x 10 m rooms joined by a 2 m wide, 6 m long corridor (0.25 m cells; 1 free, 2 occupied).
    res = 0.25
    cells = np.full((48, 112), 2, np.uint8)
    cells[4:44, 4:44] = 1  # room A: x 1-11 m
    cells[4:44, 68:108] = 1  # room B: x 17-27 m
    cells[20:28, 44:68] = 1  # corridor: y 5-7 m
    transit = _core.transit_cells(_core.OccupancyGrid(cells, res), 3.0)
    assert transit.shape == cells.shape and transit.dtype == np.uint8
    assert transit[20:28, 48:64].all()  # the corridor, away from its mouths
    assert not transit[10:38, 10:38].any() and not transit[10:38, 74:102].any()  # the rooms' insides
    assert not transit[cells == 2].any()  # walls are never transit
    # A 1.5 m passage width leaves the 2 m corridor out: a 1.5 m disc fits in it.
    assert not _core.transit_cells(_core.OccupancyGrid(cells, res), 1.5)[20:28, 48:64].any()
    with pytest.raises(ValueError, match="passage_width_m"):
        _core.transit_cells(_core.OccupancyGrid(cells, res), 0.0)


@pytest.mark.parametrize("region", ["disc", "frontier"])
def test_the_claims_a_robot_counts_are_unknown_cells_or_its_own_frontier_cells(region):
    cfg = config("dmce+gi+mh", robots=5, duration_s=40.0)
    cfg.set("gi.region", region)
    episode, _ = build_episode(cfg)
    cells_seen, frontier_seen = 0, 0
    while not episode.done:
        episode.run_until(episode.time_s + 2.0)
        for i in range(episode.num_robots):
            belief = episode.belief(i)
            claimed = np.asarray(_core.claimed_cells(episode, i), dtype=int)
            struck = np.asarray(_core.claimed_frontier_cells(episode, i), dtype=int)
            cells_seen += claimed.size
            frontier_seen += struck.size
            # Struck cells are frontier cells of the robot's belief (and only frontier bidding strikes any).
            assert set(struck.tolist()) <= set(_core.find_frontier_cells(belief))
            if region == "disc":
                assert struck.size == 0
            else:
                assert claimed.size == 0  # frontier bidding discounts no cell in the rollouts
    assert (cells_seen if region == "disc" else frontier_seen) > 0
