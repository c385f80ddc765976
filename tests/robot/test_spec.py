"""The spec loader: every rejection rule with the message it must give, and what is accepted.

Each rejected spec asserts the parts of the message that matter: the file, the 1-based
link, the field, and what is allowed.
"""

from __future__ import annotations

import os
import time
import warnings

import pytest
import sympy as sp
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.fields import DEFAULT_GRAVITY, LINK_FIELDS, MAX_LINKS, MAX_SPEC_CHARS, TOP_FIELDS
from symdyn.robot.loader import bundled_robots, load_robot
from symdyn.robot.reader import load_spec_text
from symdyn.robot.spec import RobotSpec

SOURCE = "arm.yaml"
DROP = object()


def link(**fields) -> dict:
    """A valid revolute link (unit inertia, realisable), with fields replaced or dropped."""
    base = {"joint": "revolute", "a": 0.5, "alpha": "pi/2", "d": 0, "theta": 0, "mass": 2,
            "com": [0.25, 0, 0], "inertia": [1, 1, 1, 0, 0, 0]}
    base.update(fields)
    return {k: v for k, v in base.items() if v is not DROP}


def doc(links=None, **fields) -> dict:
    base = {"name": "arm", "convention": "standard",
            "links": [link()] if links is None else links}
    base.update(fields)
    return {k: v for k, v in base.items() if v is not DROP}


def text_of(data) -> str:
    return data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False)


def load(data, **kwargs) -> RobotSpec:
    return load_spec_text(text_of(data), source=SOURCE, **kwargs)


def rejected(data, *parts, link=None, field=None, **kwargs) -> SpecError:
    """Load, expect a SpecError naming the file, *link* and *field*, containing *parts*."""
    with pytest.raises(SpecError) as info:
        load(data, **kwargs)
    err = info.value
    message = str(err)
    assert isinstance(err, ValueError)
    assert err.source == SOURCE and message.startswith(SOURCE + ": ")
    assert err.link == link, message
    assert err.field == field, message
    if link is not None:
        assert f"link {link}: " in message
    if field is not None:
        assert f"field {field}: " in message
    for part in parts:
        assert part in message, f"{part!r} not in {message!r}"
    return err


# --------------------------------------------------------------------------- file level

@pytest.mark.parametrize("text, parts", [
    ("name: arm\nconvention: standard\n  bad: indent\n", ["not valid YAML", "line 3"]),
    ("name: arm\nconvention: standard\nlinks: [\n", ["not valid YAML", "line 4"]),
    ("name: arm\n\tconvention: standard\n", ["not valid YAML", "line 2", "'\\t'"]),
    ("name: arm\n---\nname: b\n", ["not valid YAML", "line 2", "single document"]),
    ("name: a\x00\n", ["not valid YAML", "#x0000"]),
])
def test_malformed_yaml(text, parts):
    rejected(text, *parts)


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "---\n"])
def test_empty_file(text):
    rejected(text, "the spec is empty", "name, convention and links")


@pytest.mark.parametrize("text, what", [
    ("- name: arm\n- convention: standard\n", "a list of 2 items"),
    ("just text\n", "'just text'"),
    ("42\n", "the number 42"),
])
def test_top_level_not_a_mapping(text, what):
    rejected(text, "top level", "mapping of fields", "name, description, convention", what)


def test_unknown_top_level_field():
    rejected(doc(gravitation=[0, 0, -9.81]), "unknown field", "did you mean gravity?",
             "allowed fields are name, description, convention, gravity, links, parameters, "
             "strict", field="gravitation")


def test_non_string_top_level_key():
    rejected("name: arm\nconvention: standard\n1: x\nlinks: []\n", "unknown field",
             field="1")


@pytest.mark.parametrize("missing", ["name", "convention", "links"])
def test_missing_top_level_field(missing):
    rejected(doc(**{missing: DROP}), "missing required field", missing,
             "required: name, convention, links", field=missing)


def test_duplicate_keys():
    rejected("name: arm\nconvention: standard\nname: other\nlinks: []\n",
             "duplicate key 'name'", "line 3")
    rejected("name: arm\nconvention: standard\nlinks:\n  - {joint: revolute, a: 1, a: 2}\n",
             "duplicate key 'a'", "line 4")


def test_merge_keys_are_not_duplicates():
    text = ("name: arm\nconvention: standard\nlinks:\n"
            "  - &base {joint: revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: 1,"
            " com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]}\n"
            "  - {<<: *base, a: 2}\n")
    robot = load(text)
    assert [l.a for l in robot.links] == [1, 2]


@pytest.mark.parametrize("value", [
    '!!python/object/apply:os.system ["echo pwned"]',
    "!!python/name:os.system",
    '!!python/object/new:subprocess.Popen [["echo", "pwned"]]',
    "!!python/module:os",
    "!custom 1",
])
def test_yaml_tags_that_construct_objects_are_refused(value, monkeypatch):
    called = []
    monkeypatch.setattr(os, "system", lambda *a: called.append(a))
    rejected(f"name: arm\nconvention: standard\nlinks:\n  - a: {value}\n",
             "not valid YAML", "line 4", "could not determine a constructor",
             "tags that construct objects are not allowed")
    assert called == []


