# Backhoe dredge: boom, stick and bucket of a spud-held backhoe dredge, after Hofstra, van Hemmen,
# Miedema and van Hulsteyn, "Describing the position of backhoe dredge buckets" ([H]): a
# 12 m boom and an 8.5 m stick ([H], the Komatsu H245S-based machine of its model), a bucket on
# a four-bar (rocker + H-link), boom, stick and bucket cylinders with long hoses.
# 11 bodies (5 rigid + 3 cylinders × barrel/rod), 3 degrees of freedom (the cylinder lengths).
#
# FIXED BASE: the pontoon is held on its spuds, as [H] assumes for its cases, so the upper
# structure is the inertial frame (`ground`: the boom foot pin J1 and the boom cylinders' base
# pin J7). Pontoon heave, roll and the spuds' compliance are not modelled. Swing ([H] case 4)
# is the `swing:` section: the working plane on a turntable about the vertical through the
# slewing centre, with a hydraulic drive; runs slew only with `swing: true` (docs/swing.md).
# out_of_plane_inertia (swing only): a box L long, h deep in the plane, w wide across it, about
# its line m·(h² + w²)/12 and across it inertia − m·h²/12 + m·w²/12, turned to the line's angle
# at the design pose (illustrative dimensions stated per body).
#
# ILLUSTRATIVE GEOMETRY AND MASSES: not a manufacturer's design. Boom and stick lengths are [H]'s;
# everything else is chosen for a 12 m³ class dredge bucket and stated below. Pin layout:
# boom and stick cylinders each on one triangle about their joint (cosine rule, [H] eqs 1–2),
# the bucket cylinder on the rocker of a four-bar (eqs 3–5); the joint ranges are
#   boom  θ1 −40° … +45° (boom line J1→J2 to the horizontal),
#   stick θ2 −150° … −50° (stick line J2→J3 to the boom line),
#   bucket θ3 −141° … +24° (bucket line J3→P3 to the stick line; negative curls),
# each cylinder's stroke spans its range, every triangle angle stays within 40°–140° (boom,
# stick) and every four-bar angle within 31°–153° (bucket): no toggle within the strokes.
# EXTENSION: boom up, stick in (crowd), bucket curl (all three dig by extending).
# Design pose = [H] case 3: boom 30°, stick −120°, bucket −15° (the pose `digging` below).
# Frame origin: the deck under the slewing centre; x forward (towards the bucket), y up.
# Units: m, kg, kg·m² (about the mass centre), Pa, m², m³, N, N·s/m.
name: backhoe_dredge
description: "Illustrative backhoe dredge after [H]: 12 m boom, 8.5 m stick, 12 m3 bucket, spud-held (fixed base)"
gravity: 9.81                     # [m/s²]
ground:
  points:                         # upper-structure pins [m]; fixed: pontoon on its spuds ([H])
    J1: [2.0000, 4.0000]          # boom foot, 4 m above the deck, 2 m ahead of the slewing centre
    J7: [1.5726, 1.6384]          # boom cylinders' base, 2.4 m from J1 (boom triangle, [H] eq 1)
