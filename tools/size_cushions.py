"""Print cushion groove areas for every cylinder of a machine file by the sizing rule of the
shipped machines: at the rod speed that the pump's full flow gives, the chamber exhausting into
the cushion needs ``factor`` × the drive pressure the pump can put across the piston at relief
(P_relief·A_in/A_out), so a pump-driven piston decelerates in the cushion. Orifice law of the
circuit ([W] eq 15) with the valve's discharge coefficient.

    python tools/size_cushions.py configs/machines/powerllel_loader.yaml [factor]
"""

from __future__ import annotations

import math
import sys

from loadcalc.config.loader import load_machine
from loadcalc.hydraulics.chamber import piston_area, rod_side_area


def main(path: str, factor: float = 1.2) -> None:
    machine = load_machine(path)
    hyd = machine.hydraulics
    q_pump, relief, rho = hyd.pump.flow_limit(), hyd.pump.relief_pressure, hyd.oil_density
    for name, cyl in machine.cylinders.items():
        fn = next(f for f in hyd.functions.values() if f.cylinder == name)
        a_p, a_r = piston_area(cyl.bore), rod_side_area(cyl.bore, cyl.rod_diameter)
        for end, a_in, a_out, cd in (("rod (extending)", a_p, a_r, fn.c2_out),
                                     ("piston (retracting)", a_r, a_p, fn.c1_out)):  # fmt: skip
            speed = q_pump / (cyl.count * a_in)
            dp = factor * relief * a_in / a_out
            area = speed * a_out / (cd * math.sqrt(2.0 * dp / rho))
            print(f"{name} {end}: {speed:.3f} m/s, Δp {dp / 1e6:.1f} MPa, groove {area:.3g} m²")


if __name__ == "__main__":
    main(sys.argv[1], *(float(a) for a in sys.argv[2:]))
