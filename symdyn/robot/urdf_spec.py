"""Write a URDF chain as a commented ``convention: urdf`` spec, and load URDF files.

Every number in the written spec carries a comment saying which URDF element it
came from; values the importer computed (a body merged from several links
through fixed joints) say which links they combine. The spec is plain YAML read
by the ordinary spec loader, so a ``.urdf`` path and the spec written from it
give the same :class:`~symdyn.robot.spec.RobotSpec`.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import replace
from decimal import Decimal, localcontext
from pathlib import Path

import sympy as sp

from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.expressions import RESERVED_NAMES, parse_with_symbols
from symdyn.robot.mass_properties import inertia_entries
from symdyn.robot.reader import load_spec_text
from symdyn.robot.spec import RobotSpec
from symdyn.robot.urdf import read_urdf
from symdyn.robot.urdf_chain import UrdfChain, Value, merged_inertial
from symdyn.robot.urdf_numbers import PLAIN_DIGITS, is_right_angle, plain_numbers

__all__ = ["spec_text", "load_urdf", "exact_text", "urdf_element", "in_urdf", "chain_spec"]


def exact_text(value: sp.Expr) -> str:
    """Spec text of an exact value: a terminating decimal, ``p/q``, or an expression.

    Examples
    --------
    >>> exact_text(sp.Rational(333, 1000)), exact_text(sp.Rational(1, 3)), exact_text(-sp.pi / 2)
    ('0.333', '1/3', '-pi/2')
    """
    value = sp.sympify(value)
    if value.is_Integer:
        return str(value)
    if value.is_Rational:
        q = value.q
        twos_fives = q
        for prime in (2, 5):
            while twos_fives % prime == 0:
                twos_fives //= prime
        if twos_fives == 1 and len(str(q)) <= 40:
            with localcontext() as ctx:
                ctx.prec = 200
                text = format(Decimal(value.p) / Decimal(q), "f")
            return text
        return f"{value.p}/{value.q}"
    text = sp.sstr(value, full_prec=True)
    parsed, _ = parse_with_symbols(text)
    if sp.simplify(parsed - value) != 0:          # never write what reads back differently
        raise ValueError(f"cannot write {value} exactly as spec text")
    return text


def _value(v: Value) -> str:
    return exact_text(v.value)


def _list(values) -> str:
    return "[" + ", ".join(_value(v) if isinstance(v, Value) else exact_text(v)
                           for v in values) + "]"


def _snapped_note(values) -> str:
    snapped = {v.text: exact_text(v.value) for v in values if v.snapped}
    if not snapped:
        return ""
    return "; " + ", ".join(f"{text} read as {exact}" for text, exact in snapped.items())


def robot_name(name: str) -> str:
    """A spec robot name ([a-z][a-z0-9_]*) made from a URDF robot name."""
    text = re.sub(r"[^a-z0-9_]+", "_", name.lower()).strip("_")[:60] or "robot"
    if not text[0].isalpha():
        text = "r_" + text
    if text in RESERVED_NAMES:
        text += "_arm"
    return text


def spec_text(chain: UrdfChain, name: str | None = None) -> str:
    """The commented YAML spec of a URDF chain.

    Examples
    --------
    >>> from symdyn.robot.urdf import read_urdf_text
    >>> chain = read_urdf_text('''<robot name="Pendulum">
    ...   <link name="base"/>
    ...   <link name="arm"><inertial><mass value="2"/><origin xyz="0 0 -0.5"/>
    ...     <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" iyz="0" ixz="0"/></inertial></link>
    ...   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
    ...     <axis xyz="0 1 0"/></joint>
    ... </robot>''', "pendulum.urdf")
    >>> print(spec_text(chain).split("links:")[1])  # doctest: +NORMALIZE_WHITESPACE
      - joint: revolute             # joint "hinge" (continuous)
        origin:
          - {xyz: [0, 0, 0], rpy: [0, 0, 0]}   # joint "hinge" <origin>
        axis: [0, 1, 0]             # joint "hinge" <axis xyz>
        mass: 2                     # link "arm" <inertial><mass value>
        com: [0, 0, -0.5]           # link "arm" <inertial><origin xyz>
        inertia: [0.1, 0.1, 0.01, 0, 0, 0]   # link "arm" <inertia> ixx iyy izz ixy iyz ixz
    <BLANKLINE>
    """
    lines = []
    first_line = " ".join(chain.notes[0].split()) if chain.notes else ""
    first_line = re.split(r"(?<=\.)\s", first_line)[0][:200].replace("#", "")
    for note in chain.notes:
        for line in note.splitlines():
            lines.append(("# " + line.strip()).rstrip())
    if chain.notes:
        lines.append("#")
    lines += [f"# Imported by `symdyn import` from {chain.source} (URDF robot "
              f"\"{chain.robot}\"), the serial chain {chain.base} -> {chain.tip}.",
              "# Joint i's frame is the previous link frame moved by its origin placements",
              "# (xyz in m, then rpy in rad as Rz(yaw) Ry(pitch) Rx(roll)); the joint turns",
              "# about / slides along its axis in that frame; com and inertia (kg m^2, about",
              "# the centre of mass) are in the link frame unless inertia_rpy turns them.",
              "# Fixed joints are merged into the moving body they carry; visual and",
              "# collision geometry is ignored."]
    if chain.dropped:
        lines.append("# Left out (moving joints off the chain): " + ", ".join(chain.dropped))
    lines += [f"name: {name or robot_name(chain.robot)}",
              "description: >-\n  " + (first_line + " " if first_line else "")
              + f"Imported from {chain.source} (URDF robot \"{chain.robot}\"), "
              f"chain {chain.base} -> {chain.tip}.",
              "convention: urdf",
              "gravity: [0, 0, -9.81]          # m/s^2; a URDF gives none: -z of the base "
              f"link \"{chain.base}\"",
              "links:"]
    for body in chain.bodies:
        joint = body.joint
        kind = "continuous" if joint.continuous else joint.kind
        lines.append(f"  - joint: {joint.kind:<20} # joint \"{joint.name}\" ({kind})")
        lines.append("    origin:")
        for p in body.origin:
            where = (f"joint \"{p.joint}\" <origin>" if p.joint == joint.name
                     else f"fixed joint \"{p.joint}\" <origin>")
            lines.append(f"      - {{xyz: {_list(p.xyz)}, rpy: {_list(p.rpy)}}}   # {where}"
                         + _snapped_note(p.xyz + p.rpy))
        lines.append(f"    axis: {_list(joint.axis):<22} # joint \"{joint.name}\" <axis xyz>")
        lines += _inertial_lines(body)
        if joint.limits:
            lines.append(f"    limits: {_list(joint.limits):<20} # joint \"{joint.name}\" "
                         "<limit lower upper>")
        for key, value, attribute in (("velocity_limit", joint.velocity_limit, "velocity"),
                                      ("torque_limit", joint.torque_limit, "effort")):
            if value is not None:
                lines.append(f"    {key}: {_value(value):<{26 - len(key)}} # joint "
                             f"\"{joint.name}\" <limit {attribute}>")
    lines += _tool_lines(chain)
    return "\n".join(lines) + "\n"


def _tool_lines(chain: UrdfChain) -> list[str]:
    """The ``tool`` field: the fixed joints from the last moving body to the tip link."""
    if not chain.tool:
        return []
    lines = [f"tool:                            # link \"{chain.tip}\" in the last link frame"]
    for p in chain.tool:
        lines.append(f"  - {{xyz: {_list(p.xyz)}, rpy: {_list(p.rpy)}}}   # fixed joint "
                     f"\"{p.joint}\" <origin>" + _snapped_note(p.xyz + p.rpy))
    return lines


def _inertial_lines(body) -> list[str]:
    """The mass, com and inertia lines of one body, by the policy of :mod:`.urdf_numbers`."""
    parts = body.parts
    if not parts:
        return ["    mass: 0                      # no <inertial> on this body: massless",
                "    com: [0, 0, 0]",
                "    inertia: [0, 0, 0, 0, 0, 0]"]
    if len(parts) == 1 and not parts[0].path:
        part = parts[0]
        where = f"link \"{part.link}\""
        lines = [f"    mass: {_value(part.mass):<22} # {where} <inertial><mass value>",
                 f"    com: {_list(part.com):<23} # {where} <inertial><origin xyz>"]
        if all(is_right_angle(v.value) for v in part.rpy):
            lines.append(f"    inertia: {_list(part.inertia)}   # {where} <inertia> "
                         "ixx iyy izz ixy iyz ixz")
            if any(v.value != 0 for v in part.rpy):
                lines.append(f"    inertia_rpy: {_list(part.rpy)}   # {where} <inertial>"
                             "<origin rpy>" + _snapped_note(part.rpy))
            return lines
        _, _, inertia = merged_inertial(parts)
        values, rounded = plain_numbers(inertia_entries(inertia))
        rpy = " ".join(v.text for v in part.rpy)
        return lines + [f"    # {where} <inertia> turned from its <inertial><origin rpy=\"{rpy}\">"
                        " into the link frame",
                        f"    # (R I R^T){_rounding_note(rounded)}",
                        f"    inertia: {_list(values)}"]
    mass, com, inertia = merged_inertial(parts)
    com, com_rounded = plain_numbers(com)
    values, rounded = plain_numbers(inertia_entries(inertia))
    names = ", ".join(f"\"{p.link}\"" for p in parts)
    fixed = sorted({pl.joint for p in parts for pl in p.path})
    via = f" through fixed joint{'s' if len(fixed) > 1 else ''} " + ", ".join(
        f"\"{j}\"" for j in fixed) if fixed else ""
    return [f"    # links {names} merged{via}: masses added, centre of mass and inertia",
            "    # carried into this link frame (rotations, parallel-axis theorem)"
            + _rounding_note(com_rounded or rounded),
            f"    mass: {exact_text(mass)}",
            f"    com: {_list(com)}",
            f"    inertia: {_list(values)}"]


def _rounding_note(rounded: bool) -> str:
    if not rounded:
        return ", exact"
    return (f";\n    # plain numbers: {PLAIN_DIGITS}-significant-digit evaluations of the exact "
            "values, whose\n    # decimal angles give no rational value (symdyn.robot.urdf_numbers)")


def load_urdf(path: str | Path, base: str | None = None, tip: str | None = None,
              strict: bool = False) -> RobotSpec:
    """Load the serial chain of a URDF file as a :class:`~symdyn.robot.spec.RobotSpec`.

    The chain is written as spec text by :func:`spec_text` and read by the
    ordinary spec loader, so every rule of a spec applies to it; its errors and
    warnings name the URDF file and element (:func:`urdf_element`), not the link
    and field of spec text the user never saw.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        chain = read_urdf(path, base=base, tip=tip)
    robot, _ = chain_spec(chain, strict=strict, earlier=caught)
    return robot


