# Test run of the hydraulic pendulum.
machine: pendulum_hydraulic.yaml
operator: pendulum_operator.yaml
duration: 5.0
initial_pose: {lift: 1.1}
output_dir: ../../out/pendulum_run
