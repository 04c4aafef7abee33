"""The sweep directory: DIR/trials/<id>/, DIR/errors/<id>.txt and the lock that keeps one sweep per DIR.

A trial is written by renaming a finished temporary directory, so it is either
completely there or absent: a sweep killed at any point resumes by re-running.
Beside its result a trial keeps its identity (identity.json: code id, config
digest, map digests; config.toml: the effective config), which decides whether
a resumed sweep may reuse it (dexplore.study.identity).
"""
from __future__ import annotations

import json
import os
import shutil
import uuid
from pathlib import Path
from typing import Any, Dict, Optional

from .errors import DexploreError
from .io import fsync_dir, write_atomic

#: Per-trial files.
METRICS_FILE = "metrics.json"
TIMESERIES_FILE = "timeseries.csv"
RECORDING_FILE = "episode.mcap"
IDENTITY_FILE = "identity.json"
CONFIG_FILE = "config.toml"


class SweepDir:
    """DIR/sweep.json, DIR/trials/<id>/{metrics.json,timeseries.csv,identity.json,config.toml}, DIR/results.csv,
    DIR/errors/<id>.txt."""

    def __init__(self, root: "str | Path"):
        self.root = Path(root)
        self.trials = self.root / "trials"
        self.errors = self.root / "errors"

    def trial_dir(self, tid: str) -> Path:
        return self.trials / tid

    def finished(self, tid: str) -> Optional[Dict[str, Any]]:
        """The trial's metrics if it finished, else None."""
        path = self.trial_dir(tid) / METRICS_FILE
        try:
            metrics = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if metrics.get("trial_id") != tid or not (self.trial_dir(tid) / TIMESERIES_FILE).is_file():
            return None
        return metrics

    def identity(self, tid: str) -> Optional[Dict[str, Any]]:
        """The identity a finished trial was produced with (its identity.json), None if it has none."""
        try:
            doc = json.loads((self.trial_dir(tid) / IDENTITY_FILE).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return doc if isinstance(doc, dict) else None

    def config_text(self, tid: str) -> Optional[str]:
        """The effective config a finished trial ran with (its config.toml), None if it has none."""
        try:
            return (self.trial_dir(tid) / CONFIG_FILE).read_text(encoding="utf-8")
        except OSError:
            return None

    def prepare(self) -> None:
        self.trials.mkdir(parents=True, exist_ok=True)
        for stale in self.trials.glob(".tmp-*"):  # left by a killed sweep; we hold the lock
            shutil.rmtree(stale, ignore_errors=True)
        for tid_dir in self.trials.iterdir():
            if tid_dir.is_dir() and not tid_dir.name.startswith(".") and self.finished(tid_dir.name) is None:
                shutil.rmtree(tid_dir, ignore_errors=True)  # not ours (hand-edited); redo it

    def write_trial(self, tid: str, metrics_text: str, timeseries_text: str,
                    files: Optional[Dict[str, bytes]] = None, replace: bool = False) -> bool:
        """Publish a trial's files atomically (rename of a complete directory). False if it already exists.
        ``files``: more files (name -> bytes), e.g. the trial's recording. ``replace``: an existing
        (stale) result is replaced (killed between the two renames, the trial is absent: the next run redoes it)."""
        final = self.trial_dir(tid)
        if final.exists() and not replace:
            return False
        tmp = self.trials / f".tmp-{tid}-{uuid.uuid4().hex[:8]}"
        tmp.mkdir()
        try:
            contents = [(name, data) for name, data in sorted((files or {}).items())]
            contents += [(TIMESERIES_FILE, timeseries_text.encode("utf-8")), (METRICS_FILE, metrics_text.encode("utf-8"))]
            for name, data in contents:
                if "/" in name or name.startswith("."):
                    raise ValueError(f"trial file name {name!r} must be a plain name")
                with open(tmp / name, "wb") as f:
                    f.write(data)
                    f.flush()
                    os.fsync(f.fileno())
            if replace and final.exists():  # the stale result moves aside (.tmp-*: prepare() removes it)
                old = self.trials / f".tmp-{tid}-old-{uuid.uuid4().hex[:8]}"
                os.rename(final, old)
                os.rename(tmp, final)
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.rename(tmp, final)
        except OSError:
            shutil.rmtree(tmp, ignore_errors=True)
            if final.exists():
                return False
            raise
        fsync_dir(self.trials)
        err = self.errors / f"{tid}.txt"
        if err.exists():
            err.unlink()
        return True

    def write_error(self, tid: str, text: str) -> None:
        self.errors.mkdir(parents=True, exist_ok=True)
        write_atomic(self.errors / f"{tid}.txt", text)


class SweepLock:
    """An exclusive flock on DIR/.sweep.lock (released by the kernel if the process dies)."""

    def __init__(self, root: Path):
        self.path = root / ".sweep.lock"
        self.fd: Optional[int] = None

    def __enter__(self):
        import fcntl

        self.fd = os.open(str(self.path), os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self.fd)
            self.fd = None
            raise DexploreError(f"another sweep is running in {self.path.parent}; wait for it or use another --out")
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

