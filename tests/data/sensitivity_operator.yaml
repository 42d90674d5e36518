# Test operator of tests/data/sensitivity_run.yaml: full lift lever from 0.3 s, bucket lever
# closed, so the boom, started near full lift, runs into its cushion, end stop and the relief.
name: sensitivity_raise
description: "raise from near full lift into the end stop and the relief (test data)"
levers:
  lift: {time: [0.0, 0.1, 0.3, 2.3, 2.5, 3.0], throw: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0]}
  tilt: {time: [0.0, 3.0], throw: [0.0, 0.0]}
