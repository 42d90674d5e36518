# A small sweep for CI (a handful of cases, under a minute): two soils × two operator styles
# on the Table 1 dig cycle. `loadcalc sweep configs/sweeps/ci_small.yaml -o out/ci_small`,
# then `loadcalc compare configs/baselines/ci_small out/ci_small --tolerance 5%`.
name: ci_small
description: "Table 1 and dry sand, gentle and firm speed-band operator"
base: ../runs/dig_table1.yaml
parameters:
  - grid:
      soil: [../soils/worley_table1.yaml, ../soils/dry_sand_lll_0pct.yaml]
  - zip:
      operator.dig.band_gain.lift: [2.0, 4.0]
      operator.dig.band_gain.tilt: [1.0, 2.0]
      weight: [0.7, 0.3]
fatigue:
  wohler_exponents: [4.0, 10.0]      # welded steel, cast parts
  reference_cycles: 1.0e6
  design_cycles: 1.0                 # DELs per work cycle of the case mix
