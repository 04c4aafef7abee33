"""Loading ground truths from ROS map_server YAML + PGM/PNG and from bare images."""
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from dexplore import _core
from dexplore.maps import LoadedMap, MapError, load_map, load_map_image, load_map_yaml

FREE, OCC = 1, 2


def write_pgm(path: Path, pixels) -> Path:
    """Binary 8-bit PGM, as map_saver writes them; pixels[0] is the top row."""
    a = np.asarray(pixels, dtype=np.uint8)
    path.write_bytes(b"P5\n%d %d\n255\n" % (a.shape[1], a.shape[0]) + a.tobytes())
    return path


def write_yaml(path: Path, image: str, resolution=0.05, origin=(0.0, 0.0, 0.0), negate=0, occupied_thresh=0.65,
               free_thresh=0.196, extra: str = "") -> Path:
    path.write_text(
        f"image: {image}\nresolution: {resolution}\norigin: {list(origin)}\nnegate: {negate}\n"
        f"occupied_thresh: {occupied_thresh}\nfree_thresh: {free_thresh}\n{extra}"
    )
    return path


def nav2_map(tmp_path: Path, **yaml_kw) -> Path:
    # 3 rows x 4 columns; the obstacle pixel is the top-left one.
    write_pgm(tmp_path / "map.pgm", [[0, 254, 254, 205], [254, 254, 254, 205], [254, 254, 0, 254]])
    return write_yaml(tmp_path / "map.yaml", "map.pgm", **yaml_kw)


def test_top_left_pixel_ends_up_at_high_y_low_x(tmp_path):
    loaded = load_map(nav2_map(tmp_path, resolution=0.5, origin=(-1.5, 2.0, 0.0)))
    assert isinstance(loaded, LoadedMap) and isinstance(loaded.grid, _core.OccupancyGrid)
    grid = loaded.grid
    assert (grid.width, grid.height) == (4, 3)
    cells = grid.cells()
    assert cells[2, 0] == OCC  # grid row 2 is the highest y: the image's top row
    assert cells[0, 2] == OCC  # the image's bottom row holds the other obstacle
    assert cells[0, 0] == FREE
    centre = grid.geometry.cell_center(0, 2)
    assert centre[0] == pytest.approx(-1.25) and centre[1] == pytest.approx(3.25)
    ix, iy = grid.geometry.world_to_cell(np.array([-1.4, 3.4]))
    assert cells[iy, ix] == OCC


def test_origin_and_resolution(tmp_path):
    grid = load_map(nav2_map(tmp_path, resolution=0.05, origin=(-10.0, 4.5, 0.0))).grid
    assert grid.resolution == pytest.approx(0.05)
    assert tuple(grid.geometry.origin) == pytest.approx((-10.0, 4.5))


def test_nav2_trinary_pgm_unknown_is_occupied_and_counted(tmp_path):
    loaded = load_map(nav2_map(tmp_path))
    cells = np.flipud(loaded.grid.cells())  # back to image order
    expected = np.array([[OCC, FREE, FREE, OCC], [FREE, FREE, FREE, OCC], [FREE, FREE, OCC, FREE]])
    np.testing.assert_array_equal(cells, expected)
    assert loaded.unknown_cells == 2  # the two 205 pixels
    assert loaded.source == str(tmp_path / "map.yaml")


def test_default_thresholds_at_their_edges(tmp_path):
    # p = (255 - v) / 255: v = 89 -> 0.651 occupied, 90 -> 0.647 unknown,
    # 205 -> 0.19608 unknown, 206 -> 0.192 free.
    write_pgm(tmp_path / "t.pgm", [[89, 90, 205, 206]])
    loaded = load_map(write_yaml(tmp_path / "t.yaml", "t.pgm"))
    np.testing.assert_array_equal(loaded.grid.cells()[0], [OCC, OCC, OCC, FREE])
    assert loaded.unknown_cells == 2


def test_custom_thresholds(tmp_path):
    # occupied above 0.5, free below 0.4: v=127 -> 0.502, 128 -> 0.498, 152 -> 0.404, 154 -> 0.396.
    write_pgm(tmp_path / "t.pgm", [[127, 128, 152, 154]])
    loaded = load_map(write_yaml(tmp_path / "t.yaml", "t.pgm", occupied_thresh=0.5, free_thresh=0.4))
    np.testing.assert_array_equal(loaded.grid.cells()[0], [OCC, OCC, OCC, FREE])
    assert loaded.unknown_cells == 2


def test_negate_inverts_the_shades(tmp_path):
    write_pgm(tmp_path / "n.pgm", [[0, 255]])
    plain = load_map(write_yaml(tmp_path / "plain.yaml", "n.pgm", negate=0)).grid.cells()[0]
    negated = load_map(write_yaml(tmp_path / "neg.yaml", "n.pgm", negate=1)).grid.cells()[0]
    np.testing.assert_array_equal(plain, [OCC, FREE])
    np.testing.assert_array_equal(negated, [FREE, OCC])


