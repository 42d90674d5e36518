"""The run's prescribed loads (config.run.PrescribedLoad) packed as the kernels take them
(loadcalc.numeric.kernel_args.Prescribed, evaluated by loadcalc.numeric.kernels.loads)."""

from __future__ import annotations

import numpy as np

from loadcalc.config.run import PrescribedLoad
from loadcalc.numeric.kernel_args import Prescribed, no_loads
from loadcalc.numeric.model import NumericModel
from loadcalc.simulation.arrays import pad_rows


def prescribed_arrays(model: NumericModel, loads: dict[str, PrescribedLoad]) -> Prescribed:
    """Tables [s, N, N·m], the angle's q index of body-frame loads and each load's slot in the
    external-load vector; ``model`` must have been built with these loads' points."""
    if not loads:
        return no_loads()
    topo = model.topology
    n = model.n_cyl
    q_names = (*topo.q_ind, *topo.q_dep)
    ext0 = 1 + n  # the external-load vector follows gravity and the cylinder forces
    time, n_rows = pad_rows([ld.time for ld in loads.values()])
    fx, _ = pad_rows([ld.table("fx") for ld in loads.values()])
    fy, _ = pad_rows([ld.table("fy") for ld in loads.values()])
    mz, _ = pad_rows([ld.table("mz") for ld in loads.values()])
    angle = [q_names.index(f"th_{ld.body}") if ld.frame == "body" else -1 for ld in loads.values()]
    slot = [topo.load_names.index(f"Fx_{name}") - ext0 for name in loads]
    for name, s in zip(loads, slot, strict=True):
        if topo.load_names[ext0 + s + 1 : ext0 + s + 3] != (f"Fy_{name}", f"Mz_{name}"):
            raise ValueError(f"loads.{name}: the model's channels are out of order")
    return Prescribed(
        time, fx, fy, mz, n_rows, np.array(angle, dtype=np.int64), np.array(slot, dtype=np.int64)
    )