def chain_spec(chain: UrdfChain, name: str | None = None, strict: bool = False,
               earlier=()) -> tuple[RobotSpec, str]:
    """The spec of *chain* and its text; warnings and errors name the URDF element.

    *earlier* are warning records of reading the chain, said again (once each)
    with the spec loader's own.
    """
    text = spec_text(chain, name=name)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            robot = load_spec_text(text, source=chain.source, strict=strict)
        except SpecError as exc:
            raise in_urdf(exc, chain) from None
    said, texts = set(), []
    for record in list(earlier) + list(caught):
        if not issubclass(record.category, SpecWarning):
            warnings.warn_explicit(record.message, record.category, record.filename,
                                   record.lineno)
            continue
        message = _urdf_warning(str(record.message), chain, chain.source)
        key = message.split(" (link ")[0]           # the reader may have said it already
        if key not in said:
            said.add(key)
            texts.append(message)
            warnings.warn(message, SpecWarning, stacklevel=3)
    return replace(robot, warnings=tuple(texts)), text


_FIELD = re.compile(r"^(?P<name>[a-z_]+)(\[(?P<index>\d+)\])?(\.(?P<sub>[a-z]+))?"
                    r"(\[(?P<part>[a-z]+)\])?$")
_INERTIAL = {"mass": "<inertial><mass value>", "com": "<inertial><origin xyz>",
             "inertia": "<inertial><inertia>", "inertia_rpy": "<inertial><origin rpy>"}


