# The Powerllel loader's edge along a straight line by the servo operator (test data).
machine: ../../configs/machines/powerllel_loader.yaml
operator: servo_line_operator.yaml
duration: 4.5
initial_pose: {lift: 1.70, tilt: 1.47}
output_interval: 0.002
output_dir: ../../out/servo_line
