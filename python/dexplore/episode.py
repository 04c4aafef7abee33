"""Run one exploration episode from a config, and keep what it produced."""
from __future__ import annotations

import csv
import dataclasses
import json
import math
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Protocol, Sequence, Tuple

import numpy as np

from . import _core
from .config import EpisodeConfig, toml_value
from .errors import DexploreError
from .io import write_atomic
from .worlds import World, make_world

#: Keys every metrics.json has (see docs/design.md section 4 for the definitions).
METRIC_KEYS = (
    "method", "env", "robots", "seed", "duration_s", "t90_s", "t95_s", "coverage_final", "overlap", "overlap_t95",
    "overlap_mapped", "overlap_mapped_t95", "overlap_transit_share", "transit_share", "tail_s",
    "knowledge_mean", "knowledge_worst", "knowledge_gap", "map_error", "payload_kBps", "payload_kBps_per_robot", "relay_fraction",
    "relay_fraction_used", "wall_s", "sim_s",
)

#: Start positions are drawn from this stream of the seed, the same for every
#: method, so runs are seed-matched (same world, same starts).
_START_STREAM = 0x5747


class EpisodeObserver(Protocol):
    """Something that watches an episode as it runs (dexplore.viz: recordings, live views, animations)."""

    period_s: float
    """Simulated seconds between observations."""

    def begin(self, episode, config: EpisodeConfig, world: World) -> None: ...

    def observe(self, episode) -> None: ...

    def end(self, episode) -> None: ...


