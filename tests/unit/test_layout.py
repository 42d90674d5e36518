"""The package's layout by stage (docs/architecture.md): every package says what it owns and
what it may import, and what it says is the layers contract that import-linter checks in
``make test``; the contract itself fails on an import that looks up a stage."""

from __future__ import annotations

import importlib
import pkgutil
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import loadcalc

ROOT = Path(loadcalc.__file__).resolve().parent
PYPROJECT = ROOT.parent / "pyproject.toml"


def _layers() -> list[list[str]]:
    """The layers contract of pyproject.toml, top first, each layer's packages."""
    config = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))["tool"]["importlinter"]
    (contract,) = [c for c in config["contracts"] if c["type"] == "layers"]
    return [
        [name.strip() for name in layer.replace(":", "|").split("|")]
        for layer in contract["layers"]
    ]


def _docstring_field(doc: str, field: str) -> str:
    """The text after ``field:`` up to the next blank line or field."""
    lines = doc.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(f"{field}:"):
            text = [line.removeprefix(f"{field}:").strip()]
            for more in lines[i + 1 :]:
                if not more.strip() or ":" in more.split(" ")[0]:
                    break
                text.append(more.strip())
            return " ".join(text)
    raise AssertionError(f"no '{field}:' line")


def test_the_package_root_holds_stages_only():
    """loadcalc/ holds subpackages, __init__, __main__ and the api module, nothing else."""
    modules = {p.name for p in ROOT.glob("*.py")}
    assert modules == {"__init__.py", "__main__.py", "api.py"}
    stages = {p.name for p in ROOT.iterdir() if (p / "__init__.py").exists()}
    assert stages == {name for layer in _layers() for name in layer} - {"api"}


def test_every_package_names_its_role_and_what_it_may_import():
    packages = [m.name for m in pkgutil.walk_packages(loadcalc.__path__, "loadcalc.") if m.ispkg]
    assert len(packages) >= 17
    for name in packages:
        doc = importlib.import_module(name).__doc__ or ""
        assert _docstring_field(doc, "Role"), name
        assert _docstring_field(doc, "May import"), name


def test_each_stage_may_import_what_the_layers_contract_allows():
    """A stage's docstring lists exactly the stages below its layer: the contract in words."""
    layers = _layers()
    for depth, layer in enumerate(layers):
        below = {name for lower in layers[depth + 1 :] for name in lower}
        for name in layer:
            if name == "api":
                doc = importlib.import_module("loadcalc.api").__doc__ or ""
            else:
                doc = importlib.import_module(f"loadcalc.{name}").__doc__ or ""
            said = _docstring_field(doc, "May import").rstrip(".")
            listed = (
                set() if said == "nothing of loadcalc" else {s.strip() for s in said.split(",")}
            )
            assert listed == below, f"loadcalc.{name}: says {sorted(listed)}, layers allow {below}"


@pytest.fixture(scope="module")
def lint_imports():
    exe = Path(sys.executable).with_name("lint-imports")
    if not exe.exists():
        pytest.skip("import-linter is not installed")
    return exe


def _lint(lint_imports, tree: Path) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(tree), "PATH": "/usr/bin:/bin"}
    cmd = [str(lint_imports), "--no-cache", "--config", str(tree / "pyproject.toml")]
    return subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)


def test_the_contract_holds_and_fails_on_an_import_that_looks_up(lint_imports, tmp_path):
    kept = _lint(lint_imports, ROOT.parent)
    assert kept.returncode == 0, kept.stdout[-2000:]
    tree = tmp_path / "tree"
    shutil.copytree(ROOT, tree / "loadcalc", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(PYPROJECT, tree / "pyproject.toml")
    physics = tree / "loadcalc" / "physics" / "contact.py"
    physics.write_text(physics.read_text() + "\n\ndef _up():\n    import loadcalc.loads.peaks\n")
    broken = _lint(lint_imports, tree)
    assert broken.returncode != 0
    assert "loadcalc.physics is not allowed to import loadcalc.loads" in broken.stdout
