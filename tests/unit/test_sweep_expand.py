"""Sweep expansion: grid products, zipped lists, Latin hypercube by seed, weights, names."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.config.sweep import Sweep
from loadcalc.core.errors import ConfigError
from loadcalc.sweep.expand import expand
from tests.conftest import DATA, ROOT


def _sweep(*blocks):
    return Sweep(name="t", base="run.yaml", parameters=list(blocks))


def test_grid_is_the_product_in_order():
    cases = expand(_sweep({"grid": {"a": [1, 2, 3], "b.c": [4, 5]}}), DATA / "x.yaml")
    assert len(cases) == 6
    assert [(c.assignments["a"], c.assignments["b.c"]) for c in cases] == [
        (1, 4),
        (1, 5),
        (2, 4),
        (2, 5),
        (3, 4),
        (3, 5),
    ]


def test_blocks_multiply_and_zip_pairs():
    cases = expand(
        _sweep({"grid": {"a": [1, 2]}}, {"zip": {"b": [10, 20, 30], "c": [0.1, 0.2, 0.3]}}),
        DATA / "x.yaml",
    )
    assert len(cases) == 6
    assert {(c.assignments["b"], c.assignments["c"]) for c in cases} == {
        (10, 0.1),
        (20, 0.2),
        (30, 0.3),
    }


def test_zip_length_mismatch_is_a_clear_error():
    with pytest.raises(ConfigError) as exc:
        expand(_sweep({"zip": {"a": [1, 2, 3], "b": [1, 2]}}), DATA / "x.yaml")
    (issue,) = exc.value.issues
    assert issue.field == "parameters[0].zip"
    assert "lists differ in length: a has 3, b has 2" in issue.reason


def test_latin_hypercube_is_reproducible_and_stratified():
    block = {"latin_hypercube": {"samples": 8, "seed": 11, "ranges": {"x": [2, 4], "y": [0, 1]}}}
    a = expand(_sweep(block), DATA / "x.yaml")
    b = expand(_sweep(block), DATA / "x.yaml")
    other = dict(block["latin_hypercube"], seed=12)
    c = expand(_sweep({"latin_hypercube": other}), DATA / "x.yaml")
    xa = np.array([[k.assignments["x"], k.assignments["y"]] for k in a])
    xb = np.array([[k.assignments["x"], k.assignments["y"]] for k in b])
    xc = np.array([[k.assignments["x"], k.assignments["y"]] for k in c])
    np.testing.assert_array_equal(xa, xb)
    assert not np.allclose(xa, xc)
    for d, (lo, hi) in enumerate([(2, 4), (0, 1)]):
        strata = np.floor((xa[:, d] - lo) / (hi - lo) * 8).astype(int)
        assert sorted(strata) == list(range(8))  # one sample per stratum


def test_weights_are_normalised_products_and_names_stable():
    blocks = ({"grid": {"a": [1, 2]}}, {"zip": {"b": [1, 2], "weight": [1.0, 3.0]}})
    cases = expand(_sweep(*blocks), DATA / "x.yaml")
    assert sum(c.weight for c in cases) == pytest.approx(1.0)
    assert [c.weight for c in cases] == pytest.approx([0.125, 0.375, 0.125, 0.375])
    assert "weight" not in cases[0].assignments
    again = expand(_sweep(*blocks), DATA / "x.yaml")
    assert [c.name for c in cases] == [c.name for c in again]
    changed = expand(_sweep({"grid": {"a": [1, 5]}}, blocks[1]), DATA / "x.yaml")
    assert changed[0].name == cases[0].name and changed[2].name != cases[2].name


def test_soil_glob_is_the_whole_library():
    cases = expand(_sweep({"grid": {"soil": ["../../configs/soils/*.yaml"]}}), DATA / "x.yaml")
    library = sorted((ROOT / "configs" / "soils").glob("*.yaml"))
    assert [c.references["soil"] for c in cases] == [str(p) for p in library]


def test_a_missing_file_is_a_clear_error():
    with pytest.raises(ConfigError) as exc:
        expand(_sweep({"grid": {"soil": ["no_such_soil.yaml"]}}), DATA / "x.yaml")
    assert exc.value.issues[0].field == "parameters[0].grid.soil"
