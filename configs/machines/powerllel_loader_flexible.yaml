# Powerllel-type loader with a flexible boom: configs/machines/powerllel_loader.yaml (every
# other number, and its sources, as there), the boom J1→J12 declared as an Euler–Bernoulli
# member (docs/flexible.md), for what the boom's bending changes in the dig cycle's governing
# pin peaks and stop impacts (docs/flexible.md, "A loader with a flexible boom").
#
# SECTION (steel, E = 210 GPa, ρ = 7850 kg/m³), prismatic, our estimate for a 17 t loader's
#   twin-arm boom, not a manufacturer's: two plate arms 50 mm thick and 500 mm deep along the
#   3.893 m chord J1→J12: I = 2·0.05·0.5³/12 = 1.042e-3 m⁴ (EI = 2.19e8 N·m²),
#   A = 0.050 m² (EA = 1.05e10 N), μ = 392.5 kg/m (1.53 t of the 2.25 t boom: the rest is the
#   cross tube, the bosses and the cylinder lugs). The lift-cylinder eye J5 and the guide-link
#   pin J11 lie off the chord; they move with the section at their station.
# Two fixed-interface modes, structural damping 1 % of critical in the first bending mode
# ([H]'s value for steel structures).
# The stop blocks on the boom turn with its section at the bucket hinge J12.
#
# Powerllel-type wheel-loader boom and bucket linkage (after Worley & La Saponara 2008, Fig. 2):
# the bellcrank pivots on a Y-link grounded in the front frame, not on the boom; 10 bodies
# (6 rigid + 2 cylinders × barrel/rod), 2 degrees of freedom (the two cylinder lengths).
#
# ILLUSTRATIVE GEOMETRY: not a manufacturer's design; 15–19 t class (≈ 17 t operating mass,
# ≈ 3 m³ bucket, 2.9 m wide); masses and inertias are estimates. The boom, the lift cylinder
# and the bucket's shape are the earlier layout's (a well-conditioned Powerllel layout from a
# feasibility study, scaled ×1.28); the tilt side (J2, J4, J7, J8, J6) and the guide
# four-bar (J9, J10, J11) are synthesised by tools/synthesise_powerllel.py, which prints the
# figures below: tilt cylinder and Y-link on the loader tower above the boom pivot, the
# bellcrank above the boom, the bucket link along the boom's top.
# Frame origin: ground level under the front-frame boom pivots; x forward, y up.
# Hinge pin J12: 0.55 m fully lowered, 4.09 m at full lift; cond(∂Φ/∂q_dep) ≤ 31 everywhere.
# Tilt-cylinder EXTENSION rolls the bucket back (the piston side carries breakout, as in [W]).
# Dig pose: lift 1.75 m, tilt 1.278 m (floor level, lip 5.5 cm above grade); from there the
# bucket rolls back 40° onto its roll-back stop, 25 mm of tilt stroke before full extension;
# breakout ≈ 149 kN vertical at the lip (tilt mechanical advantage 0.30 × 499 kN, 24.8 MPa on
# the piston). Full dump at full lift −48° (hinge→lip line) on the dump stop, 17 mm before full
# retraction (−51° at the cylinder's end). Partly parallel lift: at a fixed tilt length the
# bucket turns 33° while the boom turns 54° (the bucket counter-rotates relative to the boom),
# so the roll-back stop closes before full extension from the ground to lift 1.95 m (hinge
# 1.17 m) and the dump stop before full retraction from lift 1.85 m to full lift; beyond these
# the cylinder's cushioned end limits the stroke. Near the lowest boom positions the full-dump
# range would put the lip below grade: ground contact is not modelled by the linkage.
# Units: m, kg, kg·m² (about the mass centre), Pa, m², m³, N, N·s/m. Bores: [W] Table 1.
name: powerllel_loader_flexible
description: "The illustrative Powerllel-type loader with a flexible boom, 17 t class, 3 m3 bucket"
gravity: 9.81                     # [m/s²]
ground:
  points:                         # front-frame pivots [m]
    J1: [0.0000, 2.4800]
    J2: [-0.3260, 3.1477]
    J3: [0.2560, 0.1760]
    J4: [-0.0096, 3.0280]
