"""Read a URDF robot description into a serial chain of moving bodies.

The XML is parsed by :mod:`defusedxml` with DTDs, entity declarations and external
references forbidden (so neither "billion laughs" nor an external entity is ever
expanded or fetched) and at most :data:`MAX_URDF_BYTES` long. Then:

* the kinematic tree is built from ``<joint>`` elements (``parent``/``child``
  links); the chain is the path from the base (the root link, or ``base=``) to the
  tip (``tip=``, or the only leaf of an unbranched tree; a branched tree without a
  tip is refused with the list of its tips);
* ``continuous`` joints are revolute; ``fixed`` joints are merged: a link fixed to
  a moving body becomes part of it (its mass added, its centre of mass and inertia
  carried over by the parallel-axis theorem and the rotation of its frame), a
  chain of fixed joints between two moving ones becomes a chain of placements;
* ``floating`` and ``planar`` joints are refused, naming the element; moving joints
  that branch off the chain are left out with a warning, mimic joints among them; a
  ``<mimic>`` joint on the chain is refused with the ways round it (a ``--tip``
  before it, or its own coordinate);
* a moving body with no ``<inertial>`` (on its link or a link fixed to it: a
  kinematics-only URDF) is massless, with one warning listing such links;
* ``<visual>``, ``<collision>``, meshes, materials, transmissions and Gazebo tags
  are ignored;
* numbers are read exactly (``0.333`` is 333/1000) and angles snapped by the
  exactness policy of :mod:`symdyn.robot.urdf_numbers`: within
  :data:`SNAP_TOLERANCE` of a multiple of π/12 (``1.5707963267948966``, what
  xacro writes for ``${pi/2}``) an angle is that multiple, and the spec says so;
  an angle merely near a multiple of π/2 (``1.5708``) is kept as written, with
  the same warning as in a spec (:func:`symdyn.robot.angles.near_right_angle`).

:func:`read_urdf` returns a :class:`UrdfChain`; :mod:`symdyn.robot.urdf_spec` writes it
as a commented ``convention: urdf`` spec.
"""

from __future__ import annotations

import re
import warnings
from decimal import Decimal, InvalidOperation
from fractions import Fraction
from pathlib import Path

import sympy as sp

from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.angles import near_right_angle
from symdyn.robot.mass_properties import inertia_matrix
from symdyn.robot.urdf_chain import Part, Placement, UrdfBody, UrdfChain, UrdfJoint, Value
from symdyn.robot.urdf_numbers import SNAP_TOLERANCE, snapped_angle

__all__ = ['read_urdf', 'read_urdf_text', 'MAX_URDF_BYTES', 'SNAP_TOLERANCE']


#: Largest URDF accepted (bytes); description packages' URDFs are 10–100 kB.
MAX_URDF_BYTES = 5_000_000


_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d{1,3})?$", re.ASCII)


_MAX_NUMBER_CHARS = 60


# --------------------------------------------------------------------------- XML

def read_urdf(path: str | Path, base: str | None = None, tip: str | None = None
              ) -> UrdfChain:
    """Read the serial chain base → tip of a URDF file.

    Parameters
    ----------
    path : str or Path
    base, tip : str, optional
        Link names. Default base: the root link; default tip: the only leaf
        (required when the tree branches).

    Raises
    ------
    SpecError
        Naming the file and the URDF element, for every rule of the module.
    """
    path = Path(path)
    source = path.name
    try:
        size = path.stat().st_size
        if size > MAX_URDF_BYTES:
            raise SpecError(f"the URDF is larger than {MAX_URDF_BYTES:,} bytes", source=source)
        data = path.read_bytes()
    except FileNotFoundError:
        raise SpecError("file not found", source=str(path)) from None
    except IsADirectoryError:
        raise SpecError("is a directory, not a URDF file", source=str(path)) from None
    except OSError as exc:
        raise SpecError(f"cannot read the file: {exc.strerror or exc}", source=str(path)) \
            from None
    return read_urdf_text(data, source, base=base, tip=tip)