_BLOCK_LINK = ("name: arm\nconvention: standard\nlinks:\n  - joint: revolute\n    a: {value}\n"
               "    alpha: 0\n    d: 0\n    theta: 0\n    mass: 1\n    com: [0, 0, 0]\n"
               "    inertia: [1, 1, 1, 0, 0, 0]\n")


def test_block_link_template_is_valid():
    assert load(_BLOCK_LINK.format(value="0.5")).links[0].a == sp.Rational(1, 2)


@pytest.mark.parametrize("value, part", [
    ("!!timestamp foo", "reads as a date"),         # PyYAML: AttributeError
    ("2001-13-45", "reads as a date"),              # PyYAML: ValueError (month 13)
    ("2001-12-14", "line 5, column 8"),
    ("!!bool maybe", "not a boolean"),              # PyYAML: KeyError
    ("!!int ten", "'ten' is not an integer"),       # PyYAML: ValueError
    ("=", "cannot read '='"),                       # PyYAML: no constructor for 'value'
    ("!!map x", "expected a mapping, but found scalar"),
    ("!!binary zz", "base64"),
    ("!!set {x, y}", "a value of type set"),
    ("!!omap [x, y]", "not valid YAML"),
    ("!!str 0.5", None),
])
def test_exotic_yaml_values_give_spec_error(value, part):
    text = _BLOCK_LINK.format(value=value)
    if part is None:
        assert load(text).links[0].a == sp.Rational(1, 2)
        return
    with pytest.raises(SpecError) as info:
        load(text)
    assert str(info.value).startswith(SOURCE + ": ") and part in str(info.value)


@pytest.mark.parametrize("text, parts", [
    ("? [1, 2]\n: 3\n", ["a mapping key must be a plain name"]),
    ("~: 3\n", ["mapping key nothing (null) is not a name"]),
])
def test_non_scalar_keys(text, parts):
    rejected(text, "not valid YAML", "line 1", *parts)


def test_deep_nesting_is_refused():
    rejected("name: " + "[" * 3000, "nested too deeply")