def test_rgb_uses_the_channel_mean_like_map_server(tmp_path):
    # Yellow: channel mean 170 -> p = 0.333 unknown (a luminance conversion would give 226 -> free).
    rgb = np.array([[[255, 255, 0], [255, 255, 255], [0, 0, 0]]], dtype=np.uint8)
    Image.fromarray(rgb, "RGB").save(tmp_path / "c.png")
    loaded = load_map(write_yaml(tmp_path / "c.yaml", "c.png"))
    np.testing.assert_array_equal(loaded.grid.cells()[0], [OCC, FREE, OCC])
    assert loaded.unknown_cells == 1


def test_alpha_trinary_averages_alpha_scale_marks_transparent_unknown(tmp_path):
    # White transparent: trinary mean(255, 255, 255, 0) = 191.25 -> p = 0.25 unknown;
    # scale: not opaque -> unknown. White opaque is free in both; black opaque occupied.
    rgba = np.array([[[255, 255, 255, 0], [255, 255, 255, 255], [0, 0, 0, 255]]], dtype=np.uint8)
    Image.fromarray(rgba, "RGBA").save(tmp_path / "a.png")
    for mode in ("trinary", "scale"):
        loaded = load_map(write_yaml(tmp_path / f"{mode}.yaml", "a.png", extra=f"mode: {mode}\n"))
        np.testing.assert_array_equal(loaded.grid.cells()[0], [OCC, FREE, OCC], err_msg=mode)
        assert loaded.unknown_cells == 1, mode
    # A grey opaque pixel that trinary calls free stays free in scale mode.
    la = np.array([[[250, 255], [250, 128]]], dtype=np.uint8)
    Image.fromarray(la, "LA").save(tmp_path / "la.png")
    tri = load_map(write_yaml(tmp_path / "la_t.yaml", "la.png"))
    sca = load_map(write_yaml(tmp_path / "la_s.yaml", "la.png", extra="mode: scale\n"))
    # trinary: (3*250 + 128)/4 = 219.5 -> p = 0.139 free; scale: half transparent -> unknown.
    np.testing.assert_array_equal(tri.grid.cells()[0], [FREE, FREE])
    np.testing.assert_array_equal(sca.grid.cells()[0], [FREE, OCC])
    assert (tri.unknown_cells, sca.unknown_cells) == (0, 1)


def test_raw_mode_reads_percentages(tmp_path):
    write_pgm(tmp_path / "r.pgm", [[0, 100, 50, 255, 10]])
    loaded = load_map(write_yaml(tmp_path / "r.yaml", "r.pgm", extra="mode: raw\n"))
    np.testing.assert_array_equal(loaded.grid.cells()[0], [FREE, OCC, OCC, OCC, FREE])
    assert loaded.unknown_cells == 2  # 50 % is between the thresholds; 255 is "unknown"


def test_image_path_is_relative_to_the_yaml(tmp_path, monkeypatch):
    (tmp_path / "maps" / "img").mkdir(parents=True)
    write_pgm(tmp_path / "maps" / "img" / "floor.pgm", [[0, 254]])
    yaml_path = write_yaml(tmp_path / "maps" / "floor.yaml", "img/floor.pgm")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    np.testing.assert_array_equal(load_map_yaml(yaml_path).grid.cells()[0], [OCC, FREE])


def test_optional_yaml_keys_default(tmp_path):
    write_pgm(tmp_path / "m.pgm", [[0, 205, 254]])
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n")
    loaded = load_map(tmp_path / "m.yaml")
    np.testing.assert_array_equal(loaded.grid.cells()[0], [OCC, OCC, FREE])
    assert loaded.unknown_cells == 1


def test_bare_png_with_resolution(tmp_path):
    grey = np.array([[0, 255, 255], [255, 255, 205]], dtype=np.uint8)
    Image.fromarray(grey, "L").save(tmp_path / "bare.png")
    loaded = load_map(tmp_path / "bare.png", resolution=0.2)
    assert loaded.grid.resolution == pytest.approx(0.2)
    assert tuple(loaded.grid.geometry.origin) == (0.0, 0.0)
    np.testing.assert_array_equal(loaded.grid.cells(), [[FREE, FREE, OCC], [OCC, FREE, FREE]])
    assert loaded.unknown_cells == 1
    shifted = load_map_image(tmp_path / "bare.png", 0.2, origin=(3.0, -1.0), negate=True)
    assert tuple(shifted.grid.geometry.origin) == (3.0, -1.0)
    assert shifted.grid.cells()[1, 0] == FREE  # black is free when negated


def test_bare_pgm_keeps_unknown_count(tmp_path):
    write_pgm(tmp_path / "bare.pgm", [[205] * 5, [254] * 5])
    loaded = load_map(tmp_path / "bare.pgm", resolution=0.5)
    assert loaded.unknown_cells == 5
    assert (loaded.grid.cells() == OCC).sum() == 5


def assert_map_error(match_parts, call, *args, **kwargs):
    with pytest.raises(MapError) as info:
        call(*args, **kwargs)
    msg = str(info.value)
    assert isinstance(info.value, ValueError)
    assert "\n" not in msg, msg
    for part in match_parts:
        assert part in msg, f"{part!r} not in {msg!r}"
    return msg


