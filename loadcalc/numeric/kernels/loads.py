"""Prescribed external loads of a run (config.run.PrescribedLoad) at time t: each a force at a
body point and a moment, from piecewise-linear tables, turned into the ground frame when given
in the body's frame. ``loads`` is a loadcalc.numeric.kernel_args.Prescribed; the values go
into the external-load vector at the load's channels Fx_<name>, Fy_<name>, Mz_<name>."""

import numpy as np

from loadcalc.core.jit import kernel


@kernel
def prescribed_loads(t, q, loads, ext):
    """A copy of ``ext`` (external-load channels [N, N·m]) with every prescribed load set at
    time t [s] and pose q (the body angle for body-frame loads): fx, fy in the ground frame."""
    out = ext.copy()
    for m in range(loads.n.shape[0]):
        k = loads.n[m]
        fx = np.interp(t, loads.time[m, :k], loads.fx[m, :k])
        fy = np.interp(t, loads.time[m, :k], loads.fy[m, :k])
        mz = np.interp(t, loads.time[m, :k], loads.mz[m, :k])
        j = loads.angle_q[m]
        if j >= 0:  # in the body's frame: turn with the body
            c, s = np.cos(q[j]), np.sin(q[j])
            fx, fy = c * fx - s * fy, s * fx + c * fy
        i = loads.slot[m]
        out[i] = fx
        out[i + 1] = fy
        out[i + 2] = mz
    return out
