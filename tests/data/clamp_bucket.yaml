# A boom on a ground pivot J1 with a bucket hinged to it at J12, a lift cylinder from ground
# and a tilt cylinder from the boom straight to the bucket; a roll-back stop block on the boom
# meets the bucket's pad. Cylinder parts are almost massless, so each cylinder is a two-force
# member and the bucket's free body is a hand problem (tests/integration/test_contacts.py).
# Mobility: 3·(2 + 2·2) − 2·(2 + 2·2 + 2) = 2.
name: clamp_bucket
description: "Boom and bucket with a tilt cylinder between them and a roll-back stop block"
gravity: 9.81
ground:
  points:
    J1: [0.0, 2.0]
    J3: [0.4, 0.5]
bodies:
  boom:
    mass: 1000.0
    inertia: 800.0
    mass_centre: [1.5, 1.8]
    points:
      J1: [0.0, 2.0]
      J5: [1.0, 1.6]
      J12: [3.0, 1.5]
      T: [1.5, 2.2]
  bucket:
    mass: 800.0
    inertia: 300.0
    mass_centre: [3.3, 1.2]
    points:
      J12: [3.0, 1.5]
      Tb: [3.1, 2.0]
      pad: [2.7, 1.8]
joints:
  J1: {between: [boom.J1, ground.J1]}
  J12: {between: [bucket.J12, boom.J12]}
cylinders:
  lift:
    barrel_end: ground.J3
    rod_end: boom.J5
    bore: 0.125
    rod_diameter: 0.07
    length_min: 1.0
    length_max: 1.6
    barrel: {mass: 1.0e-3, inertia: 1.0e-6, cg_distance: 0.3}
    rod: {mass: 1.0e-3, inertia: 1.0e-6, cg_distance: 0.3}
  tilt:
    barrel_end: boom.T
    rod_end: bucket.Tb
    bore: 0.125
    rod_diameter: 0.07
    length_min: 1.3
    length_max: 1.9
    barrel: {mass: 1.0e-3, inertia: 1.0e-6, cg_distance: 0.3}
    rod: {mass: 1.0e-3, inertia: 1.0e-6, cg_distance: 0.3}
stops:
  rollback:                    # tilt retraction rolls the bucket back (+ rotation) onto it
    body: bucket
    relative_to: boom
    pad: pad
    contact_angle_deg: 5.0
    closes: increasing
    pad_area: 0.01
    block_height: 0.04
    plate_thickness: 0.025
    plate_radius: 0.25
hydraulics:
  pump: {relief_pressure: 25.0e6, margin: 2.0e6, unlimited_flow: true}
  functions: {}
