"""Energy drift of free spring-loaded motion over 5 s for each test machine and tolerance.

Prints figures for docs/validation.md; asserts nothing. Uses the energy check of the tests.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.conftest import MACHINES, numeric_model  # noqa: E402
from tests.unit.test_dynamics import spring_energy_drift  # noqa: E402


def main() -> None:
    for name in MACHINES:
        model = numeric_model(name)
        for rtol in (1e-6, 1e-8, 1e-10):
            drift, peak = spring_energy_drift(model, rtol=rtol)
            print(
                f"{name:10s} rtol {rtol:.0e}: drift {drift:.3e} J over 5 s, "
                f"kinetic peak {peak:.3e} J, relative {drift / peak:.1e}"
            )


if __name__ == "__main__":
    main()
