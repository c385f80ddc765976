"""Optimal motions: the same collocation problem on symdyn's generated CasADi functions and
on a generic recursive Newton–Euler CasADi graph of the same arm, in one run.

Run from the repository root::

    python benchmarks/optimal.py                  # Panda, rest to rest in 2 s, effort, 50 intervals
    python benchmarks/optimal.py --intervals 40 --repeats 3 --json

The problem is :func:`symdyn.optimal.plan`'s (collocation with a piecewise-linear
acceleration, the torque at knots and midpoints, Ipopt with the exact Hessian); only the
inverse-dynamics function differs:

- *generated*: ``tau`` of the robot's generated ``NAME_casadi.py``
  (:func:`symdyn.run.runtime.casadi_functions`);
- *generic*: a textbook recursive Newton–Euler recursion written below in CasADi SX
  (3-vectors: outward velocities and accelerations, inward forces and moments) over the
  spec's joint placements and inertials, the way one writes it by hand or a generic
  library traces it; CasADi's SX simplifies the trivial operations (× 0, × 1) it meets;
- *adam* (if ``adam-robotics`` and its ``liecasadi`` are installed, a bundled URDF robot):
  adam's CasADi ``mass_matrix`` and ``bias_force`` of the same URDF with the base fixed,
  ``τ = M_jj q̈ + h_j`` (gravity set to the spec's 9.81; adam's default is 9.80665).

Both are checked equal at random states before solving. Reported per variant: solve time
(Ipopt, median over ``--repeats``), iterations, time per iteration, build time (problem
and derivatives), the instructions of the ``tau`` Function and the optimum. Targets
(issue 21): generated ≤ 0.5 × generic, and the Panda problem ≤ 3 s.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import warnings

import numpy as np

import symdyn
from symdyn.run.optimal import plan
from symdyn.run.runtime import casadi_functions

START = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.5])
GOAL = np.array([1.2, 0.3, -0.6, -1.2, 0.8, 2.2, -0.4])


def _rotation(ca, rpy):
    """URDF's fixed-axis roll-pitch-yaw: ``Rz(yaw) Ry(pitch) Rx(roll)`` (numbers)."""
    r, p, y = (float(v) for v in rpy)
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def _axis_rotation(ca, axis, angle):
    """Rodrigues: rotation by *angle* (SX) about the unit *axis* (numbers)."""
    k = ca.DM(axis)
    K = ca.skew(k)
    return ca.DM.eye(3) + ca.sin(angle) * K + (1 - ca.cos(angle)) * (K @ K)


