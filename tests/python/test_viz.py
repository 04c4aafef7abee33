"""Seeing runs: MCAP recordings read back with the mcap reader, the live Foxglove
server over a real WebSocket, animations, the shipped layout, and bad input."""
import asyncio
import base64
import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from dexplore.config import EpisodeConfig
from dexplore.episode import run_episode
from dexplore.errors import DexploreError

pytest.importorskip("foxglove", reason="the viz extra is part of the test install")
from dexplore.viz import foxglove_out as fo  # noqa: E402
from dexplore.viz.inspect_mcap import decoded, iter_messages, summarize  # noqa: E402
from dexplore.viz.record import EpisodeRecorder  # noqa: E402

ROBOTS = 3
DURATION = 30.0


def small_config(**kw) -> EpisodeConfig:
    cfg = EpisodeConfig(env="forest", robots=ROBOTS, duration_s=DURATION, seed=3, **kw)
    cfg.validate()
    return cfg


def cli(*args, timeout=300, **kw):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True,
                          timeout=timeout, **kw)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp("rec")
    cfg = small_config()
    plain = run_episode(cfg)
    result = run_episode(cfg, observers=[EpisodeRecorder(out / "ep.mcap", ppi_robot=1)])
    return out / "ep.mcap", result, plain


def test_recording_does_not_change_the_episode(recorded):
    _, result, plain = recorded
    for key in ("coverage_final", "overlap", "knowledge_mean", "payload_kBps", "decisions"):
        assert result.metrics[key] == plain.metrics[key], key


def test_recording_has_every_channel_with_its_schema(recorded):
    path, result, _ = recorded
    s = summarize(path)
    assert s.complete
    expected = {
        fo.TOPIC_TRUTH: "foxglove.Grid", fo.TOPIC_TEAM_MAP: "foxglove.Grid", fo.TOPIC_TF: "foxglove.FrameTransforms",
        fo.TOPIC_ROBOTS: "foxglove.SceneUpdate", fo.TOPIC_TRAJECTORIES: "foxglove.SceneUpdate",
        fo.TOPIC_PLANS: "foxglove.SceneUpdate", fo.TOPIC_RADIO: "foxglove.SceneUpdate",
        fo.TOPIC_EVENTS: "foxglove.Log", fo.TOPIC_DECISIONS: "foxglove.Log",
        fo.TOPIC_DECISION_RECORDS: fo.SCHEMA_DECISION, fo.TOPIC_METRICS: fo.SCHEMA_METRICS,
        fo.ppi_topic(1): "foxglove.Grid",
    }
    for i in range(ROBOTS):
        expected[fo.belief_topic(i)] = "foxglove.Grid"
        expected[fo.held_plans_topic(i)] = "foxglove.SceneUpdate"
    assert {t: c.schema for t, c in s.channels.items()} == expected
    assert s.metadata["dexplore"]["method"] == "dmce+ppi+mh"
    assert s.metadata["dexplore"]["seed"] == "3"


def test_message_counts_follow_the_rates(recorded):
    path, result, _ = recorded
    c = summarize(path).channels
    assert c[fo.TOPIC_TRUTH].messages == 1
    # Poses every 0.5 s from the first step to the end; everything else every 1 s, plus the final frame.
    assert c[fo.TOPIC_TF].messages == pytest.approx(DURATION / 0.5, abs=2)
    full = c[fo.TOPIC_METRICS].messages
    assert full == pytest.approx(DURATION / 1.0, abs=2)
    for topic in (fo.TOPIC_PLANS, fo.TOPIC_RADIO, fo.TOPIC_TRAJECTORIES, fo.ppi_topic(1),
                  *[fo.held_plans_topic(i) for i in range(ROBOTS)]):
        assert c[topic].messages == full, topic
    # Maps only when they changed: while the team explores, that is every full frame.
    for topic in (fo.TOPIC_TEAM_MAP, *[fo.belief_topic(i) for i in range(ROBOTS)]):
        assert full - 3 <= c[topic].messages <= full, topic
    # Every decision of the episode, once, in both the log and the records.
    assert c[fo.TOPIC_DECISIONS].messages == len(result.decisions) > 0
    assert c[fo.TOPIC_DECISION_RECORDS].messages == len(result.decisions)
    assert c[fo.TOPIC_EVENTS].messages > 0
    for topic, ch in c.items():
        assert ch.monotonic, topic
        assert ch.last_ns <= int(DURATION * 1e9) + 1, topic


