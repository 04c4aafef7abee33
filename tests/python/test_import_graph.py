"""The dexplore package keeps its floors: no upward import, no import cycle, and the report does not pull in
the sweep package.

The graph is read from the source with ast, so it counts every import a module
can make: top-level and function-local, relative and absolute ``dexplore.``
imports, and imports under ``if TYPE_CHECKING:`` too (reported as type-only): a
type named in an annotation is a dependency as well, so a type-only import may
not point upwards or close a circle either.

A *unit* is a top-level module of dexplore (``config``, ``episode``) or a
subpackage (``rl``, ``study``); ``__init__`` is the package's own __init__.py.
FLOORS places every unit; docs/design.md (section 5, "Layering") lists the
same table in words, and a test keeps the two equal.
"""
import ast
import dataclasses
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Sequence, Set, Tuple

import pytest

import dexplore

PACKAGE = Path(dexplore.__file__).parent
DESIGN = Path(__file__).resolve().parents[2] / "docs" / "design.md"

#: The floors of the package, bottom up: (name, units). A unit may import units of its own floor or
#: of lower floors, never of a higher one; units never import each other in a circle.
FLOORS: Tuple[Tuple[str, Tuple[str, ...]], ...] = (
    ("core", ("_core", "errors", "io", "msgs")),
    ("files and helpers", ("maps", "dmce_scenario", "auth", "lcmlog", "logs", "relay", "policy_file", "code_id")),
    ("episode inputs", ("config", "worlds")),
    ("episode", ("episode",)),
    ("around an episode", ("__init__", "plots", "viz", "rl", "swarm", "replay", "sweep_dir", "sweep_results")),
    ("sweeps and benchmarks", ("report", "study", "bench")),
    ("front ends", ("commands", "cli", "ros2_bridge")),
)

#: Modules of the sweep machinery that the report must not depend on.
RUNNER_SIDE = ("dexplore.study", "dexplore.study.runner", "dexplore.study.spec")


@dataclasses.dataclass(frozen=True)
class Import:
    """One import statement's edge: module `source` (in file `path`, at `line`) imports module `target`."""

    source: str
    target: str
    path: Path
    line: int
    type_only: bool

    def where(self, root: Path) -> str:
        return f"{self.path.relative_to(root.parent)}:{self.line}"


def module_names(root: Path) -> Dict[str, Path]:
    """Dotted name -> source file for every module under root (stubs stand for compiled modules)."""
    out: Dict[str, Path] = {}
    for path in sorted(root.rglob("*.py*")):
        if path.suffix not in (".py", ".pyi"):
            continue
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out.setdefault(".".join(parts), path)
    return out


