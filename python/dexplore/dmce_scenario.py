"""DMCE simulator scenarios (``dmce_sim/config/scenarios/*.yaml``) as dexplore worlds.

A DMCE scenario is a ROS parameter file, for example::

    globalMap:
      scenarioName: forest
      resolution: 0.1                                   # ground truth, metres per pixel
      groundTruthImage: $(find dmce_sim)/maps/forest.png
    robot:
      diameter: 1
      speed: 1
      startingArea: {position_x: -5, position_y: 2.5}
      map: {resolution: 0.5}                            # the robots' own maps
    mcts:
      randomDisplacement: {length: 6}

When the file sits in a DMCE checkout (``dmce_sim/config/scenarios/``), its
values are merged over ``../sim.yaml`` leaf by leaf, as roslaunch does; the
scenario wins. ``$(find dmce_sim)`` is the ``dmce_sim`` package directory: the
nearest ancestor of the file named ``dmce_sim`` or holding a ``package.xml``.

DMCE's image convention: grey value g in 0..255 is occupancy 100 g / 255, so
**black is free** and white is occupied; below 20 is free, above 80 occupied,
anything between (and 45..55, DMCE's "unknown") is unknown, which a dexplore
ground truth counts as occupied. Image row 0 is the top, and the map is
centred on (0, 0): an H x W image spans W res by H res metres.

What is carried over, as parameter defaults that ``--set`` still overrides:

==============================================  ==============================
DMCE key                                        dexplore parameter
==============================================  ==============================
robot.speed                                     robot.speed_mps
robot.diameter                                  robot.diameter_m
robot.sensorRange, robot.lidarRayCount          lidar.range_m, lidar.beams
robot.map.resolution                            episode.planning_resolution_m
robot.startingArea.position_x/_y                the start area's centre
robot.startingArea.width/height                 episode.start_area_m (the larger)
mcts.randomDisplacement.length                  mcts.action_length_m
mcts.randomDisplacement.branchingFactor         mcts.actions_per_node
mcts.randomDisplacement.maxTurnAngle            mcts.max_turn_deg
mcts.randomDisplacement.spreadAngle             mcts.sibling_min_sep_deg
mcts.frontierClusterAction.branchingFactor      mcts.frontier_actions
mcts.minRollouts, mcts.rolloutDepth             mcts.min_root_visits, mcts.rollout_depth
mcts.explorationFactor                          mcts.exploration_c
mcts.iterationDiscountFactor                    mcts.gamma
mcts.timeDiscountFactor                         mcts.gain_discount
mcts.actionBaseDuration                         mcts.action_overhead_s
mcts.robotLidarRayCount, mcts.robotSensorRange  mcts.rollout_beams, mcts.rollout_range_m
mcts.planBufferSize                             gossip.buffer_per_peer
==============================================  ==============================

Values that are launch-file substitutions (``$(arg ...)``) are left at
dexplore's defaults. Errors are :class:`~dexplore.maps.MapError` with the file
named and the fix.
"""
from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np

from ._core import OccupancyGrid
from .maps import MapError

_FIND = re.compile(r"\$\(find\s+dmce_sim\)")

#: (path in the DMCE parameter tree, dexplore group, dexplore field, type)
_PARAMETERS = (
    (("robot", "speed"), "robot", "speed_mps", float),
    (("robot", "diameter"), "robot", "diameter_m", float),
    (("robot", "sensorRange"), "lidar", "range_m", float),
    (("robot", "lidarRayCount"), "lidar", "beams", int),
    (("robot", "map", "resolution"), "episode", "planning_resolution_m", float),
    (("mcts", "randomDisplacement", "length"), "mcts", "action_length_m", float),
    (("mcts", "randomDisplacement", "branchingFactor"), "mcts", "actions_per_node", int),
    (("mcts", "randomDisplacement", "maxTurnAngle"), "mcts", "max_turn_deg", float),
    (("mcts", "randomDisplacement", "spreadAngle"), "mcts", "sibling_min_sep_deg", float),
    (("mcts", "frontierClusterAction", "branchingFactor"), "mcts", "frontier_actions", int),
    (("mcts", "minRollouts"), "mcts", "min_root_visits", int),
    (("mcts", "rolloutDepth"), "mcts", "rollout_depth", int),
    (("mcts", "explorationFactor"), "mcts", "exploration_c", float),
    (("mcts", "iterationDiscountFactor"), "mcts", "gamma", float),
    (("mcts", "timeDiscountFactor"), "mcts", "gain_discount", float),
    (("mcts", "actionBaseDuration"), "mcts", "action_overhead_s", float),
    (("mcts", "robotLidarRayCount"), "mcts", "rollout_beams", int),
    (("mcts", "robotSensorRange"), "mcts", "rollout_range_m", float),
    (("mcts", "planBufferSize"), "gossip", "buffer_per_peer", int),
)


@dataclasses.dataclass(frozen=True)
class DmceScenario:
    """A DMCE scenario read as a dexplore world."""

    grid: OccupancyGrid
    """Ground truth at globalMap.resolution, free/occupied only."""
    source: str
    start: Optional[Tuple[float, float]]
    """robot.startingArea position, metres (None if the files give none)."""
    defaults: Dict[str, Dict[str, Any]]
    """Parameter defaults by group, e.g. {"robot": {"speed_mps": 1.0}}."""
    name: str


def is_dmce_scenario(path: "str | Path") -> bool:
    """True iff `path` is a YAML file with DMCE's globalMap.groundTruthImage key."""
    p = Path(path)
    if p.suffix.lower() not in (".yaml", ".yml") or not p.is_file():
        return False
    try:
        doc = _read_yaml(p)
    except MapError:
        return False
    return isinstance(doc.get("globalMap"), Mapping) and "groundTruthImage" in doc["globalMap"]


