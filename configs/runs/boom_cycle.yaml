# Boom cycle of the shipped Powerllel loader: `loadcalc run configs/runs/boom_cycle.yaml`.
# Paths are relative to this file. Any field can be overridden: --set solver.rtol=1e-8
machine: ../machines/powerllel_loader.yaml
operator: ../operators/boom_cycle.yaml
duration: 18.0                    # [s]
initial_pose: {lift: 1.70, tilt: 1.47}   # cylinder lengths [m]: boom down, bucket rolled back
initial_rod_pressure: 1.0e6       # unloaded chamber at t = 0 [Pa]; the other holds statically
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-6}
output_dir: ../../out/boom_cycle
