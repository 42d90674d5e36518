# A load step at the tip of the servo-held pendulum (test data): the static shift is
# J·K⁻¹·Jᵀ·ΔF and, undamped, the first overshoot twice it.
machine: pendulum_hydraulic.yaml
operator: servo_hold_operator.yaml
duration: 0.3
initial_pose: {lift: 1.1}
output_interval: 0.0002
solver: {method: NDF, rtol: 1.0e-9, max_step: 0.0005}
loads:
  step:
    body: arm
    point: tip
    time: [0.05, 0.0501]
    fy: [0.0, -20000.0]          # [N], 20 kN down, on within 0.1 ms
output_dir: ../../out/servo_step
