# Bucket cycle of the shipped Powerllel loader: `loadcalc run configs/runs/bucket_cycle.yaml`.
machine: ../machines/powerllel_loader.yaml
operator: ../operators/bucket_cycle.yaml
duration: 14.5                    # [s]
initial_pose: {lift: 1.95, tilt: 0.985}   # cylinder lengths [m]: boom slightly raised, bucket 4° off the dump stop
initial_rod_pressure: 1.0e6       # [Pa]
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-6}
output_dir: ../../out/bucket_cycle
