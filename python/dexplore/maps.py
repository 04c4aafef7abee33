"""Ground truths loaded from map files: a ROS map_server YAML + PGM/PNG, or a bare image.

The YAML format is the one ``map_server`` (ROS 1) and ``nav2_map_server`` (ROS 2)
read::

    image: office.pgm          # relative to the YAML file
    resolution: 0.05           # metres per pixel
    origin: [-10.0, -5.0, 0.0] # x, y (m) of the lower-left corner of the lower-left pixel, yaw (rad)
    negate: 0
    occupied_thresh: 0.65
    free_thresh: 0.196
    mode: trinary              # optional: trinary (default), scale or raw

Each pixel is turned into a grey value v in 0..255 the way map_server does it:
the mean of the R, G, B channels (greyscale images: the value itself); in
``trinary`` mode an alpha channel is averaged in with the colours. The occupancy
probability is p = (255 - v) / 255, or v / 255 with ``negate``; p >
occupied_thresh is occupied, p < free_thresh is free, anything else is unknown.
In ``scale`` mode a pixel that is not fully opaque is unknown. In ``raw`` mode v
itself is the occupancy in percent (0..100, ``negate`` is ignored as in Nav2):
p = v / 100 with the same thresholds, and v > 100 is unknown. Nav2's saved maps
(254 free, 0 occupied, 205 unknown) load as free / occupied / unknown with the
default thresholds.

Image row 0 is the top of the map; the grid's row 0 is the lowest y, so rows are
flipped. **Unknown cells are treated as occupied**: a ground truth has no
unknown space, and space nobody mapped is not explorable. Their number is kept
in :attr:`LoadedMap.unknown_cells`.

Errors are :class:`MapError` (a ``ValueError``) with a one-line message naming
the file and the fix.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ._core import OccupancyGrid

#: map_server's usual thresholds, also used for bare images.
DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.196
MODES = ("trinary", "scale", "raw")
YAML_SUFFIXES = (".yaml", ".yml")
IMAGE_SUFFIXES = (".pgm", ".png")
_REQUIRED_KEYS = ("image", "resolution", "origin")

_FREE, _OCCUPIED = 1, 2
PathLike = Union[str, Path]


class MapError(ValueError):
    """A map file that cannot be loaded; the message names the file and the fix."""


@dataclasses.dataclass(frozen=True)
class LoadedMap:
    """A ground truth read from a file."""

    grid: OccupancyGrid
    """Free/occupied cells only (unknown pixels became occupied), row 0 = lowest y."""
    source: str
    """The file the map was loaded from (the YAML for a map_server map)."""
    unknown_cells: int
    """How many cells were unknown in the file (and are occupied in ``grid``)."""


def load_map(
    path: PathLike,
    resolution: Optional[float] = None,
    origin: Optional[Sequence[float]] = None,
) -> LoadedMap:
    """Loads a map_server YAML (.yaml/.yml) or a bare PGM/PNG image.

    For a bare image ``resolution`` (metres per pixel) is required and
    ``origin`` (x, y of the lower-left corner, metres) defaults to (0, 0). For a
    YAML both come from the file; passing a different value is an error (maps
    are not resampled).
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix in YAML_SUFFIXES:
        loaded = load_map_yaml(p)
        res = loaded.grid.resolution
        if resolution is not None and not math.isclose(float(resolution), res, rel_tol=1e-9, abs_tol=0.0):
            raise MapError(
                f"{p}: the YAML sets resolution {res} m but resolution={resolution} was also given; "
                "omit it (maps are not resampled)"
            )
        if origin is not None:
            own = tuple(float(v) for v in loaded.grid.geometry.origin)
            if len(origin) < 2 or any(not math.isclose(float(a), b, abs_tol=1e-9) for a, b in zip(origin, own)):
                raise MapError(f"{p}: the YAML sets origin {list(own)} but origin={list(origin)} was also given; omit it")
        return loaded
    if suffix in IMAGE_SUFFIXES:
        if resolution is None:
            raise MapError(f"{p}: a bare image needs a resolution; pass --resolution <metres per pixel> "
                           "(resolution_m in a config) or use a map_server YAML")
        return load_map_image(p, resolution, origin if origin is not None else (0.0, 0.0))
    raise MapError(f"{p}: unsupported map file type '{p.suffix}'; use a map_server YAML (.yaml) or a .pgm/.png image")


