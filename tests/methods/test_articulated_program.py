"""The articulated-body program (symdyn.methods.articulated_program) is every derivation's
forward dynamics.

The reference solves ``M q̈ = τ − h`` in 30 digits from a derivation's symbolic M and
``h = τ(q̈ = 0)`` (mpmath's LU, no symdyn code between); the program never forms M. On
standard, modified and URDF frames, prismatic joints, an axisymmetric end, motors and
Coulomb friction, a payload and free parameters; and against Pinocchio's ``aba``.
"""

from __future__ import annotations

import functools
import random
import sys
import warnings
from pathlib import Path

import mpmath
import numpy as np
import pytest

import symdyn
from symdyn.methods.articulated_program import articulated_body_program
from symdyn.program.form import Program
from symdyn.robot.loader import load_robot
from symdyn.robot.reader import load_spec_text
from symdyn.verify.states import random_states

ROOT = Path(__file__).resolve().parents[2]
DIGITS, TOLERANCE = 30, 1e-20


def _quiet(load, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load(*args, **kw)


@functools.lru_cache(maxsize=None)
def _generic(n: int, convention: str):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from generic_arms import generic_arm_text
    return _quiet(load_spec_text, generic_arm_text(n, convention=convention))


def _with_torques(program: Program, state: dict, rng: random.Random) -> dict:
    values = dict(state)
    for symbol in program.inputs["tau"]:
        values[symbol] = rng.uniform(-5.0, 5.0)
    return values


def _assert_is_the_derivations_qdd(robot, method: str = "newton_euler", states: int = 2):
    program = articulated_body_program(robot)
    dyn = symdyn.derive(robot, method)
    inputs = {"q": tuple(dyn.q), "qd": tuple(dyn.qd)}
    if dyn.params:
        inputs["params"] = tuple(dyn.params)
    bias = dyn.tau.subs({a: 0 for a in dyn.qdd})
    reference = Program(inputs, (), {"M": dyn.M, "h": bias})
    rng = random.Random(5)
    for state in random_states(robot, states, seed=11):
        values = _with_torques(program, state, rng)
        got = program.evaluate(values, precision=DIGITS)["qdd"].reshape(-1)
        ref = reference.evaluate(values, precision=DIGITS)
        with mpmath.workdps(DIGITS):
            rhs = mpmath.matrix([values[t] - ref["h"][i, 0]
                                 for i, t in enumerate(program.inputs["tau"])])
            want = mpmath.lu_solve(mpmath.matrix(ref["M"].tolist()), rhs)
            for i in range(robot.n):
                assert abs(got[i] - want[i]) <= TOLERANCE * max(1, abs(want[i])), \
                    (robot.name, i, got[i], want[i])
    return program


@pytest.mark.parametrize("name", ["twolink", "polar", "planar3", "stanford", "puma560", "cmu3",
                                  "ur5e"])
def test_bundled_robots(name):
    """Standard DH (Puma with motors and Coulomb friction, Stanford with its prismatic
    joint), modified DH (cmu3), URDF frames (UR5e); twolink has free inertial parameters."""
    _assert_is_the_derivations_qdd(_quiet(load_robot, name))


@pytest.mark.parametrize("n, convention", [(4, "standard"), (4, "modified")])
def test_generic_arms(n, convention):
    """Full inertia tensors, offsets, decimal twists, a prismatic joint 3, motors (one
    state: the symbolic M of a generic arm is large)."""
    _assert_is_the_derivations_qdd(_generic(n, convention), states=1)


def test_urdf_placements_with_a_prismatic_joint_and_a_tilted_axis_and_a_payload():
    robot = _quiet(load_spec_text, """
name: tilted
convention: urdf
links:
  - {joint: revolute, origin: {xyz: [0, 0, 0.3], rpy: [0.2, 0, 0]}, axis: [0, 1, 1],
     mass: 2, com: [0.1, 0.02, 0.05], inertia: [0.02, 0.03, 0.025, 0.001, 0.002, 0.0015]}
  - {joint: prismatic, origin: {xyz: [0.2, 0, 0], rpy: [0, 1.1, 0.4]}, axis: [1, 0, 0],
     mass: 1.5, com: [0.05, 0.03, 0], inertia: [0.01, 0.012, 0.011, 0, 0.001, 0]}
  - {joint: revolute, origin: {xyz: [0, 0.1, 0.2], rpy: [0, 0, 0.3]}, axis: [0, 0, 1],
     mass: 0.8, com: [0, 0.04, 0.06], inertia: [0.004, 0.005, 0.003, 0.0002, 0, 0.0001]}
payload: {mass: 0.5, com: [0.01, 0.02, 0.1], inertia: [0.001, 0.002, 0.0015, 0, 0, 0]}
""")
    _assert_is_the_derivations_qdd(robot)


def test_an_axisymmetric_end_is_computed_in_its_joint_frame():
    """The Puma 560's wrist flange is symmetric about joint 6: its rotation is never formed
    (one sine-cosine pair fewer than the joints that turn a mass distribution)."""
    program = _assert_is_the_derivations_qdd(_quiet(load_robot, "twolink"))
    assert program.outputs["qdd"].shape == (2, 1)
    robot = _quiet(load_robot, "puma560")
    names = {str(t) for t, _ in articulated_body_program(robot).assignments}
    assert "s6" not in names and "c6" not in names


@pytest.mark.oracle
@pytest.mark.parametrize("name", ["puma560", "panda"])
def test_agrees_with_pinocchio_aba(name, pin):
    """Pinocchio 4's ``aba`` on the model tests/oracle/pin_model.py builds from the spec
    (rigid: Pinocchio has no friction; armatures as its ``model.armature``)."""
    from oracle.pin_model import pin_model
    robot = _quiet(load_robot, name).without_motors()
    model, data = pin_model(robot)
    program = articulated_body_program(robot)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, qd, tau = rng.uniform(-1.5, 1.5, (3, robot.n))
        values = {}
        for group, array in (("q", q), ("qd", qd), ("tau", tau)):
            values.update(zip(program.inputs[group], (float(x) for x in array)))
        ours = np.array(program.evaluate(values)["qdd"], dtype=float).reshape(-1)
        theirs = pin.aba(model, data, q, qd, tau)
        np.testing.assert_allclose(ours, theirs, rtol=1e-10, atol=1e-10)


def test_is_no_cheaper_than_the_ldlt_route_on_six_joints():
    """Why the emitted qdd stays LDLᵀ of M and h: on the Puma 560 this program, CSE'd,
    takes more arithmetic than the shipped qdd (392 mul, 310 add, 6 div;
    generated/puma560/report.json)."""
    import json
    from symdyn.optimize.route_builders import articulated_body_route
    from symdyn.program.opcount import count_ops
    robot = _quiet(load_robot, "puma560")
    ours = count_ops(articulated_body_route(robot, polish=False))
    shipped = json.loads((ROOT / "generated" / "puma560" / "report.json").read_text())
    ldlt = shipped["emitted"]["qdd"]
    assert ours.mul + ours.add + ours.div > ldlt["mul"] + ldlt["add"] + ldlt["div"]
    assert ours.div <= robot.n               # one reciprocal per pivot that is not a constant
