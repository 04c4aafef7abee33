"""``dexplore run --animate FILE.gif|FILE.mp4``: the team map, trajectories and plans over time.

matplotlib draws the frames; FILE.mp4 needs ffmpeg on PATH, and without it the
animation is written as a GIF beside it (FILE.gif) with a note on stderr."""
from __future__ import annotations

import shutil
import sys
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from ..errors import DexploreError
from .record import check_writable
from .scene import SceneFrame, SceneHeader

SUFFIXES = (".gif", ".mp4")


def animation_path(path: "str | Path") -> Path:
    """Where the animation goes: FILE.mp4 only with ffmpeg, otherwise FILE.gif."""
    p = check_writable(path, "--animate")
    if p.suffix.lower() not in SUFFIXES:
        raise DexploreError(f"--animate {p}: unknown format {p.suffix or '(none)'}; use a .gif or .mp4 file name")
    if p.suffix.lower() == ".mp4" and shutil.which("ffmpeg") is None:
        gif = p.with_suffix(".gif")
        print(f"--animate: ffmpeg is not installed (mp4 needs it; Debian: apt-get install ffmpeg); "
              f"writing {gif} instead", file=sys.stderr)
        return gif
    return p


def render(header: SceneHeader, frames: Sequence[SceneFrame], path: "str | Path", fps: int = 10) -> Path:
    """Draw every frame (full frames with a team map) and write the animation."""
    from matplotlib import animation

    from ..plots import distinct_colors, plt, show_grid

    frames = [f for f in frames if f.team_map is not None]
    if not frames:
        raise DexploreError("--animate: nothing to draw (the run produced no map frames)")
    out = animation_path(path)
    g = header.map_geometry
    colors = distinct_colors(header.robots)
    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    show_grid(ax, frames[0].team_map, g.resolution_m, g.origin)
    image = ax.images[0]
    trails = [ax.plot([], [], "-", color=c, lw=1.0)[0] for c in colors]
    plans = [ax.plot([], [], "--", color=c, lw=1.5)[0] for c in colors]
    bodies = [ax.plot([], [], "o", color=c, ms=6, mec="black", mew=0.6)[0] for c in colors]
    links = ax.plot([], [], "-", color="#2ca02c", lw=0.8, alpha=0.7)[0]
    title = ax.set_title("", fontsize=10)

    def draw(k: int):
        f = frames[k]
        image.set_data(f.team_map)
        empty = np.zeros((0, 2))
        for i in range(header.robots):
            traj = f.trajectories.get(i, empty)
            trails[i].set_data(traj[:, 0], traj[:, 1])
            plan = f.own_plans[i].waypoints if i in f.own_plans else empty
            plans[i].set_data(plan[:, 0], plan[:, 1])
            if i in f.poses:
                bodies[i].set_data([f.poses[i][0]], [f.poses[i][1]])
        xs: List[float] = []
        ys: List[float] = []
        for a, b in f.links:
            if a in f.poses and b in f.poses:
                xs += [f.poses[a][0], f.poses[b][0], np.nan]
                ys += [f.poses[a][1], f.poses[b][1], np.nan]
        links.set_data(xs, ys)
        coverage = f.scalars.get("coverage")
        title.set_text(f"{header.title}\nt = {f.time_s:6.1f} s" + (f"   coverage {coverage:.3f}" if coverage is not None else ""))
        return [image, links, title, *trails, *plans, *bodies]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    writer = animation.FFMpegWriter(fps=fps) if out.suffix.lower() == ".mp4" else animation.PillowWriter(fps=fps)
    partial = out.with_name(out.stem + ".part" + out.suffix)  # writers pick the format from the suffix
    try:
        anim.save(str(partial), writer=writer, dpi=80)
    finally:
        plt.close(fig)
    partial.replace(out)
    return out


class EpisodeAnimator:
    """An episode observer that keeps a light frame every ``period_s`` and renders at the end."""

    def __init__(self, path: "str | Path", period_s: float = 2.0, fps: int = 10):
        self.path = animation_path(path)  # fail (or say it falls back to a GIF) once, before the episode runs
        self.period_s = period_s
        self.fps = fps
        self.frames: List[SceneFrame] = []
        self.header: Optional[SceneHeader] = None
        self._episode = None
        self.written: Optional[Path] = None

    def begin(self, episode, config, world) -> None:
        from .from_episode import episode_header

        self.header = episode_header(episode, config, world)

    def observe(self, episode) -> None:
        n = episode.num_robots
        frame = SceneFrame(time_s=episode.time_s, poses={}, full=True)
        for i in range(n):
            x, y = episode.position(i)
            frame.poses[i] = (float(x), float(y), float(episode.heading(i)))
            traj = episode.trajectory(i)
            frame.trajectories[i] = np.vstack([traj, [[x, y]]]) if len(traj) else np.array([[x, y]])
            plan = episode.current_plan(i)
            if len(plan):
                from .scene import PlanView

                frame.own_plans[i] = PlanView(source=i, hop_count=0, age_s=0.0, waypoints=plan)
        frame.links = [tuple(link) for link in episode.radio_links()]
        frame.scalars = {"coverage": float(episode.coverage_series[-1])}
        frame.team_map = episode.team_map().cells()
        self.frames.append(frame)

    def end(self, episode) -> None:
        self.observe(episode)
        self.written = render(self.header, self.frames, self.path, self.fps)
