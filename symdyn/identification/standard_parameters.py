"""The standard inertial parameters: ten per link about its frame origin, the payload's, then the actuators'.

``pi_i = [m, mx, my, mz, XX, YY, ZZ, XY, YZ, XZ]`` with ``(mx, my, mz) = m·c``
and ``I_o = I_c + m(|c|²·1 − c·cᵀ)`` the inertia about origin i, in link frame i
(:mod:`symdyn.identification.regressor` has the whole story). A payload adds its own
ten, ``mP, mxP, …, XZP``, about the tool frame's origin in tool axes.
"""

from __future__ import annotations

import sympy as sp

from symdyn.robot.mass_properties import point_inertia
from symdyn.robot.spec import LinkSpec, RobotSpec

__all__ = ["LINK_PARAMETERS", "INERTIA_ENTRIES", "PAYLOAD_SUFFIX", "link_parameters",
           "standard_parameters", "rigid_bodies"]

#: The suffix of the payload's ten parameter names (``mP``, ``mxP``, …).
PAYLOAD_SUFFIX = "P"

#: The ten standard parameters of a link, in column order.
LINK_PARAMETERS = ("m", "mx", "my", "mz", "XX", "YY", "ZZ", "XY", "YZ", "XZ")
#: Inertia-tensor entry (row, column) of each of the six inertia parameters.
INERTIA_ENTRIES = {"XX": (0, 0), "YY": (1, 1), "ZZ": (2, 2), "XY": (0, 1), "YZ": (1, 2),
                    "XZ": (0, 2)}


def rigid_bodies(robot: RobotSpec) -> int:
    """How many blocks of ten rigid-body parameters the regressor has (links + payload)."""
    return robot.n + (robot.payload is not None)


def link_parameters(link: LinkSpec) -> tuple[sp.Expr, ...]:
    """The ten standard parameters of *link* (exact), in :data:`LINK_PARAMETERS` order.

    Anything with ``mass``, ``com`` and ``inertia_matrix`` will do (the payload too).

    Examples
    --------
    >>> from symdyn.robot.spec import LinkSpec
    >>> rod = LinkSpec("revolute", a=1, alpha=0, d=0, theta=0, mass=2, com=(sp.S(1)/2, 0, 0),
    ...                inertia=(0, sp.S(1)/6, sp.S(1)/6, 0, 0, 0))
    >>> link_parameters(rod)
    (2, 1, 0, 0, 0, 2/3, 2/3, 0, 0, 0)
    """
    m = sp.sympify(link.mass)
    c = sp.Matrix([sp.sympify(x) for x in link.com])
    inertia = link.inertia_matrix + point_inertia(m, c)
    values = [m, *(m * c)]
    values += [inertia[INERTIA_ENTRIES[name]] for name in LINK_PARAMETERS[4:]]
    return tuple(sp.expand(v) for v in values)


def standard_parameters(robot: RobotSpec) -> tuple[tuple[str, ...], tuple[sp.Expr, ...]]:
    """Names and values of the regressor's parameters for *robot* (see the module doc)."""
    names, values = [], []
    for index, link in enumerate(robot.links, start=1):
        names += [f"{base}{index}" for base in LINK_PARAMETERS]
        values += link_parameters(link)
    if robot.payload is not None:
        names += [f"{base}{PAYLOAD_SUFFIX}" for base in LINK_PARAMETERS]
        values += link_parameters(robot.payload)
    for index, link in enumerate(robot.links, start=1):
        if link.motor is not None:
            names.append(f"Ia{index}")
            values.append(sp.expand(link.motor.gear ** 2 * link.motor.inertia))
        if link.friction is not None:
            gear = link.gear
            plus, minus = link.friction.coulomb
            names += [f"Fv{index}", f"Fcp{index}", f"Fcm{index}"]
            values += [sp.expand(link.friction.viscous * gear ** 2),
                       sp.expand(sp.Abs(gear) * plus), sp.expand(sp.Abs(gear) * minus)]
    return tuple(names), tuple(values)
