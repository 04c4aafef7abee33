"""``dexplore run --live``: a Foxglove WebSocket server streaming the episode as it runs.

Open Foxglove, "Open connection" -> ``ws://HOST:PORT``, and load the layout
from docs/foxglove/. The episode is paced at ``pace`` x real time (sim seconds
per wall second), so a viewer can follow it; pace 0 runs flat out."""
from __future__ import annotations

import sys
import time
from typing import Optional

from ..errors import DexploreError
from .foxglove_out import FoxglovePublisher


#: Sim seconds between repeats of the ground truth, for viewers that connect late.
TRUTH_REPEAT_S = 10.0


class LiveServer:
    """An episode observer that serves the dexplore channels on a Foxglove WebSocket server."""

    def __init__(self, port: int = 8765, host: str = "127.0.0.1", pace: float = 1.0, period_s: float = 0.2,
                 full_period_s: float = 1.0, ppi_robot: Optional[int] = None, linger_s: float = 0.0,
                 announce: bool = True):
        if not 0 <= port <= 65535:
            raise DexploreError(f"--port {port}: must be in 0..65535 (0 picks a free port)")
        if pace < 0:
            raise DexploreError(f"--pace {pace:g}: must be >= 0 (0 runs as fast as possible)")
        self.port, self.host, self.pace = port, host, pace
        self.period_s, self.full_period_s = period_s, full_period_s
        self.ppi_robot = ppi_robot
        self.linger_s = linger_s
        self.announce = announce
        self.server = None
        self._sampler = None
        self._publisher = None
        self._wall0 = 0.0
        self._next_full = 0.0
        self._next_truth = 0.0

    def begin(self, episode, config, world) -> None:
        from . import require
        from .from_episode import EpisodeSampler, episode_header

        foxglove = require("foxglove", "--live")
        self._sampler = EpisodeSampler(episode, self.ppi_robot)
        context = foxglove.Context()
        header = episode_header(episode, config, world)
        try:
            self.server = foxglove.start_server(name=f"dexplore: {header.title}", host=self.host, port=self.port,
                                                context=context)
        except Exception as err:  # e.g. the port is taken
            raise DexploreError(f"--live: cannot serve on {self.host}:{self.port}: {err}; try another --port") from None
        self._publisher = FoxglovePublisher(header, context)
        if self.announce:
            print(f"live: Foxglove -> Open connection -> {self.url}", file=sys.stderr, flush=True)
        self._wall0 = time.perf_counter()

    @property
    def url(self) -> str:
        return f"ws://{self.host}:{self.server.port}" if self.server is not None else ""

    def observe(self, episode) -> None:
        full = episode.time_s + 1e-9 >= self._next_full
        if full:
            self._next_full = episode.time_s + self.full_period_s
            if episode.time_s + 1e-9 >= self._next_truth:  # a live stream has no history: repeat the truth
                self._publisher.publish_header(episode.time_s)
                self._next_truth = episode.time_s + TRUTH_REPEAT_S
        self._publisher.publish(self._sampler.frame(full))
        if self.pace > 0:
            ahead = episode.time_s / self.pace - (time.perf_counter() - self._wall0)
            if ahead > 0:
                time.sleep(ahead)

    def end(self, episode) -> None:
        self._publisher.publish(self._sampler.frame(True))
        if self.linger_s > 0:
            time.sleep(self.linger_s)
        self.server.stop()
