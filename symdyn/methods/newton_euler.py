"""Recursive Newton–Euler, symbolic, for standard and modified DH and joint placements.

Everything is expressed in the frame of the link it belongs to. With ``R`` the
rotation of frame i in frame i-1, ``r`` the vector from origin i-1 to origin i
(expressed in frame i) and ``z`` the joint axis in frame i (``Rᵀ e_z`` in the
standard convention, ``e_z`` in the modified one, the spec's axis in a urdf spec,
which is otherwise treated like the modified convention), the forward pass is

* revolute:  ``ω_i = Rᵀω_{i-1} + z q̇``,  ``ω̇_i = Rᵀω̇_{i-1} + z q̈ + (Rᵀω_{i-1}) × z q̇``
* prismatic: ``ω_i = Rᵀω_{i-1}``,       ``ω̇_i = Rᵀω̇_{i-1}``
* origin:    ``a_i = Rᵀa_{i-1} + ẇ×r + w×(w×r)`` (+ ``2 w×z q̇ + z q̈`` if prismatic)

where ``w`` is the angular velocity of the body that carries ``r``: link i in
the standard convention (its origin sits at the distal end), link i-1 in the
modified one. Gravity enters as the base acceleration ``a_0 = −g``. Then
``F_i = m_i a_ci`` and ``N_i = I_i ω̇_i + ω_i × I_i ω_i`` at the centre of mass,
and the backward pass sums forces and moments about each origin. The joint
torque is the moment about the joint's own axis (through origin i-1 in the
standard convention), or the force along it for a prismatic joint.

M, c and G are read off the recursion: ``G = τ(q, 0, 0)``, ``c = τ(q, q̇, 0) − G``
with gravity off, ``M = ∂τ/∂q̈`` from a pass with only accelerations, and the
Christoffel-form ``C = ½ ∂c/∂q̇`` (see :func:`symdyn.dynamics.result.christoffel_from_bias`).
"""

from __future__ import annotations

import symengine as se
import sympy as sp

from symdyn.dynamics.result import Dynamics, friction_vector, joint_symbols, motor_inertia_matrix
from symdyn.methods.spatial import (
    add,
    cross,
    dot,
    mat_vec,
    scale,
    symengine_matrix,
    symengine_vector,
    transpose_vec,
)
from symdyn.program.conversion import to_sympy
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.robot.bodies import link_bodies
from symdyn.robot.kinematics import link_transform
from symdyn.robot.spec import RobotSpec

__all__ = ["derive", "inverse_dynamics", "link_geometry", "link_motions"]

# The recursion builds large nested expressions; symengine does that arithmetic
# (and the Jacobians of it) in C++, two orders of magnitude faster than sympy,
# whose automatic canonicalisation keeps re-asking assumptions. Results are
# converted back to sympy once, at the end.


















def link_geometry(robot: RobotSpec, q: sp.Matrix):
    """Per link: rotation R (frame i in i-1), offset r (in frame i) and axis z (in frame i)."""
    geometry = []
    for link, qi in zip(robot.links, q):
        transform = link_transform(link, qi, robot.convention)
        rotation = transform[:3, :3]
        offset = rotation.T * transform[:3, 3]
        if robot.convention == "standard":
            axis = rotation.T * sp.Matrix([0, 0, 1])
        else:  # modified DH: z_i; urdf: the spec's axis, also fixed in frame i
            axis = sp.Matrix(link.axis) if robot.convention == "urdf" else sp.Matrix([0, 0, 1])
        geometry.append((symengine_matrix(rotation), symengine_vector(offset), symengine_vector(axis)))
    return geometry


def link_motions(robot: RobotSpec, geometry, qd, qdd, gravity: bool = True) -> list:
    """The outward pass: ω, ω̇ and origin acceleration of every link, in its own frame.

    The base's acceleration is −g (gravity entered as an upward acceleration of the
    base) when *gravity*, else zero. *geometry* is :func:`link_geometry`'s.
    """
    standard = robot.convention == "standard"
    zero = [se.Integer(0)] * 3
    omega, omega_dot = zero, zero
    accel = [-se.sympify(g) for g in robot.gravity] if gravity else zero
    states = []
    for link, (rotation, offset, axis), rate, acc in zip(robot.links, geometry, qd, qdd):
        omega_in = transpose_vec(rotation, omega)
        omega_dot_in = transpose_vec(rotation, omega_dot)
        if link.is_revolute:
            omega = add(omega_in, scale(rate, axis))
            omega_dot = add(omega_dot_in, scale(acc, axis),
                             cross(omega_in, scale(rate, axis)))
        else:
            omega, omega_dot = omega_in, omega_dot_in
        carrier, carrier_dot = (omega, omega_dot) if standard else (omega_in, omega_dot_in)
        accel = add(transpose_vec(rotation, accel), cross(carrier_dot, offset),
                     cross(carrier, cross(carrier, offset)))
        if not link.is_revolute:
            accel = add(accel, scale(2, cross(carrier, scale(rate, axis))),
                         scale(acc, axis))
        states.append((omega, omega_dot, accel))
    return states