def urdf_element(chain: UrdfChain, link: int | None, field: str | None) -> str | None:
    """The URDF element a field of link *link* (1-based) of the imported spec came from.

    Examples
    --------
    >>> from symdyn.robot.urdf import read_urdf_text
    >>> chain = read_urdf_text('<robot name="p"><link name="base"/><link name="arm">'
    ...     '<inertial><mass value="2"/><inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" '
    ...     'iyz="0" ixz="0"/></inertial></link><joint name="hinge" type="continuous">'
    ...     '<parent link="base"/><child link="arm"/></joint></robot>', "p.urdf")
    >>> urdf_element(chain, 1, "inertia"), urdf_element(chain, 1, "origin[1].rpy[pitch]")
    ('<link name="arm"><inertial><inertia>', '<joint name="hinge"><origin rpy>')
    """
    if link is None or not 1 <= link <= len(chain.bodies):
        return None
    body = chain.bodies[link - 1]
    match = _FIELD.match(field or "")
    name = match.group("name") if match else None
    if name == "origin":
        index = int(match.group("index") or 1) - 1
        joint = body.origin[index].joint if index < len(body.origin) else body.joint.name
        sub = f' {match.group("sub")}' if match.group("sub") else ""
        return f'<joint name="{joint}"><origin{sub}>'
    if name in ("axis", "limits", "velocity_limit", "torque_limit"):
        tag = {"axis": "<axis xyz>", "limits": "<limit>", "velocity_limit": "<limit velocity>",
               "torque_limit": "<limit effort>"}[name]
        return f'<joint name="{body.joint.name}">{tag}'
    if name in _INERTIAL:
        if not body.parts:
            return f'<link name="{body.link}"> (no <inertial>: massless)'
        if len(body.parts) == 1 and not body.parts[0].path:
            return f'<link name="{body.parts[0].link}">{_INERTIAL[name]}'
        links = ", ".join(f'<link name="{p.link}">' for p in body.parts)
        return (f"the inertials of {links} merged into the body moved by "
                f'<joint name="{body.joint.name}">')
    return f'<joint name="{body.joint.name}"> and its child <link name="{body.link}">'


def in_urdf(error: SpecError, chain: UrdfChain) -> SpecError:
    """*error* of the spec loader on an imported chain, naming the URDF element."""
    element = urdf_element(chain, error.link, error.field)
    if element is None:
        return SpecError(error.message, source=chain.source)
    return SpecError(f"{element}: {error.message} (link {error.link}, field {error.field} "
                     "of the imported spec)", source=chain.source)


def _urdf_warning(text: str, chain: UrdfChain, source: str) -> str:
    """A spec-loader warning (``SOURCE: link K: field F: message``) in URDF terms."""
    match = re.match(rf"^{re.escape(source)}: link (\d+): field ([^:]+): (.*)$", text, re.S)
    if not match:
        return text
    link, field, message = int(match.group(1)), match.group(2), match.group(3)
    return (f"{source}: {urdf_element(chain, link, field)}: {message} (link {link}, field "
            f"{field} of the imported spec)")