_BOMB = "[" + ", ".join(["&a0 [x, x, x, x, x, x, x, x, x]"] + [
    f"&a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, 9)]) + "]"
_REST = "alpha: 0, d: 0, theta: 0, mass: 1, com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]"


@pytest.mark.parametrize("text, field, link", [
    (f"parameters: {_BOMB}\nname: *a8\nconvention: standard\nlinks: [1]\n", "name", None),
    (f"parameters: {_BOMB}\nname: arm\ndescription: *a8\nconvention: standard\nlinks: [1]\n",
     "description", None),
    (f"parameters: {_BOMB}\nname: arm\nconvention: *a8\nlinks: [1]\n", "convention", None),
    (f"name: arm\nconvention: standard\nlinks:\n  - {{limits: {_BOMB}, joint: *a8, a: 0, "
     f"{_REST}}}\n", "joint", 1),
    (f"name: arm\nconvention: standard\nlinks:\n  - {{limits: {_BOMB}, joint: revolute, "
     f"a: *a8, {_REST}}}\n", "a", 1),
])
def test_alias_bomb_is_refused_quickly(text, field, link):
    # 9**9 list items by aliases: the message must describe the value, not print it
    start = time.perf_counter()
    err = rejected(text, "a list of 9 items", link=link, field=field)
    assert len(str(err)) < 400
    assert time.perf_counter() - start < 5


def test_very_long_input_is_refused():
    rejected("#" * (MAX_SPEC_CHARS + 1), "longer than 1,000,000 characters")
    long_value = "+".join(["1"] * 1500)
    rejected(doc([link(a=long_value)]), "longer than 2000 characters", link=1, field="a")


# --------------------------------------------------------------------------- name & choices

@pytest.mark.parametrize("name", ["Puma-560", "1arm", "my arm", "Puma560", "ARM", "arm!",
                                  "_arm", "arm\u00e9", "a" * 64, ""])
def test_robot_name_must_be_an_identifier(name):
    rejected(doc(name=name), "not allowed", "[a-z][a-z0-9_]*", "file and C symbol names",
             field="name")


@pytest.mark.parametrize("name", ["int", "double", "while", "return", "import", "lambda"])
def test_robot_name_must_not_be_a_keyword(name):
    rejected(doc(name=name), f"robot name {name!r} is a reserved word", field="name")


@pytest.mark.parametrize("value, what", [(560, "the number 560"), (None, "nothing"),
                                          (["arm"], "a list of 1 item"), (True, "a boolean")])
def test_robot_name_must_be_text(value, what):
    rejected(doc(name=value), what, "[a-z][a-z0-9_]*", field="name")


@pytest.mark.parametrize("value", ["distal", "Standard", "dh", 1, None])
def test_convention_names(value):
    rejected(doc(convention=value), "must be one of standard, modified", field="convention")


@pytest.mark.parametrize("value", ["rotary", "Revolute", "R", 1, None, ["revolute"]])
def test_joint_names(value):
    rejected(doc([link(), link(joint=value)]), "joint type must be one of revolute, prismatic",
             link=2, field="joint")


def test_parameters_choice():
    rejected(doc(parameters="symbolc"), "must be one of numeric, symbolic", "'symbolc'",
             field="parameters")


def test_strict_must_be_boolean():
    rejected(doc(strict=1), "expected true or false", "the number 1", field="strict")
    rejected(doc(strict="on please"), "expected true or false", field="strict")


def test_description_must_be_text():
    rejected(doc(description=["a", "b"]), "expected text", "a list of 2 items",
             field="description")


# --------------------------------------------------------------------------- links

def test_zero_link_robot():
    rejected(doc([]), "a robot needs at least one link", field="links")


def test_too_many_links():
    rejected(doc([link()] * (MAX_LINKS + 1)), f"at most {MAX_LINKS} links", field="links")
    assert load(doc([link()] * 7)).n == 7


@pytest.mark.parametrize("value, what", [({"joint": "revolute"}, "a mapping"), ("six", "'six'"),
                                          (None, "nothing")])
def test_links_must_be_a_list(value, what):
    rejected(dict(doc(), links=value), "expected a list of links", what, field="links")


@pytest.mark.parametrize("value, what", [(5, "the number 5"), ("revolute", "'revolute'"),
                                          (None, "nothing"), ([1, 2], "a list of 2 items")])
def test_link_must_be_a_mapping(value, what):
    rejected(doc([link(), value]), "expected a mapping of fields", "joint, a, alpha", what,
             link=2)


def test_unknown_link_field():
    rejected(doc([link(), link(), link(mas=2)]), "unknown field", "did you mean mass?",
             "allowed fields are joint, a, alpha, d, theta, mass, com, inertia, motor, "
             "friction, limits", link=3, field="mas")


def test_unknown_nested_fields():
    rejected(doc([link(motor={"inertia": 1e-4, "gear": 10, "ratio": 2})]), "unknown field",
             "allowed fields are inertia, gear", link=1, field="motor.ratio")
    rejected(doc([link(friction={"viscus": 1})]), "did you mean viscous?", link=1,
             field="friction.viscus")


@pytest.mark.parametrize("missing", ["joint", "a", "alpha", "d", "theta", "mass", "com",
                                     "inertia"])
def test_missing_link_field(missing):
    rejected(doc([link(), link(**{missing: DROP})]), "missing required field", missing,
             "required: joint, a, alpha, d, theta, mass, com, inertia", link=2, field=missing)


def test_several_missing_fields_are_listed():
    rejected(doc([{"joint": "prismatic"}]), "missing required fields a, alpha, d, theta, mass, "
             "com, inertia", link=1, field="a")


def test_missing_motor_gear():
    rejected(doc([link(motor={"inertia": 1e-4})]), "missing required field gear",
             link=1, field="motor.gear")


@pytest.mark.parametrize("field, value, what", [
    ("a", [1, 2], "a list of 2 items"),
    ("alpha", {"x": 1}, "a mapping"),
    ("d", True, "a boolean (true)"),
    ("theta", None, "nothing (null)"),
    ("mass", False, "a boolean (false)"),
    ("mass", None, "nothing (null)"),
])
def test_wrong_types(field, value, what):
    rejected(doc([link(**{field: value})]), "expected a number, an expression", "pi, sqrt",
             "parameter name", what, link=1, field=field)


def test_wrong_type_inside_a_list_names_the_entry():
    rejected(doc([link(com=[0, [1], 0])]), "a list of 1 item", link=1, field="com[y]")
    rejected(doc([link(inertia=[1, 1, 1, 0, None, 0])]), "nothing", link=1,
             field="inertia[Iyz]")
    rejected(doc([link(motor={"inertia": "x y", "gear": 1})]), "cannot read 'x y'", link=1,
             field="motor.inertia")


@pytest.mark.parametrize("field, value, expected, got", [
    ("com", [0, 0], "a list of 3 values [x, y, z]", "got 2 values"),
    ("com", 0, "a list of 3 values [x, y, z]", "got the number 0"),
    ("inertia", [1, 1, 1, 0, 0], "a list of 6 values [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]",
     "got 5 values"),
    ("inertia", [1] * 9, "a list of 6 values", "got 9 values"),
    ("limits", [-1, 0, 1], "a list of 2 values [lower, upper]", "got 3 values"),
    ("limits", 3, "a list of 2 values [lower, upper]", "got the number 3"),
])
def test_link_list_lengths(field, value, expected, got):
    rejected(doc([link(**{field: value})]), expected, got, link=1, field=field)


def test_gravity_length_and_entries():
    rejected(doc(gravity=[0, 0, -9.81, 0]), "a list of 3 values [x, y, z]", "got 4 values",
             field="gravity")
    rejected(doc(gravity=[0, 0, "g/"]), "cannot read 'g/'", field="gravity[z]")


def test_coulomb_length():
    rejected(doc([link(friction={"coulomb": [0.3]})]), "a list of 2 values [Tc+, Tc-]",
             "got 1 value", link=1, field="friction.coulomb")


@pytest.mark.parametrize("value", [-1, "-2*1", "-0.001", "1-sqrt(2)", "-pi"])
def test_negative_mass(value):
    rejected(doc([link(), link(mass=value)]), "the mass (kg) must be >= 0", link=2,
             field="mass")


def test_zero_and_symbolic_mass_are_accepted():
    robot = load(doc([link(mass=0), link(mass="m - 3")], parameters=["m"]))
    assert robot.links[0].mass == 0
    assert robot.links[1].mass == sp.Symbol("m") - 3


@pytest.mark.parametrize("inertia, shown", [
    ([1, 1, 1, 2, 0, 0], "eigenvalues -1, 1, 3"),
    ([-1, 1, 1, 0, 0, 0], "eigenvalues -1, 1, 1"),
    ([1, 1, 1, 0.9, -0.9, 0.9], "eigenvalues -0.8, 1.9, 1.9"),
    ([0, 0, 0, 0, 0, "1e-300"], "eigenvalues"),
])
def test_inertia_not_positive_semidefinite(inertia, shown):
    rejected(doc([link(), link(inertia=inertia)]), "is not positive semi-definite", shown,
             "every principal minor", "about the centre of mass", link=2, field="inertia")


def test_inertia_psd_with_symbolic_entries():
    # wholly symbolic: nothing can be decided, accepted
    robot = load(doc([link(inertia=["Ia", "Ia", "Ia", "Ib", 0, 0])], parameters=["Ia", "Ib"]))
    assert sp.Symbol("Ia") in robot.params
    # a constant principal minor that is negative is still an error
    rejected(doc([link(inertia=["Ia", -1, 1, 0, 0, 0])], parameters=["Ia"]),
             "not positive semi-definite", link=1, field="inertia")
    rejected(doc([link(inertia=["Ia", 1, 1, 0, 2, 0])], parameters=["Ia"]),
             "not positive semi-definite",
             link=1, field="inertia")


def test_inertia_exactness():
    # exactly singular (a thin rod) is positive semi-definite: no error, no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load(doc([link(inertia=[0, "1/12", "1/12", 0, 0, 0])]))
        load(doc([link(inertia=["sqrt(2)", "sqrt(2)", "2*sqrt(2)", 0, 0, 0])]))
    # a minor that is negative by 1e-30 is found (a float test would miss it), and, being
    # far inside the rounding tolerance relative to the inertia's scale (issue 9: CAD data
    # are rounded), accepted with a warning; strict mode asks for exact data
    with pytest.warns(SpecWarning, match="link 1: field inertia: .*rounding level"):
        load(doc([link(inertia=[1, 1, 1, "1 + 1e-30", 0, 0])]))
    rejected(doc([link(inertia=[1, 1, 1, "1 + 1e-30", 0, 0])]), "rounding level",
             "strict mode", link=1, field="inertia", strict=True)


@pytest.mark.parametrize("inertia, inequality", [
    ([1, 1, 3, 0, 0, 0], "Ixx + Iyy >= Izz fails (1 + 1 < 3)"),
    ([1, 3, 1, 0, 0, 0], "Ixx + Izz >= Iyy fails (1 + 1 < 3)"),
    ([0, 0.35, 0, 0, 0, 0], "Ixx + Izz >= Iyy fails (0 + 0 < 0.35)"),
    # axis moments fine, principal moments (1, 1, 2.5) are not: rotated 45 deg about x
    ([1, 1.75, 1.75, 0, -0.75, 0], "principal moments give I1 + I2 >= I3 fails (1 + 1 < 2.5)"),
])
def test_triangle_inequality_warns(inertia, inequality):
    with pytest.warns(SpecWarning) as record:
        robot = load(doc([link(), link(inertia=inertia)]))
    assert len(record) == 1
    message = str(record[0].message)
    assert message.startswith(f"{SOURCE}: link 2: field inertia: ")
    assert "triangle inequality" in message and inequality in message
    assert robot.warnings == (message,)


def test_triangle_inequality_is_an_error_when_strict():
    bad = doc([link(), link(inertia=[1, 1, 3, 0, 0, 0])])
    for data, kwargs in ((dict(bad, strict=True), {}), (bad, {"strict": True})):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            rejected(data, "triangle inequality", "Ixx + Iyy >= Izz fails", "strict mode",
                     link=2, field="inertia", **kwargs)


def test_strict_spec_without_problems_loads():
    robot = load(doc(strict=True))
    assert robot.strict and robot.warnings == ()
    assert load(doc(), strict=True).strict
    assert not load(doc()).strict


@pytest.mark.parametrize("motor, field, parts", [
    ({"inertia": 1e-4, "gear": 0}, "motor.gear", ["must not be zero", "may be negative"]),
    ({"inertia": 1e-4, "gear": "2 - 2"}, "motor.gear", ["must not be zero"]),
    ({"inertia": -1e-4, "gear": 10}, "motor.inertia", ["armature inertia Jm must be >= 0"]),
    ({"inertia": 1e-4, "gear": None}, "motor.gear", ["nothing"]),
    ("fast", "motor", ["expected a mapping of fields (inertia, gear)", "'fast'"]),
])
def test_motor_rules(motor, field, parts):
    rejected(doc([link(), link(motor=motor)]), *parts, link=2, field=field)


@pytest.mark.parametrize("friction, field, parts", [
    ({"viscous": -1e-3}, "friction.viscous", ["viscous friction coefficient B must be >= 0"]),
    ({"coulomb": [-0.1, -0.2]}, "friction.coulomb", ["[Tc+, Tc-] with Tc+ >= 0 >= Tc-",
                                                     "got [-0.1, -0.2]"]),
    ({"coulomb": [0.1, 0.2]}, "friction.coulomb", ["Tc+ >= 0 >= Tc-", "got [0.1, 0.2]"]),
    ({"coulomb": [0.1, "x/0"]}, "friction.coulomb[Tc-]", ["division by zero"]),
])
def test_friction_rules(friction, field, parts):
    rejected(doc([link(friction=friction)]), *parts, link=1, field=field)


@pytest.mark.parametrize("limits", [[1, 1], [2, 1], ["pi", "3"], ["pi/2", "-pi/2"]])
def test_limits_order(limits):
    rejected(doc([link(), link(limits=limits)]), "[lower, upper] with lower < upper",
             link=2, field="limits")


def test_symbolic_limits_are_accepted():
    robot = load(doc([link(limits=["-qmax", "qmax"])], parameters=["qmax"]))
    assert robot.links[0].limits == (-sp.Symbol("qmax"), sp.Symbol("qmax"))


@pytest.mark.parametrize("field", ["velocity_limit", "torque_limit"])
@pytest.mark.parametrize("value", [0, -1.5, "-pi", "0*2"])
def test_speed_and_torque_limits_must_be_positive(field, value):
    rejected(doc([link(), link(**{field: value})]), f"{field} must be > 0", link=2,
             field=field)


@pytest.mark.parametrize("field", ["velocity_limit", "torque_limit"])
@pytest.mark.parametrize("value, part", [([1, 2], "a list"), (True, "true"),
                                         ("fast", "fast")])
def test_speed_and_torque_limits_must_be_numbers(field, value, part):
    err = rejected(doc([link(**{field: value})]), link=1, field=field)
    assert part in str(err).lower()


def test_speed_and_torque_limits_are_read():
    robot = load(doc([link(velocity_limit=3.9, torque_limit="2*48.8"), link()]))
    assert robot.links[0].velocity_limit == sp.Rational(39, 10)
    assert robot.links[0].torque_limit == sp.Rational(488, 5)
    assert robot.links[1].velocity_limit is None and robot.links[1].torque_limit is None


# --------------------------------------------------------------------------- values

@pytest.mark.parametrize("field", ["a", "mass", "theta"])
def test_expression_trying_to_run_code(field, tmp_path, monkeypatch):
    marker = tmp_path / "pwned"
    called = []
    monkeypatch.setattr(os, "system", lambda *a: called.append(a))
    value = f'__import__("os").system("touch {marker}")'
    rejected(doc([link(), link(**{field: value})]), "cannot read", "not allowed",
             "pi, sqrt, sin, cos", link=2, field=field)
    assert not marker.exists() and called == []


@pytest.mark.parametrize("value, part", [
    ("os.system", "character '.'"),
    ("exp(1)", "only sqrt, sin and cos may be called"),
    ("eval(1)", "only sqrt, sin and cos may be called"),
    ("lambda", "reserved name"),
    ("q1", "reserved for joint variables"),
    ("int", "reserved name"),
])
def test_forbidden_expressions_in_a_list_entry(value, part):
    rejected(doc([link(com=[0, value, 0])]), "cannot read", part, link=1, field="com[y]")


@pytest.mark.parametrize("value, part", [
    ("1e400", "range of a double"),
    ("-1e400", "range of a double"),
    ("1e-400", "range of a double"),
    (".inf", "not a finite number"),
    ("-.inf", "not a finite number"),
    (".nan", "not a finite number"),
    ("1/0", "division by zero"),
    ("sqrt(-1)", "sqrt of a negative number"),
    ("9**9**9**9", "exponent must lie between"),
])
def test_non_finite_values(value, part):
    # written unquoted, so YAML's own float syntax (.inf, .nan) reaches the loader
    text = text_of(doc([link()])).replace("mass: 2", f"mass: {value}")
    start = time.perf_counter()
    rejected(text, part, link=1, field="mass")
    assert time.perf_counter() - start < 2


def test_huge_integers():
    rejected(text_of(doc([link()])).replace("mass: 2", "mass: " + "9" * 350), "range of a double",
             link=1, field="mass")
    rejected(text_of(doc([link()])).replace("mass: 2", "mass: " + "9" * 5000), "not valid YAML",
             "integer of more than 400 characters")


def test_yaml_numbers_are_read_exactly():
    text = text_of(doc([link()]))
    for written, value in (("0.4318", sp.Rational(2159, 5000)), ("200e-6", sp.Rational(1, 5000)),
                           ("1.5e-3", sp.Rational(3, 2000)), ("-62.6111",
                                                              sp.Rational(-626111, 10000)),
                           ("010", 10), ("0x10", 16), ("1_000", 1000), ("+3", 3),
                           ("160*pi/180", sp.Rational(8, 9) * sp.pi), ("'0.5'", sp.Rational(1, 2))):
        robot = load(text.replace("a: 0.5", f"a: {written}"))
        assert robot.links[0].a == value, written
        assert isinstance(robot.links[0].a, sp.Expr)
    assert load(text).links[0].alpha == sp.pi / 2


def test_values_are_exact_sympy_objects():
    robot = load(doc([link(a=0.4318, mass=17.4, inertia=[0.13, 0.524, 0.539, 0, 0, 0])]))
    values = [robot.links[0].a, robot.links[0].mass, *robot.links[0].inertia, *robot.gravity]
    assert all(isinstance(v, sp.Expr) and not v.has(sp.Float) for v in values)
    assert robot.links[0].mass == sp.Rational(87, 5)


def test_default_gravity():
    robot = load(doc())
    assert robot.gravity == (0, 0, sp.Rational(-981, 100)) == DEFAULT_GRAVITY
    assert all(isinstance(g, sp.Expr) for g in robot.gravity)
    assert load(doc(gravity=[0, "-9.81", 0])).gravity == (0, sp.Rational(-981, 100), 0)


# --------------------------------------------------------------------------- parameters

def test_symbols_become_params_in_order_of_first_appearance():
    data = doc([link(theta="t1", a="l10", d="l1 + l10", mass="m", com=["l1/2", 0, 0]),
                link(a="l2", mass="m", inertia=["I2", "I2", "I2", 0, 0, 0],
                     motor={"inertia": "Jm", "gear": "Gr"})],
               gravity=[0, 0, "-g"],
               parameters=["Gr", "Jm", "I2", "l2", "m", "t1", "l1", "l10", "g"])
    robot = load(data)
    assert [p.name for p in robot.params] == ["g", "l10", "l1", "t1", "m", "l2", "I2", "Jm", "Gr"]
    # the order is the canonical field order, not the order of keys in the file
    reordered = {k: data[k] for k in ("links", "gravity", "convention", "parameters", "name")}
    reordered["links"] = [dict(reversed(list(l.items()))) for l in data["links"]]
    assert load(reordered).params == robot.params
    assert robot.links[0].d == sp.Symbol("l1") + sp.Symbol("l10")


def test_an_undeclared_name_is_an_error_naming_link_and_field():
    rejected(doc([link(), link(mass="heavy")]), "'heavy' is not a declared parameter",
             "top-level parameters list declares it (parameters: [heavy])", link=2,
             field="mass")


@pytest.mark.parametrize("typo, declared, meant", [
    ("l2", ["L2", "l1"], "L2"),          # a change of case wins over a closer spelling
    ("lenght", ["length", "m"], "length"),
    ("mas2", ["mass2", "l1"], "mass2"),
])
def test_a_typo_of_a_declared_name_gets_did_you_mean(typo, declared, meant):
    used = [f"{d}" for d in declared]
    links = [link(a=used[0], mass=used[1]), link(d=typo)]
    rejected(doc(links, parameters=declared), f"'{typo}' is not a declared parameter "
             f"(did you mean {meant}?)", link=2, field="d")


def test_undeclared_names_in_gravity_and_vectors_name_the_entry():
    rejected(doc(gravity=[0, 0, "-g0"], parameters=["g"]), "(did you mean g?)",
             field="gravity[z]")
    rejected(doc([link(com=["l1/2", 0, 0])]), "'l1' is not a declared", link=1,
             field="com[x]")
    rejected(doc([link(motor={"inertia": 0, "gear": "Gr"})]), "'Gr' is not a declared",
             link=1, field="motor.gear")


def test_a_declared_name_no_value_uses_is_a_warning_and_an_error_if_strict():
    with pytest.warns(SpecWarning, match="field parameters: declares 'l2', which no value uses"):
        robot = load(doc([link(a="l1")], parameters=["l1", "l2"]))
    assert [p.name for p in robot.params] == ["l1"]
    rejected(doc([link(a="l1")], parameters=["l1", "l2"]), "declares 'l2', which no value uses",
             "strict mode", field="parameters", strict=True)


@pytest.mark.parametrize("parameters, parts, field", [
    (["l1", "l1"], ["'l1' is declared twice"], "parameters[2]"),
    (["l1", 3], ["expected a parameter name, got the number 3"], "parameters[2]"),
    (["q1"], ["reserved for joint variables"], "parameters[1]"),
    ("symbolc", ["must be one of numeric, symbolic, or a list", "did you mean symbolic?"],
     "parameters"),
    ({"l1": 1}, ["got a mapping"], "parameters"),
])
def test_bad_parameters_lists(parameters, parts, field):
    rejected(doc([link(a="l1")], parameters=parameters), *parts, field=field)


def test_parameters_list_with_symbolic_adds_the_inertial_ones():
    robot = load(doc([link(a="l1", mass=DROP, com=DROP, inertia=DROP)],
                     parameters=["symbolic", "l1"]))
    assert [p.name for p in robot.params][:3] == ["l1", "m1", "cx1"]
    assert len(robot.params) == 11
    assert load(doc(parameters="numeric")).params == load(doc(parameters=[])).params == ()


def test_params_that_cancel_are_not_params():
    assert load(doc([link(a="k - k + 1")])).params == ()


def test_parameters_symbolic_creates_ten_per_link():
    robot = load(doc([link(a=f"l{k}") for k in range(1, 7)],
                     parameters=["symbolic"] + [f"l{k}" for k in range(1, 7)]))
    names = [p.name for p in robot.params]
    inertial = [f"{b}{k}" for k in range(1, 7)
                for b in ("m", "cx", "cy", "cz", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")]
    assert len([n for n in names if not n.startswith("l")]) == 60
    assert [n for n in names if not n.startswith("l")] == inertial
    assert names[:11] == ["l1", "m1", "cx1", "cy1", "cz1", "Ixx1", "Iyy1", "Izz1", "Ixy1",
                          "Iyz1", "Ixz1"]
    third = robot.links[2]
    assert third.mass == sp.Symbol("m3")
    assert third.com == tuple(sp.symbols("cx3 cy3 cz3"))
    assert third.inertia == tuple(sp.symbols("Ixx3 Iyy3 Izz3 Ixy3 Iyz3 Ixz3"))
    assert third.inertia_matrix[0, 1] == sp.Symbol("Ixy3")


def test_parameters_symbolic_needs_no_inertial_fields_and_overrides_them():
    robot = load(doc([link(mass=DROP, com=DROP, inertia=DROP), link(mass=5)],
                     parameters="symbolic"))
    assert robot.links[1].mass == sp.Symbol("m2") and robot.n == 2
    # given values are overridden, but must still be valid values
    rejected(doc([link(mass="exp(1)")], parameters="symbolic"), "only sqrt, sin and cos",
             link=1, field="mass")
    rejected(doc([link(com=[0, 0])], parameters="symbolic"), "got 2 values", link=1,
             field="com")


@pytest.mark.parametrize("links, name, owner, at, field", [
    ([link(a="m2"), link()], "m2", 2, 1, "a"),                 # used before it is generated
    ([link(), link(d="Ixx1")], "Ixx1", 1, 2, "d"),             # used after it is generated
    ([link(), link(motor={"inertia": "cz2", "gear": 1})], "cz2", 2, 2, "motor.inertia"),
])
def test_names_generated_by_parameters_symbolic_are_reserved(links, name, owner, at, field):
    rejected(doc(links, parameters="symbolic"),
             f"parameter name '{name}' is generated by 'parameters: symbolic'",
             f"of link {owner}", "choose another name", link=at, field=field)


def test_generated_names_are_reserved_in_gravity():
    rejected(doc(parameters="symbolic", gravity=[0, 0, "m1"]), "'m1' is generated",
             field="gravity[z]")


def test_generated_names_are_free_in_numeric_mode():
    robot = load(doc([link(mass="m1", a="Ixx1")], parameters=["m1", "Ixx1"]))
    assert [p.name for p in robot.params] == ["Ixx1", "m1"]


# --------------------------------------------------------------------------- substitute

def _bar():
    return load(doc([link(a="l", mass="m", inertia=["J", "J", "J", 0, 0, 0])],
                    parameters=["l", "m", "J"]))


def test_substitute():
    robot = _bar()
    assert [p.name for p in robot.params] == ["l", "m", "J"]
    done = robot.substitute({sp.Symbol("l"): 1, "m": 0.1, sp.Symbol("J", real=True): "2/3"})
    assert done.params == ()
    assert done.links[0].a == 1 and done.links[0].mass == sp.Rational(1, 10)
    assert done.links[0].inertia[:3] == (sp.Rational(2, 3),) * 3
    assert robot.params == tuple(sp.symbols("l m J"))          # the original is unchanged
    renamed = robot.substitute({"m": "2*k", "l": sp.Symbol("a1") + 1})
    assert [p.name for p in renamed.params] == ["a1", "k", "J"]
    assert renamed.links[0].a == sp.Symbol("a1") + 1


def test_substitute_refuses_bad_keys_and_values(tmp_path):
    robot = _bar()
    with pytest.raises(SpecError, match=r"'x' is not a free parameter .*: l, m, J"):
        robot.substitute({"x": 1})
    with pytest.raises(SpecError, match="range of a double"):
        robot.substitute({"l": "1e400"})
    with pytest.raises(SpecError, match="not a finite number"):
        robot.substitute({"l": float("nan")})
    with pytest.raises(SpecError, match="reserved for joint variables"):
        robot.substitute({"l": sp.Symbol("q1")})
    marker = tmp_path / "pwned"
    with pytest.raises(SpecError, match="not allowed"):
        robot.substitute({"l": f"__import__('os').system('touch {marker}')"})
    assert not marker.exists()
    with pytest.raises(SpecError) as info:
        robot.substitute({"m": -1})
    assert str(info.value) == f"{SOURCE}: link 1: field mass: the mass (kg) must be >= 0, got -1"


def test_substitute_checks_the_new_values():
    robot = _bar()
    with pytest.raises(SpecError, match="not positive semi-definite"):
        robot.substitute({"J": -1})
    tri = load(doc([link(inertia=["Ia", "Ia", "Ic", 0, 0, 0])], parameters=["Ia", "Ic"]))
    with pytest.warns(SpecWarning, match="link 1: field inertia: .*Ixx \\+ Iyy >= Izz"):
        out = tri.substitute({"Ia": 1, "Ic": 3})
    assert len(out.warnings) == 1


# --------------------------------------------------------------------------- files

def test_load_robot_from_a_file(tmp_path):
    path = tmp_path / "myarm.yaml"
    path.write_text(text_of(doc()), encoding="utf-8")
    robot = load_robot(path)
    assert robot.name == "arm" and robot.source == str(path)   # the path as given
    assert load_robot(str(path)) == robot
    assert load_robot(robot) is robot


def test_file_errors_name_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(text_of(doc([link(mas=1)])), encoding="utf-8")
    with pytest.raises(SpecError) as info:
        load_robot(path)
    assert str(info.value).startswith(f"{path}: link 1: field mas: unknown field")


def test_file_that_does_not_exist(tmp_path):
    missing = tmp_path / "nothere.yaml"
    with pytest.raises(SpecError) as info:
        load_robot(missing)
    assert str(info.value).startswith(f"{missing}: file not found")


def test_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin.yaml"
    path.write_bytes("name: arm\ndescription: caf\u00e9\n".encode("latin-1"))
    with pytest.raises(SpecError) as info:
        load_robot(path)
    assert str(info.value).startswith(f"{path}: the file is not UTF-8 text (byte 0xe9 at "
                                      "position 26)")
    with pytest.raises(SpecError, match="not UTF-8 text"):
        load_spec_text(b"name: \xff\n", source=SOURCE)


def test_directory_is_not_a_spec(tmp_path):
    with pytest.raises(SpecError, match="is a directory"):
        load_robot(tmp_path)


@pytest.mark.parametrize("name", ["nosuchbot", "Puma560"])
def test_unknown_bundled_name_lists_the_bundled_robots(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SpecError) as info:
        load_robot(name)
    message = str(info.value)
    assert f"no bundled robot named {name!r}" in message and "bundled robots are" in message
    for bundled in bundled_robots():
        assert bundled in message


def test_bundled_puma560_warns_on_links_1_and_3():
    with pytest.warns(SpecWarning) as record:
        robot = load_robot("puma560")
    assert robot.n == 6 and robot.source == "symdyn/robots/puma560.yaml"
    linked = sorted(str(w.message).split(": ")[1] for w in record)
    assert linked == ["link 1", "link 3"]
    with pytest.raises(SpecError, match="link 1: field inertia: .*triangle inequality"):
        load_robot("puma560", strict=True)


@pytest.mark.parametrize("name", bundled_robots())
def test_every_bundled_robot_loads(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpecWarning)
        robot = load_robot(name)
    assert robot.name == name and robot.n >= 1


# --------------------------------------------------------------------------- properties

_SCALARS = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 400, 10 ** 400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(alphabet="0123456789.eE+-*/() abclmpqsxI_'\"[]:#&*!%@`{},\\\n\t", max_size=15),
    st.sampled_from(["pi/2", "revolute", "prismatic", "standard", "modified", "symbolic",
                     "numeric", "m1", "Ixx2", "q1", "1e400", "-0.5", "exp(1)", "sqrt(-1)",
                     "0", "1/0", "arm", "9**9**9"]))
_KEYS = st.sampled_from(TOP_FIELDS + LINK_FIELDS + ("inertia", "gear", "viscous", "coulomb",
                                                    "mas", "x"))
_VALUES = st.recursive(_SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=7), st.dictionaries(_KEYS, inner, max_size=6)), max_leaves=15)


