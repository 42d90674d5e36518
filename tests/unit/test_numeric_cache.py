"""The derived-model cache and the pure-Python fallback."""

from __future__ import annotations

import numpy as np

from loadcalc.config.loader import load_machine
from loadcalc.mechanics.topology import build_topology
from loadcalc.numeric.cache import cache_key, load_or_derive
from loadcalc.numeric.model import NumericModel
from tests.conftest import MACHINES, random_poses


def test_second_load_uses_the_cache(tmp_path, monkeypatch):
    """A cold load derives and writes the module; the next load of the same topology with other
    numbers (heavier arm, moved pin) reads it instead of deriving again."""
    monkeypatch.setenv("LOADCALC_CACHE_DIR", str(tmp_path))
    machine = load_machine(MACHINES["pendulum"])
    first = load_or_derive(build_topology(machine), jit=False)
    assert first.derived and first.path.exists()
    data = machine.model_dump()
    data["bodies"]["arm"]["mass"] *= 2
    data["ground"]["points"]["J3"] = (0.35, 0.25)
    other = type(machine).model_validate(data)
    assert cache_key(build_topology(other)) == cache_key(build_topology(machine))
    second = load_or_derive(build_topology(other), jit=False)
    assert not second.derived
    assert second.path == first.path


def test_topology_change_changes_the_key():
    """Renaming a joint's body point changes the structure, hence the cache key."""
    machine = load_machine(MACHINES["pendulum"])
    data = machine.model_dump()
    data["bodies"]["arm"]["points"]["J5b"] = data["bodies"]["arm"]["points"].pop("J5")
    data["cylinders"]["lift"]["rod_end"] = "arm.J5b"
    other = type(machine).model_validate(data)
    assert cache_key(build_topology(other)) != cache_key(build_topology(machine))


def test_pure_python_fallback_gives_the_compiled_numbers(model):
    """The same generated source run without numba gives the same accelerations (1e-12)."""
    py = NumericModel(model.machine, jit=False)
    assert not py.compiled.jit
    rng = np.random.default_rng(1)
    for q in random_poses(model, 2):
        rates = rng.normal(size=model.n_ind) * 0.1
        lam = model.loads(**{f"F_{c}": 1e5 for c in model.topology.cylinders})
        du_jit, _ = model.accelerations(q, rates, lam)
        du_py, _ = py.accelerations(q, rates, lam)
        assert np.allclose(du_jit, du_py, rtol=1e-12, atol=1e-12 * np.max(np.abs(du_jit)))


def test_the_compiled_code_hash_covers_every_module_compiled_code_can_reach():
    """numba's cache folder is keyed by the sources of COMPILED_PACKAGES. That is sound only if
    no other package defines a kernel and no module that defines or splices kernels imports
    one outside them (a kernel cannot call into a module it does not import, nor read its
    constants)."""
    import ast
    from pathlib import Path

    import loadcalc
    from loadcalc.core.jit import COMPILED_PACKAGES, compiled_sources

    root = Path(loadcalc.__file__).parent
    hashed = set(compiled_sources())
    every = set(root.rglob("*.py"))
    assert hashed < every and root / "core/jit.py" in hashed
    assert root / "numeric/kernels/bdf.py" in hashed and root / "physics/contact.py" in hashed
    assert root / "cli/commands.py" not in hashed and root / "analysis/reactions.py" not in hashed
    for path in every - hashed:
        text = path.read_text()
        assert "@kernel" not in text and "njit" not in text and "kernel(" not in text, path
    kernels = {p for p in hashed if "@kernel" in p.read_text() or "numeric/kernels/" in str(p)}
    assert len(kernels) > 15
    for path in kernels:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                mods = [node.module]
            elif isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            else:
                continue
            for mod in mods:
                inside = mod.split(".")[1] if mod.startswith("loadcalc.") else None
                assert inside is None or inside in COMPILED_PACKAGES, f"{path} imports {mod}"


def test_kernels_compile_once_for_every_topology(model):
    """Two machines of different topologies (a loader, the pendulum) give their generated
    parts one numba type, so the same compiled kernel serves both: no second overload is
    compiled, and each gets its own machine's accelerations."""
    from numba import typeof

    from loadcalc.numeric.kernels.linkage import accelerations

    other = (
        "powerllel"
        if model.machine.name != load_machine(MACHINES["powerllel"]).name
        else "pendulum"
    )
    loader = NumericModel(load_machine(MACHINES[other]))
    assert loader.topology.digest() != model.topology.digest()
    assert typeof(loader.g) == typeof(model.g)
    compiled = []
    for m in (model, loader):
        q = m.assemble(m.design_pose()[: m.n_ind])
        m.accelerations(q, np.zeros(m.n_ind), m.loads())
        compiled.append(len(accelerations.signatures))
    assert compiled[1] == compiled[0]  # the second machine compiled no overload of its own
    q = loader.assemble(loader.design_pose()[: loader.n_ind])
    du, _ = loader.accelerations(q, np.zeros(loader.n_ind), loader.loads())
    du_py, _ = NumericModel(loader.machine, jit=False).accelerations(
        q, np.zeros(loader.n_ind), loader.loads()
    )
    assert np.allclose(du, du_py, rtol=1e-12, atol=1e-12 * np.max(np.abs(du)))


def test_a_kernel_edit_re_derives_no_topology():
    """The model cache key follows what the generated text is made from (the symbolic model
    and the code generator), not the kernels, whose compiled code is cached apart."""
    from pathlib import Path

    import loadcalc
    from loadcalc.core.jit import package_sources
    from loadcalc.numeric.cache import MODEL_PACKAGES

    root = Path(loadcalc.__file__).parent
    keyed = set(package_sources(MODEL_PACKAGES))
    assert root / "mechanics/kane.py" in keyed
    assert not any("numeric/kernels" in str(p) for p in keyed)


def test_compile_state_says_what_a_first_use_compiles(tmp_path, monkeypatch):
    """A topology not yet derived is reported as such, and as cached once it is."""
    from loadcalc.numeric.cache import compile_state

    monkeypatch.setenv("LOADCALC_CACHE_DIR", str(tmp_path))
    topo = build_topology(load_machine(MACHINES["pendulum"]))
    assert not compile_state(topo).topology_cached
    load_or_derive(topo)
    assert compile_state(topo).topology_cached
