# Every soil of the library on the Table 1 dig cycle of the shipped loader (19 cases).
# `loadcalc sweep configs/sweeps/soil_library.yaml -o out/soil_library --workers 2`
name: soil_library
description: "the dig cycle in every library soil, equal weights"
base: ../runs/dig_table1.yaml
parameters:
  - grid:
      soil: ["../soils/*.yaml"]
fatigue:
  wohler_exponents: [4.0, 10.0]
  reference_cycles: 1.0e6
