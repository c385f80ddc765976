"""A customised recursion that writes the Coriolis matrix C(q, qd) as a straight-line Program.

C is the Christoffel form (``C·qd`` the velocity terms, ``Ṁ − 2C`` skew), computed
without any derivative, in the frames, naming and folding of
:mod:`symdyn.methods.newton_euler_program` and :mod:`symdyn.methods.crba_program`.
With spatial vectors of link k in its own frame (motion ``(ω, u)``: angular velocity
and velocity of the frame origin; force ``(n, f)``: moment about the origin and force),
joint motion subspaces ``s_k`` and body inertias ``I_k``, Echeandia & Wensing (2021,
"Numerical methods to compute the Coriolis matrix and Christoffel symbols for
rigid-body systems") write the Christoffel C as

    C = Σ_k J_kᵀ (I_k J̇_k + B_k J_k),   B(v) = ½ [(v ×*) I − I (v ×) + (I v) ×̄*],

whose columns of ``J̇_k`` are ``ṡ_j = v_j × s_j``. Summed over the bodies beyond a
joint, every term is a *composite* quantity, so the recursion has the structure of
the composite-rigid-body algorithm:

* ``B s = ½ İ s + ½ s ×* p`` and ``Bᵀ s = ½ İ s − ½ s ×* p``, with ``İ = v ×* I − I v ×``
  the rate of change of the body's inertia and ``p = I v`` its momentum; İ is an
  inertia-like matrix of mass 0, "first moment" ``d = ω × h + m u`` and 3×3 block
  ``K x = ω × Jx − J(ω × x) − u × (h × x) − h × (u × x)``, so composites of İ move
  between frames by the same rule as inertias (``h ← R h + m p`` with m = 0, …);
* with ``I^C``, ``İ^C``, ``p^C`` the composites of the bodies from link b on,
  ``f_b = I^C_b ṡ_b + ½ İ^C_b s_b + ½ s_b ×* p^C_b`` gives the entries above the
  diagonal, ``C_ab = s_a · f_b`` (a < b, f_b carried down to frame a as a force);
* ``g_a = I^C_a s_a`` and ``h_a = ½ İ^C_a s_a − ½ s_a ×* p^C_a`` give the diagonal
  and below, ``C_ab = g_a · ṡ_b + h_a · s_b`` (a ≥ b, both carried down to frame b).

Examples
--------
>>> from symdyn.robot.loader import load_robot
>>> program = coriolis_program(load_robot("twolink"))
>>> program.outputs["C"].shape
(2, 2)
"""

from __future__ import annotations

import sympy as sp

from symdyn.dynamics.result import joint_symbols
from symdyn.methods.newton_euler_program import ProgramBuilder, finish_program, robot_frames
from symdyn.methods.spatial import add, cross, dot, mat_vec, scale, transpose_vec
from symdyn.program.form import Program
from symdyn.robot.bodies import about_origin, link_bodies
from symdyn.robot.spec import RobotSpec

__all__ = ["coriolis_program"]


def _motion_subspace(link, offset, axis, standard: bool) -> tuple[list, list]:
    """``s = (angular, linear)`` of a joint at the origin of its link frame."""
    if not link.is_revolute:
        return [0, 0, 0], list(axis)
    # standard DH: the axis runs through the previous origin, -offset in this frame
    return list(axis), (cross(axis, offset) if standard else [0, 0, 0])


def _inertia_times(mass, first, matrix, motion) -> list[list]:
    """``I s`` of an inertia-like (mass, first moment, 3×3 block) and a motion (a, b)."""
    a, b = motion
    moment = add(mat_vec(matrix, a), cross(first, b))
    force = add(scale(mass, b), cross(a, first)) if mass != 0 else cross(a, first)
    return [moment, force]


