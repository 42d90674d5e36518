"""The mechanism classifier on synthetic channel histories whose answer is known by
construction: reliefs, a stall against a stop, stop channels of both stop models, end stops
and cushions, soil loading, payload transfer, valve reversals, static hold and motion."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from loadcalc.loads.channels import Channels
from loadcalc.loads.mechanism import (
    NO_SOIL_PHASE,
    ORDER,
    Limits,
    classify,
    machine_limits,
    reversed_lever,
    sample_mechanisms,
    sample_phases,
    stop_contact,
)
from tests.conftest import DATA

RELIEF, PUMP = 28.0e6, 24.8e6  # port and pump relief settings [Pa]
LIMITS = Limits(
    cylinders=("tilt",),
    functions=("tilt_valve",),
    length_min=np.array([1.0]),
    length_max=np.array([2.0]),
    cushion=np.array([0.05]),
    port_relief=np.array([RELIEF]),
    dead_band=np.array([0.0]),
    pump_relief=PUMP,
    stops=("bucket",),
    gravity=9.81,
)


def _channels(n: int, dt: float = 0.01, **cols) -> Channels:
    """One cylinder 'tilt' at mid stroke and at rest, the pump at standby, no stop contact, a
    bucket at rest; ``cols`` overrides any channel ({'cylinder.tilt.length': …})."""
    base = {
        "cylinder.tilt.length": 1.5,
        "cylinder.tilt.velocity": 0.0,
        "cylinder.tilt.pressure_piston": 5e6,
        "cylinder.tilt.pressure_rod": 1e6,
        "cylinder.tilt.force": 0.0,
        "hydraulics.supply_pressure": 2e6,
        "body.bucket.ax": 0.0,
        "body.bucket.ay": 0.0,
        "load.Mz_bucket": 0.0,
    }
    base.update({k.replace("__", "."): v for k, v in cols.items()})
    names = tuple(base)
    values = np.column_stack([np.broadcast_to(np.asarray(base[k], float), (n,)) for k in names])
    return Channels(np.arange(n) * dt, names, values)


def _labels(ch, throw=0.0, phase=NO_SOIL_PHASE, transfer=None, limits=LIMITS):
    n = ch.t.size
    throws = {"tilt": np.broadcast_to(np.asarray(throw, float), (n,)).copy()}
    phases = np.broadcast_to(np.asarray(phase, dtype=object), (n,))
    return list(sample_mechanisms(ch, limits, throws, phases, transfer))


def _parts(label: str) -> list[str]:
    return label.split(" + ")


def test_a_stall_at_pump_relief_against_the_stop_reads_as_relief_and_stop():
    """Tilt lever thrown to retract (rod fed), supply at the pump relief, rod chamber at
    supply, stop block loaded: 'pump relief tilt + stop bucket' — and in settle the soil
    channels, even if nonzero, are not a soil load. In filling the soil is listed after them."""
    stall = dict(
        hydraulics__supply_pressure=PUMP,
        cylinder__tilt__pressure_rod=PUMP - 0.1e6,
        load__Mz_bucket=-2.5e5,
        soil__f_h=8e4,
        soil__f_v=0.0,
        soil__moment=0.0,
    )
    ch = _channels(3, **stall)
    assert _labels(ch, throw=-0.8, phase="settle") == ["pump relief tilt + stop bucket"] * 3
    assert _labels(ch, throw=-0.8, phase="filling")[0] == (
        "pump relief tilt + stop bucket + soil loading"
    )


def test_pump_relief_needs_the_fed_chamber_at_supply_and_an_open_valve():
    """Not a stall: the supply at relief but the fed chamber 2.9 MPa below it (the function
    flows); the chamber at supply is not the one fed; the valve is closed (trapped oil)."""
    flowing = _channels(1, hydraulics__supply_pressure=PUMP, cylinder__tilt__pressure_rod=21.9e6)
    assert _labels(flowing, throw=-0.8) == ["static hold"]
    wrong_side = _channels(1, hydraulics__supply_pressure=PUMP, cylinder__tilt__pressure_rod=PUMP)
    assert _labels(wrong_side, throw=+0.8) == ["static hold"]
    trapped = _channels(1, hydraulics__supply_pressure=2e6, cylinder__tilt__pressure_rod=24.9e6)
    assert _labels(trapped, throw=0.0) == ["static hold"]
    below = _channels(1, hydraulics__supply_pressure=0.98 * PUMP, cylinder__tilt__pressure_rod=PUMP)
    assert _labels(below, throw=-0.8) == ["static hold"]  # supply 2 % under the relief
    dead = replace(LIMITS, dead_band=np.array([0.1]))  # the valve shut up to 10 % throw
    at = _channels(2, hydraulics__supply_pressure=PUMP, cylinder__tilt__pressure_piston=PUMP)
    assert _labels(at, throw=[0.05, 0.5], limits=dead) == ["static hold", "pump relief tilt"]


def test_the_stall_pressure_trapped_by_the_closing_valve_still_reads_as_pump_relief():
    """Stalled at the pump relief (rod fed at supply), then the lever closes: the supply drops
    to standby but the rod chamber keeps the relief pressure — still 'pump relief tilt' —
    until it falls below 90 % of the setting; compressed back above it later, with no new
    stall, it is not. A chamber never fed at relief does not count either."""
    supply = [PUMP, PUMP, 2e6, 2e6, 2e6, 2e6, 2e6]
    p_rod = [PUMP, PUMP, 24.9e6, 22.5e6, 22.0e6, 24.9e6, 24.9e6]  # 90 %: 22.32 MPa
    throw = [-0.8, -0.8, 0.0, 0.0, 0.0, 0.0, 0.0]
    ch = _channels(
        7, dt=1.0, hydraulics__supply_pressure=supply, cylinder__tilt__pressure_rod=p_rod
    )
    got = ["pump relief tilt" in _parts(x) for x in _labels(ch, throw=throw)]
    assert got == [True, True, True, True, False, False, False]
    piston = _channels(
        7, dt=1.0, hydraulics__supply_pressure=supply, cylinder__tilt__pressure_piston=p_rod
    )
    assert not any("pump relief tilt" in x for x in _labels(piston, throw=throw))


def test_port_relief_within_one_percent_names_cylinder_and_port():
    p = np.array([0.98, 0.991, 1.0, 1.05]) * RELIEF
    assert _labels(_channels(4, cylinder__tilt__pressure_piston=p)) == [
        "static hold",
        "relief tilt piston port",
        "relief tilt piston port",
        "relief tilt piston port",
    ]
    both = _channels(1, cylinder__tilt__pressure_rod=RELIEF, load__Mz_bucket=1e5)
    assert _labels(both) == ["relief tilt rod port + stop bucket"]


@pytest.mark.parametrize("channel", ["stop.bucket.force", "load.Fn_bucket", "load.Mz_bucket"])
def test_stop_contact_is_a_nonzero_channel_of_either_stop_model(channel):
    """The pad force of the stop blocks (N, ≥ 0) and the older couple (N·m) both work."""
    n = 4
    values = np.array([0.0, 1e-3, 3e5, 0.0])
    names = ("hydraulics.supply_pressure", channel)
    ch = Channels(np.arange(n) * 0.01, names, np.column_stack([np.zeros(n), values]))
    assert stop_contact(ch, "bucket").tolist() == [False, True, True, False]
    assert not stop_contact(ch, "dump").any()  # a stop without a channel never touches


def test_the_pad_force_is_preferred_over_the_couple():
    names = ("stop.bucket.force", "load.Mz_bucket")
    ch = Channels(np.arange(2.0), names, np.array([[0.0, 5.0], [7.0, 0.0]]))
    assert stop_contact(ch, "bucket").tolist() == [False, True]


def test_end_stops_and_cushions_name_cylinder_and_end():
    length = [2.0002, 1.99995, 1.97, 1.97, 1.97, 0.999, 1.02, 1.02, 1.5, 1.02]
    speed = [0.0, 0.0, 0.1, -0.1, 0.0005, 0.0, -0.2, 0.2, -0.2, -0.0005]
    ch = _channels(10, cylinder__tilt__length=length, cylinder__tilt__velocity=speed)
    got = [_parts(x)[0] for x in _labels(ch, throw=0.3)]
    assert got == [
        "end stop tilt extended",  # beyond length_max
        "end stop tilt extended",  # within 0.1 mm of it
        "cushion tilt extended",  # 30 mm from the end (cushion 50 mm), moving towards it
        "motion",  # moving away from it
        "static hold",  # creeping slower than 1 mm/s: not a cushion
        "end stop tilt retracted",
        "cushion tilt retracted",
        "motion",
        "motion",  # mid stroke
        "static hold",  # creeping towards the retracted end
    ]
    no_cushion = replace(LIMITS, cushion=np.array([0.0]))
    assert _labels(ch, throw=0.3, limits=no_cushion)[2] == "motion"


def test_soil_loading_only_with_mobilised_loads_in_crowding_or_filling():
    f_h = np.array([0.0, 5e4, 5e4, 5e4, 5e4])
    phase = np.array(["crowding", "crowding", "filling", "rollback", "settle"], dtype=object)
    ch = _channels(5, soil__f_h=f_h, soil__f_v=0.0, soil__moment=0.0)
    assert _labels(ch, phase=phase) == ["static hold"] + ["soil loading"] * 2 + ["static hold"] * 2


def test_payload_transfer_covers_the_interval_after_filling():
    ch = _channels(8, dt=0.1)  # t = 0 … 0.7 s
    got = _labels(ch, transfer=(0.15, 0.45))
    assert got == ["static hold"] * 2 + ["payload transfer"] * 3 + ["static hold"] * 3


def test_a_valve_reversal_lasts_the_window_after_the_lever_closes():
    """Full throw ramped to closed over 0.1 s: open (≥ 0.2) up to the sample at 0.980 s,
    closed (≤ 0.02) from the sample at 1.000 s; the reversal holds from there until the last
    open sample is 0.3 s old (1.28 s)."""
    t = np.round(np.arange(0.0, 2.0, 0.002), 6)
    throw = np.clip((1.0005 - t) / 0.1, 0.0, 1.0)
    got = reversed_lever(t, throw, 0.3)
    on = t[got]
    assert on.min() == pytest.approx(1.0) and 1.278 - 1e-9 <= on.max() <= 1.28 + 1e-9
    assert np.all(got == ((t >= on.min()) & (t <= on.max())))  # one unbroken interval
    labels = sample_mechanisms(
        _channels(t.size, dt=0.002), LIMITS, {"tilt": throw}, np.full(t.size, NO_SOIL_PHASE)
    )
    assert labels[np.searchsorted(t, 1.1)] == "valve reversal tilt_valve"  # the function's name
    assert labels[np.searchsorted(t, 1.5)] == "static hold"


def test_sign_changes_count_slow_closures_and_dither_do_not():
    t = np.round(np.arange(0.0, 3.0, 0.01), 6)
    flip = np.where(t < 1.0, 0.5, -0.5)  # + half throw to − half throw at 1 s
    assert reversed_lever(t, flip)[(t >= 1.0) & (t <= 1.28)].all()
    assert not reversed_lever(t, flip)[(t < 1.0) | (t > 1.30)].any()
    slow = np.clip((2.8 - t) / 2.5, 0.0, 1.0)  # 20 % → 2 % throw in 0.45 s: a gentle closure
    assert not reversed_lever(t, slow).any()
    dither = 0.1 * np.sign(np.sin(40.0 * t))  # ±10 % of full throw, never open
    assert not reversed_lever(t, dither).any()
    opening = np.clip(t - 1.0, 0.0, 1.0)  # closed → open is no reversal
    assert not reversed_lever(t, opening).any()


def test_static_hold_and_motion_only_when_nothing_else_acts():
    ax = np.array([0.0, 0.3, 2.0, 0.0, 0.0])
    speed = np.array([0.0, 0.004, 0.0, 0.05, 0.0])
    stop = np.array([0.0, 0.0, 0.0, 0.0, 1e5])
    ch = _channels(5, body__bucket__ax=ax, cylinder__tilt__velocity=speed, load__Mz_bucket=stop)
    assert _labels(ch) == ["static hold", "static hold", "motion", "motion", "stop bucket"]


def test_every_label_lists_its_mechanisms_in_the_documented_order():
    """All mechanisms at once: the label lists them in ORDER, each once."""
    ch = _channels(
        1,
        cylinder__tilt__pressure_piston=PUMP,
        cylinder__tilt__pressure_rod=RELIEF,
        hydraulics__supply_pressure=PUMP,
        load__Mz_bucket=1e5,
        cylinder__tilt__length=1.02,
        cylinder__tilt__velocity=-0.1,
        soil__f_h=1e4,
        soil__f_v=0.0,
        soil__moment=0.0,
    )
    n = 40
    ch = Channels(np.arange(n) * 0.01, ch.names, np.repeat(ch.values, n, axis=0))
    throw = np.where(np.arange(n) < 20, 0.5, -0.5)
    label = sample_mechanisms(ch, LIMITS, {"tilt": throw}, np.full(n, "filling"), (0.0, 1.0))[-1]
    assert _parts(label) == [
        "relief tilt rod port",
        "pump relief tilt",
        "stop bucket",
        "cushion tilt retracted",
        "soil loading",
        "payload transfer",
        "valve reversal tilt_valve",
    ]
    groups = [
        next(g for g in sorted(ORDER, key=len, reverse=True) if p.startswith(g))
        for p in _parts(label)
    ]
    assert groups == sorted(groups, key=ORDER.index)


def test_phases_from_codes_or_the_lever_cycle():
    names = ("approach", "crowding", "filling", "rollback", "settle")
    got = sample_phases(4, np.array([1.0, 2.0, 3.0, 4.0]), names)
    assert got.tolist() == ["crowding", "filling", "rollback", "settle"]
    assert sample_phases(2).tolist() == [NO_SOIL_PHASE] * 2


def test_classify_takes_the_transfer_from_the_end_of_filling():
    names = ("approach", "crowding", "filling", "rollback", "settle")
    t = np.round(np.arange(0.0, 1.0, 0.05), 6)
    codes = np.where(t < 0.4, 2, 3).astype(float)
    soil = SimpleNamespace(
        values={"phase": codes},
        phase_names=names,
        transitions=(SimpleNamespace(time=0.4, from_phase=2, to_phase=3),),
    )
    machine = SimpleNamespace(
        hydraulics=None, cylinders={}, stops={}, gravity=9.81
    )  # a linkage without cylinders: only the phases and the transfer window matter
    soil_load = np.where(t < 0.4, 1e4, 0.0)
    ch = Channels(
        t,
        ("hydraulics.supply_pressure", "soil.f_h"),
        np.column_stack([np.full(t.size, 2e6), soil_load]),
    )
    labels = classify(machine, ch, {}, soil, wedge_transfer_time=0.275)
    assert labels.phase.tolist() == ["filling"] * 8 + ["rollback"] * 12
    expect = ["soil loading"] * 8 + ["payload transfer"] * 6 + ["static hold"] * 6
    assert labels.mechanism.tolist() == expect


def test_machine_limits_read_the_machine_file():
    from loadcalc.config.loader import load_machine

    lim = machine_limits(load_machine(DATA / "pendulum_hydraulic.yaml"))
    assert lim.cylinders == ("lift",) and lim.functions == ("lift",)
    assert lim.length_min.tolist() == [0.95] and lim.length_max.tolist() == [1.60]
    assert lim.port_relief.tolist() == [28.0e6] and lim.pump_relief == 24.8e6
    assert lim.dead_band.tolist() == [0.0] and lim.stops == ()


def test_a_chamber_in_its_cushion_is_not_at_its_port_relief():
    """Above the port-relief setting inside its cushion the pressure is the cushion's (the
    relief sits downstream of the groove): no relief label, the cushion named instead."""
    ch = _channels(
        1,
        cylinder__tilt__pressure_piston=RELIEF * 1.5,
        cylinder__tilt__length=1.02,
        cylinder__tilt__velocity=-0.1,
    )
    assert _parts(_labels(ch)[0]) == ["cushion tilt retracted"]
    mid = _channels(1, cylinder__tilt__pressure_piston=RELIEF * 1.5)
    assert "relief tilt piston port" in _parts(_labels(mid)[0])
