"""Reference episodes (scripts/reference_episodes.py): this build replays the fast subset bit for bit.

The goldens change only when an issue changes behaviour on purpose, in a commit
that says why (`scripts/reference_episodes.py --update --full`). The full set
(every method in every world, teams of 12, 25 and 50) is a benchmark:
`scripts/reference_episodes.py --full`.
"""
import copy
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))  # the pool's workers import the script by name
import reference_episodes as reference  # noqa: E402


def test_the_fast_subset_replays_its_goldens():
    problems = reference.check(reference.reference_set(full=False), workers=2)
    assert not problems, "reference episodes changed:\n" + "\n".join(problems)


def test_the_goldens_cover_the_full_set():
    goldens = reference.load_goldens()
    names = {s["name"] for s in reference.reference_set(full=True) + reference.reference_set(full=False)}
    assert names <= set(goldens), sorted(names - set(goldens))
    assert {s["method"] for s in reference.reference_set(full=True)} == set(reference.METHODS)
    from dexplore import _core

    assert set(reference.METHODS) == set(_core.method_names()), "a new method needs its reference episodes"


def test_a_changed_episode_is_reported():
    spec = reference.reference_set(full=False)[0]
    got = reference.run_one(spec)
    golden = copy.deepcopy(reference.load_goldens()[spec["name"]])
    assert reference.differences(golden, got) == []
    golden["metrics"]["t90_s"] = -1.0
    golden["digest"] = "0" * 64
    lines = reference.differences(golden, got)
    assert any("t90_s" in line for line in lines) and any("trace digest" in line for line in lines)
