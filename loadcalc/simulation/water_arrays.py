"""A run's water and its machine's hydrodynamic members packed as the kernels take them
(loadcalc.numeric.kernel_args.Water, evaluated by loadcalc.numeric.kernels.water; columns:
loadcalc.numeric.water_layout)."""

from __future__ import annotations

import numpy as np

from loadcalc.config.run import Run
from loadcalc.numeric import water_layout as W
from loadcalc.numeric.kernel_args import Water, no_water
from loadcalc.numeric.model import NumericModel


def water_arrays(model: NumericModel, run: Run) -> Water:
    """The water (level, density, current table) and per member its body's frame and angle,
    its channels' slot, its strips and its geometry in the body frame; ``model`` must have
    been built with the run's load points and wet bodies (simulation.prepare.run_model)."""
    members = run.water_members()
    if not members:
        return no_water()
    topo = model.topology
    q_names = (*topo.q_ind, *topo.q_dep)
    ext0 = 1 + model.n_cyl
    mint = np.zeros((len(members), W.N_WI), dtype=np.int64)
    mpar = np.zeros((len(members), W.N_WP))
    for m, (name, member) in enumerate(members.items()):
        body = run.machine.bodies[member.body]
        a = np.asarray(body.points[member.end_a], float)
        b = np.asarray(body.points[member.end_b], float)
        centre = 0.5 * (a + b) if member.buoyancy_centre is None else member.buoyancy_centre
        slot = topo.load_names.index(f"Fx_{name}") - ext0
        if topo.load_names[ext0 + slot + 1 : ext0 + slot + 3] != (f"Fy_{name}", f"Mz_{name}"):
            raise ValueError(f"hydrodynamics.{name}: the model's channels are out of order")
        mint[m, W.WI_FRAME] = topo.wet.index(member.body)
        mint[m, W.WI_THETA] = q_names.index(f"th_{member.body}")
        mint[m, W.WI_SLOT] = slot
        mint[m, W.WI_STRIPS] = member.strips
        mpar[m, [W.WP_AX, W.WP_AY, W.WP_BX, W.WP_BY]] = (*a, *b)
        mpar[m, W.WP_WIDTH] = member.diameter
        mpar[m, W.WP_CD] = member.drag_coefficient
        mpar[m, W.WP_CAA] = member.added_mass_coefficient * member.section_area()
        mpar[m, W.WP_VOLUME] = member.displaced_volume
        mpar[m, [W.WP_CBX, W.WP_CBY]] = centre
    water = run.water
    gpar = np.zeros(W.N_WG)
    gpar[W.WG_LEVEL] = water.level
    gpar[W.WG_DENSITY] = water.density
    current = water.current
    depth = np.asarray(current.depth if current else (), float)
    speed = np.asarray(current.speed if current else (), float)
    return Water(1, gpar, depth, speed, mint, mpar)


def static_water_loads(model: NumericModel, water: Water, q: np.ndarray) -> np.ndarray:
    """The external-load vector [N, N·m] of the water loads on the machine at rest at pose q:
    buoyancy and the current's drag (zeros where no member is; dry: all zeros)."""
    lam = model.loads()
    if water.active:
        lam = model.k.water_loads(q, np.zeros(q.size), model.prm, water, lam)[0]
    return lam[1 + model.n_cyl :]
