"""Team keys and sealed messages (signed_t) in Python: ``dexplore keygen``, the
rogue nodes of ``dexplore swarm --rogue``, and tools that read logs of an
authenticated team. The robots themselves seal and open in C++
(cpp/gossip/auth.h, OpenSSL); this module follows the same rules with the
standard library's ``hmac`` and ``hashlib``.

Key file: lines ``key ID HEX`` (32 bytes as 64 hex digits), ``#`` comments; the
first key is the current one, an optional second the previous one (still
accepted, so a team can switch keys robot by robot). Mode 0600."""
from __future__ import annotations

import dataclasses
import hashlib
import hmac
import os
import re
import secrets
import stat
import struct
from pathlib import Path
from typing import List, Optional, Tuple

from .errors import DexploreError

KEY_BYTES = 32
TAG_BYTES = 32
MAX_KEY_ID = 2**31 - 1
#: signed_t KIND_ constants by radio channel kind.
KINDS = {"PLAN": 0, "MAP": 1, "BEACON": 2}


@dataclasses.dataclass(frozen=True)
class TeamKey:
    id: int
    secret: bytes


def _parse(text: str, path: str) -> List[TeamKey]:
    keys: List[TeamKey] = []
    for number, raw in enumerate(text.splitlines(), 1):
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        where = f"key file {path} line {number}"
        if len(words) != 3 or words[0] != "key":
            raise DexploreError(f"{where}: expected `key ID HEX` (64 hex digits); regenerate with dexplore keygen")
        # ASCII digits only, as the daemon reads them (int() would also take "1_0" or other scripts' digits).
        if not re.fullmatch(r"[0-9]{1,10}", words[1]) or int(words[1]) > MAX_KEY_ID:
            raise DexploreError(f"{where}: key id must be an integer in 0..{MAX_KEY_ID}, got '{words[1]}'")
        key_id = int(words[1])
        if len(words[2]) != 2 * KEY_BYTES:
            raise DexploreError(f"{where}: a key is 64 hex digits (32 bytes), got {len(words[2])}")
        try:
            secret = bytes.fromhex(words[2])
        except ValueError:
            raise DexploreError(f"{where}: the key has a character that is not a hex digit") from None
        if any(k.id == key_id for k in keys):
            raise DexploreError(f"{where}: key id {key_id} appears twice")
        keys.append(TeamKey(key_id, secret))
    if not keys:
        raise DexploreError(f"key file {path} holds no key; create one with dexplore keygen")
    if len(keys) > 2:
        raise DexploreError(f"key file {path} holds {len(keys)} keys; at most two (the current and the previous one)")
    return keys


def load_keys(path: "str | Path") -> List[TeamKey]:
    """[current, previous?] from a key file; the same checks as the daemon (mode 0600 included)."""
    p = Path(path)
    try:
        mode = p.stat().st_mode
    except FileNotFoundError:
        raise DexploreError(f"key file {p} not found; create one with `dexplore keygen {p}`") from None
    except OSError as err:
        raise DexploreError(f"key file {p}: cannot read it ({err.strerror}); check the path and its permissions") from None
    if not stat.S_ISREG(mode):
        raise DexploreError(f"key file {p} is not a regular file; give the file dexplore keygen wrote")
    if mode & 0o077:
        raise DexploreError(f"key file {p} is readable or writable by group or others (mode "
                            f"{stat.S_IMODE(mode):04o}); a team key must stay secret: chmod 600 {p}")
    try:
        text = p.read_text(encoding="ascii")
    except (OSError, UnicodeError) as err:
        raise DexploreError(f"key file {p}: cannot read it as a key file ({err}); regenerate it with dexplore keygen") from None
    return _parse(text, str(p))


def write_key_file(path: "str | Path", rotate: bool = False) -> List[TeamKey]:
    """A new key file, or with ``rotate`` a new current key that keeps the old current one as previous.

    Written 0600 beside the target and renamed over it, so a crash leaves the old file whole."""
    p = Path(path)
    if not p.parent.is_dir():
        raise DexploreError(f"{p}: directory {p.parent} does not exist; create it first")
    if rotate:
        old = load_keys(p)
        newest = max(k.id for k in old)
        if newest >= MAX_KEY_ID:
            raise DexploreError(f"{p}: key id {newest} is the largest there is; start a new file with dexplore keygen")
        keys = [TeamKey(newest + 1, secrets.token_bytes(KEY_BYTES)), old[0]]
    else:
        if p.exists():
            raise DexploreError(f"{p} exists; rotate its key with `dexplore keygen --rotate {p}`, or remove it first")
        keys = [TeamKey(1, secrets.token_bytes(KEY_BYTES))]
    lines = ["# dexplore team key: keep it secret (mode 0600); give every robot of the team the same file.",
             "# First line: the current key (seals and opens); second: the previous one (still opens)."]
    lines += [f"key {k.id} {k.secret.hex()}" for k in keys]
    tmp = p.with_name(f".{p.name}.tmp-{os.getpid()}")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    try:
        with os.fdopen(fd, "w") as f:
            f.write("\n".join(lines) + "\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return keys


def fingerprint() -> bytes:
    from .msgs import signed_t

    return signed_t._get_packed_fingerprint()


def seal(key: TeamKey, sender: int, kind: str, sequence: int, boot_epoch: int, payload: bytes) -> bytes:
    """signed_t bytes of ``payload`` (an encoded message) as the daemon writes them."""
    head = fingerprint() + struct.pack(">qibiqi", boot_epoch, sender, KINDS[kind], key.id, sequence, len(payload))
    body = head + payload
    return body + hmac.new(key.secret, body, hashlib.sha256).digest()


def unseal(data: bytes) -> Optional[Tuple[dict, bytes]]:
    """(envelope fields, payload) of signed_t bytes, unverified (for logs); None if not a signed_t."""
    if len(data) < 8 + 29 + TAG_BYTES or data[:8] != fingerprint():
        return None
    boot_epoch, sender, kind, key_id, sequence, n = struct.unpack_from(">qibiqi", data, 8)
    if n < 0 or 37 + n + TAG_BYTES != len(data):
        return None
    return ({"boot_epoch": boot_epoch, "sender_id": sender, "kind": kind, "key_id": key_id, "sequence": sequence,
             "tag": data[-TAG_BYTES:]}, data[37:37 + n])


def verify(keys: List[TeamKey], data: bytes) -> bool:
    """True if ``data`` is a signed_t whose tag one of ``keys`` made."""
    opened = unseal(data)
    if opened is None:
        return False
    fields, _ = opened
    for k in keys:
        if k.id == fields["key_id"]:
            return hmac.compare_digest(hmac.new(k.secret, data[:-TAG_BYTES], hashlib.sha256).digest(), fields["tag"])
    return False
