# Conventional Z-bar wheel-loader linkage: the bellcrank pivots on the boom; the tilt cylinder
# runs from the front frame to the bellcrank's upper end, the tilt link from its lower end to
# the bucket. 8 bodies (4 rigid + 2 cylinders × barrel/rod), 2 degrees of freedom.
#
# ILLUSTRATIVE GEOMETRY: synthesised by random search against assembly, conditioning and
# bucket-angle criteria; not a manufacturer's design. 15–19 t class, ≈ 3 m³ bucket.
# Frame origin: ground level under the front axle; x forward, y up.
# Hinge pin J12: 0.46 m fully lowered, 4.06 m at full lift; cond(∂Φ/∂q_dep) ≤ 33 everywhere.
# Tilt-cylinder EXTENSION rolls the bucket back (piston side carries breakout). As usual for a
# Z-bar the bucket rolls back as the boom rises (no parallel lift): full dump at full lift
# ≈ −38° (hinge→lip line). Near the lowest boom positions the full-dump range would put the
# lip below grade: ground contact is not modelled by the linkage.
# Units: m, kg, kg·m² (about the mass centre), Pa, m², m³, N, N·s/m.
name: zbar_loader
description: "Illustrative Z-bar loader linkage, 17 t class, 3 m3 bucket"
gravity: 9.81                     # [m/s²]
ground:
  points:                         # front-frame pivots [m]
    J1: [-0.6000, 2.1500]
    J2: [-0.4950, 2.1928]
    J3: [-0.5180, 1.3610]
bodies:                           # points in the body frame = ground coordinates at the design pose [m]
  boom:                            # boom (J1 frame, J5 lift rod, Jbc bellcrank pivot, J12 bucket hinge)
    mass: 2100.0                   # [kg]
    inertia: 2600.0                # about the mass centre [kg·m²]
    mass_centre: [0.6361, 2.0336]  # [m]
    points:
      J1: [-0.6000, 2.1500]
      J5: [0.9958, 1.3873]
      J12: [2.1082, 1.6725]
      Jbc: [1.0946, 2.4784]
  bellcrank:                       # bellcrank (Jbc pivot, J8 tilt rod, J6 tilt link)
    mass: 420.0                    # [kg]
    inertia: 110.0                 # about the mass centre [kg·m²]
    mass_centre: [1.1536, 2.4913]  # [m]
    points:
      Jbc: [1.0946, 2.4784]
      J8: [1.4314, 3.1341]
      J6: [0.9347, 1.8613]
  tilt_link:                       # tilt link (J6 bellcrank, J10 bucket)
    mass: 120.0                    # [kg]
    inertia: 15.0                  # about the mass centre [kg·m²]
    mass_centre: [1.5145, 2.0852]  # [m]
    points:
      J6: [0.9347, 1.8613]
      J10: [2.0944, 2.3091]
  bucket:                          # bucket: P3 cutting edge (lip), payload = SAE J742 heaped-load mass centre
    mass: 1450.0                   # [kg]
    inertia: 900.0                 # about the mass centre [kg·m²]
    mass_centre: [2.4925, 2.0784]  # [m]
    points:
      J12: [2.1082, 1.6725]
      J10: [2.0944, 2.3091]
      P3: [3.2744, 1.8309]
      payload: [2.5053, 2.1895]
      stop_rollback: [1.9500, 2.0500]   # pads of the stop blocks
      stop_dump: [1.7500, 1.5500]
joints:                           # revolute; reaction = force on the first body by the second
  J1: {between: [boom.J1, ground.J1]}
  J12: {between: [bucket.J12, boom.J12]}
  Jbc: {between: [bellcrank.Jbc, boom.Jbc]}
  J6: {between: [tilt_link.J6, bellcrank.J6]}
  J10: {between: [tilt_link.J10, bucket.J10]}
