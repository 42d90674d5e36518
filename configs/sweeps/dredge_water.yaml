# The backhoe dredge's crowd stroke over its water and its seabed: three seabeds (the stiff
# clay of backhoe_dig_clay.yaml, a firm one, and the fully cavitating sand of
# backhoe_dig_sand.yaml) × three currents × two water levels (the bed 10.95 and 9.95 m under
# water). `loadcalc sweep configs/sweeps/dredge_water.yaml -o out/dredge_water`,
# then `loadcalc report out/dredge_water` and `loadcalc export out/dredge_water --part bucket`.
# The mechanism labels name the cut (`seabed cutting`) and the water (`hydrodynamic <member>`).
name: dredge_water
description: "Dredge crowd stroke: seabed (firm clay, stiff clay, sand) × current × water level"
base: ../runs/backhoe_dig_clay.yaml
parameters:
  - zip:
      seabed.material: [clay, clay, sand]
      seabed.cohesion: [5.0e4, 1.0e5, 0.0]     # [Pa]: firm and stiff clay; sand: none
      seabed.density: [1900.0, 1900.0, 2000.0] # [kg/m³] saturated
  - grid:
      water.current.speed: [[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]]   # [m/s] at 0 and 11 m
      water.level: [-1.5, -2.5]                 # [m]: 1.5 or 2.5 m below the deck
