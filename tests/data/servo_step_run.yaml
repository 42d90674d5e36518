# A load step at the tip of the servo-held pendulum (test data): the static shift is
# J·K⁻¹·Jᵀ·ΔF and, undamped, the first overshoot twice it. The loads are named and placed as
# in pendulum_loads_run.yaml, so both runs share one compiled model (the others stay zero).
machine: pendulum_hydraulic.yaml
operator: servo_hold_operator.yaml
duration: 0.3
initial_pose: {lift: 1.1}
output_interval: 0.0002
solver: {method: NDF, rtol: 1.0e-9, max_step: 0.0005}
loads:
  preload:                       # the step: 20 kN down at the tip, on within 0.1 ms
    body: arm
    point: tip
    time: [0.05, 0.0501]
    fy: [0.0, -20000.0]          # [N]
  ramp:
    body: arm
    point: tip
    time: [0.0]
    fx: [0.0]
  turning:
    body: arm
    point: J5
    frame: body
    time: [0.0]
    fx: [0.0]
output_dir: ../../out/servo_step
