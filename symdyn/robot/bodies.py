"""The rigid bodies each link frame carries: the link itself and, on link n, the payload.

Every formulation sums over bodies, not links, so a payload is a body of its own
fixed to link frame n through the tool transform, never merged into link n (a
merge divides by the total mass, which makes a symbolic payload mass a
denominator). A body here offers what the methods read from a link: ``mass``,
``com`` (coordinates in its link frame) and ``inertia`` / ``inertia_matrix``
(about the centre of mass, in link-frame axes).

:func:`about_origin` gives a link frame's mass, first moment and inertia about
the frame's origin, summed over its bodies: the form the recursive algorithms
(composite rigid body, Coriolis) use, and linear in every body's parameters.

Examples
--------
>>> import sympy as sp
>>> from dataclasses import replace
>>> from symdyn.robot.loader import load_robot
>>> from symdyn.robot.spec import PayloadSpec
>>> mp = sp.Symbol("mp")
>>> arm = replace(load_robot("twolink"), tool=(((1, 0, 0), (0, 0, 0)),),
...               payload=PayloadSpec(mp, (0, 0, 0), (0, 0, 0, 0, 0, 0)))
>>> [body.mass for body in link_bodies(arm)[-1]]
[1, mp]
>>> about_origin(link_bodies(arm)[-1])[0]
mp + 1
"""

from __future__ import annotations

import sympy as sp

from symdyn.robot.kinematics import tool_transform
from symdyn.robot.mass_properties import inertia_entries, inertia_matrix, rotated
from symdyn.robot.spec import BodySpec as Body
from symdyn.robot.spec import RobotSpec
from symdyn.robot.urdf_numbers import plain_numbers

__all__ = ["Body", "link_bodies", "payload_body", "about_origin"]


def payload_body(robot: RobotSpec) -> Body | None:
    """The payload expressed in link frame n (``None`` without a payload).

    Its centre of mass is ``R c + p`` and its inertia ``R I Rᵀ``, with ``(R, p)`` the
    tool frame in link frame n: linear in the payload's values, with coefficients as
    plain numbers (see :func:`_plain`).
    """
    payload = robot.payload
    if payload is None:
        return None
    tool = tool_transform(robot)
    rotation, translation = tool[:3, :3], tool[:3, 3]
    com = rotation * sp.Matrix(payload.com) + translation
    inertia = rotated(inertia_matrix(payload.inertia), rotation)
    return Body(sp.sympify(payload.mass), _plain(com), _plain(inertia_entries(inertia)))


def _plain(entries) -> tuple:
    """Entries linear in the payload's values with plain-number coefficients.

    The coefficients are products of the tool rotation's sines and cosines; like the
    values a URDF import computes (:func:`symdyn.robot.urdf_numbers.plain_numbers`),
    an irrational one becomes the exact decimal of its 30-digit value, so the
    payload's terms stay one number times one value each instead of long products
    of sines and cosines of the tool's angles.
    """
    expanded = [sp.expand(e) for e in entries]
    symbols = sorted(set().union(*(e.free_symbols for e in expanded)), key=str)
    if not symbols:
        return plain_numbers(expanded)[0]
    polys = [sp.Poly(e, *symbols) for e in expanded]
    terms = [poly.terms() for poly in polys]
    coefficients = plain_numbers([c for entry in terms for _, c in entry])[0]
    out, k = [], 0
    for entry in terms:
        total = sp.Integer(0)
        for monomial, _ in entry:
            total += coefficients[k] * sp.Mul(*(s ** e for s, e in zip(symbols, monomial)))
            k += 1
        out.append(total)
    return tuple(out)


def link_bodies(robot: RobotSpec, links=None) -> tuple[tuple, ...]:
    """The bodies fixed in each link frame, link by link.

    Link i carries its own body (the :class:`~symdyn.robot.spec.LinkSpec`, which has
    ``mass``, ``com`` and ``inertia_matrix``); link n also carries the payload.
    *links*, if given, replaces ``robot.links`` (a recursion's own copies of them).
    """
    bodies = [(link,) for link in (robot.links if links is None else links)]
    extra = payload_body(robot)
    if extra is not None:
        bodies[-1] = bodies[-1] + (extra,)
    return tuple(bodies)


def about_origin(bodies) -> tuple[sp.Expr, list, list[list]]:
    """Mass, first moment ``Σ m c`` and inertia about the frame origin of some bodies.

    The inertia of each body about the origin is ``I_c + m (|c|² 1 − c cᵀ)``; the
    sums are not expanded, so one body gives the same expressions as before
    payloads existed.
    """
    total_mass, first, inertia = None, None, None
    for body in bodies:
        mass = sp.sympify(body.mass)
        com = [sp.sympify(c) for c in body.com]
        square = sum((c * c for c in com[1:]), com[0] * com[0])
        own = body.inertia_matrix
        at_origin = [[own[r, c] + mass * ((square if r == c else 0) - com[r] * com[c])
                      for c in range(3)] for r in range(3)]
        moment = [mass * c for c in com]
        if total_mass is None:
            total_mass, first, inertia = mass, moment, at_origin
        else:
            total_mass = total_mass + mass
            first = [a + b for a, b in zip(first, moment)]
            inertia = [[a + b for a, b in zip(ra, rb)] for ra, rb in zip(inertia, at_origin)]
    return total_mass, first, inertia