def load_map_yaml(path: PathLike) -> LoadedMap:
    """Loads a ROS map_server YAML and the image it names (relative to the YAML).

    Required keys: image, resolution, origin. Optional: negate (0),
    occupied_thresh (0.65), free_thresh (0.196), mode (trinary). A nonzero
    origin yaw is rejected (rotated maps are not supported).
    """
    import yaml

    p = Path(path)
    text = _read_text(p)
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise MapError(f"{p}: not valid YAML ({_one_line(err)}); fix the syntax") from None
    if not isinstance(doc, Mapping):
        raise MapError(f"{p}: expected a map_server YAML mapping with keys {', '.join(_REQUIRED_KEYS)}")
    missing = [k for k in _REQUIRED_KEYS if k not in doc]
    if missing:
        raise MapError(f"{p}: missing key(s) {', '.join(missing)}; a map_server YAML needs "
                       f"{', '.join(_REQUIRED_KEYS)} (negate, occupied_thresh, free_thresh, mode are optional)")
    image = doc["image"]
    if not isinstance(image, str) or not image:
        raise MapError(f"{p}: 'image' must be a file name, got {image!r}")
    resolution = _positive_resolution(doc["resolution"], p)
    origin = _origin(doc["origin"], p)
    negate = _negate(doc.get("negate", 0), p)
    occ_th = _threshold(doc.get("occupied_thresh", DEFAULT_OCCUPIED_THRESH), "occupied_thresh", p)
    free_th = _threshold(doc.get("free_thresh", DEFAULT_FREE_THRESH), "free_thresh", p)
    mode = doc.get("mode", "trinary")
    if mode not in MODES:
        raise MapError(f"{p}: mode must be one of {', '.join(MODES)}, got {mode!r}")
    image_path = Path(image) if Path(image).is_absolute() else p.parent / image
    if not image_path.is_file():
        raise MapError(f"{p}: image '{image}' not found (looked for {image_path}); "
                       "image paths are relative to the YAML file")
    return _build(image_path, resolution, origin, negate, occ_th, free_th, mode, source=str(p))


def load_map_image(
    path: PathLike,
    resolution: float,
    origin: Sequence[float] = (0.0, 0.0),
    *,
    negate: bool = False,
    occupied_thresh: float = DEFAULT_OCCUPIED_THRESH,
    free_thresh: float = DEFAULT_FREE_THRESH,
    mode: str = "trinary",
) -> LoadedMap:
    """Loads a bare PGM/PNG with the given resolution (m/pixel) and origin (x, y of the lower-left corner, m)."""
    p = Path(path)
    if not p.is_file():
        raise MapError(f"map file not found: {p}; check the path")
    res = _positive_resolution(resolution, p)
    org = _origin(origin, p)
    occ_th = _threshold(occupied_thresh, "occupied_thresh", p)
    free_th = _threshold(free_thresh, "free_thresh", p)
    if mode not in MODES:
        raise MapError(f"{p}: mode must be one of {', '.join(MODES)}, got {mode!r}")
    return _build(p, res, org, bool(negate), occ_th, free_th, mode, source=str(p))


# ---------------------------------------------------------------- internals


def _build(image_path: Path, resolution: float, origin: Tuple[float, float], negate: bool, occ_th: float,
           free_th: float, mode: str, source: str) -> LoadedMap:
    if free_th > occ_th:
        raise MapError(f"{source}: thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1, "
                       f"got free_thresh {free_th} > occupied_thresh {occ_th}")
    grey, opaque = _read_grey(image_path, mode, source)
    if mode == "raw":
        value = np.rint(grey * 255.0)
        known = value <= 100.0
        p = np.where(known, value / 100.0, 0.5)
    else:
        p = grey if negate else 1.0 - grey
        known = opaque if mode == "scale" else np.ones_like(p, dtype=bool)
    occupied = known & (p > occ_th)
    free = known & (p < free_th) & ~occupied
    unknown = ~(occupied | free)
    cells = np.where(free, _FREE, _OCCUPIED).astype(np.uint8)
    cells = np.ascontiguousarray(np.flipud(cells))  # image row 0 is the top; grid row 0 the lowest y
    grid = OccupancyGrid(cells, resolution, np.array(origin, dtype=float))
    return LoadedMap(grid=grid, source=source, unknown_cells=int(unknown.sum()))


