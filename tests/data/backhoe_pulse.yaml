# A short boom-lever pulse, then every valve closed (test data): the backhoe dredge rings on
# its oil columns (tests/integration/test_backhoe_kinematics.py).
name: backhoe_pulse
description: "boom lever to 0.05 for 0.2 s (ramps of 0.1 s), closed from 0.4 s; stick and bucket closed"
levers:
  boom: {time: [0.0, 0.1, 0.3, 0.4], throw: [0.0, 0.05, 0.05, 0.0]}