bodies:                           # points in the body frame = ground coordinates at the design pose [m]
  boom:                            # boom (J1 frame, J5 lift rod, J11 guide link, J12 bucket hinge)
    mass: 2250.0                   # [kg]
    inertia: 2900.0                # about the mass centre [kg·m²]
    mass_centre: [1.6242, 1.8068]   # [m]
    points:
      J1: [0.0000, 2.4800]
      J5: [1.2800, 1.5840]
      J11: [2.3405, 0.7936]
      J12: [3.4560, 0.6880]
    flexible:                      # the twin-arm boom, clamped at its frame pivot J1
      root: J1
      tip: J12
      modes: 2
      damping_ratio: 0.01
      sections:
        - {length: 3.8930, bending_stiffness: 2.19e8, axial_stiffness: 1.05e10, mass_per_length: 392.5}
  y_link:                          # Y-link (J4 frame, J7 bellcrank)
    mass: 190.0                    # [kg]
    inertia: 33.0                  # about the mass centre [kg·m²]
    mass_centre: [0.6527, 3.0303]   # [m]
    points:
      J4: [-0.0096, 3.0280]
      J7: [1.3150, 3.0326]
  bellcrank:                       # bellcrank (J6 bucket link, J7 Y-link, J8 tilt rod)
    mass: 360.0                    # [kg]
    inertia: 46.0                  # about the mass centre [kg·m²]
    mass_centre: [1.0979, 2.8980]   # [m]
    points:
      J6: [1.2097, 2.1537]
      J7: [1.3150, 3.0326]
      J8: [0.7691, 3.5078]
  bucket_link:                     # bucket link (J6 bellcrank, J9 guide link, J10 bucket)
    mass: 315.0                    # [kg]
    inertia: 224.0                 # about the mass centre [kg·m²]
    mass_centre: [2.6693, 1.5216]   # [m]
    points:
      J6: [1.2097, 2.1537]
      J9: [2.8673, 1.5208]
      J10: [3.9308, 0.8903]
  guide_link:                      # guide link (J9 bucket link, J11 boom)
    mass: 180.0                    # [kg]
    inertia: 26.0                  # about the mass centre [kg·m²]
    mass_centre: [2.6039, 1.1572]   # [m]
    points:
      J9: [2.8673, 1.5208]
      J11: [2.3405, 0.7936]
  bucket:                          # bucket: P3 cutting edge (lip), payload = SAE J742 heaped-load mass centre
    mass: 1450.0                   # [kg]
    inertia: 820.0                 # about the mass centre [kg·m²]
    mass_centre: [4.0600, 0.5217]   # [m]
    points:
      J10: [3.9308, 0.8903]
      J12: [3.4560, 0.6880]
      P3: [4.2522, -0.3589]
      payload: [4.2002, 0.5949]
      stop_rollback: [3.6540, 1.0921]   # pads of the stop blocks
      stop_dump: [3.1411, 0.3665]
joints:                           # revolute; reaction = force on the first body by the second
  J1: {between: [boom.J1, ground.J1]}
  J4: {between: [y_link.J4, ground.J4]}
  J6: {between: [bucket_link.J6, bellcrank.J6]}
  J7: {between: [bellcrank.J7, y_link.J7]}
  J9: {between: [guide_link.J9, bucket_link.J9]}
  J10: {between: [bucket.J10, bucket_link.J10]}
  J11: {between: [guide_link.J11, boom.J11]}
  J12: {between: [bucket.J12, boom.J12]}
cylinders:
  lift:
    barrel_end: ground.J3
    rod_end: boom.J5
    barrel_joint: J3
    rod_joint: J5
    count: 2                       # identical cylinders in parallel
    bore: 0.125                    # [m], [W] Table 1
    rod_diameter: 0.075            # [m]
    length_min: 1.6768             # pin to pin [m]
    length_max: 3.0208             # pin to pin [m]
    barrel: {mass: 115.0, inertia: 30.0, cg_distance: 0.755}  # one cylinder
    rod: {mass: 62.0, inertia: 16.0, cg_distance: 0.671}
    friction: {coulomb: 1500.0, viscous: 5000.0}   # seal friction, one cylinder [N], [N·s/m]
    end_stop:                      # one cylinder; stiffness: the rod column E·A_rod/length_max
      restitution: 0.5             # steel piston on steel head, at reference_speed [-]
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.030        # cushioned stroke at each end [m]
      cushion_entry: 0.030         # progressive: the spear's taper closes over the whole cushion
      # grooves by tools/size_cushions.py: the piston driven by the pump at relief reaches the
      # end of stroke at 0.02 m/s (full-flow speeds 0.155 m/s extending, 0.242 m/s retracting)
      cushion_area_piston: 1.87e-6   # cap end [m²]
      cushion_area_rod: 7.65e-7      # head end [m²]
  tilt:
    barrel_end: ground.J2
    rod_end: bellcrank.J8
    barrel_joint: J2
    rod_joint: J8
    count: 1                       # identical cylinders in parallel
    bore: 0.160                    # [m], [W] Table 1
    rod_diameter: 0.110            # [m]
    length_min: 0.9632             # pin to pin [m]
    length_max: 1.5404             # pin to pin [m]
    barrel: {mass: 95.0, inertia: 8.0, cg_distance: 0.433}  # one cylinder
    rod: {mass: 50.0, inertia: 4.0, cg_distance: 0.385}
    friction: {coulomb: 2000.0, viscous: 6000.0}   # seal friction, one cylinder [N], [N·s/m]
    end_stop:                      # stiffness: the rod column E·A_rod/length_max
      restitution: 0.5             # [-] at reference_speed
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.030        # [m]
      cushion_entry: 0.030         # [m]
      cushion_area_piston: 3.37e-6   # cap end, from 0.358 m/s [m²]
      cushion_area_rod: 9.37e-7      # head end, from 0.189 m/s [m²]
