"""A run's seabed packed as the kernels take it (loadcalc.numeric.kernel_args.Seabed, evaluated
by loadcalc.numeric.kernels.seabed; columns: loadcalc.numeric.seabed_layout)."""

from __future__ import annotations

import math

import numpy as np

from loadcalc.config.run import Run
from loadcalc.numeric import seabed_layout as S
from loadcalc.numeric.kernel_args import Seabed, no_seabed
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.soil.miedema import CLAY, ROCK, SAND
from loadcalc.simulation.dig_arrays import payload_layout

KINDS = {"sand": SAND, "clay": CLAY, "rock": ROCK}


def seabed_arrays(model: NumericModel, run: Run) -> Seabed:
    """The surface, the material, the cut's geometry and the tool's line (cutting edge →
    hinge, tool body frame); ``model`` is the run's (the tool's channels Fx_edge, Fy_edge)."""
    bed = run.seabed
    if bed is None:
        return no_seabed()
    tool = run.machine.tool
    body = run.machine.bodies[tool.body]
    hinge_point = next(
        pt
        for ref in run.machine.joints[tool.hinge_joint].between
        for b, pt in (ref.split("."),)
        if b == tool.body
    )
    edge = np.asarray(body.points[tool.cutting_edge], float)
    line = np.asarray(body.points[hinge_point], float) - edge
    topo = model.topology
    par = np.zeros(S.N_SB)
    par[S.SB_KIND] = KINDS[bed.material]
    par[S.SB_PHI] = math.radians(bed.friction_angle_deg)
    par[S.SB_DELTA] = math.radians(bed.interface_friction_deg)
    if bed.material == "clay":
        par[S.SB_PHI] = par[S.SB_DELTA] = 0.0  # undrained: φ = δ = 0 (eq M5)
    par[S.SB_STRENGTH] = bed.cohesion if bed.material == "clay" else bed.specific_energy
    par[S.SB_ADHESION] = bed.adhesion
    par[S.SB_DENSITY] = bed.density
    if run.water is not None:
        par[S.SB_WATER_DENSITY] = run.water.density
        par[S.SB_WATER_LEVEL] = run.water.level
    par[S.SB_WIDTH] = bed.cut_width
    par[S.SB_BLADE] = bed.blade_height
    par[S.SB_OFFSET] = math.radians(bed.blade_angle_offset_deg)
    par[S.SB_MOBILISE] = bed.mobilisation_speed
    par[S.SB_LINE_X], par[S.SB_LINE_Y] = line
    idx = np.zeros(S.N_SI, dtype=np.int64)
    idx[S.SI_THETA] = (*topo.q_ind, *topo.q_dep).index(f"th_{tool.body}")
    idx[S.SI_SLOT] = topo.load_names.index("Fx_edge") - 1 - model.n_cyl
    profile = bed.profile
    digi, digf = payload_layout(model)
    x, y = np.asarray(profile.x, float), np.asarray(profile.y, float)
    return Seabed(1, x, y, par, idx, digi, digf)
