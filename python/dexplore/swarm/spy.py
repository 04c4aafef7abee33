"""lcm-spy, tried for real: a screenshot of lcm-spy decoding a live swarm's plan_t.

Inside a private network namespace: a virtual screen (Xvfb), the real lcm-spy
with dexplore's type jar on CLASSPATH, and a paced ``dexplore swarm``; once the
channels are listed, a double click on a plan channel opens lcm-spy's viewer
with the decoded fields (source, sender, hop count, waypoints), and the screen
is saved as a PNG. Needs Xvfb and xdotool (Debian: xvfb, xdotool) and Java.

    scripts/lcm-spy-screenshot.sh OUT.png      # builds the jar, then runs this module
    python -m dexplore.swarm.spy --jar build/lcm-java/dexplore_msgs.jar OUT.png
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Dict, List, Optional

from .. import _core
from ..errors import DexploreError
from .binaries import lcm_tool
from .launcher import start_child
from .netns import inside_private_net, run_in_private_net

LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
#: lcm-spy's table (Java's default Swing look): header row height, then one row per channel, sorted by name.
TABLE_HEADER_PX = 19
TABLE_ROW_PX = 16
SCREEN = (1440, 900)
#: Where the table window goes (the viewer opens at the origin, left of it).
TABLE_X = 660


def _need(tool: str, package: str) -> str:
    path = shutil.which(tool)
    if path is None:
        raise DexploreError(f"{tool} not found; install it (Debian: apt-get install {package})")
    return path


def _windows(env: Dict[str, str], name: str) -> List[str]:
    proc = subprocess.run(["xdotool", "search", "--name", name], env=env, capture_output=True, text=True)
    return proc.stdout.split()


def _channels_heard(seconds: float) -> List[str]:
    """The channel names on the bus, as lcm-spy lists them (sorted)."""
    import lcm

    lc = lcm.LCM(LCM_URL)
    seen = set()
    sub = lc.subscribe(".*", lambda channel, data: seen.add(channel))
    end = time.time() + seconds
    while time.time() < end:
        lc.handle_timeout(100)
    lc.unsubscribe(sub)
    return sorted(seen)


#: The channel whose viewer opens by default: robot 0's plans.
DEFAULT_CHANNEL = _core.ChannelNames().tx(0, "PLAN")


def capture(out: Path, jar: Path, channel: str = DEFAULT_CHANNEL, robots: int = 3, settle_s: float = 8.0) -> Dict:
    """Run everything and save the screenshot; returns what the checks found. Call inside a private net."""
    from PIL import ImageGrab

    _need("Xvfb", "xvfb")
    _need("xdotool", "xdotool")
    _need("java", "openjdk-17-jre")
    if not jar.is_file():
        raise DexploreError(f"type jar {jar} not found; build it with scripts/lcm-java.sh")
    display = f":{50 + os.getpid() % 400}"
    env = dict(os.environ, DISPLAY=display, CLASSPATH=str(jar))
    procs: List[subprocess.Popen] = []
    work = Path(tempfile.mkdtemp(prefix="dexplore-spy-"))
    try:
        procs.append(start_child(["Xvfb", display, "-screen", "0", f"{SCREEN[0]}x{SCREEN[1]}x24", "-nolisten", "tcp"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        time.sleep(1.0)
        procs.append(start_child([str(lcm_tool("lcm-spy")), f"--lcm-url={LCM_URL}"], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        procs.append(start_child([sys.executable, "-m", "dexplore.cli", "swarm", "--robots", str(robots),
                                       "--duration", "120", "--pace", "1", "--out", str(work / "swarm"), "--quiet"],
                                      env=dict(os.environ), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.time() + 60
        while not _windows(env, "^LCM Spy$"):
            if time.time() > deadline:
                raise DexploreError("lcm-spy opened no window within 60 s (is Java's AWT installed: openjdk-17-jre?)")
            time.sleep(0.5)
        # No window manager here: windows open at (0, 0). Move the table right, so lcm-spy's
        # viewer (which opens at the origin) and the table both show.
        main_window = _windows(env, "^LCM Spy$")[0]
        subprocess.run(["xdotool", "windowmove", "--sync", main_window, str(TABLE_X), "0"], env=env, check=True)
        channels = _channels_heard(settle_s)
        if channel not in channels:
            raise DexploreError(f"channel {channel} not heard on the bus (heard: {', '.join(channels[:8])}...)")
        row = channels.index(channel)
        y = TABLE_HEADER_PX + row * TABLE_ROW_PX + TABLE_ROW_PX // 2
        subprocess.run(["xdotool", "mousemove", str(TABLE_X + 80), str(y), "click", "--repeat", "2", "--delay", "80",
                        "1"], env=env, check=True)
        deadline = time.time() + 20
        while not _windows(env, f"^{channel}$"):
            if time.time() > deadline:
                raise DexploreError(f"lcm-spy opened no viewer for {channel} after a double click on row {row}")
            time.sleep(0.3)
        viewer = _windows(env, f"^{channel}$")[0]
        time.sleep(3.0)  # a few plans arrive and are drawn
        image = ImageGrab.grab(xdisplay=display).crop((0, 0, TABLE_X + 800, 620))
        out.parent.mkdir(parents=True, exist_ok=True)
        image.save(out)
        # The image check: the viewer's area is a light panel with text on it, not an empty screen.
        viewer_area = image.crop((10, 10, TABLE_X - 10, 380)).convert("L")
        values = list(viewer_area.tobytes())
        return {"screenshot": str(out), "channels": len(channels), "row": row, "viewer_window": viewer,
                "viewer_mean_gray": sum(values) / len(values),
                "viewer_text_fraction": sum(1 for v in values if v < 100) / len(values)}
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(work, ignore_errors=True)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dexplore.swarm.spy", description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="PNG to write")
    ap.add_argument("--jar", required=True, help="dexplore_msgs.jar from scripts/lcm-java.sh")
    ap.add_argument("--channel", default=DEFAULT_CHANNEL, help=f"channel whose viewer to open [{DEFAULT_CHANNEL}]")
    args = ap.parse_args(argv)
    if not inside_private_net():
        return run_in_private_net([sys.executable, "-m", "dexplore.swarm.spy", *(argv or sys.argv[1:])]).returncode
    try:
        print(json.dumps(capture(Path(args.out), Path(args.jar), args.channel)))
    except DexploreError as err:
        print(f"lcm-spy screenshot: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
