# [H] case 1 under water, in a current: the dig of backhoe_case1_dig.yaml (tip led 3 m towards
# the pontoon at 0.5 m/s, 6.5 m under still water, the 40 t digging force ramped on against the
# cut) with the Morison loads of the stick and the bucket (machine file `hydrodynamics`,
# C_D = C_A = 1 as [H]; docs/water.md) and a current of 1.0 m/s at the surface, 0.5 m/s at
# 15 m, flowing forward (+x, away from the pontoon, with the digging force). The deck stands
# 1.5 m above still water (illustrative). The hydrodynamic share of the pin loads is the
# question. `loadcalc run configs/runs/backhoe_case1_water.yaml`; docs/backhoe.md, "In water".
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case1_dig.yaml
duration: 12.0                    # [s]
initial_pose: {boom_cyl: 5.5687, stick_cyl: 5.7270, bucket_cyl: 3.3329}   # tip at (12, −8) m
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
water:
  level: -1.5                     # [m]: still water 1.5 m below the deck
  density: 1025.0                 # [kg/m³] sea water
  current:
    depth: [0.0, 15.0]            # [m] below the level
    speed: [1.0, 0.5]             # [m/s], + forward (illustrative tidal current)
loads:
  tip_force:                      # as backhoe_case1_dig.yaml
    body: bucket
    point: P3
    frame: ground
    time: [0.0, 0.5, 2.5]         # [s]
    fx: [0.0, 0.0, 392400.0]      # [N]: 40 t, then held
output_dir: ../../out/backhoe_case1_water
