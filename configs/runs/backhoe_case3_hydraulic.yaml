# [H] case 3 on the machine's own circuit: the load of backhoe_case3_servo.yaml (40 t
# horizontal at the tooth tip P3, ramped on, removed in a step at 5 s) at the pose `digging`
# (boom 30°, stick −120°, bucket −15°), with every valve closed from t = 0
# (../operators/backhoe_case3_closed.yaml): "ramped on with the valves closed". The linkage is
# held by its oil columns (β = 1.5 GPa, hoses included; `loadcalc kinematics --stiffness`:
# boom and stick ≈ [H] Table 1, the bucket 2.4× stiffer), with the port reliefs (34.3 MPa),
# the make-up (anti-cavitation) valves and the seal friction of the machine file.
# The chamber pressures are in results.h5 /cylinders/<cyl>/pressure_piston, pressure_rod.
# `loadcalc run configs/runs/backhoe_case3_hydraulic.yaml`; docs/backhoe.md, "The cases of [H]".
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case3_closed.yaml
duration: 15.0                    # [s]: release at 5 s, then 10 s of ringing about the new rest
initial_pose: {boom_cyl: 6.8800, stick_cyl: 7.1103, bucket_cyl: 2.9384}   # pose `digging` [m]
initial_rod_pressure: 1.0e6       # [Pa]: the chamber not carrying the static load at t = 0
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
loads:
  tip_force:                      # channels load.Fx_tip_force, load.Fy_tip_force, load.Mz_tip_force
    body: bucket
    point: P3                     # tooth tip
    frame: ground
    time: [0.0, 0.5, 2.5, 5.0, 5.001]             # [s]: ramp 0.5–2.5 s, held, step off at 5 s
    fx: [0.0, 0.0, 392400.0, 392400.0, 0.0]       # [N]: 40 t × 9.81 m/s² ([H] case 1's force)
output_dir: ../../out/backhoe_case3_hydraulic
