"""Column layout of the circuit arrays the compiled right-hand side takes
(:mod:`loadcalc.numeric.kernels.circuit`), packed by :mod:`loadcalc.simulation.arrays`: one
definition for the packer and the kernels (docs/nomenclature.md, "The kernels' arrays"). SI
units."""

# per-cylinder parameter table fpar (all cylinders of a function together)
FP_AP = 0  # piston area A_pis [m²]
FP_AR = 1  # annulus area A_rod [m²]
FP_LMIN = 2  # pin-to-pin length at full retraction [m]
FP_LMAX = 3  # … at full extension [m]
FP_VDP = 4  # piston-side dead and hose volume [m³]
FP_VDR = 5  # rod-side dead and hose volume [m³]
FP_C1I = 6  # discharge coefficients of [W] (15)–(16): piston side in
FP_C1O = 7  # piston side out
FP_C2I = 8  # rod side in
FP_C2O = 9  # rod side out
FP_PPORT = 10  # port-relief cracking pressure [Pa]
FP_KREL = 11  # port-relief conductance [m³/(s·Pa)]
FP_KMU = 12  # make-up conductance [m³/(s·Pa)]
FP_LEAK = 13  # valve area at zero throw [m²]
FP_FC = 14  # seal friction: Coulomb force [N]
FP_FV = 15  # viscous coefficient [N·s/m]
FP_VS = 16  # tanh velocity scale [m/s]
FP_KS = 17  # stroke-end contact stiffness [N/m]
FP_NS = 18  # its Hunt–Crossley exponent [-]
FP_AS = 19  # its Hunt–Crossley α [s/m]
FP_LCU = 20  # cushion length [m]
FP_ECU = 21  # cushion entry (throttle closing) length [m]
FP_GCP = 22  # 1/groove area of the cap-end cushion (piston side) [1/m²], 0: none
FP_GCR = 23  # 1/groove area of the head-end cushion (rod side) [1/m²], 0: none
FP_MUS = 24  # seal friction: Coulomb force per newton of hydraulic force μ_s [-]
N_FPAR = 25

# global parameters gpar
GP_RHO = 0  # oil density [kg/m³]
GP_BETA = 1  # effective bulk modulus [Pa]
GP_PT = 2  # tank pressure [Pa]
GP_PLAM = 3  # laminar band of the orifice law [Pa]
GP_RELIEF = 4  # pump relief [Pa]
GP_MARGIN = 5  # load-sensing margin [Pa]
GP_STANDBY = 6  # standby pressure [Pa]
GP_G = 7  # gravity [m/s²]
GP_QMAX = 8  # pump flow limit [m³/s] (inf: unlimited)
N_GPAR = 9

# stop-block table spar (loadcalc/mechanics/stop_geometry.py)
SP_REF = 0  # design relative angle θ_body − θ_carrier [rad]
SP_LIM = 1  # relative rotation at contact [rad]
SP_SIGN = 2  # +1 closes on increasing rotation, −1 decreasing
SP_R = 3  # pad radius about the hinge [m]
SP_K = 4  # contact stiffness [N/m]
SP_N = 5  # Hunt–Crossley exponent [-]
SP_ALPHA = 6  # Hunt–Crossley α [s/m]
N_SPAR = 7
