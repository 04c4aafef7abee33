"""Summaries of LCM logs (``lcm-logger`` files) of dexplore runs: messages and
bytes per channel, plan traffic (own plans, relays, hop counts), and each
daemon's last status. Reads with ``lcm.EventLog`` and decodes with the
dexplore.msgs classes; no network needed."""
from __future__ import annotations

import collections
import dataclasses
import json
from pathlib import Path
from typing import Any, Dict, List, Optional

from . import _core, msgs
from .auth import unseal
from .errors import DexploreError



def message_types() -> Dict[bytes, type]:
    """Packed LCM fingerprint -> dexplore message class."""
    return {getattr(msgs, name)._get_packed_fingerprint(): getattr(msgs, name) for name in msgs.TYPE_NAMES}


@dataclasses.dataclass
class ChannelStats:
    type: str
    messages: int = 0
    bytes: int = 0


@dataclasses.dataclass
class LogSummary:
    path: str
    events: int = 0
    bytes: int = 0
    duration_s: float = 0.0
    """Wall time between the first and last event of the log, seconds."""
    channels: Dict[str, ChannelStats] = dataclasses.field(default_factory=dict)
    undecodable: int = 0
    plans_published: int = 0
    """Own plans transmitted (TX, hop_count 0)."""
    plans_relayed: int = 0
    """Stored plans forwarded (TX, hop_count >= 1)."""
    plan_copies_delivered: int = 0
    """Plan copies the radio delivered (RX)."""
    relayed_copies_delivered: int = 0
    """... of which had hop_count >= 1 (arrived through a relay)."""
    tx_hop_counts: Dict[int, int] = dataclasses.field(default_factory=dict)
    rx_hop_counts: Dict[int, int] = dataclasses.field(default_factory=dict)
    max_hop_count: int = 0
    last_status: Dict[int, Dict[str, Any]] = dataclasses.field(default_factory=dict)

    def to_dict(self) -> Dict[str, Any]:
        d = dataclasses.asdict(self)
        d["channels"] = {k: dataclasses.asdict(v) for k, v in sorted(self.channels.items())}
        return d

    def format(self) -> str:
        lines = [f"{self.path}: {self.events} messages, {self.bytes / 1e6:.2f} MB over {self.duration_s:.1f} s"]
        lines.append(f"  {'channel':<28} {'type':<20} {'messages':>9} {'bytes':>11} {'mean B':>8}")
        for name, c in sorted(self.channels.items()):
            lines.append(f"  {name:<28} {c.type:<20} {c.messages:>9} {c.bytes:>11} {c.bytes / max(c.messages, 1):>8.0f}")
        by_type: Dict[str, List[int]] = collections.defaultdict(lambda: [0, 0])
        for c in self.channels.values():
            by_type[c.type][0] += c.messages
            by_type[c.type][1] += c.bytes
        lines.append("  per type: " + ", ".join(f"{t} {m} msgs / {b / 1e3:.1f} kB" for t, (m, b) in sorted(by_type.items())))
        lines.append(f"  plans: {self.plans_published} published, {self.plans_relayed} relayed (transmissions); "
                     f"{self.plan_copies_delivered} copies delivered, {self.relayed_copies_delivered} through relays; "
                     f"max hop count {self.max_hop_count}")
        if self.rx_hop_counts:
            lines.append("  delivered hop counts: " + ", ".join(f"{h}: {n}" for h, n in sorted(self.rx_hop_counts.items())))
        for rid, s in sorted(self.last_status.items()):
            rejects = sum(s["rejects"])
            lines.append(f"  robot {rid}: {s['method']}, {s['decisions']} decisions, plan time mean "
                         f"{s['plan_wall_us_mean'] / 1000:.1f} ms / max {s['plan_wall_us_max'] / 1000:.1f} ms, "
                         f"rss {s['rss_kb'] / 1024:.1f} MB, known {s['known_fraction']:.3f}, plans accepted "
                         f"{s['plans_accepted']} ({s['plans_accepted_relayed']} relayed), rejected {rejects}")
        if self.undecodable:
            lines.append(f"  {self.undecodable} messages of unknown types")
        return "\n".join(lines)


