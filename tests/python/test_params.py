"""One member list per C++ parameter struct drives the bindings, the daemon's keys and the config.

Each bound params class has param_fields() (its C++ Fields() list). Every listed
field must be (1) an attribute of the class documented with its doc and unit,
(2) a `dexplored --list-keys` key for the groups the daemon takes, (3) settable
through the Python config as group.name and rejected out of range naming it.
"""
import re
import subprocess

import pytest

from dexplore import _core
from dexplore.config import EpisodeConfig, method_groups
from dexplore.errors import DexploreError

#: config group -> bound class (the groups of dexplore.config).
GROUPS = {
    "episode": _core.EpisodeParams,
    "agent": _core.AgentParams,
    "robot": _core.RobotParams,
    "lidar": _core.LidarParams,
    "radio": _core.RadioParams,
    "base": _core.BaseParams,
    "localization": _core.LocalizationParams,
    "frontier": _core.FrontierParams,
    "mcts": _core.MctsParams,
    "ppi": _core.PpiParams,
    "gi": _core.GoalIntentParams,
    "gossip": _core.GossipParams,
    "rrt": _core.RrtParams,
    "mmpf": _core.MmpfParams,
    "marvel": _core.MarvelParams,
}
#: Groups that belong to the world, not to a robot: dexplored has no keys for them.
WORLD_ONLY = ("episode", "radio", "base", "localization")

FIELDS = [(g, f) for g, cls in GROUPS.items() for f in cls.param_fields()]
IDS = [f"{g}.{f['name']}" for g, f in FIELDS]


def _value(group, name):
    episode, method = EpisodeConfig(method="frontier").lower(world_kind=None)
    obj = {"episode": episode, "agent": episode.agent, "robot": episode.robot, "lidar": episode.robot.lidar,
           "radio": episode.radio, "base": episode.base, "localization": episode.localization}.get(group) \
        or getattr(method, group)
    return obj, getattr(obj, name)


def _bad_value(check: str, default):
    """A value that the check text rejects (None if it accepts anything)."""
    if check == "":
        return None
    if check.startswith("one of"):
        return "no-such-choice"
    if check == "positive":
        return 0 if isinstance(default, int) else 0.0
    if check == "finite":
        return None  # non-finite numbers are refused by the config's type check already
    m = re.fullmatch(r">=? (-?[\d.e+]+)", check)
    if m:
        low = float(m.group(1))
        return int(low) - 1 if isinstance(default, int) else low - 1.0
    m = re.fullmatch(r"in [\[(](-?[\d.e+]+), (-?[\d.e+]+)[\])]", check)
    if m:
        high = float(m.group(2))
        return int(high) + 1 if isinstance(default, int) else high + 1.0
    if check.startswith("0 (automatic) or in"):
        return 7.0
    if check.startswith('"" (method default), one-hop'):  # a relay policy spec
        return "hop-limited:x"
    raise AssertionError(f"test does not know how to violate {check!r}")


def test_every_group_of_the_config_has_a_member_list():
    assert set(method_groups()) == {"frontier", "mcts", "ppi", "gi", "gossip", "rrt", "mmpf", "marvel"}
    assert set(GROUPS) == set(("episode", "agent", "robot", "lidar", "radio", "base", "localization")) | set(method_groups())
    for group, cls in GROUPS.items():
        assert cls.param_fields(), group


@pytest.mark.parametrize("group, field", FIELDS, ids=IDS)
def test_field_is_bound_with_its_doc_and_unit(group, field):
    cls = GROUPS[group]
    attr = getattr(cls, field["name"])  # a def_readwrite property
    doc = attr.__doc__
    assert doc.startswith(field["doc"]), doc
    if field["unit"]:
        assert f", {field['unit']}" in doc, doc
    if field["check"]:
        assert doc.endswith(f"; must be {field['check']}"), doc


@pytest.mark.parametrize("group, field", FIELDS, ids=IDS)
def test_field_is_settable_through_the_config_and_checked(group, field):
    name = field["name"]
    _, default = _value(group, name)
    # settable: --set group.name=<its default> lowers to the same value
    cfg = EpisodeConfig(method="frontier")
    cfg.set(f"{group}.{name}", default)
    cfg.validate()
    bad = _bad_value(field["check"], default)
    if bad is None:
        return
    cfg = EpisodeConfig(method="frontier")
    cfg.set(f"{group}.{name}", bad)
    with pytest.raises((DexploreError, ValueError)) as err:
        cfg.validate()
        episode, method = cfg.lower(world_kind=None)
        getattr(method, group).validate()  # method groups are checked when their planner is built
    assert f"{group}.{name} must be {field['check']}" in str(err.value)


def test_every_robot_field_is_a_dexplored_key():
    from dexplore.swarm.binaries import daemon_env, find_dexplored

    try:
        daemon = find_dexplored()
    except DexploreError as err:
        pytest.skip(f"dexplored is not built here: {err}")
    keys = set(subprocess.run([str(daemon), "--list-keys"], capture_output=True, text=True,
                              env=daemon_env(), check=True).stdout.split())
    listed = {f"{g}.{f['name']}" for g, f in FIELDS if g not in WORLD_ONLY}
    assert listed <= keys, sorted(listed - keys)
    # and the daemon has no group key beyond the lists (ppi.enabled is set by the method)
    grouped = {k for k in keys if "." in k and k.split(".")[0] in GROUPS}
    assert grouped == listed, sorted(grouped ^ listed)


def test_list_params_prints_every_field(capsys):
    from dexplore.cli import main
    from dexplore.config import param_fields

    assert main(["run", "--list-params"]) == 0
    out = capsys.readouterr().out.splitlines()
    fields = param_fields()
    assert [line.split(" = ")[0] for line in out] == [f"{f['group']}.{f['name']}" for f in fields]
    assert "mcts.gamma = 0.8 [unitless]  discount of the UCT statistics per visit; must be in (0, 1]" in out
    assert len(fields) == len(FIELDS)


def test_keys_name_every_field_in_table_order():
    # keys() once iterated a temporary table's entries (dangling); many calls make garbage likely.
    params = _core.RunParams()
    expected = [f"{f['group']}.{f['name']}" if f["group"] else f["name"] for f in params.fields()]
    for _ in range(200):
        assert params.keys() == expected
