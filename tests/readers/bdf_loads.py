"""Read a Nastran file with pyNastran and print, as JSON, what a solver would take from it:
grids, the static loads of every load set (FORCE, MOMENT, GRAV, RFORCE), LOAD combinations,
subcases with their LOAD, CONM2 masses, SUPORT and PARAMs.

Run with an interpreter that has pyNastran (``make test`` builds ``.venv-decks`` for it;
pyNastran 1.4 needs numpy < 2, so it cannot share loadcalc's environment):
``python tests/readers/bdf_loads.py FILE [--bulk-only]``.
"""

import json
import sys

from pyNastran.bdf.bdf import read_bdf


def main(path: str, bulk_only: bool) -> dict:
    model = read_bdf(path, punch=bulk_only, xref=False, debug=None)
    out = {
        "cards": sorted(model.card_count),
        "grids": {nid: [float(v) for v in n.xyz] for nid, n in model.nodes.items()},
        "ps": {nid: str(n.ps or "") for nid, n in model.nodes.items()},
        "loads": {},
        "combinations": {},
        "subcases": {},
        "masses": {},
        "params": {k: p.values for k, p in model.params.items()},
        "suport": [
            [int(n), str(c)] for s in model.suport for n, c in zip(s.nodes, s.Cs, strict=True)
        ],
    }
    for sid, cards in model.loads.items():
        entry = out["loads"].setdefault(sid, {"force": [], "moment": [], "grav": [], "rforce": []})
        for c in cards:
            if c.type in ("FORCE", "MOMENT"):
                vec = [float(c.mag) * float(v) for v in c.xyz]
                entry[c.type.lower()].append([int(c.node), int(c.cid), vec])
            elif c.type == "GRAV":
                entry["grav"].append([int(c.cid), [float(c.scale) * float(v) for v in c.N]])
            elif c.type == "RFORCE":
                entry["rforce"].append(
                    {
                        "nid": int(c.nid),
                        "cid": int(c.cid),
                        "a": float(c.scale),
                        "r": [float(v) for v in c.r123],
                        "racc": float(c.racc),
                        "method": int(c.method),
                    }
                )
            else:
                raise SystemExit(f"unexpected load card {c.type}")
    for sid, cards in model.load_combinations.items():
        for c in cards:
            out["combinations"][sid] = {
                "scale": float(c.scale),
                "parts": [
                    [float(s), int(i)] for s, i in zip(c.scale_factors, c.load_ids, strict=True)
                ],
            }
    if not bulk_only:
        for k, sub in model.case_control_deck.subcases.items():
            if k == 0:
                continue
            out["subcases"][k] = {
                "load": int(sub.get_parameter("LOAD")[0]),
                "label": str(sub.get_parameter("LABEL")[0]) if "LABEL" in sub else "",
            }
        out["sol"] = int(model.sol)
    for eid, m in model.masses.items():
        inertia = [float(v) for v in m.I]
        out["masses"][eid] = {
            "nid": int(m.nid),
            "mass": float(m.mass),
            "offset": [float(v) for v in m.X],
            "I": inertia,
        }
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1], "--bulk-only" in sys.argv[2:])))
