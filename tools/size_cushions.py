"""Print cushion groove areas for every cylinder of a machine file by the sizing rule of the
shipped machines: the cushion throttle closes progressively over the whole cushion (the
spear's taper, ``cushion_entry = cushion_length``) down to a groove that lets the piston reach
the end of stroke at no more than ``terminal_speed`` while the pump drives it at relief, i.e.
the groove passes A_out·v_t under the drive pressure P_relief·A_in/A_out (orifice law of the
circuit, [W] eq 15, with the valve's discharge coefficient). Also printed: the speed at full
pump flow, from which the cushion decelerates the piston.

    python tools/size_cushions.py configs/machines/powerllel_loader.yaml [terminal_speed]
"""

from __future__ import annotations

import math
import sys

from loadcalc.config.loader import load_machine
from loadcalc.physics.hydraulics.chamber import piston_area, rod_side_area


def main(path: str, terminal_speed: float = 0.02) -> None:
    machine = load_machine(path)
    hyd = machine.hydraulics
    q_pump, relief, rho = hyd.pump.flow_limit(), hyd.pump.relief_pressure, hyd.oil_density
    for name, cyl in machine.cylinders.items():
        fn = next(f for f in hyd.functions.values() if f.cylinder == name)
        a_p, a_r = piston_area(cyl.bore), rod_side_area(cyl.bore, cyl.rod_diameter)
        for end, a_in, a_out, cd in (
            ("rod (extending)", a_p, a_r, fn.c2_out),
            ("piston (retracting)", a_r, a_p, fn.c1_out),
        ):
            full = q_pump / (cyl.count * a_in)
            drive = relief * a_in / a_out
            area = terminal_speed * a_out / (cd * math.sqrt(2.0 * drive / rho))
            print(
                f"{name} {end}: full flow {full:.3f} m/s, drive {drive / 1e6:.1f} MPa, "
                f"groove {area:.3g} m² for {terminal_speed} m/s at the end"
            )


if __name__ == "__main__":
    main(sys.argv[1], *(float(a) for a in sys.argv[2:]))
