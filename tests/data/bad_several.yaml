# Invalid on purpose (several problems at once): used by tests/integration/test_validation_cli.py.
name: pendulum_cylinder
description: "Arm on a ground pivot J1, lifted by a cylinder from ground J3 to arm J5"
gravity: 9.81
ground:
  points:
    J1: [0.0, 1.0]
    J3: [0.3, 0.2]
bodies:
  arm:
    mass: 0.0
    inertia: 2500.0
    mass_center: [1.5, 1.1]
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
    rod_end: arm.J6
    barrel_joint: J3
    rod_joint: J5
    count: 1
    bore: 0.125
    rod_diameter: 0.070
    length_min: 1.70
    length_max: 1.60
    barrel: {mass: 90.0, inertia: 12.0, cg_distance: 0.35}
    rod: {mass: 45.0, inertia: 6.0, cg_distance: 0.30}
