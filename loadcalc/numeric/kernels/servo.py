"""Position-servo cylinders ([H] §3 and Table 1 read as a servo of given stiffness and
damping): each cylinder's axial force is F₀ + K·(L_ref(t) − L) + c·(L̇_ref(t) − L̇), with the
reference lengths and rates from piecewise-linear tables (loadcalc.numeric.kernel_args.Servo,
packed by loadcalc.simulation.servo_arrays), plus the stroke-end contact of the cylinder
(loadcalc.physics.contact, as in a valve-driven run). It replaces the valves, chambers and friction
of the circuit when ``servo.active`` is 1."""

import numpy as np

from loadcalc.core.jit import kernel
from loadcalc.numeric.circuit_layout import FP_AS, FP_KS, FP_LMAX, FP_LMIN, FP_NS
from loadcalc.numeric.state_layout import LENGTH, RATE, block
from loadcalc.physics.contact import cylinder_stop_force


@kernel
def servo_forces(g, t, y, servo, fpar):
    """Axial force of every cylinder [N] (+ pushes the pins apart) at time t [s] and state y
    (its LENGTH [m] and RATE [m/s] blocks, loadcalc.numeric.state_layout); ``fpar`` the
    circuit's cylinder table (its stroke ends and their contact law)."""
    n = g.n_cyl
    lengths, rates = block(y, LENGTH, n), block(y, RATE, n)
    force = np.empty(n)
    for i in range(n):
        k = servo.n[i]
        length = np.interp(t, servo.time[i, :k], servo.length[i, :k])
        rate = np.interp(t, servo.time[i, :k], servo.rate[i, :k])
        ends = cylinder_stop_force(
            lengths[i],
            rates[i],
            fpar[i, FP_LMIN],
            fpar[i, FP_LMAX],
            fpar[i, FP_KS],
            fpar[i, FP_NS],
            fpar[i, FP_AS],
        )  # the stroke-end contact, as in a valve-driven run
        force[i] = (
            servo.f0[i] + servo.k[i] * (length - lengths[i]) + servo.c[i] * (rate - rates[i]) + ends
        )
    return force