def test_grids_match_the_world(recorded):
    path, result, _ = recorded
    truth = result.world.truth
    (_, t_grid), = list(decoded(path, fo.TOPIC_TRUTH))
    assert t_grid.column_count == truth.width
    assert len(t_grid.data) == truth.width * truth.height
    assert t_grid.cell_size.x == pytest.approx(truth.resolution)
    *_, (t_ns, team) = decoded(path, fo.TOPIC_TEAM_MAP)
    h, w = result.team_map.shape
    assert team.column_count == w and len(team.data) == w * h and team.row_stride == w
    assert team.cell_size.x == pytest.approx(result.belief_resolution_m)
    # The last team map is the episode's final team map, in the grid encoding (0 free, 50 unknown, 100 occupied).
    values = np.frombuffer(team.data, dtype=np.uint8).reshape(h, w)
    expect = np.select([result.team_map == 0, result.team_map == 1], [50, 0], 100)
    assert np.array_equal(values, expect)
    fields = [np.frombuffer(m.data, dtype="<f4") for _, m in decoded(path, fo.ppi_topic(1))]
    assert all(f.size == w * h and np.all(np.isfinite(f)) and f.min() >= 0 for f in fields)
    assert max(f.max() for f in fields) > 0  # peers' plans do shape robot 1's field


def test_poses_plans_and_metrics_are_the_episode_s(recorded):
    path, result, _ = recorded
    *_, (_, tf) = decoded(path, fo.TOPIC_TF)
    assert [t.child_frame_id for t in tf.transforms] == [f"robot{i}" for i in range(ROBOTS)]
    for i, t in enumerate(tf.transforms):
        assert t.parent_frame_id == "map"
        assert (t.translation.x, t.translation.y) == pytest.approx(tuple(result.trajectories[i][-1]), abs=1e-9)
    *_, (_, metrics) = decoded(path, fo.TOPIC_METRICS)
    assert metrics["coverage"] == pytest.approx(result.metrics["coverage_final"])
    assert metrics["payload_kBps"] == pytest.approx(result.metrics["payload_kBps"])
    records = [m for _, m in decoded(path, fo.TOPIC_DECISION_RECORDS)]
    assert sorted((r["robot"], r["time_s"], r["kind"]) for r in records) == \
        sorted((d["robot"], d["time_s"], d["kind"]) for d in result.decisions)
    plans = [u for _, u in decoded(path, fo.held_plans_topic(0))]
    held = [{kv.key: kv.value for kv in e.metadata} for u in plans for e in u.entities]
    assert held and all(int(h["source"]) != 0 and int(h["hop_count"]) >= 0 and float(h["age_s"]) >= 0 for h in held)


def test_same_seed_same_recording(recorded, tmp_path):
    path, _, _ = recorded
    run_episode(small_config(), observers=[EpisodeRecorder(tmp_path / "again.mcap", ppi_robot=1)])
    a = [(ch.topic, m.log_time, m.data) for _, ch, m in iter_messages(path)]
    b = [(ch.topic, m.log_time, m.data) for _, ch, m in iter_messages(tmp_path / "again.mcap")]
    assert a == b


def test_decimate_keeps_the_ends_and_bounds_the_size():
    pts = np.column_stack([np.arange(1000.0), np.zeros(1000)])
    d = fo.decimate(pts, limit=256)
    assert len(d) <= 257 and d[0, 0] == 0 and d[-1, 0] == 999
    assert np.array_equal(fo.decimate(pts[:100], limit=256), pts[:100])


