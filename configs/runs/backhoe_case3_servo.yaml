# [H] case 3 on the servos: "the stepped removal of a horizontal ramped load in the plane of
# the machine" at boom 30°, stick −120°, bucket −15° ([H]'s angles: the machine's pose
# `digging`), every cylinder the spring and damper of [H] Table 1
# (../operators/backhoe_case3_hold.yaml), no control input. Its twin on the machine's own
# circuit, every valve closed: backhoe_case3_hydraulic.yaml.
# `loadcalc run configs/runs/backhoe_case3_servo.yaml`; docs/backhoe.md, "The cases of [H]".
#
# The load: [H] gives no magnitude for case 3; read as its case 1 digging force, 40 t
# (392.4 kN), at the bucket's tooth tip P3, horizontal and away from the pontoon (+x: the
# soil's reaction on a bucket pulled towards the pontoon). Ramped on over 2 s, held 2.5 s
# (the ramp's ringing decays to a few cm), then removed in a 1 ms step ("stepped removal");
# from then on the bucket is "free of the ground" ([H]) and rings about the rest without the
# load.
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case3_hold.yaml
duration: 15.0                    # [s]: release at 5 s, then 10 s of ringing (~10 periods)
initial_pose: {boom_cyl: 6.8800, stick_cyl: 7.1103, bucket_cyl: 2.9384}   # pose `digging` [m]
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
loads:
  tip_force:                      # channels load.Fx_tip_force, load.Fy_tip_force, load.Mz_tip_force
    body: bucket
    point: P3                     # tooth tip, the tool point of [H]'s chain
    frame: ground
    time: [0.0, 0.5, 2.5, 5.0, 5.001]             # [s]: ramp 0.5–2.5 s, held, step off at 5 s
    fx: [0.0, 0.0, 392400.0, 392400.0, 0.0]       # [N]: 40 t × 9.81 m/s² ([H] case 1's force)
output_dir: ../../out/backhoe_case3_servo
