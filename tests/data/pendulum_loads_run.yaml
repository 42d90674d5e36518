# The hydraulic pendulum with its valve closed, loaded at the arm's tip (test data):
# a constant push (present at t = 0, so in the static equilibrium), a ramped pull in the
# ground frame, and a force with a couple in the arm's own frame.
machine: pendulum_hydraulic.yaml
operator: closed_operator.yaml
duration: 1.0
initial_pose: {lift: 1.1}
output_interval: 0.002
loads:
  preload:                       # at t = 0 already: the statics must carry it
    body: arm
    point: tip
    time: [0.0]
    fy: [-10000.0]               # [N]
  ramp:                          # ground frame, 0 -> 8 kN forward over 0.3 s, then held
    body: arm
    point: tip
    time: [0.2, 0.5]
    fx: [0.0, 8000.0]            # [N]
  turning:                       # the arm's frame: turns with the arm
    body: arm
    point: J5
    frame: body
    time: [0.6, 0.7]
    fx: [0.0, 3000.0]            # [N]
    fy: [0.0, -2000.0]           # [N]
    mz: [0.0, 1500.0]            # [N·m]
output_dir: ../../out/pendulum_loads
