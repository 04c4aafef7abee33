"""Running a sweep: every unfinished trial on a process pool or a Dask cluster, with a progress bar.

Trials run anywhere (a pool process, a Dask worker); their files come back here
and only this process writes the sweep directory, under its lock.
"""
from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional

from ..config import EpisodeConfig
from ..episode import run_episode
from ..errors import DexploreError
from ..sweep_dir import CONFIG_FILE, IDENTITY_FILE, METRICS_FILE, RECORDING_FILE, TIMESERIES_FILE, SweepDir, SweepLock
from ..sweep_results import Trial, write_manifest, write_results
from .identity import changed_keys, changed_maps, redone_summary, stale_reasons, trial_identities
from .spec import SweepSpec, load_sweep


# ---------------------------------------------------------------------------
# Running one trial (on a pool process or a Dask worker)
# ---------------------------------------------------------------------------
def execute_trial(trial_id: str, config: Dict[str, Any], record: bool = False) -> Dict[str, Any]:
    """Run one trial; return its files' contents (the caller writes them). Never raises.

    ``record``: also a Foxglove recording, returned as ``files[RECORDING_FILE]`` (bytes)."""
    try:
        from .. import _core

        _core.set_episode_threads(1)  # the sweep's processes already fill the cores
        cfg = EpisodeConfig.from_dict(copy.deepcopy(config), source=f"trial {trial_id}")
        files: Dict[str, bytes] = {}
        with tempfile.TemporaryDirectory(prefix="dexplore-trial-") as tmp:
            observers = []
            if record:
                from ..viz.record import EpisodeRecorder

                observers.append(EpisodeRecorder(Path(tmp) / RECORDING_FILE))
            result = run_episode(cfg, observers=observers)
            result.save(tmp)
            metrics = json.loads((Path(tmp) / METRICS_FILE).read_text(encoding="utf-8"))
            timeseries = (Path(tmp) / TIMESERIES_FILE).read_text(encoding="utf-8")
            if record:
                files[RECORDING_FILE] = (Path(tmp) / RECORDING_FILE).read_bytes()
        metrics["trial_id"] = trial_id
        return {"id": trial_id, "metrics": json.dumps(metrics, indent=2, sort_keys=True) + "\n",
                "timeseries": timeseries, "files": files, "wall_s": float(metrics.get("wall_s", 0.0))}
    except BaseException as err:  # noqa: BLE001 - reported per trial, the sweep goes on
        if isinstance(err, KeyboardInterrupt):
            raise
        return {"id": trial_id, "error": f"{type(err).__name__}: {err}",
                "traceback": traceback.format_exc()}