tool:
  body: bucket
  hinge_joint: J12
  cutting_edge: P3
  payload_centre: payload
  lift_cylinder: lift
  tilt_cylinder: tilt
  tilt_rollback: extend
  bucket:                         # digging geometry ([W] §2.3, Figs 10–11); illustrative, 3 m³ class
    width: 2.90                   # cutting width w [m]
    edge_thickness: 0.025         # bolt-on cutting edge [m]; Bekker b = ½ of it ([W] §2.3)
    edge_angle_deg: -23.0         # floor at the lip in the bucket frame: level when rolled back 23°
                                  # (the dig pose: lift 1.75 m, tilt 1.278 m, lip 5.5 cm above grade)
    edge_length: 0.20             # cutting-edge plate L_BOC [m]
    floor_length: 1.10            # bucket-floor curve length, L_T,crit [m]
    heaped_capacity: 3.0          # SAE J742 [m³]
    rated_payload: 5000.0         # [kg]
stops:                            # bucket stop blocks on the boom: a pad on the bucket meets a block
  rollback:                       # welded to the boom; rotation of the bucket relative to the boom
    body: bucket                  # from the design pose [deg], + rolls back
    relative_to: boom
    pad: stop_rollback            # bucket point (0.45 m from J12) that meets the roll-back block
    contact_angle_deg: 62.7       # 40° beyond the floor-level dig pose
    closes: increasing
    pad_area: 0.015               # 100 × 150 mm steel block face [m²]
    block_height: 0.040           # [m]
    plate_thickness: 0.030        # boom side plate and bucket back plate [m]
    plate_radius: 0.30            # free plate radius to the nearest stiffener [m]
    restitution: 0.5              # steel on steel at reference_speed [-]
    reference_speed: 0.2          # pad impact speed [m/s]
  dump:                           # dump stop: hinge→lip −48° at full lift (no toggle in the strokes)
    body: bucket
    relative_to: boom
    pad: stop_dump                # bucket point (0.45 m from J12) that meets the dump block
    contact_angle_deg: -47.0
    closes: decreasing
    pad_area: 0.015               # [m²]
    block_height: 0.040           # [m]
    plate_thickness: 0.030        # [m]
    plate_radius: 0.30            # [m]
    restitution: 0.5              # [-]
    reference_speed: 0.2          # [m/s]
vehicle:                          # rimpull relation [W] (33)–(34); tipping load
  operating_mass: 17000.0         # [kg]
  tyre_friction: 0.6              # μ_d, tyres on a loose pile floor [-]
  first_gear_speed: 2.0           # V_gear1 [m/s], [W] Table 1
  # chassis for the tipping load (illustrative, not a maker's figures): the vehicle without the
  # linkage; operating_mass = mass + the linkage's 5244 kg (6 bodies 4745 kg, 2 lift cylinders
  # 354 kg, the tilt cylinder 145 kg)
  front_axle: [1.00, 0.0]         # front wheels' ground contact, 1.00 m ahead of the boom pivot [m]
  rear_axle: [-2.45, 0.0]         # rear wheels' ground contact: 3.45 m wheelbase [m]
  mass_centre: [-2.05, 1.20]      # frame, engine, cab, counterweight: 0.40 m ahead of the rear axle [m]
  mass: 11756.0                   # 17000 − 5244 [kg]
hydraulics:                       # [W] §2.2 and Table 1
  oil_density: 900.0              # [kg/m³]
  bulk_modulus: 2.0e9             # effective, hoses included [Pa]
  tank_pressure: 0.0              # [Pa]
  laminar_band: 2.0e5             # orifice regularisation band [Pa]
  pump:                           # load-sensing axial-piston pump, positive displacement ([W] §2.2)
    relief_pressure: 24.8e6       # system relief = max supply [Pa]
    margin: 2.0e6                 # load-sensing margin [Pa]
    # 125 cm³/rev at 1920 rev/min, 95 % volumetric: 228 L/min, of the order of the implement
    # pumps of 15–19 t wheel loaders (makers' specification sheets: about 200–280 L/min)
    displacement: 1.25e-4         # [m³/rev]
    shaft_speed: 32.0             # [rev/s]
    volumetric_efficiency: 0.95   # [-]
  functions:
    lift:
      cylinder: lift
      valve_throw: [0.0, 0.15, 0.5, 1.0]           # lever throw [-]
      valve_area: [0.0, 5.0e-6, 6.0e-5, 1.7e-4]    # meter-in/out orifice area [m²]
      c1_in: 0.7
      c1_out: 0.7
      c2_in: 0.7
      c2_out: 0.7
      dead_volume_piston: 1.8e-3                   # incl. hoses [m³]
      dead_volume_rod: 1.8e-3                      # incl. hoses [m³]
      port_relief_pressure: 28.0e6                 # [Pa]
    tilt:
      cylinder: tilt
      valve_throw: [0.0, 0.15, 0.5, 1.0]
      valve_area: [0.0, 5.0e-6, 5.0e-5, 1.4e-4]
      c1_in: 0.7
      c1_out: 0.7
      c2_in: 0.7
      c2_out: 0.7
      dead_volume_piston: 1.2e-3
      dead_volume_rod: 1.2e-3
      port_relief_pressure: 28.0e6
