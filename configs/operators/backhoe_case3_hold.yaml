# [H] case 3, servo reading: no control input. Every cylinder of the backhoe dredge
# (configs/machines/backhoe_dredge.yaml) is a position servo that holds its length at t = 0
# (no path), a spring and damper of [H] Table 1 (docs/servo.md):
#   F = F0 + K·(L0 − L) − c·L',  F0 the force holding the initial pose.
# [H] Table 1 gives K and c per cylinder; the boom's two cylinders together are "the boom
# cylinder" (the servo acts on the pair). The bucket's c/K is 0.1 s against 0.01 s for boom and
# stick ([H]'s "1 % of the stiffness" would give 5e4): taken as printed (docs/backhoe.md).
name: backhoe_case3_hold
description: "[H] case 3: every cylinder held by a Table 1 spring and damper, no control input"
servo:
  cylinders:
    boom_cyl: {stiffness: 1.0e8, damping: 1.0e6}     # [N/m], [N·s/m]: [H] Table 1, boom
    stick_cyl: {stiffness: 5.0e7, damping: 5.0e5}    # [H] Table 1, stick
    bucket_cyl: {stiffness: 5.0e6, damping: 5.0e5}   # [H] Table 1, bucket (c/K = 0.1 s, as printed)
