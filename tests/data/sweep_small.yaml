# Test sweep: 2 soils × 2 operator styles (weights 0.7 / 0.3) on the Table 1 dig cycle.
name: sweep_small
base: ../../configs/runs/dig_table1.yaml
parameters:
  - grid:
      soil: [../../configs/soils/worley_table1.yaml, ../../configs/soils/dry_sand_lll_0pct.yaml]
  - zip:
      operator.dig.band_gain.lift: [2.0, 4.0]
      weight: [0.7, 0.3]
fatigue:
  wohler_exponents: [4.0, 10.0]
  reference_cycles: 1.0e6
