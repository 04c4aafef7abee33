"""The C++ layering check (.ci/check-layering): passes on the repository, fails on injected violations."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / ".ci" / "check-layering"


def run(root: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), "--root", str(root), *args],
                          capture_output=True, text=True, timeout=120)


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """A copy of what the script reads: cpp/, tests/cpp/ and lcm_types/CMakeLists.txt."""
    shutil.copytree(REPO / "cpp", tmp_path / "cpp")
    shutil.copytree(REPO / "tests" / "cpp", tmp_path / "tests" / "cpp")
    (tmp_path / "lcm_types").mkdir()
    shutil.copy(REPO / "lcm_types" / "CMakeLists.txt", tmp_path / "lcm_types")
    return tmp_path


def inject(path: Path, line: str) -> int:
    """Inserts `line` after the first line of `path`; returns its line number."""
    lines = path.read_text().splitlines(keepends=True)
    lines.insert(1, line + "\n")
    path.write_text("".join(lines))
    return 2


def test_repository_follows_its_layering():
    p = run(REPO)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "check-layering: OK" in p.stdout


def test_the_graph_is_read_from_cmake():
    p = run(REPO, "--graph")
    assert p.returncode == 0, p.stdout + p.stderr
    rows = {line.split()[0]: line for line in p.stdout.splitlines()}
    assert rows["gossip"].split("<-")[1].split()[:4] == ["map", "common", "sensing", "msgs"]
    assert rows["agent"].split("<-")[1].split()[:4] == ["planners", "gossip", "navigation", "sensing"]
    assert rows["world"].split("<-")[1].split()[0] == "agent" and "planners" not in rows["daemon"].split("may use:")[0]
    assert "world" not in rows["gossip"] and "planners" not in rows["gossip"]
    assert "world" not in rows["planners"] and "gossip" not in rows["planners"].split("may use:")[1]


def test_copy_passes(tree: Path):
    p = run(tree)
    assert p.returncode == 0, p.stdout + p.stderr


def test_undeclared_include_fails_naming_the_file(tree: Path):
    line = inject(tree / "cpp" / "map" / "occupancy_grid.cc", '#include "dexplore/world/episode.h"')
    p = run(tree)
    assert p.returncode == 1
    assert f"cpp/map/occupancy_grid.cc:{line}" in p.stdout
    assert "area 'map' does not depend on 'world'" in p.stdout
    assert "dexplore::world to DEPS in cpp/map/CMakeLists.txt" in p.stdout  # the fix


def test_undeclared_include_in_a_header_and_a_test_fails(tree: Path):
    inject(tree / "cpp" / "gossip" / "include" / "dexplore" / "gossip" / "plan_store.h",
           '#include "dexplore/planners/planner.h"')
    inject(tree / "tests" / "cpp" / "intent" / "ppi_field_test.cc", "#include <dexplore_msgs/plan_t.hpp>")
    p = run(tree)
    assert p.returncode == 1
    assert "cpp/gossip/include/dexplore/gossip/plan_store.h:2" in p.stdout
    assert "tests/cpp/intent/ppi_field_test.cc:2" in p.stdout
    assert "2 layering violation(s)" in p.stdout


def test_private_header_of_another_area_fails(tree: Path):
    (tree / "cpp" / "world" / "step_detail.h").write_text("#pragma once\n")
    inject(tree / "cpp" / "planners" / "rrt_tree.cc", '#include "../world/step_detail.h"')
    inject(tree / "cpp" / "bench" / "bench_scan.cc", '#include "dexplore/world/step_detail.h"')
    inject(tree / "cpp" / "planners" / "mcts_tree.cc", '#include "dexplore/sensing/internal/segment_clear_inl.h"')
    p = run(tree)
    assert p.returncode == 1
    assert "cpp/planners/rrt_tree.cc:2" in p.stdout and "belongs to area 'world'" in p.stdout
    assert "cpp/bench/bench_scan.cc:2" in p.stdout and "private header of 'world'" in p.stdout
    assert "cpp/planners/mcts_tree.cc:2" in p.stdout and "dexplore/sensing/internal/" in p.stdout


def test_cyclic_deps_fail(tree: Path):
    cmake = tree / "cpp" / "map" / "CMakeLists.txt"
    cmake.write_text(cmake.read_text().replace("DEPS dexplore::common", "DEPS dexplore::common dexplore::world"))
    p = run(tree)
    assert p.returncode == 1
    assert "cyclic DEPS" in p.stdout and "map -> world" in p.stdout


def test_a_new_area_must_be_listed_and_then_may_be_used(tree: Path):
    mission = tree / "cpp" / "mission"
    (mission / "include" / "dexplore" / "mission").mkdir(parents=True)
    header = mission / "include" / "dexplore" / "mission" / "mission.h"
    header.write_text("#pragma once\n#include \"dexplore/agent/robot_agent.h\"\n")
    (mission / "CMakeLists.txt").write_text("dexplore_add_library(mission DEPS dexplore::agent)\n")
    inject(tree / "cpp" / "world" / "episode_builder.cc", '#include "dexplore/mission/mission.h"')
    p = run(tree)
    assert p.returncode == 1
    assert "cpp/mission/CMakeLists.txt is never built" in p.stdout
    assert "area 'world' does not depend on 'mission'" in p.stdout
    top = tree / "cpp" / "CMakeLists.txt"
    top.write_text(top.read_text().replace("  agent\n", "  agent\n  mission\n", 1))
    world = tree / "cpp" / "world" / "CMakeLists.txt"
    world.write_text(world.read_text().replace("DEPS dexplore::agent", "DEPS dexplore::mission dexplore::agent"))
    p = run(tree)
    assert p.returncode == 0, p.stdout


def test_a_fixture_header_may_include_only_what_the_fixture_targets_link(tree: Path):
    # testing/planner_inputs.h includes planners (dexplore_planner_fixtures links it), not world.
    line = inject(tree / "tests" / "cpp" / "testing" / "planner_inputs.h", '#include "dexplore/world/episode.h"')
    p = run(tree)
    assert p.returncode == 1
    assert f"tests/cpp/testing/planner_inputs.h:{line}" in p.stdout
    assert "area 'testing' does not depend on 'world'" in p.stdout
