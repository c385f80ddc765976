"""Mechanical energy of a robot: kinetic ½ qdᵀ M(q) qd and potential −Σ mᵢ g·p_cᵢ(q).

The potential energy is computed here from the DH table by numeric forward
kinematics (numpy, vectorised over states), independently of the derived
equations of motion, so that energy conservation in a simulation is a real check
of the generated ``qdd``. The kinetic energy uses the generated ``M`` (motor
rotors included: their kinetic energy is ½ G²·Jm·qd², on M's diagonal).

Examples
--------
>>> import numpy as np, symdyn
>>> robot = symdyn.load_robot("twolink")
>>> float(potential_energy(robot, np.zeros(2))) == float(potential_energy(robot, [0, 0]))
True
"""

from __future__ import annotations

import numpy as np

from symdyn.errors import SymdynError
from symdyn.robot.bodies import link_bodies
from symdyn.robot.spec import RobotSpec

__all__ = ["potential_energy", "kinetic_energy", "com_positions"]


def _float(expr, what: str) -> float:
    if getattr(expr, "free_symbols", None):
        raise SymdynError(f"{what} depends on free parameters; substitute them first")
    return float(expr)


def com_positions(robot: RobotSpec, q) -> np.ndarray:
    """Centres of mass of every link in the base frame, shape ``(..., n, 3)``."""
    return _body_positions(robot, q, payload=False)


def _body_positions(robot: RobotSpec, q, payload: bool = True) -> np.ndarray:
    """Centres of mass of every body (:func:`symdyn.robot.bodies.link_bodies`, the payload
    last when *payload*) in the base frame, shape ``(..., bodies, 3)``."""
    q = np.asarray(q, dtype=float)
    lead = q.shape[:-1]
    T = np.broadcast_to(np.eye(4), lead + (4, 4)).copy()
    bodies = link_bodies(robot) if payload else tuple((link,) for link in robot.links)
    out = np.empty(lead + (sum(map(len, bodies)), 3))
    k = 0
    for i, link in enumerate(robot.links):
        a = _float(link.a, "a")
        alpha = _float(link.alpha, "alpha")
        d = _float(link.d, "d") + (0.0 if link.is_revolute else q[..., i])
        theta = _float(link.theta, "theta") + (q[..., i] if link.is_revolute else 0.0)
        theta = np.broadcast_to(theta, lead)
        d = np.broadcast_to(d, lead)
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(alpha), np.sin(alpha)
        A = np.zeros(lead + (4, 4))
        if robot.convention == "standard":
            # Rz(theta) Tz(d) Tx(a) Rx(alpha)
            A[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], axis=-1)
            A[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], axis=-1)
            A[..., 2, :] = np.stack([0 * ct, 0 * ct + sa, 0 * ct + ca, d], axis=-1)
        else:
            # Rx(alpha) Tx(a) Rz(theta) Tz(d)
            A[..., 0, :] = np.stack([ct, -st, 0 * ct, 0 * ct + a], axis=-1)
            A[..., 1, :] = np.stack([st * ca, ct * ca, 0 * ct - sa, -sa * d], axis=-1)
            A[..., 2, :] = np.stack([st * sa, ct * sa, 0 * ct + ca, ca * d], axis=-1)
        A[..., 3, 3] = 1.0
        T = T @ A
        for body in bodies[i]:
            c = np.array([_float(x, "com") for x in body.com] + [1.0])
            out[..., k, :] = (T @ c)[..., :3]
            k += 1
    return out


def potential_energy(robot: RobotSpec, q) -> np.ndarray:
    """Gravitational potential energy ``−Σ mᵢ g·p_cᵢ`` at the states q, shape ``(...)``;
    the payload's included."""
    g = np.array([_float(x, "gravity") for x in robot.gravity])
    masses = np.array([_float(body.mass, "mass") for bodies in link_bodies(robot)
                       for body in bodies])
    positions = _body_positions(robot, q)
    return -np.einsum("...ik,k,i->...", positions, g, masses)


def kinetic_energy(runtime, q, qd, params=None) -> np.ndarray:
    """``½ qdᵀ M(q) qd`` with the generated M, shape ``(...)``."""
    qd = np.asarray(qd, dtype=float)
    M = runtime.M(q, params=params)
    return 0.5 * np.einsum("...i,...ij,...j->...", qd, M, qd)