def summarize(path: "str | Path") -> LogSummary:
    """Read a whole log. @raises DexploreError if it cannot be opened."""
    import lcm

    p = Path(path)
    if not p.is_file():
        raise DexploreError(f"log file not found: {p}")
    try:
        log = lcm.EventLog(str(p), "r")
    except (IOError, OSError, ValueError) as err:
        raise DexploreError(f"cannot read {p} as an LCM log: {err}") from None
    types = message_types()
    out = LogSummary(path=str(p))
    first: Optional[int] = None
    last = 0
    tx_hops: Dict[int, int] = collections.Counter()
    rx_hops: Dict[int, int] = collections.Counter()
    try:
        for event in log:
            data = event.data
            out.events += 1
            out.bytes += len(data)
            first = event.timestamp if first is None else first
            last = event.timestamp
            cls = types.get(bytes(data[:8]))
            sealed = cls is msgs.signed_t
            if sealed:  # an authenticated team: the inner message counts (the tag is not checked here)
                opened = unseal(bytes(data))
                data = opened[1] if opened is not None else b""
                cls = types.get(bytes(data[:8])) if opened is not None else None
            stats = out.channels.get(event.channel)
            if stats is None:
                name = cls.__name__ if cls else "?"
                stats = out.channels[event.channel] = ChannelStats(f"signed {name}" if sealed else name)
            stats.messages += 1
            stats.bytes += len(event.data)
            if cls is None:
                out.undecodable += 1
                continue
            if cls in msgs.PLAN_TYPES:
                try:
                    plan = cls.decode(data)
                except ValueError:
                    out.undecodable += 1
                    continue
                name = (_core.ChannelNames.parse(event.channel) or {}).get("name")
                if name == "TX_PLAN":
                    tx_hops[plan.hop_count] += 1
                elif name == "RX_PLAN":
                    rx_hops[plan.hop_count] += 1
            elif cls is msgs.status_t:
                try:
                    s = cls.decode(data)
                except ValueError:
                    out.undecodable += 1
                    continue
                out.last_status[int(s.robot_id)] = {
                    "utime": int(s.utime), "state": int(s.state), "method": s.method, "ticks": int(s.ticks),
                    "decisions": int(s.decisions), "iterations": int(s.iterations),
                    "plan_wall_us_mean": int(s.plan_wall_us_mean), "plan_wall_us_max": int(s.plan_wall_us_max),
                    "rss_kb": int(s.rss_kb), "known_fraction": float(s.known_fraction),
                    "plans_sent": int(s.plans_sent), "plans_relayed": int(s.plans_relayed),
                    "plans_accepted": int(s.plans_accepted), "plans_accepted_relayed": int(s.plans_accepted_relayed),
                    "rejects": [int(v) for v in s.rejects],
                }
    finally:
        log.close()
    if out.events == 0 and p.stat().st_size > 0:
        raise DexploreError(f"cannot read {p} as an LCM log: no events found (is it an lcm-logger file?)")
    out.duration_s = (last - first) / 1e6 if first is not None else 0.0
    out.tx_hop_counts = dict(sorted(tx_hops.items()))
    out.rx_hop_counts = dict(sorted(rx_hops.items()))
    out.plans_published = tx_hops.get(0, 0)
    out.plans_relayed = sum(n for h, n in tx_hops.items() if h >= 1)
    out.plan_copies_delivered = sum(rx_hops.values())
    out.relayed_copies_delivered = sum(n for h, n in rx_hops.items() if h >= 1)
    out.max_hop_count = max([h for h in list(tx_hops) + list(rx_hops)], default=0)
    return out


def dumps(summary: LogSummary) -> str:
    return json.dumps(summary.to_dict(), indent=2, sort_keys=True)
