# The backhoe dredge cutting water-saturated sand under 11 m of water, in a current: Miedema's
# fully cavitating sand model (docs/cutting.md; the under-pressure set by the water depth,
# eq M4) on the bucket's cutting edge P3, with the Morison loads of the stick and the bucket
# (docs/water.md). Sand values: a medium dense fine sand, φ = 30°, δ = 20° (Miedema's standard
# case), 2000 kg/m³ saturated (illustrative).
# The digging stroke on the machine's own circuit (../operators/backhoe_crowd.yaml): the stick
# crowds at 60 % throw for 4 s with the boom's and the bucket's valves closed, so the tip
# sweeps an arc about J2 from (11.1, −12.8) m towards the pontoon and up; the bed, level at
# 12.45 m below the deck, is cut from 0.33 m thick at the start to nothing where the arc
# leaves it. The deck stands 1.5 m above still water: the bed is 10.95 m under water, as
# deep as this machine reaches with its bucket at this angle (its tip reaches 15.1 m below
# the deck at most; 15 m of water is beyond it: docs/backhoe.md, "Cutting the seabed").
# `loadcalc run configs/runs/backhoe_dig_sand.yaml`.
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_crowd.yaml
duration: 6.0                     # [s]: the stroke 0.5–5.1 s, then held
initial_pose: {boom_cyl: 4.6000, stick_cyl: 4.7000, bucket_cyl: 3.3000}   # tip at (11.12, −12.78) m
initial_rod_pressure: 1.0e6       # [Pa]
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
water:
  level: -1.5                     # [m]: still water 1.5 m below the deck
  density: 1025.0                 # [kg/m³] sea water
  current:
    depth: [0.0, 11.0]            # [m]
    speed: [1.0, 0.5]             # [m/s], + forward (illustrative tidal current)
seabed:
  profile: {x: [0.0, 30.0], y: [-12.45, -12.45]}   # [m]: a level bed 12.45 m below the deck
  material: sand
  density: 2000.0                 # [kg/m³] saturated
  friction_angle_deg: 30.0        # φ [deg]
  interface_friction_deg: 20.0    # δ [deg]
  cut_width: 3.0                  # [m]: the 12 m³ bucket's
  blade_height: 0.5               # [m]: teeth and lip
  blade_angle_offset_deg: 0.0     # the teeth along the bucket line (J3→P3)
output_dir: ../../out/backhoe_dig_sand
