"""URDF import and joint placements (``convention: urdf``) against Pinocchio's URDF loader.

* Random URDFs written by :mod:`oracle.urdf_files` (axes not along z, two fixed joints
  in a row with and without mass, prismatic and continuous joints, inertial frames
  turned against their links, a tool fixed to the end) are read by symdyn and by
  ``pinocchio.buildModelFromUrdf`` (fixed base, the same chain); M, C, G and tau of
  the symbolic models agree with crba, computeCoriolisMatrix,
  computeGeneralizedGravity and rnea at seeded random states, relative error ≤ 1e-10.
* Every bundled URDF arm: the committed generated numpy code against Pinocchio.
* The Puma 560 written as a URDF (standard DH) has the same dynamics as its DH spec.
* Every refusal rule, including entity expansion and an external entity.
"""

from __future__ import annotations

import functools
import importlib.util
import warnings
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from oracle.evaluate import NumericDynamics, assert_close
from oracle.urdf_files import dh_to_urdf, random_urdf

import symdyn
from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.reader import load_spec_text
from symdyn.robot.urdf import read_urdf_text
from symdyn.robot.urdf_spec import load_urdf, spec_text

ROOT = Path(__file__).resolve().parents[2]
URDF_DIR = ROOT / "symdyn" / "robots" / "urdf"
BUNDLED = ("ur5e", "panda", "iiwa14")
RTOL = 1e-10
# (joint types, seed, methods): every method on one robot, two on the others (time)
RANDOM = [("RPC", 1, ("newton_euler", "lagrange", "kane")),
          pytest.param("PRR", 2, ("newton_euler", "lagrange"), marks=pytest.mark.slow),
          pytest.param("RRPR", 3, ("newton_euler",), marks=pytest.mark.slow)]


def _quiet(function, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpecWarning)
        return function(*args, **kw)


@functools.lru_cache(maxsize=None)
def _lagrange(name: str):
    """The bundled robot *name* without motors and its Lagrange model, lambdified once
    (the two slow Puma 560 tests below share it)."""
    robot = _quiet(symdyn.load_robot, name).without_motors()
    return robot, NumericDynamics(symdyn.derive(robot, "lagrange"))


@functools.lru_cache(maxsize=None)
def _random_case(joints: str, seed: int, tmp: str):
    path = Path(tmp) / f"random_{joints}_{seed}.urdf"
    path.write_text(random_urdf(np.random.default_rng(seed), joints))
    return path, _quiet(load_urdf, path)


@pytest.fixture(scope="session")
def urdf_tmp(tmp_path_factory):
    return str(tmp_path_factory.mktemp("urdf"))


def _pin_configuration(model, q):
    """Pinocchio's q of joint angles: a continuous joint (JointModelRUB*) stores cos, sin."""
    values = []
    for joint, angle in zip(list(model.joints)[1:], q):
        values += [np.cos(angle), np.sin(angle)] if joint.nq == 2 else [angle]
    return np.array(values)


def _reference(pin, model, data, q, qd, qdd):
    qp = _pin_configuration(model, q)
    M = pin.crba(model, data, qp).copy()
    return dict(M=np.triu(M) + np.triu(M, 1).T,
                C=pin.computeCoriolisMatrix(model, data, qp, qd).copy(),
                G=pin.computeGeneralizedGravity(model, data, qp).copy(),
                tau=pin.rnea(model, data, qp, qd, qdd).copy())


def _compare(pin, num, model, rng, what, states=4):
    data = model.createData()
    for _ in range(states):
        q, qd, qdd = rng.uniform(-1.5, 1.5, (3, model.nv))
        ref = type("Ref", (), _reference(pin, model, data, q, qd, qdd))
        scale = np.linalg.norm(ref.M)
        assert_close(num.M(q), ref.M, RTOL, what=f"{what} M")
        assert_close(num.C(q, qd), ref.C, RTOL, floor=scale * np.linalg.norm(qd),
                     what=f"{what} C")
        assert_close(num.G(q), ref.G, RTOL, floor=scale, what=f"{what} G")
        assert_close(num.tau(q, qd, qdd), ref.tau, RTOL, floor=scale, what=f"{what} tau")


