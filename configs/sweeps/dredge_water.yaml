# The backhoe dredge's crowd stroke over its water and its seabed: two materials (the clay of
# backhoe_dig_clay.yaml and a softer one) × three currents × two water levels (the bed 10.95
# and 9.95 m under water). `loadcalc sweep configs/sweeps/dredge_water.yaml -o out/dredge_water`,
# then `loadcalc report out/dredge_water` and `loadcalc export out/dredge_water --part bucket`.
# The mechanism labels name the cut (`seabed cutting`) and the water (`hydrodynamic <member>`).
name: dredge_water
description: "Dredge crowd stroke: clay strength × current × water level"
base: ../runs/backhoe_dig_clay.yaml
parameters:
  - grid:
      seabed.cohesion: [5.0e4, 1.0e5]          # [Pa]: firm and stiff clay
      water.current.speed: [[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]]   # [m/s] at 0 and 11 m
      water.level: [-1.5, -2.5]                 # [m]: 1.5 or 2.5 m below the deck
