"""A customised articulated-body algorithm that writes forward dynamics as a straight-line Program.

Featherstone's articulated-body algorithm (*Rigid Body Dynamics Algorithms*, 2008,
Table 7.1) computes ``qdd = M(q)⁻¹ (tau − h(q, qd))`` in O(n) without forming M.
This module writes it like the other customised recursions
(:mod:`symdyn.methods.newton_euler_program`, :mod:`symdyn.methods.crba_program`):
every nonzero component is named, and the robot's zeros, ones and constants fold
(:class:`~symdyn.methods.newton_euler_program.ProgramBuilder`). Spatial vectors are
kept as pairs of 3-vectors at the origin of each link frame, in its axes: a motion
``(ω, v_O)`` and a force ``(n_O, f)``; an articulated inertia as the blocks
``(A, B, C)`` of ``[[A, B], [Bᵀ, C]]`` (``n = A ω̇ + B v̇``, ``f = Bᵀ ω̇ + C v̇``; a rigid
body about its frame origin has ``A = J_O``, ``B = [m c]×``, ``C = m 1``):

1. outward: each link's velocity, its velocity-product acceleration
   ``c = v × S qd`` and its bias force ``v ×* I v``;
2. inward: ``U = IA S``, ``D = Sᵀ U + G² Jm`` (the armature), ``u = tau − F(qd) − Sᵀ pA``,
   and the articulated inertia and bias passed to the parent,
   ``Ia = IA − U Uᵀ / D``, ``pa = pA + Ia c + U u / D``, moved into the parent's frame;
3. outward: ``qdd_i = (u_i − Uᵀ a'_i) / D_i`` with ``a'_i`` the acceleration passed on
   from the parent plus ``c_i``, gravity entering as the base's acceleration ``−g``.

Moving an articulated inertia to the parent shifts its reference point by the
origin offset and turns it by the joint's rotation; the shift is made in whichever
frame holds the offset as a constant (the child's in the standard convention, the
parent's in the modified one and in URDF), so it costs constant products only.

Polished and CSE'd, this costs 1.42 (Panda) to 1.61 (UR5e) times the weighted
operations of forward dynamics by the LDLᵀ factors of the emitted M and h on the
bundled 6- and 7-joint arms, though it divides fewer times (the pivots of a constant
tip fold); on the generic arms of ``benchmarks/generic_arms.py`` 1.34 at 7 joints,
1.11 at 10 and 0.99 at 13 (``benchmarks/qdd_routes.py``), as Featherstone's counts
lead one to expect for short chains. The generated ``qdd`` therefore stays
:func:`symdyn.program.ldlt.append_forward_dynamics`. The test suite checks this
Program against every derivation's M and h and against Pinocchio's ``aba``.

Examples
--------
>>> from symdyn.robot.loader import load_robot
>>> program = articulated_body_program(load_robot("twolink"))
>>> list(program.inputs), program.outputs["qdd"].shape
(['q', 'qd', 'tau'], (2, 1))
"""

from __future__ import annotations

import sympy as sp

from symdyn.dynamics.result import friction_vector, joint_symbols, motor_inertia_matrix
from symdyn.methods.newton_euler_program import ProgramBuilder, finish_program, robot_frames
from symdyn.methods.spatial import cross, dot, mat_vec, transpose_vec
from symdyn.program.form import Program
from symdyn.program.ldlt import torque_symbols
from symdyn.robot.bodies import about_origin, link_bodies
from symdyn.robot.spec import RobotSpec

__all__ = ["articulated_body_program"]


def _skew(r) -> list[list]:
    """``[r]×``, the matrix of ``r × ·``."""
    return [[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]]