@pytest.mark.oracle
@pytest.mark.parametrize("joints, seed, methods", RANDOM)
def test_random_urdf_matches_pinocchio(pin, joints, seed, methods, urdf_tmp, rng):
    path, robot = _random_case(joints, seed, urdf_tmp)
    model = pin.buildModelFromUrdf(str(path))
    assert model.nv == robot.n == len(joints)
    assert robot.convention == "urdf"
    for method in methods:
        num = NumericDynamics(symdyn.derive(robot, method=method))
        _compare(pin, num, model, rng, f"{joints} seed {seed} {method}")


@pytest.mark.parametrize("joints, seed", [("RPC", 1), ("PRR", 2), ("RRPR", 3)])
def test_random_urdf_has_what_the_test_claims(joints, seed, urdf_tmp):
    """Each random arm really has off-z axes, fixed runs, a prismatic joint, inertial
    frames turned against their links and a tool (the fast RPC case too)."""
    import re
    path, robot = _random_case(joints, seed, urdf_tmp)
    assert any(tuple(link.axis) != (0, 0, 1) for link in robot.links)
    assert any(len(link.origin) >= 3 for link in robot.links)          # 2 fixed + own
    text = path.read_text()
    assert text.count('type="fixed"') >= 5 and 'type="prismatic"' in text
    turned = [rpy for rpy in re.findall(r'<inertial><origin xyz="[^"]*" rpy="([^"]*)"', text)
              if any(float(a) != 0 for a in rpy.split())]
    assert len(turned) >= 3


def _generated_numpy(name: str):
    path = ROOT / "generated" / name / f"{name}_numpy.py"
    spec = importlib.util.spec_from_file_location(f"{name}_numpy_urdf_test", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class _Generated:
    """The generated numpy module with NumericDynamics' call signature."""

    def __init__(self, module):
        self.m = module

    def M(self, q):
        return self.m.M(q)

    def C(self, q, qd):
        return self.m.C(q, qd)

    def G(self, q):
        return self.m.G(q)

    def tau(self, q, qd, qdd):
        return self.m.tau(q, qd, qdd)


@pytest.mark.oracle
@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_urdf_generated_code_matches_pinocchio(pin, name, rng):
    model = pin.buildModelFromUrdf(str(URDF_DIR / f"{name}.urdf"))
    robot = _quiet(symdyn.load_robot, name)
    assert model.nq == robot.n
    _compare(pin, _Generated(_generated_numpy(name)), model, rng, f"generated {name}",
             states=10)


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_spec_is_the_import_of_its_urdf(name):
    """symdyn/robots/NAME.yaml is exactly what `symdyn import` writes from the URDF."""
    from symdyn.robot.urdf import read_urdf
    written = spec_text(_quiet(read_urdf, URDF_DIR / f"{name}.urdf"))
    assert (ROOT / "symdyn" / "robots" / f"{name}.yaml").read_text() == written


@pytest.mark.slow     # minutes on a loaded 2-core machine (lambdify of two 6-joint models)
@pytest.mark.oracle
def test_puma560_as_urdf_has_the_dh_dynamics(pin, urdf_tmp, rng):
    dh, a = _lagrange("puma560")
    path = Path(urdf_tmp) / "puma560.urdf"
    path.write_text(dh_to_urdf(dh))
    robot = _quiet(load_urdf, path)
    assert robot.convention == "urdf" and robot.n == 6
    b = NumericDynamics(symdyn.derive(robot, "lagrange"))
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, (3, 6))
        assert_close(b.M(q), a.M(q), 1e-12, what="M")
        assert_close(b.C(q, qd), a.C(q, qd), 1e-12, floor=1, what="C")
        assert_close(b.G(q), a.G(q), 1e-12, floor=1, what="G")
        assert_close(b.tau(q, qd, qdd), a.tau(q, qd, qdd), 1e-12, floor=1, what="tau")
    # and both equal Pinocchio's reading of that URDF
    _compare(pin, b, pin.buildModelFromUrdf(str(path)), rng, "puma560 urdf", states=2)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_dh_written_as_urdf_matches_symbolically(convention, urdf_tmp):
    """A 3-joint DH arm and its URDF: M and G differ by exactly zero (exact reading)."""
    text = f"""
name: r3
convention: {convention}
links:
  - {{joint: revolute, a: 0.3, alpha: pi/2, d: 0.2, theta: 0, mass: 2, com: [0.1, 0, 0.05],
     inertia: [0.02, 0.03, 0.04, 0.001, 0, 0.002]}}
  - {{joint: prismatic, a: 0.25, alpha: -pi/2, d: 0.1, theta: pi/2, mass: 1.5,
     com: [0, 0.1, 0], inertia: [0.01, 0.02, 0.02, 0, 0.001, 0]}}
  - {{joint: revolute, a: 0, alpha: pi, d: 0, theta: 0, mass: 1, com: [0, 0, 0.1],
     inertia: [0.01, 0.01, 0.005, 0, 0, 0]}}
"""
    dh = load_spec_text(text)
    path = Path(urdf_tmp) / f"r3_{convention}.urdf"
    path.write_text(dh_to_urdf(dh))
    robot = _quiet(load_urdf, path)
    a, b = symdyn.derive(dh, "lagrange"), symdyn.derive(robot, "lagrange")
    assert sp.simplify(a.M - b.M) == sp.zeros(3, 3)
    assert sp.simplify(a.G - b.G) == sp.zeros(3, 1)


