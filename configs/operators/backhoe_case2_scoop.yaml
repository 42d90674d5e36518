# [H] case 2, scooping up material: the backhoe dredge's tooth tip P3
# (configs/machines/backhoe_dredge.yaml) enters the soil, moving 1.0 m towards the pontoon and
# 0.5 m down with the bucket's angle held (bucket line J3→P3 at −120°, teeth down and towards
# the pontoon), then scoops: 2.0 m horizontally towards the pontoon while the bucket turns
# 40° (curls) to the digging position (line at −160°, 20° below the horizontal). Every cylinder
# a position servo with [H] Table 1's stiffness and damping (docs/servo.md); the reference
# lengths by inverse kinematics along the path, the bucket's angle turning linearly with the
# distance travelled. The digging force is the run file's `loads:`
# (configs/runs/backhoe_case2_scoop.yaml).
name: backhoe_case2_scoop
description: "[H] case 2: entry 1.0 m back and 0.5 m down, then 2.0 m back while the bucket turns 40°, 0.5 m/s, Table 1 servos"
servo:
  cylinders:
    boom_cyl: {stiffness: 1.0e8, damping: 1.0e6}     # [N/m], [N·s/m]: [H] Table 1, boom (the pair)
    stick_cyl: {stiffness: 5.0e7, damping: 5.0e5}    # [H] Table 1, stick
    bucket_cyl: {stiffness: 5.0e6, damping: 5.0e5}   # [H] Table 1, bucket (c/K = 0.1 s, as printed)
  path:
    start: 0.5                    # [s]
    relative: true                # from the tip at t = 0: (13.0, −7.5) m (the run's initial_pose)
    points: [[-1.0, -0.5], [-3.0, -0.5]]  # [m]: entry (1.118 m, to 2.736 s), scoop (2 m, 6.736 s)
    speed: 0.5                    # [m/s], as case 1
    tool_angle_deg: [0.0, -40.0]  # [deg] from the bucket's angle at t = 0: held, then curled 40°
  sample_interval: 0.005          # [s] reference-length tables