def read_urdf_text(text: str | bytes, source: str = "<urdf>", base: str | None = None,
                   tip: str | None = None) -> UrdfChain:
    """Read the serial chain of URDF text; see :func:`read_urdf`.

    Examples
    --------
    >>> chain = read_urdf_text('''<robot name="pendulum">
    ...   <link name="base"/>
    ...   <link name="arm"><inertial><mass value="2"/><origin xyz="0 0 -0.5"/>
    ...     <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" iyz="0" ixz="0"/></inertial></link>
    ...   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
    ...     <axis xyz="0 1 0"/></joint>
    ... </robot>''')
    >>> chain.base, chain.tip, [b.joint.name for b in chain.bodies]
    ('base', 'arm', ['hinge'])
    """
    from xml.etree.ElementTree import ParseError

    import defusedxml.ElementTree as DET
    from defusedxml import DefusedXmlException

    if isinstance(text, str):
        data = text.encode("utf-8")
    else:
        data = bytes(text)
    if len(data) > MAX_URDF_BYTES:
        raise SpecError(f"the URDF is larger than {MAX_URDF_BYTES:,} bytes", source=source)
    from xml.etree.ElementTree import TreeBuilder

    try:
        parser = DET.DefusedXMLParser(target=TreeBuilder(insert_comments=True),
                                      forbid_dtd=True, forbid_entities=True,
                                      forbid_external=True)
        parser.feed(data)
        root = parser.close()
    except DefusedXmlException as exc:
        raise SpecError(f"the URDF declares a DTD or entities ({type(exc).__name__}), which "
                        "symdyn never expands or fetches; remove the <!DOCTYPE ...> block",
                        source=source) from None
    except ParseError as exc:
        line, column = getattr(exc, "position", (0, 0))
        reason = str(exc).split(":")[0]
        raise SpecError(f"not well-formed XML (line {line}, column {column + 1}): {reason}",
                        source=source) from None
    except (ValueError, RecursionError) as exc:
        raise SpecError(f"not readable XML: {exc}", source=source) from None
    if root.tag != "robot":
        raise SpecError(f"the root element is <{_clip(str(root.tag))}>, expected <robot>",
                        source=source)
    return _Reader(root, source).chain(base, tip)


def _clip(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit] + "..."


