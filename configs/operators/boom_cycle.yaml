# Boom cycle without soil ([W] §4): raise the boom to full height, hold, lower it again.
# Lever throw −1 (full retract) … 0 (closed) … +1 (full extend), piecewise linear in time [s].
name: boom_cycle
description: "raise to full lift (0.5–4.5 s), hold (to 6.0 s), lower (6.0–9.5 s); bucket lever closed"
levers:
  lift:
    time:  [0.0, 0.5, 0.7, 4.3, 4.5, 6.0, 6.2, 9.3, 9.5, 10.0]
    throw: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0]