def _cross_force(motion, force) -> list[list]:
    """``s ×* f`` of a motion (a, b) and a force (n, f)."""
    a, b = motion
    n, f = force
    return [add(cross(a, n), cross(b, f)), cross(a, f)]


def _dot(force, motion):
    return dot(force[0], motion[0]) + dot(force[1], motion[1])


def _rate_block(build, omega, velocity, first, matrix) -> list[list]:
    """The 3×3 block K of İ = v ×* I − I v × (symmetric), column by column named."""
    columns = []
    for k in range(3):
        e = [sp.Integer(1 if r == k else 0) for r in range(3)]
        column = add(cross(omega, [matrix[r][k] for r in range(3)]),
                     scale(-1, mat_vec(matrix, cross(omega, e))),
                     scale(-1, cross(velocity, cross(first, e))),
                     scale(-1, cross(first, cross(velocity, e))))
        columns.append(column)
    named = {}
    for r in range(3):
        for c in range(r, 3):
            named[r, c] = named[c, r] = build.name(columns[c][r])
    return [[named[r, c] for c in range(3)] for r in range(3)]


def _moved(build, rotation, offset, mass, first, matrix):
    """An inertia-like (mass, first moment, block about the child origin) of frame k+1,
    in frame k about origin k; *offset* is origin k+1 in frame k+1."""
    p = build.vector(mat_vec(rotation, offset))
    h = build.vector(mat_vec(rotation, first))
    j_rt = [build.vector([sum(matrix[r][k] * rotation[c, k] for k in range(3))
                          for r in range(3)]) for c in range(3)]
    turned = [[None] * 3 for _ in range(3)]
    for r in range(3):
        for c in range(r, 3):
            turned[r][c] = turned[c][r] = sum(rotation[r, k] * j_rt[c][k] for k in range(3))
    ph, pp = dot(p, h), dot(p, p)
    block = [[turned[r][c] + (2 * ph if r == c else 0) - h[r] * p[c] - p[r] * h[c]
              + mass * ((pp if r == c else 0) - p[r] * p[c]) for c in range(3)]
             for r in range(3)]
    return [a + mass * b for a, b in zip(h, p)], block, p


def _force_down(build, rotation, p, force) -> list[list]:
    """A force of frame k+1 at origin k+1, in frame k at origin k (p: origin k+1 in k)."""
    n, f = force
    f_new = build.vector(mat_vec(rotation, f))
    n_new = build.vector(add(mat_vec(rotation, n), cross(p, f_new)))
    return [n_new, f_new]