def load_dmce_scenario(path: "str | Path") -> DmceScenario:
    """Reads a DMCE scenario (merged over ../sim.yaml when present) and its ground-truth image."""
    p = Path(path)
    doc = _read_yaml(p)
    sim = p.parent.parent / "sim.yaml"
    if sim.is_file():
        doc = _merge(_read_yaml(sim), doc)
    global_map = doc.get("globalMap")
    if not isinstance(global_map, Mapping):
        raise MapError(f"{p}: not a DMCE scenario: no 'globalMap' mapping")
    resolution = global_map.get("resolution")
    if not _is_number(resolution) or not 0.001 <= float(resolution) <= 10.0:
        raise MapError(f"{p}: globalMap.resolution must be a number of metres per pixel in [0.001, 10], "
                       f"got {resolution!r}")
    image = global_map.get("groundTruthImage")
    if not isinstance(image, str) or not image.strip():
        raise MapError(f"{p}: globalMap.groundTruthImage must name an image file, got {image!r}")
    image_path = _resolve_image(image.strip(), p)
    grid = _read_image(image_path, float(resolution), p)

    defaults: Dict[str, Dict[str, Any]] = {}
    for keys, group, field, kind in _PARAMETERS:
        value = _get(doc, keys)
        if value is None or (isinstance(value, str) and value.strip().startswith("$(")):
            continue  # absent, or a launch substitution such as $(arg ...)
        if isinstance(value, bool) or not _is_number(value):
            raise MapError(f"{p}: {'.'.join(keys)} must be a number, got {value!r}")
        if kind is int and float(value) != int(value):
            raise MapError(f"{p}: {'.'.join(keys)} must be a whole number, got {value!r}")
        defaults.setdefault(group, {})[field] = kind(value)
    area = _get(doc, ("robot", "startingArea")) or {}
    if not isinstance(area, Mapping):
        raise MapError(f"{p}: robot.startingArea must be a mapping, got {area!r}")
    start = None
    if "position_x" in area or "position_y" in area:
        x, y = area.get("position_x", 0.0), area.get("position_y", 0.0)
        if not (_is_number(x) and _is_number(y)):
            raise MapError(f"{p}: robot.startingArea.position_x/_y must be numbers, got {x!r}, {y!r}")
        start = (float(x), float(y))
    sizes = [area[k] for k in ("width", "height") if k in area]
    if sizes:
        if not all(_is_number(v) and float(v) > 0 for v in sizes):
            raise MapError(f"{p}: robot.startingArea.width/height must be positive numbers, got {sizes!r}")
        defaults.setdefault("episode", {})["start_area_m"] = float(max(sizes))
    name = str(global_map.get("scenarioName") or p.stem)
    return DmceScenario(grid=grid, source=str(p), start=start, defaults=defaults, name=name)


# ---------------------------------------------------------------- internals


def _read_yaml(p: Path) -> Dict[str, Any]:
    import yaml

    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise MapError(f"{p}: cannot read the scenario ({err}); check the path and permissions") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise MapError(f"{p}: not valid YAML ({str(err).splitlines()[0]}); fix the syntax") from None
    if doc is None:
        return {}
    if not isinstance(doc, Mapping):
        raise MapError(f"{p}: expected a mapping of ROS parameters, got {type(doc).__name__}")
    return dict(doc)


def _merge(base: Mapping[str, Any], over: Mapping[str, Any]) -> Dict[str, Any]:
    """Leaf-by-leaf merge, `over` wins (how roslaunch loads one parameter file after another)."""
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def _get(doc: Mapping[str, Any], keys) -> Any:
    node: Any = doc
    for k in keys:
        if not isinstance(node, Mapping) or k not in node:
            return None
        node = node[k]
    return node


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)


def _package_dir(p: Path) -> Optional[Path]:
    for d in p.resolve().parents:
        if d.name == "dmce_sim" or (d / "package.xml").is_file():
            return d
    return None


def _resolve_image(image: str, p: Path) -> Path:
    if _FIND.search(image):
        package = _package_dir(p)
        if package is None:
            raise MapError(f"{p}: groundTruthImage uses $(find dmce_sim), but no ancestor of the file is the "
                           "dmce_sim package (a folder named dmce_sim or holding package.xml); keep the file in "
                           "its DMCE checkout or write the image path relative to the file")
        image = _FIND.sub(str(package), image)
    if "$(" in image:
        raise MapError(f"{p}: groundTruthImage {image!r} has a substitution other than $(find dmce_sim); "
                       "write the image path out")
    path = Path(image)
    if not path.is_absolute():
        path = p.parent / path
    if not path.is_file():
        raise MapError(f"{p}: ground-truth image not found: {path}; check globalMap.groundTruthImage")
    return path


def _read_image(path: Path, resolution: float, source: Path) -> OccupancyGrid:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as img:
            grey = np.asarray(img.convert("L"), dtype=np.float64)
    except (OSError, UnidentifiedImageError, ValueError) as err:
        raise MapError(f"{source}: cannot read the ground-truth image {path} ({err}); use a PNG or PGM") from None
    if grey.ndim != 2 or grey.size == 0:
        raise MapError(f"{source}: the ground-truth image {path} is empty")
    occupancy = 100.0 * grey / 255.0
    free = occupancy < 20.0
    cells = np.where(free, 1, 2).astype(np.uint8)  # occupied, unknown and in-between grey: not explorable
    cells = np.ascontiguousarray(np.flipud(cells))  # image row 0 is the top
    h, w = cells.shape
    origin = np.array([-w * resolution / 2.0, -h * resolution / 2.0])
    return OccupancyGrid(cells, resolution, origin)
