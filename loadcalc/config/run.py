"""Run file: what to simulate and how. Paths are relative to the run file; after loading, the
referenced files are inlined, so a resolved run is one self-contained document."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, PositiveFloat, model_validator

from loadcalc.config.machine import Machine
from loadcalc.config.operator import Operator
from loadcalc.config.seabed import Seabed
from loadcalc.config.soil import Soil
from loadcalc.config.strict import Strict, field_problems
from loadcalc.config.water import Water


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


class PrescribedLoad(Strict):
    """A time-varying force and moment at a named point of a body ([H] cases 1–3: the digging
    force on the bucket tip), interpolated linearly between the breakpoints like a lever and
    held at the end values outside them. In the ground frame, or in the body's own frame (it
    turns with the body). Included in the static equilibrium at t = 0."""

    body: str = Field(description="the body the load acts on (a body of the machine)")
    point: str = Field(description="where the force acts: a point of that body")
    frame: Literal["ground", "body"] = Field(
        default="ground", description="frame of fx, fy: ground (x forward, y up) or the body's"
    )
    time: tuple[float, ...] = Field(description="breakpoint times, increasing [s]")
    fx: tuple[float, ...] | None = Field(default=None, description="force, x component [N]")
    fy: tuple[float, ...] | None = Field(default=None, description="force, y component [N]")
    mz: tuple[float, ...] | None = Field(
        default=None, description="moment on the body, counter-clockwise [N·m]"
    )
    lateral: tuple[float, ...] | None = Field(
        default=None,
        description="force across the working plane at the point, positive to the left of an "
        "operator looking forward (the way a positive slew moves the tip), turning with the "
        "turntable [N]; a run that swings only (docs/swing.md)",
    )

    @model_validator(mode="after")
    def _table(self) -> PrescribedLoad:
        n = len(self.time)
        if n < 1:
            raise ValueError("time: needs one breakpoint at least")
        if any(b <= a for a, b in zip(self.time, self.time[1:], strict=False)):
            raise ValueError("time must increase")
        if all(v is None for v in (self.fx, self.fy, self.mz, self.lateral)):
            raise ValueError("give fx, fy, mz or lateral (a table of values at the breakpoints)")
        for name in ("fx", "fy", "mz", "lateral"):
            values = getattr(self, name)
            if values is not None and len(values) != n:
                raise ValueError(f"{name}: {len(values)} values for {n} breakpoints of time")
        return self

    def table(self, name: str) -> tuple[float, ...]:
        """The values of component ``name`` at the breakpoints (zeros if not given)."""
        values = getattr(self, name)
        return values if values is not None else (0.0,) * len(self.time)


WATER_PREFIX = "water_"  # a hydrodynamic member's load channels: Fx_water_<member>, ...

BYTES_PER_SAMPLE = 2048  # a run's histories and channels per output sample, about (in memory)


def physical_memory() -> float:
    """This machine's physical memory [bytes] (inf where the system does not say)."""
    import os

    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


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
    max_rhs_calls: int = Field(
        default=20_000_000,
        gt=0,
        description="right-hand-side evaluations of one run before it ends as making no "
        "progress [-] (a Table 1 dig cycle takes about 9,000; 20 million take about 7 "
        "minutes at its pace)",
    )
    max_wall_time: PositiveFloat = Field(
        default=600.0,
        description="wall-clock bound of one run's integration by a scipy method [s]; a run "
        "whose pace after a tenth of it would take ten times longer ends then",
    )


