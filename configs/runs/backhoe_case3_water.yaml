# [H] case 3 under water: the 40 t load ramped on at the tooth tip P3 and removed in a step at
# 5 s with every valve closed (as backhoe_case3_hydraulic.yaml), with the stick and the bucket
# in the water, their Morison loads by strip theory (machine file `hydrodynamics`, C_D = C_A = 1
# as [H]; docs/water.md). [H]'s case 3 pose (boom 30°, stick −120°, bucket −15°) holds the
# bucket 1.3 m below the deck, above a pontoon's waterline, so this run takes case 1's pose:
# tip at (12.0, −8.0) m, the bucket line at −135°, 6.5 m under water; the stick crosses the
# surface. The deck stands 1.5 m above still water (illustrative). No current: the ringing's
# damping by the water is the question. `loadcalc run configs/runs/backhoe_case3_water.yaml`;
# docs/backhoe.md, "In water".
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case3_closed.yaml
duration: 15.0                    # [s]: release at 5 s, then 10 s of ringing
initial_pose: {boom_cyl: 5.5687, stick_cyl: 5.7270, bucket_cyl: 3.3329}   # case 1's pose [m]
initial_rod_pressure: 1.0e6       # [Pa]
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
water:
  level: -1.5                     # [m]: still water 1.5 m below the deck
  density: 1025.0                 # [kg/m³] sea water
loads:
  tip_force:                      # as backhoe_case3_hydraulic.yaml
    body: bucket
    point: P3
    frame: ground
    time: [0.0, 0.5, 2.5, 5.0, 5.001]             # [s]: ramp 0.5–2.5 s, held, step off at 5 s
    fx: [0.0, 0.0, 392400.0, 392400.0, 0.0]       # [N]: 40 t × 9.81 m/s²
output_dir: ../../out/backhoe_case3_water
