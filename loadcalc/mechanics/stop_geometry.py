"""Geometry of the stop blocks (machine ``stops``): hinge, pad radius and contact normal.

A stop's pad P is a point of ``body``; ``body`` and ``relative_to`` (the *carrier*) share a
revolute hinge H, so relative to the carrier P moves on a circle of radius r = |P − H|. At
contact (relative rotation φ_c from the design pose) the block face is the line through P along
the radius; its normal n, fixed in the carrier, is the circle's tangent pointing out of the
block. Beyond contact by Δ = s·(φ − φ_c) > 0 (s = +1 for a stop that closes on increasing
rotation, −1 decreasing) the pad penetrates the face by exactly

    δ = r·sin Δ,      δ̇ = r·cos Δ · s·(ω_body − ω_carrier),

and the pad force F·n acts at P on the body and −F·n at P on the carrier; its moment about H
on the body is −s·F·r.

A flexible body or carrier (docs/flexible.md) turns the block and the pad with the member's
section at the hinge: each side's angle is its frame's plus the section's rotation there,
θ̃ = θ + ψ_H·η (ψ_H the hinge node's rotation per elastic coordinate), so φ = θ̃_body −
θ̃_carrier − reference, the normal turns with θ̃_carrier, and a pad on a flexible body sits at
P = H + R(θ̃_body)·(P − H)_body. The pad force then does exactly the work the contact law's
potential accounts for (eq F10), and reaches the member through its hinge section. Pure
functions of the machine's numbers (radians, metres).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from loadcalc.config.machine import GROUND, Machine
from loadcalc.physics.contact import pad_penetrations


@dataclass(frozen=True)
class StopGeometry:
    """One stop block, in the frames of its two bodies."""

    name: str
    body: str
    carrier: str | None  # None: the block is on ground
    hinge: str  # the joint the two bodies share
    hinge_body: np.ndarray  # H in the body frame [m]
    hinge_carrier: np.ndarray  # H in the carrier frame (ground frame for ground) [m]
    pad: np.ndarray  # P in the body frame [m]
    reference: float  # design relative angle θ_body − θ_carrier [rad]
    contact: float  # φ_c, relative rotation at contact [rad]
    sign: float  # +1 closes on increasing rotation, −1 decreasing
    radius: float  # r = |P − H| [m]
    normal: np.ndarray  # n in the carrier frame (unit; direction of the force on the body)
    body_turn: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (n_el,) ψ_H of the
    # body's section at the hinge per elastic coordinate of the model [rad per unit]; empty:
    # a rigid machine
    carrier_turn: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (n_el,) the same
    # for the carrier

    @property
    def turn(self) -> np.ndarray:
        """(n_el,) the relative rotation φ per elastic coordinate [rad per unit]."""
        return self.body_turn - self.carrier_turn


def hinge_joint(machine: Machine, body: str, carrier: str) -> tuple[str, str, str] | None:
    """(joint, point on body, point on carrier) of the revolute joint between the two."""
    for jname, joint in machine.joints.items():
        (b1, p1), (b2, p2) = (ref.split(".") for ref in joint.between)
        if (b1, b2) == (body, carrier):
            return jname, p1, p2
        if (b2, b1) == (body, carrier):
            return jname, p2, p1
    return None


def _rot(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def stop_geometry(machine: Machine, name: str) -> StopGeometry:
    """The geometry of stop ``name`` (the config checks guarantee its hinge and pad exist)."""
    stop = machine.stops[name]
    body = machine.bodies[stop.body]
    carrier = None if stop.relative_to == GROUND else stop.relative_to
    jname, hb_name, hc_name = hinge_joint(machine, stop.body, stop.relative_to)
    hinge_body = np.asarray(body.points[hb_name], float)
    if carrier is None:
        hinge_carrier = np.asarray(machine.ground.points[hc_name], float)
        reference = body.angle_guess
    else:
        hinge_carrier = np.asarray(machine.bodies[carrier].points[hc_name], float)
        reference = body.angle_guess - machine.bodies[carrier].angle_guess
    pad = np.asarray(body.points[stop.pad], float)
    contact = float(np.radians(stop.contact_angle_deg))
    sign = 1.0 if stop.closes == "increasing" else -1.0
    r_carrier = _rot(reference + contact) @ (pad - hinge_body)
    radius = float(np.hypot(*r_carrier))
    tangent = np.array([-r_carrier[1], r_carrier[0]]) / radius
    return StopGeometry(
        name,
        stop.body,
        carrier,
        jname,
        hinge_body,
        hinge_carrier,
        pad,
        float(reference),
        contact,
        sign,
        radius,
        -sign * tangent,
    )


def with_members(
    geo: StopGeometry, machine: Machine, turns: dict[tuple[str, str], np.ndarray], n_el: int
) -> StopGeometry:
    """``geo`` with the rotation of each flexible side's section at the hinge per elastic
    coordinate: ``turns`` maps (body, point) of a flexible body's point to its (n_el,) row over
    the model's elastic coordinates (zero outside the body's own). A rigid machine's (n_el = 0)
    is ``geo`` unchanged."""
    if n_el == 0:
        return geo
    carrier = GROUND if geo.carrier is None else geo.carrier
    _, hinge_body, hinge_carrier = hinge_joint(machine, geo.body, carrier)
    zero = np.zeros(n_el)
    return replace(
        geo,
        body_turn=turns.get((geo.body, hinge_body), zero),
        carrier_turn=turns.get((carrier, hinge_carrier), zero),
    )


def _elastic(geo: StopGeometry, turn: np.ndarray, eta) -> np.ndarray | float:
    """ψ_H·η at every sample [rad] (0 for a rigid machine)."""
    if turn.size == 0:
        return 0.0
    if eta is None:
        raise ValueError(f"stop '{geo.name}': a flexible machine's elastic coordinates needed")
    return np.asarray(eta, float) @ turn


def relative_rotation(geo: StopGeometry, angle_body, angle_carrier, eta=None):
    """φ: rotation of the body relative to the carrier from the design pose [rad], the
    elastic rotation of flexible sides' hinge sections included (``eta``: (..., n_el) the
    model's elastic coordinates; None for a rigid machine)."""
    rel = np.asarray(angle_body) - np.asarray(angle_carrier) - geo.reference
    return rel + _elastic(geo, geo.turn, eta)