@st.composite
def _documents(draw):
    """A valid spec, then some of its fields (top level or in links) replaced at random."""
    links = [link(joint=draw(st.sampled_from(["revolute", "prismatic"])))
             for _ in range(draw(st.integers(1, 3)))]
    numbers = st.one_of(st.integers(-3, 3), st.sampled_from(
        ["0.5", "-0.5", "0.35", "pi", "sqrt(2)", "1e-300", "1e300", "l1", "-l1", "2/3"]))
    for entry in links:
        if draw(st.booleans()):
            entry["inertia"] = draw(st.lists(numbers, min_size=6, max_size=6))
        if draw(st.booleans()):
            entry["mass"] = draw(numbers)
        for key, value in draw(st.dictionaries(
                st.sampled_from(LINK_FIELDS + ("mas",)), _VALUES, max_size=3)).items():
            entry[key] = value
        if draw(st.booleans()):
            entry.pop(draw(st.sampled_from(sorted(entry))), None)
    data = doc(links)
    for key, value in draw(st.dictionaries(st.sampled_from(TOP_FIELDS + ("extra",)), _VALUES,
                                           max_size=2)).items():
        data[key] = value
    return data


def _only_spec_errors(text):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpecWarning)
        try:
            robot = load_spec_text(text, source=SOURCE)
        except SpecError as err:
            assert str(err).startswith(SOURCE + ": ")
        else:
            assert isinstance(robot, RobotSpec) and robot.n >= 1


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_documents())
def test_random_documents_give_only_spec_errors(data):
    _only_spec_errors(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet="name:conventiolks -[]{}0123456789.\n\t#&*!|>'\"?,~=<@%`\\",
               max_size=80))
def test_random_text_gives_only_spec_errors(text):
    _only_spec_errors(text)


_VALID_TEXT = text_of(doc([link(motor={"inertia": "200e-6", "gear": -62.6111},
                                 friction={"viscous": 1.48e-3, "coulomb": [0.395, -0.435]},
                                 limits=["-pi", "pi"]),
                            link(joint="prismatic", inertia=[1, 1, 1.5, 0, 0, 0])],
                           gravity=[0, 0, -9.81], description="two links"))


@st.composite
def _mutated_texts(draw):
    """A valid spec text with a few characters deleted, inserted or replaced."""
    text = _VALID_TEXT
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(text)))
        new = draw(st.text(alphabet=" -:[]{},\n#&*!|>'\"?.0123456789eE+/()pq_x\t\u00e9",
                           max_size=3))
        cut = draw(st.integers(0, 3))
        text = text[:at] + new + text[at + cut:]
    return text


def test_the_mutated_texts_start_valid():
    assert load(_VALID_TEXT).n == 2


@settings(max_examples=150, deadline=None)
@given(_mutated_texts())
def test_mutated_specs_give_only_spec_errors(text):
    _only_spec_errors(text)
