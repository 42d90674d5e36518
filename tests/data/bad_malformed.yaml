# Invalid on purpose (malformed YAML): used by tests/integration/test_validation_cli.py.
name: pendulum_cylinder
description: "Arm on a ground pivot J1, lifted by a cylinder from ground J3 to arm J5"
gravity: 9.81
ground:
  points: [unclosed
    J1: [0.0, 1.0]
    J3: [0.3, 0.2]
bodies:
  arm:
    mass: 1800.0
    inertia: 2500.0
    mass_centre: [1.5, 1.1]
