"""The spec's ``payload``: reading, the rules, substitution, and the dynamics it adds.

The independent reference for the dynamics: a *numeric* payload merged into link n by
the textbook composite-body formulas (total mass, mass-weighted centre, parallel-axis
inertias: :func:`symdyn.robot.mass_properties.combined`), which the methods never use —
they carry the payload as a body of its own. For a payload given as parameters the
customised recursions (Newton–Euler program, composite rigid body, Coriolis recursion)
are compared with the derivations at random parameter values, and the regressor's
``Y·pi`` with the torque.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
from oracle.random_arms import PAYLOAD_PARAMETERS, random_dh_arm, with_payload
from oracle.specs import physical_parameter_values

from symdyn.errors import SpecError
from symdyn.robot.bodies import link_bodies, payload_body
from symdyn.robot.mass_properties import combined, inertia_entries
from symdyn.robot.reader import load_spec_text

R = sp.Rational

ARM = """name: arm
convention: standard
{extra}
links:
  - {{joint: revolute, a: 0.4, alpha: pi/2, d: 0.1, theta: 0, mass: 2, com: [-0.2, 0, 0.01],
     inertia: [0.01, 0.05, 0.05, 0, 0, 0]}}
  - {{joint: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, mass: 1.5, com: [-0.15, 0.01, 0],
     inertia: [0.004, 0.02, 0.02, 0.001, 0, 0]}}
