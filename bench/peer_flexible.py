"""A flexible member against a peer engine on the same work: the 3 m test arm of
tests/data/pendulum_flexible.yaml, bent by a 20 kN tip load with its cylinder held, then
released with the cylinder free (no force) to fall and ring for 0.35 s.

- loadcalc: the modal member (Craig–Bampton, 2 fixed-interface modes plus the (u, w) of its
  pin J5 and its tip: 6 elastic coordinates) in Kane's equations, integrated by DOP853 at
  rtol 1e-10 on the model's accelerations;
- Exudyn 1.13.6 (`pip install '.[bench]'`): the same arm as 20 absolute-nodal-coordinate
  cable elements (ObjectANCFCable2D: geometrically exact Euler–Bernoulli, a formulation that
  shares nothing with ours), the cylinder's barrel and rod as rigid bodies on a prismatic
  joint, revolute joints at J3 and J5, gravity; bent by the same load with a stiff spring
  holding J3–J5 (static solve), released by switching the spring and the load off; its
  generalized-α integrator at h = 1e-5 s.

The arm's body mass and inertia are set to its member's (300 kg, μL³/12 = 225 kg·m²), so no
rest mass sits on the root section (the cable has none). Prints the tip's vertical position
from both, their largest difference against the tip's travel, and each engine's wall time.
Asserts nothing.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MACHINE = ROOT / "tests" / "data" / "pendulum_flexible.yaml"
T_END, P_TIP, N_EL = 0.35, 20e3, 20
TIMES = np.linspace(0.0, T_END, 36)


def _machine():
    from loadcalc.config.loader import machine_from_data, read_yaml

    doc = read_yaml(MACHINE)
    arm = doc["bodies"]["arm"]
    sec = arm["flexible"]["sections"][0]
    mass = sec["mass_per_length"] * sec["length"]
    arm["mass"], arm["inertia"] = mass, mass * sec["length"] ** 2 / 12.0
    arm["mass_centre"] = [sec["length"] / 2.0, 1.0]
    return machine_from_data(doc, str(MACHINE)), doc


def loadcalc_swing():
    """Tip height [m] at TIMES and the wall time [s] of the integration."""
    from scipy.integrate import solve_ivp

    from loadcalc.numeric.model import NumericModel
    from loadcalc.simulation.initial import elastic_equilibrium

    machine, _ = _machine()
    model = NumericModel(machine, loads=(("tip_force", "arm", "tip"),))
    n, ni = model.n_cyl, model.n_ind
    ext = np.zeros(model.n_ext)
    ext[model.topology.load_names.index("Fy_tip_force") - (1 + n)] = -P_TIP
    q0 = elastic_equilibrium(model, [1.0], ext)
    lam = model.loads()
    guess = [q0[ni:]]

    def pose(y):
        q = model.assemble(y[:ni], guess=guess[0])
        guess[0] = q[ni:]
        return q

    def rhs(t, y):
        du, _ = model.accelerations(pose(y), y[ni:], lam)
        return np.concatenate([y[ni:], du[:ni]])

    y0 = np.concatenate([q0[:ni], np.zeros(ni)])
    start = time.perf_counter()
    sol = solve_ivp(
        rhs, (0.0, T_END), y0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True
    )
    wall = time.perf_counter() - start
    tips = []
    for t in TIMES:
        q = pose(sol.sol(t))
        kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
        tips.append(kin.tool_pos[0][1])
    return np.array(tips), wall


def exudyn_swing():
    """Tip height [m] at TIMES and the wall time [s] of the dynamic solve."""
    import exudyn as exu
    from exudyn.beams import GenerateStraightLineANCFCable2D
    from exudyn.itemInterface import (
        Cable2D,
        Force,
        LoadMassProportional,
        MarkerBodyMass,
        MarkerBodyPosition,
        MarkerBodyRigid,
        MarkerNodePosition,
        NodeRigidBody2D,
        ObjectConnectorSpringDamper,
        ObjectGround,
        ObjectJointPrismatic2D,
        ObjectJointRevolute2D,
        ObjectRigidBody2D,
    )

    _, doc = _machine()
    g = doc["gravity"]
    sec = doc["bodies"]["arm"]["flexible"]["sections"][0]
    cyl = doc["cylinders"]["lift"]
    j1, j3 = doc["ground"]["points"]["J1"], doc["ground"]["points"]["J3"]
    j5 = doc["bodies"]["arm"]["points"]["J5"]
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    template = Cable2D(
        physicsMassPerLength=sec["mass_per_length"],
        physicsBendingStiffness=sec["bending_stiffness"],
        physicsAxialStiffness=sec["axial_stiffness"],
    )
    nodes = GenerateStraightLineANCFCable2D(
        mbs,
        [j1[0], j1[1], 0.0],
        [j1[0] + sec["length"], j1[1], 0.0],
        N_EL,
        template,
        massProportionalLoad=[0.0, -g, 0.0],
        fixedConstraintsNode0=[1, 1, 0, 0],  # pinned at J1: position held, slope free
    )[0]
    k5 = int(round((j5[0] - j1[0]) / (sec["length"] / N_EL)))
    m_j5 = mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[k5]))
    m_tip = mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[-1]))
    m_j3 = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground, localPosition=[j3[0], j3[1], 0.0]))
    length = j5[1] - j3[1]  # the cylinder is vertical, J3 below J5
    parts = []
    for part, d in (
        ("barrel", cyl["barrel"]["cg_distance"]),
        ("rod", length - cyl["rod"]["cg_distance"]),
    ):
        node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[j3[0], j3[1] + d, np.pi / 2]))
        body = mbs.AddObject(
            ObjectRigidBody2D(
                physicsMass=cyl[part]["mass"], physicsInertia=cyl[part]["inertia"], nodeNumber=node
            )
        )
        mbs.AddLoad(
            LoadMassProportional(
                markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=body)),
                loadVector=[0.0, -g, 0.0],
            )
        )
        parts.append((body, d))
    (barrel, d_b), (rod, d_r) = parts
    pin_b = mbs.AddMarker(MarkerBodyPosition(bodyNumber=barrel, localPosition=[-d_b, 0.0, 0.0]))
    pin_r = mbs.AddMarker(
        MarkerBodyPosition(bodyNumber=rod, localPosition=[length - d_r, 0.0, 0.0])
    )
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[m_j3, pin_b]))
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[pin_r, m_j5]))
    mbs.AddObject(
        ObjectJointPrismatic2D(
            markerNumbers=[
                mbs.AddMarker(MarkerBodyRigid(bodyNumber=barrel)),
                mbs.AddMarker(MarkerBodyRigid(bodyNumber=rod)),
            ],
            axisMarker0=[1.0, 0.0, 0.0],
            normalMarker1=[0.0, 1.0, 0.0],
            constrainRotation=True,
        )
    )
    hold = mbs.AddObject(
        ObjectConnectorSpringDamper(
            markerNumbers=[m_j3, m_j5], referenceLength=length, stiffness=1e11
        )
    )
    load = mbs.AddLoad(Force(markerNumber=m_tip, loadVector=[0.0, -P_TIP, 0.0]))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.solutionSettings.writeSolutionToFile = False  # no solution/ in the caller's folder
    settings.staticSolver.newton.relativeTolerance = 1e-7
    settings.staticSolver.newton.absoluteTolerance = 1e-8
    settings.staticSolver.numberOfLoadSteps = 10
    exu.SolveStatic(mbs, settings)
    mbs.systemData.SetODE2Coordinates(
        mbs.systemData.GetODE2Coordinates(), configuration=exu.ConfigurationType.Initial
    )
    mbs.SetObjectParameter(hold, "activeConnector", False)
    mbs.SetLoadParameter(load, "loadVector", [0.0, 0.0, 0.0])
    h = 1e-5
    settings.timeIntegration.endTime = T_END
    settings.timeIntegration.numberOfSteps = int(round(T_END / h))
    settings.timeIntegration.newton.relativeTolerance = 1e-8
    settings.timeIntegration.newton.absoluteTolerance = 1e-8
    settings.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    settings.timeIntegration.verboseMode = 0
    tips, times = [], iter(TIMES)
    state = {"next": next(times)}

    def record(mbs_, t):
        if t >= state["next"] - 0.5 * h:
            tips.append(mbs_.GetMarkerOutput(m_tip, exu.OutputVariableType.Position)[1])
            state["next"] = next(times, np.inf)
        return True

    tips.append(
        mbs.GetMarkerOutput(m_tip, exu.OutputVariableType.Position, exu.ConfigurationType.Initial)[
            1
        ]
    )
    state["next"] = next(times)
    mbs.SetPreStepUserFunction(record)
    start = time.perf_counter()
    exu.SolveDynamic(mbs, settings)
    wall = time.perf_counter() - start
    return np.array(tips[: len(TIMES)]), wall


def main() -> None:
    ours, t_ours = loadcalc_swing()
    peer, t_peer = exudyn_swing()
    n = min(len(ours), len(peer))
    diff = np.abs(ours[:n] - peer[:n])
    travel = np.ptp(ours)
    for t, a, b in zip(TIMES[:n:5], ours[:n:5], peer[:n:5], strict=True):
        print(
            f"t = {t:.3f} s: tip y loadcalc {a:.6f} m, Exudyn {b:.6f} m, "
            f"difference {1e3 * (a - b):+.3f} mm"
        )
    print(
        f"largest difference {1e3 * diff.max():.3f} mm over a tip travel of {1e3 * travel:.1f} mm "
        f"({100 * diff.max() / travel:.3f} %); wall: loadcalc {t_ours:.2f} s (DOP853, rtol 1e-10), "
        f"Exudyn {t_peer:.2f} s (h = 1e-5 s)"
    )


if __name__ == "__main__":
    main()
