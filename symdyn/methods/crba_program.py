"""A customised composite-rigid-body algorithm that writes M(q) as a straight-line Program.

The mass-matrix counterpart of :mod:`symdyn.methods.newton_euler_program`, with
its frames, its naming of every nonzero component and its folding of the
robot's zeros and ones (:class:`~symdyn.methods.newton_euler_program.ProgramBuilder`):

1. from the tip, each composite body ``i..n`` is described in frame i by its
   mass, its first moment ``h`` and its inertia tensor ``J`` about origin i; the
   composite of link i+1 is moved into frame i by
   ``h ← R h + m p`` and ``J ← R J Rᵀ + 2 (p·h) E − h pᵀ − p hᵀ + m (|p|² E − p pᵀ)``
   (``h`` already turned by R, p the origin of frame i+1 in frame i);
2. a unit acceleration of joint i moves composite i rigidly about (or along) the
   joint axis ``k`` through the point ``O``: the force and the moment about origin i
   are ``F = k × (h − m O)``, ``N = J k − h × (k × O)`` (revolute) or ``F = m k``,
   ``N = h × k`` (prismatic);
3. ``M_ji`` (j ≤ i) is the torque of joint j under that force, carried down the
   chain as in the backward pass of Newton–Euler.

Armature inertias ``G² Jm`` are added on the diagonal. Only the lower triangle is
computed. The test suite checks the result against every derivation.

Examples
--------
>>> from symdyn.robot.loader import load_robot
>>> program = mass_matrix_program(load_robot("twolink"))
>>> program.outputs["M"].shape
(2, 2)
"""

from __future__ import annotations

import sympy as sp

from symdyn.dynamics.result import joint_symbols, motor_inertia_matrix
from symdyn.methods.newton_euler_program import ProgramBuilder, finish_program, robot_frames
from symdyn.methods.spatial import cross, dot, mat_vec
from symdyn.program.form import Program
from symdyn.robot.bodies import about_origin, link_bodies
from symdyn.robot.spec import RobotSpec

__all__ = ["mass_matrix_program"]




def _moved_into_parent(build, rotation, offset, body):
    """The composite *body* of frame i+1 (about origin i+1) in frame i, about origin i+1,
    with the position p of origin i+1 in frame i."""
    mass, first, inertia = body
    p = build.vector(mat_vec(rotation, offset))
    h = build.vector(mat_vec(rotation, first))
    # R J Rᵀ, symmetric: R (J Rᵀ) with J Rᵀ named column by column
    j_rt = [build.vector([sum(inertia[r][k] * rotation[c, k] for k in range(3))
                          for r in range(3)]) for c in range(3)]        # column c of J Rᵀ
    turned = [[None] * 3 for _ in range(3)]
    for r in range(3):
        for c in range(r, 3):
            turned[r][c] = turned[c][r] = build.name(
                sum(rotation[r, k] * j_rt[c][k] for k in range(3)))
    return mass, h, turned, p


def mass_matrix_program(robot: RobotSpec, *, motor: bool = True, axisymmetric: bool = True,
                        output: str = "M") -> Program:
    """Straight-line Program of ``M(q)`` by a customised composite-rigid-body algorithm.

    Parameters
    ----------
    robot : RobotSpec
    motor : bool
        Add the armature inertias G²·Jm on the diagonal.
    axisymmetric : bool
        Compute an axisymmetric last link in its joint frame (see
        :mod:`symdyn.methods.newton_euler_program`).
    output : str
        Name of the output (n×n).

    Returns
    -------
    Program
        Inputs ``q`` (and ``params``), sines and cosines named ``s2 = sin(q2)``.
    """
    n = robot.n
    q = joint_symbols(n)[0]
    build = ProgramBuilder(params=robot.params)
    standard = robot.convention == "standard"
    links, geometry, trig_values = robot_frames(robot, q, axisymmetric)
    bodies = link_bodies(robot, links)

    composite = [None] * n
    for i in reversed(range(n)):
        mass, first, inertia = about_origin(bodies[i])
        if i < n - 1:
            rotation, offset, _ = geometry[i + 1]
            m_c, h_c, j_c, p = _moved_into_parent(build, rotation, offset, composite[i + 1])
            ph, pp = dot(p, h_c), dot(p, p)
            for r in range(3):
                for c in range(3):
                    shift = (2 * ph if r == c else 0) - h_c[r] * p[c] - p[r] * h_c[c] \
                        + m_c * ((pp if r == c else 0) - p[r] * p[c])
                    inertia[r][c] = inertia[r][c] + j_c[r][c] + shift
            first = [a + b + m_c * c for a, b, c in zip(first, h_c, p)]
            mass = mass + m_c
        first = build.vector(first)
        named = {}
        for r in range(3):
            for c in range(r, 3):
                named[r, c] = named[c, r] = build.name(inertia[r][c])
        composite[i] = (mass, first, [[named[r, c] for c in range(3)] for r in range(3)])

    def torque(j, force, moment):
        _, offset, axis = geometry[j]
        if not links[j].is_revolute:
            return dot(axis, force)
        if standard:
            moment = [a + b for a, b in zip(moment, cross(offset, force))]
        return dot(axis, moment)

    entries = [[sp.Integer(0)] * n for _ in range(n)]
    for i in range(n):
        mass, first, inertia = composite[i]
        _, offset, axis = geometry[i]
        if links[i].is_revolute:
            point = [-o for o in offset] if standard else [0, 0, 0]
            force = build.vector(cross(axis, [h - mass * o for h, o in zip(first, point)]))
            moment = build.vector([
                dot(inertia[r], axis) - e
                for r, e in enumerate(cross(first, cross(axis, point)))])
        else:
            force = build.vector([mass * a for a in axis])
            moment = build.vector(cross(first, axis))
        entries[i][i] = torque(i, force, moment)
        for j in reversed(range(i)):
            rotation, offset, _ = geometry[j + 1]
            shifted = [a + b for a, b in zip(moment, cross(offset, force))]
            force = build.vector(mat_vec(rotation, force))
            moment = build.vector(mat_vec(rotation, shifted))
            entries[i][j] = entries[j][i] = torque(j, force, moment)
    named = [[None] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            value = entries[i][j]
            named[i][j] = named[j][i] = value if sp.sympify(value).is_Atom \
                else build.name(value)
    matrix = sp.Matrix(named)
    if motor:
        matrix += motor_inertia_matrix(robot)
    inputs = {"q": tuple(q)}
    if robot.params:
        inputs["params"] = tuple(robot.params)
    return finish_program(build, inputs, {output: matrix}, trig_values)