# ---------------------------------------------------------------------------
# Progress
# ---------------------------------------------------------------------------
def _clock(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """A progress bar with ETA on a stream (stderr): redrawn in place on a terminal, lines otherwise."""

    def __init__(self, total: int, already: int, stream=None, enabled: bool = True, width: int = 28):
        self.total = total
        self.already = already
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.start = time.monotonic()
        self.done = 0
        self.failed = 0
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_draw = -1e9
        self._last_pct = -100.0

    def line(self) -> str:
        finished = self.already + self.done + self.failed
        frac = finished / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        elapsed = time.monotonic() - self.start
        ran = self.done + self.failed
        remaining = self.total - finished
        eta = elapsed / ran * remaining if ran else (0.0 if remaining == 0 else float("nan"))
        text = (f"[{'#' * fill}{'.' * (self.width - fill)}] {finished}/{self.total} {100 * frac:5.1f}%  "
                f"elapsed {_clock(elapsed)}  ETA {_clock(eta)}")
        if self.failed:
            text += f"  ({self.failed} failed)"
        return text

    def update(self, ok: bool = True) -> None:
        if ok:
            self.done += 1
        else:
            self.failed += 1
        self.draw()

    def draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        finished = self.already + self.done + self.failed
        pct = 100.0 * finished / self.total if self.total else 100.0
        last = finished >= self.total
        if self.tty:
            if force or last or now - self._last_draw >= 0.2:
                print("\r" + self.line(), end="\n" if last else "", file=self.stream, flush=True)
                self._last_draw = now
        elif force or last or pct - self._last_pct >= 10.0 or now - self._last_draw >= 30.0:
            print(self.line(), file=self.stream, flush=True)
            self._last_draw = now
            self._last_pct = pct

    def close(self) -> None:
        if self.enabled and self.tty and self.already + self.done + self.failed < self.total:
            print(file=self.stream, flush=True)


# ---------------------------------------------------------------------------
# Running a sweep
# ---------------------------------------------------------------------------
@dataclasses.dataclass
class SweepOutcome:
    """What run_sweep did."""

    out: Path
    trials: List[Trial]
    ran: List[str]
    """Ids of trials run (and written) by this call."""
    skipped: List[str]
    """Ids already finished before this call (with the identity they have now: reused)."""
    failed: Dict[str, str]
    """Id -> one-line error, for trials that raised (DIR/errors/<id>.txt has the traceback)."""
    elapsed_s: float
    wall_s: List[float]
    """Per-trial wall time, seconds, of every finished trial of the sweep."""
    results: Path
    redone: Dict[str, List[str]] = dataclasses.field(default_factory=dict)
    """Id -> why, for finished trials run again because their identity changed ("code changed",
    "config changed", "map changed", "no identity recorded"); see dexplore.study.identity."""
    redone_text: str = ""
    """The one-line account of ``redone`` ("sweep: 12 of 40 trials redone: code changed (8), ..."), or ""."""

    def wall_summary(self) -> Dict[str, float]:
        import numpy as np

        if not self.wall_s:
            return {}
        w = np.asarray(self.wall_s, dtype=float)
        return {"min": float(w.min()), "median": float(np.median(w)), "p90": float(np.percentile(w, 90)),
                "max": float(w.max()), "sum": float(w.sum())}


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover
        return max(1, os.cpu_count() or 1)


def run_sweep(spec: "SweepSpec | str | Path", out: "str | Path", workers: Optional[int] = None,
              scheduler: Optional[str] = None, executor=None, progress: bool = True, stream=None,
              trials: Optional[List[Trial]] = None, connect_timeout_s: float = 30.0,
              on_result: Optional[Callable[[str, Dict[str, Any]], None]] = None,
              record: bool = False) -> SweepOutcome:
    """Run every unfinished trial of a sweep; write DIR/trials/<id>/, DIR/sweep.json and DIR/results.csv.

    ``workers``: local processes (default: the usable cores). ``scheduler``: a Dask
    scheduler address ("tcp://host:8786"); trials then run on its workers (which
    need dexplore installed; they return results to this process, which writes
    them, so no shared filesystem is needed). ``executor``: any
    concurrent.futures.Executor to use instead. Safe to interrupt at any point:
    re-running resumes, reusing a finished trial only if its identity (code id,
    full effective config, map file contents; dexplore.study.identity) is
    unchanged. ``on_result(trial_id, metrics)`` is called after each trial is written. ``record``: each trial run now also leaves a Foxglove
    recording, DIR/trials/<id>/episode.mcap (trials already finished are kept as they are).
    """
    import concurrent.futures as cf

    if not isinstance(spec, SweepSpec):
        spec = load_sweep(spec)
    if trials is None:
        trials = spec.expand()
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise DexploreError(f"--workers must be a positive integer, got {workers!r}")
    stream = stream if stream is not None else sys.stderr
    t0 = time.monotonic()
    client = None
    if executor is None and scheduler:
        executor, client = _dask_executor(scheduler, connect_timeout_s)  # before touching DIR
    sdir = SweepDir(out)
    own = None
    ran: List[str] = []
    failed: Dict[str, str] = {}
    done: Dict[str, Dict[str, Any]] = {}
    redone: Dict[str, List[str]] = {}
    redone_text = ""
    try:
        sdir.root.mkdir(parents=True, exist_ok=True)
        with SweepLock(sdir.root):
            sdir.prepare()
            write_manifest(sdir.root, spec.to_dict(), trials)
            identities = trial_identities(trials)
            details: Dict[str, set] = {"config changed": set(), "map changed": set()}
            for t in trials:
                m = sdir.finished(t.id)
                if m is None:
                    continue
                stored, now = sdir.identity(t.id), identities[t.id]
                reasons = stale_reasons(stored, now)
                if not reasons:
                    done[t.id] = m
                    continue
                redone[t.id] = reasons  # stays on disk until its new result replaces it
                if now is not None and "config changed" in reasons:
                    details["config changed"].update(changed_keys(sdir.config_text(t.id), now.config_text))
                if now is not None and "map changed" in reasons:
                    details["map changed"].update(changed_maps(stored, now))
            skipped = list(done)
            if redone:
                redone_text = redone_summary(len(trials), redone, {k: sorted(v) for k, v in details.items()})
                if progress:
                    print(redone_text, file=stream, flush=True)
            pending = sorted((t for t in trials if t.id not in done), key=lambda t: -t.cost())
            n_workers = min(workers or default_workers(), max(1, len(pending)))
            bar = Progress(len(trials), len(skipped), stream=stream, enabled=progress)
            if progress:
                where = (f"Dask scheduler {scheduler}" if scheduler and client is not None else
                         "the given executor" if executor is not None else f"{n_workers} local processes")
                print(f"sweep '{spec.name}': {len(trials)} trials, {len(skipped)} already done, "
                      f"{len(pending)} to run{f' ({len(redone)} redone)' if redone else ''} on {where} "
                      f"-> {sdir.root}", file=stream, flush=True)
                bar.draw(force=True)
            if pending and executor is None:
                import multiprocessing as mp

                executor = own = cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=mp.get_context("spawn"))
            last_table = time.monotonic()
            try:
                if record:
                    from ..viz import require

                    require("foxglove", "--record")  # here, not once per trial on the workers
                futures = {executor.submit(execute_trial, t.id, t.config, record): t for t in pending}
                for fut in cf.as_completed(futures):
                    t = futures[fut]
                    try:
                        res = fut.result()
                    except Exception as err:  # noqa: BLE001 - a dead worker, a lost Dask connection, ...
                        res = {"id": t.id, "error": f"{type(err).__name__}: {err}",
                               "traceback": traceback.format_exc()}
                    if "error" in res:
                        failed[t.id] = res["error"]
                        sdir.write_error(t.id, f"{json.dumps(t.config)}\n{res.get('traceback', res['error'])}")
                        bar.update(ok=False)
                        continue
                    files = dict(res.get("files") or {})
                    identity = identities.get(t.id)
                    if identity is not None:  # written here, not on the worker: the identity is this process's
                        files[IDENTITY_FILE] = identity.to_json().encode("utf-8")
                        files[CONFIG_FILE] = identity.config_text.encode("utf-8")
                    sdir.write_trial(t.id, res["metrics"], res["timeseries"], files, replace=t.id in redone)
                    done[t.id] = json.loads(res["metrics"])
                    ran.append(t.id)
                    if on_result is not None:
                        on_result(t.id, done[t.id])
                    bar.update(ok=True)
                    if time.monotonic() - last_table > 10.0:
                        write_results(sdir.root, trials, done)
                        last_table = time.monotonic()
            except BaseException:
                write_results(sdir.root, trials, done)  # what finished stays in the table; re-run to resume
                bar.close()
                if own is not None:
                    own.shutdown(wait=False, cancel_futures=True)
                    own = None
                raise
            results = write_results(sdir.root, trials, done)
    finally:
        if own is not None:
            own.shutdown(wait=True)
        if client is not None:
            client.close()
    outcome = SweepOutcome(out=sdir.root, trials=trials, ran=ran, skipped=skipped, failed=failed,
                           elapsed_s=time.monotonic() - t0,
                           wall_s=[float(done[t.id].get("wall_s", 0.0)) for t in trials if t.id in done],
                           results=results, redone=redone, redone_text=redone_text)
    if progress:
        print(summary_text(spec.name, outcome), file=stream, flush=True)
    return outcome


