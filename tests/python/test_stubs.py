"""The shipped type stubs cover the compiled module (regenerate: scripts/gen_stubs.sh)."""
import ast
from pathlib import Path

import dexplore
from dexplore import _core


def test_stub_names_every_public_attribute():
    stub = Path(dexplore.__file__).with_name("_core.pyi")
    assert stub.is_file(), "python/dexplore/_core.pyi is missing: run scripts/gen_stubs.sh"
    tree = ast.parse(stub.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    public = {n for n in dir(_core) if not n.startswith("_")}
    missing = sorted(public - names)
    assert not missing, f"_core.pyi lacks {missing}: run scripts/gen_stubs.sh"
