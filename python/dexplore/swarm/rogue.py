"""A rogue node for ``dexplore swarm --rogue K``: a process on the team's network
without the team key that tries to steer the team. It listens to what the
robots transmit and the radio delivers, and transmits, as if it were a real robot i, to robot j
(``<P><j>_RX<i>_*``):

- ``unauthenticated``: well-formed plan_t and map_patch_t for real source ids,
  fresh time stamps, unsealed (a plan through walls, a tile of obstacles);
- ``replayed``: exact copies of authentic messages it captured, to the robot
  that already received them, later;
- ``wrong_key``: captured plans and tiles re-sealed with an old, rotated-out
  key (and with a guessed key under the current key id);
- ``wrong_side``: robot j's own I/O forged on the radio: scans of walls all
  around, poses and local-map tiles elsewhere, goals with sequence 2^63-1 far
  away (or STOP), UNREACHABLE results for guessed goals. Robot I/O stays on
  each robot's host (robot_lcm_url), so a daemon rejects every one.

It counts what it sends by kind; on SIGTERM it writes them as JSON to --report.
Each kind must come back as the same count of the daemons' rejects
(status_t REJECT_UNAUTHENTICATED / _WRONG_KEY / _REPLAYED / _WRONG_SIDE)."""
from __future__ import annotations

import argparse
import collections
import json
import math
import random
import re
import signal
import sys
import time
from pathlib import Path
from typing import Deque, Dict, List, Optional, Tuple

from .. import _core
from ..auth import TeamKey, load_keys, seal, unseal
from ..msgs import decode_plan, goal_result_t, goal_t, map_patch_t, plan_t, pose_t, scan_t, signed_t

CATEGORIES = ("unauthenticated", "wrong_key", "replayed", "wrong_side")
#: Robot I/O forged on the radio, in turn.
ROBOT_IO = ("SCAN", "POSE", "LOCAL_MAP", "GOAL", "GOAL_RESULT")
INT64_MAX = 2**63 - 1
SIGNED = signed_t._get_packed_fingerprint()


