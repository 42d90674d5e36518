# Test run of `loadcalc sensitivity` (tests/integration/test_sensitivity.py): the shipped
# Powerllel loader raised from near full lift into its end stop and the relief (≈ 1.7 s).
machine: ../../configs/machines/powerllel_loader.yaml
operator: sensitivity_operator.yaml
duration: 3.0                     # [s]; the test shortens it with --set duration=2.0
initial_pose: {lift: 2.80, tilt: 1.44}   # cylinder lengths [m]
initial_rod_pressure: 1.0e6       # [Pa]
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-6}
output_dir: ../../out/sensitivity_run
