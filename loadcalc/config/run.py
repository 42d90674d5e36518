"""Run file: what to simulate and how. Paths are relative to the run file; after loading, the
referenced files are inlined, so a resolved run is one self-contained document."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, PositiveFloat, model_validator

from loadcalc.config.machine import Machine
from loadcalc.config.operator import Operator
from loadcalc.config.soil import Soil
from loadcalc.config.strict import Strict


class Solver(Strict):
    """Time integration: the compiled NDF integrator, or one of scipy.integrate.solve_ivp's."""

    method: Literal["NDF", "LSODA", "BDF", "Radau", "RK45", "DOP853"] = Field(
        default="NDF",
        description="integrator: NDF, the compiled variable-order NDF/BDF of loadcalc "
        "(docs/solver.md); the others are scipy's, for reference",
    )
    rtol: PositiveFloat = Field(default=1e-6, description="relative tolerance [-]")
    atol_length: PositiveFloat = Field(default=1e-8, description="absolute tol., lengths [m]")
    atol_velocity: PositiveFloat = Field(default=1e-6, description="absolute tol., rates [m/s]")
    atol_pressure: PositiveFloat = Field(default=100.0, description="absolute tol., pressures [Pa]")
    max_step: PositiveFloat = Field(default=0.01, description="largest step [s]")
    max_order: int = Field(
        default=2,
        ge=1,
        le=5,
        description="highest order of the NDF integrator [-]: orders 1-2 are A-stable, so a "
        "lightly damped hydraulic mode is not amplified (orders 3-5 can be, docs/solver.md)",
    )


class Dig(Strict):
    """The pile and the phase triggers of a dig cycle ([W] §2.3)."""

    pile_distance: float = Field(
        ge=0.0, description="horizontal gap from the cutting edge to the pile toe at t = 0 [m]"
    )
    critical_speed: PositiveFloat = Field(
        default=0.5, description="Phase 1 → 2 when the forward speed falls to this [m/s]"
    )
    rake_limit_deg: float | None = Field(
        default=None,
        gt=0.0,
        lt=90.0,
        description="Phase 2 → 3 when the rake ρ drops below this [deg]; default max(θ − δ, "
        "10°), the lowest rake of the wedge factors (docs/dig_cycle.md)",
    )
    mobilisation_speed: PositiveFloat = Field(
        default=0.05,
        description="edge advance into the pile at which the soil loads are fully mobilised "
        "(they ramp from zero at rest) [m/s]",
    )
    wedge_transfer_time: float = Field(
        default=0.3,
        ge=0.0,
        description="the last soil wedge joins the payload over this time after filling [s] "
        "(0: at once, as [W])",
    )
    settle_time: float = Field(
        default=0.5, ge=0.0, description="levers closed after full roll, then the run ends [s]"
    )


class Limits(Strict):
    """Resource bounds checked before anything is allocated or integrated (docs/errors.md);
    raise one here to run beyond it on purpose."""

    max_samples: int = Field(
        default=2_000_000,
        gt=0,
        description="output samples of a run, duration / output_interval + 1 [-] (about 2 kB "
        "each in memory)",
    )
    max_duration: PositiveFloat = Field(default=3600.0, description="longest run [s]")
    min_step: PositiveFloat = Field(
        default=1.0e-6, description="smallest solver.max_step allowed [s]"
    )


class Run(Strict):
    """A resolved run: machine and operator inlined."""

    machine: Machine
    operator: Operator
    duration: PositiveFloat = Field(
        description="simulated time [s]; for a dig cycle the longest it may take"
    )
    initial_pose: dict[str, PositiveFloat] = Field(description="cylinder lengths at t = 0 [m]")
    initial_rod_pressure: float = Field(
        default=1.0e6,
        ge=0.0,
        description="pressure of the chamber not carrying the load at t = 0 [Pa]; the other "
        "chamber's follows from static equilibrium",
    )
    output_interval: PositiveFloat = Field(
        default=0.002, description="spacing of the written time histories [s]"
    )
    solver: Solver = Field(default_factory=Solver, description="time integration")
    soil: Soil | None = Field(default=None, description="the pile's soil (a dig cycle)")
    dig: Dig | None = Field(default=None, description="pile and phase triggers (a dig cycle)")
    output_dir: str = Field(default="out", description="where results go (relative to run file)")
    limits: Limits = Field(default_factory=Limits, description="resource bounds (docs/errors.md)")

    @model_validator(mode="after")
    def _within_limits(self) -> Run:
        lim, problems = self.limits, []
        if self.duration > lim.max_duration:
            problems.append(
                f"duration: {self.duration:g} s is longer than limits.max_duration "
                f"({lim.max_duration:g} s; raise it to run longer)"
            )
        if self.output_interval > self.duration:
            problems.append(
                f"output_interval: {self.output_interval:g} s is longer than the run "
                f"({self.duration:g} s): one sample, every peak at t = 0"
            )
        samples = self.duration / self.output_interval + 1.0
        if samples > lim.max_samples:
            problems.append(
                f"output_interval: {samples:.3g} samples over {self.duration:g} s exceed "
                f"limits.max_samples ({lim.max_samples:,}; raise it, or the interval)"
            )
        if self.solver.max_step < lim.min_step:
            problems.append(
                f"solver.max_step: {self.solver.max_step:g} s is below limits.min_step "
                f"({lim.min_step:g} s): the run would take hours"
            )
        if problems:
            raise ValueError("; ".join(problems))
        return self