bodies:                           # points in the body frame = ground coordinates at the design pose [m]
  boom:                            # J1 foot, J2 stick pin (12 m from J1, [H]), J8 boom-cylinder eyes, J9 stick-cylinder base
    mass: 28000.0                  # [kg] illustrative: a 12 m box boom of a 200–250 t class machine
    inertia: 300000.0              # about the mass centre [kg·m²] ≈ m·(L² + h²)/12, 12 m × 1.5 m, tapered
    out_of_plane_inertia: {xx: 80985.0, yy: 225735.0, xy: -125357.0}   # [kg·m²], swing only: 12 m × 1.5 m deep × 1.2 m wide, line at 30°
    mass_centre: [6.5997, 7.2330]   # [m] 5.6 m along J1→J2, 0.5 m above the line (banana boom)
    points:
      J1: [2.0000, 4.0000]
      J2: [12.3923, 10.0000]      # |J1 J2| = 12.000 m ([H])
      J8: [7.1899, 5.6108]       # 5.43 m from J1, 12.8° below the boom line
      J9: [6.4835, 8.9581]       # boom top, 6.0 m from J2 (stick triangle, [H] eq 2)
  stick:                           # J2 boom pin, J3 bucket hinge (8.5 m, [H]), J10 stick top, J11 bucket-cylinder base, J4 rocker pivot
    mass: 14000.0                  # [kg] illustrative
    inertia: 120000.0              # about the mass centre [kg·m²] ≈ m·L²/12, 10.8 m overall
    out_of_plane_inertia: {xx: 119487.0, yy: 2847.0, xy: 0.0}   # [kg·m²], swing only: 10.8 × 1.2 × 1.0 m, line vertical
    mass_centre: [12.7423, 6.8000]   # [m] 3.2 m along J2→J3, 0.35 m to the top side
    points:
      J2: [12.3923, 10.0000]
      J3: [12.3923, 1.5000]      # |J2 J3| = 8.500 m ([H])
      J10: [12.7882, 12.2454]    # stick top, 2.28 m behind J2 (stick-cylinder lever)
      J11: [13.5623, 5.3400]     # bucket-cylinder base on the stick's top side
      J4: [12.7223, 2.3800]      # rocker pivot, 0.95 m from J3
  rocker:                          # side link of the bucket four-bar: J4 on the stick, J5 H-link and bucket-cylinder eye
    mass: 1200.0                   # [kg] illustrative: two plates and bosses, 1.2 m
    inertia: 180.0                 # about the mass centre [kg·m²] ≈ m·L²/12 + bosses
    out_of_plane_inertia: {xx: 109.0, yy: 271.0, xy: -5.9}   # [kg·m²], swing only: two plates 1.0 m apart
    mass_centre: [13.3219, 2.4018]   # [m] mid-way J4–J5
    points:
      J4: [12.7223, 2.3800]
      J5: [13.9215, 2.4237]      # |J4 J5| = 1.20 m
  h_link:                          # H-link: J5 rocker, J6 bucket
    mass: 1600.0                   # [kg] illustrative
    inertia: 300.0                 # about the mass centre [kg·m²]
    out_of_plane_inertia: {xx: 306.0, yy: 261.0, xy: -136.0}   # [kg·m²], swing only: two plates 1.0 m apart
    mass_centre: [13.4687, 1.8899]   # [m] mid-way J5–J6
    points:
      J5: [13.9215, 2.4237]
      J6: [13.0159, 1.3560]      # |J5 J6| = 1.40 m
  bucket:                          # J3 hinge, J6 H-link ears (0.64 m from J3), P3 tooth tip (2.9 m from J3), payload
    mass: 13000.0                  # [kg] illustrative: 12 m³ dredging bucket with teeth
    inertia: 18000.0               # about the mass centre [kg·m²] ≈ m·(2.9² + 2.5²)/12
    out_of_plane_inertia: {xx: 22024.0, yy: 18163.0, xy: -1115.0}   # [kg·m²], swing only: 2.9 × 2.5 m in the plane, 3.2 m wide
    mass_centre: [12.7061, -0.0335]   # [m] 1.4 m along J3→P3, 0.7 m to the back
    points:
      J3: [12.3923, 1.5000]
      J6: [13.0159, 1.3560]
      P3: [11.6417, -1.3012]     # tooth tip, the tool point of [H]'s chain
      payload: [12.8734, -0.1818]   # heaped-load mass centre
joints:                           # revolute; reaction = force on the first body by the second
  J1: {between: [boom.J1, ground.J1]}
  J2: {between: [stick.J2, boom.J2]}
  J3: {between: [bucket.J3, stick.J3]}
  J4: {between: [rocker.J4, stick.J4]}
  J5: {between: [h_link.J5, rocker.J5]}
  J6: {between: [h_link.J6, bucket.J6]}
