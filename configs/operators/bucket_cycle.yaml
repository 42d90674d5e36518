# Bucket cycle without soil ([W] §4): roll the bucket from full dump to full roll, hold, dump
# back. Written for machines whose tilt EXTENSION rolls back (tool.tilt_rollback: extend, as
# configs/machines/powerllel_loader.yaml and [W]). Lever throw −1 … +1, piecewise linear in
# time [s]. At full pump flow (228 L/min = 3.8e-3 m³/s) the shipped Powerllel's tilt extends at
# Q/A_piston = 0.19 m/s: the 0.55 m from the run's start to the roll-back stop take ≈ 2.9 s of
# the 4.6 s at full throw; it retracts at Q/A_rod = 0.36 m/s, ≈ 1.6 s back to the dump stop.
name: bucket_cycle
description: "full dump → full roll (0.5–5.5 s, tilt extending into the roll-back stop), hold (to 7.0 s), dump back (7.0–14.0 s, tilt retracting onto the dump stop); boom lever closed"
levers:
  tilt:
    time:  [0.0, 0.5, 0.7, 5.3, 5.5, 7.0, 7.2, 13.8, 14.0, 14.5]
    throw: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0]
