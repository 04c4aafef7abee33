"""Ground truths: generated world kinds or map files, with their default start."""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _core
from .errors import DexploreError

#: File suffixes read as maps.
MAP_SUFFIXES = (".yaml", ".yml", ".png", ".pgm", ".bt", ".ot")


@dataclasses.dataclass
class World:
    """A ground truth and what suits it."""

    kind: str
    """Generated kind ("open", "forest", "urban", "tunnel", "indoor") or "file"."""
    truth: "_core.OccupancyGrid"
    default_start: Tuple[float, float]
    source: str
    """Where the map came from: "generated:<kind>:<seed>" or the file path."""
    defaults: Dict[str, Dict[str, Any]] = dataclasses.field(default_factory=dict)
    """Parameter defaults the map comes with (a DMCE scenario's robot and planner settings), by group."""
    stats: Dict[str, float] = dataclasses.field(default_factory=dict)
    """What a generator built (GeneratedWorld.stats: e.g. indoor rooms, doors, loops), by name."""
    suggested_duration_s: float = 450.0
    """The episode length that suits the world, seconds (a config's duration_s, when it gives none)."""


def world_kinds():
    return list(_core.world_kinds())


def make_world(env: str, seed: int = 1, resolution_m: Optional[float] = None,
               height_band_m: Optional[Tuple[float, float]] = None,
               size_m: Optional[Tuple[float, float]] = None) -> World:
    """A generated world (``env`` is a kind) or a map loaded from a file (``env`` is a path).

    ``size_m`` (width, height, metres) sizes an indoor world (None: the kind's own size)."""
    if env in world_kinds():
        size = (0.0, 0.0) if size_m is None else (float(size_m[0]), float(size_m[1]))
        try:
            _core.check_world_size(env, size)
        except ValueError as err:
            raise DexploreError(str(err)) from None
        try:
            gen = _core.generate_world(env, int(seed), float(resolution_m or 0.0), size)
        except ValueError as err:
            raise DexploreError(f"{err} (--resolution)") from None
        start = (float(gen.default_start[0]), float(gen.default_start[1]))
        source = f"generated:{env}:{seed}" if size_m is None else f"generated:{env}:{seed}:{size[0]:g}x{size[1]:g}"
        return World(kind=env, truth=gen.truth, default_start=start, source=source, stats=dict(gen.stats),
                     suggested_duration_s=float(gen.suggested_duration_s))
    if size_m is not None:
        raise DexploreError(f"world_size_m (--world-size) sizes a generated indoor world; {env!r} is a map file: "
                            "drop the size")
    path = Path(env)
    if path.suffix.lower() not in MAP_SUFFIXES:
        raise DexploreError(
            f"unknown world '{env}'; use one of {', '.join(world_kinds())} or a map file "
            f"({', '.join(MAP_SUFFIXES)})"
        )
    if not path.is_file():
        raise DexploreError(f"map file not found: {path}")
    from .dmce_scenario import is_dmce_scenario, load_dmce_scenario
    from .maps import MapError

    if is_dmce_scenario(path):
        try:
            scenario = load_dmce_scenario(path)
        except MapError as err:
            raise DexploreError(str(err)) from None
        start = scenario.start if scenario.start is not None else free_spot_near_centre(scenario.grid)
        return World(kind="file", truth=scenario.grid, default_start=start, source=str(path),
                     defaults=scenario.defaults)
    if path.suffix.lower() in (".bt", ".ot"):
        truth = _load_octomap(path, resolution_m, height_band_m)
    else:
        from . import maps

        try:
            loaded = maps.load_map(path, resolution=resolution_m)
        except maps.MapError as err:
            raise DexploreError(str(err)) from None
        truth = loaded.grid
    return World(kind="file", truth=truth, default_start=free_spot_near_centre(truth), source=str(path))


def _load_octomap(path: Path, resolution_m: Optional[float], height_band_m: Optional[Tuple[float, float]]):
    slice_ = _core.OctomapSlice()
    if resolution_m:
        slice_.resolution = float(resolution_m)
    if height_band_m is not None:
        slice_.z_min, slice_.z_max = (float(z) for z in height_band_m)
    try:
        grid = _core.import_octomap(str(path), slice_)
    except (RuntimeError, ValueError) as err:
        raise DexploreError(str(err)) from None
    cells = grid.cells()
    cells[cells == 0] = 2  # unknown in a ground truth is not explorable
    return _core.OccupancyGrid(cells, grid.resolution, grid.geometry.origin)


def free_spot_near_centre(truth, clearance_m: float = 1.0) -> Tuple[float, float]:
    """The free cell nearest the map centre with no occupied cell within clearance_m."""
    cells = truth.cells()
    free = cells == 1
    r = max(1, int(np.ceil(clearance_m / truth.resolution)))
    occupied = ~free
    # A cell qualifies if no non-free cell lies in its (2r+1)^2 window (summed-area table).
    padded = np.pad(occupied.astype(np.int32), r + 1, constant_values=1)
    sat = padded.cumsum(0).cumsum(1)
    h, w = cells.shape
    k = 2 * r + 1
    window = sat[k:k + h, k:k + w] - sat[0:h, k:k + w] - sat[k:k + h, 0:w] + sat[0:h, 0:w]
    ok = (window == 0) & free
    if not ok.any():
        ok = free
    if not ok.any():
        raise DexploreError("the map has no free cell; check its thresholds (occupied_thresh, free_thresh, negate)")
    ys, xs = np.nonzero(ok)
    cy, cx = (h - 1) / 2.0, (w - 1) / 2.0
    i = int(np.argmin((ys - cy) ** 2 + (xs - cx) ** 2))
    centre = truth.geometry.cell_center(int(xs[i]), int(ys[i]))
    return float(centre[0]), float(centre[1])