def test_run_record_and_animate_from_the_cli(tmp_path, monkeypatch):
    proc = cli("run", "--env", "open", "--robots", "2", "--duration", "20", "--out", str(tmp_path / "r"),
               "--record", str(tmp_path / "r" / "ep.mcap"), "--animate", str(tmp_path / "r" / "ep.gif"),
               "--no-picture", "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert summarize(tmp_path / "r" / "ep.mcap").complete
    assert not (tmp_path / "r" / "ep.mcap.part").exists()
    from PIL import Image

    with Image.open(tmp_path / "r" / "ep.gif") as gif:
        assert gif.n_frames == pytest.approx(20 / 2 + 1, abs=1)
    assert "wrote" in proc.stderr and proc.stderr.count("\r") == 0  # --quiet: no progress line


def test_mp4_without_ffmpeg_falls_back_to_gif(tmp_path, monkeypatch, capsys):
    import shutil

    from dexplore.viz import animate

    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert animate.animation_path(tmp_path / "x.mp4") == tmp_path / "x.gif"
    assert "ffmpeg" in capsys.readouterr().err
    with pytest.raises(DexploreError, match="use a .gif or .mp4"):
        animate.animation_path(tmp_path / "x.avi")


@pytest.mark.skipif(__import__("shutil").which("ffmpeg") is None, reason="ffmpeg is not installed")
def test_mp4_with_ffmpeg(tmp_path):
    from dexplore.viz.animate import EpisodeAnimator

    anim = EpisodeAnimator(tmp_path / "x.mp4")
    run_episode(small_config(), observers=[anim])
    assert anim.written == tmp_path / "x.mp4" and anim.written.stat().st_size > 1000


def test_without_ffmpeg_the_gif_fallback_is_said_once(tmp_path, monkeypatch, capsys):
    from dexplore.viz import animate

    monkeypatch.setattr(animate.shutil, "which", lambda name: None)
    anim = animate.EpisodeAnimator(tmp_path / "x.mp4")
    run_episode(small_config(), observers=[anim])
    assert anim.written == tmp_path / "x.gif" and anim.written.is_file()
    assert capsys.readouterr().err.count("ffmpeg is not installed") == 1


@pytest.mark.parametrize("args, message", [
    (["--record", "{tmp}/file.txt/x.mcap"], "cannot create its directory"),
    (["--record", "{tmp}"], "is a directory"),
    (["--record", "{tmp}/x.mcap", "--record-ppi", "7"], "no such robot"),
    (["--record", "{tmp}/x.mcap", "--record-ppi", "0", "--method", "mcts"], "has no PPI field"),
    (["--record-ppi", "0"], "needs --record"),
    (["--pace", "2"], "--pace paces the --live view"),
    (["--animate", "{tmp}/x.webm"], "use a .gif or .mp4"),
    (["--live", "--port", "70000"], "must be in 0..65535"),
])
def test_bad_viewer_options_give_one_line_errors(tmp_path, args, message):
    (tmp_path / "file.txt").write_text("x")
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    proc = cli("run", "--robots", "2", "--duration", "5", "--out", str(tmp_path / "out"), "--quiet", *args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr


def test_a_killed_recording_is_readable_up_to_its_last_chunk(tmp_path):
    out = tmp_path / "killed.mcap"
    partial = tmp_path / "killed.mcap.part"
    proc = subprocess.Popen([sys.executable, "-m", "dexplore.cli", "run", "--env", "forest", "--robots", "5",
                             "--duration", "450", "--set", "episode.stop_coverage=1", "--out", str(tmp_path / "o"),
                             "--record", str(out), "--quiet", "--no-picture"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and (not partial.exists() or partial.stat().st_size < 300_000):
        time.sleep(0.05)
        assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not out.exists() and partial.exists()
    s = summarize(partial)
    assert not s.complete
    assert s.channels[fo.TOPIC_TF].messages > 10
    for topic, ch in s.channels.items():
        assert ch.monotonic, topic
    # What was read decodes: the grids are whole.
    *_, (_, team) = decoded(partial, fo.TOPIC_TEAM_MAP)
    assert len(team.data) == team.column_count * (len(team.data) // team.column_count) > 0
    # `dexplore log` picks the reader by the file's magic bytes, so the .part file reads as MCAP.
    shown = subprocess.run([sys.executable, "-m", "dexplore.cli", "log", str(partial), "--json"],
                           capture_output=True, text=True, timeout=120)
    assert shown.returncode == 0, shown.stderr
    assert json.loads(shown.stdout)["complete"] is False


def test_the_shipped_layout_is_the_generated_one():
    from dexplore.viz.layout import layout_json

    shipped = Path(__file__).resolve().parents[2] / "docs" / "foxglove" / "dexplore.json"
    assert shipped.read_text() == layout_json(), "regenerate: python -m dexplore.viz.layout docs/foxglove/dexplore.json"
    layout = json.loads(shipped.read_text())
    text = json.dumps(layout)
    for topic in (fo.TOPIC_TEAM_MAP, fo.TOPIC_DECISIONS, fo.TOPIC_EVENTS, f"{fo.TOPIC_METRICS}.coverage"):
        assert topic in text


def test_live_server_streams_poses_to_a_websocket_client(tmp_path):
    websockets = pytest.importorskip("websockets")
    from mcap.records import Schema
    from mcap_protobuf.decoder import DecoderFactory

    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "dexplore.cli", "run", "--live", "--port", str(port), "--pace", "10",
                             "--robots", "2", "--env", "open", "--duration", "60", "--out", str(tmp_path / "o"),
                             "--quiet", "--no-picture"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    async def client():
        for _ in range(300):
            try:
                ws = await websockets.connect(f"ws://127.0.0.1:{port}", max_size=None,
                                              subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"])
                break
            except OSError:
                await asyncio.sleep(0.05)
        else:
            raise AssertionError("the live server never accepted a connection")
        tf = None
        poses = []
        async with ws:
            async for raw in ws:
                if isinstance(raw, str):
                    msg = json.loads(raw)
                    if msg["op"] == "advertise":
                        for c in msg["channels"]:
                            if c["topic"] == fo.TOPIC_TF and tf is None:
                                tf = c
                                await ws.send(json.dumps({"op": "subscribe",
                                                          "subscriptions": [{"id": 7, "channelId": c["id"]}]}))
                elif raw[0] == 1:  # message data: opcode, subscription id, log time, payload
                    sub, log_time = struct.unpack_from("<IQ", raw, 1)
                    schema = Schema(id=1, name=tf["schemaName"], encoding=tf["schemaEncoding"],
                                    data=base64.b64decode(tf["schema"]))
                    msg = DecoderFactory().decoder_for("protobuf", schema)(bytes(raw[13:]))
                    poses.append((sub, log_time, [t.child_frame_id for t in msg.transforms]))
                    if len(poses) >= 3:
                        return poses

    try:
        poses = asyncio.run(asyncio.wait_for(client(), 120))
    finally:
        proc.kill()
        proc.wait()
    assert all(sub == 7 and frames == ["robot0", "robot1"] for sub, _, frames in poses)
    times = [t for _, t, _ in poses]
    assert times == sorted(times) and times[-1] > times[0]


def test_live_server_speaks_foxglove_sdk_v1_and_refuses_the_old_subprotocol_name(tmp_path):
    """The README's client list: the SDK's server accepts only the `foxglove.sdk.v1` subprotocol
    (the same protocol as `foxglove.websocket.v1` under a new name); a client offering only the old
    name gets HTTP 400. Should the SDK start accepting it, this fails and the README changes."""
    websockets = pytest.importorskip("websockets")
    from websockets.exceptions import InvalidStatus

    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "dexplore.cli", "run", "--live", "--port", str(port), "--pace", "1",
                             "--robots", "1", "--env", "open", "--duration", "60", "--out", str(tmp_path / "o"),
                             "--quiet", "--no-picture"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    async def connect(subprotocol):
        for _ in range(300):
            try:
                return await websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=[subprotocol], max_size=None)
            except OSError:
                await asyncio.sleep(0.05)
        raise AssertionError("the live server never accepted a connection")

    async def both():
        try:
            await connect("foxglove.websocket.v1")
            refused = None
        except InvalidStatus as err:
            refused = err.response.status_code
        ws = await connect("foxglove.sdk.v1")
        async with ws:
            first = json.loads(await ws.recv())
            return refused, ws.subprotocol, first

    try:
        refused, spoken, first = asyncio.run(asyncio.wait_for(both(), 120))
    finally:
        proc.kill()
        proc.wait()
    assert refused == 400
    assert spoken == "foxglove.sdk.v1" and first["op"] == "serverInfo"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_goal_intent_recording_draws_the_claimed_discs(tmp_path):
    path = tmp_path / "gi.mcap"
    run_episode(small_config(method="dmce+gi+mh"), observers=[EpisodeRecorder(path)])
    for topic in (fo.TOPIC_PLANS, fo.held_plans_topic(0)):
        entities = [e for _, u in decoded(path, topic) for e in u.entities]
        with_intent = [e for e in entities if any(kv.key == "intent_points" for kv in e.metadata)]
        assert with_intent, topic
        for e in with_intent:
            meta = {kv.key: kv.value for kv in e.metadata}
            # the plan's line, then one closed ring per claimed point
            assert len(e.lines) == 1 + int(meta["intent_points"]) and float(meta["intent_radius_m"]) > 0
            ring = e.lines[1].points
            assert (ring[0].x, ring[0].y) == pytest.approx((ring[-1].x, ring[-1].y))
