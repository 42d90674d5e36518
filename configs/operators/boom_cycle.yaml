# Boom cycle without soil ([W] §4): raise the boom to full height, hold, lower it again.
# Lever throw −1 (full retract) … 0 (closed) … +1 (full extend), piecewise linear in time [s].
name: boom_cycle
description: "raise to full lift (0.5–5.0 s, into the end stop), hold (to 6.5 s), lower (6.5–9.8 s); bucket lever closed"
levers:
  lift:
    time:  [0.0, 0.5, 0.7, 4.8, 5.0, 6.5, 6.7, 9.6, 9.8, 10.0]
    throw: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0]
