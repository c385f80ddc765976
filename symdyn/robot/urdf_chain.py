"""A serial chain read from a URDF: its moving bodies, their placements and parts, exact.

:func:`symdyn.robot.urdf.read_urdf` builds a :class:`UrdfChain`; every number keeps
the text it was read from (:class:`Value`), so the written spec can say where it
came from. :func:`merged_inertial` gives a moving body's mass properties from the
links fixed to it (:func:`symdyn.robot.mass_properties.combined`).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from symdyn.robot.mass_properties import combined, inertia_matrix, rotated
from symdyn.robot.placement import homogeneous, product, rpy_matrix

__all__ = ['UrdfChain', 'UrdfBody', 'UrdfJoint', 'Placement', 'Part', 'Value', 'placement_matrix', 'merged_inertial']


@dataclass(frozen=True)
class Value:
    """An exact number read from the URDF, with the text it came from."""

    value: sp.Expr
    text: str
    snapped: bool = False


@dataclass(frozen=True)
class UrdfJoint:
    """A URDF joint on the chain: name, type and values (exact)."""

    name: str
    kind: str                           # revolute | prismatic (continuous → revolute)
    xyz: tuple[Value, Value, Value]
    rpy: tuple[Value, Value, Value]
    axis: tuple[Value, Value, Value]
    limits: tuple[Value, Value] | None
    continuous: bool = False
    #: ``<limit velocity>`` and ``<limit effort>`` when positive (URDF: joint side).
    velocity_limit: Value | None = None
    torque_limit: Value | None = None


@dataclass(frozen=True)
class Placement:
    """One fixed transform ``(xyz, rpy)`` and the URDF joint it came from."""

    joint: str
    xyz: tuple[Value, Value, Value]
    rpy: tuple[Value, Value, Value]


@dataclass(frozen=True)
class Part:
    """The ``<inertial>`` of one URDF link and where it sits in the moving body's frame."""

    link: str
    mass: Value
    com: tuple[Value, Value, Value]
    rpy: tuple[Value, Value, Value]
    inertia: tuple[Value, ...]          # ixx iyy izz ixy iyz ixz
    path: tuple[Placement, ...]         # body frame -> this link's frame (fixed joints)


@dataclass(frozen=True)
class UrdfBody:
    """One moving body: the joint that moves it, the placements before it, its parts."""

    joint: UrdfJoint
    link: str                           # the child link of the joint (the body frame)
    origin: tuple[Placement, ...]       # from the previous body frame to the joint frame
    parts: tuple[Part, ...]


@dataclass(frozen=True)
class UrdfChain:
    """A serial chain read from a URDF."""

    robot: str
    source: str
    base: str
    tip: str
    bodies: tuple[UrdfBody, ...]
    dropped: tuple[str, ...]            # moving joints off the chain, left out
    notes: tuple[str, ...] = ()         # comments at the top of <robot> (licence, source)
    #: the fixed joints from the last moving body's frame to the tip link: the tool frame
    tool: tuple[Placement, ...] = ()


# --------------------------------------------------------------------------- bodies

def placement_matrix(placements) -> sp.Matrix:
    """The product of the placements' transforms, exact."""
    return product(sp.eye(4), *(homogeneous(rpy_matrix([v.value for v in p.rpy]),
                                             [v.value for v in p.xyz]) for p in placements))


def merged_inertial(parts) -> tuple[sp.Expr, sp.Matrix, sp.Matrix]:
    """Mass, centre of mass and inertia about it (body axes) of several parts, exact.

    Each part's inertia is turned into the body frame (``R I Rᵀ`` with R the
    rotation of its inertial frame in the body frame) and moved to the common
    centre of mass by the parallel-axis theorem.
    """
    placed = []
    for part in parts:
        transform = placement_matrix(part.path)
        rotation = product(transform[:3, :3], rpy_matrix([v.value for v in part.rpy]))
        com = product(transform, sp.Matrix([v.value for v in part.com] + [1]))[:3, 0]
        inertia = inertia_matrix([v.value for v in part.inertia])
        placed.append((part.mass.value, com, rotated(inertia, rotation)))
    return combined(placed)
