# Boom cycle without soil ([W] §4): raise the boom to full height, hold, lower it again.
# Lever throw −1 (full retract) … 0 (closed) … +1 (full extend), piecewise linear in time [s].
name: boom_cycle
description: "raise to full lift (0.5–10.0 s, into the end cushion and stop at full pump flow), hold (to 11.5 s), lower (11.5–17.8 s); bucket lever closed"
levers:
  lift:
    time:  [0.0, 0.5, 0.7, 9.8, 10.0, 11.5, 11.7, 17.6, 17.8, 18.0]
    throw: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0]
