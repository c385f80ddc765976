"""Reading one link of a spec: its DH row or joint placement, inertials, motor, friction, actuator."""

from __future__ import annotations

from typing import Any

import sympy as sp

from symdyn.robot.expressions import parameter_symbol
from symdyn.robot.fields import (
    ACTUATOR_FIELDS,
    DH_FIELDS,
    INERTIA_NAMES,
    INERTIAL_FIELDS,
    JOINTS,
    LINK_FIELDS,
    MAX_LINKS,
    PLACEMENT_FIELDS,
    XYZ,
)
from symdyn.robot.mass_properties import inertia_entries, inertia_matrix, rigid_body, rotated
from symdyn.robot.spec import ActuatorSpec, FrictionSpec, LinkSpec, MotorSpec
from symdyn.robot.validation import (
    SpecContext,
    check_inertia,
    check_nonnegative,
    warn_near_right_angles,
)
from symdyn.robot.values import describe, short_text


def parse_link(ctx: SpecContext, raw: Any, index: int, symbolic: bool,
                convention: str = "standard", strict: bool = False) -> LinkSpec:
    placed = convention == "urdf"
    required = ("joint", "axis") if placed else ("joint", "a", "alpha", "d", "theta")
    by_points = isinstance(raw, dict) and "point_masses" in raw
    if not symbolic and not by_points:
        required += ("mass", "com", "inertia")
    if placed and isinstance(raw, dict):
        _refuse_other_convention(ctx, raw, index, DH_FIELDS, "urdf",
                                 "origin: {xyz: [x, y, z], rpy: [r, p, y]} and axis: [x, y, z]")
    elif isinstance(raw, dict):
        _refuse_other_convention(ctx, raw, index, ("origin", "axis", "inertia_rpy"),
                                 convention, "a, alpha, d, theta")
    raw = ctx.mapping(raw, PLACEMENT_FIELDS if placed else LINK_FIELDS, required, index, None)
    joint = raw["joint"]
    if not isinstance(joint, str) or joint not in JOINTS:
        raise ctx.error(f"the joint type must be one of {', '.join(JOINTS)}, got "
                        f"{describe(joint)}", index, "joint")
    if placed:
        a = alpha = d = theta = sp.Integer(0)
        origin, axis = _parse_placement(ctx, raw, index, strict)
    else:
        origin = axis = None
        a, alpha, d, theta = (ctx.value(raw[k], index, k) for k in DH_FIELDS)
    if symbolic:
        # Given values are overridden; still refuse ones that are not valid values.
        scratch = SpecContext(ctx.source, ctx.generated, ctx.declared)
        for key, names in (("mass", None), ("com", XYZ), ("inertia", INERTIA_NAMES)):
            if key in raw:
                if names is None:
                    scratch.value(raw[key], index, key)
                else:
                    scratch.vector(raw[key], names, index, key)
        syms = [parameter_symbol(f"{base}{index}") for base in INERTIAL_FIELDS]
        for sym in syms:
            ctx.symbols[sym.name] = sym
        mass, com, inertia = syms[0], tuple(syms[1:4]), tuple(syms[4:])
    elif by_points:
        mass, com, inertia = _parse_point_masses(ctx, raw, index)
    else:
        mass = ctx.value(raw["mass"], index, "mass")
        com = ctx.vector(raw["com"], XYZ, index, "com")
        inertia = ctx.vector(raw["inertia"], INERTIA_NAMES, index, "inertia")
    if placed and "inertia_rpy" in raw:
        rpy = ctx.vector(raw["inertia_rpy"], ("roll", "pitch", "yaw"), index, "inertia_rpy")
        warn_near_right_angles(ctx, rpy, index, "inertia_rpy", strict)
        if not symbolic:
            check_inertia(ctx, inertia, index, False)   # in its own axes, before turning
            inertia = _rotated_inertia(inertia, rpy)
    motor = None
    if "motor" in raw:
        m = ctx.mapping(raw["motor"], ("inertia", "gear"), ("inertia", "gear"), index, "motor")
        motor = MotorSpec(ctx.value(m["inertia"], index, "motor.inertia"),
                          ctx.value(m["gear"], index, "motor.gear"))
    friction = None
    if "friction" in raw:
        f = ctx.mapping(raw["friction"], ("viscous", "coulomb"), (), index, "friction")
        viscous = ctx.value(f.get("viscous", 0), index, "friction.viscous")
        coulomb = ctx.vector(f.get("coulomb", [0, 0]), ("Tc+", "Tc-"), index,
                             "friction.coulomb")
        friction = FrictionSpec(viscous, coulomb)
    limits = None
    if "limits" in raw:
        limits = ctx.vector(raw["limits"], ("lower", "upper"), index, "limits")
    velocity_limit, torque_limit = (ctx.value(raw[key], index, key) if key in raw else None
                                    for key in ("velocity_limit", "torque_limit"))
    actuator = _parse_actuator(ctx, raw, index)
    if actuator is not None:
        motor = MotorSpec(actuator.Jm, actuator.gear)
    return LinkSpec(joint=joint, a=a, alpha=alpha, d=d, theta=theta, mass=mass, com=com,
                    inertia=inertia, motor=motor, friction=friction, limits=limits,
                    velocity_limit=velocity_limit, torque_limit=torque_limit, actuator=actuator, origin=origin, axis=axis)