def imports_of(name: str, path: Path, known: Set[str]) -> List[Import]:
    """Every dexplore import of module `name`, anywhere in its body (unknown names kept, to be caught)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    type_only = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            type_only.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    package = name if path.stem == "__init__" else name.rpartition(".")[0]
    found: List[Import] = []
    for node in ast.walk(tree):
        targets: List[str] = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                base = ".".join(base + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            # `from pkg import mod` imports the module, `from mod import x` the module
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base for alias in node.names]
        found.extend(Import(name, t, path, node.lineno, id(node) in type_only) for t in targets
                     if (t == "dexplore" or t.startswith("dexplore.")) and t != name)
    return found


def all_imports(root: Path) -> List[Import]:
    """Every dexplore import in the package, whether or not the package has the module it names."""
    known = module_names(root)
    return [imp for name, path in known.items() if path.suffix == ".py" for imp in imports_of(name, path, set(known))]


def resolved_imports(root: Path) -> List[Import]:
    known = set(module_names(root))
    return [imp for imp in all_imports(root) if imp.target in known]


def import_graph(root: Path) -> Dict[str, Set[str]]:
    graph: Dict[str, Set[str]] = {name: set() for name, path in module_names(root).items() if path.suffix == ".py"}
    for imp in resolved_imports(root):
        graph[imp.source].add(imp.target)
    return graph


def find_cycles(graph: Dict[str, Set[str]]) -> List[List[str]]:
    """Every cycle a depth-first search closes (each as a path that returns to its start)."""
    cycles: List[List[str]] = []
    state: Dict[str, str] = {}
    stack: List[str] = []

    def visit(node: str) -> None:
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                cycles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node)
    return cycles


def with_parent_packages(graph: Dict[str, Set[str]]) -> Dict[str, Set[str]]:
    """The graph plus module -> enclosing package: importing a.b.c runs a/__init__ and a/b/__init__."""
    out = {name: set(deps) for name, deps in graph.items()}
    for name in graph:
        parent = name.rpartition(".")[0]
        if parent in graph:
            out[name].add(parent)
    return out


def reachable(graph: Dict[str, Set[str]], starts: List[str]) -> Set[str]:
    seen: Set[str] = set()
    todo = list(starts)
    while todo:
        node = todo.pop()
        if node not in seen:
            seen.add(node)
            todo.extend(graph.get(node, ()))
    return seen


# ---------------------------------------------------------------------------
# Units and floors
# ---------------------------------------------------------------------------
def unit_of(module: str) -> str:
    """dexplore.rl.gym_env -> rl, dexplore.config -> config, dexplore -> __init__."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def floor_index(floors: Sequence[Tuple[str, Sequence[str]]] = FLOORS) -> Dict[str, int]:
    return {unit: i for i, (_, units) in enumerate(floors) for unit in units}


def floor_declaration_problems(root: Path, floors: Sequence[Tuple[str, Sequence[str]]] = FLOORS) -> List[str]:
    """Units the package has but no floor places (or places twice), and floor entries naming no unit."""
    units = {unit_of(m) for m in module_names(root)}
    declared = [u for _, floor_units in floors for u in floor_units]
    problems = [f"{u} is on {declared.count(u)} floors; put it on one" for u in sorted(set(declared))
                if declared.count(u) > 1]
    problems += [f"dexplore unit '{u}' is on no floor; add it to FLOORS in {Path(__file__).name} and to "
                 "docs/design.md (section 5, Layering)" for u in sorted(units - set(declared))]
    problems += [f"FLOORS names '{u}', which dexplore does not have" for u in sorted(set(declared) - units)]
    return problems


def upward_imports(root: Path, floors: Sequence[Tuple[str, Sequence[str]]] = FLOORS) -> List[str]:
    """Every import of a unit on a higher floor than the importer's, as 'file:line: ...'."""
    floor = floor_index(floors)
    out = []
    for imp in sorted(resolved_imports(root), key=lambda i: (str(i.path), i.line)):
        src, dst = unit_of(imp.source), unit_of(imp.target)
        if src in floor and dst in floor and floor[dst] > floor[src]:
            out.append(f"{imp.where(root)}: {imp.source} (floor '{floors[floor[src]][0]}') imports {imp.target} "
                       f"(floor '{floors[floor[dst]][0]}', above it){' (type-only)' if imp.type_only else ''}")
    return out


def package_cycles(root: Path) -> List[str]:
    """Every circle between units, each with the import that makes every hop (the first one, by file and line)."""
    hops: Dict[Tuple[str, str], Import] = {}
    for imp in sorted(resolved_imports(root), key=lambda i: (str(i.path), i.line)):
        key = (unit_of(imp.source), unit_of(imp.target))
        if key[0] != key[1]:
            hops.setdefault(key, imp)
    graph: Dict[str, Set[str]] = {}
    for src, dst in hops:
        graph.setdefault(src, set()).add(dst)
    out = []
    for cycle in find_cycles(graph):
        start = cycle.index(min(cycle[:-1]))  # one way to write each circle: from its first unit by name
        cycle = cycle[start:-1] + cycle[:start] + [cycle[start]]
        why = [hops[(a, b)] for a, b in zip(cycle, cycle[1:])]
        out.append(" -> ".join(cycle) + ": " + "; ".join(
            f"{imp.where(root)} imports {imp.target}{' (type-only)' if imp.type_only else ''}" for imp in why))
    return out