class Run(Strict):
    """A resolved run: machine and operator inlined."""

    description: str = Field(default="", description="free text")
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
    loads: dict[str, PrescribedLoad] = Field(
        default_factory=dict,
        description="prescribed external loads by name (channels Fx_<name>, Fy_<name>, "
        "Mz_<name>; docs/loads.md)",
    )
    water: Water | None = Field(
        default=None,
        description="the water the machine works in: its hydrodynamic members feel it "
        "(docs/water.md); none: dry",
    )
    seabed: Seabed | None = Field(
        default=None,
        description="the seabed the tool's cutting edge cuts (docs/cutting.md); none: no cut",
    )
    swing: bool = Field(
        default=False,
        description="true: the working plane slews on the machine's turntable, driven by its "
        "swing motor (machine `swing:`, docs/swing.md); false: the swing brake holds it",
    )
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
        too_long = self.duration > lim.max_duration  # the sample counts follow from it
        if samples > lim.max_samples and not too_long:
            problems.append(
                f"output_interval: {samples:.3g} samples over {self.duration:g} s exceed "
                f"limits.max_samples ({lim.max_samples:,}; raise it, or the interval)"
            )
        servo = self.operator.servo
        servo_samples = self.duration / servo.sample_interval + 1.0 if servo else 0.0
        if servo_samples > lim.max_samples and not too_long:
            problems.append(
                f"operator.servo.sample_interval: {servo.sample_interval:g} s makes "
                f"{servo_samples:.3g} reference samples over "
                f"{self.duration:g} s, more than limits.max_samples ({lim.max_samples:,})"
            )
        need = samples * BYTES_PER_SAMPLE
        if samples <= lim.max_samples and not too_long and need > 0.5 * physical_memory():
            problems.append(
                f"output_interval: {samples:.3g} samples need about {need / 2**30:.3g} GiB, "
                f"more than half of this machine's {physical_memory() / 2**30:.3g} GiB"
            )
        if self.solver.max_step < lim.min_step:
            problems.append(
                f"solver.max_step: {self.solver.max_step:g} s is below limits.min_step "
                f"({lim.min_step:g} s): the run would take hours"
            )
        for name, load in self.loads.items():
            body = self.machine.bodies.get(load.body)
            if not name.isidentifier():
                problems.append(f"loads.{name}: a load's name must be an identifier")
            elif body is None:
                problems.append(
                    f"loads.{name}.body: '{load.body}' is not a body of the machine "
                    f"({', '.join(self.machine.bodies)})"
                )
            elif load.point not in body.points:
                problems.append(
                    f"loads.{name}.point: '{load.point}' is not a point of {load.body} "
                    f"({', '.join(body.points)})"
                )
        if self.water is not None and not self.machine.hydrodynamics:
            problems.append(
                "water: the machine has no hydrodynamics members to feel it (machine file, "
                "docs/water.md)"
            )
        if self.seabed is not None:
            if self.machine.tool is None:
                problems.append("seabed: the machine has no tool (its cutting edge cuts the bed)")
            if self.seabed.material == "sand" and self.water is None:
                problems.append(
                    "seabed.material: sand is cut water-saturated: the run needs its water "
                    "(water.level, the depth that sets the cavitation pressure)"
                )
            if self.soil is not None:
                problems.append("seabed: a run cuts a seabed or a loader's pile, not both")
        for name, member in self.water_members().items():
            body = self.machine.bodies.get(member.body)
            if body is not None and body.flexible is not None:
                problems.append(
                    f"machine.hydrodynamics.{name.removeprefix(WATER_PREFIX)}.body: "
                    f"'{member.body}' is flexible: water loads act on rigid bodies only "
                    "(docs/water.md)"
                )
        problems += self._swing_problems()
        for name in self.loads:
            if name.startswith(WATER_PREFIX) and self.water is not None:
                problems.append(f"loads.{name}: names starting '{WATER_PREFIX}' are the water's")
        if problems:
            raise field_problems(problems)
        return self

    def _swing_problems(self) -> list[str]:
        """What a run that swings (or carries a lateral load) lacks."""
        problems = [
            f"loads.{name}.lateral: a load across the working plane needs a run that swings "
            "(swing: true); with the swing braked the planar model has nothing to carry it"
            for name, load in self.loads.items()
            if load.lateral is not None and not self.swing
        ]
        if not self.swing:
            return problems
        machine = self.machine
        if machine.swing is None:
            return [*problems, "swing: the machine has no swing section (turntable and drive)"]
        for name, body in machine.bodies.items():
            if body.out_of_plane_inertia is None:
                problems.append(
                    f"machine.bodies.{name}.out_of_plane_inertia: missing; a run that swings "
                    "needs every body's (I_xx, I_yy, I_xy) for its yaw inertia"
                )
            if body.flexible is not None:
                problems.append(
                    f"machine.bodies.{name}.flexible: a run that swings takes a rigid machine "
                    "(docs/swing.md)"
                )
        if self.water is not None:
            problems.append(
                "water: a run that swings is dry: the water's loads across the working plane "
                "are not modelled (docs/swing.md)"
            )
        if self.operator.servo is not None:
            problems.append("swing: a servo operator drives the cylinders only; use levers")
        return problems

    def load_points(self) -> tuple[tuple[str, str, str], ...]:
        """(name, body, point) of every prescribed load and, in water, of every hydrodynamic
        member (water_<member> at its end_a, after the prescribed loads): what the model's
        topology needs."""
        points = tuple((n, ld.body, ld.point) for n, ld in self.loads.items())
        return points + tuple((name, m.body, m.end_a) for name, m in self.water_members().items())

    def water_members(self) -> dict:
        """The hydrodynamic members by their load name (water_<member>); empty when dry."""
        if self.water is None:
            return {}
        return {WATER_PREFIX + n: m for n, m in self.machine.hydrodynamics.items()}

    def wet_bodies(self) -> tuple[str, ...]:
        """The bodies carrying a hydrodynamic member of a run in water (file order, once)."""
        members = self.water_members().values()
        return tuple(b for b in self.machine.bodies if any(m.body == b for m in members))