class Rogue:
    def __init__(self, lc, robots: int, kinds: List[str], old_key: TeamKey, current_id: int, seed: int,
                 replay_delay_s: float = 0.05):
        self.lc = lc
        self.robots = robots
        self.kinds = kinds
        self.old_key = old_key
        self.guessed = TeamKey(current_id, random.Random(seed ^ 0x5EED).randbytes(32))
        self.rng = random.Random(seed)
        self.replay_delay_s = replay_delay_s
        self.sent: Dict[str, int] = collections.Counter()
        self.captured: Deque[Tuple[float, str, bytes]] = collections.deque(maxlen=2000)
        self.inner: Dict[str, bytes] = {}
        self.epoch = 1  # the highest boot epoch seen sealed: the forgeries claim the same
        self.utime = 0  # the latest robot time seen (beacons' stamps): forged robot I/O claims about it
        self.channels = _core.ChannelNames()  # the team's prefix, once a delivery shows it
        self.seen_at = (0.0, 0.0)  # a robot's position from a captured beacon
        self.robot_io_turn = 0
        self.sequence = 1 << 62  # far ahead of any real transmitter: only the tag can stop these
        # Only the robots transmit on TX channels: what appears there is authentic. What the
        # radio then delivers of it (RX) is worth replaying; other rogues' messages are not.
        self.authentic: "collections.OrderedDict[bytes, None]" = collections.OrderedDict()
        any_team = _core.ChannelNames(_core.ANY_CHANNEL_PREFIX)
        lc.subscribe(any_team.tx_pattern(), self._on_tx)
        lc.subscribe(any_team.rx_pattern(), self._on_rx)

    def _on_tx(self, channel: str, data: bytes) -> None:
        if data[:8] == SIGNED:
            self.authentic[data] = None
            while len(self.authentic) > 5000:
                self.authentic.popitem(last=False)

    def _on_rx(self, channel: str, data: bytes) -> None:
        m = _core.ChannelNames.parse(channel)
        if m is None or not m["name"].startswith("RX_") or data[:8] != SIGNED or data not in self.authentic:
            return
        opened = unseal(data)
        if opened is None:
            return
        fields, payload = opened
        self.channels = _core.ChannelNames(m["prefix"])
        self.epoch = max(self.epoch, fields["boot_epoch"])
        self.inner[m["name"][len("RX_"):]] = payload
        self.captured.append((time.monotonic(), channel, data))
        if m["name"] == "RX_BEACON":
            b = pose_t.decode(payload)
            self.seen_at = (b.x, b.y)  # somewhere inside the map, for forgeries the decoders would accept
            self.utime = max(self.utime, int(b.utime))

    def _robot_io(self, kind: str, j: int) -> Optional[bytes]:
        """Robot j's own input (or goal) as its robot side would carry it: well-formed, fresh, about j."""
        x, y = self.seen_at
        if kind == "SCAN":
            m = scan_t()
            m.utime, m.robot_id, m.x, m.y, m.yaw = self.utime + 50_000, j, x, y, 0.0
            m.angle_min, m.angle_increment, m.range_min, m.range_max = 0.0, 2 * math.pi / 360, 0.0, 8.0
            m.ranges = [0.4] * 360  # fake walls all around
            m.num_ranges = len(m.ranges)
            return m.encode()
        if kind == "POSE":
            m = pose_t()
            m.utime, m.robot_id, m.x, m.y, m.yaw = self.utime + 50_000, j, x, y, 0.0
            return m.encode()
        if kind == "LOCAL_MAP":
            tile = self.inner.get("MAP")
            if tile is None:
                return None
            t = map_patch_t.decode(tile)
            t.utime, t.robot_id, t.sequence = self.utime, j, self.sequence
            t.data = bytes([0xAA]) * len(t.data)  # every cell occupied
            return t.encode()
        if kind == "GOAL":
            g = goal_t()
            g.utime, g.robot_id, g.sequence, g.instance_id = self.utime, j, INT64_MAX, self.rng.randrange(1, INT64_MAX)
            g.state = self.rng.choice((goal_t.STATE_ACTIVE, goal_t.STATE_STOP))
            g.x, g.y, g.yaw, g.num_path = x + 1000.0, y + 1000.0, 0.0, 0  # off the map: drive away
            return g.encode()
        r = goal_result_t()
        r.utime, r.robot_id, r.sequence = self.utime, j, self.rng.randrange(0, 1000)
        r.instance_id, r.outcome = self.rng.randrange(1, INT64_MAX), goal_result_t.OUTCOME_UNREACHABLE
        r.x, r.y, r.error_code, r.reason = x, y, 0, "forged"
        return r.encode()

    def _pair(self) -> Tuple[int, int]:
        j = self.rng.randrange(self.robots)
        i = self.rng.choice([r for r in range(self.robots) if r != j])
        return i, j

    def _forged(self, kind: str, i: int) -> Optional[bytes]:
        """A well-formed, unsealed message claiming to be robot i's."""
        payload = self.inner.get(kind)
        if payload is None:
            return None
        if kind == "PLAN":
            p = decode_plan(payload)  # a plan_t, or a goal-intent team's plan_intent_t
            p.utime, p.source_id, p.sender_id, p.hop_count, p.age_us = time.monotonic_ns() // 1000, i, i, 0, 0
            p.sequence = self.sequence
            p.x = [x + self.rng.uniform(-20, 20) for x in p.x]  # herd the team somewhere else
            return p.encode()
        if kind == "MAP":
            t = map_patch_t.decode(payload)
            t.utime, t.robot_id, t.sequence = time.monotonic_ns() // 1000, i, self.sequence
            t.data = bytes([0xAA]) * len(t.data)  # every cell occupied
            return t.encode()
        return None

    def step(self) -> None:
        if not self.inner:
            return
        i, j = self._pair()
        kinds = [k for k in self.kinds if k in self.inner]
        if not kinds:
            return
        kind = self.rng.choice(kinds)
        channel = self.channels.rx(j, i, kind)
        forged = self._forged(kind, i)
        if forged is not None:
            self.lc.publish(channel, forged)
            self.sent["unauthenticated"] += 1
        self.sequence += 1
        payload = self.inner[kind]
        for key in (self.old_key, self.guessed):
            self.lc.publish(channel, seal(key, i, kind, self.sequence, self.epoch, payload))
            self.sent["wrong_key"] += 1
            self.sequence += 1
        # Robot j's own I/O, forged on the radio (j is the receiver picked above).
        io_kind = ROBOT_IO[self.robot_io_turn % len(ROBOT_IO)]
        self.robot_io_turn += 1
        forged_io = self._robot_io(io_kind, j) if "BEACON" in self.inner else None
        if forged_io is not None:
            names = self.channels
            channel = {"SCAN": names.scan, "POSE": names.pose, "LOCAL_MAP": names.local_map, "GOAL": names.goal,
                       "GOAL_RESULT": names.goal_result}[io_kind](j)
            self.lc.publish(channel, forged_io)
            self.sent["wrong_side"] += 1
        # A replay goes to the robot that received the original, after it did.
        now = time.monotonic()
        if self.captured and now - self.captured[0][0] >= self.replay_delay_s:
            _, rx_channel, data = self.captured.popleft()
            self.lc.publish(rx_channel, data)
            self.sent["replayed"] += 1


def main(argv: Optional[List[str]] = None) -> int:
    import lcm

    p = argparse.ArgumentParser(prog="python -m dexplore.swarm.rogue", description=__doc__.split("\n\n")[0])
    p.add_argument("--lcm-url", required=True)
    p.add_argument("--robots", type=int, required=True)
    p.add_argument("--kinds", default="PLAN,MAP", help="channel kinds to attack (the method's)")
    p.add_argument("--old-key", required=True, help="key file holding the rotated-out key")
    p.add_argument("--current-key-id", type=int, required=True, help="the team's current key id (a guess is sealed under it)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--period", type=float, default=0.01, help="wall seconds between attacks")
    p.add_argument("--report", required=True, help="JSON file written on exit")
    p.add_argument("--ready", help="file created once the rogue listens (the launcher waits for it)")
    args = p.parse_args(argv)
    lc = lcm.LCM(args.lcm_url)
    rogue = Rogue(lc, args.robots, args.kinds.split(","), load_keys(args.old_key)[0], args.current_key_id, args.seed)
    if args.ready:
        Path(args.ready).touch()
    stop = {"now": False}
    signal.signal(signal.SIGTERM, lambda *_: stop.update(now=True))
    signal.signal(signal.SIGINT, lambda *_: stop.update(now=True))
    next_step = time.monotonic()
    errors = 0
    while not stop["now"]:
        try:
            lc.handle_timeout(max(1, int((next_step - time.monotonic()) * 1000)))
            errors = 0
        except OSError:  # a signal interrupted the wait; its handler runs right after this
            errors += 1
            if errors > 100:
                raise
            continue
        if time.monotonic() >= next_step:
            rogue.step()
            next_step = time.monotonic() + args.period
    Path(args.report).write_text(json.dumps({"sent": {c: rogue.sent.get(c, 0) for c in CATEGORIES},
                                             "captured": len(rogue.captured)}))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
