"""Robot specifications: load a YAML file or a bundled robot, validate it, keep it exact.

A spec is a Denavit–Hartenberg table with the inertial parameters of each link
(see docs/design.md). Every rule is checked when the spec is loaded and a violation
raises :class:`~symdyn.errors.SpecError` naming the file, the link (1-based) and
the field, and saying what is allowed. Numbers are exact rationals and
expressions are parsed by :mod:`symdyn.robot.expressions`, never evaluated.

Rules beyond the field list of docs/design.md:

- YAML is read with a safe loader: tags that construct Python objects are
  refused, duplicate keys are an error, floats are kept as their text (so
  ``0.4318`` becomes exactly 2159/5000), plain decimal integers are decimal
  (``010`` is 10, as in YAML 1.2) and dates are refused.
- A spec is at most :data:`MAX_SPEC_CHARS` characters; the size bounds of
  :mod:`symdyn.robot.expressions` apply to every value.
- A name in a value is a free parameter only if the top-level ``parameters``
  list declares it (``parameters: [l1, m2]``; the item ``symbolic`` in that list
  adds the inertial parameters below). An undeclared name is an error with a
  "did you mean" among the declared names, so a typo can never pass as a new
  parameter; a declared name that no value uses is a warning (an error if strict).
- ``warning_note`` (text, optional) says why the spec keeps physically doubtful
  data (e.g. "the published consensus data, kept as published"); it is appended
  to each warning the spec raises, so a user reads the reason with the warning.
- Free parameters (``RobotSpec.params``) are ordered by first appearance in
  the canonical field order: ``gravity``, then link by link ``a``, ``alpha``,
  ``d``, ``theta``, ``mass``, ``com``, ``inertia``, ``motor``, ``friction``,
  ``limits``, ``actuator``, then ``tool``, then ``payload``, left to right within a value. The order
  does not depend on the order of keys in the file.
- ``tool`` places the tool frame in link frame n: ``{xyz: [x, y, z], rpy: [r, p, y]}``
  (URDF semantics, ``Rz(y) Ry(p) Rx(r)`` after the translation; either key may be
  left out), or a list of such mappings applied left to right (what ``symdyn import``
  writes when several fixed URDF joints lie between the last moving joint and the
  tip). Without it the tool frame is link frame n.
- ``payload: {mass, com, inertia}`` is a rigid body fixed to the tool frame: ``com``
  in tool-frame coordinates, ``inertia`` ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` about the
  centre of mass in tool-frame axes. Its entries may be declared parameters, so one
  generated library serves any payload at run time. The methods treat it as a body
  of its own on link n (:mod:`symdyn.robot.bodies`), never merged into link n, so a
  symbolic payload mass never appears in a denominator.
- With ``parameters: symbolic`` the ten inertial parameters of link i are the
  symbols ``m<i>, cx<i>, cy<i>, cz<i>, Ixx<i>, Iyy<i>, Izz<i>, Ixy<i>, Iyz<i>,
  Ixz<i>``; those names are then reserved, and ``mass``, ``com`` and
  ``inertia`` may be omitted (if given they are checked for syntax but
  overridden).
- Inertia validity (:mod:`symdyn.robot.inertia`): a constant inertia that is not
  positive semi-definite is an error naming every such link (not only the
  first); eigenvalues negative by less than
  :data:`~symdyn.robot.inertia.RELATIVE_TOLERANCE` of the largest are CAD rounding
  and only warned about (an error under ``strict``). ``physical: warn`` (never
  the default) loads such published data as given, with one loud warning
  listing the links; :attr:`RobotSpec.nonphysical` records them and forward
  dynamics (:mod:`symdyn.run.simulation`) refuses the spec.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace
from typing import Any, Mapping

import sympy as sp

from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.fields import ACTUATOR_FIELDS
from symdyn.robot.mass_properties import inertia_matrix
from symdyn.robot.validation import SpecContext, check_link, check_payload, resolve_inertia
from symdyn.robot.values import describe, exact_value

__all__ = ['RobotSpec', 'LinkSpec', 'MotorSpec', 'FrictionSpec', 'ActuatorSpec', 'BodySpec', 'PayloadSpec']


@dataclass(frozen=True)
class MotorSpec:
    """Actuator of a joint: armature inertia ``inertia`` (Jm) and gear ratio ``gear`` (G)."""

    inertia: sp.Expr
    gear: sp.Expr


@dataclass(frozen=True)
class FrictionSpec:
    """Motor-side friction: viscous coefficient B and Coulomb levels (Tc+, Tc-)."""

    viscous: sp.Expr
    coulomb: tuple[sp.Expr, sp.Expr]


@dataclass(frozen=True)
class ActuatorSpec:
    """Armature-controlled DC motor driving a joint through an ideal gear (the 3-DOF arm paper, eq. 2).

    ``R`` armature resistance (ohm), ``L`` armature inductance (H), ``Kt`` torque
    constant (N·m/A), ``Kb`` back-emf constant (V·s/rad), ``Jm`` rotor inertia
    (kg·m²), ``gear`` ratio G (motor turns per joint turn; rad/m for a prismatic
    joint). The joint receives G·Kt·i and the rotor turns at G·qd.
    """

    R: sp.Expr
    L: sp.Expr
    Kt: sp.Expr
    Kb: sp.Expr
    Jm: sp.Expr
    gear: sp.Expr


@dataclass(frozen=True)
class BodySpec:
    """A rigid body: mass, centre of mass and inertia about it (``[Ixx, Iyy, Izz, Ixy,
    Iyz, Ixz]``), in the axes of the frame that holds it."""

    mass: sp.Expr
    com: tuple[sp.Expr, sp.Expr, sp.Expr]
    inertia: tuple[sp.Expr, ...]

    @property
    def inertia_matrix(self) -> sp.Matrix:
        """The 3×3 inertia tensor about the centre of mass."""
        return inertia_matrix(self.inertia)

    def mapped(self, sub):
        """The body with *sub* applied to every value."""
        return type(self)(sub(self.mass), tuple(map(sub, self.com)),
                          tuple(map(sub, self.inertia)))


@dataclass(frozen=True)
class PayloadSpec(BodySpec):
    """A rigid body fixed to the tool frame (the spec's ``payload``).

    ``com`` is in tool-frame coordinates and ``inertia`` about the centre of mass in
    tool-frame axes.
    """


@dataclass(frozen=True)
class LinkSpec:
    """One row of the DH table, or one joint placement, with the link's inertial parameters.

    In a ``convention: urdf`` spec ``a, alpha, d, theta`` are zero and ``origin``
    and ``axis`` place the joint instead. ``com`` and ``inertia`` (``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` about the centre
    of mass) are expressed in link frame i of the robot's convention.
    """

    joint: str
    a: sp.Expr
    alpha: sp.Expr
    d: sp.Expr
    theta: sp.Expr
    mass: sp.Expr
    com: tuple[sp.Expr, sp.Expr, sp.Expr]
    inertia: tuple[sp.Expr, ...]
    motor: MotorSpec | None = None
    friction: FrictionSpec | None = None
    limits: tuple[sp.Expr, sp.Expr] | None = None
    #: Largest joint speed ``|qd|`` (rad/s or m/s, joint side), if the spec gives one.
    velocity_limit: sp.Expr | None = None
    #: Largest joint torque or force ``|tau|`` (N m or N, joint side), if given.
    torque_limit: sp.Expr | None = None
    #: DC-motor actuator; when given, ``motor`` holds its Jm and gear.
    actuator: ActuatorSpec | None = None
    #: ``convention: urdf`` only: the fixed transforms from the parent link frame to the
    #: joint frame, each ``(xyz, rpy)``, applied left to right (one per URDF joint merged).
    origin: tuple | None = None
    #: ``convention: urdf`` only: the unit joint axis in the joint (= link) frame.
    axis: tuple[sp.Expr, sp.Expr, sp.Expr] | None = None

    @property
    def is_revolute(self) -> bool:
        """True for a revolute joint, False for a prismatic one."""
        return self.joint == "revolute"

    @property
    def inertia_matrix(self) -> sp.Matrix:
        """The 3×3 inertia tensor about the centre of mass, in link frame axes."""
        return inertia_matrix(self.inertia)

    @property
    def gear(self) -> sp.Expr:
        """Gear ratio G (1 when the link has no motor entry)."""
        return self.motor.gear if self.motor else sp.Integer(1)


@dataclass(frozen=True)
class RobotSpec:
    """A validated robot description with exact values.

    Attributes
    ----------
    name : str
        Identifier used in file and C symbol names.
    description : str
        Free text: source of the data and caveats.
    convention : str
        ``"standard"`` (distal, Paul/Corke) or ``"modified"`` (proximal, Craig).
    gravity : tuple
        Gravitational acceleration in the base frame.
    links : tuple of LinkSpec
    params : tuple of sympy.Symbol
        Free parameters (made by :func:`~symdyn.robot.expressions.parameter_symbol`), in
        order of first appearance in the canonical field order (see the module
        docstring).
    source : str
        Where the spec came from (file name for messages and stamps).
    strict : bool
        Whether warnings were turned into errors.
    warnings : tuple of str
        The physical-plausibility warnings the spec raised.
    physical : str
        ``"check"`` or ``"warn"`` (published non-physical data accepted, loudly).
    nonphysical : tuple of int
        1-based links whose inertia is not positive semi-definite (only possible
        with ``physical: warn``); forward dynamics refuses such a spec.
    tool : tuple of (xyz, rpy)
        The tool frame in link frame n, as the fixed transforms of the spec's
        ``tool`` field applied left to right (``()``: the tool frame is link frame n).
    payload : PayloadSpec or None
        A rigid body fixed to the tool frame (see :mod:`symdyn.robot.bodies`).
    """

    name: str
    description: str
    convention: str
    gravity: tuple[sp.Expr, sp.Expr, sp.Expr]
    links: tuple[LinkSpec, ...]
    params: tuple[sp.Symbol, ...] = ()
    source: str = "<string>"
    strict: bool = False
    warnings: tuple[str, ...] = field(default=(), compare=False)
    physical: str = "check"
    nonphysical: tuple[int, ...] = ()
    #: The tool frame in the last link frame: fixed transforms ``(xyz, rpy)`` (URDF's
    #: roll-pitch-yaw about fixed axes), applied left to right; ``()`` is the identity.
    tool: tuple = ()
    #: A rigid body fixed to the tool frame, or None.
    payload: PayloadSpec | None = None

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.links)

    @property
    def joint_types(self) -> str:
        """Joint types as a string of R and P, e.g. ``'RRPRRR'``."""
        return "".join("R" if link.is_revolute else "P" for link in self.links)

    def substitute(self, values: Mapping[sp.Symbol | str, Any]) -> "RobotSpec":
        """Return the spec with some free parameters replaced by values.

        Parameters
        ----------
        values : mapping
            Keys are parameters, as symbols or by name (a symbol matches the
            parameter of the same name whatever its assumptions). Values are
            numbers (a float ``x`` is read exactly as the decimal ``repr(x)``),
            sympy expressions, or expression text read by the restricted
            parser. Symbols in a value become free parameters in place of the
            one they replace.

        Returns
        -------
        RobotSpec
            A new spec; the physical checks are run again on the new values
            (new warnings are issued, and raised as errors if the spec is strict).

        Raises
        ------
        SpecError
            For a key that is not a free parameter, a value that is not a
            finite real number or expression, or values that break a rule
            (e.g. a negative mass).

        Examples
        --------
        >>> from symdyn.robot.reader import load_spec_text
        >>> robot = load_spec_text('''
        ... name: bar
        ... convention: standard
        ... parameters: [l, m]
        ... links:
        ...   - {joint: revolute, a: l, alpha: 0, d: 0, theta: 0, mass: m, com: [0, 0, 0],
        ...      inertia: [0, 0, 0, 0, 0, 0]}
        ... ''')
        >>> robot.params
        (l, m)
        >>> robot.substitute({sp.Symbol('l'): 1}).params
        (m,)
        >>> half = robot.substitute({"l": 0.25, "m": "2*k"})
        >>> half.links[0].a, half.links[0].mass, half.params
        (1/4, 2*k, (k,))
        """
        by_name = {p.name: p for p in self.params}
        mapping: dict[sp.Symbol, sp.Expr] = {}
        introduced: dict[sp.Symbol, tuple[sp.Symbol, ...]] = {}
        for key, raw in values.items():
            name = key.name if isinstance(key, sp.Symbol) else key
            if not isinstance(name, str) or name not in by_name:
                known = ", ".join(by_name) or "none"
                raise SpecError(f"{describe(key)} is not a free parameter of this robot "
                                f"(its parameters are: {known})", source=self.source,
                                field="params")
            expr, symbols = exact_value(raw, self.source, name)
            mapping[by_name[name]] = expr
            introduced[by_name[name]] = symbols
        params: dict[sp.Symbol, None] = {}
        for p in self.params:
            if p in mapping:
                params.update(dict.fromkeys(introduced[p]))
            else:
                params[p] = None

        def sub(expr):
            return sp.sympify(expr).xreplace(mapping)

        def sub_link(link: LinkSpec) -> LinkSpec:
            return replace(
                link, a=sub(link.a), alpha=sub(link.alpha), d=sub(link.d),
                theta=sub(link.theta), mass=sub(link.mass),
                com=tuple(sub(c) for c in link.com),
                inertia=tuple(sub(i) for i in link.inertia),
                motor=(MotorSpec(sub(link.motor.inertia), sub(link.motor.gear))
                       if link.motor else None),
                friction=(FrictionSpec(sub(link.friction.viscous),
                                       tuple(sub(c) for c in link.friction.coulomb))
                          if link.friction else None),
                limits=tuple(sub(x) for x in link.limits) if link.limits else None,
                velocity_limit=(sub(link.velocity_limit) if link.velocity_limit is not None
                                else None),
                torque_limit=sub(link.torque_limit) if link.torque_limit is not None else None,
                actuator=(ActuatorSpec(*(sub(getattr(link.actuator, k))
                                         for k in ACTUATOR_FIELDS))
                          if link.actuator else None),
                origin=(tuple((tuple(map(sub, xyz)), tuple(map(sub, rpy)))
                              for xyz, rpy in link.origin) if link.origin else link.origin))

        links = tuple(sub_link(link) for link in self.links)
        ctx = SpecContext(self.source)
        for index, link in enumerate(links, start=1):
            check_link(ctx, link, index, self.strict)
        nonphysical = resolve_inertia(ctx, self.physical, self.strict)
        for message in ctx.warnings:
            if message not in self.warnings:
                warnings.warn(message, SpecWarning, stacklevel=2)
        tool = tuple((tuple(map(sub, xyz)), tuple(map(sub, rpy))) for xyz, rpy in self.tool)
        payload = self.payload.mapped(sub) if self.payload else None
        if payload is not None:
            check_payload(ctx, payload, self.strict)
        return replace(self, gravity=tuple(sub(g) for g in self.gravity), links=links,
                       tool=tool, payload=payload, params=tuple(params),
                       warnings=tuple(ctx.warnings), nonphysical=nonphysical)

    def revalidated(self) -> "RobotSpec":
        """The value rules run again on a changed spec (its warnings issued again).

        Used where a spec is rebuilt with :func:`dataclasses.replace` (say by
        :func:`symdyn.robot.inertia.physically_consistent`): the new values get the
        checks a loaded spec had.
        """
        ctx = SpecContext(self.source)
        for index, link in enumerate(self.links, start=1):
            check_link(ctx, link, index, self.strict)
        if self.payload is not None:
            check_payload(ctx, self.payload, self.strict)
        nonphysical = resolve_inertia(ctx, self.physical, self.strict)
        for message in ctx.warnings:
            warnings.warn(message, SpecWarning, stacklevel=3)
        return replace(self, warnings=tuple(ctx.warnings), nonphysical=nonphysical)

    def without_motors(self) -> "RobotSpec":
        """The same robot with motor inertia, friction and actuators removed (rigid links)."""
        return replace(self, links=tuple(replace(link, motor=None, friction=None,
                                                 actuator=None)
                                         for link in self.links))

    @property
    def actuated(self) -> bool:
        """True when every joint has an ``actuator`` (the 3n-order motor model exists)."""
        return all(link.actuator is not None for link in self.links)
