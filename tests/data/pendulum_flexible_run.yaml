# Test run of the flexible arm: raise, hold, lower; a tip-load channel (zero here) so the
# tip is an interface of the member and every test shares one topology.
machine: pendulum_flexible.yaml
operator: pendulum_operator.yaml
duration: 5.0
initial_pose:
  lift: 1.0
loads:
  tip_force:
    body: arm
    point: tip
    frame: ground
    time:
    - 0.0
    - 5.0
    fy:
    - 0.0
    - 0.0
output_dir: ../../out/pendulum_flexible_run