def documented_floors(text: str) -> List[Tuple[str, Tuple[str, ...]]]:
    """The floors table of docs/design.md: the code block after the FLOORS marker, 'name   unit, unit' per line."""
    block = re.search(r"<!-- FLOORS of tests/python/test_import_graph\.py.*?-->\s*```[a-z]*\n(.*?)```", text, re.S)
    assert block, "docs/design.md has no Python floors table (the block after '<!-- FLOORS of ...')"
    rows = []
    for line in block.group(1).splitlines():
        if line.strip():
            name, units = re.split(r"\s{2,}", line.strip(), maxsplit=1)
            rows.append((name, tuple(u.strip() for u in units.split(","))))
    return rows


# ---------------------------------------------------------------------------
# The package
# ---------------------------------------------------------------------------
def test_every_import_resolves_to_a_module_of_the_package():
    """An import the graph cannot place (e.g. `from .plots` one level too shallow) would hide its edge."""
    known = set(module_names(PACKAGE))
    unresolved = sorted(f"{imp.where(PACKAGE)}: {imp.source} imports {imp.target}"
                        for imp in all_imports(PACKAGE) if imp.target not in known)
    assert not unresolved, unresolved


def test_package_has_no_import_cycles_between_modules():
    cycles = find_cycles(import_graph(PACKAGE))
    assert not cycles, "import cycles in dexplore:\n" + "\n".join("  " + " -> ".join(c) for c in cycles)


def test_every_unit_is_on_exactly_one_floor():
    problems = floor_declaration_problems(PACKAGE)
    assert not problems, "\n".join(problems)


def test_no_import_cycle_between_packages():
    cycles = package_cycles(PACKAGE)
    assert not cycles, "import cycles between dexplore's packages and modules:\n" + "\n".join(cycles)


def test_no_import_points_up_a_floor():
    upward = upward_imports(PACKAGE)
    assert not upward, ("imports up a floor (docs/design.md section 5, Layering; move what both need down a floor):\n"
                        + "\n".join(upward))


def test_docs_list_the_floors_that_are_checked():
    assert documented_floors(DESIGN.read_text(encoding="utf-8")) == [(n, tuple(u)) for n, u in FLOORS]


def test_report_does_not_import_the_sweep_runner():
    graph = with_parent_packages(import_graph(PACKAGE))
    report_modules = [m for m in graph if m == "dexplore.report" or m.startswith("dexplore.report.")]
    assert report_modules and all(m in graph for m in RUNNER_SIDE)
    pulled = sorted(reachable(graph, report_modules) & set(RUNNER_SIDE))
    assert not pulled, f"dexplore.report imports {', '.join(pulled)} (it should need dexplore.sweep_results only)"


def test_report_does_not_load_the_sweep_runner_at_run_time():
    code = "import sys, dexplore.report; print(' '.join(m for m in sys.modules if m.startswith('dexplore.')))"
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert "dexplore.sweep_results" in loaded
    assert not set(loaded) & set(RUNNER_SIDE), loaded


# ---------------------------------------------------------------------------
# The check itself, on a copy of the package with a violation injected
# ---------------------------------------------------------------------------
@pytest.fixture
def package_copy(tmp_path: Path) -> Path:
    """The package's Python sources and stubs, copied to tmp_path/dexplore."""
    def not_source(folder, names):
        return [n for n in names if n == "__pycache__" or
                (not (Path(folder) / n).is_dir() and Path(n).suffix not in (".py", ".pyi"))]

    return Path(shutil.copytree(PACKAGE, tmp_path / "dexplore", ignore=not_source))


