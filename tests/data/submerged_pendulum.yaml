# A tube hanging from a ground pivot J1 under water, held by a nearly free servo cylinder
# (test data for the water loads, docs/water.md). Arm J1 → tip 3 m down, 0.4 m tube; the
# cylinder from ground J3 to the arm's J5 is horizontal at the hanging pose, its parts light.
# Mobility: 3·(1 + 2·1) − 2·(1 + 2·1) − 2·1 = 1 = one cylinder.
name: submerged_pendulum
description: "A 3 m tube pendulum under water, on a ground pivot J1"
gravity: 9.81
ground:
  points:
    J1: [0.0, 0.0]
    J3: [-1.2, -0.8]
bodies:
  arm:
    mass: 600.0                  # [kg]
    inertia: 450.0               # about the mass centre [kg·m²]
    mass_centre: [0.0, -1.5]
    points:
      J1: [0.0, 0.0]
      J5: [0.0, -0.8]
      tip: [0.0, -3.0]
joints:
  J1: {between: [arm.J1, ground.J1]}
cylinders:
  lift:
    barrel_end: ground.J3
    rod_end: arm.J5
    barrel_joint: J3
    rod_joint: J5
    count: 1
    bore: 0.05
    rod_diameter: 0.03
    length_min: 0.70
    length_max: 1.70
    barrel: {mass: 0.01, inertia: 1.0e-4, cg_distance: 0.3}
    rod: {mass: 0.01, inertia: 1.0e-4, cg_distance: 0.3}
hydraulics:
  oil_density: 900.0          # [kg/m³]
  bulk_modulus: 2.0e9         # [Pa]
  tank_pressure: 0.0          # [Pa]
  laminar_band: 2.0e5         # [Pa]
  pump:
    relief_pressure: 24.8e6   # [Pa]
    margin: 2.0e6             # [Pa]
    unlimited_flow: true
  functions:
    lift:
      cylinder: lift
      valve_throw: [0.0, 0.1, 1.0]        # [-]
      valve_area: [0.0, 2.0e-6, 4.0e-5]   # [m²]
      c1_in: 0.7
      c1_out: 0.7
      c2_in: 0.7
      c2_out: 0.7
      dead_volume_piston: 1.0e-4   # [m³]
      dead_volume_rod: 1.0e-4      # [m³]
      port_relief_pressure: 26.0e6 # [Pa]
hydrodynamics:
  tube:
    body: arm
    end_a: J1
    end_b: tip
    diameter: 0.4                # [m]
    drag_coefficient: 1.0        # [-]
    added_mass_coefficient: 1.0  # [-]: ρ·π·0.2² = 128.8 kg/m
    displaced_volume: 0.2        # [m³]: 205 kg of sea water
    buoyancy_centre: [0.0, -1.6] # [m]
    strips: 40
