"""Position-servo cylinders ([H] §3 and Table 1 read as a servo of given stiffness and
damping): each cylinder's axial force is F₀ + K·(L_ref(t) − L) + c·(L̇_ref(t) − L̇), with the
reference lengths and rates from piecewise-linear tables (loadcalc.numeric.kernel_args.Servo,
packed by loadcalc.simulation.servo_arrays). It replaces the valves, chambers, friction and
stroke-end contacts of the circuit when ``servo.active`` is 1."""

import numpy as np

from loadcalc.numeric.kernels.generated import N_IND, njit


@njit(cache=True)
def servo_forces(t, y, servo):
    """Axial force of every cylinder [N] (+ pushes the pins apart) at time t [s] and state y
    (lengths y[:n] [m], rates y[n:2n] [m/s])."""
    n = N_IND
    force = np.empty(n)
    for i in range(n):
        k = servo.n[i]
        length = np.interp(t, servo.time[i, :k], servo.length[i, :k])
        rate = np.interp(t, servo.time[i, :k], servo.rate[i, :k])
        force[i] = servo.f0[i] + servo.k[i] * (length - y[i]) + servo.c[i] * (rate - y[n + i])
    return force
