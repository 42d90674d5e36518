# Test run of the flap on the flexible arm (one topology for tools/warm_cache.py and the
# tests): raise, hold, lower; the tilt valve stays closed.
machine: flap_flexible.yaml
operator: pendulum_operator.yaml
duration: 5.0
initial_pose:
  lift: 1.0
  tilt: 1.2
output_dir: ../../out/flap_flexible_run
