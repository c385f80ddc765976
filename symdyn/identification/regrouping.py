"""The regrouping rules of base parameters (Gautier & Khalil 1990, Mayeda et al. 1990).

Each rule is an exact null vector of the regressor: a unit body (a point mass, a
first moment, an inertia) of link j that moves exactly as if it were fixed to
link j−1 is moved there, expressed in link j−1's frame by
:func:`transform_parameters`. :mod:`symdyn.identification.base_parameters`
applies them and cross-checks the count with the numerical rank.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from symdyn.identification.standard_parameters import INERTIA_ENTRIES, LINK_PARAMETERS
from symdyn.robot.kinematics import link_transform, rot_x, tool_transform
from symdyn.robot.mass_properties import point_inertia, rotated

__all__ = ['transform_parameters', 'payload_map', 'payload_rules', 'joint_frames', 'frame_change', 'regrouping_rules', 'motor_rules', 'omega_along_axes', 'PIVOTS', 'RULE_TEXT']


def transform_parameters(values, rotation: sp.Matrix, position: sp.Matrix) -> list:
    """The ten parameters of a body given in frame B, expressed in frame A.

    ``rotation``, ``position`` are the pose of B in A. With ``h_A = R·h``:
    ``m' = m``, ``h' = h_A + m·p`` and
    ``I' = R·I·Rᵀ + 2(p·h_A)·1 − p·h_Aᵀ − h_A·pᵀ + m(|p|²·1 − p·pᵀ)``.

    Examples
    --------
    >>> transform_parameters([1, 0, 0, 0, 0, 0, 0, 0, 0, 0], sp.eye(3), sp.Matrix([2, 0, 0]))
    [1, 2, 0, 0, 0, 4, 4, 0, 0, 0]
    """
    m = sp.sympify(values[0])
    h = sp.Matrix(values[1:4])
    inertia = sp.zeros(3, 3)
    for name, value in zip(LINK_PARAMETERS[4:], values[4:]):
        r, c = INERTIA_ENTRIES[name]
        inertia[r, c] = inertia[c, r] = value
    R, p = sp.Matrix(rotation), sp.Matrix(position)
    h_a = R * h
    new_inertia = (rotated(inertia, R) + 2 * (p.T * h_a)[0, 0] * sp.eye(3) - p * h_a.T
                   - h_a * p.T + point_inertia(m, p))
    out = [m, *(h_a + m * p)]
    out += [new_inertia[INERTIA_ENTRIES[name]] for name in LINK_PARAMETERS[4:]]
    return [sp.nsimplify(sp.expand(x)) if isinstance(x, sp.Float) else sp.expand(x)
            for x in out]


def payload_map(robot) -> sp.Matrix:
    """The 10 × 10 matrix A taking the payload's parameters (tool frame) to link frame n.

    Column k is :func:`transform_parameters` of the k-th unit parameter with the tool
    frame's pose in link frame n, so ``pi_n + A·pi_P`` is link n with the payload on.
    """
    tool = tool_transform(robot)
    rotation, position = tool[:3, :3], tool[:3, 3]
    columns = []
    for k in range(10):
        unit = [sp.Integer(0)] * 10
        unit[k] = sp.Integer(1)
        columns.append(transform_parameters(unit, rotation, position))
    return sp.Matrix(10, 10, lambda r, c: columns[c][r])


def payload_rules(robot, T: sp.Matrix) -> list:
    """Exact null vectors of ``Y_F`` that move the payload's parameters into link n's.

    ``Y_P = Y_n·A`` (:func:`payload_map`), so ``e_Pk − A[:, k]`` (on link n's block) is a
    null vector of Y, ``T`` times it one of ``Y_F``; each pivots on a payload parameter.
    Applied before the rules of link n, so what they regroup carries the payload.
    """
    if robot.payload is None:
        return []
    carried = T[10 * (robot.n - 1):10 * robot.n, 10 * (robot.n - 1):10 * robot.n] \
        * payload_map(robot)
    p = T.rows
    rules = []
    for k in range(10):
        vector = [sp.Integer(0)] * p
        vector[10 * robot.n + k] = sp.Integer(1)
        for row in range(10):
            vector[10 * (robot.n - 1) + row] = -sp.expand(carried[row, k])
        rules.append((vector, 10 * robot.n + k, f"the payload is fixed to link {robot.n}"))
    return rules


def _unit_body(kind: str) -> list:
    v = [sp.Integer(0)] * 10
    if kind == "mass":
        v[0] = sp.Integer(1)
    elif kind == "mz":
        v[3] = sp.Integer(1)
    elif kind == "disc":                       # inertia diag(1, 1, 0)
        v[4] = v[5] = sp.Integer(1)
    else:                                      # one inertia entry
        v[4 + LINK_PARAMETERS[4:].index(kind)] = sp.Integer(1)
    return v


#: Which parameter of link j a rule eliminates, in order of preference.
PIVOTS = {"mass": ("m",), "mz": ("mz", "my", "mx"), "disc": ("YY", "XX", "ZZ"),
           "XX": ("XX", "YY", "ZZ", "XY", "YZ", "XZ"), "YY": ("YY", "ZZ", "XX", "XY", "YZ", "XZ"),
           "ZZ": ("ZZ", "XX", "YY", "XY", "YZ", "XZ"), "XY": ("XY", "XZ", "YZ", "XX", "YY", "ZZ"),
           "YZ": ("YZ", "XZ", "XY", "XX", "YY", "ZZ"), "XZ": ("XZ", "XY", "YZ", "XX", "YY", "ZZ")}


RULE_TEXT = {"mass": "point mass on the joint axis", "mz": "first moment along the joint axis",
              "disc": "inertia symmetric about the joint axis (XX + YY)"}


def joint_frames(robot, j: int):
    """Poses (C, D) with A_j(q) = C · motion(q) · D; C of F_j in frame j−1, D of frame j in F_j."""
    link = robot.links[j]
    if robot.convention == "standard":
        D = sp.eye(4)
        D[:3, :3] = rot_x(link.alpha)
        D[0, 3] = link.a
    else:
        D = sp.eye(4)
    A0 = link_transform(link, sp.Integer(0), robot.convention)
    C = sp.simplify(A0 * D.inv())
    return C, D


def frame_change(robot, p: int):
    """Exact p × p matrices (T, T⁻¹) with ``pi_F = T·pi``: each link's parameters in F_j.

    Identity for the modified convention (F_j is frame j) and on motor and
    friction parameters.
    """
    T, Tinv = sp.eye(p), sp.eye(p)
    for j in range(robot.n):
        _, D = joint_frames(robot, j)
        if D == sp.eye(4):
            continue
        Dinv = D.inv()
        for k in range(10):
            unit = [sp.Integer(0)] * 10
            unit[k] = sp.Integer(1)
            T[10 * j:10 * j + 10, 10 * j + k] = sp.Matrix(
                transform_parameters(unit, D[:3, :3], D[:3, 3]))
            Tinv[10 * j:10 * j + 10, 10 * j + k] = sp.Matrix(
                transform_parameters(unit, Dinv[:3, :3], Dinv[:3, 3]))
    return T, Tinv


def regrouping_rules(robot, p: int):
    """Exact null vectors of Y_F (F_j coordinates) from the regrouping rules."""
    rules = []
    for j in reversed(range(robot.n)):
        link = robot.links[j]
        kinds = ("mass", "mz", "disc") if link.is_revolute else \
            ("XX", "YY", "ZZ", "XY", "YZ", "XZ")
        if j > 0:
            C, _ = joint_frames(robot, j)
            _, D_prev = joint_frames(robot, j - 1)
            into_prev = D_prev * C            # pose of F_j (q_j = 0) in F_{j-1}
        for kind in kinds:
            body = _unit_body(kind)
            vector = [sp.Integer(0)] * p
            vector[10 * j:10 * j + 10] = body
            if j > 0:
                on_prev = transform_parameters(body, into_prev[:3, :3], into_prev[:3, 3])
                for k in range(10):
                    vector[10 * (j - 1) + k] -= on_prev[k]
            pivot = 10 * j + LINK_PARAMETERS.index(PIVOTS[kind][0])
            text = RULE_TEXT.get(kind, f"inertia entry {kind}")
            target = f"link {j}" if j > 0 else "the fixed base (no effect)"
            rules.append((vector, pivot, f"joint {j + 1} "
                          f"{'revolute' if link.is_revolute else 'prismatic'}: {text} of "
                          f"link {j + 1} moves with {target}"))
    return rules


def motor_rules(reg, omega_along_axis):
    """Reflected motor inertia Ia_j regroups with the inertia about joint j's axis.

    For a revolute joint j whose previous link never turns about axis j
    (``ω_{j−1}·z_j ≡ 0``, always true for joint 1), link j turns about that axis
    at exactly ``qd_j``: an inertia ``ZZ`` in F_j has the kinetic energy
    ``ZZ·qd_j²/2``, that of the armature ``Ia_j``.
    """
    rules = []
    robot = reg.robot
    for j, link in enumerate(robot.links):
        name = f"Ia{j + 1}"
        if not link.is_revolute or name not in reg.names or not omega_along_axis[j]:
            continue
        vector = [sp.Integer(0)] * reg.p
        vector[10 * j:10 * j + 10] = [-x for x in _unit_body("ZZ")]
        vector[reg.names.index(name)] = sp.Integer(1)
        text = (f"joint {j + 1}: the armature turns at qd{j + 1} like link {j + 1} about its "
                f"axis, since link {j} never turns about axis {j + 1}" if j else
                "joint 1: the armature and link 1 both turn at qd1 about axis 1")
        rules.append((vector, reg.names.index(name), text))
    return rules


def omega_along_axes(reg, q, qd) -> list[bool]:
    """Per joint j: is ω of link j−1 along joint j's axis identically zero?"""
    import symengine as se

    from symdyn.methods.newton_euler import link_geometry
    from symdyn.methods.spatial import add, dot, scale, symengine_vector, transpose_vec
    robot = reg.robot
    geometry = link_geometry(robot, reg.q)
    omega = [se.Integer(0)] * 3
    dots = []
    for j, (link, (rotation, _, axis), rate) in enumerate(zip(robot.links, geometry,
                                                                 symengine_vector(reg.qd))):
        C, _ = joint_frames(robot, j)
        axis_prev = [se.sympify(C[k, 2]) for k in range(3)]
        dots.append(dot(omega, axis_prev))
        omega_in = transpose_vec(rotation, omega)
        omega = add(omega_in, scale(rate, axis)) if link.is_revolute else omega_in
    args = [se.sympify(s) for s in (*reg.q, *reg.qd)]
    values = np.asarray(se.Lambdify(args, dots)(np.hstack([q, qd]))).reshape(len(q), -1)
    return [bool(np.all(np.abs(values[:, j]) < 1e-12)) for j in range(robot.n)]
