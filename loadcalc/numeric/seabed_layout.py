"""Column layout of the seabed arrays the compiled cutting loads take
(:mod:`loadcalc.numeric.kernels.seabed`), packed by :mod:`loadcalc.simulation.seabed_arrays`.
SI units, angles in radians."""

# seabed.par
SB_KIND = 0  # 0 sand (fully cavitating), 1 clay, 2 rock (loadcalc.physics.soil.miedema)
SB_PHI = 1  # φ [rad] (sand)
SB_DELTA = 2  # δ [rad] (sand)
SB_STRENGTH = 3  # clay: cohesion c [Pa]; rock: specific energy E [Pa]
SB_ADHESION = 4  # clay: adhesion a [Pa]
SB_DENSITY = 5  # the seabed's saturated bulk density [kg/m³]
SB_WATER_DENSITY = 6  # ρ_w [kg/m³] (0: dry)
SB_WATER_LEVEL = 7  # still water level, ground-frame y [m]
SB_WIDTH = 8  # cut width w [m]
SB_BLADE = 9  # blade height h_b [m]
SB_OFFSET = 10  # added to the blade angle [rad]
SB_MOBILISE = 11  # mobilisation speed [m/s]
SB_LINE_X = 12  # the tool's line, cutting edge → hinge, in the tool body's frame: x [m]
SB_LINE_Y = 13  # … y [m]
N_SB = 14

# seabed.idx
SI_THETA = 0  # q index of the tool body's angle
SI_SLOT = 1  # index of Fx_edge in the external-load vector (Fy_edge next)
N_SI = 2

# the cut at one instant (Samples.seabed[:, k])
SEABED_OUT = (
    "cut_depth",
    "blade_angle",
    "shear_angle",
    "f_h",
    "f_v",
    "cut_rate",
    "mobilised",
    "cut_volume",
)
CUT_DEPTH, BLADE_ANGLE, SHEAR_ANGLE, F_H, F_V, CUT_RATE, MOBILISED, CUT_VOLUME = range(8)
N_SEABED_OUT = 8