@dataclasses.dataclass
class EpisodeResult:
    """What an episode produced: metrics, time series and the final state."""

    config: EpisodeConfig
    world: World
    metrics: Dict[str, Any]
    times: np.ndarray
    """Sample times, seconds."""
    coverage: np.ndarray
    """Team coverage at each sample, fraction of the explorable set."""
    knowledge: np.ndarray
    """(samples, robots): each robot's known fraction of the explorable set."""
    trajectories: List[np.ndarray]
    """Per robot, sampled positions (n, 2), metres."""
    starts: np.ndarray
    """(robots, 2) start positions, metres."""
    plans: List[np.ndarray]
    """Per robot, its last shared plan (n, 2), metres (empty if the method shares none)."""
    team_map: np.ndarray
    """Union of all beliefs at the end (0 unknown, 1 free, 2 occupied), at the planning resolution."""
    explorable: np.ndarray
    """(height, width) explorable set (1 = explorable)."""
    snapshots: Dict[str, Any] = dataclasses.field(default_factory=dict)
    belief_resolution_m: float = 0.0
    """Cell size of team_map and of every belief map, metres (the planning resolution)."""
    estimated_trajectories: List[np.ndarray] = dataclasses.field(default_factory=list)
    """Per robot, its own pose estimates at the trajectory's times (n, 2), metres; empty unless the
    robot is realistic (EpisodeParams.realistic(): its odometry may drift from the truth)."""
    decisions: List[Dict[str, Any]] = dataclasses.field(default_factory=list)
    """Every planner decision with its reasons (MCTS methods): robot, time_s, kind, reason, gain_m2, goal."""
    episode_params: Any = None
    """The EpisodeParams the episode ran with (world defaults and the start-area rule applied)."""

    def save(self, out_dir: "str | Path") -> Path:
        """Write metrics.json, timeseries.csv and (MCTS methods) decisions.csv into out_dir.

        The picture is dexplore.plots.plot_episode(result, out_dir / "episode.png"): plots sit
        above episodes, so that drawing needs nothing of this module at run time."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        write_atomic(out / "metrics.json", json.dumps(self.metrics, indent=2, sort_keys=True) + "\n")
        rows = ["time_s,coverage," + ",".join(f"knowledge_r{i}" for i in range(self.knowledge.shape[1]))]
        for t, c, k in zip(self.times, self.coverage, self.knowledge):
            rows.append(f"{t:.3f},{c:.6f}," + ",".join(f"{v:.6f}" for v in k))
        write_atomic(out / "timeseries.csv", "\n".join(rows) + "\n")
        if self.decisions:
            lines = [_core.DECISIONS_CSV_HEADER]  # rows as C++ DecisionCsvRow writes them (dexplored)
            for d in self.decisions:
                lines.append(f"{d['robot']},{d['time_s']:.3f},{d['kind']},{d['reason']},{d['gain_m2']:.3f},"
                             f"{d['goal'][0]:.3f},{d['goal'][1]:.3f},{d['goal_distance_m']:.3f},"
                             f"{d['penalty_m2']:.3f},{d['best_gain_m2']:.3f},{d['best_penalty_m2']:.3f},"
                             f"{int(d['ppi_changed'])}")
            write_atomic(out / "decisions.csv", "\n".join(lines) + "\n")
        return out


def load_decisions_csv(path: "str | Path") -> List[Dict[str, Any]]:
    """The decisions of a decisions.csv (or of a dexplored decisions_csv file), as in EpisodeResult.decisions."""
    path = Path(path)
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if not rows or ",".join(rows[0]) != _core.DECISIONS_CSV_HEADER:
        raise DexploreError(f"{path}: not a decisions.csv (its first line must be {_core.DECISIONS_CSV_HEADER!r})")
    out = []
    for number, row in enumerate(rows[1:], start=2):
        try:
            (robot, time_s, kind, reason, gain, gx, gy, distance, penalty, best_gain, best_penalty,
             changed) = row
            out.append({"robot": int(robot), "time_s": float(time_s), "kind": kind, "reason": reason,
                        "gain_m2": float(gain), "goal": (float(gx), float(gy)), "goal_distance_m": float(distance),
                        "penalty_m2": float(penalty), "best_gain_m2": float(best_gain),
                        "best_penalty_m2": float(best_penalty), "ppi_changed": changed == "1"})
        except ValueError:
            raise DexploreError(f"{path} line {number}: expected 12 fields in the header's order, "
                                f"got {row!r}") from None
    return out


def build_episode(config: EpisodeConfig, world: Optional[World] = None, ports: Optional[list] = None,
                  policy: bool = True):
    """The C++ Episode for a config (and its World). Validates everything first.

    ``ports`` (one _core.AgentPort per robot) run the robots' agents elsewhere
    (``dexplore swarm --lockstep``); by default they run in this process.
    ``policy=False``: marvel robots load no policy (the RL environment steers them)."""
    config.validate()
    if world is None:
        world = make_world(config.env, seed=config.seed, resolution_m=config.resolution_m,
                           height_band_m=config.height_band_m, size_m=config.world_size_m)
    episode_params, method_params = config.lower(world.kind, world.defaults)
    if _core.method_traits(config.method).planner == _core.PlannerKind.MARVEL:
        marvel = method_params.marvel
        if not policy:
            marvel.weights = ""
        else:
            from .policy_file import load_policy

            load_policy(marvel.weights or None)  # a clear one-line error before the episode starts
        method_params.marvel = marvel
    centre = config.start if config.start is not None else world.default_start
    if not world.truth.geometry.contains(np.asarray(centre, dtype=float)):
        raise DexploreError(f"start {centre[0]:g},{centre[1]:g} lies outside the map; pick a point inside it")
    if config.start is not None:  # a start the user chose is used as given, not quietly moved
        ix, iy = world.truth.geometry.world_to_cell(np.asarray(centre, dtype=float))
        if world.truth.cells()[iy, ix] != 1:
            raise DexploreError(f"start {centre[0]:g},{centre[1]:g} lies in an obstacle (not a free cell of the map); "
                                "pick a free point: the robots start around it")
    if "start_area_m" not in config.params.get("episode", {}):
        episode_params.start_area_m = start_area_for(config.robots, episode_params.robot.diameter_m,
                                                     episode_params.start_area_m)
    try:
        starts = _core.sample_starts(world.truth, np.asarray(centre, dtype=float), episode_params.start_area_m,
                                     config.robots, episode_params.robot.diameter_m,
                                     (config.seed * 1_000_003 + _START_STREAM) & 0xFFFFFFFFFFFFFFFF)
        episode = _core.make_episode(world.truth, starts, episode_params, config.method, method_params,
                                     config.seed, ports or [])
    except ValueError as err:
        raise DexploreError(str(err)) from None
    if config.relay_policy is not None and not ports:  # remote agents take their policy from their config
        from .relay import install_relay_policy

        install_relay_policy(episode, config.relay_policy)
    return episode, world


def effective_config_text(config: EpisodeConfig, world: Optional[World] = None, episode_params=None) -> str:
    """The config as the episode would run it: its top-level fields, then every parameter of the
    C++ table with world defaults and the start-area rule applied. `EpisodeConfig.load` reads it
    back to the same episode, and dexplored reads it as a robot's config (the world's groups left out).

    ``world`` and ``episode_params`` (an EpisodeResult's) are those of an episode that ran; without
    them the episode is built here."""
    if world is None or episode_params is None:
        episode, world = build_episode(config)
        episode_params = episode.params
    _, method_params = config.lower(world.kind, world.defaults)
    params = _core.RunParams()
    params.episode, params.method = episode_params, method_params
    if isinstance(config.relay_policy, str):  # a robot reads the policy's name from [gossip]
        try:
            params.set("gossip.relay_policy", config.relay_policy)
        except ValueError as err:
            raise DexploreError(f"relay_policy: {err}") from None
    top = {k: v for k, v in config.to_dict().items() if not isinstance(v, dict)}
    note = ""
    if config.relay_policy is not None and not isinstance(config.relay_policy, str):
        note = f"# relay_policy: {top.pop('relay_policy')}, a Python object, cannot be written to a file\n"
    return note + "".join(f"{k} = {toml_value(v)}\n" for k, v in top.items()) + params.to_text()


def start_area_for(robots: int, diameter_m: float, default_m: float) -> float:
    """The default start area's side, metres: the world's default, or, for larger teams, a square
    with (2 x diameter)^2 per robot (random placement at least a diameter apart needs about
    that much), whichever is larger. episode.start_area_m, when set, is used as it is."""
    return max(default_m, 2.0 * diameter_m * math.sqrt(robots))


def run_episode(config: EpisodeConfig, world: Optional[World] = None,
                progress: Optional[Callable[[float, float], None]] = None,
                snapshot_at: Optional[Dict[str, Tuple[float, Callable[[Any], Any]]]] = None,
                chunk_s: float = 10.0, observers: Sequence["EpisodeObserver"] = ()) -> EpisodeResult:
    """Run an episode to its end and return its result.

    ``progress(sim_time_s, coverage)`` is called every ``chunk_s`` simulated
    seconds. ``snapshot_at`` maps names to (time_s, callable): the callable gets
    the live C++ episode once sim time reaches time_s (or at the end, if the
    episode stops earlier); its return value lands in ``result.snapshots[name]``.
    ``observers`` (recordings, live views, animations) see the live episode at
    the start, every ``period_s`` simulated seconds, and at the end.
    """
    wall0 = time.perf_counter()
    episode, world = build_episode(config, world)
    pending = sorted(((float(t), key, fn) for key, (t, fn) in (snapshot_at or {}).items()),
                     key=lambda item: (item[0], item[1]))
    snapshots: Dict[str, Any] = {}
    core_s = 0.0
    for obs in observers:
        obs.begin(episode, config, world)
    next_observe = [0.0 for _ in observers]
    next_progress = chunk_s
    while not episode.done:
        target = min([next_progress] + [t for t in next_observe])
        target = max(target, episode.time_s + episode.params.dt_s)
        if pending and pending[0][0] < target:
            target = max(pending[0][0], episode.time_s + episode.params.dt_s)
        t0 = time.perf_counter()
        episode.run_until(target)
        core_s += time.perf_counter() - t0
        while pending and episode.time_s + 1e-9 >= pending[0][0]:
            _, key, fn = pending.pop(0)
            snapshots[key] = fn(episode)
        for k, obs in enumerate(observers):
            if episode.time_s + 1e-9 >= next_observe[k]:
                obs.observe(episode)
                next_observe[k] = episode.time_s + obs.period_s
        if episode.time_s + 1e-9 >= next_progress or episode.done:
            if progress is not None:
                progress(episode.time_s, episode.coverage_series[-1])
            next_progress = episode.time_s + chunk_s
    for _, key, fn in pending:  # the episode stopped before these times
        snapshots[key] = fn(episode)
    for obs in observers:
        obs.end(episode)
    result = collect(config, world, episode, time.perf_counter() - wall0, core_s)
    result.snapshots = snapshots
    return result


def collect(config: EpisodeConfig, world: World, episode, wall_s: float, core_s: float) -> EpisodeResult:
    raw = episode.metrics()
    n = episode.num_robots
    metrics: Dict[str, Any] = {
        "method": config.method,
        "env": config.env,
        "robots": config.robots,
        "seed": config.seed,
        "duration_s": float(config.duration_s),
        "t90_s": raw["t90_s"] if raw["t90_s"] >= 0 else None,
        "t95_s": raw["t95_s"] if raw["t95_s"] >= 0 else None,
        "coverage_final": raw["coverage_final"],
        "overlap_t95": raw["overlap_t95"] if raw["overlap_t95"] >= 0 else None,
        "tail_s": raw["tail_s"] if raw["tail_s"] >= 0 else None,
        "overlap": raw["overlap"],
        # The seed's lifetime overlap: a cell counts for a robot only when its own scan made
        # it known in its own belief (None if robots run in other processes).
        "overlap_mapped": raw["overlap_mapped"] if raw["overlap_mapped"] >= 0 else None,
        "overlap_mapped_t95": raw["overlap_mapped_t95"] if raw["overlap_mapped_t95"] >= 0 else None,
        # Where the overlap is: of the cells two or more robots observed, the share in passages
        # narrower than 3 m (transit: corridors, doors, junctions); and that share of the world.
        "overlap_transit_share": raw["overlap_transit_share"],
        "transit_share": raw["transit_share"],
        "knowledge_mean": raw["knowledge_mean"],
        "knowledge_worst": raw["knowledge_worst"],
        "knowledge_gap": raw["knowledge_gap"],
        # Map quality: of the cells each robot's belief knows, the fraction that is wrong (mean over robots).
        "map_error": raw["map_error"],
        "payload_kBps": raw["payload_kBps"],
        "payload_kBps_per_robot": raw["payload_kBps_per_robot"],
        "relay_fraction": raw["relay_fraction"],
        # The seed's relay share: of the source plans in use when planning, those that came through relays.
        "relay_fraction_used": raw["relay_fraction_used"],
        "sim_s": raw["sim_s"],
        "wall_s": wall_s,
        "python_share": max(0.0, 1.0 - core_s / wall_s) if wall_s > 0 else 0.0,
        "explorable_cells": int(raw["explorable_cells"]),
        "distance_mean_m": raw["distance_mean_m"],
        "idle_fraction": raw["idle_fraction"],
        "decisions": int(raw["decisions"]),
        "plan_messages": int(raw["plan_messages"]),
        "plan_bytes": int(raw["plan_bytes"]),
        "plans_accepted": int(raw["plans_accepted"]),
        "plans_relayed": int(raw["plans_relayed"]),
        "plans_rejected": int(raw["plans_rejected"]),
        # Authenticated gossip (gossip.authenticate): radio messages rejected as not sealed,
        # sealed with a wrong key, or replayed; zero when authentication is off.
        "auth_unauthenticated": int(raw["auth_unauthenticated"]),
        "auth_wrong_key": int(raw["auth_wrong_key"]),
        "auth_replayed": int(raw["auth_replayed"]),
    }
    metrics.update(planner_diagnostics(raw))
    # Every planner counter, summed over robots (method-specific, e.g. rrt_*, mmpf_*).
    metrics["planner_counters"] = {k[len("diag_"):]: v for k, v in sorted(raw.items()) if k.startswith("diag_")}
    metrics["world_source"] = world.source
    if _core.method_traits(config.method).planner == _core.PlannerKind.MARVEL:
        from .policy_file import effective_policy_path, policy_digest

        metrics["marvel_policy"] = policy_digest(effective_policy_path(config))
    metrics["config"] = config.to_dict()
    metrics["version"] = _core.__version__
    times = np.asarray(episode.sample_times, dtype=float)
    knowledge = np.asarray(episode.knowledge_series, dtype=float).T.reshape(len(times), n)
    return EpisodeResult(
        config=config,
        world=world,
        metrics=metrics,
        times=times,
        coverage=np.asarray(episode.coverage_series, dtype=float),
        knowledge=knowledge,
        trajectories=[np.vstack([episode.trajectory(i), episode.position(i)[None, :]]) for i in range(n)],
        estimated_trajectories=[
            np.vstack([episode.estimated_trajectory(i), episode.estimated_position(i)[None, :]])
            if episode.params.realistic() else np.zeros((0, 2)) for i in range(n)],
        starts=np.asarray([episode.start(i) for i in range(n)], dtype=float),
        plans=[last_shared_plan(episode, i) for i in range(n)],
        team_map=episode.team_map().cells(),
        belief_resolution_m=episode.belief_geometry.resolution,
        decisions=[{"robot": i, "time_s": r.time_s, "kind": r.kind, "reason": r.reason, "gain_m2": r.gain_m2,
                    "goal": (float(r.goal[0]), float(r.goal[1])), "goal_distance_m": r.goal_distance_m,
                    "penalty_m2": r.penalty_m2, "best_gain_m2": r.best_gain_m2,
                    "best_penalty_m2": r.best_penalty_m2, "ppi_changed": bool(r.ppi_changed)}
                   for i in range(n) for r in episode.decision_log(i)],
        explorable=episode.explorable(),
        episode_params=_own_copy(episode.params),
    )


def _own_copy(episode_params):
    """EpisodeParams held apart from the Episode (the bound property refers into it and would keep a
    finished episode, maps and all, alive as long as its result)."""
    holder = _core.RunParams()
    holder.episode = episode_params
    return holder.episode


def last_shared_plan(episode, robot: int) -> np.ndarray:
    """The plan the robot would publish now, else the one it last decided on (empty if it shares none)."""
    plan = episode.current_plan(robot)
    return plan if len(plan) else episode.last_plan(robot)


def planner_diagnostics(raw: Dict[str, float]) -> Dict[str, Any]:
    """docs/design.md section 4 diagnostics from the planners' summed counters."""
    def ratio(num: str, den: str) -> float:
        d = raw.get("diag_" + den, 0.0)
        return raw.get("diag_" + num, 0.0) / d if d > 0 else 0.0

    iterations = raw.get("diag_iterations", 0.0)
    decisions = raw.get("decisions", 0.0)
    goal_intent = {}
    if "diag_gi_claims_sum" in raw:  # goal-intent methods only
        goal_intent = {"gi_claims_mean": ratio("gi_claims_sum", "iterations"),
                       "gi_claimed_area_mean_m2": ratio("gi_claimed_area_sum_m2", "iterations"),
                       "gi_frontier_skips": int(raw.get("diag_gi_frontier_skips", 0.0))}
    return {
        "mcts_iterations": int(iterations),
        "mcts_iterations_per_decision": iterations / decisions if decisions > 0 and iterations > 0 else 0.0,
        "fresh_peer_plans_mean": ratio("fresh_peer_plans_sum", "iterations"),
        "ppi_changed_fraction": ratio("ppi_changed_decisions", "decisions"),
        "ppi_exposure_mean": ratio("ppi_exposure_sum", "ppi_rollouts"),
        "ppi_nonzero_fraction": ratio("ppi_nonzero_rollouts", "ppi_rollouts"),
        # Why MCTS decisions went the way they did (docs/planner-investigation.md).
        "fallback_fraction": ratio("fallbacks", "decisions"),
        "frontier_action_fraction": ratio("decisions_frontier", "decisions"),
        "goals_unreachable": int(raw.get("diag_goals_unreachable", 0.0)),
        **goal_intent,
    }
