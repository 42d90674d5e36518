"""The names the generated part of a model module defines, for the kernel modules beside it.

A model module is written per topology by :mod:`loadcalc.numeric.codegen`: sympy's functions
of that topology first, then the kernel modules of this package, spliced in the order of
:data:`loadcalc.numeric.kernels.SOURCES`. The kernel modules import the generated names from
here so that linters, editors and readers can follow them; the code generator drops those
imports (and the kernels' imports of one another) when it splices, since in the model module
the names are defined above them. Nothing here is ever called: the constants are placeholders
and the functions only document what the generated ones take and return.
"""

N_IND = 0  # independent coordinates: the cylinder lengths [m], then the elastic ones
N_CYL = 0  # cylinders
N_EL = 0  # elastic coordinates of the flexible bodies (N_IND − N_CYL)
N_DEP = 0  # dependent coordinates: body angles, cylinder axis angles [rad]
N_Q = 0  # N_IND + N_DEP
N_BODY = 0  # moving bodies (rigid bodies, cylinder barrels and rods)
N_JOINT = 0  # revolute joints
N_TOOL = 0  # tool points: cutting edge, payload centre
N_LOAD = 0  # load channels: gravity, one force per cylinder, external loads
N_FLEX = 0  # flexible bodies; per flexible body (int64 arrays, mechanics.kane.FlexibleFrame):
FLEX_THETA = None  # the index of its frame angle in q
FLEX_ETA = None  # the index of its first elastic coordinate in q
FLEX_NQ = None  # its elastic coordinates
FLEX_PRM = None  # the index of its particle block in the parameters
FLEX_NPART = None  # its particles
N_WET = 0  # bodies under water (their frames follow the flexible bodies' in ``frames``)
WET_THETA = None  # per wet body, the index of its angle in q (int64 array)


def njit(*args, **kwargs):
    """``numba.njit``, or the identity where the model runs as plain Python."""
    if args and callable(args[0]):
        return args[0]
    return lambda f: f


def closure(q, prm):
    """Loop closures Φ(q) [m] (N_DEP,), ∂Φ/∂q_dep (N_DEP, N_DEP), ∂Φ/∂q_ind (N_DEP, N_IND)."""
    raise NotImplementedError("defined by the generated model module")


def kane_mass_forcing(q, u, x, prm):
    """Kane's mass matrix (N_Q, N_Q), velocity forcing F0 (N_Q,) and load matrix B
    (N_Q, N_LOAD): M·u' = F0 + B·λ; x is ∂q_dep/∂q_ind flattened (speeds [W] 11–14); without
    the flexible members' inertia (numeric.kernels.linkage.mass_forcing adds it)."""
    raise NotImplementedError("defined by the generated model module")


def frames(q, u, prm):
    """Per flexible body, then per wet body, its frame origin's velocity Jacobian ∂o/∂q
    (2·(N_FLEX + N_WET), N_Q), its acceleration at u' = 0 and its position (2·(N_FLEX + N_WET),)
    [m]."""
    raise NotImplementedError("defined by the generated model module")


def body_kinematics(q, u, du, prm):
    """Mass-centre positions, velocities, accelerations (N_BODY, 2); angles, rates,
    angular accelerations (N_BODY,); joint positions (N_JOINT, 2); tool points and their
    velocities (N_TOOL, 2); ground frame, SI."""
    raise NotImplementedError("defined by the generated model module")


def tool_motion(q, u, prm):
    """Tool points (N_TOOL, 2) [m] and their velocities (N_TOOL, 2) [m/s]."""
    raise NotImplementedError("defined by the generated model module")


def mass_centre_x(q, prm):
    """The mass centres' x (N_BODY,) [m] and their Jacobian ∂x_c/∂q (N_BODY, N_Q): the yaw
    inertia of a run that swings (numeric.kernels.swing, docs/swing.md eq S1)."""
    raise NotImplementedError("defined by the generated model module")
