"""Peak accuracy of a run against a reference run (LSODA at rtol 1e-10): every peak of the
peak table within 0.1 MPa (pressures) or 0.5 % of the largest peak of its kind (forces,
moments)."""

from __future__ import annotations

PRESSURE_TOL = 0.1e6  # [Pa]
RELATIVE_TOL = 0.005  # of the largest |peak| of the same quantity


def _quantity(channel: str) -> str:
    return channel.rsplit(".", 1)[-1]


def peak_errors(peaks, ref) -> tuple[float, float, str]:
    """(largest pressure-peak error [Pa], largest relative error of the other peaks [-], the
    channel of the latter) between two peak tables of the same run."""
    refs = {(c, k): v for c, k, v in zip(ref.channel, ref.kind, ref.value, strict=True)}
    scale: dict[str, float] = {}
    for c, v in zip(ref.channel, ref.value, strict=True):
        q = _quantity(c)
        scale[q] = max(scale.get(q, 0.0), abs(float(v)))
    dp, rel, worst = 0.0, 0.0, ""
    for c, k, v in zip(peaks.channel, peaks.kind, peaks.value, strict=True):
        r = refs.get((c, k))
        if r is None:
            continue
        err = abs(float(v) - float(r))
        if "pressure" in c:
            dp = max(dp, err)
        elif scale[_quantity(c)] > 0.0 and err / scale[_quantity(c)] > rel:
            rel, worst = err / scale[_quantity(c)], c
    return dp, rel, worst


def verdict(dp: float, rel: float) -> str:
    ok = dp <= PRESSURE_TOL and rel <= RELATIVE_TOL
    return "within" if ok else "OUTSIDE"


def describe(peaks, ref, ref_rtol: str = "1e-10") -> str:
    dp, rel, worst = peak_errors(peaks, ref)
    return (
        f"pressure peaks within {dp / 1e6:.4f} MPa, other peaks within {100 * rel:.3f} % "
        f"({worst or '-'}) of the rtol {ref_rtol} reference: {verdict(dp, rel)} 0.1 MPa / 0.5 %"
    )
