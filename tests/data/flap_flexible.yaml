# The flexible test arm of pendulum_flexible.yaml with a 40 kg flap hinged at its tip
# (tests/integration/test_flexible_stops.py): a stop block on the arm that the flap's pad,
# 0.3 m from the hinge, meets 20 degrees below the arm's line (a soft, elastic block:
# 2e6 N/m, restitution 1), and a tilt cylinder from the arm (J7, 0.3 m off its chord) to the
# flap (J8, 0.3 m off its chord) that gives the flap its coordinate. The flap is flexible too
# (0.8 m, EI 2e4 N·m², 20 kg/m: 27.7 Hz clamped), its frame clamped at its free end so that
# its section at the hinge turns: the stop has a flexible carrier and a pad on a flexible
# body, both turning.
name: flap_flexible
description: The flexible test arm with a flap hinged at its tip and a stop block
  on the arm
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
      J7:
      - 2.0
      - 1.3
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
  flap:
    mass: 40.0
    inertia: 3.0
    mass_centre:
    - 3.4
    - 1.0
    points:
      tip:
      - 3.0
      - 1.0
      J8:
      - 3.2
      - 1.3
      pad:
      - 3.3
      - 1.0
      end:
      - 3.8
      - 1.0
    angle_guess: 0.0
    flexible:
      root: end
      tip: tip
      modes: 2
      damping_ratio: 0.0
      sections:
      - length: 0.8
        bending_stiffness: 20000.0
        axial_stiffness: 20000000.0
        mass_per_length: 20.0
joints:
  J1:
    between:
    - arm.J1
    - ground.J1
  J6:
    between:
    - flap.tip
    - arm.tip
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
    friction: &id001
      coulomb: 0.0
      viscous: 100000.0
  tilt:
    barrel_end: arm.J7
    rod_end: flap.J8
    barrel_joint: J7
    rod_joint: J8
    count: 1
    bore: 0.05
    rod_diameter: 0.03
    length_min: 1.0
    length_max: 1.35
    barrel:
      mass: 8.0
      inertia: 0.5
      cg_distance: 0.3
    rod:
      mass: 4.0
      inertia: 0.3
      cg_distance: 0.3
    friction: *id001
hydraulics:
  oil_density: 900.0
  bulk_modulus: 2000000000.0
  tank_pressure: 0.0
  laminar_band: 200000.0
  pump:
    relief_pressure: 24800000.0
    margin: 2000000.0
    unlimited_flow: true
  functions:
    lift:
      cylinder: lift
      valve_throw: &id002
      - 0.0
      - 0.1
      - 1.0
      valve_area: &id003
      - 0.0
      - 2.0e-06
      - 4.0e-05
      dead_volume_piston: 0.0005
      dead_volume_rod: 0.0005
      port_relief_pressure: 28000000.0
    tilt:
      cylinder: tilt
      valve_throw: *id002
      valve_area: *id003
      dead_volume_piston: 0.0005
      dead_volume_rod: 0.0005
      port_relief_pressure: 28000000.0
stops:
  catch:
    body: flap
    relative_to: arm
    pad: pad
    contact_angle_deg: -20.0
    closes: decreasing
    pad_area: 0.01
    block_height: 0.04
    plate_thickness: 0.02
    plate_radius: 0.2
    stiffness: 2000000.0
    restitution: 1.0
