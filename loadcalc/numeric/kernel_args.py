"""The named structures the compiled kernels take (:mod:`loadcalc.numeric.kernels`).

numba reads a NamedTuple's fields by name, so a kernel asks for ``case.circuit.fpar`` instead of
the fourteenth positional array. The packers fill them: :mod:`loadcalc.simulation.arrays`
(circuit, levers), :mod:`loadcalc.simulation.dig_arrays` (dig); the column layouts of the
packed tables are :mod:`loadcalc.numeric.circuit_layout`,
:mod:`loadcalc.numeric.dig_layout` and :mod:`loadcalc.physics.soil.cutting` (SP_*, DP_*). SI units.
"""

from typing import NamedTuple

import numpy as np

from loadcalc.numeric import dig_layout as L
from loadcalc.numeric import seabed_layout as S
from loadcalc.numeric import swing_layout as SW
from loadcalc.numeric import water_layout as W
from loadcalc.physics.soil import cutting as C


class Linkage(NamedTuple):
    """The machine's numbers for the generated model and its position solve."""

    prm: np.ndarray  # model parameters, in the order of the compiled model's param_keys
    newton_tol: float  # step size that ends Newton on the loop closures [m, rad]
    newton_max_iter: int


class Circuit(NamedTuple):
    """Hydraulic circuit and stop blocks (columns: circuit_layout FP_*, GP_*, SP_*)."""

    fpar: np.ndarray  # (n_cyl, N_FPAR) per cylinder
    valve_throw: np.ndarray  # (n_cyl, m) spool-area table: throw [-], zero-padded
    valve_area: np.ndarray  # (n_cyl, m) [m²]
    valve_n: np.ndarray  # (n_cyl,) int: table lengths
    gpar: np.ndarray  # (N_GPAR,) oil, pump and gravity
    stop_index: np.ndarray  # (n_stop, 2) int: q index of the body angle, of its carrier (-1)
    stop_par: np.ndarray  # (n_stop, N_SPAR)
    stop_turn: np.ndarray  # (n_stop, n_el): φ per elastic coordinate (none: a rigid machine)


class Levers(NamedTuple):
    """Lever throw against time per cylinder: piecewise linear tables, zero-padded."""

    time: np.ndarray  # (n_cyl, k) [s]
    throw: np.ndarray  # (n_cyl, k) [-], + extends
    n: np.ndarray  # (n_cyl,) int: table lengths (0: valve closed)


class Dig(NamedTuple):
    """Soil, pile, bucket and operator of a dig phase; ``phase`` 0: not a dig cycle."""

    phase: int  # 1 crowding, 2 filling, 3 rollback, 4 settling (dig_layout)
    gains: np.ndarray  # (n_cyl,) speed-band gain [s/m], sign of the rolling/lifting direction
    sp: np.ndarray  # (N_SP,) soil (cutting SP_*)
    dp: np.ndarray  # (N_DP,) dig and phase parameters (cutting DP_*)
    table: np.ndarray  # β(ρ) [rad], the wedge's failure angle over the rake table
    digi: np.ndarray  # (N_DI,) int indices (dig_layout DI_*)
    digf: np.ndarray  # (N_DF,) floats (dig_layout DF_*)


class Prescribed(NamedTuple):
    """A run's prescribed loads (config.run.PrescribedLoad): tables per load, zero-padded."""

    time: np.ndarray  # (m, k) [s]
    fx: np.ndarray  # (m, k) [N], in the frame below
    fy: np.ndarray  # (m, k) [N]
    mz: np.ndarray  # (m, k) [N·m]
    n: np.ndarray  # (m,) int: table lengths
    angle_q: np.ndarray  # (m,) int: q index of the body's angle for a body-frame load, else -1
    slot: np.ndarray  # (m,) int: index of Fx_<name> in the external-load vector (Fy, Mz next)


