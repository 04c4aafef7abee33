"""Replaying a real laser log through the robots' own mapping: every scan with its pose goes into a belief
OccupancyGrid by the scan insertion the robots use (``_core.insert_scan``, RobotAgent::InsertScan), and the
map is written as a map_server map, an OctoMap and a picture (``dexplore replay``; ``replay.daemon`` plays
the log into a real dexplored instead).
"""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Dict, Optional, Tuple

import numpy as np

from .. import _core
from ..errors import DexploreError
from ..io import write_atomic
from ..logs import LaserLog, scan_bounds

#: Default cell size of the replayed map, metres.
DEFAULT_RESOLUTION_M = 0.05
#: A map larger than this many cells is refused (a mistaken --max-range or --resolution, not a building).
MAX_CELLS = 200_000_000


@dataclasses.dataclass
class GridBox:
    """A grid's extent: lower-left corner (metres) and cells along x and y."""

    origin: Tuple[float, float]
    width: int
    height: int
    resolution: float

    def geometry(self) -> Tuple[np.ndarray, int, int]:
        return np.array(self.origin, dtype=float), self.width, self.height


def grid_box(log: LaserLog, resolution: float = DEFAULT_RESOLUTION_M,
             size: Optional[Tuple[float, float]] = None) -> GridBox:
    """The map's extent: the sensor positions' bounding box plus the largest range_max on every side, or a
    `size` (width, height metres) box centred on it; corners on whole multiples of the resolution."""
    if not (math.isfinite(resolution) and resolution > 0):
        raise DexploreError(f"--resolution must be a positive number of metres, got {resolution}")
    lo, hi, reach = scan_bounds(log.scans)
    if size is not None:
        w, h = size
        if not (w > 0 and h > 0 and math.isfinite(w) and math.isfinite(h)):
            raise DexploreError(f"--size must be two positive lengths W,H in metres, got {w},{h}")
        centre = (lo + hi) / 2.0
        lo, hi = centre - np.array([w, h]) / 2.0, centre + np.array([w, h]) / 2.0
    else:
        lo, hi = lo - reach, hi + reach
    origin = np.floor(lo / resolution) * resolution
    width = max(1, int(math.ceil((hi[0] - origin[0]) / resolution - 1e-9)))
    height = max(1, int(math.ceil((hi[1] - origin[1]) / resolution - 1e-9)))
    if width * height > MAX_CELLS:
        raise DexploreError(f"the map would be {width} x {height} cells ({width * height / 1e6:.0f} M) at "
                            f"{resolution} m; give a coarser --resolution, a smaller --size W,H, or a lower "
                            "--max-range (CARMEN FLASER)")
    return GridBox((float(origin[0]), float(origin[1])), width, height, float(resolution))


@dataclasses.dataclass
class ReplayMap:
    """A log's scans inserted into one belief grid."""

    log: LaserLog
    belief: _core.OccupancyGrid
    box: GridBox
    beams_used: int = 0
    beams_skipped: int = 0

    def known_bounds(self) -> Tuple[slice, slice]:
        """(rows, columns) of the known cells' bounding box (the whole grid if nothing is known)."""
        known = self.belief.cells() != 0
        if not known.any():
            return slice(0, self.box.height), slice(0, self.box.width)
        rows, cols = np.flatnonzero(known.any(axis=1)), np.flatnonzero(known.any(axis=0))
        return slice(int(rows[0]), int(rows[-1]) + 1), slice(int(cols[0]), int(cols[-1]) + 1)


def build_map(log: LaserLog, resolution: float = DEFAULT_RESOLUTION_M,
              size: Optional[Tuple[float, float]] = None) -> ReplayMap:
    """Inserts every scan of `log`, in order, into an unknown grid with the robots' scan insertion."""
    box = grid_box(log, resolution, size)
    belief = _core.OccupancyGrid(np.zeros((box.height, box.width), dtype=np.uint8), box.resolution,
                                 np.array(box.origin, dtype=float))
    out = ReplayMap(log=log, belief=belief, box=box)
    for s in log.scans:
        stats = _core.insert_scan(belief, s.ranges, np.array([s.sensor.x, s.sensor.y]), s.sensor.yaw, s.angle_min,
                                  s.angle_increment, s.range_min, s.range_max)
        out.beams_used += stats.beams_used
        out.beams_skipped += stats.beams_skipped
    return out