def summary_text(name: str, outcome: SweepOutcome) -> str:
    lines = [f"sweep '{name}': {len(outcome.trials)} trials: {len(outcome.ran)} run now, "
             f"{len(outcome.skipped)} already done, {len(outcome.failed)} failed; "
             f"{outcome.elapsed_s:.1f} s elapsed -> {outcome.results}"]
    if outcome.redone_text:
        lines.append(outcome.redone_text)
    w = outcome.wall_summary()
    if w:
        lines.append(f"per-trial wall time over {len(outcome.wall_s)} finished trials, s: min {w['min']:.2f}  "
                     f"median {w['median']:.2f}  p90 {w['p90']:.2f}  max {w['max']:.2f}  (sum {w['sum']:.1f})")
    for tid, err in list(outcome.failed.items())[:5]:
        lines.append(f"failed {tid}: {err.splitlines()[0] if err else ''}")
    if len(outcome.failed) > 5:
        lines.append(f"... and {len(outcome.failed) - 5} more; see {outcome.out / 'errors'}")
    return "\n".join(lines)


def _dask_executor(address: str, timeout_s: float = 30.0):
    try:
        from distributed import Client
    except ImportError:
        raise DexploreError("--scheduler needs Dask distributed: pip install 'dexplore[cluster]' "
                            "(or 'dask[distributed]')") from None
    try:
        client = Client(address, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError, ValueError) as err:
        first = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise DexploreError(f"cannot reach the Dask scheduler at {address} ({first}); start one with "
                            f"`dask scheduler` and workers with `dask worker ADDRESS`") from None
    return client.get_executor(pure=False), client

