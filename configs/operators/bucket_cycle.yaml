# Bucket cycle without soil ([W] §4): roll the bucket from full dump to full roll, hold, dump
# back. Written for machines whose tilt RETRACTION rolls back (tool.tilt_rollback: retract, as
# configs/machines/powerllel_loader.yaml). Lever throw −1 … +1, piecewise linear in time [s].
name: bucket_cycle
description: "full dump → full roll (0.5–5.5 s, tilt retracting into its stop), hold (to 7.0 s), dump back (7.0–14.0 s); boom lever closed"
levers:
  tilt:
    time:  [0.0, 0.5, 0.7, 5.3, 5.5, 7.0, 7.2, 13.8, 14.0, 14.5]
    throw: [0.0, 0.0, -1.0, -1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0]
