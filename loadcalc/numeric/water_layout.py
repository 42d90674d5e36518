"""Column layout of the water arrays the compiled water loads take
(:mod:`loadcalc.numeric.kernels.water`), packed by :mod:`loadcalc.simulation.water_arrays`: one
definition for the packer and the kernel. SI units."""

# per hydrodynamic member, integers mint
WI_FRAME = 0  # its body's row block in the generated ``frames`` (N_FLEX + wet index)
WI_THETA = 1  # the index of its body's angle in q
WI_SLOT = 2  # index of Fx_water_<member> in the external-load vector (Fy, Mz next)
WI_STRIPS = 3  # strips along its line [-]
N_WI = 4

# per hydrodynamic member, floats mpar (points in the body frame)
WP_AX = 0  # end A, x [m]
WP_AY = 1  # end A, y [m]
WP_BX = 2  # end B, x [m]
WP_BY = 3  # end B, y [m]
WP_WIDTH = 4  # drag width D [m]
WP_CD = 5  # drag coefficient C_D [-]
WP_CAA = 6  # C_A·A: added-mass coefficient times its section area [m²]
WP_VOLUME = 7  # displaced volume V [m³]
WP_CBX = 8  # centre of that volume, x [m]
WP_CBY = 9  # … y [m]
N_WP = 10

# the water, gpar
WG_LEVEL = 0  # still water level, ground-frame y [m]
WG_DENSITY = 1  # ρ [kg/m³]
N_WG = 2

# the components of a member's water load (Samples.water[:, member, component, :])
WATER_COMPONENTS = ("drag", "inertia", "buoyancy")  # each (fx, fy) [N] at A and mz [N·m]