def _recursion(robot: RobotSpec, q, qd, qdd, gravity: bool) -> list:
    """The Newton–Euler recursion on symengine values; returns the n joint torques."""
    standard = robot.convention == "standard"
    geometry = link_geometry(robot, q)
    zero = [se.Integer(0)] * 3
    parts = []      # per link: (com, force, moment about the com) of each of its bodies
    for bodies, (omega, omega_dot, accel) in zip(
            link_bodies(robot), link_motions(robot, geometry, qd, qdd, gravity)):
        own = []
        for body in bodies:
            com = symengine_vector(body.com)
            com_accel = add(accel, cross(omega_dot, com), cross(omega, cross(omega, com)))
            inertia = symengine_matrix(body.inertia_matrix)
            own.append((com, scale(se.sympify(body.mass), com_accel),
                        add(mat_vec(inertia, omega_dot), cross(omega, mat_vec(inertia, omega)))))
        parts.append(own)

    n = robot.n
    tau = [se.Integer(0)] * n
    force, moment = zero, zero  # on link i from link i-1; moment about origin i, frame i
    for i in reversed(range(n)):
        link = robot.links[i]
        if i + 1 < n:
            rotation_next, offset_next, _ = geometry[i + 1]
            force_next = mat_vec(rotation_next, force)
            moment = add(mat_vec(rotation_next, moment),
                          cross(mat_vec(rotation_next, offset_next), force_next))
            force = force_next
        for com, body_force, body_moment in parts[i]:
            moment = add(moment, cross(com, body_force), body_moment)
        force = add(force, *(body_force for _, body_force, _ in parts[i]))
        _, offset, axis = geometry[i]
        if link.is_revolute:
            # Moment about the joint axis: through origin i-1 (standard) or origin i.
            joint_moment = add(moment, cross(offset, force)) if standard else moment
            tau[i] = dot(axis, joint_moment)
        else:
            tau[i] = dot(axis, force)
    return tau


def _to_sympy(values, symbols, memo: dict | None = None) -> sp.Matrix:
    # shared subexpressions stay shared (a plain conversion copies them into a tree)
    return sp.Matrix(to_sympy(values, symbols, memo))


def _se_jacobian(values, variables, symbols, memo: dict | None = None) -> sp.Matrix:
    rows = symengine_jacobian(values, [se.sympify(v) for v in variables])
    flat = to_sympy([entry for row in rows for entry in row], symbols, memo)
    return sp.Matrix(len(values), len(variables), flat)


def inverse_dynamics(robot: RobotSpec, q: sp.Matrix, qd: sp.Matrix, qdd: sp.Matrix,
                     gravity: bool = True) -> sp.Matrix:
    """Joint torques of the rigid links by the recursive Newton–Euler equations.

    Motor inertia and friction are not included. Pass zeros for qd or qdd to get
    the corresponding parts of the torque.

    Parameters
    ----------
    robot : RobotSpec
    q, qd, qdd : sympy.Matrix
        n×1 joint positions, rates and accelerations (symbols or values).
    gravity : bool
        Include the gravitational acceleration of the spec.

    Returns
    -------
    sympy.Matrix
        n×1 joint torques (forces for prismatic joints).
    """
    symbols = [s for x in list(q) + list(qd) + list(qdd) for s in sp.sympify(x).free_symbols]
    return _to_sympy(_recursion(robot, q, symengine_vector(qd), symengine_vector(qdd), gravity), symbols)


def derive(robot: RobotSpec) -> Dynamics:
    """Equations of motion by the recursive Newton–Euler equations.

    Examples
    --------
    >>> from symdyn.robot.loader import load_robot
    >>> dyn = derive(load_robot("twolink"))
    >>> dyn.method, dyn.M.shape
    ('newton_euler', (2, 2))
    """
    n = robot.n
    q, qd, qdd = joint_symbols(n)
    zero = [se.Integer(0)] * n
    rates, accelerations = symengine_vector(qd), symengine_vector(qdd)
    symbols = list(q) + list(qd) + list(qdd) + list(robot.params)
    memo: dict = {}
    gravity = _to_sympy(_recursion(robot, q, zero, zero, gravity=True), symbols, memo)
    bias = _recursion(robot, q, rates, zero, gravity=False)
    inertial = _recursion(robot, q, zero, accelerations, gravity=False)
    motor = motor_inertia_matrix(robot)
    mass_matrix = _se_jacobian(inertial, qdd, symbols, memo) + motor
    # C = ½ ∂c/∂qd, see christoffel_from_bias
    coriolis = _se_jacobian(bias, qd, symbols, memo) / 2
    friction = friction_vector(robot, qd)
    rigid = _to_sympy(_recursion(robot, q, rates, accelerations, gravity=True), symbols, memo)
    tau = rigid + motor * qdd + friction
    return Dynamics(robot=robot, method="newton_euler", q=q, qd=qd, qdd=qdd,
                    M=mass_matrix, C=coriolis, G=gravity, F=friction, tau=tau,
                    params=robot.params)
