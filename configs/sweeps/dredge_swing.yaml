# [H] case 4 on the dredge's turntable over what sets the tip's give across the plane: the
# lateral load (6, 10 and 14 t at the tip) × the swing lines' oil (15, 25 and 40 L a line) × their
# charge pressure at rest (1 MPa, which lets line A fall to tank and its make-up valve feed it,
# or 8 MPa, which keeps both lines holding). 18 cases.
# `loadcalc sweep configs/sweeps/dredge_swing.yaml -o out/dredge_swing`, then
# `loadcalc report out/dredge_swing` and `loadcalc export out/dredge_swing --part stick`.
# The peak tables carry each chain section's load across the plane (lateral.<joint>.fs, mx,
# my), the swing torque and lines, and the edge's displacement across the plane; the
# mechanisms name `swing make-up` and `swing relief` (docs/swing.md).
name: dredge_swing
description: "Dredge case 4: lateral tip load × swing line volume × line charge pressure"
base: ../runs/backhoe_case4_swing.yaml
parameters:
  - grid:
      loads.tip_force.lateral:              # [N] ramped on 0.5–2.5 s, off at 5 s
        - [0.0, 0.0, 58860.0, 58860.0, 0.0]
        - [0.0, 0.0, 98100.0, 98100.0, 0.0]
        - [0.0, 0.0, 137340.0, 137340.0, 0.0]
  - zip:                                    # [m³] the two lines alike
      machine.swing.motor.dead_volume_a: [0.015, 0.025, 0.040]
      machine.swing.motor.dead_volume_b: [0.015, 0.025, 0.040]
  - grid:
      initial_rod_pressure: [1.0e6, 8.0e6]  # [Pa] both swing lines at rest (and the rod sides)
