"""Team keys and sealed messages (signed_t) in Python: ``dexplore keygen``, the
rogue nodes of ``dexplore swarm --rogue``, and tools that read logs of an
authenticated team. The robots themselves seal and open in C++
(cpp/gossip/auth.h, OpenSSL); this module follows the same rules with the
standard library's ``hmac`` and ``hashlib``.

Key file: a line ``key ID HEX`` (32 bytes as 64 hex digits) for the current
key, which seals and opens; lines ``accept ID HEX`` for keys that only open
(at most two: a staged next key and the previous one; a second ``key`` line,
as older files have, counts as accepted); ``#`` comments. Mode 0600.
Rotation is two-phase (``dexplore keygen --stage``, then ``--activate``, then
``--retire``), so the team never splits (docs/robots.md, "Rotation")."""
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
    """[current, *accepted] of a key file's text (the daemon's rules)."""
    keys: List[TeamKey] = []
    current = -1
    for number, raw in enumerate(text.splitlines(), 1):
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        where = f"key file {path} line {number}"
        if len(words) != 3 or words[0] not in ("key", "accept"):
            raise DexploreError(f"{where}: expected `key ID HEX` or `accept ID HEX` (64 hex digits); regenerate "
                                "with dexplore keygen")
        # ASCII digits only, as the daemon reads them (int() would also take "1_0" or other scripts' digits).
        if not re.fullmatch(r"[0-9]{1,10}", words[1]) or not 1 <= int(words[1]) <= MAX_KEY_ID:
            raise DexploreError(f"{where}: key id must be an integer in 1..{MAX_KEY_ID} (0 is the public "
                                f"simulation key's), got '{words[1]}'")
        key_id = int(words[1])
        if len(words[2]) != 2 * KEY_BYTES:
            raise DexploreError(f"{where}: a key is 64 hex digits (32 bytes), got {len(words[2])}")
        try:
            secret = bytes.fromhex(words[2])
        except ValueError:
            raise DexploreError(f"{where}: the key has a character that is not a hex digit") from None
        if any(k.id == key_id for k in keys):
            raise DexploreError(f"{where}: key id {key_id} appears twice")
        if words[0] == "key" and current < 0:
            current = len(keys)
        keys.append(TeamKey(key_id, secret))
    if current < 0:
        raise DexploreError(f"key file {path} holds no `key` line (the current key); create one with dexplore keygen")
    if len(keys) > 3:
        raise DexploreError(f"key file {path} holds {len(keys)} keys; at most three (the current one, a staged next "
                            "one and the previous one)")
    return [keys[current]] + [k for i, k in enumerate(keys) if i != current]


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


#: write_key_file's steps: a new file, then the two phases of a rotation and the retirement of the old key.
KEY_FILE_STEPS = ("new", "stage", "activate", "retire")


def write_key_file(path: "str | Path", step: str = "new") -> List[TeamKey]:
    """Writes a key file, or one step of a rotation; returns [current, *accepted] as written.

    - ``new``: a new file with key id 1;
    - ``stage``: adds a new key that robots accept but do not seal with yet (phase 1: give every robot
      this file, one by one; the team talks on the old key throughout);
    - ``activate``: the staged key becomes the current one, the old current one is still accepted
      (phase 2: give every robot this file, one by one; robots on either file understand each other);
    - ``retire``: drops every key but the current one (once every robot has the activated file).

    Written 0600 beside the target and renamed over it, so a crash leaves the old file whole."""
    p = Path(path)
    if step not in KEY_FILE_STEPS:
        raise DexploreError(f"unknown key file step {step!r}; one of {', '.join(KEY_FILE_STEPS)}")
    if not p.parent.is_dir():
        raise DexploreError(f"{p}: directory {p.parent} does not exist; create it first")
    if step == "new":
        if p.exists():
            raise DexploreError(f"{p} exists; rotate its key with `dexplore keygen --stage {p}` (then --activate), "
                                "or remove it first")
        current, accepted = TeamKey(1, secrets.token_bytes(KEY_BYTES)), []
    else:
        old = load_keys(p)
        current, accepted = old[0], old[1:]
        staged = [k for k in accepted if k.id > current.id]
        if step == "stage":
            if staged:
                raise DexploreError(f"{p}: key id {staged[0].id} is staged already; `dexplore keygen --activate {p}` "
                                    "once every robot has this file")
            newest = max(k.id for k in old)
            if newest >= MAX_KEY_ID:
                raise DexploreError(f"{p}: key id {newest} is the largest there is; start a new file with "
                                    "dexplore keygen")
            accepted = [TeamKey(newest + 1, secrets.token_bytes(KEY_BYTES))] + [k for k in accepted if k.id < current.id]
        elif step == "activate":
            if not staged:
                raise DexploreError(f"{p}: no staged key to activate; `dexplore keygen --stage {p}` first")
            current, accepted = staged[0], [current]
        else:  # retire
            accepted = []
    lines = ["# dexplore team key: keep it secret (mode 0600); give every robot of the team the same file.",
             "# key: the current key (seals and opens); accept: keys that only open (a staged or a previous one)."]
    lines += [f"key {current.id} {current.secret.hex()}"] + [f"accept {k.id} {k.secret.hex()}" for k in accepted]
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
    return [current] + accepted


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