# --------------------------------------------------------------------- refusals

_LINK = ('<link name="{n}"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" '
         'izz="0.1" ixy="0" iyz="0" ixz="0"/></inertial></link>')


def _arm(joint_type="revolute", extra_joint="", extra="", inertial=True):
    link_b = _LINK.format(n="b") if inertial else '<link name="b"/>'
    return (f'<robot name="arm"><link name="a"/>{link_b}{extra}'
            f'<joint name="j1" type="{joint_type}"><parent link="a"/><child link="b"/>'
            f'<axis xyz="0 0 1"/>{extra_joint}</joint></robot>')


def rejected(text, *parts):
    with pytest.raises(SpecError) as info:
        _quiet(read_urdf_text, text, "arm.urdf")
    message = str(info.value)
    assert message.startswith("arm.urdf: ")
    for part in parts:
        assert part in message, message
    return message


def test_billion_laughs_is_refused_unexpanded():
    bomb = ('<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">'
            + "".join(f'<!ENTITY lol{k} "{"&lol{};".format(k - 1 if k > 1 else "") * 10}">'
                      for k in range(1, 10))
            + ']><robot name="&lol9;"/>')
    rejected(bomb, "DTD or entities", "never expands")


def test_external_entity_is_not_fetched(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    text = (f'<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file://{secret}">]>'
            '<robot name="&x;"><link name="a"/></robot>')
    message = rejected(text, "DTD or entities")
    assert "TOPSECRET" not in message


@pytest.mark.parametrize("text, parts", [
    ("<robot><link name='a'>", ["not well-formed XML", "line 1"]),
    ("<model/>", ["root element is <model>", "expected <robot>"]),
    (_arm("floating"), ['<joint name="j1" type="floating">', "floating joint"]),
    (_arm("planar"), ['<joint name="j1" type="planar">', "planar joint"]),
    (_arm("screw"), ['<joint name="j1">', "'screw'", "revolute, continuous, prismatic, fixed"]),
    (_arm(extra_joint='<mimic joint="j0"/>'), ['<joint name="j1"><mimic joint="j0">',
                                                "on the chain a -> b", "is not supported",
                                                "--tip a", "remove the <mimic> element"]),
    (_arm().replace('value="1"', 'value="-2"'), ['<link name="b"><inertial><mass value>',
                                                 "negative"]),
    (_arm().replace('ixx="0.1"', 'ixx="-0.1"'), ['<link name="b"><inertial><inertia>',
                                                 "positive semi-definite"]),
    (_arm().replace('ixy="0"', 'ixy="0.5"'), ["<inertia>", "positive semi-definite"]),
    (_arm().replace('value="1"', 'value="heavy"'), ["<mass value>", "'heavy'"]),
    (_arm().replace('value="1"', 'value="nan"'), ["<mass value>", "'nan'"]),
    (_arm().replace('<mass value="1"/>', ''), ["<inertial><mass>", "missing"]),
    (_arm().replace(' iyz="0"', ''), ["<inertia>", "no iyz"]),
    (_arm().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'), ["<axis xyz>", "zero"]),
    (_arm().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 1"/>'), ["<axis xyz>", "3 numbers"]),
    (_arm("revolute", '<limit lower="1" upper="-1"/>'), ["<limit>", "lower 1 > upper -1"]),
    (_arm().replace('<child link="b"/>', '<child link="c"/>'), ['<child link="c">',
                                                                "not defined"]),
    (_arm().replace("</robot>", '<joint name="j1" type="fixed"><parent link="a"/>'
                                '<child link="b"/></joint></robot>'), ["defined twice"]),
    (_arm("fixed"), ["no moving joint"]),
])
def test_refusals(text, parts):
    rejected(text, *parts)


def test_branched_tree_needs_a_tip():
    text = ('<robot name="y"><link name="a"/>' + _LINK.format(n="left") + _LINK.format(n="right")
            + '<joint name="jl" type="revolute"><parent link="a"/><child link="left"/>'
            '<axis xyz="0 0 1"/></joint><joint name="jr" type="revolute"><parent link="a"/>'
            '<child link="right"/><axis xyz="0 0 1"/></joint></robot>')
    rejected(text, "branched tree", "--tip", "tips: left, right")
    chain = _quiet(read_urdf_text, text, "y.urdf", tip="right")
    assert [b.joint.name for b in chain.bodies] == ["jr"]
    with pytest.raises(SpecError, match="'nowhere' is not a link"):
        read_urdf_text(text, "y.urdf", tip="nowhere")
    with pytest.raises(SpecError, match="does not hang below"):
        read_urdf_text(text, "y.urdf", base="left", tip="right")


def test_moving_branch_off_the_chain_is_left_out_with_a_warning():
    text = ('<robot name="y"><link name="a"/>' + _LINK.format(n="arm") + _LINK.format(n="finger")
            + '<joint name="j" type="revolute"><parent link="a"/><child link="arm"/>'
            '<axis xyz="0 0 1"/></joint><joint name="f" type="prismatic"><parent link="arm"/>'
            '<child link="finger"/><axis xyz="1 0 0"/></joint></robot>')
    with pytest.warns(SpecWarning, match='joint name="f"'):
        chain = read_urdf_text(text, "y.urdf", tip="arm")
    assert chain.dropped == ("f",)


def test_continuous_limits_and_visuals():
    text = _arm("continuous", extra='<link name="c"><visual><geometry><mesh filename='
                '"package://x/y.stl"/></geometry></visual></link>').replace(
        "</robot>", '<joint name="t" type="fixed"><parent link="b"/><child link="c"/>'
        '<origin xyz="0 0 0.5"/></joint></robot>')
    robot = load_spec_text(spec_text(read_urdf_text(text, "arm.urdf")))
    assert robot.links[0].joint == "revolute" and robot.links[0].limits is None
    limited = load_spec_text(spec_text(read_urdf_text(
        _arm("revolute", '<limit lower="-1.5" upper="2" effort="1" velocity="1"/>'), "a.urdf")))
    assert limited.links[0].limits == (sp.Rational(-3, 2), 2)
    assert limited.links[0].velocity_limit == 1 and limited.links[0].torque_limit == 1


def test_velocity_and_effort_limits_are_imported():
    """``<limit velocity= effort=>`` become velocity_limit and torque_limit; 0 means none."""
    robot = load_spec_text(spec_text(read_urdf_text(
        _arm("revolute", '<limit lower="-1" upper="1" effort="87.5" velocity="2.175"/>'),
        "a.urdf")))
    assert robot.links[0].velocity_limit == sp.Rational(2175, 1000)
    assert robot.links[0].torque_limit == sp.Rational(175, 2)
    unbounded = load_spec_text(spec_text(read_urdf_text(
        _arm("revolute", '<limit lower="-1" upper="1" effort="0" velocity="0"/>'), "a.urdf")))
    assert unbounded.links[0].velocity_limit is None and unbounded.links[0].torque_limit is None
    with pytest.raises(SpecError, match=r'a.urdf: <joint name="j1"><limit velocity> is -2'):
        read_urdf_text(_arm("revolute", '<limit lower="-1" upper="1" effort="1" '
                                        'velocity="-2"/>'), "a.urdf")


def test_near_right_angle_rpy_warns_like_a_spec():
    text = _arm().replace('<axis', '<origin rpy="1.5708 0 0"/><axis')
    with pytest.warns(SpecWarning, match="1.5708 is 3.7e-6 from pi/2"):
        robot = load_spec_text(spec_text(read_urdf_text(text, "arm.urdf")))
    assert robot.links[0].origin[0][1][0] == sp.Rational(15708, 10000)
    exact = _arm().replace('<axis', '<origin rpy="1.5707963267948966 0 0"/><axis')
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpecWarning)
        robot = load_spec_text(spec_text(read_urdf_text(exact, "arm.urdf")))
    assert robot.links[0].origin[0][1][0] == sp.pi / 2


def test_near_right_angle_rpy_in_a_spec_is_the_dh_twist_warning():
    base = ("name: a\nconvention: {c}\nlinks:\n  - {{joint: revolute, {f}, mass: 1, "
            "com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]}}\n")
    with pytest.warns(SpecWarning) as dh:
        load_spec_text(base.format(c="standard", f="a: 0, alpha: 1.5708, d: 0, theta: 0"))
    with pytest.warns(SpecWarning) as placed:
        load_spec_text(base.format(c="urdf", f="axis: [0, 0, 1], origin: {rpy: [1.5708, 0, 0]}"))
    tail = lambda w: str(w[0].message).split(": ")[-1]
    assert tail(dh) == tail(placed) == ("1.5708 is 3.7e-6 from pi/2; write pi/2 for exact "
                                        "zeros (the value is used as written)")
    with pytest.raises(SpecError, match=r"origin.rpy\[roll\]: 1.5708 is 3.7e-6 from pi/2"):
        load_spec_text(base.format(c="urdf", f="axis: [0, 0, 1], origin: {rpy: [1.5708, 0, 0]}"),
                       strict=True)


def test_size_limit(monkeypatch, tmp_path):
    import symdyn.robot.urdf as urdf
    monkeypatch.setattr(urdf, "MAX_URDF_BYTES", 100)
    rejected(_arm(), "larger than 100 bytes")
    path = tmp_path / "arm.urdf"                  # a file: refused before it is read
    path.write_text(_arm())
    with pytest.raises(SpecError, match=r"^arm.urdf: the URDF is larger than 100 bytes"):
        urdf.read_urdf(path)


def test_external_dtd_is_not_fetched(tmp_path):
    """An external DTD (SYSTEM) and a parameter entity are refused, never read."""
    dtd = tmp_path / "evil.dtd"
    dtd.write_text('<!ENTITY name "FROM_THE_DTD">')
    for text in (f'<?xml version="1.0"?><!DOCTYPE robot SYSTEM "file://{dtd}">'
                 '<robot name="&name;"><link name="a"/></robot>',
                 f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY % p SYSTEM "file://{dtd}">'
                 '%p;]><robot name="&name;"><link name="a"/></robot>'):
        message = rejected(text, "DTD or entities")
        assert "FROM_THE_DTD" not in message


def _warnings_of(path, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = symdyn.load_robot(path, **kw)
    return robot, [str(w.message) for w in caught if issubclass(w.category, SpecWarning)]


def test_spec_warnings_and_errors_of_a_urdf_name_the_urdf_element(tmp_path):
    """A .urdf passed directly: the spec loader's warnings (triangle inequality, near-pi/2
    rpy) and strict errors name the URDF file and element, each said once."""
    text = _arm().replace('<inertia ixx="0.1" iyy="0.1" izz="0.1"',
                          '<origin rpy="0 1.5708 0"/><inertia ixx="0.1" iyy="0.1" izz="0.5"')
    text = text.replace('<axis', '<origin rpy="1.5708 0 0"/><axis')
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    robot, said = _warnings_of(path)
    assert said and all(m.startswith("arm.urdf: <") for m in said), said
    assert not any("field" in m.split(": ")[1] for m in said)
    joint_rpy = [m for m in said if m.startswith('arm.urdf: <joint name="j1"><origin rpy>: '
                                                 "1.5708 is 3.7e-6 from pi/2")]
    inertial_rpy = [m for m in said if m.startswith('arm.urdf: <link name="b"><inertial>'
                                                    "<origin rpy>: 1.5708 is 3.7e-6")]
    assert len(joint_rpy) == 1 and len(inertial_rpy) == 1, said
    assert any(m.startswith('arm.urdf: <link name="b"><inertial><inertia>: the inertia '
                            "breaks the triangle inequality") for m in said), said
    assert robot.warnings == tuple(dict.fromkeys(said))
    with pytest.raises(SpecError) as info:
        symdyn.load_robot(path, strict=True)
    assert str(info.value).startswith('arm.urdf: <joint name="j1"><origin rpy>: 1.5708 is')
    from click.testing import CliRunner

    from symdyn.cli.commands import main
    result = CliRunner().invoke(main, ["-q", "show", str(path), "--strict"])
    assert result.exit_code == 2 and '<joint name="j1"><origin rpy>' in result.output
    assert "Traceback" not in result.output
    result = CliRunner().invoke(main, ["import", str(path), "-o", str(tmp_path / "a.yaml")])
    assert result.exit_code == 0, result.output
    assert 'arm.urdf: <link name="b"><inertial><inertia>: the inertia breaks' in result.output
    assert result.output.count('<joint name="j1"><origin rpy>: 1.5708') == 1
    assert "link 1: field" not in result.output


def test_merged_body_is_named_by_its_links():
    from symdyn.robot.urdf_spec import urdf_element
    text = _arm(extra=_LINK.format(n="tool")).replace(
        "</robot>", '<joint name="t" type="fixed"><parent link="b"/><child link="tool"/>'
        '<origin xyz="0 0 0.5"/></joint></robot>')
    chain = read_urdf_text(text, "arm.urdf")
    assert urdf_element(chain, 1, "inertia") == ('the inertials of <link name="b">, '
                                                 '<link name="tool"> merged into the body '
                                                 'moved by <joint name="j1">')
    assert urdf_element(chain, 1, "axis") == '<joint name="j1"><axis xyz>'


def test_urdf_spec_fields_are_checked():
    base = "name: a\nconvention: urdf\nlinks:\n  - {joint: revolute, %s mass: 1, com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]}\n"
    with pytest.raises(SpecError, match="link 1: field axis: missing required field"):
        load_spec_text(base % "")
    with pytest.raises(SpecError, match="field a does not belong to a 'convention: urdf'"):
        load_spec_text(base % "axis: [0, 0, 1], a: 1,")
    with pytest.raises(SpecError, match="nonzero vector"):
        load_spec_text(base % "axis: [0, 0, 0],")
    with pytest.raises(SpecError, match="field origin does not belong"):
        load_spec_text(base.replace("urdf", "standard") % "a: 0, alpha: 0, d: 0, theta: 0, origin: {xyz: [0, 0, 0]},")
    robot = load_spec_text(base % "axis: [0, 3, 4], origin: [{xyz: [1, 0, 0]}, {rpy: [0, 0, pi/2]}],")
    assert robot.links[0].axis == (0, sp.Rational(3, 5), sp.Rational(4, 5))
    assert len(robot.links[0].origin) == 2


def test_cli_import_and_urdf_robot_argument(tmp_path):
    from click.testing import CliRunner

    from symdyn.cli.commands import main
    src = URDF_DIR / "iiwa14.urdf"
    out = tmp_path / "iiwa.yaml"
    result = CliRunner().invoke(main, ["-q", "import", str(src), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "# joint \"iiwa_joint_2\" <origin>" in out.read_text()
    bad = tmp_path / "bad.urdf"
    bad.write_text(_arm("floating"))
    result = CliRunner().invoke(main, ["-q", "import", str(bad)])
    assert result.exit_code == 2 and "floating" in result.output and "Traceback" not in result.output
    result = CliRunner().invoke(main, ["-q", "show", str(tmp_path / "y.urdf")])
    assert result.exit_code == 2
    result = CliRunner().invoke(main, ["-q", "show", str(src), "--tip", "iiwa_link_3", "--dh"])
    assert result.exit_code == 0, result.output
    assert "# modified DH" in result.output and "#   3: " in result.output
    assert "#   4: " not in result.output                     # the chain ends at link 3
    result = CliRunner().invoke(main, ["-q", "import", str(src), "--dh"])
    assert result.exit_code == 0 and "# standard DH" in result.output
    result = CliRunner().invoke(main, ["-q", "show", "puma560", "--tip", "x"])
    assert result.exit_code == 2 and "select the chain of a .urdf file" in result.output


def test_show_info_of_a_urdf_arm_gives_placements_and_dh_tables():
    """`show --info` of a convention: urdf spec prints its placements (not an all-zero DH
    table) and the DH tables the chain's axes allow."""
    from click.testing import CliRunner

    from symdyn.cli.commands import main
    result = CliRunner().invoke(main, ["-q", "show", "iiwa14", "--info"])
    assert result.exit_code == 0, result.output
    assert "URDF joint placements" in result.output and "urdf DH" not in result.output
    assert "[0, 0, 0.1575] / [0, 0, 0]" in result.output         # iiwa_joint_1 <origin>
    assert "# standard DH" in result.output and "# modified DH" in result.output
    # iiwa_joint_1 and _2 origins, 0.1575 + 0.2025 m, are d1 of the standard table
    assert "#   1: a 0, alpha pi/2, d 0.36, theta pi" in result.output


# --------------------------------------------------------------------- DH extraction

@pytest.mark.slow     # minutes each on a loaded machine; the 3-joint cases below are quick
@pytest.mark.parametrize("name", ["stanford", "puma560"])
def test_dh_extraction_gives_the_same_dynamics(name, rng):
    """DH tables found from the axis lines, inertials carried over: same M, C, G."""
    from symdyn.robot.dh_extract import dh_spec
    robot, original = _lagrange(name)
    for convention in ("standard", "modified"):
        other = NumericDynamics(symdyn.derive(dh_spec(robot, convention), "lagrange"))
        for _ in range(3):
            q, qd = rng.uniform(-2, 2, (2, robot.n))
            assert_close(other.M(q), original.M(q), 1e-12, what=f"{convention} M")
            assert_close(other.C(q, qd), original.C(q, qd), 1e-12, floor=1, what="C")
            assert_close(other.G(q), original.G(q), 1e-12, floor=1, what="G")


def test_dh_extraction_of_a_urdf_arm(rng):
    from symdyn.robot.dh_extract import dh_spec, dh_tables
    robot = _quiet(symdyn.load_robot, "iiwa14")
    tables = dh_tables(robot)
    assert tables["standard"].rows is not None and tables["modified"].rows is not None
    # kinematics: the DH spec's link frames carry the same centres of mass
    from symdyn.robot.kinematics import forward_kinematics
    dh = dh_spec(robot, "modified")
    q = sp.Matrix(rng.uniform(-1, 1, 7).round(3).tolist()).applyfunc(sp.nsimplify)
    a = forward_kinematics(robot, q).com_positions
    b = forward_kinematics(dh, q).com_positions
    for u, v in zip(a, b):
        assert max(abs(float(e)) for e in (u - v).evalf(30)) < 1e-25


def test_dh_extraction_says_which_axes_prevent_it():
    from symdyn.robot.dh_extract import dh_tables
    text = _arm().replace('<axis xyz="0 0 1"/>', '<origin xyz="0.1 0.2 0"/><axis xyz="1 1 0"/>')
    robot = load_spec_text(spec_text(read_urdf_text(text, "arm.urdf")))
    tables = dh_tables(robot)
    assert "base z axis and joint 1's axis" in tables["standard"].reason
    assert "base x axis and joint 1's axis are not perpendicular" in tables["modified"].reason