def penetration(geo: StopGeometry, angle_body, angle_carrier, eta=None) -> np.ndarray:
    """δ [m] at every sample: the compiled law's own penetration (loadcalc.physics.contact)."""
    rotation = np.atleast_1d(relative_rotation(geo, angle_body, angle_carrier, eta))
    return pad_penetrations(np.asarray(rotation, float), geo.contact, geo.sign, geo.radius)


def pad_in_carrier(geo: StopGeometry, angle_body, angle_carrier) -> np.ndarray:
    """P in the carrier frame, H_c + R(θ_body − θ_carrier)·(P − H_b) [m], shape (..., 2)."""
    rel = np.asarray(angle_body) - np.asarray(angle_carrier)
    d = geo.pad - geo.hinge_body
    c, s = np.cos(rel), np.sin(rel)
    return np.stack([c * d[0] - s * d[1], s * d[0] + c * d[1]], axis=-1) + geo.hinge_carrier


def pad_on_flexible(geo: StopGeometry, hinge, angle_body, eta) -> np.ndarray:
    """The pad of a flexible body in the ground frame, H + R(θ̃_body)·(P − H)_body [m], shape
    (n, 2), from the hinge's position ``hinge`` (n, 2)."""
    th = np.asarray(angle_body) + _elastic(geo, geo.body_turn, eta)
    d = geo.pad - geo.hinge_body
    c, s = np.cos(th), np.sin(th)
    return np.stack([c * d[0] - s * d[1], s * d[0] + c * d[1]], axis=-1) + np.asarray(hinge)


def pad_force(geo: StopGeometry, force, angle_carrier, eta=None) -> np.ndarray:
    """Pad force on the body in the ground frame, F·R(θ̃_carrier)·n [N], shape (..., 2)."""
    angle_carrier = np.asarray(angle_carrier) + _elastic(geo, geo.carrier_turn, eta)
    c, s = np.cos(angle_carrier), np.sin(angle_carrier)
    n = geo.normal
    return (
        np.stack([c * n[0] - s * n[1], s * n[0] + c * n[1]], axis=-1) * np.asarray(force)[..., None]
    )
