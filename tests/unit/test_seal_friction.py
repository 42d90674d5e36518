"""Cylinder seal friction, [H] eq (16) with a load-dependent Coulomb part: the one function the
compiled circuit calls, its machine-file option and the column it is packed into."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcalc.config.loader import load_machine
from loadcalc.core.errors import ConfigError
from loadcalc.core.jit import kernel
from loadcalc.numeric.circuit_layout import FP_FC, FP_MUS
from loadcalc.physics.hydraulics.cylinder import friction_force
from loadcalc.simulation.arrays import circuit_arrays
from tests.conftest import MACHINES


@kernel
def _constant_law(velocity, coulomb, viscous, v_scale):
    """The seal friction before the load-dependent part (F_c·tanh(v/v_s) + c_v·v), compiled the
    same way."""
    return coulomb * math.tanh(velocity / v_scale) + viscous * velocity


def _grid():
    rng = np.random.default_rng(16)
    n = 400
    v = np.concatenate([rng.normal(0.0, 0.05, n), [0.0, 1e-6, -1e-6, 0.3, -0.3]])
    f = rng.normal(0.0, 2e5, v.size) * rng.choice([1e-6, 1.0, 10.0], v.size)
    fc = rng.uniform(0.0, 3000.0, v.size)
    cv = rng.uniform(0.0, 1e4, v.size)
    vs = rng.choice([1e-4, 1e-3, 1e-2], v.size)
    return v, f, fc, cv, vs


@pytest.mark.parametrize("mu", [0.0, 0.005, 0.05, 0.3])
def test_friction_is_the_closed_form(mu):
    """(F_c + μ_s·|F_hyd|)·tanh(v/v_s) + c_v·v to 1e-12 of its scale, over a spread of speeds
    (around and far beyond v_s), hydraulic forces of either sign and friction parameters."""
    for v, f, fc, cv, vs in zip(*_grid(), strict=True):
        got = friction_force(v, f, fc, mu, cv, vs)
        want = (fc + mu * abs(f)) * np.tanh(v / vs) + cv * v
        assert got == pytest.approx(want, rel=1e-12, abs=1e-9)


def test_friction_opposes_motion_and_grows_with_the_hydraulic_load():
    """Odd in the speed, even in the hydraulic force; zero at rest; at a steady speed
    (|v| ≫ v_s) the load-dependent part is exactly μ_s·|F_hyd|."""
    fc, mu, cv, vs = 1500.0, 0.02, 5000.0, 1e-3
    for v in (0.002, 0.05, 0.4):
        for f in (-3e5, 1e3, 2e5):
            assert friction_force(-v, f, fc, mu, cv, vs) == -friction_force(v, f, fc, mu, cv, vs)
            assert friction_force(v, -f, fc, mu, cv, vs) == friction_force(v, f, fc, mu, cv, vs)
            assert friction_force(v, f, fc, mu, cv, vs) > 0.0
    assert friction_force(0.0, 2e5, fc, mu, cv, vs) == 0.0
    v = 0.05  # 50 v_s: tanh = 1 − 7e-44
    delta = friction_force(v, 2e5, fc, mu, cv, vs) - friction_force(v, 2e5, fc, 0.0, cv, vs)
    assert delta == pytest.approx(mu * 2e5, rel=1e-12)


def test_without_a_load_coefficient_the_friction_is_the_constant_law_to_the_bit():
    """μ_s = 0: bit for bit the constant Coulomb + viscous law, whatever the hydraulic force."""
    for v, f, fc, cv, vs in zip(*_grid(), strict=True):
        assert friction_force(v, f, fc, 0.0, cv, vs) == _constant_law(v, fc, cv, vs)


def test_the_option_defaults_to_zero_and_is_packed_per_cylinder(tmp_path):
    """`friction.load_coefficient` is 0 unless given; the packer puts it in column FP_MUS of
    its cylinder unscaled by `count` (the hydraulic force already counts every cylinder),
    while the constant Coulomb force is scaled."""
    path = MACHINES["powerllel"]
    machine = load_machine(path)
    assert all(c.friction.load_coefficient == 0.0 for c in machine.cylinders.values())
    assert np.all(circuit_arrays(machine, None).fpar[:, FP_MUS] == 0.0)
    text = path.read_text().replace(
        "friction: {coulomb: 1500.0, viscous: 5000.0}",
        "friction: {coulomb: 1500.0, load_coefficient: 0.015, viscous: 5000.0}",
    )
    edited = tmp_path / "machine.yaml"
    edited.write_text(text)
    machine = load_machine(edited)
    lift = list(machine.cylinders).index("lift")
    fpar = circuit_arrays(machine, None).fpar
    assert fpar[lift, FP_MUS] == 0.015
    assert fpar[lift, FP_FC] == 1500.0 * machine.cylinders["lift"].count
    assert machine.cylinders["lift"].count > 1


@pytest.mark.parametrize("value", ["-0.01", "1.0", "true"])
def test_a_load_coefficient_outside_zero_to_one_is_refused(tmp_path, value):
    path = MACHINES["powerllel"]
    text = path.read_text().replace(
        "friction: {coulomb: 1500.0, viscous: 5000.0}",
        f"friction: {{coulomb: 1500.0, load_coefficient: {value}, viscous: 5000.0}}",
    )
    edited = tmp_path / "machine.yaml"
    edited.write_text(text)
    with pytest.raises(ConfigError, match="load_coefficient"):
        load_machine(edited)
