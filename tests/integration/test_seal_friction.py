"""Load-dependent seal friction ([H] eq 16) in a simulated boom cycle of the shipped loader: the
cylinder force carries exactly μ_s·|F_hyd|·tanh(v/v_s) more friction, and a machine without the
option reproduces the constant-friction law to the bit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcalc.config.loader import load_run
from loadcalc.core.jit import kernel
from loadcalc.numeric.circuit_layout import (
    FP_AP,
    FP_AR,
    FP_AS,
    FP_FC,
    FP_FV,
    FP_KS,
    FP_LMAX,
    FP_LMIN,
    FP_MUS,
    FP_NS,
    FP_VS,
)
from loadcalc.physics.contact import cylinder_stop_force
from loadcalc.physics.hydraulics.chamber import cylinder_force
from loadcalc.pipeline.case import run_case
from tests.conftest import ROOT

RUN = ROOT / "configs" / "runs" / "boom_cycle.yaml"
SHORT = ("duration=2.5",)  # the boom rises from 0.5 s at full lever
MU = 0.02


def _case(*overrides):
    return run_case(load_run(RUN, SHORT + overrides).run)


@pytest.fixture(scope="module")
def default():
    return _case()


@pytest.fixture(scope="module")
def loaded():
    return _case(
        *(f"machine.cylinders.{c}.friction.load_coefficient={MU}" for c in ("lift", "tilt"))
    )


@kernel
def _constant_law_force(y, fpar):
    """Every cylinder's axial force at the states y (ns, 4n) by the constant-friction law:
    A_pis·P_pis − A_rod·P_rod − (F_c·tanh(v/v_s) + c_v·v) + stroke-end contact, the same
    operations in the same order as the circuit kernel."""
    ns, n = y.shape[0], fpar.shape[0]
    out = np.empty((ns, n))
    for s in range(ns):
        for i in range(n):
            length, vel = y[s, i], y[s, n + i]
            p = fpar[i]
            f_hyd = cylinder_force(y[s, 2 * n + i], y[s, 3 * n + i], p[FP_AP], p[FP_AR])
            friction = p[FP_FC] * math.tanh(vel / p[FP_VS]) + p[FP_FV] * vel
            stop = cylinder_stop_force(
                length, vel, p[FP_LMIN], p[FP_LMAX], p[FP_KS], p[FP_NS], p[FP_AS]
            )
            out[s, i] = f_hyd - friction + stop
    return out


def _parts(res):
    """(F_hyd, velocity, length) per sample and cylinder from the solved states."""
    y, fpar = res.solution.y, res.arrays.fpar
    n = fpar.shape[0]
    f_hyd = fpar[:, FP_AP] * y[:, 2 * n : 3 * n] - fpar[:, FP_AR] * y[:, 3 * n : 4 * n]
    return f_hyd, y[:, n : 2 * n], y[:, :n]


def test_the_force_carries_the_load_dependent_friction_at_every_sample(loaded):
    """F_hyd − F_cyl = (F_c + μ_s·|F_hyd|)·tanh(v/v_s) + c_v·v at every sample inside the
    strokes (no contact force there), to 1e-6 N on forces of ~10⁵ N; its power is never
    negative (the seals only dissipate)."""
    fpar = loaded.arrays.fpar
    assert np.all(fpar[:, FP_MUS] == MU)
    f_hyd, v, length = _parts(loaded)
    inside = (length > fpar[:, FP_LMIN]) & (length < fpar[:, FP_LMAX])
    assert inside.all()
    dry = fpar[:, FP_FC] + MU * np.abs(f_hyd)
    friction = dry * np.tanh(v / fpar[:, FP_VS]) + fpar[:, FP_FV] * v
    assert np.max(np.abs((f_hyd - loaded.histories.force) - friction)) < 1e-6
    assert np.max(np.abs(f_hyd[:, 0])) > 1e5  # [N]: the lift carries the boom
    assert np.min((f_hyd - loaded.histories.force) * v) > -1e-9  # [W]


def test_at_a_steady_speed_the_friction_grows_by_mu_times_the_hydraulic_force(loaded):
    """While the lift extends steadily (v > 20·v_s, tanh = 1 to 1e-17) its force differs from
    the constant law at the same state by exactly μ_s·|F_hyd| (1e-9 relative), on hundreds
    of samples."""
    f_hyd, v, _ = _parts(loaded)
    fpar = loaded.arrays.fpar
    constant = _constant_law_force(loaded.solution.y, fpar)
    steady = v[:, 0] > 20.0 * fpar[0, FP_VS]
    assert steady.sum() > 300
    extra = constant[steady, 0] - loaded.histories.force[steady, 0]
    np.testing.assert_allclose(extra, MU * np.abs(f_hyd[steady, 0]), rtol=1e-9)


def test_a_machine_without_the_option_is_the_constant_law_to_the_bit(default):
    """The shipped machine (no load_coefficient): every cylinder force of the run equals, bit
    for bit, the constant-friction law evaluated at the solved states; a run with μ_s = 0 set
    explicitly has the identical peak table."""
    assert np.all(default.arrays.fpar[:, FP_MUS] == 0.0)
    constant = _constant_law_force(default.solution.y, default.arrays.fpar)
    assert np.array_equal(default.histories.force, constant)
    zero = _case("machine.cylinders.lift.friction.load_coefficient=0.0")
    assert zero.peaks.channel == default.peaks.channel
    assert np.array_equal(zero.peaks.value, default.peaks.value)
    assert np.array_equal(zero.peaks.concurrent, default.peaks.concurrent)
