"""Typed episode configuration: load from TOML/YAML, dump, override, validate.

A config has top-level fields (``env``, ``robots``, ``method``, ``seed``,
``duration_s``, ``start``, ``resolution_m``, ``world_size_m``, ...) and parameter groups that map one
to one onto the C++ parameter structs::

    [episode]   EpisodeParams (dt_s, stop_coverage, iterations_per_s, ...)
    [robot]     RobotParams   (speed_mps, diameter_m, inflation_factor)
    [lidar]     LidarParams   (beams, range_m)
    [radio]     RadioParams   (model, range_m, loss, delay_s, wifi_*)
    [<method group>]          MethodParams.<group>, e.g. [frontier], [mcts], [ppi]

This module is file I/O over the C++ parameter table (``_core.RunParams``,
cpp/common/include/dexplore/common/param_table.h): the table knows the groups
and keys (the structs' member lists), checks every value once (type, then the
field's rule) and names the key and the known ones, so a typo fails before
anything runs. ``param_fields()`` lists the table, ``dexplore run --list-params``
prints it.
"""
from __future__ import annotations

import copy
import dataclasses
import functools
import json
import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

from . import _core
from .errors import DexploreError

#: Largest team an episode simulates (CoverageTracker::kMaxRobots).
MAX_ROBOTS = 128

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover
    import tomli as tomllib  # type: ignore[no-redef]

#: Fields at the top level of a config file.
TOP_LEVEL = ("env", "robots", "method", "seed", "duration_s", "start", "resolution_m", "height_band_m",
             "relay_policy", "world_size_m", "profile")

#: Robot profiles shipped with the package (python/dexplore/profiles/<name>.toml): robot,
#: base and lidar parameters of a real robot.
PROFILES_DIR = Path(__file__).resolve().parent / "profiles"

#: The profile a generated world kind uses unless the config names one ("none": no profile).
WORLD_PROFILES: Dict[str, str] = {"indoor": "turtlebot3"}

#: Map files sliced to a 2-D grid over a height band (height_band_m).
OCTOMAP_SUFFIXES = (".bt", ".ot")

#: Defaults that suit a generated world kind (docs/design.md: 2 m/s in open worlds;
#: a 0.5 m robot and 3 m displacement actions in urban worlds; indoors a TurtleBot3
#: Burger: 0.21 m, 0.22 m/s, its lidar's effective 1.5 m, starting in the world's hall,
#: docs/worlds.md). User values win.
WORLD_DEFAULTS: Dict[str, Dict[str, Dict[str, Any]]] = {
    "open": {"robot": {"speed_mps": 2.0}},
    "urban": {"robot": {"diameter_m": 0.5}, "mcts": {"action_length_m": 3.0}},
    # Transit (the overlap_transit_share metric) is a passage narrower than 3 m; the tunnel
    # world's galleries are 3.5-5 m wide (docs/worlds.md), so there it is 5 m.
    "tunnel": {"episode": {"transit_width_m": 5.0}},
    "indoor": {"robot": {"speed_mps": 0.22, "diameter_m": 0.21}, "lidar": {"range_m": 1.5},
               "episode": {"start_area_m": 3.0}},
}

#: The duration of a config that gives none: 450 s, or what the generated world suggests.
DEFAULT_DURATION_S = 450.0


class WorldDuration(float):
    """A duration the config did not choose: the world's suggestion (``_core.suggested_duration_s``:
    450 s, indoor worlds from their size). ``EpisodeConfig.validate`` re-derives it from the env,
    so a duration given in a config or by ``--duration`` (a plain number) always wins."""

    __slots__ = ()


def default_method() -> str:
    """The default method of ``dexplore run``: ``dmce+ppi+mh`` once built, else ``frontier``."""
    names = _core.method_names()
    return "dmce+ppi+mh" if "dmce+ppi+mh" in names else "frontier"


def known_groups() -> Tuple[str, ...]:
    """Every parameter group, in the C++ table's order (episode, agent, robot, lidar, radio, then the methods')."""
    return tuple(_core.RunParams().groups())


def method_groups() -> Tuple[str, ...]:
    """Parameter groups of MethodParams (e.g. ``frontier``, ``mcts``)."""
    return tuple(_core.method_param_groups())


def episode_groups() -> Tuple[str, ...]:
    """Parameter groups not belonging to a method (episode, agent, robot, lidar, radio)."""
    methods = method_groups()
    return tuple(g for g in known_groups() if g not in methods)


def param_fields() -> List[Dict[str, Any]]:
    """Every parameter of every group, from the C++ parameter table (one dict per field, in group
    order): group, name, default, unit, check (the accepted values, "" if any) and doc. This is
    what ``--set group.name=value`` and the config's ``[group]`` tables accept."""
    return [{"group": f["group"], "name": f["name"], "default": f["value"], "unit": f["unit"], "check": f["check"],
             "doc": f["doc"]} for f in _core.RunParams().fields()]


