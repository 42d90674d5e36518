"""The in-water against dry comparisons of docs/backhoe.md ("In water") and docs/water.md: the
backhoe dredge's [H] case 3 release (configs/runs/backhoe_case3_water.yaml) and case 1 dig in
a current (configs/runs/backhoe_case1_water.yaml), each run as shipped and with ``water=null``
(the same machine, pose and loads, dry).

    .venv/bin/python tools/water_cases.py [--figure PNG]

The runs are simulated in memory (loadcalc.api.simulate); it prints, and with ``--figure``
draws case 3's tip and stick-cylinder pressures wet and dry (docs/figures/
backhoe_case3_water.png); then the seabed cuts in sand and clay (configs/runs/backhoe_dig_*.yaml,
docs/cutting.md). Lengths in mm, forces in kN, pressures in MPa, as the docs print them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from loadcalc import api

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "configs" / "runs"
PINS = ("J1", "J2", "J3", "J4", "J6", "J7", "J8", "J9", "J10", "J11", "J12")
MEMBERS = ("stick", "bucket")


def _pair(name: str):
    wet = api.simulate(RUNS / name).result
    dry = api.simulate(RUNS / name, ("water=null",)).result
    assert np.array_equal(wet.histories.t, dry.histories.t), "the samples must be the same"
    return wet, dry


def _ringing(t, tip, t0: float, t1: float):
    """The tip's swing about its mean over [t0, t1) [mm], and its frequency [Hz] from the
    zero crossings of x − mean."""
    m = (t >= t0) & (t < t1)
    x = tip[m] - tip[m].mean(axis=0)
    amp = 0.5 * (x.max(axis=0) - x.min(axis=0)) * 1e3
    s = x[:, 0]
    up = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    freq = (len(up) - 1) / (t[m][up[-1]] - t[m][up[0]]) if len(up) >= 2 else float("nan")
    return amp, freq


def _pin_peak(result, pin: str) -> tuple[float, float]:
    """The pin's largest resultant [kN] and when [s]."""
    col = result.channels.column(f"joint.{pin}.resultant")
    i = int(np.argmax(col))
    return float(col[i]) / 1e3, float(result.channels.t[i])


def _water_peak(result, member: str) -> float:
    ch = result.channels
    f = np.hypot(ch.column(f"load.Fx_water_{member}"), ch.column(f"load.Fy_water_{member}"))
    return float(f.max()) / 1e3


def case3(figure: Path | None = None) -> None:
    wet, dry = _pair("backhoe_case3_water.yaml")
    if figure is not None:
        _figure(wet, dry, figure)
    t = wet.histories.t
    print("\n[H] case 3 in water (case 1's pose, valves closed): the tip's ringing after release")
    print("  window [s]   dry: x, y [mm], f [Hz]        wet: x, y [mm], f [Hz]")
    for t0, t1 in ((5.0, 7.0), (7.0, 10.0), (10.0, 15.0)):
        a_d, f_d = _ringing(t, dry.histories.tool_pos[:, 0, :], t0, t1)
        a_w, f_w = _ringing(t, wet.histories.tool_pos[:, 0, :], t0, t1)
        print(
            f"  {t0:4.0f}–{t1:<4.0f}  {a_d[0]:7.1f} {a_d[1]:7.1f} {f_d:6.3f}"
            f"      {a_w[0]:7.1f} {a_w[1]:7.1f} {f_w:6.3f}"
        )
    _loads(wet, dry)


def case1() -> None:
    wet, dry = _pair("backhoe_case1_water.yaml")
    tip_w, tip_d = wet.histories.tool_pos[:, 0, :], dry.histories.tool_pos[:, 0, :]
    d = (tip_w - tip_d) * 1e3
    print("\n[H] case 1 in a current (1.0 → 0.5 m/s): wet minus dry tip [mm]")
    for when in (2.5, 6.5, 12.0):
        i = int(np.argmin(np.abs(wet.histories.t - when)))
        print(f"  t = {when:4.1f} s   {d[i, 0]:7.1f} {d[i, 1]:7.1f}")
    _loads(wet, dry)


