"""Index layout of the integer and float dig arrays passed to the compiled dig right-hand side
(:mod:`loadcalc.numeric.kernels.dig`); built by :mod:`loadcalc.simulation.dig_arrays`."""

# integer array digi
DI_BUCKET = 0  # q index of the bucket angle
DI_MASS = 1  # prm index of the bucket mass
DI_INERTIA = 2  # prm index of the bucket central inertia
DI_CX = 3  # prm index of the bucket mass centre x (body frame)
DI_CY = 4  # ... y
DI_ROLLSTOP = 5  # index of the roll-back stop among the stops, −1: none
DI_TILT = 6  # cylinder index of the tilt cylinder
DI_TILTDIR = 7  # +1: tilt extension rolls back, −1: retraction
DI_FX = 8  # ext index of Fx_edge
DI_FY = 9  # ext index of Fy_edge
DI_MZ = 10  # ext index of Mz_tool
N_DI = 11

# float array digf
DF_ALPHA0 = 0  # cutting-edge inclination in the bucket frame [rad]
DF_PX = 1  # payload mass centre in the bucket frame x [m]
DF_PY = 2  # ... y [m]
DF_MB = 3  # bucket mass [kg]
DF_IB = 4  # bucket central inertia [kg·m²]
DF_CX = 5  # bucket mass centre x [m]
DF_CY = 6  # ... y [m]
DF_ENDTOL = 7  # tilt stroke left at "full roll" [m]
DF_BAND_LO = 8  # speed band [m/s]
DF_BAND_HI = 9
DF_T0 = 10  # start time of the current phase [s]
N_DF = 11


# observables of case_observe, for the phase events
OBS_NAMES = (
    "vehicle_speed",  # [m/s]
    "engaged_length",  # d/sin ρ, the edge's engagement (uncapped L_T) [m]
    "rake",  # ρ [rad]
    "mass",  # accumulated + wedge mass [kg]
    "volume",  # accumulated + wedge volume [m³]
    "depth",  # d [m]
    "roll_margin",  # distance to full roll: stop [rad] or tilt stroke [m], whichever is less
    "wedge_area",  # ½·d²·cot ρ [m²]
)
N_OBS = len(OBS_NAMES)
(
    OB_SPEED,
    OB_ENGAGED,
    OB_RAKE,
    OB_MASS,
    OB_VOLUME,
    OB_DEPTH,
    OB_ROLL_MARGIN,
    OB_WEDGE,
) = range(N_OBS)