"""

PAYLOAD = ("payload: {mass: 0.8, com: [0.01, -0.02, 0.05], "
           "inertia: [0.002, 0.003, 0.001, 0.0001, 0, -0.0002]}")
TOOL = "tool: {xyz: [0.05, 0, 0.1], rpy: [0.3, -0.2, 0.5]}"


def _arm(extra: str):
    return load_spec_text(ARM.format(extra=extra), "arm.yaml")


# ------------------------------------------------------------------ reading and rules
def test_payload_is_read_exactly():
    robot = _arm(PAYLOAD)
    assert robot.payload.mass == R(4, 5)
    assert robot.payload.com == (R(1, 100), R(-2, 100), R(5, 100))
    assert robot.payload.inertia[3] == R(1, 10000)


def test_payload_parameters_come_after_the_tool():
    robot = _arm("parameters: [mp, cz, lt]\ntool: {xyz: [0, 0, lt]}\n"
                 "payload: {mass: mp, com: [0, 0, cz], inertia: [0, 0, 0, 0, 0, 0]}")
    assert [p.name for p in robot.params] == ["lt", "mp", "cz"]


@pytest.mark.parametrize("payload, field, words", [
    ("{mass: -1, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}", "payload.mass", ">= 0"),
    ("{mass: 1, com: [0, 0, 0], inertia: [1, 1, 1, 2, 0, 0]}", "payload.inertia",
     "not positive semi-definite"),
    ("{mass: 1, com: [0, 0], inertia: [0, 0, 0, 0, 0, 0]}", "payload.com", "3 values"),
    ("{mass: 1, com: [0, 0, 0]}", "payload", "inertia"),
    ("{mass: 1, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0], colour: red}", "payload.colour",
     "unknown field"),
    ("{mass: __import__('os'), com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}", "payload.mass",
     ""),
    ("[1, 2]", "payload", "mapping"),
    ("{mass: mq, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}", "payload.mass", "mq"),
])
def test_bad_payload_names_the_field(payload, field, words):
    with pytest.raises(SpecError) as error:
        _arm(f"payload: {payload}")
    message = str(error.value)
    assert message.startswith("arm.yaml: ") and f"field {field}" in message, message
    assert words in message


def test_substitution_reaches_the_payload_and_checks_it_again():
    robot = _arm("parameters: [mp]\npayload: {mass: mp, com: [0, 0, 0.1], "
                 "inertia: [0, 0, 0, 0, 0, 0]}")
    assert robot.substitute({"mp": 2}).payload.mass == 2
    assert robot.substitute({"mp": 2}).params == ()
    with pytest.raises(SpecError, match="payload.mass"):
        robot.substitute({"mp": -2})


def test_payload_body_is_placed_by_the_tool_frame():
    """com R·c + p and inertia R·I·Rᵀ, with R and p written out here (URDF's rpy), to the
    30 digits of the plain-number policy."""
    robot = _arm(TOOL + "\n" + PAYLOAD)
    body = payload_body(robot)
    roll, pitch, yaw = R(3, 10), R(-2, 10), R(5, 10)
    rotation = sp.rot_axis3(-yaw) * sp.rot_axis2(-pitch) * sp.rot_axis1(-roll)  # Rz Ry Rx
    com = rotation * sp.Matrix(robot.payload.com) + sp.Matrix([R(1, 20), 0, R(1, 10)])
    inertia = rotation * robot.payload.inertia_matrix * rotation.T
    assert all(abs(sp.N(x, 40)) < 1e-29 for x in sp.Matrix(body.com) - com)
    assert all(abs(sp.N(x, 40)) < 1e-31 for x in body.inertia_matrix - inertia)
    assert all(x.is_Rational for x in body.com + body.inertia)
    assert [len(bodies) for bodies in link_bodies(robot)] == [1, 2]


# ------------------------------------------------------------------ the dynamics it adds
def _merged(robot):
    """*robot* without payload, the payload merged into link n by the composite formulas."""
    body, last = payload_body(robot), robot.links[-1]
    mass, com, inertia = combined([(last.mass, last.com, last.inertia_matrix),
                                   (body.mass, body.com, body.inertia_matrix)])
    merged = replace(last, mass=mass, com=tuple(com), inertia=inertia_entries(inertia))
    return replace(robot, payload=None, links=robot.links[:-1] + (merged,))


def _numeric(dyn, expr, values):
    """*expr* of *dyn* at ``values`` (q, qd, qdd, then the parameters), in floats."""
    from symdyn.program.form import Program
    symbols = tuple(dyn.q) + tuple(dyn.qd) + tuple(dyn.qdd) + tuple(dyn.params)
    program = Program.from_expressions({"x": symbols}, {"y": sp.ImmutableMatrix(expr)})
    return program.evaluate({"x": list(values)})["y"].ravel()


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_three_methods_with_a_payload_equal_the_merged_body(convention):
    from symdyn.methods import derive
    rng = np.random.default_rng(19 + len(convention))
    robot, _ = random_dh_arm(rng, 3, convention)
    robot = replace(robot, payload=_arm(PAYLOAD).payload)
    reference = derive(_merged(robot), "newton_euler")
    states = rng.uniform(-2, 2, (2, 9))
    expected = [_numeric(reference, reference.tau, x) for x in states]
    for method in ("lagrange", "newton_euler", "kane"):
        dyn = derive(robot, method)
        for x, want in zip(states, expected):
            got = _numeric(dyn, dyn.tau, x)
            assert np.max(np.abs(got - want)) <= 1e-12 * max(1, np.max(np.abs(want))), method


@pytest.fixture(scope="module")
def symbolic_payload_arm():
    """A random 3-joint arm with a payload given as parameters, its Newton–Euler dynamics
    and physical parameter values."""
    from symdyn.methods import derive
    rng = np.random.default_rng(1919)
    robot, _ = random_dh_arm(rng, 3, "modified", friction=True, payload=True)
    assert [p.name for p in robot.params[-10:]] == list(PAYLOAD_PARAMETERS)
    return robot, derive(robot, "newton_euler"), physical_parameter_values(robot.params, rng)


def test_recursive_programs_carry_the_payload(symbolic_payload_arm):
    """The customised Newton–Euler τ, CRBA M and Coriolis-recursion C, at parameter values."""
    from symdyn.methods.coriolis_program import coriolis_program
    from symdyn.methods.crba_program import mass_matrix_program
    from symdyn.methods.newton_euler_program import inverse_dynamics_program
    robot, dyn, values = symbolic_payload_arm
    rng = np.random.default_rng(7)
    for program, term in ((inverse_dynamics_program(robot), dyn.tau),
                          (mass_matrix_program(robot), dyn.M),
                          (coriolis_program(robot), dyn.C)):
        (name, _), = program.outputs.items()
        for _ in range(2):
            x = rng.uniform(-2, 2, 9)
            state = {"q": x[:3], "qd": x[3:6], "qdd": x[6:], "params": values}
            got = program.evaluate({k: state[k] for k in program.inputs})[name].ravel()
            want = _numeric(dyn, term, list(x) + values)
            assert np.max(np.abs(got - want)) <= 1e-12 * max(1, np.max(np.abs(want))), name


def test_regressor_carries_the_payload_parameters(symbolic_payload_arm):
    """Y·pi = tau with pi holding the payload's ten parameters; Y has no parameter in it."""
    import symdyn
    robot, dyn, values = symbolic_payload_arm
    reg = symdyn.regressor(robot)
    payload = [name + "P" for name in ("m", "mx", "my", "mz", "XX", "YY", "ZZ", "XY", "YZ",
                                       "XZ")]
    assert list(reg.names[30:40]) == payload
    assert not (reg.Y.free_symbols & set(robot.params))
    rng = np.random.default_rng(11)
    for _ in range(2):
        x = list(rng.uniform(-2, 2, 9)) + values
        difference = _numeric(dyn, reg.tau() - dyn.tau, x)
        assert np.max(np.abs(difference)) <= 1e-11


def test_base_parameters_regroup_the_payload_into_link_n():
    """The payload moves with link n: it adds no base parameter, and the base regressor
    still gives tau exactly."""
    import symdyn
    robot = _arm(TOOL + "\n" + PAYLOAD)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = symdyn.regressor(robot).base()
        bare = symdyn.regressor(replace(robot, payload=None)).base()
    assert base.count == base.numeric_rank == bare.count
    assert any("payload" in text for _, text in base.regrouped)
    assert all(c.free_symbols <= set(base.regressor.symbols) for c in base.combinations)
    assert any(sp.Symbol("mP") in c.free_symbols for c in base.combinations)
    dyn = symdyn.derive(robot, "newton_euler")
    rng = np.random.default_rng(3)
    for _ in range(2):
        x = rng.uniform(-2, 2, 6)
        difference = _numeric(dyn, base.Y * sp.Matrix(base.parameters) - dyn.tau, x)
        assert np.max(np.abs(difference)) <= 1e-11


def test_payload_given_as_parameters_keeps_one_number_per_term():
    robot = _arm("parameters: [mp, cx, Ixx]\n" + TOOL + "\npayload: {mass: mp, "
                 "com: [cx, 0, 0], inertia: [Ixx, 0, 0, 0, 0, 0]}")
    body = payload_body(robot)
    for entry in body.com + body.inertia:
        for term in sp.Add.make_args(entry):
            coefficient, rest = term.as_coeff_Mul()
            assert coefficient.is_Rational and not rest.atoms(sp.cos, sp.sin)
    assert body.com[0].coeff(sp.Symbol("cx")) != 0


def test_with_payload_declares_ten_parameters():
    robot = with_payload(_arm(""))
    assert robot.payload.mass == sp.Symbol("mP")
    assert robot.params[-10:] == tuple(sp.Symbol(n) for n in PAYLOAD_PARAMETERS)


def test_potential_energy_counts_the_payload():
    """∂V/∂q of the numeric potential energy (its own forward kinematics) is G."""
    from symdyn.methods import derive
    from symdyn.run.energy import potential_energy
    robot = _arm(TOOL + "\n" + PAYLOAD)
    dyn = derive(robot, "newton_euler")
    q, step = np.array([0.3, -0.7]), 1e-6
    gradient = [(potential_energy(robot, q + step * e) - potential_energy(robot, q - step * e))
                / (2 * step) for e in np.eye(2)]
    gravity = _numeric(dyn, dyn.G, list(q) + [0] * 4)
    assert np.allclose(gradient, gravity, rtol=1e-7, atol=1e-8)
    bare = derive(replace(robot, payload=None), "newton_euler")
    assert not np.allclose(gravity, _numeric(bare, bare.G, list(q) + [0] * 4), atol=1e-3)