class Servo(NamedTuple):
    """Position-servo cylinders (config.operator.Servo); ``active`` 0: the valves drive them."""

    active: int
    k: np.ndarray  # (n_cyl,) stiffness [N/m]
    c: np.ndarray  # (n_cyl,) damping [N·s/m]
    f0: np.ndarray  # (n_cyl,) force holding the initial pose [N]
    time: np.ndarray  # (n_cyl, m) [s]
    length: np.ndarray  # (n_cyl, m) reference length [m]
    rate: np.ndarray  # (n_cyl, m) reference rate [m/s]
    n: np.ndarray  # (n_cyl,) int: table lengths


class Water(NamedTuple):
    """The water and the hydrodynamic members of a run (columns: water_layout WI_*, WP_*,
    WG_*); ``active`` 0: a dry run."""

    active: int
    gpar: np.ndarray  # (N_WG,) level, density
    depth: np.ndarray  # (k,) the current table: depth below the level [m]
    speed: np.ndarray  # (k,) current speed, + along x [m/s]
    mint: np.ndarray  # (n_member, N_WI) int
    mpar: np.ndarray  # (n_member, N_WP)


class Seabed(NamedTuple):
    """The seabed a run's cutting edge cuts (columns: seabed_layout SB_*, SI_*); ``active``
    0: no seabed."""

    active: int
    x: np.ndarray  # (k,) the surface's positions [m]
    y: np.ndarray  # (k,) its heights [m]
    par: np.ndarray  # (N_SB,)
    idx: np.ndarray  # (N_SI,) int
    digi: np.ndarray  # (N_DI,) int: the tool body's prm indices (dig_layout DI_MASS…DI_CY)
    digf: np.ndarray  # (N_DF,) its mass properties and payload centre (DF_PX…DF_CY)


class Swing(NamedTuple):
    """The turntable, its motor and the lateral loads of a run that swings (columns:
    swing_layout SW_*); ``active`` 0: the swing braked, the plane fixed."""

    active: int
    par: np.ndarray  # (N_SW,)
    mass: np.ndarray  # (n_body,) every body's mass [kg] (a cylinder's × count)
    tensor: np.ndarray  # (n_body, 3) I_xx, I_yy, I_xy about the mass centre, body axes [kg·m²]
    angle: np.ndarray  # (n_body,) int: q index of the body's frame angle
    valve_throw: np.ndarray  # (k,) the swing valve's area table: throw [-]
    valve_area: np.ndarray  # (k,) [m²]
    lever_time: np.ndarray  # (k,) the swing lever [s]
    lever_throw: np.ndarray  # (k,) [-]
    lever_n: int  # its length (0: closed)
    lat_time: np.ndarray  # (m, k) the lateral loads' tables [s]
    lat_value: np.ndarray  # (m, k) [N], + to the left
    lat_n: np.ndarray  # (m,) int: table lengths
    lat_tool: np.ndarray  # (m,) int: the row of the load's point in the tool points


class Case(NamedTuple):
    """Everything a right-hand side needs besides the time, the state and the warm start."""

    linkage: Linkage
    circuit: Circuit
    levers: Levers
    ext: np.ndarray  # external load channels held constant (zeros in dig cycles) [N, N·m]
    dig: Dig
    loads: Prescribed  # added to ext at every time (loadcalc.numeric.kernels.loads)
    servo: Servo  # the cylinders' forces when active (loadcalc.numeric.kernels.servo)
    water: Water  # the water loads when active (loadcalc.numeric.kernels.water)
    seabed: Seabed  # the cut's loads when active (loadcalc.numeric.kernels.seabed)
    swing: Swing  # the slew when active (loadcalc.numeric.kernels.swing)


def no_loads() -> Prescribed:
    """The Prescribed of a run without prescribed loads (empty arrays of the right types)."""
    e = np.zeros((0, 1))
    i = np.zeros(0, dtype=np.int64)
    return Prescribed(e, e, e, e, i, i, i)


def no_water() -> Water:
    """The Water of a dry run (inactive; arrays of the right types, never read)."""
    return Water(
        0,
        np.zeros(W.N_WG),
        np.zeros(0),
        np.zeros(0),
        np.zeros((0, W.N_WI), dtype=np.int64),
        np.zeros((0, W.N_WP)),
    )


