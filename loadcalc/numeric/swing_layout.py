"""Column layout of the swing arrays the compiled swing kernel takes
(:mod:`loadcalc.numeric.kernels.swing`), packed by :mod:`loadcalc.simulation.swing_arrays`: one
definition for the packer and the kernel (docs/swing.md). SI units.

A run that swings carries four more states, just before the elastic block (none: a rigid
machine, the only kind that swings): the slew angle ψ [rad], its rate ω [rad/s], and the
pressures of the motor's lines A and B [Pa] (:data:`N_SWING_STATES`)."""

N_SWING_STATES = 4
ST_ANGLE, ST_RATE, ST_PA, ST_PB = 0, 1, 2, 3

# the turntable and its motor, par
SW_AXIS = 0  # x of the slew axis in the plane [m]
SW_J0 = 1  # yaw inertia of the upper works about the axis [kg·m²]
SW_D = 2  # motor displacement referred to the axis [m³/rad] (0: a free turntable)
SW_VA = 3  # oil in line A [m³]
SW_VB = 4  # oil in line B [m³]
SW_CIN = 5  # discharge coefficient, meter-in [-]
SW_COUT = 6  # discharge coefficient, meter-out [-]
SW_PPORT = 7  # line relief cracking pressure [Pa]
SW_KREL = 8  # its conductance [m³/(s·Pa)]
SW_KMU = 9  # make-up conductance [m³/(s·Pa)]
SW_LEAK = 10  # valve area at zero throw [m²]
SW_TC = 11  # Coulomb friction torque [N·m]
SW_MUS = 12  # Coulomb torque per N·m of hydraulic torque [-]
SW_CV = 13  # viscous coefficient [N·m·s/rad]
SW_WS = 14  # tanh rate scale [rad/s]
N_SW = 15

# the swing at one instant (Samples.swing[:, k])
SWING_OUT = (
    "angle",  # ψ [rad]
    "rate",  # ω [rad/s]
    "acceleration",  # ω' [rad/s²]
    "yaw_inertia",  # J(q), eq S1 [kg·m²]
    "torque",  # the motor's D·(p_A − p_B) less friction, on the turntable [N·m]
    "friction_torque",  # the friction part [N·m]
    "load_torque",  # the lateral loads' moment about the axis [N·m]
    "pressure_a",  # line A [Pa]
    "pressure_b",  # line B [Pa]
    "valve_flow_a",  # into line A through the valve [m³/s]
    "valve_flow_b",  # out of line B through the valve [m³/s]
    "throw",  # the swing lever [-]
)
(
    SO_ANGLE,
    SO_RATE,
    SO_ACC,
    SO_J,
    SO_TORQUE,
    SO_FRICTION,
    SO_LOAD,
    SO_PA,
    SO_PB,
    SO_QA,
    SO_QB,
    SO_THROW,
) = range(len(SWING_OUT))
N_SWING_OUT = len(SWING_OUT)