def _read_grey(path: Path, mode: str, source: str) -> Tuple[np.ndarray, np.ndarray]:
    """Grey level in [0, 1] per pixel (map_server's channel mean) and a fully-opaque mask."""
    from PIL import Image

    try:
        with Image.open(path) as img:
            img.load()
            if img.mode in ("I;16", "I;16B", "I;16L", "I"):
                grey = np.clip(np.asarray(img, dtype=np.float64) / 65535.0, 0.0, 1.0)
                return grey, np.ones(grey.shape, dtype=bool)
            if img.mode not in ("L", "RGB", "RGBA"):
                has_alpha = img.mode in ("LA", "PA", "La") or "transparency" in img.info
                img = img.convert("RGBA" if has_alpha else "RGB")
            arr = np.asarray(img, dtype=np.float64)
    except Exception as err:  # Pillow raises many types for corrupt or truncated files
        raise MapError(f"{source}: cannot read image {path.name} ({_one_line(err)}); "
                       "use an 8-bit greyscale PGM or PNG") from None
    if arr.ndim == 2:
        return arr / 255.0, np.ones(arr.shape, dtype=bool)
    if arr.size == 0:
        raise MapError(f"{source}: image {path.name} is empty; use a non-empty PGM or PNG")
    colour = arr[..., :3]
    if arr.shape[-1] == 4:
        alpha = arr[..., 3]
        opaque = alpha >= 255.0
        if mode == "trinary":  # map_server averages alpha in with the colours in trinary mode
            return arr.mean(axis=-1) / 255.0, opaque
        return colour.mean(axis=-1) / 255.0, opaque
    return colour.mean(axis=-1) / 255.0, np.ones(arr.shape[:2], dtype=bool)


def _read_text(p: Path) -> str:
    if not p.is_file():
        raise MapError(f"map file not found: {p}; check the path")
    try:
        return p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise MapError(f"{p}: cannot read the YAML ({_one_line(err)}); save it as UTF-8 text") from None


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v))


def _positive_resolution(v: Any, p: Path) -> float:
    if not _is_number(v) or float(v) <= 0.0:
        raise MapError(f"{p}: resolution must be a positive number of metres per pixel, got {v!r}")
    return float(v)


def _origin(v: Any, p: Path) -> Tuple[float, float]:
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if not isinstance(v, (list, tuple)) or len(v) not in (2, 3) or not all(_is_number(x) for x in v):
        raise MapError(f"{p}: origin must be [x, y, yaw] (metres, metres, radians), got {v!r}")
    if len(v) == 3 and abs(float(v[2])) > 1e-9:
        raise MapError(f"{p}: origin yaw {v[2]} rad is not supported (rotated maps); "
                       "rotate the image to be axis-aligned and set yaw to 0")
    return float(v[0]), float(v[1])


def _negate(v: Any, p: Path) -> bool:
    if isinstance(v, bool):
        return v
    if isinstance(v, int) and v in (0, 1):
        return bool(v)
    raise MapError(f"{p}: negate must be 0 or 1, got {v!r}")


def _threshold(v: Any, name: str, p: Path) -> float:
    if not _is_number(v) or not 0.0 <= float(v) <= 1.0:
        raise MapError(f"{p}: {name} must be a number in [0, 1], got {v!r}")
    return float(v)


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split()) or type(err).__name__


#: The grey levels map_saver writes (Nav2's saved maps): free, occupied, unknown.
SAVED_FREE, SAVED_OCCUPIED, SAVED_UNKNOWN = 254, 0, 205


def write_map_yaml(yaml_path: PathLike, cells: np.ndarray, resolution: float,
                   origin: Sequence[float]) -> Tuple[Path, Path]:
    """Writes a 0/1/2 (unknown/free/occupied) grid, row 0 = lowest y, as a map_server map: the YAML and,
    beside it, its image (PNG, same stem), in the grey levels map_saver uses (254 free, 0 occupied, 205
    unknown; trinary, negate 0, the default thresholds), so load_map_yaml and Nav2 read it back.
    Returns (yaml path, image path)."""
    from io import BytesIO

    from PIL import Image

    from .io import write_atomic

    y = Path(yaml_path)
    image = y.with_suffix(".png")
    grey = np.full(cells.shape, SAVED_UNKNOWN, dtype=np.uint8)
    grey[cells == _FREE] = SAVED_FREE
    grey[cells == _OCCUPIED] = SAVED_OCCUPIED
    buf = BytesIO()
    Image.fromarray(np.ascontiguousarray(np.flipud(grey)), mode="L").save(buf, format="PNG")
    write_atomic(image, buf.getvalue())
    write_atomic(y, (f"image: {image.name}\nmode: trinary\nresolution: {float(resolution)!r}\n"
                     f"origin: [{float(origin[0])!r}, {float(origin[1])!r}, 0.0]\nnegate: 0\n"
                     f"occupied_thresh: {DEFAULT_OCCUPIED_THRESH}\nfree_thresh: {DEFAULT_FREE_THRESH}\n"))
    return y, image
