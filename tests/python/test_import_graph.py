"""The dexplore package has no import cycles, and the report does not pull in the sweep package.

The graph is read from the source with ast, so it counts every import a module
can run: top-level and function-local, relative and absolute ``dexplore.``
imports. Imports under ``if TYPE_CHECKING:`` never run and are left out.
"""
import ast
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Set

import dexplore

PACKAGE = Path(dexplore.__file__).parent

#: Modules of the sweep machinery that the report must not depend on.
RUNNER_SIDE = ("dexplore.study", "dexplore.study.runner", "dexplore.study.spec")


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


def imports_of(name: str, path: Path, known: Set[str]) -> Set[str]:
    """The dexplore modules that module `name` imports anywhere in its body (unknown names kept, to be caught)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    type_only = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            type_only.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    package = name if path.stem == "__init__" else name.rpartition(".")[0]
    found: Set[str] = set()
    for node in ast.walk(tree):
        if id(node) in type_only:
            continue
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                base = ".".join(base + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            for alias in node.names:  # `from pkg import mod` imports the module, `from mod import x` the module
                found.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base)
    return {m for m in found if (m == "dexplore" or m.startswith("dexplore.")) and m != name}


def all_imports(root: Path) -> Dict[str, Set[str]]:
    """Module -> every dexplore name it imports, whether or not the package has such a module."""
    known = module_names(root)
    return {name: imports_of(name, path, set(known)) for name, path in known.items() if path.suffix == ".py"}


def import_graph(root: Path) -> Dict[str, Set[str]]:
    known = set(module_names(root))
    return {name: deps & known for name, deps in all_imports(root).items()}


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


def test_every_import_resolves_to_a_module_of_the_package():
    """An import the graph cannot place (e.g. `from .plots` one level too shallow) would hide its edge."""
    known = set(module_names(PACKAGE))
    unresolved = sorted(f"{name} imports {dep}" for name, deps in all_imports(PACKAGE).items()
                        for dep in deps if dep not in known)
    assert not unresolved, unresolved


def test_package_has_no_import_cycles():
    cycles = find_cycles(import_graph(PACKAGE))
    assert not cycles, "import cycles in dexplore:\n" + "\n".join("  " + " -> ".join(c) for c in cycles)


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


def test_cycle_finder_sees_function_local_and_absolute_imports(tmp_path):
    pkg = tmp_path / "dexplore"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from . import a\n")
    (pkg / "a.py").write_text("def f():\n    from .sub import b\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "b.py").write_text("import dexplore.c\n")
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .sub import b\n"
                              "def g():\n    from dexplore import a\n")
    assert find_cycles(import_graph(pkg)) == [["dexplore.a", "dexplore.sub.b", "dexplore.c", "dexplore.a"]]