def no_seabed() -> Seabed:
    """The Seabed of a run without one (inactive; arrays of the right types, never read)."""
    return Seabed(
        0,
        np.zeros(1),
        np.zeros(1),
        np.zeros(S.N_SB),
        np.zeros(S.N_SI, dtype=np.int64),
        np.zeros(L.N_DI, dtype=np.int64),
        np.zeros(L.N_DF),
    )


def no_swing() -> Swing:
    """The Swing of a run whose swing is braked (inactive; arrays of the right types)."""
    i = np.zeros(0, dtype=np.int64)
    z = np.zeros(2)
    return Swing(
        0,
        np.zeros(SW.N_SW),
        np.zeros(0),
        np.zeros((0, 3)),
        i,
        z,
        z,
        z,
        z,
        0,
        np.zeros((0, 1)),
        np.zeros((0, 1)),
        i,
        i,
    )


def no_servo(n_cyl: int) -> Servo:
    """The Servo of a valve-driven run (inactive; arrays of the right types, never read)."""
    z = np.zeros(n_cyl)
    t = np.zeros((n_cyl, 1))
    return Servo(0, z, z, z, t, t, t, np.ones(n_cyl, dtype=np.int64))


def no_dig(n_cyl: int) -> Dig:
    """The Dig of a run without soil (phase 0; arrays of the right types, never read)."""
    return Dig(
        0,
        np.zeros(n_cyl),
        np.zeros(C.N_SP),
        np.zeros(C.N_DP),
        np.zeros(2),
        np.zeros(L.N_DI, dtype=np.int64),
        np.zeros(L.N_DF),
    )


class Generated(NamedTuple):
    """The part of a model generated for its topology (loadcalc.numeric.codegen): its six
    functions and its sizes. A kernel takes it as its first argument, ``g``.

    Each function is compiled with a fixed signature and held as a first-class function of
    that signature (loadcalc.numeric.kernel_set.FirstClass; a bare compiled function in a
    NamedTuple is typed by its identity instead): every topology's functions then have the
    same type, so each kernel compiles once for all machines."""

    closure: object  # (q, prm) → Φ (n_dep,) [m], ∂Φ/∂q_dep, ∂Φ/∂q_ind
    kane_mass_forcing: object  # (q, u, x, prm) → M (n_q, n_q), F0 (n_q,), B (n_q, n_load)
    frames: object  # (q, u, prm) → ∂o/∂q, a_o at u' = 0, o: flexible then wet bodies' frames
    body_kinematics: object  # (q, u, du, prm) → mass centres, angles, joints, tool points
    tool_motion: object  # (q, u, prm) → tool points (n_tool, 2) [m], velocities [m/s]
    mass_centre_x: object  # (q, prm) → x_c (n_body,) [m], ∂x_c/∂q (n_body, n_q)
    n_ind: int  # independent coordinates: cylinder lengths [m], then the elastic ones
    n_cyl: int  # cylinders
    n_el: int  # elastic coordinates of the flexible bodies (n_ind − n_cyl)
    n_dep: int  # dependent coordinates: body angles, cylinder axis angles [rad]
    n_q: int  # n_ind + n_dep
    n_body: int  # moving bodies (rigid bodies, cylinder barrels and rods)
    n_joint: int  # revolute joints
    n_tool: int  # tool points: cutting edge, payload centre
    n_load: int  # load channels: gravity, one force per cylinder, external loads
    n_flex: int  # flexible bodies
    n_wet: int  # bodies under water (their frames follow the flexible bodies' in frames)
    flex: np.ndarray  # (n_flex, 5) int64, per flexible body (mechanics.kane.FlexibleFrame):
    # the index of its frame angle in q, of its first elastic coordinate, its elastic
    # coordinates, the index of its particle block in the parameters, its particles. One array
    # of them, not five: every array a kernel's argument carries costs at every call


GENERATED_FUNCTIONS = GENERATED_FUNCTIONS = Generated._fields[:6]
"""The names of the generated functions (the rest of :class:`Generated` are sizes, read from
the generated module's constants of the same name in capitals, and ``flex``)."""
FLEX_THETA, FLEX_ETA, FLEX_NQ, FLEX_PRM, FLEX_NPART = range(5)  # the columns of Generated.flex
