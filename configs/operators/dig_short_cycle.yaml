# Digging part of the short work cycle ([W] §3, Fig. 14), machine-neutral: the tilt throws are
# written as +1 = full roll-back speed, whichever way the machine's tilt cylinder moves.
# Phase 1 (crowding): levers closed, the vehicle drives the bucket into the pile.
# Phase 2 (filling): the template below, time from the start of Phase 2 [s]; while the forward
#   speed is outside speed_band the throws deviate by band_gain × speed error (docs/dig_cycle.md).
# Phase 3 (rollback): the rollback throws until the bucket is fully rolled.
name: dig_short_cycle
description: "crowd, fill with lift + tilt following the template while holding 0.25–0.5 m/s, roll back"
dig:
  filling:
    lift:
      time:  [0.0, 0.3, 1.5, 1.8, 4.0]
      throw: [0.0, 0.6, 0.6, 0.8, 0.8]
    tilt:
      time:  [0.0, 0.3, 0.9, 1.1, 1.7, 1.9, 2.5, 2.7, 4.0]
      throw: [0.0, 0.6, 0.6, 0.2, 0.2, 0.6, 0.6, 0.4, 0.4]
  rollback:
    lift: 0.3
    tilt: 1.0
  speed_band: [0.25, 0.5]         # [m/s], [W] §3
  band_gain:                      # throw per m/s of speed error: too slow → raise the edge
    lift: 4.0                     # (thinner cut, less resistance), too fast → dig deeper
    tilt: 2.0