cylinders:
  boom_cyl:
    barrel_end: ground.J7
    rod_end: boom.J8
    barrel_joint: J7
    rod_joint: J8
    count: 2                       # two boom cylinders in parallel
    bore: 0.300                    # [m] illustrative: 2 × 2.2 MN at 31.4 MPa
    rod_diameter: 0.200            # [m]
    length_min: 4.204             # pin to pin [m]: θ1 = −40°
    length_max: 7.274             # [m]: θ1 = +45° (stroke 3.07 m)
    barrel: {mass: 1400.0, inertia: 1500.0, cg_distance: 1.80}  # one cylinder [kg, kg·m², m], illustrative
    rod: {mass: 1000.0, inertia: 1100.0, cg_distance: 1.70}
    friction: {coulomb: 11000.0, viscous: 5.0e5}  # one cylinder [N], [N·s/m]: Coulomb 0.5 % of its force
                                   # at relief (illustrative); viscous: [H] Table 1 boom damping 1e6 over two
    end_stop:                      # one cylinder; stiffness: the rod column E·A_rod/length_max
      restitution: 0.5             # [-] at reference_speed
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.050        # [m] illustrative, a large cylinder's cushion
      cushion_entry: 0.050         # progressive over the whole cushion [m]
      cushion_area_piston: 1.01e-5   # cap end [m²]: 0.02 m/s at the end driven at relief
      cushion_area_rod: 3.11e-6      # head end [m²] (same rule as the shipped loaders)
  stick_cyl:
    barrel_end: boom.J9
    rod_end: stick.J10
    barrel_joint: J9
    rod_joint: J10
    count: 1
    bore: 0.320                    # [m] illustrative: 2.5 MN at 31.4 MPa
    rod_diameter: 0.220            # [m]
    length_min: 4.499             # [m]: θ2 = −50° (stick out)
    length_max: 7.883             # [m]: θ2 = −150° (stick in; stroke 3.39 m)
    barrel: {mass: 1500.0, inertia: 1900.0, cg_distance: 1.90}
    rod: {mass: 1350.0, inertia: 1700.0, cg_distance: 1.80}
    friction: {coulomb: 12000.0, viscous: 5.0e5}  # [N], [N·s/m]: viscous = [H] Table 1 stick damping
    end_stop:
      restitution: 0.5             # [-]
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.050        # [m]
      cushion_entry: 0.050         # [m]
      cushion_area_piston: 1.18e-5   # [m²]
      cushion_area_rod: 3.28e-6      # [m²]
  bucket_cyl:
    barrel_end: stick.J11
    rod_end: rocker.J5
    barrel_joint: J11
    rod_joint: J12                 # the rod eye shares the rocker–H-link pin J5
    count: 1
    bore: 0.250                    # [m] illustrative: 1.5 MN at 31.4 MPa
    rod_diameter: 0.180            # [m]
    length_min: 2.447             # [m]: θ3 = +24° (open)
    length_max: 4.027             # [m]: θ3 = −141° (curled; stroke 1.58 m)
    barrel: {mass: 650.0, inertia: 300.0, cg_distance: 1.00}
    rod: {mass: 520.0, inertia: 240.0, cg_distance: 0.95}
    friction: {coulomb: 8000.0, viscous: 1.2e5}  # [N], [N·s/m]: viscous 1 % of K (≈ 1.2e7 N/m), [H]'s rule
    end_stop:
      restitution: 0.5             # [-]
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.050        # [m]
      cushion_entry: 0.050         # [m]
      cushion_area_piston: 7.52e-6   # [m²]
      cushion_area_rod: 1.74e-6      # [m²]
swing:                            # the turntable ([H] case 4); a run slews with `swing: true`
  axis_x: 0.0                     # [m] the slewing centre, the frame origin
  upper_inertia: 2.5e6            # [kg·m²] illustrative: house, engine, counterweight, ~120 t at 4.5 m
  motor:                          # illustrative: 4 motors × 0.50 L/rev through 180:1 to the ring
    displacement: 0.0573          # [m³/rad] = 4 × 0.50e-3 × 180 / 2π: 1.79 MN·m at the 31.4 MPa relief
    dead_volume_a: 0.025          # [m³] the motors' A sides, manifold and hoses
    dead_volume_b: 0.025          # [m³]: β·D²·(1/V_A + 1/V_B) = 3.9e8 N·m/rad at β = 1.5 GPa
    valve_throw: [0.0, 0.1, 1.0]  # [-]
    valve_area: [0.0, 2.0e-5, 3.3e-4]   # [m²]: 0.30 rad/s (17 L/s) at the 2.5 MPa margin
    port_relief_pressure: 3.14e7  # [Pa] the lines' reliefs
    friction: {coulomb: 20000.0, viscous: 2.0e5}   # [N·m], [N·m·s/rad] slew ring and motors, illustrative
tool:
  body: bucket
  hinge_joint: J3
  cutting_edge: P3
  payload_centre: payload
# no stop blocks: the bucket cylinder's stroke ends limit the bucket (no toggle within them)
# Slender members for a run in water (the run's `water:`; docs/water.md, strip theory): each a
# line of strips between two of its body's points. C_D = C_A = 1 where no data exist ([H]).
# The boxes are vented and flood, so each displaces its steel only (mass / 7850 kg/m³); the
# cylinders, rocker and H-link are left out (small beside these, stated in docs/water.md).
hydrodynamics:
  boom:
    body: boom
    end_a: J1
    end_b: J2
    diameter: 1.5                  # [m] illustrative: the box's depth across the flow
    drag_coefficient: 1.0          # [-] ([H]: 1 where unknown)
    added_mass_coefficient: 1.0    # [-]: ρ·π·0.75² = 1.8 t/m
    displaced_volume: 3.57         # [m³]: 28 t of steel
    buoyancy_centre: [6.5997, 7.2330]   # [m]: the mass centre (its steel)
  stick:
    body: stick
    end_a: J2
    end_b: J3
    diameter: 1.2                  # [m] illustrative
    drag_coefficient: 1.0          # [-]
    added_mass_coefficient: 1.0    # [-]: ρ·π·0.6² = 1.2 t/m
    displaced_volume: 1.78         # [m³]: 14 t of steel
    buoyancy_centre: [12.7423, 6.8000]
  bucket:
    body: bucket
    end_a: J3
    end_b: P3
    diameter: 3.0                  # [m] illustrative: the 12 m³ bucket's width across its line
    drag_coefficient: 1.0          # [-]
    added_mass_coefficient: 1.0    # [-]: ρ·π·1.5² = 7.2 t/m, 21 t over 2.9 m (the water in
                                   # and around an open bucket)
    displaced_volume: 1.66         # [m³]: 13 t of steel
    buoyancy_centre: [12.7061, -0.0335]
    strips: 10
