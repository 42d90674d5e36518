"""[H] case 4 on the dredge's turntable (docs/backhoe.md, "Case 4: across the working plane";
docs/swing.md): configs/runs/backhoe_case4_swing.yaml as shipped (10 t across the plane at the
tip, ramped on with every valve closed, removed at 5 s), the same with [H]'s 40 t, and [H] case
3b (configs/runs/backhoe_case3_hydraulic.yaml: 40 t in the plane) for the in-plane side.

    .venv/bin/python tools/swing_case.py [--figure PNG]

Simulated in memory (loadcalc.api.simulate); prints the numbers the docs quote and with
``--figure`` draws the tip across and in the plane and the swing lines' pressures
(docs/figures/backhoe_case4_swing.png). Lengths in mm, forces in kN, moments in kN·m,
pressures in MPa.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from loadcalc import api

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "configs" / "runs"
FULL = ("loads.tip_force.lateral=[0.0, 0.0, 392400.0, 392400.0, 0.0]",)


def _ring(t, x, t0, t1):
    """Half the peak-to-peak of x over [t0, t1) and the frequency of its mean crossings."""
    m = (t >= t0) & (t < t1)
    v = x[m] - x[m].mean()
    up = np.flatnonzero((v[:-1] < 0) & (v[1:] >= 0))
    f = (len(up) - 1) / (t[m][up[-1]] - t[m][up[0]]) if len(up) >= 2 else float("nan")
    return 0.5 * np.ptp(x[m]), f, float(x[m].mean())


def _report(label: str, res) -> None:
    ch, run = res.channels, res
    t = ch.t
    lat = ch.column("tool.lateral") * 1e3
    dx, dy = ch.column("tool.dx") * 1e3, ch.column("tool.dy") * 1e3
    pa, pb = ch.column("swing.pressure_a") / 1e6, ch.column("swing.pressure_b") / 1e6
    held = (t > 4.0) & (t < 5.0)
    print(f"\n{label}")
    print(f"  yaw inertia J {ch.column('swing.yaw_inertia')[0]:.4g} kg·m²")
    print(
        f"  tip across the plane: largest {lat.max():.1f} mm at {t[np.argmax(lat)]:.2f} s; "
        f"held 4–5 s {lat[held].mean():.1f} mm; in the plane |dx|, |dy| ≤ "
        f"{np.abs(dx).max():.2f}, {np.abs(dy).max():.2f} mm"
    )
    for t0, t1 in ((5.0, 7.0), (7.0, 10.0), (10.0, 15.0)):
        amp, f, mean = _ring(t, lat, t0, t1)
        print(f"  after the release {t0:g}–{t1:g} s: ±{amp:.1f} mm about {mean:.1f} mm, {f:.3f} Hz")
    print(
        f"  lines A, B: {pa.min():.2f}…{pa.max():.2f}, {pb.min():.2f}…{pb.max():.2f} MPa; "
        f"make-up (≤ 0) {np.mean((pa <= 0) | (pb <= 0)) * 100:.1f} % of samples, relief "
        f"{np.mean((pa >= 31.4) | (pb >= 31.4)) * 100:.1f} %"
    )
    tq = ch.column("swing.torque") / 1e3
    angle = ch.column("swing.angle") * 1e3
    print(
        f"  swing torque {tq.min():.0f}…{tq.max():.0f} kN·m; angle "
        f"{angle.min():.2f}…{angle.max():.2f} mrad"
    )
    for j in ("J1", "J2", "J3"):
        fs, mx, my = (ch.column(f"lateral.{j}.{a}") for a in ("fs", "mx", "my"))
        print(
            f"  {j}: held F_s {fs[held].mean() / 1e3:.1f} kN, M_x {mx[held].mean() / 1e3:.0f}, "
            f"M_y {my[held].mean() / 1e3:.0f} kN·m; largest |F_s| {np.abs(fs).max() / 1e3:.1f} kN, "
            f"|M_x| {np.abs(mx).max() / 1e3:.0f}, |M_y| {np.abs(my).max() / 1e3:.0f} kN·m"
        )
    del run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", type=Path, default=None)
    args = ap.parse_args()
    case4 = api.simulate(RUNS / "backhoe_case4_swing.yaml").result
    machine = case4.model.machine
    motor = machine.swing.motor
    k = motor.stiffness(machine.hydraulics.bulk_modulus)
    j = case4.channels.column("swing.yaw_inertia")[0]
    x_tip = case4.channels.column("tool.x")[0] - machine.swing.axis_x
    print(
        f"K = β·D²·(1/V_A + 1/V_B) = {k:.4g} N·m/rad; at the tip K/r² = {k / x_tip**2:.4g} N/m "
        f"(r = {x_tip:.3f} m); f = √(K/J)/2π = {np.sqrt(k / j) / 2 / np.pi:.3f} Hz; "
        f"static 10 t: {98100.0 * x_tip**2 / k * 1e3:.1f} mm; torque at relief "
        f"{motor.displacement * motor.port_relief_pressure / 1e6:.3f} MN·m"
    )
    _report("case 4, 10 t across the plane (as shipped)", case4)
    full = api.simulate(RUNS / "backhoe_case4_swing.yaml", FULL).result
    _report("case 4 with [H]'s 40 t across the plane", full)
    case3 = api.simulate(RUNS / "backhoe_case3_hydraulic.yaml").result
    t = case3.channels.t
    dx, dy = case3.channels.column("tool.dx") * 1e3, case3.channels.column("tool.dy") * 1e3
    print("\ncase 3b, 40 t in the plane: tip after the release")
    for t0, t1 in ((5.0, 7.0), (7.0, 10.0)):
        print(
            f"  {t0:g}–{t1:g} s: x ±{_ring(t, dx, t0, t1)[0]:.1f} mm, "
            f"y ±{_ring(t, dy, t0, t1)[0]:.1f} mm"
        )
    if args.figure is not None:
        _figure(args.figure, case4, full)


def _figure(path: Path, case4, full) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for col, (res, title) in enumerate(((case4, "10 t across the plane"), (full, "40 t ([H]'s)"))):
        ch = res.channels
        ax = axes[0, col]
        if col == 0:
            ax.plot(ch.t, ch.column("tool.lateral") * 1e3, label="across the plane (lateral)")
            ax.plot(ch.t, ch.column("tool.dx") * 1e3, label="in the plane, x")
            ax.plot(ch.t, ch.column("tool.dy") * 1e3, label="in the plane, y")
            ax.set_title(f"tooth tip, {title}")
            ax.set_ylabel("displacement [mm]")
        else:  # the drive slips at its reliefs: the plane turns through half a circle
            ax.plot(ch.t, np.degrees(ch.column("swing.angle")), label="slew angle")
            ax.set_title(f"the slew, {title}: the lines at relief")
            ax.set_ylabel("slew angle [deg]")
        ax.legend(fontsize=8)
        ax = axes[1, col]
        ax.plot(ch.t, ch.column("swing.pressure_a") / 1e6, label="line A")
        ax.plot(ch.t, ch.column("swing.pressure_b") / 1e6, label="line B")
        ax.axhline(31.4, color="0.5", ls=":", lw=1, label="relief")
        ax.set_ylabel("swing line pressure [MPa]")
        ax.set_xlabel("t [s]")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
