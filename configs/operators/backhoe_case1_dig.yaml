# [H] case 1, digging horizontally: the backhoe dredge's tooth tip P3 (the tool's cutting edge,
# configs/machines/backhoe_dredge.yaml) led along a horizontal line towards the pontoon (−x),
# the bucket's angle held (its line J3→P3 45° below the horizontal, teeth towards the
# pontoon), every cylinder a position servo with [H] Table 1's stiffness and
# damping (docs/servo.md: F = F0 + K·(L_ref − L) + c·(L'_ref − L'), the reference lengths by
# inverse kinematics along the path). The digging force is the run file's `loads:`
# (configs/runs/backhoe_case1_dig.yaml).
name: backhoe_case1_dig
description: "[H] case 1: tip 3 m horizontally towards the pontoon at 0.5 m/s, bucket angle held, Table 1 servos"
servo:
  cylinders:
    boom_cyl: {stiffness: 1.0e8, damping: 1.0e6}     # [N/m], [N·s/m]: [H] Table 1, boom (the pair)
    stick_cyl: {stiffness: 5.0e7, damping: 5.0e5}    # [H] Table 1, stick
    bucket_cyl: {stiffness: 5.0e6, damping: 5.0e5}   # [H] Table 1, bucket (c/K = 0.1 s, as printed)
  path:
    start: 0.5                    # [s]: the bucket sits at the digging front, then sets off
    relative: true                # from the tip at t = 0: (12.0, −8.0) m (the run's initial_pose)
    points: [[-3.0, 0.0]]         # [m]: 3 m horizontally towards the pontoon ("a few m")
    speed: 0.5                    # [m/s]: a dredge's digging speed (illustrative), 6 s of cut
    tool_angle_deg: [0.0]         # [deg] from the bucket's angle at t = 0: held (line at −135°)
  sample_interval: 0.005          # [s] reference-length tables