def _product(a, b) -> list[list]:
    """The 3×3 product of two nested lists."""
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _shifted(build: ProgramBuilder, inertia, r):
    """The articulated inertia *inertia* about a point ``−r`` from its reference point
    (r: from the new reference point to the old), in the same axes.

    With ``T = [[1, 0], [−[r]×, 1]]`` mapping a motion at the new point to the old one,
    the inertia becomes ``Tᵀ IA T``: ``A − B[r]× − (B[r]×)ᵀ − [r]× C [r]×``,
    ``B + [r]× C``, ``C``.
    """
    a, b, c = inertia
    rx = _skew(r)
    b_rx, rx_c = _product(b, rx), _product(rx, c)
    rx_c_rx = _product(rx_c, rx)
    shifted_a = [[None] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(i, 3):
            shifted_a[i][j] = shifted_a[j][i] = build.name(
                a[i][j] - b_rx[i][j] - b_rx[j][i] - rx_c_rx[i][j])
    shifted_b = [[build.name(b[i][j] + rx_c[i][j]) for j in range(3)] for i in range(3)]
    return shifted_a, shifted_b, c


def _turned(build: ProgramBuilder, rotation, block, symmetric: bool):
    """``R X Rᵀ`` of a 3×3 block (its upper triangle mirrored when *symmetric*)."""
    left = [[build.name(sum(rotation[r, k] * block[k][c] for k in range(3)))
             for c in range(3)] for r in range(3)]
    out = [[None] * 3 for _ in range(3)]
    for r in range(3):
        for c in range(3):
            if symmetric and c < r:
                out[r][c] = out[c][r]
            else:
                out[r][c] = build.name(sum(left[r][k] * rotation[c, k] for k in range(3)))
    return out


def _constant(vector) -> bool:
    return not any(sp.sympify(e).free_symbols for e in vector)


class _Joint:
    """One link's geometry as the recursion uses it: rotation R (frame i in frame i−1),
    origin offset in frame i (``offset``) and in frame i−1 (``parent_offset``), and the
    motion subspace ``S = (axis, linear)`` at origin i."""

    def __init__(self, link, geometry, standard: bool):
        self.rotation, offset, axis = geometry
        self.offset = list(offset)
        self.parent_offset = [sp.expand(e) for e in mat_vec(self.rotation, offset)]
        # shift where the offset is a constant (fewer symbols: the cheaper frame)
        self.shift_in_child = _constant(self.offset) or not _constant(self.parent_offset)
        if link.is_revolute:
            through = [-o for o in offset] if standard else [0, 0, 0]   # a point of the axis
            self.axis = list(axis)
            self.linear = [sp.expand(e) for e in cross(through, axis)]
        else:
            self.axis, self.linear = [sp.Integer(0)] * 3, list(axis)

    def motion_in(self, build: ProgramBuilder, angular, linear):
        """A motion of frame i−1 (at its origin) in frame i, at origin i."""
        rotation = self.rotation
        if self.shift_in_child:
            turned = build.vector(transpose_vec(rotation, angular))
            moved = [a + b for a, b in zip(transpose_vec(rotation, linear),
                                           cross(turned, self.offset))]
            return turned, build.vector(moved)
        moved = build.vector([a + b for a, b in zip(linear, cross(angular, self.parent_offset))])
        return build.vector(transpose_vec(rotation, angular)), \
            build.vector(transpose_vec(rotation, moved))

    def force_out(self, build: ProgramBuilder, moment, force):
        """A force at origin i in frame i, at origin i−1 in frame i−1."""
        rotation = self.rotation
        turned_force = build.vector(mat_vec(rotation, force))
        if self.shift_in_child:
            shifted = build.vector([a + b for a, b in zip(moment, cross(self.offset, force))])
            return build.vector(mat_vec(rotation, shifted)), turned_force
        turned = mat_vec(rotation, moment)
        return build.vector([a + b for a, b in zip(
            turned, cross(self.parent_offset, turned_force))]), turned_force

    def inertia_out(self, build: ProgramBuilder, inertia):
        """An articulated inertia at origin i in frame i, at origin i−1 in frame i−1."""
        def turn(blocks):
            a, b, c = blocks
            return (_turned(build, self.rotation, a, True),
                    _turned(build, self.rotation, b, False),
                    _turned(build, self.rotation, c, True))
        if self.shift_in_child:
            return turn(_shifted(build, inertia, self.offset))
        return _shifted(build, turn(inertia), self.parent_offset)


def articulated_body_program(robot: RobotSpec, *, axisymmetric: bool = True,
                             output: str = "qdd") -> Program:
    """Straight-line Program of forward dynamics by a customised articulated-body algorithm.

    Parameters
    ----------
    robot : RobotSpec
    axisymmetric : bool
        Compute an axisymmetric last link in its joint frame (see
        :mod:`symdyn.methods.newton_euler_program`).
    output : str
        Name of the output (n×1).

    Returns
    -------
    Program
        Inputs ``q, qd, tau`` (and ``params``); ``qdd = M⁻¹ (tau − C qd − G − F)`` with
        the armature inertias and friction of the spec, as the emitted ``qdd``.
    """
    n = robot.n
    q, qd_symbols, _ = joint_symbols(n)
    qd = list(qd_symbols)
    torques = torque_symbols(n)
    build = ProgramBuilder(params=robot.params)
    links, geometry, trig_values = robot_frames(robot, q, axisymmetric)
    joints = [_Joint(link, geometry[i], robot.convention == "standard")
              for i, link in enumerate(links)]
    bodies = link_bodies(robot, links)
    armature = motor_inertia_matrix(robot)
    friction = friction_vector(robot, sp.Matrix(qd))
    zero = [sp.Integer(0)] * 3

    # 1. outward: velocities, velocity-product accelerations, rigid inertias, bias forces
    angular, linear = zero, zero
    product_acceleration, inertias, biases = [], [], []
    for i, joint in enumerate(joints):
        if i > 0:
            angular, linear = joint.motion_in(build, angular, linear)
        rate_w = [a * qd[i] for a in joint.axis]
        rate_v = [a * qd[i] for a in joint.linear]
        angular = build.vector([a + b for a, b in zip(angular, rate_w)])
        linear = build.vector([a + b for a, b in zip(linear, rate_v)])
        product_acceleration.append((
            build.vector(cross(angular, rate_w)),
            build.vector([a + b for a, b in zip(cross(linear, rate_w), cross(angular, rate_v))])))
        mass, first, about = about_origin(bodies[i])
        inertias.append(([[sp.sympify(e) for e in row] for row in about],
                         [[sp.sympify(e) for e in row] for row in _skew(first)],
                         [[mass if r == c else sp.Integer(0) for c in range(3)]
                          for r in range(3)]))
        momentum_n = build.vector([a + b for a, b in zip(mat_vec(about, angular),
                                                         cross(first, linear))])
        momentum_f = build.vector([mass * a - b for a, b in zip(linear, cross(first, angular))])
        biases.append((build.vector([a + b for a, b in zip(cross(angular, momentum_n),
                                                           cross(linear, momentum_f))]),
                       build.vector(cross(angular, momentum_f))))

    # 2. inward: articulated inertias and bias forces
    u_vectors, inverse_pivots, drives = [None] * n, [None] * n, [None] * n
    for i in reversed(range(n)):
        joint = joints[i]
        a, b, c = ([[build.name(e) for e in row] for row in block] for block in inertias[i])
        s_w, s_v = joint.axis, joint.linear
        u_n = build.vector([dot(a[r], s_w) + dot(b[r], s_v) for r in range(3)])
        u_f = build.vector([sum(b[k][r] * s_w[k] + c[r][k] * s_v[k] for k in range(3))
                            for r in range(3)])
        inverse = build.name(1 / build.name(dot(s_w, u_n) + dot(s_v, u_f) + armature[i, i]))
        bias_n, bias_f = biases[i]
        drive = build.name(torques[i] - friction[i] - dot(s_w, bias_n) - dot(s_v, bias_f))
        u_vectors[i], inverse_pivots[i], drives[i] = (u_n, u_f), inverse, drive
        if i == 0:
            continue
        scaled_n = build.vector([e * inverse for e in u_n])
        scaled_f = build.vector([e * inverse for e in u_f])
        art_a = [[build.name(a[r][k] - scaled_n[r] * u_n[k]) for k in range(3)] for r in range(3)]
        art_b = [[build.name(b[r][k] - scaled_n[r] * u_f[k]) for k in range(3)] for r in range(3)]
        art_c = [[build.name(c[r][k] - scaled_f[r] * u_f[k]) for k in range(3)] for r in range(3)]
        c_w, c_v = product_acceleration[i]
        passed_n = build.vector([bias_n[r] + dot(art_a[r], c_w) + dot(art_b[r], c_v)
                                 + scaled_n[r] * drive for r in range(3)])
        passed_f = build.vector([bias_f[r] + sum(art_b[k][r] * c_w[k] + art_c[r][k] * c_v[k]
                                                 for k in range(3)) + scaled_f[r] * drive
                                 for r in range(3)])
        moved = joint.inertia_out(build, (art_a, art_b, art_c))
        inertias[i - 1] = tuple([[x + y for x, y in zip(rx, ry)] for rx, ry in zip(mine, theirs)]
                                for mine, theirs in zip(inertias[i - 1], moved))
        moment, force = joint.force_out(build, passed_n, passed_f)
        parent_n, parent_f = biases[i - 1]
        biases[i - 1] = (build.vector([x + y for x, y in zip(parent_n, moment)]),
                         build.vector([x + y for x, y in zip(parent_f, force)]))

    # 3. outward: accelerations, gravity as the base's acceleration
    angular, linear = zero, [-sp.sympify(g) for g in robot.gravity]
    accelerations = []
    for i, joint in enumerate(joints):
        angular, linear = joint.motion_in(build, angular, linear)
        c_w, c_v = product_acceleration[i]
        angular = build.vector([x + y for x, y in zip(angular, c_w)])
        linear = build.vector([x + y for x, y in zip(linear, c_v)])
        u_n, u_f = u_vectors[i]
        qdd = build.name(inverse_pivots[i] * (drives[i] - dot(u_n, angular) - dot(u_f, linear)))
        accelerations.append(qdd)
        angular = build.vector([x + y * qdd for x, y in zip(angular, joint.axis)])
        linear = build.vector([x + y * qdd for x, y in zip(linear, joint.linear)])
    inputs = {"q": tuple(q), "qd": tuple(qd), "tau": tuple(torques)}
    if robot.params:
        inputs["params"] = tuple(robot.params)
    return finish_program(build, inputs, {output: sp.Matrix(accelerations)}, trig_values)
