"""Peaks no machine of these settings can make, flagged as suspect rather than handed on as
design loads: a chamber pressure far above every relief setting of the circuit, a cylinder
force far above its stall force, a pin force far above every force the machine can exert.

A relief valve passes its flow above its cracking pressure with an override of a few per cent
to some 20 % (its conductance). A closed annulus is intensified: with the piston side at the
relief setting p and the rod side trapped (by its cushion, or its valve closed), the rod side
carries p·A_piston/A_annulus, which every shipped dig cycle shows (the Table 1 tilt cylinder's
rod side reaches 1.9× the relief setting in its cushion). A chamber's bound is therefore 1.5×
the highest setting times that intensification (1 for the piston side): beyond it the pressure
comes from the model (a valve area, a gain, a stiffness outside its range, a state the
integrator followed past its physical range), not from the circuit. A cylinder's
stall force is count·p·A at the highest setting (piston side pushing, annulus pulling); end-stop
impacts and the inertia of the linkage can exceed it briefly (in the shipped cycles by at most
a quarter), hence 2×. A pin of the linkage carries the cylinder forces and the loads the run
prescribes, amplified by the linkage's lever ratios (in the shipped cycles a pin carries at
most 1.3× the largest stall force); 5× the largest of them is beyond any of its levers.

Pure: the machine, the run's prescribed loads and the channels in, rows out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from loadcalc.config.machine import Machine
from loadcalc.loads.channels import Channels

PRESSURE_FACTOR = 1.5  # × the highest relief setting: beyond any relief's override
CYLINDER_FACTOR = 2.0  # × the cylinder's stall force at the highest relief setting
PIN_FACTOR = 5.0  # × the largest stall force or prescribed load: beyond any lever ratio


@dataclass(frozen=True)
class Suspect:
    """A channel whose extreme no relief or stall force allows."""

    channel: str
    value: float  # its extreme (largest magnitude) [Pa or N]
    bound: float  # the largest value the machine can make, by the rule above [Pa or N]
    reason: str

    def __str__(self) -> str:
        return f"{self.channel} {self.reason}"


def highest_relief(machine: Machine) -> float:
    """The highest relief setting of the circuit [Pa]: the pump's or a port relief's."""
    h = machine.hydraulics
    ports = [f.port_relief_pressure for f in h.functions.values() if f.port_relief_pressure]
    return max([h.pump.relief_pressure, *ports])


def stall_forces(machine: Machine) -> dict[str, float]:
    """Each cylinder's stall force at the highest relief setting [N]: count · p · A_piston."""
    p = highest_relief(machine)
    return {n: c.count * p * math.pi * c.bore**2 / 4.0 for n, c in machine.cylinders.items()}


def intensification(machine: Machine, cylinder: str) -> float:
    """A trapped annulus's pressure per piston-side pressure, A_piston / A_annulus [-]
    (1 for a cylinder the machine does not have)."""
    c = machine.cylinders.get(cylinder)
    return 1.0 if c is None else c.bore**2 / (c.bore**2 - c.rod_diameter**2)


def _extreme(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite[np.argmax(np.abs(finite))]) if finite.size else 0.0


def _mega(value: float, unit: str) -> str:
    return f"{value / 1e6:.3g} M{unit}"


def _largest_load(ch: Channels) -> float:
    """The largest magnitude of a force the run prescribes (its ``load.*`` force channels) [N]."""
    forces = [n for n in ch.names if n.startswith("load.") and ch.unit(n) == "N"]
    return max((abs(_extreme(ch.column(n))) for n in forces), default=0.0)


def suspects(machine: Machine, ch: Channels) -> list[Suspect]:
    """The channels of a run whose extreme is beyond the bounds above."""
    relief = highest_relief(machine)
    largest_load = _largest_load(ch)
    stall = stall_forces(machine)
    pin_bound = PIN_FACTOR * max([*stall.values(), largest_load])
    out: list[Suspect] = []
    for name in ch.names:
        parts = name.split(".")
        if parts[0] == "cylinder" and parts[-1] in ("pressure_piston", "pressure_rod"):
            value = _extreme(ch.column(name))
            gain = intensification(machine, parts[1]) if parts[-1] == "pressure_rod" else 1.0
            if abs(value) > PRESSURE_FACTOR * gain * relief:
                out.append(
                    Suspect(
                        name,
                        value,
                        PRESSURE_FACTOR * gain * relief,
                        f"reaches {_mega(value, 'Pa')}, {abs(value) / relief:.3g}× the highest "
                        f"relief setting ({_mega(relief, 'Pa')}"
                        + (f", {gain:.3g}× in a trapped annulus" if gain != 1.0 else "")
                        + "): no relief allows it",
                    )
                )
        elif parts[0] == "cylinder" and parts[-1] == "force" and parts[1] in stall:
            value = _extreme(ch.column(name))
            if abs(value) > CYLINDER_FACTOR * stall[parts[1]]:
                out.append(
                    Suspect(
                        name,
                        value,
                        CYLINDER_FACTOR * stall[parts[1]],
                        f"reaches {_mega(value, 'N')}, {abs(value) / stall[parts[1]]:.3g}× its "
                        f"stall force at the highest relief ({_mega(stall[parts[1]], 'N')})",
                    )
                )
        elif parts[0] == "joint" and parts[-1] == "resultant":
            value = _extreme(ch.column(name))
            if abs(value) > pin_bound:
                out.append(
                    Suspect(
                        name,
                        value,
                        pin_bound,
                        f"reaches {_mega(value, 'N')}, more than {PIN_FACTOR:g}× the largest "
                        f"stall force or prescribed load ({_mega(pin_bound / PIN_FACTOR, 'N')})",
                    )
                )
    return out
