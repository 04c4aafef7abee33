"""Every generated LCM type imports and round-trips through its encoding."""
import math

import pytest

from dexplore import msgs


def test_every_type_in_lcm_types_is_generated():
    from pathlib import Path

    lcm_dir = Path(__file__).resolve().parents[2] / "lcm_types"
    expected = sorted(p.stem for p in lcm_dir.glob("*.lcm"))
    assert expected, "no .lcm files found"
    assert msgs.TYPE_NAMES == expected


def _fill(msg, seed):
    """Give every field a distinct, representable value (arrays sized by their num_ field)."""
    import random

    rng = random.Random(seed)
    counts = {}
    for name in msg.__slots__:
        value = getattr(msg, name)
        if name.startswith("num_"):
            counts[name] = rng.randint(1, 5)
            setattr(msg, name, counts[name])
    for name, typ in zip(msg.__slots__, msg.__typenames__):
        if name.startswith("num_"):
            continue
        dims = msg.__dimensions__[msg.__slots__.index(name)]
        scalar = _value(typ, rng)
        if dims:
            n = counts.get(dims[0], dims[0]) if isinstance(dims[0], str) else dims[0]
            setattr(msg, name, [_value(typ, rng) for _ in range(n)])
        elif scalar is not None:
            setattr(msg, name, scalar)
    return msg


def _value(typ, rng):
    if typ in ("int8_t", "int16_t", "int32_t", "int64_t"):
        return rng.randint(-100, 100)
    if typ == "byte":
        return rng.randint(0, 255)
    if typ in ("float", "double"):
        return float(rng.randint(-1000, 1000)) / 8.0  # exact in float32
    if typ == "boolean":
        return rng.random() < 0.5
    if typ == "string":
        return "s%d" % rng.randint(0, 999)
    return None


@pytest.mark.parametrize("name", msgs.TYPE_NAMES)
def test_type_round_trips(name):
    cls = getattr(msgs, name)
    msg = _fill(cls(), seed=len(name))
    decoded = cls.decode(msg.encode())
    for field in msg.__slots__:
        a, b = getattr(msg, field), getattr(decoded, field)
        if isinstance(a, float):
            assert math.isclose(a, b), field
        else:
            assert list(a) == list(b) if isinstance(a, (list, tuple)) else a == b, field


@pytest.mark.parametrize("name", msgs.TYPE_NAMES)
def test_wrong_type_is_rejected(name):
    other = [n for n in msgs.TYPE_NAMES if n != name][0]
    data = getattr(msgs, other)().encode()
    with pytest.raises(ValueError):
        getattr(msgs, name).decode(data)