def coriolis_program(robot: RobotSpec, *, axisymmetric: bool = True,
                     output: str = "C") -> Program:
    """Straight-line Program of the Christoffel-form ``C(q, qd)`` by a composite recursion.

    Parameters
    ----------
    robot : RobotSpec
    axisymmetric : bool
        Compute an axisymmetric last link in its joint frame (see
        :mod:`symdyn.methods.newton_euler_program`).
    output : str
        Name of the output (n×n).

    Returns
    -------
    Program
        Inputs ``q, qd`` (and ``params``), sines and cosines named ``s2 = sin(q2)``.
    """
    n = robot.n
    q, qd, _ = joint_symbols(n)
    build = ProgramBuilder(params=robot.params)
    standard = robot.convention == "standard"
    links, geometry, trig_values = robot_frames(robot, q, axisymmetric)
    bodies = link_bodies(robot, links)

    # forward: velocities, motion subspaces and their rates, in each link's frame
    omega, velocity = [sp.Integer(0)] * 3, [sp.Integer(0)] * 3
    motions, rates, twists = [], [], []
    for i, link in enumerate(links):
        rotation, offset, axis = geometry[i]
        s = _motion_subspace(link, offset, axis, standard)
        omega_in = build.vector(transpose_vec(rotation, omega))
        velocity = build.vector(add(transpose_vec(rotation, velocity),
                                    cross(omega_in, offset), scale(qd[i], s[1])))
        omega = build.vector(add(omega_in, scale(qd[i], s[0])))
        motions.append(s)
        twists.append((omega, velocity))
        # ṡ = v × s = (ω × a, ω × b + u × a)
        rates.append([build.vector(cross(omega, s[0])),
                      build.vector(add(cross(omega, s[1]), cross(velocity, s[0])))])

    # backward: composite inertia, inertia rate and momentum of links i..n, in frame i
    composite = [None] * n
    for i in reversed(range(n)):
        mass, first, block = about_origin(bodies[i])
        omega, velocity = twists[i]
        momentum = _inertia_times(mass, first, block, (omega, velocity))
        rate_first = add(cross(omega, first), scale(mass, velocity))
        rate_block = _rate_block(build, omega, velocity, first, block)
        if i < n - 1:
            rotation, offset, _ = geometry[i + 1]
            c_mass, c_first, c_block, c_rate_first, c_rate_block, c_momentum = composite[i + 1]
            moved_first, moved_block, p = _moved(build, rotation, offset, c_mass, c_first,
                                                 c_block)
            rate_moved, rate_moved_block, _ = _moved(build, rotation, offset, 0,
                                                     c_rate_first, c_rate_block)
            mass = mass + c_mass
            first = add(first, moved_first)
            block = [[a + b for a, b in zip(r1, r2)] for r1, r2 in zip(block, moved_block)]
            rate_first = add(rate_first, rate_moved)
            rate_block = [[a + b for a, b in zip(r1, r2)]
                          for r1, r2 in zip(rate_block, rate_moved_block)]
            carried = _force_down(build, rotation, p, c_momentum)
            momentum = [add(momentum[0], carried[0]), add(momentum[1], carried[1])]
        sym = lambda m: [[build.name(m[r][c]) if c >= r else None for c in range(3)]  # noqa: E731
                         for r in range(3)]
        named_block, named_rate = sym(block), sym(rate_block)
        for r in range(3):
            for c in range(r):
                named_block[r][c] = named_block[c][r]
                named_rate[r][c] = named_rate[c][r]
        composite[i] = (mass, build.vector(first), named_block, build.vector(rate_first),
                        named_rate, [build.vector(momentum[0]), build.vector(momentum[1])])

    def half(vector):
        return [sp.Rational(1, 2) * x for x in vector]

    entries = [[sp.Integer(0)] * n for _ in range(n)]
    for a in range(n):
        mass, first, block, rate_first, rate_block, momentum = composite[a]
        s = motions[a]
        inertia_s = _inertia_times(mass, first, block, s)
        rate_s = _inertia_times(0, rate_first, rate_block, s)
        spin = _cross_force(s, momentum)
        # above the diagonal: f_a, carried down to every earlier joint
        f = [build.vector(add(x, half(y), half(z))) for x, y, z in
             zip(_inertia_times(mass, first, block, rates[a]), rate_s, spin)]
        # the diagonal and below: g_a and h_a, carried down to every earlier joint
        g = [build.vector(x) for x in inertia_s]
        h = [build.vector(add(half(y), scale(-sp.Rational(1, 2), z))) for y, z in
             zip(rate_s, spin)]
        entries[a][a] = _dot(g, rates[a]) + _dot(h, s)
        for b in reversed(range(a)):
            rotation, offset, _ = geometry[b + 1]
            p = build.vector(mat_vec(rotation, offset))
            f, g, h = (_force_down(build, rotation, p, x) for x in (f, g, h))
            entries[b][a] = _dot(f, motions[b])
            entries[a][b] = _dot(g, rates[b]) + _dot(h, motions[b])
    matrix = sp.Matrix(n, n, lambda r, c: build.name(entries[r][c]))
    inputs = {"q": tuple(q), "qd": tuple(qd)}
    if robot.params:
        inputs["params"] = tuple(robot.params)
    return finish_program(build, inputs, {output: matrix}, trig_values)
