# [H] case 1, digging horizontally: "the bucket is placed at the digging front and commences
# digging. The digging force is assumed to be zero at the beginning and increases to 40 tons
# after which it is kept constant." The tooth tip P3 starts 8 m below the deck and 12 m ahead
# of the slewing centre, the bucket line J3→P3 45° below the horizontal with the teeth towards
# the pontoon, and is led 3 m towards the pontoon at 0.5 m/s with the bucket's angle held
# (../operators/backhoe_case1_dig.yaml: servos of [H] Table 1). The digging force acts on the
# tip against the motion: horizontal, away from the pontoon (+x). [H] gives its magnitude and
# time course only; the direction (along the cut, no normal component) and the pose are our
# reading ([H]: the deflections "will not vary substantially from one situation to another").
# `loadcalc run configs/runs/backhoe_case1_dig.yaml`; docs/backhoe.md, "The cases of [H]".
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case1_dig.yaml
duration: 12.0                    # [s]: cut 0.5–6.5 s, then held 5.5 s at its end (steady state)
# tip at (12.0, −8.0) m, bucket line at −135°: [H]'s angles θ = −6.9°, −82.1°, −45.9°
# (loadcalc.chain.inverse, then the engine's inverse kinematics) [m]
initial_pose: {boom_cyl: 5.5687, stick_cyl: 5.7270, bucket_cyl: 3.3329}
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
loads:
  tip_force:                      # channels load.Fx_tip_force, Fy_tip_force, Mz_tip_force
    body: bucket
    point: P3                     # tooth tip
    frame: ground
    time: [0.0, 0.5, 2.5]         # [s]: zero until the cut starts, ramped over its first metre
    fx: [0.0, 0.0, 392400.0]      # [N]: 40 t × 9.81 m/s² ([H]), then held; +x: against the cut
output_dir: ../../out/backhoe_case1_dig