@dataclasses.dataclass
class EpisodeConfig:
    """Everything that defines an episode. Same config and seed, same episode."""

    env: str = "forest"
    """A generated world kind (open, forest, urban, tunnel, indoor) or a map file path (.yaml, .png, .pgm, .bt, .ot)."""
    robots: int = 5
    method: str = dataclasses.field(default_factory=default_method)
    seed: int = 1
    duration_s: float = WorldDuration(DEFAULT_DURATION_S)
    """Simulated time limit, seconds; None or left out: the world's (450 s; indoor worlds: from their size)."""
    start: Optional[Tuple[float, float]] = None
    """Centre of the start area, metres in the map frame; None: the world's default."""
    resolution_m: Optional[float] = None
    """Grid resolution, metres: generated worlds (None: 0.5 m, urban 0.25 m) and bare PNG maps (required)."""
    height_band_m: Optional[Tuple[float, float]] = None
    """OctoMap maps (.bt/.ot): the band (z_min, z_max), metres, whose occupied voxels are obstacles;
    None: 0.1 to 1.0 m (a ground robot's body)."""
    profile: Optional[str] = None
    """A robot profile: a shipped name (``turtlebot3``), a .toml file of parameter groups, or
    ``none``; None: the world kind's (WORLD_PROFILES), else none."""
    relay_policy: Any = None
    """Multi-hop relay policy: a name or a Python object (see dexplore.relay); None: the method's own."""
    world_size_m: Optional[Tuple[float, float]] = None
    """(width, height) of a generated indoor world, metres (10..200 a side); None: the kind's size (30 x 20)."""
    params: Dict[str, Dict[str, Any]] = dataclasses.field(default_factory=dict)
    """Parameter overrides by group, e.g. {"mcts": {"gamma": 0.8}, "robot": {"speed_mps": 1.0}}."""

    # -- construction -------------------------------------------------------
    @classmethod
    def from_dict(cls, data: Dict[str, Any], source: str = "config") -> "EpisodeConfig":
        if not isinstance(data, dict):
            raise DexploreError(f"{source}: expected a table of settings at the top level")
        cfg = cls()
        groups = known_groups()
        for key, value in data.items():
            if key in TOP_LEVEL:
                setattr(cfg, key, value)
            elif key in groups:
                if not isinstance(value, dict):
                    raise DexploreError(f"{source}: [{key}] must be a table of parameters")
                cfg.params.setdefault(key, {}).update(value)
            else:
                raise DexploreError(
                    f"{source}: unknown key '{key}'; top-level keys are {', '.join(TOP_LEVEL)} "
                    f"and parameter groups are {', '.join(groups)}"
                )
        if cfg.start is not None:
            cfg.start = parse_start(cfg.start)
        if cfg.height_band_m is not None:
            cfg.height_band_m = parse_height_band(cfg.height_band_m)
        if cfg.world_size_m is not None:
            cfg.world_size_m = parse_world_size(cfg.world_size_m)
        cfg.validate()
        return cfg

    @classmethod
    def load(cls, path: "str | Path") -> "EpisodeConfig":
        return cls.from_dict(load_table(path), source=str(path))

    def to_dict(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {
            "env": self.env,
            "robots": self.robots,
            "method": self.method,
            "seed": self.seed,
            "duration_s": self.duration_s,
        }
        if self.start is not None:
            out["start"] = list(self.start)
        if self.resolution_m is not None:
            out["resolution_m"] = self.resolution_m
        if self.height_band_m is not None:
            out["height_band_m"] = list(self.height_band_m)
        if self.world_size_m is not None:
            out["world_size_m"] = list(self.world_size_m)
        if self.profile is not None:
            out["profile"] = self.profile
        if isinstance(self.relay_policy, str):
            out["relay_policy"] = self.relay_policy
        elif self.relay_policy is not None:
            out["relay_policy"] = f"<python:{type(self.relay_policy).__name__}>"
        for group, values in sorted(self.params.items()):
            out[group] = dict(values)
        return out

    def dumps_toml(self) -> str:
        """The config as TOML text (loadable with EpisodeConfig.load)."""
        lines = []
        tables = []
        for key, value in self.to_dict().items():
            if isinstance(value, dict):
                tables.append((key, value))
            else:
                lines.append(f"{key} = {toml_value(value)}")
        for name, table in tables:
            lines.append(f"\n[{name}]")
            lines.extend(f"{k} = {toml_value(v)}" for k, v in table.items())
        return "\n".join(lines) + "\n"

    def set(self, dotted: str, value: Any) -> None:
        """Override one parameter, ``group.field`` (e.g. ``mcts.gamma``)."""
        if "." not in dotted:
            if dotted in TOP_LEVEL:
                setattr(self, dotted, value)
                return
            raise DexploreError(f"--set {dotted}: use group.field=value, e.g. robot.speed_mps=1.5")
        group, name = dotted.split(".", 1)
        if group not in known_groups():
            raise DexploreError(f"--set {dotted}: unknown group '{group}'; known: {', '.join(known_groups())}")
        self.params.setdefault(group, {})[name] = value

    # -- validation and lowering to C++ -------------------------------------
    def validate(self) -> None:
        """Raise DexploreError naming the first problem."""
        if isinstance(self.robots, bool) or not isinstance(self.robots, int) or self.robots < 1:
            raise DexploreError(f"robots must be a positive integer, got {self.robots!r}")
        if self.robots > MAX_ROBOTS:
            raise DexploreError(f"robots must be at most {MAX_ROBOTS}, got {self.robots}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise DexploreError(f"seed must be a non-negative integer, got {self.seed!r}")
        if not isinstance(self.env, str) or not self.env:
            raise DexploreError("env must be a world kind or a map file path")
        if self.world_size_m is not None:
            self.world_size_m = parse_world_size(self.world_size_m)
            if self.env not in _core.world_kinds():
                raise DexploreError(f"world_size_m (--world-size) sizes a generated indoor world; env {self.env!r} is "
                                    "a map file: drop the size")
            try:
                _core.check_world_size(self.env, self.world_size_m)
            except ValueError as err:
                raise DexploreError(str(err)) from None
        if self.duration_s is None or isinstance(self.duration_s, WorldDuration):
            self.duration_s = WorldDuration(world_duration_s(self.env, self.world_size_m))
        if not _is_number(self.duration_s) or not self.duration_s > 0 or not math.isfinite(self.duration_s):
            raise DexploreError(f"duration must be a positive number of seconds, got {self.duration_s!r}")
        if self.method not in _core.method_names():
            raise DexploreError(
                f"unknown method '{self.method}'; choose one of: {', '.join(_core.method_names())}"
            )
        if self.resolution_m is not None and (not _is_number(self.resolution_m) or not self.resolution_m > 0):
            raise DexploreError(f"resolution_m must be a positive number of metres, got {self.resolution_m!r}")
        if self.height_band_m is not None:
            self.height_band_m = parse_height_band(self.height_band_m)
            if not self.env.lower().endswith(OCTOMAP_SUFFIXES):
                raise DexploreError(f"height_band_m slices an OctoMap map (.bt/.ot); env {self.env!r} is not "
                                    "one: drop --height-band")
        if self.profile is not None:
            load_profile(self.profile)  # a one-line error for an unknown name or a bad file
        self.lower(world_kind=None)  # checks every override against the C++ structs

    def lower(self, world_kind: Optional[str], world_defaults: Optional[Dict[str, Dict[str, Any]]] = None):
        """The C++ (EpisodeParams, MethodParams) for this config and world kind.

        Precedence: C++ defaults, then the kind's WORLD_DEFAULTS, then the
        world's own defaults (e.g. a DMCE scenario's), then the robot profile
        (the config's, else the kind's WORLD_PROFILES), then the config's values."""
        params = _core.RunParams()
        params.set("episode.duration_s", float(self.duration_s))
        merged: Dict[str, Dict[str, Any]] = {}
        for group, values in WORLD_DEFAULTS.get(world_kind or "", {}).items():
            merged.setdefault(group, {}).update({k: v for k, v in values.items() if params.has(f"{group}.{k}")})
        for group, values in (world_defaults or {}).items():
            merged.setdefault(group, {}).update(values)
        profile = self.profile if self.profile is not None else WORLD_PROFILES.get(world_kind or "")
        for group, values in (load_profile(profile) if profile else {}).items():
            merged.setdefault(group, {}).update(values)
        for group, values in self.params.items():
            merged.setdefault(group, {}).update(values)
        groups = params.groups()
        for group, values in merged.items():
            if group not in groups:
                raise DexploreError(f"unknown parameter group '{group}'; known: {', '.join(groups)}")
            for name, value in values.items():
                try:  # the C++ table checks the key, the value's type and the field's rule
                    params.set(f"{group}.{name}", value)
                except ValueError as err:
                    raise DexploreError(str(err)) from None
        from .policy_file import resolve_weights, shipped_policy_path

        if not params.get("marvel.weights"):  # "" = the policy shipped with the package, where there is one
            shipped = shipped_policy_path()
            if shipped.is_file():
                params.set("marvel.weights", str(shipped))
        else:  # a shipped policy's name (e.g. "turtlebot3") is its file
            params.set("marvel.weights", resolve_weights(params.get("marvel.weights")))
        episode = params.episode
        try:
            episode.validate()
        except ValueError as err:
            raise DexploreError(str(err)) from None
        return episode, params.method


def profile_names() -> List[str]:
    """The robot profiles shipped with the package."""
    return sorted(p.stem for p in PROFILES_DIR.glob("*.toml"))


def load_profile(profile: str) -> Dict[str, Dict[str, Any]]:
    """A robot profile's parameter groups: a shipped name, a .toml/.yaml file, or "none" ({})."""
    if not isinstance(profile, str) or not profile:
        raise DexploreError(f"profile must be a name ({', '.join(profile_names())}), a .toml file or 'none', "
                            f"got {profile!r}")
    if profile == "none":
        return {}
    shipped = PROFILES_DIR / f"{profile}.toml"
    path = shipped if shipped.is_file() else Path(profile)
    if not path.is_file():
        raise DexploreError(f"unknown profile '{profile}'; use one of {', '.join(profile_names())}, a .toml file "
                            "of parameter groups, or 'none'")
    stat = path.stat()
    return copy.deepcopy(_checked_profile(str(path.resolve()), stat.st_mtime_ns, stat.st_size))


@functools.lru_cache(maxsize=32)
def _checked_profile(path: str, mtime_ns: int, size: int) -> Dict[str, Dict[str, Any]]:
    """A profile file's checked tables, read once per version of the file (a sweep lowers
    thousands of configs; mtime and size in the key re-read an edited file)."""
    table = load_table(path)
    groups = known_groups()
    for group, values in table.items():
        if group not in groups or not isinstance(values, dict):
            raise DexploreError(f"{path}: a profile holds parameter tables ([robot], [base], [lidar], ...); "
                                f"'{group}' is not one (known groups: {', '.join(groups)})")
    return table


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def parse_start(value: Any) -> Tuple[float, float]:
    """'X,Y' or [X, Y] (metres) -> (x, y)."""
    try:
        if isinstance(value, str):
            parts = [float(p) for p in value.split(",")]
        else:
            parts = [float(p) for p in value]
        if len(parts) != 2 or not all(math.isfinite(p) for p in parts):
            raise ValueError
    except (TypeError, ValueError):
        raise DexploreError(f"start must be X,Y in metres (e.g. --start 10,12.5), got {value!r}") from None
    return parts[0], parts[1]


def world_duration_s(env: str, world_size_m: Optional[Tuple[float, float]] = None) -> float:
    """The duration a world suggests, seconds: the generator's (450 s; indoor: from its size), 450 s for map files."""
    if env in _core.world_kinds():
        return float(_core.suggested_duration_s(env, world_size_m or (0.0, 0.0)))
    return DEFAULT_DURATION_S


def parse_world_size(value: Any) -> Tuple[float, float]:
    """'WxH' or [W, H] (metres) -> (width, height)."""
    try:
        parts = [float(p) for p in (value.lower().split("x") if isinstance(value, str) else value)]
        if len(parts) != 2 or not all(math.isfinite(p) and p > 0 for p in parts):
            raise ValueError
    except (TypeError, ValueError, AttributeError):
        raise DexploreError(f"world size must be WIDTHxHEIGHT in metres (e.g. --world-size 30x20, or world_size_m = "
                            f"[30, 20]), got {value!r}") from None
    return parts[0], parts[1]


def parse_height_band(value: Any) -> Tuple[float, float]:
    """'Z_MIN,Z_MAX' or [Z_MIN, Z_MAX] (metres, Z_MIN < Z_MAX) -> (z_min, z_max)."""
    try:
        parts = [float(p) for p in (value.split(",") if isinstance(value, str) else value)]
        if len(parts) != 2 or not all(math.isfinite(p) for p in parts) or not parts[0] < parts[1]:
            raise ValueError
    except (TypeError, ValueError):
        raise DexploreError("height_band_m must be Z_MIN,Z_MAX in metres with Z_MIN < Z_MAX (e.g. --height-band "
                            f"0.05,0.4 for a TurtleBot3), got {value!r}") from None
    return parts[0], parts[1]


def parse_value(text: str) -> Any:
    """A --set value: JSON-ish literal (number, true/false, string)."""
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def load_table(path: "str | Path") -> Dict[str, Any]:
    """Read a TOML (.toml) or YAML (.yaml/.yml) file into a dict, with one-line errors."""
    p = Path(path)
    if not p.is_file():
        raise DexploreError(f"config file not found: {p}")
    text = p.read_text(encoding="utf-8")
    if p.suffix.lower() == ".toml":
        try:
            return tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise DexploreError(f"{p}: invalid TOML: {err}") from None
    if p.suffix.lower() in (".yaml", ".yml"):
        import yaml

        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as err:
            raise DexploreError(f"{p}: invalid YAML: {str(err).splitlines()[0]}") from None
        return data if data is not None else {}
    raise DexploreError(f"{p}: unknown config format; use .toml, .yaml or .yml")


def toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return json.dumps(str(v))
