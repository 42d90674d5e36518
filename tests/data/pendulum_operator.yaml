# Raise the test arm, hold, lower it (test data).
name: pendulum_raise_hold_lower
levers:
  lift: {time: [0.0, 0.2, 1.5, 1.7, 2.5, 2.7, 4.0, 4.2], throw: [0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0]}
