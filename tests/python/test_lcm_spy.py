"""lcm-spy, for real: the Java tool with dexplore's type jar, on a virtual screen,
watching a swarm in a private network namespace, opens a decoded plan_t viewer."""
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from live_lcm import require_private_net

pytestmark = pytest.mark.multicast
ROOT = Path(__file__).resolve().parents[2]


def _tools_or_skip():
    missing = [t for t in ("Xvfb", "xdotool", "java", "javac") if shutil.which(t) is None]
    if missing:
        if os.environ.get("DEXPLORE_REQUIRE_GUI") == "1":
            pytest.fail(f"missing {', '.join(missing)} (scripts/test-all.sh installs them)")
        pytest.skip(f"missing {', '.join(missing)}")
    require_private_net()


def test_lcm_spy_shows_a_decoded_plan(tmp_path):
    _tools_or_skip()
    out = tmp_path / "spy.png"
    env = dict(os.environ, PYTHON=os.environ.get("PYTHON", __import__("sys").executable))
    proc = subprocess.run([str(ROOT / "scripts" / "lcm-spy-screenshot.sh"), str(out)], capture_output=True,
                          text=True, timeout=240, env=env)
    assert proc.returncode == 0, proc.stderr[-2000:]
    found = json.loads(proc.stdout.strip().splitlines()[-1])
    # The window check: lcm-spy opened a viewer window named after the plan channel.
    assert found["viewer_window"]
    assert found["channels"] >= 27  # the radio of 3 robots: 9 TX and 18 RX channels (robot I/O is host-local)
    # The image check: the viewer is a light panel with text on it (an empty screen is black).
    assert found["viewer_mean_gray"] > 150
    assert 0.005 < found["viewer_text_fraction"] < 0.5
    from PIL import Image

    with Image.open(out) as im:
        assert im.size[0] > 1000 and im.size[1] > 500
