# [H] case 4: a load perpendicular to the working plane, ramped on with every valve closed and
# removed in a step, on the turntable of configs/machines/backhoe_dredge.yaml (`swing:`). The
# plane slews about the vertical through the slewing centre, held by the swing motors' closed
# lines (β·D²·(1/V_A + 1/V_B) = 3.9e8 N·m/rad), the linkage in its plane by its oil columns as in
# case 3 (backhoe_case3_hydraulic.yaml, same pose and operator).
# The load: 10 t (98.1 kN) at the tooth tip P3, to the left of an operator looking forward,
# turning with the turntable. [H] gives no magnitude for case 4; its case 3 load, 40 t, at the
# tip's 11.64 m from the axis would need 4.6 MN·m, 2.6× what the swing holds at its 31.4 MPa
# reliefs (1.79 MN·m). [H] applied its load fixed in space, which it notes pre-loads the plane
# as the machine turns; here it turns with the plane.
# `loadcalc run configs/runs/backhoe_case4_swing.yaml`; docs/backhoe.md, "Case 4: swing".
machine: ../machines/backhoe_dredge.yaml
operator: ../operators/backhoe_case3_closed.yaml
duration: 15.0                    # [s]: release at 5 s, then 10 s of ringing
swing: true
initial_pose: {boom_cyl: 6.8800, stick_cyl: 7.1103, bucket_cyl: 2.9384}   # pose `digging` [m]
initial_rod_pressure: 1.0e6       # [Pa]: the chamber not carrying the load, and both swing lines, at t = 0
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-7, max_step: 0.002}
loads:
  tip_force:                      # channels load.Fx/Fy/Mz_tip_force (zero) and swing.load_torque
    body: bucket
    point: P3                     # tooth tip
    time: [0.0, 0.5, 2.5, 5.0, 5.001]             # [s]: ramp 0.5–2.5 s, held, step off at 5 s
    lateral: [0.0, 0.0, 98100.0, 98100.0, 0.0]    # [N]: 10 t × 9.81 m/s², to the left
output_dir: ../../out/backhoe_case4_swing