def append(path: Path, code: str) -> int:
    """Appends `code` to the file; returns the line number of its last line (where an import goes)."""
    text = path.read_text(encoding="utf-8").rstrip("\n") + "\n\n\n" + code.rstrip("\n") + "\n"
    path.write_text(text, encoding="utf-8")
    return len(text.splitlines())


def test_the_copy_passes(package_copy: Path):
    assert not floor_declaration_problems(package_copy)
    assert not package_cycles(package_copy)
    assert not upward_imports(package_copy)


def test_an_upward_import_is_reported_naming_the_file_and_line(package_copy: Path):
    line = append(package_copy / "maps.py", "def _injected():\n    from .episode import METRIC_KEYS")
    upward = upward_imports(package_copy)
    assert len(upward) == 1, upward
    assert upward[0].startswith(f"dexplore/maps.py:{line}: dexplore.maps (floor 'files and helpers') imports "
                                "dexplore.episode (floor 'episode', above it)"), upward


def test_a_type_only_upward_import_is_reported_too(package_copy: Path):
    line = append(package_copy / "errors.py",
                  "from typing import TYPE_CHECKING\n\nif TYPE_CHECKING:\n    from .commands import run")
    upward = upward_imports(package_copy)
    assert upward == [f"dexplore/errors.py:{line}: dexplore.errors (floor 'core') imports dexplore.commands.run "
                      "(floor 'front ends', above it) (type-only)"], upward


def test_a_loop_between_packages_of_one_floor_is_reported_naming_both_files(package_copy: Path):
    # viz/animate.py imports plots; plots importing viz closes a circle that no floor forbids.
    line = append(package_copy / "plots.py", "def _injected():\n    from .viz import scene")
    assert not upward_imports(package_copy)
    assert not find_cycles(import_graph(package_copy)), "the circle is one between packages, not modules"
    cycles = package_cycles(package_copy)
    assert len(cycles) == 1, cycles
    assert cycles[0].startswith("plots -> viz -> plots: ")
    assert f"dexplore/plots.py:{line} imports dexplore.viz.scene" in cycles[0]
    assert "dexplore/viz/animate.py:" in cycles[0] and "imports dexplore.plots" in cycles[0]


def test_the_reviews_loop_config_rl_episode_is_reported(package_copy: Path):
    """config importing the policy from dexplore.rl again (rl imports episode, which imports config)."""
    config = package_copy / "config.py"
    line = append(config, "def _injected():\n    from .rl import shipped_policy_path")
    upward = upward_imports(package_copy)
    assert [u for u in upward if u.startswith(f"dexplore/config.py:{line}: ") and "imports dexplore.rl " in u]
    cycles = package_cycles(package_copy)
    assert any(c.startswith("config -> rl -> config: ") and f"dexplore/config.py:{line}" in c for c in cycles), cycles


def test_a_module_on_no_floor_is_reported(package_copy: Path):
    (package_copy / "newthing.py").write_text("from . import errors\n", encoding="utf-8")
    problems = floor_declaration_problems(package_copy)
    assert len(problems) == 1 and problems[0].startswith("dexplore unit 'newthing' is on no floor"), problems


def test_the_docs_table_is_read_as_the_check_reads_floors():
    text = ("x\n<!-- FLOORS of tests/python/test_import_graph.py -->\n```text\n"
            "core                errors, io\nfront ends          cli\n```\n")
    assert documented_floors(text) == [("core", ("errors", "io")), ("front ends", ("cli",))]


def test_cycle_finder_sees_function_local_absolute_and_type_only_imports(tmp_path):
    pkg = tmp_path / "dexplore"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from . import a\n")
    (pkg / "a.py").write_text("def f():\n    from .sub import b\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "b.py").write_text("import dexplore.c\n")
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .sub import b\n"
                              "def g():\n    from dexplore import a\n")
    assert find_cycles(import_graph(pkg)) == [["dexplore.a", "dexplore.sub.b", "dexplore.c", "dexplore.a"],
                                              ["dexplore.sub.b", "dexplore.c", "dexplore.sub.b"]]
