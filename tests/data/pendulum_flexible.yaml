# The flexible test arm (tests/integration/test_flexible_dynamics.py): a 3 m prismatic member
# (EI 2e6 N·m², EA 2e8 N, 100 kg/m: 300 kg of the body's 350 kg) pinned at J1 and held level by a
# vertical cylinder at J5, 1.2 m out, so that a tip load sees an overhanging beam, pinned at 0
# and supported at a = 1.2 m: δ_tip = P·c²·L/(3·EI), c = L − a (Roark, Table 8.1, case 1e).
# Mobility: one cylinder; elastic coordinates: (u, w) at J5 and at the tip, and 2 modes.
name: pendulum_flexible
description: A 3 m flexible arm pinned at J1, held level by a vertical cylinder at
  J5 (1.2 m)
gravity: 9.81
ground:
  points:
    J1:
    - 0.0
    - 1.0
    J3:
    - 1.2
    - 0.0
bodies:
  arm:
    mass: 350.0
    inertia: 300.0
    mass_centre:
    - 1.5
    - 1.0
    points:
      J1:
      - 0.0
      - 1.0
      J5:
      - 1.2
      - 1.0
      tip:
      - 3.0
      - 1.0
    angle_guess: 0.0
    flexible:
      root: J1
      tip: tip
      modes: 2
      damping_ratio: 0.0
      sections:
      - length: 3.0
        bending_stiffness: 2000000.0
        axial_stiffness: 200000000.0
        mass_per_length: 100.0
joints:
  J1:
    between:
    - arm.J1
    - ground.J1
cylinders:
  lift:
    barrel_end: ground.J3
    rod_end: arm.J5
    barrel_joint: J3
    rod_joint: J5
    count: 1
    bore: 0.125
    rod_diameter: 0.07
    length_min: 0.75
    length_max: 1.35
    barrel:
      mass: 90.0
      inertia: 12.0
      cg_distance: 0.35
    rod:
      mass: 45.0
      inertia: 6.0
      cg_distance: 0.3
    friction:
      coulomb: 0.0
      viscous: 1.0e5
hydraulics:
  oil_density: 900.0
  bulk_modulus: 2.0e9
  tank_pressure: 0.0
  laminar_band: 2.0e5
  pump:
    relief_pressure: 24.8e6
    margin: 2.0e6
    unlimited_flow: true
  functions:
    lift:
      cylinder: lift
      valve_throw:
      - 0.0
      - 0.1
      - 1.0
      valve_area:
      - 0.0
      - 2.0e-06
      - 4.0e-05
      dead_volume_piston: 0.0005
      dead_volume_rod: 0.0005
      port_relief_pressure: 28.0e6
