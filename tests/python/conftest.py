import os
import signal
import time
import uuid
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")
# Every process this test session starts inherits it, even one reparented to init after its
# parent died: the leak check counts this session's daemons, not another session's.
SESSION_MARK = f"DEXPLORE_TEST_SESSION={uuid.uuid4().hex}".encode()
os.environ["DEXPLORE_TEST_SESSION"] = SESSION_MARK.split(b"=", 1)[1].decode()


def running_daemons() -> set:
    """PIDs of this test session's live (not zombie) dexplored processes, in any network namespace."""
    pids = set()
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if (proc / "comm").read_text().strip() != "dexplored":
                continue
            state = (proc / "stat").read_text().rsplit(")", 1)[1].split()[0]
            ours = SESSION_MARK in (proc / "environ").read_bytes().split(b"\0")
        except OSError:  # ended meanwhile
            continue
        if state != "Z" and ours:
            pids.add(int(proc.name))
    return pids


@pytest.fixture(autouse=True)
def no_daemon_outlives_its_test():
    """Every command a test starts (swarm, lockstep, fuzz, spy, the ROS 2 scenarios) ends its
    dexplored processes by the time it returns, whatever ended it: a daemon still running a few
    seconds after the test fails the test (and is killed, so the next test starts clean)."""
    before = running_daemons()
    yield
    deadline = time.monotonic() + 10.0
    left = running_daemons() - before
    while left and time.monotonic() < deadline:
        time.sleep(0.2)
        left = running_daemons() - before
    for pid in left:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    assert not left, f"dexplored processes {sorted(left)} outlived the test that started them"
