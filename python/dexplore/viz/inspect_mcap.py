"""Reading recordings back: per-channel schema, message counts and time range (``dexplore log FILE.mcap``)."""
from __future__ import annotations

import dataclasses
import struct
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

from ..errors import DexploreError


@dataclasses.dataclass
class ChannelSummary:
    topic: str
    schema: str
    encoding: str
    messages: int = 0
    first_ns: Optional[int] = None
    last_ns: Optional[int] = None
    monotonic: bool = True
    """Log times never decrease on this channel."""


@dataclasses.dataclass
class McapSummary:
    path: str
    channels: Dict[str, ChannelSummary]
    metadata: Dict[str, Dict[str, str]]
    complete: bool
    """False: the file ends without its summary (a run cut off); counted up to the last whole chunk."""

    def format(self) -> str:
        total = sum(c.messages for c in self.channels.values())
        lines = [f"{self.path}: {total} messages on {len(self.channels)} channels"
                 + ("" if self.complete else " (incomplete file: read up to its last whole chunk)")]
        for name, meta in sorted(self.metadata.items()):
            lines.append(f"  metadata {name}: " + ", ".join(f"{k}={v}" for k, v in sorted(meta.items())))
        lines.append(f"  {'topic':<24} {'schema':<26} {'messages':>9} {'from s':>9} {'to s':>9}")
        for topic, c in sorted(self.channels.items()):
            t0 = f"{c.first_ns / 1e9:9.1f}" if c.first_ns is not None else f"{'-':>9}"
            t1 = f"{c.last_ns / 1e9:9.1f}" if c.last_ns is not None else f"{'-':>9}"
            lines.append(f"  {topic:<24} {c.schema:<26} {c.messages:>9} {t0} {t1}")
        return "\n".join(lines)


def iter_messages(path: "str | Path", topics: Optional[List[str]] = None) -> Iterator[Tuple[object, object, object]]:
    """(schema, channel, message) records in file order; works on files cut off mid-write."""
    from mcap.exceptions import McapError
    from mcap.stream_reader import StreamReader
    from mcap.records import Channel, Message, Schema

    schemas: Dict[int, object] = {}
    channels: Dict[int, object] = {}
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    ch = channels.get(record.channel_id)
                    if ch is not None and (topics is None or ch.topic in topics):
                        yield schemas.get(ch.schema_id), ch, record
        except (McapError, EOFError, ValueError, struct.error):
            # The end of what is readable: a file cut off mid-write ends in a chunk whose
            # length was never filled in, or in half a record. Everything before it counts.
            return


def summarize(path: "str | Path") -> McapSummary:
    p = Path(path)
    if not p.is_file():
        raise DexploreError(f"recording not found: {p}")
    from . import require

    require("mcap", "reading MCAP recordings")
    from mcap.records import Footer, Metadata
    from mcap.stream_reader import StreamReader

    with open(p, "rb") as f:
        if f.read(8) != b"\x89MCAP0\r\n":
            raise DexploreError(f"{p} is not an MCAP file (bad magic); record one with dexplore run --record")
    channels: Dict[str, ChannelSummary] = {}
    metadata: Dict[str, Dict[str, str]] = {}
    for schema, ch, msg in iter_messages(p):
        c = channels.get(ch.topic)
        if c is None:
            c = channels[ch.topic] = ChannelSummary(ch.topic, schema.name if schema else "", ch.message_encoding)
        c.messages += 1
        if c.last_ns is not None and msg.log_time < c.last_ns:
            c.monotonic = False
        c.first_ns = msg.log_time if c.first_ns is None else c.first_ns
        c.last_ns = msg.log_time
    complete = False
    with open(p, "rb") as f:
        try:
            for record in StreamReader(f, emit_chunks=False).records:
                if isinstance(record, Metadata):
                    metadata[record.name] = dict(record.metadata)
                elif isinstance(record, Footer):
                    complete = True
        except Exception:  # noqa: BLE001 - a truncated file: whatever was read counts
            pass
    return McapSummary(path=str(p), channels=channels, metadata=metadata, complete=complete)


def decoded(path: "str | Path", topic: str) -> Iterator[Tuple[int, object]]:
    """(log_time_ns, message) of one topic: protobuf messages decoded, JSON as dicts."""
    import json

    from mcap_protobuf.decoder import DecoderFactory

    factory = DecoderFactory()
    decoders: Dict[int, object] = {}
    for schema, ch, msg in iter_messages(path, [topic]):
        if ch.message_encoding == "json":
            yield msg.log_time, json.loads(msg.data)
            continue
        dec = decoders.get(ch.id)
        if dec is None:
            dec = decoders[ch.id] = factory.decoder_for(ch.message_encoding, schema)
        yield msg.log_time, dec(msg.data)