cylinders:
  lift:
    barrel_end: ground.J3
    rod_end: boom.J5
    barrel_joint: J3
    rod_joint: J5
    count: 2                       # identical cylinders in parallel
    bore: 0.160                    # [m]
    rod_diameter: 0.090            # [m]
    length_min: 1.158              # pin to pin [m]
    length_max: 2.199              # pin to pin [m]
    barrel: {mass: 130.0, inertia: 18.0, cg_distance: 0.45}  # one cylinder
    rod: {mass: 70.0, inertia: 9.0, cg_distance: 0.45}
    friction: {coulomb: 1500.0, viscous: 5000.0}    # seal friction, one cylinder [N], [N·s/m]
    end_stop:                      # one cylinder; stiffness: the rod column E·A_rod/length_max
      restitution: 0.5             # [-] at reference_speed
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.030        # [m]; grooves by tools/size_cushions.py (0.02 m/s at the end)
      cushion_entry: 0.030         # progressive over the whole cushion [m]
      cushion_area_piston: 2.96e-6   # [m²]
      cushion_area_rod: 1.38e-6      # [m²]
  tilt:
    barrel_end: ground.J2
    rod_end: bellcrank.J8
    barrel_joint: J2
    rod_joint: J8
    count: 1                       # identical cylinders in parallel
    bore: 0.180                    # [m]
    rod_diameter: 0.100            # [m]
    length_min: 1.4387             # pin to pin [m]
    length_max: 2.3312             # pin to pin [m]
    barrel: {mass: 150.0, inertia: 22.0, cg_distance: 0.45}  # one cylinder
    rod: {mass: 80.0, inertia: 11.0, cg_distance: 0.45}
    friction: {coulomb: 2000.0, viscous: 6000.0}    # seal friction, one cylinder [N], [N·s/m]
    end_stop:
      restitution: 0.5             # [-]
      reference_speed: 0.1         # [m/s]
      cushion_length: 0.030        # [m]
      cushion_entry: 0.030         # [m]
      cushion_area_piston: 3.72e-6   # [m²]
      cushion_area_rod: 1.78e-6      # [m²]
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
    edge_angle_deg: 37.7          # floor at the lip in the bucket frame: level when dumped 37.7°
    edge_length: 0.20             # cutting-edge plate L_BOC [m]
    floor_length: 1.10            # bucket-floor curve length, L_T,crit [m]
    heaped_capacity: 3.0          # SAE J742 [m³]
    rated_payload: 5000.0         # [kg]
stops:                            # bucket stop blocks on the boom (pads on the bucket): rotation of the
  rollback:                       # bucket relative to the boom from the design pose [deg], + rolls back
    body: bucket
    relative_to: boom
    pad: stop_rollback            # 0.41 m from J12
    contact_angle_deg: 20.0
    closes: increasing
    pad_area: 0.015               # [m²]
    block_height: 0.040           # [m]
    plate_thickness: 0.030        # [m]
    plate_radius: 0.30            # [m]
    restitution: 0.5              # [-]
    reference_speed: 0.2          # [m/s]
  dump:
    body: bucket
    relative_to: boom
    pad: stop_dump                # 0.38 m from J12
    contact_angle_deg: -92.0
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
  # linkage; operating_mass = mass + the linkage's 4720 kg (4 bodies 4090 kg, 2 lift cylinders
  # 400 kg, the tilt cylinder 230 kg)
  front_axle: [0.0, 0.0]          # front wheels' ground contact: the frame origin [m]
  rear_axle: [-3.35, 0.0]         # rear wheels' ground contact: 3.35 m wheelbase [m]
  mass_centre: [-2.75, 1.20]      # frame, engine, cab, counterweight: 0.60 m ahead of the rear axle [m]
  mass: 12280.0                   # 17000 − 4720 [kg]
hydraulics:                       # same circuit data as the Powerllel example
  oil_density: 900.0              # [kg/m³]
  bulk_modulus: 2.0e9             # [Pa]
  tank_pressure: 0.0              # [Pa]
  laminar_band: 2.0e5             # [Pa]
  pump:                           # same pump as the Powerllel example: 228 L/min
    relief_pressure: 24.8e6       # [Pa]
    margin: 2.0e6                 # [Pa]
    displacement: 1.25e-4         # [m³/rev]
    shaft_speed: 32.0             # [rev/s]
    volumetric_efficiency: 0.95   # [-]
  functions:
    lift:
      cylinder: lift
      valve_throw: [0.0, 0.15, 0.5, 1.0]           # [-]
      valve_area: [0.0, 5.0e-6, 6.0e-5, 1.7e-4]    # [m²]
      dead_volume_piston: 1.8e-3                   # incl. hoses [m³]
      dead_volume_rod: 1.8e-3                      # [m³]
      port_relief_pressure: 28.0e6                 # [Pa]
    tilt:
      cylinder: tilt
      valve_throw: [0.0, 0.15, 0.5, 1.0]           # [-]
      valve_area: [0.0, 5.0e-6, 6.0e-5, 1.4e-4]    # [m²]
      dead_volume_piston: 1.8e-3                   # incl. hoses [m³]
      dead_volume_rod: 1.8e-3                      # [m³]
      port_relief_pressure: 28.0e6                 # [Pa]