def generic_rnea(robot):
    """``tau(q, qd, qdd)`` of a revolute ``convention: urdf`` arm by the recursive
    Newton–Euler algorithm, as a CasADi SX Function."""
    import casadi as ca
    if robot.convention != "urdf" or not all(link.is_revolute for link in robot.links):
        raise SystemExit("the generic recursion here takes revolute URDF-placed arms")
    n = robot.n
    q, qd, qdd = (ca.SX.sym(name, n) for name in ("q", "qd", "qdd"))
    gravity = np.array([float(g) for g in robot.gravity])
    placements = []
    for link in robot.links:
        R, p = np.eye(3), np.zeros(3)
        for xyz, rpy in link.origin:
            p = p + R @ np.array([float(v) for v in xyz])
            R = R @ _rotation(ca, rpy)
        placements.append((R, p))
    rotations = []
    omega, alpha, accel = ca.DM.zeros(3), ca.DM.zeros(3), ca.DM(-gravity)
    forces, moments = [], []
    for i, link in enumerate(robot.links):
        fixed, p = placements[i]
        z = ca.DM([float(a) for a in link.axis])
        R = ca.DM(fixed) @ _axis_rotation(ca, [float(a) for a in link.axis], q[i])
        Rt = R.T
        accel = Rt @ (accel + ca.cross(alpha, ca.DM(p)) + ca.cross(omega, ca.cross(omega, ca.DM(p))))
        omega_parent = Rt @ omega
        alpha = Rt @ alpha + ca.cross(omega_parent, z * qd[i]) + z * qdd[i]
        omega = omega_parent + z * qd[i]
        c = ca.DM([float(v) for v in link.com])
        ixx, iyy, izz, ixy, iyz, ixz = (float(v) for v in link.inertia)
        inertia = ca.DM([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        mass = float(link.mass)
        a_com = accel + ca.cross(alpha, c) + ca.cross(omega, ca.cross(omega, c))
        forces.append(mass * a_com)
        moments.append(inertia @ alpha + ca.cross(omega, inertia @ omega))
        rotations.append((R, p, z, c))
    tau = [None] * n
    f_next, n_next = ca.DM.zeros(3), ca.DM.zeros(3)
    for i in reversed(range(n)):
        R, p, z, c = rotations[i]
        if i + 1 < n:
            R1, p1, _, _ = rotations[i + 1]
            f_child, n_child = R1 @ f_next, R1 @ n_next
            moment = moments[i] + ca.cross(c, forces[i]) + n_child + ca.cross(ca.DM(p1), f_child)
            force = forces[i] + f_child
        else:
            moment = moments[i] + ca.cross(c, forces[i])
            force = forces[i]
        tau[i] = ca.dot(moment, z)
        if robot.links[i].motor is not None:
            gear, jm = float(robot.links[i].motor.gear), float(robot.links[i].motor.inertia)
            tau[i] = tau[i] + gear ** 2 * jm * qdd[i]
        f_next, n_next = force, moment
    return ca.Function("tau_generic", [q, qd, qdd], [ca.vertcat(*tau)])


def adam_tau(robot):
    """``tau(q, qd, qdd)`` from adam-robotics' CasADi backend of the bundled URDF, or None."""
    from importlib import resources
    try:
        import casadi as ca
        from adam.casadi import KinDynComputations
    except ImportError:
        return None
    urdf = resources.files("symdyn") / "robots" / "urdf" / f"{robot.name}.urdf"
    if not urdf.is_file():
        return None
    import xml.etree.ElementTree as ET
    moving = [j.get("name") for j in ET.parse(str(urdf)).getroot().iter("joint")
              if j.get("type") in ("revolute", "continuous", "prismatic")][:robot.n]
    base = ET.parse(str(urdf)).getroot().find("link").get("name")
    gravity = np.array([*(float(g) for g in robot.gravity), 0, 0, 0])
    kd = KinDynComputations(str(urdf), moving, base, gravity=gravity)
    q, qd, qdd = (ca.SX.sym(name, robot.n) for name in ("q", "qd", "qdd"))
    M = kd.mass_matrix_fun()(ca.SX.eye(4), q)
    h = kd.bias_force_fun()(ca.SX.eye(4), q, ca.SX.zeros(6), qd)
    return ca.Function("tau_adam", [q, qd, qdd], [M[6:, 6:] @ qdd + h[6:]])


def _solve(robot, tau_function, intervals, repeats):
    runs = [plan(robot, START, GOAL, duration=2.0, objective="effort", intervals=intervals,
                 tau_function=tau_function) for _ in range(repeats)]
    best = runs[0]
    solve = statistics.median(r.solve_s for r in runs)
    return {"status": best.status, "iterations": best.iterations, "solve_s": solve,
            "s_per_iteration": solve / max(best.iterations, 1),
            "build_s": statistics.median(r.build_s for r in runs),
            "objective": best.objective,
            "tau_instructions": int(tau_function.n_instructions())}, best


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("robot", nargs="?", default="panda")
    parser.add_argument("--intervals", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = symdyn.load_robot(args.robot)
    variants = {"generated": casadi_functions(robot)["tau"], "generic": generic_rnea(robot)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        adam = adam_tau(robot)
    if adam is not None:
        variants["adam"] = adam
    rng = np.random.default_rng(1)
    for _ in range(20):
        state = rng.uniform(-2, 2, (3, robot.n))
        a = np.asarray(variants["generated"](*state)).ravel()
        for name, fn in variants.items():
            b = np.asarray(fn(*state)).ravel()
            if not np.allclose(a, b, rtol=1e-9, atol=1e-9 * max(1, np.abs(a).max())):
                print(f"{name} disagrees with the generated tau: {a} vs {b}", file=sys.stderr)
                return 1
    results = {}
    for name, fn in variants.items():
        results[name], _ = _solve(robot, fn, args.intervals, args.repeats)
    g, r = results["generated"], results["generic"]
    summary = {"robot": robot.name, "intervals": args.intervals, "results": results,
               "solve_ratio": g["solve_s"] / r["solve_s"],
               "per_iteration_ratio": g["s_per_iteration"] / r["s_per_iteration"],
               "objective_rel_diff": max(abs(g["objective"] - row["objective"])
                                         / abs(row["objective"]) for row in results.values())}
    if "adam" in results:
        summary["solve_ratio_adam"] = g["solve_s"] / results["adam"]["solve_s"]
    if args.json:
        print(json.dumps(summary, indent=1))
        return 0
    print(f"{robot.name}, rest to rest in 2 s, minimum effort, {args.intervals} intervals "
          f"(Ipopt, exact Hessian; median of {args.repeats})")
    print(f"{'':>10} {'tau instr':>10} {'iters':>6} {'solve s':>9} {'ms/iter':>8} "
          f"{'build s':>8} {'objective':>14}  status")
    for name, row in results.items():
        print(f"{name:>10} {row['tau_instructions']:>10} {row['iterations']:>6} "
              f"{row['solve_s']:>9.3f} {1e3 * row['s_per_iteration']:>8.2f} "
              f"{row['build_s']:>8.2f} {row['objective']:>14.8g}  {row['status']}")
    adam_ratio = (f"; generated / adam: solve {summary['solve_ratio_adam']:.2f}"
                  if "adam" in results else "")
    print(f"generated / generic: solve {summary['solve_ratio']:.2f}, per iteration "
          f"{summary['per_iteration_ratio']:.2f}{adam_ratio}; optima differ by at most "
          f"{summary['objective_rel_diff']:.1e} (relative)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