poses:                            # cylinder lengths [m] (loadcalc kinematics --pose, the figures)
  reach: {boom_cyl: 6.6005, stick_cyl: 4.4990, bucket_cyl: 2.4470}    # θ1 ≈ 21°, stick out, bucket open: longest reach
  digging: {boom_cyl: 6.8800, stick_cyl: 7.1103, bucket_cyl: 2.9384}  # [H] case 3: boom 30°, stick −120°, bucket −15°
  curled: {boom_cyl: 6.2205, stick_cyl: 7.8830, bucket_cyl: 4.0270}   # θ1 ≈ 10°, stick in, bucket curled
hydraulics:
  oil_density: 870.0              # [kg/m³] mineral hydraulic oil
  bulk_modulus: 1.5e9             # effective [Pa]: [H] case 3 ("15000 kPa", read as 15000 bar)
  tank_pressure: 0.0              # [Pa]
  laminar_band: 2.0e5             # orifice regularisation band [Pa]
  pump:                           # load-sensing main pumps, positive displacement
    relief_pressure: 31.4e6       # system relief [Pa], usual for large excavators
    margin: 2.5e6                 # load-sensing margin [Pa]
    # four 300 cm³/rev pumps at 1800 rev/min, 95 %: 2050 L/min, of the order of the main pumps of
    # 200–250 t excavators (illustrative)
    displacement: 1.2e-3          # [m³/rev]
    shaft_speed: 30.0             # [rev/s]
    volumetric_efficiency: 0.95   # [-]
  # Dead volumes: the chamber at its stroke end (the 50 mm cushion × area) plus the hoses and
  # pipes from the valve block in the hull: a dredge's lines are long ([H]), so they dominate.
  # They are chosen so that the closed-valve stiffness K = β·(A_p²/V_p + A_r²/V_r) at the
  # digging pose is of the order of [H] Table 1 (loadcalc kinematics --stiffness):
  #   boom 1.07e8 N/m ([H] 1e8), stick 5.2e7 ([H] 5e7), bucket 1.2e7 ([H] 5e6: with a 250 mm
  #   bore that would need 0.9 m³ of oil, so this machine's bucket is 2.4× stiffer).
  functions:
    boom:
      cylinder: boom_cyl
      valve_throw: [0.0, 0.15, 0.5, 1.0]            # lever throw [-]
      valve_area: [0.0, 2.2e-5, 2.6e-4, 7.5e-4]     # [m²]: full throw passes 0.035 m³/s (0.25 m/s) at the margin
      c1_in: 0.7
      c1_out: 0.7
      c2_in: 0.7
      c2_out: 0.7
      dead_volume_piston: 0.252     # [m³]: 0.007 chamber + 2 cyl × 2 DN50 hoses (2.04e-3 m²) × 30 m
      dead_volume_rod: 0.126        # [m³]: 0.004 chamber + 2 cyl × 1 DN50 hose × 30 m
      port_relief_pressure: 34.3e6  # [Pa]
    stick:
      cylinder: stick_cyl
      valve_throw: [0.0, 0.15, 0.5, 1.0]            # [-]
      valve_area: [0.0, 1.5e-5, 1.8e-4, 5.1e-4]     # [m²]: 0.024 m³/s (0.3 m/s) at full throw
      c1_in: 0.7
      c1_out: 0.7
      c2_in: 0.7
      c2_out: 0.7
      dead_volume_piston: 0.155     # [m³]: 0.004 chamber + 2 DN50 hoses × 37 m
      dead_volume_rod: 0.078        # [m³]: 0.002 chamber + 1 DN50 hose × 37 m
      port_relief_pressure: 34.3e6  # [Pa]
    bucket:
      cylinder: bucket_cyl
      valve_throw: [0.0, 0.15, 0.5, 1.0]            # [-]
      valve_area: [0.0, 1.0e-5, 1.1e-4, 3.2e-4]     # [m²]: 0.015 m³/s (0.3 m/s) at full throw
      c1_in: 0.7
      c1_out: 0.7
      c2_in: 0.7
      c2_out: 0.7
      dead_volume_piston: 0.405     # [m³]: 0.003 chamber + 2 DN80 pipes (5.03e-3 m²) × 40 m along boom and stick
      dead_volume_rod: 0.202        # [m³]: 0.001 chamber + 1 DN80 pipe × 40 m
      port_relief_pressure: 34.3e6  # [Pa]
