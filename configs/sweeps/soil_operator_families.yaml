# The Table 1 dig cycle over the families of work the loader meets: every soil of the library
# (equal weights) × eight operator styles from a Latin hypercube over how hard the operator
# rolls back and lifts at the end of the fill, how strongly he keeps the speed band, and how
# far from the pile he starts. 152 work cycles, each one draw of the per-cycle maximum of every
# pin load. `loadcalc sweep configs/sweeps/soil_operator_families.yaml -o out/families
# --workers 2`, then `loadcalc return-level out/families -o out/families_return --cycles 1e6
# --exceedance 0.01` (docs/robustness.md, "Return levels").
name: soil_operator_families
description: "Table 1 dig cycle: every library soil x 8 operator styles (Latin hypercube)"
base: ../runs/dig_table1.yaml
parameters:
  - grid:
      soil: ["../soils/*.yaml"]
  - latin_hypercube:
      samples: 8
      seed: 24
      ranges:
        operator.dig.rollback.tilt: [0.6, 1.0]      # [-] roll-back throw
        operator.dig.rollback.lift: [0.1, 0.5]      # [-] lift throw while rolling back
        operator.dig.band_gain.lift: [2.0, 6.0]     # [s/m] speed-band keeping
        dig.pile_distance: [0.1, 0.6]               # [m] approach
fatigue:
  wohler_exponents: [4.0, 10.0]
  reference_cycles: 1.0e6