def test_error_missing_files(tmp_path):
    assert_map_error(["nope.yaml", "not found"], load_map, tmp_path / "nope.yaml")
    assert_map_error(["nope.pgm", "not found"], load_map, tmp_path / "nope.pgm", resolution=0.1)
    write_yaml(tmp_path / "m.yaml", "missing.pgm")
    assert_map_error(["m.yaml", "missing.pgm", "relative to the YAML"], load_map, tmp_path / "m.yaml")


def test_error_corrupt_image(tmp_path):
    (tmp_path / "bad.png").write_bytes(b"\x89PNG\r\n\x1a\nthis is not a png")
    write_yaml(tmp_path / "m.yaml", "bad.png")
    assert_map_error(["m.yaml", "bad.png", "cannot read image"], load_map, tmp_path / "m.yaml")
    (tmp_path / "trunc.pgm").write_bytes(b"P5\n10 10\n255\n" + bytes(20))
    assert_map_error(["trunc.pgm", "cannot read image"], load_map, tmp_path / "trunc.pgm", resolution=0.1)


def test_error_yaml_missing_keys_are_named(tmp_path):
    (tmp_path / "m.yaml").write_text("image: m.pgm\nnegate: 0\n")
    msg = assert_map_error(["m.yaml", "missing key(s)", "resolution", "origin"], load_map, tmp_path / "m.yaml")
    assert "image," not in msg.split("missing key(s)")[1].split(";")[0]
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    assert_map_error(["list.yaml", "image"], load_map, tmp_path / "list.yaml")
    (tmp_path / "syntax.yaml").write_text("image: [unclosed\nresolution: 0.1\n")
    assert_map_error(["syntax.yaml", "not valid YAML"], load_map, tmp_path / "syntax.yaml")


@pytest.mark.parametrize("resolution", [0, -0.05, "'fine'", ".nan", "true"])
def test_error_bad_resolution(tmp_path, resolution):
    write_pgm(tmp_path / "m.pgm", [[0]])
    write_yaml(tmp_path / "m.yaml", "m.pgm", resolution=resolution)
    assert_map_error(["m.yaml", "resolution must be a positive number"], load_map, tmp_path / "m.yaml")


def test_error_bad_resolution_bare_image(tmp_path):
    write_pgm(tmp_path / "m.pgm", [[0]])
    assert_map_error(["m.pgm", "needs a resolution", "--resolution", "resolution_m"], load_map, tmp_path / "m.pgm")
    assert_map_error(["m.pgm", "resolution must be a positive number"], load_map, tmp_path / "m.pgm", resolution=-1)


@pytest.mark.parametrize(
    "occ, free, expected",
    [(0.3, 0.7, "free_thresh 0.7 > occupied_thresh 0.3"), (1.5, 0.1, "occupied_thresh must be a number in [0, 1]"),
     (0.65, -0.1, "free_thresh must be a number in [0, 1]"), ("'high'", 0.1, "occupied_thresh")],
)
def test_error_bad_thresholds(tmp_path, occ, free, expected):
    write_pgm(tmp_path / "m.pgm", [[0]])
    write_yaml(tmp_path / "m.yaml", "m.pgm", occupied_thresh=occ, free_thresh=free)
    assert_map_error(["m.yaml", expected], load_map, tmp_path / "m.yaml")


def test_error_nonzero_yaw_is_unsupported(tmp_path):
    write_pgm(tmp_path / "m.pgm", [[0]])
    write_yaml(tmp_path / "m.yaml", "m.pgm", origin=(0.0, 0.0, 0.5))
    assert_map_error(["m.yaml", "yaw", "not supported", "set yaw to 0"], load_map, tmp_path / "m.yaml")


def test_error_other_bad_fields(tmp_path):
    write_pgm(tmp_path / "m.pgm", [[0]])
    write_yaml(tmp_path / "o.yaml", "m.pgm", origin=(1.0,))
    assert_map_error(["o.yaml", "origin must be [x, y, yaw]"], load_map, tmp_path / "o.yaml")
    write_yaml(tmp_path / "n.yaml", "m.pgm", negate=2)
    assert_map_error(["n.yaml", "negate must be 0 or 1"], load_map, tmp_path / "n.yaml")
    write_yaml(tmp_path / "mode.yaml", "m.pgm", extra="mode: fancy\n")
    assert_map_error(["mode.yaml", "trinary, scale, raw"], load_map, tmp_path / "mode.yaml")
    (tmp_path / "m.jpg").write_bytes(b"")
    assert_map_error(["m.jpg", "unsupported map file type"], load_map, tmp_path / "m.jpg")


def test_error_yaml_with_a_conflicting_resolution(tmp_path):
    path = nav2_map(tmp_path, resolution=0.05)
    assert load_map(path, resolution=0.05).grid.resolution == pytest.approx(0.05)
    assert_map_error(["map.yaml", "resolution 0.05", "not resampled"], load_map, path, resolution=0.5)