def write_outputs(rmap: ReplayMap, out_dir: "str | Path", octomap: bool = True,
                  picture: bool = True) -> Dict[str, Path]:
    """DIR/map.yaml + map.png (map_server; cropped to the known cells), DIR/map.bt (OctoMap of the whole
    grid), DIR/replay.png (the map with the trajectory) and DIR/replay.json (the summary)."""
    from ..maps import write_map_yaml

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows, cols = rmap.known_bounds()
    cells = rmap.belief.cells()[rows, cols]
    res = rmap.box.resolution
    origin = (rmap.box.origin[0] + cols.start * res, rmap.box.origin[1] + rows.start * res)
    paths: Dict[str, Path] = {}
    paths["map_yaml"], paths["map_png"] = write_map_yaml(out / "map.yaml", cells, res, origin)
    if octomap:
        paths["octomap"] = out / "map.bt"
        _core.export_octomap(rmap.belief, str(paths["octomap"]))
    if picture:
        paths["picture"] = plot_replay(rmap, out / "replay.png")
    paths["summary"] = out / "replay.json"
    write_atomic(paths["summary"], json.dumps(summary(rmap, paths), indent=2, sort_keys=True) + "\n")
    return paths


def summary(rmap: ReplayMap, paths: Optional[Dict[str, Path]] = None) -> Dict[str, object]:
    log, box = rmap.log, rmap.box
    cells = rmap.belief.cells()
    stamps = [s.stamp_s for s in log.scans]
    traj = log.trajectory()
    return {
        "log": log.path, "format": log.format, "source": log.source,
        "scans": len(log.scans), "poses": int(len(log.odometry)),
        "duration_s": float(max(stamps) - min(stamps)),
        "path_length_m": float(np.linalg.norm(np.diff(traj, axis=0), axis=1).sum()) if len(traj) > 1 else 0.0,
        "beams_used": rmap.beams_used, "beams_skipped": rmap.beams_skipped,
        "cells_known": int((cells != 0).sum()), "cells_free": int((cells == 1).sum()),
        "cells_occupied": int((cells == 2).sum()),
        "grid": {"width": box.width, "height": box.height, "resolution_m": box.resolution,
                 "origin_m": list(box.origin)},
        "skipped": dict(sorted(log.skipped.items())), "warnings": list(log.warnings),
        "outputs": {k: str(v) for k, v in sorted((paths or {}).items())},
    }


def plot_replay(rmap: ReplayMap, path: "str | Path") -> Path:
    """The replayed map (cropped to its known cells) with the robot's trajectory, start and end."""
    from ..plots import plt, show_grid

    rows, cols = rmap.known_bounds()
    res = rmap.box.resolution
    origin = (rmap.box.origin[0] + cols.start * res, rmap.box.origin[1] + rows.start * res)
    cells = rmap.belief.cells()[rows, cols]
    h, w = cells.shape
    aspect = max(0.4, min(2.5, h / max(w, 1)))
    fig, ax = plt.subplots(figsize=(8.0, 8.0 * aspect + 0.6), dpi=110)
    log = rmap.log
    show_grid(ax, cells, res, origin, f"{Path(log.path).name} ({log.format}): {len(log.scans)} scans, "
                                      f"{int((cells != 0).sum()) * res * res:.0f} m² known")
    traj = log.trajectory()
    ax.plot(traj[:, 0], traj[:, 1], "-", color="tab:blue", lw=1.2, label="trajectory")
    ax.plot(traj[:1, 0], traj[:1, 1], "o", color="tab:green", ms=7, mec="black", mew=0.6, label="start")
    ax.plot(traj[-1:, 0], traj[-1:, 1], "s", color="tab:red", ms=7, mec="black", mew=0.6, label="end")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    p = Path(path)
    fig.savefig(p)
    plt.close(fig)
    return p
