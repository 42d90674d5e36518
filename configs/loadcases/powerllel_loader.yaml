# The standard static load cases of the Powerllel loader (docs/loadcases.md).
# `loadcalc loadcases configs/loadcases/powerllel_loader.yaml -o out/loadcases_powerllel`
# Every case's loads (self-weight included) are multiplied by its design_factor. The factors
# are this catalogue's choices, stated per case, not values a standard prescribes.
name: powerllel_loader_standard_cases
description: "breakout, tipping, rated load, lift capacity and relief stall of the Powerllel loader"
machine: ../machines/powerllel_loader.yaml
cases:
  - name: breakout_tilt
    kind: breakout
    circuit: tilt
    standard: "ISO 14397-2:2007 / SAE J732: bucket breakout, 100 mm behind the edge, floor level"
    design_factor: 1.0            # capped by the tilt relief or by tipping: no overload possible
  - name: breakout_lift
    kind: breakout
    circuit: lift
    standard: "ISO 14397-2:2007 / SAE J732: lift breakout, 100 mm behind the edge, floor level"
    design_factor: 1.0            # capped by the lift relief or by tipping
  - name: tipping
    kind: tipping
    standard: "ISO 14397-1:2007 / ISO 8313: static tipping load, straight machine, rated pose"
    design_factor: 1.0            # the rear axle unloaded: the largest load the machine holds
  - name: carry_rated_load
    kind: rated_load
    fraction: 0.5
    standard: "ISO 14397-1:2007: rated operating capacity (50 % of the tipping load), carried"
    design_factor: 2.0            # travel over rough ground: a 2 g vertical load factor (practice)
  - name: lift_capacity
    kind: lift_capacity
    standard: "ISO 14397-1:2007: hydraulic lift capacity over the lift range, bucket rolled back"
    design_factor: 1.0            # at the lift relief
  - name: pile_push_rimpull
    kind: static
    pose: {lift: 1.7249, tilt: 1.2814}   # the breakout pose: floor level, edge on the ground [m]
    loads:
      - {point: P3, fx: -100062.0}  # the pile's resistance at the tractive limit μ_d·M·g [N]
    standard: "tractive limit μ_d·M·g of [W] eq (33), the machine pushing the bucket into the pile"
    design_factor: 1.0
  - name: stall_edge
    kind: relief_stall
    against: edge
    grid: 41
    refine: 2
    standard: "relief stall: each circuit and both at port relief, edge pinned, machine standing"
    design_factor: 1.0            # port relief bounds the pressure
  - name: stall_edge_hard_floor
    kind: relief_stall
    against: edge
    grid: 41
    refine: 2
    tyre_friction: 0.75           # dry asphalt or concrete, sliding (Wong, Theory of Ground Vehicles)
    standard: "relief stall as stall_edge, on a hard floor: the tyres slide later, the pins take more"
    design_factor: 1.0
  - name: stall_stops
    kind: relief_stall
    against: stops
    grid: 41
    refine: 2
    standard: "relief stall: the tilt at port relief against the roll-back and dump stop blocks"
    design_factor: 1.0
