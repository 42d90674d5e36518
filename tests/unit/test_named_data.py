"""Named data at every boundary: outside a compiled kernel's body no code unpacks a tuple of
more than three values by position; records that cross a function boundary are named
structures (NamedTuples, dataclasses). Parallel iteration over named sequences (``zip``),
tuple literals and index constants (``A, B, C, D = range(4)``) are not records and are
allowed."""

from __future__ import annotations

import ast
from pathlib import Path

import loadcalc

ROOT = Path(loadcalc.__file__).resolve().parent
PARALLEL = {"zip", "range", "enumerate", "broadcast_arrays"}


def _compiled(node: ast.AST) -> bool:
    decorators = getattr(node, "decorator_list", [])
    names = {ast.unparse(d).split("(")[0].split(".")[-1] for d in decorators}
    return bool(names & {"kernel", "njit"})


def _allowed(value: ast.AST) -> bool:
    if isinstance(value, ast.Tuple | ast.GeneratorExp | ast.ListComp):
        return True
    if isinstance(value, ast.Call):
        name = ast.unparse(value.func).split(".")[-1]
        return name in PARALLEL
    return False


def _unpackings(path: Path, root: Path = ROOT) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip: set[int] = set()
    for node in ast.walk(tree):
        if _compiled(node):
            skip.update(id(sub) for sub in ast.walk(node))
    found = []
    for node in ast.walk(tree):
        if id(node) in skip or not isinstance(node, ast.Assign | ast.For | ast.comprehension):
            continue
        targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        value = node.value if isinstance(node, ast.Assign) else node.iter
        for target in targets:
            if isinstance(target, ast.Tuple) and len(target.elts) > 3 and not _allowed(value):
                found.append(f"{path.relative_to(root)}:{node.lineno}: {ast.unparse(target)}")
    return found


def test_no_tuple_of_more_than_three_is_unpacked_by_position():
    spliced = ROOT / "numeric" / "kernels"  # numba kernels, whose results are plain tuples
    found = []
    for path in sorted(ROOT.rglob("*.py")):
        if spliced not in path.parents:
            found += _unpackings(path)
    assert not found, "\n".join(found)


def test_the_check_sees_an_unpacking(tmp_path):
    """The rule catches what it is for (a record unpacked by position), and not a zip."""
    path = tmp_path / "probe.py"
    path.write_text(
        "def f(rows, a, b, c, d):\n"
        "    for w, x, y, z in rows:\n"
        "        pass\n"
        "    for w, x, y, z in zip(a, b, c, d):\n"
        "        pass\n"
    )
    assert _unpackings(path, tmp_path) == ["probe.py:2: (w, x, y, z)"]
