"""LCM channel names are built in one place, the C++ ChannelNames (cpp/gossip/channels.h), bound as
_core.ChannelNames: no Python module spells one by hand."""
import ast
from pathlib import Path

import dexplore
from dexplore import _core

PACKAGE = Path(dexplore.__file__).parent
#: Pieces of channel names that only ChannelNames may put together.
PIECES = ("_TX_", "_RX", "_STATUS", "_POSE", "_SCAN", "_GOAL", "_BELIEF", "_LOCAL_MAP")


def spelled_channel_pieces(source: str, filename: str):
    """(line, text) of every string constant that holds a piece of a channel name, or is the default
    prefix ("DX") itself. Documentation is left out: docstrings (any bare string statement) and text
    that names channels with placeholders, as help and error messages do ("DX<i>_TX_PLAN")."""
    tree = ast.parse(source, filename=filename)
    docstrings = {id(node.value) for node in ast.walk(tree)
                  if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings \
                and "<" not in node.value:
            if any(p in node.value for p in PIECES) or node.value == _core.DEFAULT_CHANNEL_PREFIX:
                found.append((node.lineno, node.value))
    return found


def test_no_python_module_builds_a_channel_name_by_hand():
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for line, text in spelled_channel_pieces(path.read_text(encoding="utf-8"), str(path)):
            offenders.append(f"{path.relative_to(PACKAGE)}:{line}: {text!r}")
    assert not offenders, "use _core.ChannelNames:\n" + "\n".join(offenders)


def test_the_check_finds_a_hand_built_name():
    source = ('def f(p, i):\n    """Sends on DX<i>_TX_PLAN."""\n    help = "listens on DX<i>_RX<j>_PLAN"\n'
              '    return f"{p}{i}_TX_PLAN", "DX"\n')
    assert sorted(text for _, text in spelled_channel_pieces(source, "x.py")) == ["DX", "_TX_PLAN"]


def test_the_bound_table_builds_and_reads_every_name():
    names = _core.ChannelNames("AB")
    assert names.tx(3, "PLAN") == "AB3_TX_PLAN" and names.rx(1, 2, "MAP") == "AB1_RX2_MAP"
    assert (names.pose(0), names.scan(0), names.goal(0), names.goal_result(0), names.status(0), names.belief(0),
            names.local_map(0)) == ("AB0_POSE", "AB0_SCAN", "AB0_GOAL", "AB0_GOAL_RESULT", "AB0_STATUS",
                                    "AB0_BELIEF", "AB0_LOCAL_MAP")
    assert _core.ChannelNames.parse("AB1_RX2_MAP") == {"prefix": "AB", "robot": 1, "name": "RX_MAP", "transmitter": 2}
    assert _core.ChannelNames.parse("AB1_NOPE") is None
    assert _core.ChannelNames().prefix == _core.DEFAULT_CHANNEL_PREFIX == "DX"