def _parse_actuator(ctx: SpecContext, raw: dict, index: int) -> ActuatorSpec | None:
    """``actuator: {R, L, Kt, Kb, Jm, gear}``; it also supplies the link's motor Jm and G."""
    if "actuator" not in raw:
        return None
    if "motor" in raw:
        raise ctx.error("give the rotor inertia and gear once: an actuator has its own Jm "
                        "and gear, so drop the motor field", index, "motor")
    block = ctx.mapping(raw["actuator"], ACTUATOR_FIELDS, ACTUATOR_FIELDS, index, "actuator")
    return ActuatorSpec(*(ctx.value(block[key], index, f"actuator.{key}")
                          for key in ACTUATOR_FIELDS))


def _parse_point_masses(ctx: SpecContext, raw: dict, index: int):
    """``point_masses: [{mass, position}, ...]``: the link as point masses (Konstantinov 1977).

    Read into the equivalent mass, centre of mass and inertia about it (the
    reverse map of :mod:`symdyn.robot.point_masses`); ``mass``, ``com`` and ``inertia``
    must then not be given too.
    """
    clash = [key for key in ("mass", "com", "inertia") if key in raw]
    if clash:
        raise ctx.error(f"give either point_masses or {', '.join(clash)}, not both",
                        index, "point_masses")
    points = raw["point_masses"]
    if not isinstance(points, list) or not points:
        raise ctx.error(f"expected a non-empty list of {{mass, position}}, got "
                        f"{describe(points)}", index, "point_masses")
    system = []
    for k, point in enumerate(points, start=1):
        where = f"point_masses[{k}]"
        point = ctx.mapping(point, ("mass", "position"), ("mass", "position"), index, where)
        mass = ctx.value(point["mass"], index, f"{where}.mass")
        check_nonnegative(ctx, mass, index, f"{where}.mass", "a point mass (kg)")
        system.append((mass, ctx.vector(point["position"], XYZ, index, f"{where}.position")))
    mass, com, inertia = rigid_body(system)
    return mass, tuple(sp.sympify(c) for c in com), tuple(sp.sympify(i) for i in inertia)


# ----------------------------------------------------------- joint placements (urdf)

def _refuse_other_convention(ctx: SpecContext, raw: dict, index: int, fields: tuple,
                             convention: str, instead: str):
    for key in fields:
        if key in raw:
            raise ctx.error(f"field {key} does not belong to a 'convention: {convention}' "
                            f"spec; its links are placed by {instead}", index, key)


def placement_sequence(ctx: SpecContext, raw: Any, index: int | None, field: str,
                       strict: bool = False) -> tuple:
    """One ``{xyz, rpy}`` mapping or a list of 1 to MAX_LINKS of them, as ``((xyz, rpy), ...)``.

    The reading of a link's ``origin`` and of the robot's ``tool`` (*index* None):
    exact values, missing parts zero, an rpy angle near a right angle warned about;
    errors name *field* (``origin[2].rpy``, ``tool.xyz``).
    """
    items = raw if isinstance(raw, list) else [raw]
    if not items or len(items) > MAX_LINKS:
        raise ctx.error(f"expected a mapping {{xyz: [x, y, z], rpy: [roll, pitch, yaw]}} or a "
                        f"list of 1 to {MAX_LINKS} of them, got {describe(raw)}", index, field)
    placements = []
    for k, item in enumerate(items):
        where = f"{field}[{k + 1}]" if isinstance(raw, list) else field
        item = ctx.mapping(item, ("xyz", "rpy"), (), index, where,
                           what="a mapping {xyz: [x, y, z], rpy: [roll, pitch, yaw]}")
        xyz = ctx.vector(item.get("xyz", [0, 0, 0]), XYZ, index, f"{where}.xyz")
        rpy = ctx.vector(item.get("rpy", [0, 0, 0]), ("roll", "pitch", "yaw"), index,
                         f"{where}.rpy")
        warn_near_right_angles(ctx, rpy, index, f"{where}.rpy", strict)
        placements.append((xyz, rpy))
    return tuple(placements)


def _parse_placement(ctx: SpecContext, raw: dict, index: int,
                     strict: bool = False) -> tuple[tuple, tuple]:
    """``origin`` (one {xyz, rpy} mapping or a list of them) and the unit ``axis``."""
    from symdyn.robot.placement import unit_axis

    origin = list(placement_sequence(ctx, raw.get("origin", {}), index, "origin", strict))
    axis_raw = ctx.vector(raw["axis"], XYZ, index, "axis")
    axis = unit_axis(axis_raw)
    if axis is None:
        raise ctx.error("the joint axis must be a nonzero vector of numbers (it is scaled "
                        f"to unit length), got [{', '.join(short_text(a) for a in axis_raw)}]",
                        index, "axis")
    return tuple(origin), axis


def _rotated_inertia(inertia: tuple, rpy: tuple) -> tuple:
    """``R I Rᵀ`` of an inertia given in axes turned by *rpy* from the link frame."""
    from symdyn.robot.placement import rpy_matrix

    return inertia_entries(rotated(inertia_matrix(inertia), rpy_matrix(rpy)))