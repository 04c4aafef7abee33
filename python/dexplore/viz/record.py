"""``dexplore run --record FILE.mcap``: an episode as a Foxglove recording.

The file is written as FILE.mcap.part and renamed when complete, so an old
recording at FILE.mcap survives until the new one is whole. MCAP chunks
(zstd) are flushed as they fill: a run cut off by a kill leaves a .part file
readable up to its last complete chunk."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, Optional

from ..errors import DexploreError
from .foxglove_out import FoxglovePublisher
from .scene import SceneFrame, SceneHeader

#: Target uncompressed chunk size: small enough that a killed run loses little.
CHUNK_BYTES = 512 * 1024


def check_writable(path: "str | Path", flag: str = "--record") -> Path:
    """The output path, or a one-line error naming what is wrong with it."""
    p = Path(path)
    if p.is_dir():
        raise DexploreError(f"{flag} {p}: is a directory; give a file name such as {p / 'episode.mcap'}")
    parent = p.parent if str(p.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise DexploreError(f"{flag} {p}: cannot create its directory: {err.strerror}") from None
    if not os.access(parent, os.W_OK):
        raise DexploreError(f"{flag} {p}: directory {parent} is not writable; pick another path")
    if p.exists() and not os.access(p, os.W_OK):
        raise DexploreError(f"{flag} {p}: file exists and is not writable; pick another path")
    return p


class McapRecording:
    """An open MCAP file with the dexplore channel layout. Use as a context manager."""

    def __init__(self, path: "str | Path", header: SceneHeader, flag: str = "--record"):
        from . import require

        foxglove = require("foxglove", f"{flag}")
        from foxglove.mcap import MCAPCompression, MCAPWriteOptions

        self.path = check_writable(path, flag)
        self.partial = self.path.with_name(self.path.name + ".part")
        self._context = foxglove.Context()
        options = MCAPWriteOptions(compression=MCAPCompression.Zstd, chunk_size=CHUNK_BYTES, profile="",
                                   compression_threads=1)  # compress beside the simulation, not in its way
        try:
            self._writer = foxglove.open_mcap(str(self.partial), allow_overwrite=True, context=self._context,
                                              writer_options=options)
        except Exception as err:  # the SDK raises its own error types for I/O failures
            raise DexploreError(f"{flag} {self.path}: cannot open for writing: {err}") from None
        self.publisher = FoxglovePublisher(header, self._context)
        if header.metadata:
            self._writer.write_metadata("dexplore", {k: str(v) for k, v in header.metadata.items()})
        self.publisher.publish_header(0.0)
        self.frames = 0

    def write(self, frame: SceneFrame) -> None:
        self.publisher.publish(frame)
        self.frames += 1

    def close(self) -> Path:
        """Finish the file (summary, index) and move it into place."""
        self._writer.close()
        os.replace(self.partial, self.path)
        return self.path

    def abandon(self) -> None:
        """Stop writing; the .part file stays (readable up to its last chunk)."""
        try:
            self._writer.close()
        except Exception:
            pass

    def __enter__(self) -> "McapRecording":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abandon()


def write_frames(path: "str | Path", header: SceneHeader, frames: Iterable[SceneFrame], flag: str = "--record") -> Path:
    """A whole recording from a stream of frames (e.g. an LCM log)."""
    with McapRecording(path, header, flag) as rec:
        for frame in frames:
            rec.write(frame)
    return rec.path


class EpisodeRecorder:
    """An episode observer (dexplore.episode.run_episode) that records it to MCAP:
    poses every ``period_s``, everything else every ``full_period_s``."""

    def __init__(self, path: "str | Path", ppi_robot: Optional[int] = None, period_s: float = 0.5,
                 full_period_s: float = 1.0):
        self.path = check_writable(path)
        self.ppi_robot = ppi_robot
        self.period_s = period_s
        self.full_period_s = full_period_s
        self._recording: Optional[McapRecording] = None
        self._sampler = None
        self._next_full = 0.0
        self._last_t = -1.0

    def begin(self, episode, config, world) -> None:
        from .from_episode import EpisodeSampler, episode_header

        self._sampler = EpisodeSampler(episode, self.ppi_robot)  # checks ppi_robot first
        self._recording = McapRecording(self.path, episode_header(episode, config, world))

    def observe(self, episode) -> None:
        full = episode.time_s + 1e-9 >= self._next_full
        if full:
            self._next_full = episode.time_s + self.full_period_s
        self._recording.write(self._sampler.frame(full))
        self._last_t = episode.time_s

    def end(self, episode) -> None:
        if episode.time_s > self._last_t + 1e-9:  # the final state, unless just written
            self._recording.write(self._sampler.frame(True))
        self._recording.close()
