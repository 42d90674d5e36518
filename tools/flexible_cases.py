"""The flexible-against-rigid comparisons of docs/backhoe.md and docs/flexible.md: [H] cases 1–3
of the backhoe dredge on configs/machines/backhoe_dredge_flexible.yaml against
configs/machines/backhoe_dredge.yaml (the tip path flexible minus rigid, case 3's ringing, the
cylinder forces), and the Table 1 dig cycle of the Powerllel loader with its flexible boom
(configs/runs/dig_table1_flexible.yaml) against the rigid one (the governing pin peaks, the
stop impacts, what the boom's bending does at the block).

    .venv/bin/python tools/flexible_cases.py [--dredge] [--loader]

Read-only: the runs are simulated in memory (loadcalc.api.simulate); it prints and writes
nothing. The first run of each flexible topology derives and compiles it (1.5–4 min).
Lengths in mm, forces in kN, as the docs print them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from loadcalc import api

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "configs" / "runs"
FLEXIBLE_DREDGE = "machine=../machines/backhoe_dredge_flexible.yaml"


def _simulate(path: Path, *assignments: str) -> api.Simulation:
    return api.simulate(path, assignments)


def _tip(result) -> np.ndarray:
    """(n, 2) the tool point P3 [m]."""
    return result.histories.tool_pos[:, 0, :]


def _cylinder_peaks(result) -> dict[str, float]:
    h, names = result.histories, result.model.topology.cylinders
    return {c: float(np.max(np.abs(h.force[:, i]))) for i, c in enumerate(names)}


def _at(t: np.ndarray, values: np.ndarray, when: float):
    return values[int(np.argmin(np.abs(t - when)))]


def dredge() -> None:
    cases = {
        "case 1 (dig)": ("backhoe_case1_dig.yaml", (0.0, 2.5, 6.5, 12.0)),
        "case 2 (scoop)": ("backhoe_case2_scoop.yaml", (0.0, 2.7, 6.7)),
        "case 3 (release, servos)": ("backhoe_case3_servo.yaml", (0.0, 5.0, 15.0)),
    }
    for title, (name, times) in cases.items():
        rigid = _simulate(RUNS / name).result
        flex = _simulate(RUNS / name, FLEXIBLE_DREDGE).result
        t = rigid.histories.t
        assert np.array_equal(t, flex.histories.t), "the output samples must be the same"
        diff = (_tip(flex) - _tip(rigid)) * 1e3
        print(f"\n[H] {title}: flexible minus rigid tip path [mm]")
        print("  t [s]  horizontal  vertical")
        for when in times:
            dx, dy = _at(t, diff, when)
            print(f"  {when:5.1f}  {dx:+10.1f}  {dy:+8.1f}")
        if name.startswith("backhoe_case3"):
            print("  peak to peak of the tip's vertical motion [mm]: flexible, rigid")
            for a, b in ((5.0, 7.0), (7.0, 10.0), (10.0, 15.0)):
                w = (t >= a) & (t <= b)
                pp = [float(np.ptp(_tip(r)[w, 1])) * 1e3 for r in (flex, rigid)]
                print(f"    {a:4.0f}–{b:.0f} s: {pp[0]:6.0f}  {pp[1]:6.0f}")
        for body, point in (("boom", "J2"), ("stick", "J3")):
            across = flex.channels.column(f"member.{body}.{point}.deflection_across")
            bend = 1e3 * _at(t, across, times[-1])
            print(f"  {body} at {point}: {bend:+.1f} mm across its chord")
        pr, pf = _cylinder_peaks(rigid), _cylinder_peaks(flex)
        change = ", ".join(f"{c} {100 * (pf[c] / pr[c] - 1):+.2f} %" for c in pr)
        print(f"  largest cylinder force, flexible against rigid: {change}")
        model = flex.model
        for body, member in model.members.items():
            print(f"  {body}: {member.reduced.n_q} elastic coordinates")


def loader() -> None:
    rigid = _simulate(RUNS / "dig_table1.yaml")
    flex = _simulate(RUNS / "dig_table1_flexible.yaml")
    a, b = (sim.peaks.set_index(["channel", "kind"]) for sim in (rigid, flex))
    rigid, flex = rigid.result, flex.result
    print("\nPowerllel dig cycle: flexible boom against rigid (peaks)")
    print(f"  {'channel':34s} {'rigid':>10s} {'flexible':>10s} {'change':>8s}  phase, mechanism")
    for (channel, kind), row in a.iterrows():
        if not (
            channel.endswith(".resultant")
            or channel.startswith("stop.")
            and channel.endswith(".force")
            or channel.startswith("cylinder.")
            and channel.endswith(".force")
        ):
            continue
        other = b.loc[(channel, kind)]
        r, f = float(row["value"]), float(other["value"])
        if r == 0.0:
            continue
        unit = 1e3
        print(
            f"  {channel + ' ' + kind:34s} {r / unit:10.1f} {f / unit:10.1f} "
            f"{100 * (f / r - 1):+7.1f} %  {other['phase']}, {other['mechanism']}"
        )
    geo = flex.model.stops["rollback"]
    k_block = flex.model.machine.stops["rollback"].stiffness * geo.radius**2
    member = flex.model.members["boom"]
    turn = member.point_turns["J12"]
    compliance = float(turn @ np.linalg.solve(member.reduced.stiffness, turn))
    print(
        f"  the block's rotational stiffness k·r² = {k_block:.3g} N·m/rad; the boom's at J12, "
        f"its root clamped and its pins free, 1/{compliance:.3g} = {1 / compliance:.3g} N·m/rad"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dredge", action="store_true", help="[H] cases 1–3 only")
    parser.add_argument("--loader", action="store_true", help="the loader's dig cycle only")
    args = parser.parse_args()
    both = not (args.dredge or args.loader)
    if args.loader or both:
        loader()
    if args.dredge or both:
        dredge()


if __name__ == "__main__":
    main()
