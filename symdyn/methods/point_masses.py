"""The dynamics of a robot whose links are replaced by point masses: particles only.

An independent derivation for the equivalence check (``symdyn check`` compares it
with the rigid-body methods when asked): no inertia tensor appears, only the
positions of the point masses of :func:`symdyn.robot.point_masses.equivalent`.
"""

from __future__ import annotations

import symengine as se
import sympy as sp

from symdyn.dynamics.result import Dynamics, friction_vector, joint_symbols, motor_inertia_matrix
from symdyn.program.conversion import to_sympy
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.robot.bodies import link_bodies
from symdyn.robot.kinematics import forward_kinematics
from symdyn.robot.point_masses import equivalent

__all__ = ["derive"]


def derive(robot, systems=None):
    """Equations of motion of *robot* with every link replaced by its point masses.

    An independent derivation for the equivalence check: only particles, no
    inertia tensors. ``M = Σ_k m_k·J_kᵀ·J_k`` with ``J_k`` the Jacobian of point k's
    position, C by the Christoffel symbols of M, ``G = ∂V/∂q`` with
    ``V = −Σ_k m_k·g·p_k``; motor inertia and friction as in the other methods.

    Parameters
    ----------
    robot : RobotSpec
    systems : list, optional
        Point masses per link (default: :func:`symdyn.robot.point_masses.equivalent` of
        each body of each link, the payload's included; see :mod:`symdyn.robot.bodies`).

    Returns
    -------
    Dynamics
        With ``method="point_masses"``.
    """
    n = robot.n
    q, qd, qdd = joint_symbols(n)
    if systems is None:
        systems = [[point for body in bodies for point in equivalent(body)]
                   for bodies in link_bodies(robot)]
    kin = forward_kinematics(robot, q)
    qs = [se.sympify(x) for x in q]
    mass_matrix = [[se.Integer(0)] * n for _ in range(n)]
    potential = se.Integer(0)
    gravity = [se.sympify(g) for g in robot.gravity]
    for i, system in enumerate(systems):
        T = kin.transforms[i]
        for mass, position in system:
            point = T[:3, :3] * sp.Matrix(position) + T[:3, 3]
            p = [se.sympify(x) for x in point]
            jac = [[p[r].diff(qs[c]) for c in range(n)] for r in range(3)]
            m = se.sympify(mass)
            for a in range(n):
                for b in range(a, n):
                    mass_matrix[a][b] += m * sum((jac[r][a] * jac[r][b] for r in range(3)),
                                                 se.Integer(0))
            potential -= m * sum((gravity[r] * p[r] for r in range(3)), se.Integer(0))
    for a in range(n):
        for b in range(a):
            mass_matrix[a][b] = mass_matrix[b][a]
    rates = [se.sympify(x) for x in qd]
    partials = symengine_jacobian([entry for row in mass_matrix for entry in row], qs)
    dM = [[[partials[i * n + j][k] for j in range(n)] for i in range(n)] for k in range(n)]
    coriolis = [[sum(((dM[i][k][j] + dM[j][k][i] - dM[k][i][j]) * rates[i]
                      for i in range(n)), se.Integer(0)) / 2 for j in range(n)]
                for k in range(n)]
    grav = [potential.diff(qs[k]) for k in range(n)]
    symbols = list(q) + list(qd) + list(qdd) + list(robot.params)
    to = lambda rows: sp.Matrix(len(rows), len(rows[0]),  # noqa: E731
                                to_sympy([x for row in rows for x in row], symbols))
    M = to(mass_matrix) + motor_inertia_matrix(robot)
    C = to(coriolis)
    G = to([[g] for g in grav])
    F = friction_vector(robot, qd)
    tau = M * qdd + C * qd + G + F
    return Dynamics(robot=robot, method="point_masses", q=q, qd=qd, qdd=qdd, M=M, C=C,
                    G=G, F=F, tau=tau, params=robot.params)
