# Bucket cycle without soil ([W] §4): roll the bucket from full dump to full roll, hold, dump
# back. Lever throw −1 … +1, piecewise linear in time [s]; tilt extension rolls the bucket back.
name: bucket_cycle
description: "full dump → full roll (0.5–4.0 s), hold (to 5.5 s), dump back (5.5–9.0 s); boom lever closed"
levers:
  tilt:
    time:  [0.0, 0.5, 0.7, 3.8, 4.0, 5.5, 5.7, 8.8, 9.0, 10.0]
    throw: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0]
