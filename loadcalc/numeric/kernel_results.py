"""The named structures the compiled kernels return (the counterparts of
:mod:`loadcalc.numeric.kernel_args`): numba builds a NamedTuple in compiled code and hands it
to Python with its field names, so no caller unpacks a long tuple by position. SI units;
``ns`` samples, ``n`` cylinders, the other sizes those of the generated model.
"""

from enum import IntEnum
from typing import NamedTuple

import numpy as np


class Status(IntEnum):
    """How a call of the compiled integrator ended."""

    OK = 0  # reached the end time
    EVENT = 1  # a terminal event fired (``Integration.event``)
    STEP_TOO_SMALL = -1  # the step size fell below the time resolution
    NOT_FINITE = -2  # the state or its derivative became NaN or infinite
    NO_PROGRESS = -3  # the right-hand-side budget (Settings.max_rhs) ran out first


STATUS_OK, STATUS_EVENT = int(Status.OK), int(Status.EVENT)
STATUS_STEP_TOO_SMALL, STATUS_NOT_FINITE = int(Status.STEP_TOO_SMALL), int(Status.NOT_FINITE)
STATUS_NO_PROGRESS = int(Status.NO_PROGRESS)
"""The codes as plain integers, for the compiled integrator."""


class PositionSolve(NamedTuple):
    """The linkage assembled at given cylinder lengths (Newton on the loop closures)."""

    q: np.ndarray  # (n_q,) every coordinate: the lengths, then the dependent angles
    converged: bool
    iterations: int
    step: float  # the last Newton step [m, rad]


class Settings(NamedTuple):
    """The compiled integrator's settings (:func:`integrate_case`)."""

    rtol: float
    atol: np.ndarray  # (n_y,) absolute tolerance per state
    max_step: float  # [s]
    max_order: int  # of the NDF formulas, 1–5
    max_rhs: int  # right-hand-side evaluations allowed before the call gives up (NO_PROGRESS)


class Events(NamedTuple):
    """A segment's terminal events: for each, the observable it watches (an index of
    loadcalc.numeric.dig_layout OBS_NAMES), its threshold and direction (+1 rising, −1
    falling, 0 either); and a time event, reported as event index ``observable.size``."""

    observable: np.ndarray  # (k,) int
    threshold: np.ndarray  # (k,)
    direction: np.ndarray  # (k,) int
    time: float  # [s], inf: none


class Integration(NamedTuple):
    """One call of the compiled integrator (:func:`integrate_case`)."""

    samples: np.ndarray  # (len(t_eval), n_y): the filled rows first
    n_samples: int  # rows of ``samples`` filled (those of t_eval up to t_stop)
    status: int  # a Status
    event: int  # index of the event that fired, −1: none
    t_stop: float  # where it stopped [s]
    y_stop: np.ndarray  # (n_y,) the state there
    counters: np.ndarray  # (5,) int: rhs calls, Jacobians, LU factorisations, accepted and
    #                       rejected steps


class Samples(NamedTuple):
    """Everything at every output sample (:func:`sample_histories`); the sample axis first."""

    q: np.ndarray  # (ns, n_q) coordinates [m, rad]
    u: np.ndarray  # (ns, n_q) speeds
    du: np.ndarray  # (ns, n_q) their derivatives
    loads: np.ndarray  # (ns, n_load) load channels [N, N·m]
    throw: np.ndarray  # (ns, n) lever throws [-]
    supply_pressure: np.ndarray  # (ns,) [Pa]
    valve_flow_piston: np.ndarray  # (ns, n) into the piston chambers [m³/s]
    valve_flow_rod: np.ndarray  # (ns, n) out of the rod chambers [m³/s]
    force: np.ndarray  # (ns, n) cylinder axial forces [N]
    cm_pos: np.ndarray  # (ns, n_body, 2) mass centres [m]
    cm_vel: np.ndarray  # (ns, n_body, 2) [m/s]
    cm_acc: np.ndarray  # (ns, n_body, 2) [m/s²]
    angle: np.ndarray  # (ns, n_body) [rad]
    omega: np.ndarray  # (ns, n_body) [rad/s]
    alpha: np.ndarray  # (ns, n_body) [rad/s²]
    joint_pos: np.ndarray  # (ns, n_joint, 2) [m]
    tool_pos: np.ndarray  # (ns, n_tool, 2) [m]
    tool_vel: np.ndarray  # (ns, n_tool, 2) [m/s]
    water: np.ndarray  # (ns, n_member, 3, 3) water loads by component (water_layout)
    seabed: np.ndarray  # (ns, N_SEABED_OUT) the cut's state (seabed_layout.SEABED_OUT)
    swing: np.ndarray  # (ns, N_SWING_OUT) the slew (swing_layout.SWING_OUT)
    assembled: bool  # the linkage assembled at every sample


class DigSamples(NamedTuple):
    """A dig cycle's inputs at every output sample (:func:`dig_sample_inputs`)."""

    soil: np.ndarray  # (ns, N_OUT) soil state (loadcalc.physics.soil.cutting OUT_NAMES)
    throws: np.ndarray  # (ns, n) lever throws [-]
    external: np.ndarray  # (ns, n_ext) external loads [N, N·m]
    payload: np.ndarray  # (ns,) payload mass carried by the tool [kg]
    assembled: bool  # the linkage assembled at every sample
