# [H] case 2, scooping up material: "the deviation during the entry part is comparable to the
# previous case. When the bucket is rotated to the horizontal digging position a vertical
# difference of about 3 cm appears." The tooth tip P3 starts 7.5 m below the deck and 13 m
# ahead of the slewing centre, the bucket line at −120°; it enters 1.0 m back and 0.5 m down,
# then scoops 2.0 m back while the bucket curls 40° to the line at −160°
# (../operators/backhoe_case2_scoop.yaml: servos of [H] Table 1). The digging force is case 1's
# (40 t, ramped over the entry, then held) and acts against the tip's motion: along (2, 1)/√5
# during the entry, horizontal (+x) from the corner on (turned over 0.2 s). [H] gives neither
# the path nor the load of this case; both are our reading of its Fig. 4 ("scooping").
# `loadcalc run configs/runs/backhoe_case2_scoop.yaml`; docs/backhoe.md, "The cases of [H]".
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case2_scoop.yaml
duration: 12.0                    # [s]: entry 0.5–2.736 s, scoop until 6.736 s, then held
# tip at (13.0, −7.5) m, bucket line at −120°: [H]'s angles θ = −2.4°, −84.5°, −33.1° [m]
initial_pose: {boom_cyl: 5.7503, stick_cyl: 5.8213, bucket_cyl: 3.1757}
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
loads:
  tip_force:                      # channels load.Fx_tip_force, Fy_tip_force, Mz_tip_force
    body: bucket
    point: P3                     # tooth tip
    frame: ground
    time: [0.0, 0.5, 2.736, 2.936]               # [s]: ramp over the entry, turned at the corner
    fx: [0.0, 0.0, 350973.0, 392400.0]           # [N]: 392.4 kN × 2/√5, then 392.4 kN (40 t)
    fy: [0.0, 0.0, 175487.0, 0.0]                # [N]: 392.4 kN × 1/√5, then 0
output_dir: ../../out/backhoe_case2_scoop
