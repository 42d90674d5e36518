# The submerged pendulum set swinging by a 0.1 s push at its tip (test data): its period
# against the closed form with added mass and buoyancy, its energy against the drag's work.
machine: submerged_pendulum.yaml
operator: submerged_pendulum_operator.yaml
duration: 8.0
initial_pose: {lift: 1.2}
output_interval: 0.002
solver: {method: NDF, rtol: 1.0e-9, max_step: 0.002}
water:
  level: 1.0                     # [m]: the whole tube under water
  density: 1025.0                # [kg/m³]
loads:
  push:
    body: arm
    point: tip
    time: [0.0, 0.01, 0.11, 0.12]
    fx: [0.0, 400.0, 400.0, 0.0] # [N]
output_dir: ../../out/submerged_pendulum
