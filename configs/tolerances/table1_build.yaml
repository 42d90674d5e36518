# What nobody controls exactly on the Powerllel loader's Table 1 dig cycle
# (configs/runs/dig_table1.yaml): build tolerances of the linkage and circuit, and the soil of
# [W] Table 1 over the range its source publishes. `loadcalc envelope
# configs/runs/dig_table1.yaml --tolerances configs/tolerances/table1_build.yaml -o
# out/envelope_table1 --workers 2` searches the box for the worst case of every governing
# peak (docs/robustness.md).
name: table1_build
description: "Powerllel loader, Table 1 dig cycle: stop angles, cushion grooves, reliefs, stop plate, soil"
bands:
  machine.stops.rollback.contact_angle_deg:
    kind: offset
    low: -2.0
    high: 2.0                       # [deg] the roll-back block's place and wear
    source: "welding and wear of a stop block fitted by hand: ±2° at the bucket hinge"
  machine.stops.rollback.plate_thickness:
    kind: scale
    low: 0.9
    high: 1.1                       # [-] ×0.9…1.1 of 30 mm
    source: "plate thickness tolerance and the stiffener's fit, ±10 %"
  machine.cylinders.tilt.end_stop.cushion_area_piston:
    kind: scale
    low: 0.7
    high: 1.3                       # [-]
    source: "cushion groove machining and wear, ±30 % of the groove area"
  machine.cylinders.tilt.end_stop.cushion_area_rod:
    kind: scale
    low: 0.7
    high: 1.3
    source: "cushion groove machining and wear, ±30 % of the groove area"
  machine.cylinders.lift.end_stop.cushion_area_piston:
    kind: scale
    low: 0.7
    high: 1.3
    source: "cushion groove machining and wear, ±30 % of the groove area"
  machine.cylinders.lift.end_stop.cushion_area_rod:
    kind: scale
    low: 0.7
    high: 1.3
    source: "cushion groove machining and wear, ±30 % of the groove area"
  machine.hydraulics.pump.relief_pressure:
    kind: scale
    low: 0.95
    high: 1.05
    source: "relief valve setting tolerance, ±5 %"
  machine.hydraulics.functions.tilt.port_relief_pressure:
    kind: scale
    low: 0.95
    high: 1.05
    source: "port relief setting tolerance, ±5 %"
  machine.hydraulics.functions.lift.port_relief_pressure:
    kind: scale
    low: 0.95
    high: 1.05
    source: "port relief setting tolerance, ±5 %"
  soil.phi_deg:
    kind: interval
    low: 29.0
    high: 38.0                      # [deg]
    source: "Wong, Theory of Ground Vehicles, LLL sandy loam: 29° at 15 % moisture, 38° at 22 %"
  soil.delta_deg:
    kind: interval
    low: 17.5
    high: 25.3                      # [deg]
    source: "[W] Table 1's 17.5°, to 2/3 of Wong's 38° (the soil library's rule)"
  soil.cohesion:
    kind: interval
    low: 1380.0
    high: 1720.0                    # [Pa]
    source: "Wong, LLL sandy loam: 1.72 kPa at 15 %, 1.38 kPa at 22 % moisture"
  soil.repose_deg:
    kind: offset
    low: -2.5
    high: 2.5                       # [deg] about [W]'s 37.5°
    source: "the pile's angle of repose as dumped, ±2.5°"
