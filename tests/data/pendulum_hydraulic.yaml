# The pendulum_cylinder arm with a hydraulic circuit: one function, one valve.
# Used by tests/reference/test_reference_selfcheck.py, where its motion is derived by hand.
# Mobility: 3·(1 + 2·1) − 2·(1 + 2·1) − 2·1 = 1 = one cylinder.
name: pendulum_hydraulic
description: "Arm on a ground pivot J1, lifted by a cylinder from ground J3 to arm J5"
gravity: 9.81
ground:
  points:
    J1: [0.0, 1.0]
    J3: [0.3, 0.2]
bodies:
  arm:
    mass: 1800.0
    inertia: 2500.0
    mass_centre: [1.5, 1.1]
    points:
      J1: [0.0, 1.0]
      J5: [1.2, 0.9]
      tip: [3.0, 0.8]
    angle_guess: 0.0
joints:
  J1: {between: [arm.J1, ground.J1]}
cylinders:
  lift:
    barrel_end: ground.J3
    rod_end: arm.J5
    barrel_joint: J3
    rod_joint: J5
    count: 1
    bore: 0.125
    rod_diameter: 0.070
    length_min: 0.95
    length_max: 1.60
    barrel: {mass: 90.0, inertia: 12.0, cg_distance: 0.35}
    rod: {mass: 45.0, inertia: 6.0, cg_distance: 0.30}
    friction: {coulomb: 0.0, viscous: 1.0e5}    # [N], [N·s/m]: viscous only, so statics are unique
hydraulics:
  oil_density: 900.0          # [kg/m³]
  bulk_modulus: 2.0e9         # [Pa]
  tank_pressure: 0.0          # [Pa]
  laminar_band: 2.0e5         # [Pa]
  pump:
    relief_pressure: 24.8e6   # [Pa]
    margin: 2.0e6             # [Pa]
    unlimited_flow: true      # the idealised pump of the hand-derived motion
  functions:
    lift:
      cylinder: lift
      valve_throw: [0.0, 0.1, 1.0]        # [-]
      valve_area: [0.0, 2.0e-6, 4.0e-5]   # [m²]
      dead_volume_piston: 5.0e-4          # [m³]
      dead_volume_rod: 5.0e-4             # [m³]
      port_relief_pressure: 28.0e6        # [Pa]
