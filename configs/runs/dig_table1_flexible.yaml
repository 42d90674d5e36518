# Dig cycle of configs/runs/dig_table1.yaml (every other number as there) with the flexible-boom
# Powerllel loader: what the boom's bending changes in the governing peaks (docs/flexible.md).
machine: ../machines/powerllel_loader_flexible.yaml
operator: ../operators/dig_short_cycle.yaml
soil: ../soils/worley_table1.yaml
dig:
  pile_distance: 0.30             # edge to pile toe at t = 0 [m]
  critical_speed: 0.5             # Phase 1 → 2 [m/s], [W] §2.3.1
  # rake_limit_deg: Phase 2 → 3 below this rake [deg]; default max(θ − δ, 10°): 20° here
  settle_time: 0.5                # after full roll [s]
duration: 10.0                    # longest the cycle may take [s]
initial_pose: {lift: 1.75, tilt: 1.278}   # [m]: bucket floor level, lip 5 cm above grade
initial_rod_pressure: 1.0e6       # [Pa]
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7}   # the fill volume is integrated to its limit: at 1e-6 its error moves that event by ms
output_dir: ../../out/dig_table1_flexible
