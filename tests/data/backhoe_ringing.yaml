# The backhoe dredge at its digging pose ([H] case 3): a short boom pulse, then the valves
# closed; the ringing that follows is compared with the linearised modes of the clamped linkage
# (`loadcalc kinematics --stiffness`). Test data.
machine: ../../configs/machines/backhoe_dredge.yaml
operator: backhoe_pulse.yaml
duration: 6.0                     # [s]: valves closed from 0.4 s, then ~6 periods of the lowest mode
initial_pose: {boom_cyl: 6.8800, stick_cyl: 7.1103, bucket_cyl: 2.9384}   # the pose `digging` [m]
initial_rod_pressure: 4.0e6       # [Pa]: the unloaded chambers stay well above tank while ringing
output_interval: 0.002            # [s]
solver: {method: NDF, rtol: 1.0e-8, max_step: 0.002}   # tight: the frequency to 1e-4
output_dir: ../../out/backhoe_ringing