def _loads(wet, dry) -> None:
    print("  pin resultant peaks [kN] (at [s]): dry, wet, change")
    for pin in PINS:
        (a, ta), (b, tb) = _pin_peak(dry, pin), _pin_peak(wet, pin)
        print(f"    {pin:4s} {a:9.1f} ({ta:6.3f}) {b:9.1f} ({tb:6.3f}) {100 * (b / a - 1):+6.1f} %")
    for m in MEMBERS:
        print(f"  water on the {m}: peak resultant {_water_peak(wet, m):.1f} kN")
    for result, label in ((dry, "dry"), (wet, "wet")):
        h, names = result.histories, result.model.topology.cylinders
        low = ", ".join(
            f"{c} {min(h.pressure_piston[:, i].min(), h.pressure_rod[:, i].min()) / 1e6:.2f}"
            for i, c in enumerate(names)
        )
        print(f"  lowest chamber pressure [MPa], {label}: {low}")


def cuts() -> None:
    """The seabed cuts in sand and clay (configs/runs/backhoe_dig_*.yaml): the cut, the water's
    share of the pin loads, the chamber pressures."""
    for name in ("backhoe_dig_sand.yaml", "backhoe_dig_clay.yaml"):
        result = api.simulate(RUNS / name).result
        ch, h = result.channels, result.histories
        x = ch.column("tool.x")
        fh, fv = ch.column("seabed.f_h"), ch.column("seabed.f_v")
        i = int(np.argmax(fh))
        print(
            f"\n{name}: edge travel {np.ptp(x):.2f} m, cut volume "
            f"{ch.column('seabed.cut_volume')[-1]:.2f} m³"
        )
        print(
            f"  F_h max {fh[i] / 1e3:.1f} kN at {ch.t[i]:.3f} s (h_i "
            f"{ch.column('seabed.cut_depth')[i]:.3f} m, α "
            f"{np.degrees(ch.column('seabed.blade_angle')[i]):.1f}°, β "
            f"{np.degrees(ch.column('seabed.shear_angle')[i]):.1f}°), F_v "
            f"{fv.min() / 1e3:.1f} … {fv.max() / 1e3:.1f} kN"
        )
        for pin in ("J1", "J2", "J3", "J9", "J11"):
            col = ch.column(f"joint.{pin}.resultant")
            k = int(np.argmax(col))
            water = sum(
                np.hypot(ch.column(f"load.Fx_water_{m}")[k], ch.column(f"load.Fy_water_{m}")[k])
                for m in MEMBERS
            )
            print(
                f"  {pin}: peak {col[k] / 1e3:.1f} kN at {ch.t[k]:.3f} s "
                f"({result.labels.mechanism[k]}); water on stick + bucket then "
                f"{water / 1e3:.1f} kN, cut {np.hypot(fh[k], fv[k]) / 1e3:.1f} kN"
            )
        for m in MEMBERS:
            print(f"  water on the {m}: peak resultant {_water_peak(result, m):.1f} kN")
        for k, c in enumerate(result.model.topology.cylinders):
            print(
                f"  {c}: piston {h.pressure_piston[:, k].min() / 1e6:.2f} … "
                f"{h.pressure_piston[:, k].max() / 1e6:.2f} MPa, rod "
                f"{h.pressure_rod[:, k].min() / 1e6:.2f} … "
                f"{h.pressure_rod[:, k].max() / 1e6:.2f} MPa"
            )


def _figure(wet, dry, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True, layout="constrained")
    t = wet.histories.t
    for result, label in ((dry, "dry"), (wet, "in water")):
        h = result.histories
        tip = h.tool_pos[:, 0, :]
        axes[0].plot(t, tip[:, 0], label=label)
        axes[1].plot(t, tip[:, 1], label=label)
        axes[2].plot(t, h.pressure_rod[:, 1] / 1e6, label=f"{label}, rod side")
        axes[2].plot(t, h.pressure_piston[:, 1] / 1e6, "--", label=f"{label}, piston side")
    axes[0].set_ylabel("tip x [m]")
    axes[1].set_ylabel("tip y [m]")
    axes[2].set_ylabel("stick cylinder [MPa]")
    axes[2].set_xlabel("time [s]")
    for a in axes:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("[H] case 3 at case 1's pose, valves closed: dry and in water", fontsize=10)
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figure", type=Path, help="write case 3's figure here (PNG)")
    args = parser.parse_args()
    case3(args.figure)
    case1()
    cuts()
