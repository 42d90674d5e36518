# The loader's cutting edge led 0.3 m forward and 0.8 m up along a straight line at 0.4 m/s,
# (test data; two cylinders set the edge, the bucket's angle follows); servo stiffness and
# damping of the order of [H] Table 1's boom and stick.
name: servo_line
servo:
  cylinders:
    lift: {stiffness: 1.0e8, damping: 1.0e6}
    tilt: {stiffness: 5.0e7, damping: 5.0e5}
  path:
    start: 0.2
    relative: true
    points: [[0.3, 0.8]]          # [m] from the edge at t = 0
    speed: 0.4                    # [m/s]
