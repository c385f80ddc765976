"""Lagrange's equations from the link Jacobians (energy based), in shared nested form.

* ``M(q) = Σ_i m_i J_vi^T J_vi + (R_i^T J_ωi)^T I_i (R_i^T J_ωi)`` (+ G²·Jm on the
  diagonal), with the link frames and COM Jacobians of :mod:`symdyn.robot.kinematics`
  (``R_i^T J_ωi`` is the angular Jacobian in link frame i, where the inertia
  tensor ``I_i`` is given, so ``R_i I_i R_i^T`` is never formed);
* ``C_kj = Σ_i Γ_kij qd_i`` with the Christoffel symbols of the first kind
  ``Γ_kij = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k)``;
* ``G = ∂V/∂q`` with ``V = −Σ m_i g·p_ci``.

Nothing is expanded. The kinematics, M and V are built on symengine as a DAG
of shared subexpressions (a link transform is used by every later link, a
Jacobian column by every entry of its row), and C and G are symengine
derivatives of that DAG, which symengine forms with memoisation, so their size
grows with the DAG of M, not with its expansion. The result is converted to
sympy once, keeping the sharing (:mod:`symdyn.program.conversion`). A generic arm — full
inertia tensors, offsets and twists that are not multiples of π/2 — costs the
same as a textbook one; expanding into a normal form (which is what makes a
generic arm explode) is left to the places where it pays: the emitted closed
forms (:mod:`symdyn.optimize.closed_form`) and the symbolic proof (:mod:`symdyn.verify.equivalence`).

Constant offsets and twists stay exact (``cos(3/10)`` is an atom of the DAG):
keeping them costs nothing here, and it keeps the 30-digit check exact.

This derivation shares nothing with Newton–Euler or Kane but the kinematics.
"""

from __future__ import annotations

import symengine as se
import sympy as sp

from symdyn.dynamics.result import Dynamics, friction_vector, joint_symbols, motor_inertia_matrix
from symdyn.methods.spatial import dot
from symdyn.program.conversion import to_symengine, to_sympy
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.robot.bodies import link_bodies
from symdyn.robot.kinematics import com_jacobians, forward_kinematics, point_jacobians
from symdyn.robot.spec import RobotSpec

__all__ = ["derive", "lagrangian_terms"]


def _matrix(matrix: sp.Matrix, memo: dict) -> list[list]:
    flat = to_symengine(list(matrix), memo)
    return [flat[r * matrix.cols:(r + 1) * matrix.cols] for r in range(matrix.rows)]




def lagrangian_terms(robot: RobotSpec, q, qd) -> tuple[list, list, list]:
    """M (n×n, rigid links plus motor inertia), C (n×n) and G (n) as symengine DAGs.

    Parameters
    ----------
    robot : RobotSpec
    q, qd : sympy.Matrix
        Joint symbols (see :func:`symdyn.dynamics.result.joint_symbols`).

    Returns
    -------
    tuple
        ``(M, C, G)`` as nested lists of symengine expressions.
    """
    n = robot.n
    kin = forward_kinematics(robot, q)
    linear, angular = com_jacobians(robot, q, kin)
    memo: dict = {}
    zero = se.Integer(0)
    gravity = to_symengine(robot.gravity, memo)
    motor = motor_inertia_matrix(robot)
    mass_matrix = [[zero] * n for _ in range(n)]
    potential = zero
    for i, body in ((i, body) for i, bodies in enumerate(link_bodies(robot))
                    for body in bodies):
        if body is robot.links[i]:
            where, jv, jw = kin.com_positions[i], linear[i], angular[i]
        else:                                   # the payload, fixed in link frame n
            frame = kin.transforms[i]
            where = frame[:3, :3] * sp.Matrix(body.com) + frame[:3, 3]
            jv, jw = point_jacobians(robot, kin, i, where)
        mass = to_symengine([body.mass], memo)[0]
        jv = _matrix(jv, memo)
        jw = _matrix(jw, memo)
        rot = _matrix(kin.transforms[i][:3, :3], memo)
        inertia = _matrix(body.inertia_matrix, memo)
        position = to_symengine(list(where), memo)
        # angular Jacobian in link frame i, then I_i times it
        local = [[dot([rot[k][r] for k in range(3)], [jw[k][c] for k in range(3)])
                  for c in range(n)] for r in range(3)]
        spun = [[dot(inertia[r], [local[k][c] for k in range(3)]) for c in range(n)]
                for r in range(3)]
        for a in range(i + 1):          # columns beyond joint i are zero
            for b in range(a, i + 1):
                translational = dot([jv[r][a] for r in range(3)], [jv[r][b] for r in range(3)])
                rotational = dot([local[r][a] for r in range(3)], [spun[r][b] for r in range(3)])
                mass_matrix[a][b] = mass_matrix[a][b] + mass * translational + rotational
        potential = potential - mass * dot(gravity, position)
    for a in range(n):
        mass_matrix[a][a] = mass_matrix[a][a] + to_symengine([motor[a, a]], memo)[0]
        for b in range(a):
            mass_matrix[a][b] = mass_matrix[b][a]

    qs = to_symengine(list(q), memo)
    rates = to_symengine(list(qd), memo)
    # dM[k][i][j] = ∂M_ij/∂q_k, once per symmetric pair, all pairs differentiated together
    pairs = [(i, j) for i in range(n) for j in range(i, n)]
    partials = symengine_jacobian([mass_matrix[i][j] for i, j in pairs], qs)
    dM = [[[zero] * n for _ in range(n)] for _ in range(n)]
    for (i, j), row in zip(pairs, partials):
        for k in range(n):
            dM[k][i][j] = dM[k][j][i] = row[k]
    half = se.Rational(1, 2)
    coriolis = [[half * se.Add(*[(dM[i][k][j] + dM[j][k][i] - dM[k][i][j]) * rates[i]
                                 for i in range(n)])
                 for j in range(n)] for k in range(n)]
    gravity_torque = [potential.diff(x) for x in qs]
    return mass_matrix, coriolis, gravity_torque


def derive(robot: RobotSpec) -> Dynamics:
    """Equations of motion by Lagrange's method.

    Examples
    --------
    >>> from symdyn.robot.loader import load_robot
    >>> dyn = derive(load_robot("twolink"))
    >>> dyn.M.shape, dyn.C.shape, dyn.G.shape
    ((2, 2), (2, 2), (2, 1))
    """
    n = robot.n
    q, qd, qdd = joint_symbols(n)
    mass_matrix, coriolis, gravity = lagrangian_terms(robot, q, qd)
    accelerations = to_symengine(list(qdd))
    rates = to_symengine(list(qd))
    torque = [se.Add(*[mass_matrix[k][j] * accelerations[j] + coriolis[k][j] * rates[j]
                       for j in range(n)]) + gravity[k] for k in range(n)]
    symbols = list(q) + list(qd) + list(qdd) + list(robot.params)
    flat = [e for row in mass_matrix for e in row] + [e for row in coriolis for e in row] \
        + list(gravity) + torque
    values = to_sympy(flat, symbols)
    M = sp.Matrix(n, n, values[:n * n])
    C = sp.Matrix(n, n, values[n * n:2 * n * n])
    G = sp.Matrix(values[2 * n * n:2 * n * n + n])
    friction = friction_vector(robot, qd)
    tau = sp.Matrix(values[2 * n * n + n:]) + friction
    return Dynamics(robot=robot, method="lagrange", q=q, qd=qd, qdd=qdd, M=M, C=C, G=G,
                    F=friction, tau=tau, params=robot.params)