class _Reader:
    def __init__(self, root, source: str):
        self.source = source
        self.robot = root.get("name") or "robot"
        self.notes = []
        for element in root:
            if not isinstance(element.tag, str):       # a comment
                self.notes.append((element.text or "").strip())
            else:
                break
        self.notes = tuple(self.notes)
        self.links: dict[str, object] = {}
        for element in root.findall("link"):
            name = self._name(element, "link")
            if name in self.links:
                raise self.error(f'<link name="{name}">', "is defined twice")
            self.links[name] = element
        self.joints: dict[str, object] = {}
        self.parent_joint: dict[str, object] = {}
        self.children: dict[str, list] = {name: [] for name in self.links}
        for element in root.findall("joint"):
            name = self._name(element, "joint")
            where = f'<joint name="{name}">'
            if name in self.joints:
                raise self.error(where, "is defined twice")
            kind = element.get("type")
            if kind in ("floating", "planar"):
                raise self.error(f'<joint name="{name}" type="{kind}">',
                                 f"is a {kind} joint; symdyn models fixed-base serial arms "
                                 "with revolute, continuous, prismatic and fixed joints only")
            if kind not in ("revolute", "continuous", "prismatic", "fixed"):
                raise self.error(where, f"has type {_clip(str(kind))!r}; allowed types are "
                                 "revolute, continuous, prismatic, fixed")
            parent, child = (self._link_ref(element, tag, where) for tag in ("parent", "child"))
            if child in self.parent_joint:
                other = self.parent_joint[child].get("name")
                raise self.error(where, f"makes link '{child}' the child of a second joint "
                                 f"(it is already the child of '{other}'); a URDF is a tree")
            self.joints[name] = element
            self.parent_joint[child] = element
            self.children[parent].append(element)

    # ---------------------------------------------------------------- helpers
    def error(self, element: str, message: str) -> SpecError:
        return SpecError(f"{element} {message}", source=self.source)

    def _name(self, element, tag: str) -> str:
        name = element.get("name")
        if not name:
            raise self.error(f"<{tag}>", "has no name attribute")
        return name

    def _link_ref(self, joint, tag: str, where: str) -> str:
        element = joint.find(tag)
        link = element.get("link") if element is not None else None
        if not link:
            raise self.error(f"{where}<{tag}>", f'is missing (expected <{tag} link="..."/>)')
        if link not in self.links:
            raise self.error(f'{where}<{tag} link="{_clip(link)}">',
                             "names a link that is not defined")
        return link

    def number(self, text, where: str, angle: bool = False) -> Value:
        text = str(text).strip()
        if len(text) > _MAX_NUMBER_CHARS or not _NUMBER.match(text):
            raise self.error(where, f"has {_clip(text)!r} where a number is expected")
        try:
            fraction = Fraction(Decimal(text))
        except (InvalidOperation, ValueError):
            raise self.error(where, f"has {_clip(text)!r} where a number is expected") \
                from None
        value = sp.Rational(fraction.numerator, fraction.denominator)
        if angle and value != 0:
            snapped = snapped_angle(value)
            if snapped is not None:
                return Value(snapped, text, snapped=True)
            message = near_right_angle(value)
            if message:
                warnings.warn(SpecWarning(f"{self.source}: {where}: {message}"), stacklevel=5)
        return Value(value, text)

    def numbers(self, text, count: int, where: str, angle: bool = False) -> tuple:
        items = str(text).split()
        if len(items) != count:
            raise self.error(where, f"has {_clip(str(text))!r}; expected {count} numbers")
        return tuple(self.number(item, where, angle) for item in items)

    def origin(self, element, where: str) -> tuple[tuple, tuple]:
        origin = element.find("origin")
        xyz = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
        rpy = origin.get("rpy", "0 0 0") if origin is not None else "0 0 0"
        return (self.numbers(xyz, 3, f"{where}<origin xyz>"),
                self.numbers(rpy, 3, f"{where}<origin rpy>", angle=True))

    # ---------------------------------------------------------------- elements
    def joint(self, element) -> UrdfJoint:
        name = element.get("name")
        where = f'<joint name="{name}">'
        kind = element.get("type")
        xyz, rpy = self.origin(element, where)
        axis_element = element.find("axis")
        axis = self.numbers(axis_element.get("xyz", "1 0 0") if axis_element is not None
                            else "1 0 0", 3, f"{where}<axis xyz>")
        if all(a.value == 0 for a in axis):
            raise self.error(f"{where}<axis xyz>", "is the zero vector; a moving joint "
                             "needs a direction")
        limits = None
        limit = element.find("limit")
        if kind in ("revolute", "prismatic"):
            if limit is None or limit.get("lower") is None or limit.get("upper") is None:
                limits = None
            else:
                lower = self.number(limit.get("lower"), f"{where}<limit lower>")
                upper = self.number(limit.get("upper"), f"{where}<limit upper>")
                if lower.value > upper.value:
                    raise self.error(f"{where}<limit>", f"has lower {lower.text} > upper "
                                     f"{upper.text}")
                limits = (lower, upper) if lower.value < upper.value else None
        velocity, effort = (self.bound(limit, key, where) if limit is not None else None
                            for key in ("velocity", "effort"))
        return UrdfJoint(name=name, kind="prismatic" if kind == "prismatic" else "revolute",
                         xyz=xyz, rpy=rpy, axis=axis, limits=limits,
                         continuous=kind == "continuous", velocity_limit=velocity,
                         torque_limit=effort)

    def bound(self, limit, key: str, where: str) -> Value | None:
        """``<limit velocity=..>`` or ``<limit effort=..>``: a positive bound, or None
        when absent or 0 (which URDF files use for "not given")."""
        if limit.get(key) is None:
            return None
        value = self.number(limit.get(key), f"{where}<limit {key}>")
        if value.value < 0:
            raise self.error(f"{where}<limit {key}>", f"is {value.text}; a bound must be "
                             ">= 0 (0: none)")
        return value if value.value > 0 else None

    def part(self, link: str, path: tuple) -> Part | None:
        element = self.links[link]
        inertial = element.find("inertial")
        if inertial is None:
            return None
        where = f'<link name="{link}"><inertial>'
        mass_element = inertial.find("mass")
        if mass_element is None or mass_element.get("value") is None:
            raise self.error(f"{where}<mass>", 'is missing (expected <mass value="..."/>)')
        mass = self.number(mass_element.get("value"), f"{where}<mass value>")
        if mass.value < 0:
            raise self.error(f"{where}<mass value>", f"is negative ({mass.text} kg)")
        com, rpy = self.origin(inertial, where)
        inertia_element = inertial.find("inertia")
        if inertia_element is None:
            raise self.error(f"{where}<inertia>", "is missing (expected <inertia ixx=... "
                             "iyy=... izz=... ixy=... iyz=... ixz=.../>)")
        values = []
        for key in ("ixx", "iyy", "izz", "ixy", "iyz", "ixz"):
            raw = inertia_element.get(key)
            if raw is None:
                raise self.error(f"{where}<inertia>", f"has no {key} attribute")
            values.append(self.number(raw, f"{where}<inertia {key}>"))
        self._check_inertia(values, f"{where}<inertia>")
        return Part(link=link, mass=mass, com=com, rpy=rpy, inertia=tuple(values), path=path)

    def _check_inertia(self, values, where: str):
        ixx, iyy, izz, ixy, iyz, ixz = (v.value for v in values)
        matrix = inertia_matrix([v.value for v in values])
        minors = [ixx, iyy, izz, ixx * iyy - ixy ** 2, ixx * izz - ixz ** 2,
                  iyy * izz - iyz ** 2, matrix.det()]
        if any(m < 0 for m in minors):
            raise self.error(where, "is not positive semi-definite (every principal minor of "
                             "[[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]] must be "
                             ">= 0), so it is no rigid body's inertia")

    # ---------------------------------------------------------------- the chain
    def chain(self, base: str | None, tip: str | None) -> UrdfChain:
        if not self.links:
            raise SpecError("the URDF has no <link> elements", source=self.source)
        roots = [name for name in self.links if name not in self.parent_joint]
        if len(roots) != 1:
            raise SpecError("the URDF's links do not form one tree (roots: "
                            f"{', '.join(roots) or 'none, there is a loop'})",
                            source=self.source)
        for name, where in ((base, "--base"), (tip, "--tip")):
            if name is not None and name not in self.links:
                raise SpecError(f"{where} {name!r} is not a link of the URDF (links: "
                                f"{_clip(', '.join(self.links), 300)})", source=self.source)
        base = base or roots[0]
        if tip is None:
            ends = self._distinct_chain_ends(base, self._leaves(base))
            if len(ends) > 1:
                raise SpecError("the URDF is a branched tree; choose the chain with --tip "
                                f"(tips: {', '.join(sorted(ends))})", source=self.source)
            tip = ends[0] if ends else base
        path = self._path(base, tip)
        return self._bodies(base, tip, path)

    def _leaves(self, start: str) -> list[str]:
        leaves, stack = [], [start]
        while stack:
            link = stack.pop()
            kids = [j.find("child").get("link") for j in self.children[link]]
            if not kids:
                leaves.append(link)
            stack.extend(reversed(kids))
        return leaves

    def _distinct_chain_ends(self, base: str, leaves: list[str]) -> list[str]:
        """Leaves that end different chains of moving joints (fixed-only twigs collapse)."""
        by_last_moving: dict[str, str] = {}
        for leaf in leaves:
            moving = [j.get("name") for j in self._path(base, leaf) if j.get("type") != "fixed"]
            if moving:
                by_last_moving.setdefault(tuple(moving), leaf)
        chains = list(by_last_moving)
        # a chain that is a prefix of another is part of it (a fixed frame off a middle link)
        ends = [by_last_moving[c] for c in chains
                if not any(o != c and o[:len(c)] == c for o in chains)]
        return ends

    def _path(self, base: str, tip: str) -> list:
        joints, link = [], tip
        while link != base:
            joint = self.parent_joint.get(link)
            if joint is None:
                raise SpecError(f"link {tip!r} does not hang below link {base!r}, so there is "
                                "no chain from base to tip", source=self.source)
            joints.append(joint)
            link = joint.find("parent").get("link")
        return joints[::-1]

    def _fixed_subtree(self, link: str, path: tuple, exclude, dropped: list) -> list[Part]:
        """Parts of *link* and everything fixed to it (not through *exclude*)."""
        parts = []
        part = self.part(link, path)
        if part is not None:
            parts.append(part)
        for joint in self.children[link]:
            if joint is exclude:
                continue
            child = joint.find("child").get("link")
            if joint.get("type") == "fixed":
                xyz, rpy = self.origin(joint, f'<joint name="{joint.get("name")}">')
                parts += self._fixed_subtree(child, path + (Placement(joint.get("name"), xyz,
                                                                      rpy),), None, dropped)
            else:
                dropped.append(joint.get("name"))
        return parts

    def _bodies(self, base: str, tip: str, path: list) -> UrdfChain:
        bodies, dropped = [], []
        pending: tuple[Placement, ...] = ()
        current = None           # (joint, link, origin, parts) of the body being built
        for index, joint in enumerate(path):
            name = joint.get("name")
            child = joint.find("child").get("link")
            next_joint = path[index + 1] if index + 1 < len(path) else None
            if joint.get("type") == "fixed":
                xyz, rpy = self.origin(joint, f'<joint name="{name}">')
                pending += (Placement(name, xyz, rpy),)
                if current is not None:
                    # the chain goes on through a fixed link: it belongs to the body
                    current["parts"] += self._fixed_subtree(child, pending, next_joint, dropped)
                continue
            if joint.find("mimic") is not None:
                raise self._mimic_on_chain(joint, base, tip)
            if current is not None:
                bodies.append(self._finish(current))
            moving = self.joint(joint)
            origin = pending + (Placement(name, moving.xyz, moving.rpy),)
            pending = ()
            current = {"joint": moving, "link": child, "origin": origin,
                       "parts": self._fixed_subtree(child, (), next_joint, dropped)}
        if current is None:
            raise SpecError(f"the chain from {base!r} to {tip!r} has no moving joint",
                            source=self.source)
        bodies.append(self._finish(current))
        massless = [body.link for body in bodies if not body.parts]
        if massless:
            warnings.warn(SpecWarning(
                f"{self.source}: {len(massless)} moving "
                f"{'body has' if len(massless) == 1 else 'bodies have'} no <inertial> "
                f"(links {', '.join(massless)}), neither on the link nor on a link fixed to "
                "it; loaded as massless (mass, centre of mass and inertia 0, as Pinocchio "
                "loads them)"), stacklevel=4)
        for name in dropped:
            warnings.warn(SpecWarning(f"{self.source}: <joint name=\"{name}\"> moves a subtree "
                                      "off the chain base -> tip; it is left out of the model"),
                          stacklevel=4)
        # what is left pending: the fixed joints after the last moving one, up to the tip
        return UrdfChain(robot=self.robot, source=self.source, base=base, tip=tip,
                         bodies=tuple(bodies), dropped=tuple(dropped), notes=self.notes,
                         tool=pending)

    def _mimic_on_chain(self, joint, base: str, tip: str) -> SpecError:
        name = joint.get("name")
        mimic = joint.find("mimic")
        leader = mimic.get("joint") or "?"
        factor = mimic.get("multiplier", "1")
        offset = mimic.get("offset", "0")
        parent = joint.find("parent").get("link")
        return self.error(f'<joint name="{name}"><mimic joint="{_clip(leader)}">',
                          f"is on the chain {base} -> {tip} and couples this joint to "
                          f"another (q = {_clip(factor)}*q_{_clip(leader)} + {_clip(offset)}); "
                          "symdyn gives every joint of the chain its own coordinate, so a "
                          f"mimic joint on the chain is not supported: end the chain before "
                          f"it (--tip {parent}), or remove the <mimic> element to model "
                          f"{name} as an independent joint")

    def _finish(self, current: dict) -> UrdfBody:
        return UrdfBody(joint=current["joint"], link=current["link"],
                        origin=current["origin"], parts=tuple(current["parts"]))
