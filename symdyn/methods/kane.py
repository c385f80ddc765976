"""Kane's method on :mod:`sympy.physics.mechanics`.

The robot is rebuilt from its DH rows (or joint placements) as a chain of
``ReferenceFrame`` objects (one per link, oriented with ``orient_body_fixed`` and,
for placements, ``orient_axis``), ``Point`` objects for the
link origins and centres of mass (placed with ``locatenew``) and one
``RigidBody`` per link. The generalized coordinates are the joint variables
``q_i(t)``, the generalized speeds ``u_i = q̇_i`` (kinematic differential
equations ``q̇ − u = 0``), and the only applied loads are the weights ``m_i g``
at the centres of mass. :class:`~sympy.physics.mechanics.KanesMethod` forms
``Fr + Fr* = 0``; the joint torque needed to produce ``u̇ = q̈`` is
``tau = −(Fr + Fr*)``.

This module does not use :mod:`symdyn.robot.kinematics`: Kane's derivation is kept
independent of the Lagrange and Newton–Euler ones so that comparing them means
something.

Velocities and accelerations are handed to sympy explicitly and recursively,
each expressed in the frame of its own link and each obtained from the previous
link's through the adjacent direction cosine matrix only: a velocity as its
Jacobian times the speeds, an acceleration as the Jacobian times ``u̇`` plus its
velocity-product part. Every dot product inside ``KanesMethod`` is then between
vectors of one frame, no product of the whole chain of rotation matrices is
formed, and nothing is differentiated with respect to time by the library.

For the derivation every non-trivial entry of that recursion (rotation
matrices, Jacobian entries, velocity-product parts, gravity in each frame) is
a named symbol (:func:`build_system` with ``compact=True``): the partial
velocities are then single symbols, and ``KanesMethod`` multiplies expressions
of a few terms whatever the arm, where the written-out entries of a generic
arm (full inertia tensors, offsets and twists that are not multiples of π/2)
nest and grow with every link. The names are put back afterwards on symengine,
each definition once, which gives the result as a DAG of shared
subexpressions (converted to sympy keeping the sharing, :mod:`symdyn.program.conversion`);
``C = ½ ∂c/∂qd`` is symengine's derivative of that DAG. Kane's method itself
(partial velocities, ``Fr``, ``Fr*``, the mass matrix) is entirely sympy's
``KanesMethod``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import symengine as se
import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.physics.mechanics import (
    KanesMethod,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
)

from symdyn.dynamics.result import Dynamics, friction_vector, joint_symbols, motor_inertia_matrix
from symdyn.errors import SymdynError
from symdyn.program.conversion import to_symengine, to_sympy
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.robot.bodies import link_bodies
from symdyn.robot.spec import RobotSpec

__all__ = ["derive", "build_system", "KaneSystem"]


@dataclass(frozen=True)
class KaneSystem:
    """The sympy.physics.mechanics model of a robot, as :func:`build_system` makes it.

    Attributes
    ----------
    base : ReferenceFrame
        Inertial frame (frame 0).
    frames : tuple of ReferenceFrame
        Link frames 1..n.
    origins, centres : tuple of Point
        Link frame origins and centres of mass, 1..n.
    bodies : tuple of RigidBody
        The links 1..n, then the payload if the spec has one.
    loads : tuple of (Point, Vector)
        Weights at the centres of mass, in the order of *bodies*.
    q, u : tuple of sympy.Function
        Generalized coordinates q_i(t) and speeds u_i(t).
    definitions : tuple of (sympy.Dummy, sympy.Expr)
        With ``compact=True``, the named kinematic quantities in the order they
        were formed (each refers to q(t), u(t) and earlier names only); empty otherwise.
    """

    base: ReferenceFrame
    frames: tuple
    origins: tuple
    centres: tuple
    bodies: tuple
    loads: tuple
    q: tuple
    u: tuple
    definitions: tuple = ()


class _Names:
    """Names every non-trivial entry of the kinematic recursion (or none).

    Called on a matrix, it returns the matrix with each entry that is more than
    an atom replaced by a fresh ``Dummy``, and records the definition. The
    recursion of :func:`build_system` then handles expressions of a few terms
    at every link instead of the nested products of all the links before it.
    """

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.definitions: list = []

    def __call__(self, matrix: sp.Matrix) -> sp.Matrix:
        if not self.enabled:
            return matrix
        return sp.Matrix(matrix).applyfunc(self._name)

    def _name(self, expr):
        if expr.is_Atom or (expr.is_Mul and len(expr.args) == 2 and expr.args[0].is_Number
                            and expr.args[1].is_Atom):
            return expr
        symbol = sp.Dummy(f"k{len(self.definitions)}")
        self.definitions.append((symbol, expr))
        return symbol


def _skew(v: sp.Matrix) -> sp.Matrix:
    """The matrix of ``v ×``."""
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def build_system(robot: RobotSpec, *, compact: bool = False) -> KaneSystem:
    """Build frames, points, bodies and weights of *robot* in sympy.physics.mechanics.

    Link frame i is oriented relative to frame i−1 by body-fixed rotations:
    ``Rz(theta_i) Rx(alpha_i)`` (standard DH, joint i about/along ``z_{i-1}``) or
    ``Rx(alpha_{i-1}) Rz(theta_i)`` (modified DH, joint i about/along ``z_i``),
    with q_i added to theta (revolute) or d (prismatic). Angular velocities and
    accelerations of the frames, velocities and accelerations of the points are
    set explicitly, each expressed in its own link frame: a velocity as its
    Jacobian times the speeds (``ω_i = J_ωi u``, ``v_Ci = J_Ci u``), an
    acceleration as the Jacobian times ``u̇`` plus the velocity-product part
    (``α_i = J_ωi u̇ + ᾱ_i(q, u)``), each Jacobian and velocity-product part
    obtained from the previous link's through the adjacent direction cosine matrix.

    Parameters
    ----------
    robot : RobotSpec
    compact : bool
        Name every non-trivial entry of the recursion (Jacobian entries, rotation
        matrices, velocity-product parts; see :attr:`KaneSystem.definitions`), so
        that Kane's method works on expressions of a few terms. Off, the model is
        written out in full (as a reader would inspect it).

    Returns
    -------
    KaneSystem

    Examples
    --------
    >>> from symdyn.robot.reader import load_spec_text
    >>> robot = load_spec_text('''
    ... name: pendulum
    ... convention: standard
    ... parameters: [l, m]
    ... links:
    ...   - {joint: revolute, a: l, alpha: 0, d: 0, theta: 0, mass: m, com: [0, 0, 0],
    ...      inertia: [0, 0, 0, 0, 0, 0]}
    ... ''')
    >>> system = build_system(robot)
    >>> system.centres[0].vel(system.base)
    l*u1(t)*L1.y
    """
    n = robot.n
    t = dynamicsymbols._t
    q = list(dynamicsymbols(f"q1:{n + 1}"))
    u = list(dynamicsymbols(f"u1:{n + 1}"))
    speeds = sp.Matrix(u)
    rates = sp.Matrix([ui.diff(t) for ui in u])
    name = _Names(compact)
    base = ReferenceFrame("N")
    origin = Point("O0")
    origin.set_vel(base, 0)
    standard = robot.convention == "standard"
    placed = robot.convention == "urdf"

    frames, origins, centres, bodies, loads = [], [], [], [], []
    parent, parent_origin = base, origin
    zero = sp.zeros(3, 1)
    # Of the parent, all in the parent frame: the angular Jacobian and the Jacobian of the
    # origin's velocity, the angular velocity, the velocity-product parts of the angular
    # acceleration and of the origin's acceleration, and gravity.
    jw, jv = sp.zeros(3, n), sp.zeros(3, n)
    omega, omega_bias, accel_bias = zero, zero, zero
    g_parent = sp.Matrix(robot.gravity)
    carried = link_bodies(robot)
    for i, link in enumerate(robot.links):
        revolute = link.is_revolute
        theta = link.theta + q[i] if revolute else sp.sympify(link.theta)
        d = sp.sympify(link.d) if revolute else link.d + q[i]
        a, alpha = sp.sympify(link.a), sp.sympify(link.alpha)
        frame = ReferenceFrame(f"L{i + 1}")
        if placed:
            frame, axis, point = _placed_link(link, i, q[i], parent, parent_origin)
        elif standard:
            # frame i = frame i-1 · Rz(theta) · Rx(alpha); joint axis z_{i-1}
            frame.orient_body_fixed(parent, (theta, alpha, 0), "ZXZ")
            axis = parent.z
            point = parent_origin.locatenew(f"O{i + 1}", d * parent.z + a * frame.x)
        else:
            # frame i = frame i-1 · Rx(alpha_{i-1}) · Rz(theta); joint axis z_i
            frame.orient_body_fixed(parent, (alpha, theta, 0), "XZX")
            axis = frame.z
            point = parent_origin.locatenew(f"O{i + 1}", a * parent.x + d * frame.z)
        # Everything below is in frame i: a parent-frame column is brought over by the
        # adjacent rotation only (components in frame i = frame.dcm(parent) · components).
        rot = name(frame.dcm(parent))
        z = axis.to_matrix(frame)
        jw_parent, omega_parent = name(rot * jw), name(rot * omega)
        omega_bias_parent = name(rot * omega_bias)
        jw = sp.Matrix(jw_parent)
        if revolute:
            jw[:, i] = z
            omega = name(omega_parent + u[i] * z)
            omega_bias = name(omega_bias_parent + omega_parent.cross(u[i] * z))
        else:
            omega, omega_bias = omega_parent, omega_bias_parent
        # The offset O_{i-1} -> O_i is fixed in frame i (standard DH) or in frame i-1
        # (modified DH), apart from the prismatic stroke along the joint axis; w × offset
        # is -offset × w.
        if standard:
            j_turn, w, w_bias = jw, omega, omega_bias
        else:
            j_turn, w, w_bias = jw_parent, omega_parent, omega_bias_parent
        offset = name(point.pos_from(parent_origin).to_matrix(frame))
        jv = sp.Matrix(name(rot * jv - _skew(offset) * j_turn))
        accel = rot * accel_bias + w_bias.cross(offset) + w.cross(w.cross(offset))
        if not revolute:
            jv[:, i] = jv[:, i] + z
            accel += 2 * w.cross(u[i] * z)
        accel_bias = name(accel)
        frame.set_ang_vel(base, _vector(frame, jw * speeds))
        frame.set_ang_acc(base, _vector(frame, jw * rates + omega_bias))
        point.set_vel(base, _vector(frame, jv * speeds))
        point.set_acc(base, _vector(frame, jv * rates + accel_bias))

        placed_bodies = []
        for k, part in enumerate(carried[i]):
            label = f"{i + 1}" if k == 0 else "P"           # "P": the payload
            r = sp.Matrix(part.com)
            com = point.locatenew(f"C{label}", _vector(frame, r))
            jc = name(jv - _skew(r) * jw)
            com_bias = name(accel_bias + omega_bias.cross(r) + omega.cross(omega.cross(r)))
            com.set_vel(base, _vector(frame, jc * speeds))
            com.set_acc(base, _vector(frame, jc * rates + com_bias))
            ixx, iyy, izz, ixy, iyz, ixz = part.inertia
            # sympy's inertia() takes (frame, ixx, iyy, izz, ixy, iyz, izx)
            central = inertia(frame, ixx, iyy, izz, ixy, iyz, ixz)
            placed_bodies.append((com, RigidBody(f"B{label}", com, frame, part.mass,
                                                 (central, com)), part.mass))
        g_parent = name(rot * g_parent)
        frames.append(frame)
        origins.append(point)
        centres.append(placed_bodies[0][0])
        for com, body, mass in placed_bodies:
            bodies.append(body)
            loads.append((com, mass * _vector(frame, g_parent)))
        parent, parent_origin = frame, point
    return KaneSystem(base, tuple(frames), tuple(origins), tuple(centres), tuple(bodies),
                      tuple(loads), tuple(q), tuple(u), tuple(name.definitions))


def _placed_link(link, i: int, qi, parent: ReferenceFrame, parent_origin: Point):
    """Frame, joint axis and origin of a ``convention: urdf`` link.

    Each placement ``(xyz, rpy)`` is an intermediate frame turned from the previous
    one by body-fixed Z-Y-X angles (yaw, pitch, roll) — URDF's ``Rz Ry Rx`` — and
    moved by xyz (in the previous frame); the link frame then turns by q about the
    axis (revolute), or the origin slides by q along it (prismatic).
    """
    frame, point = parent, parent_origin
    for k, (xyz, rpy) in enumerate(link.origin):
        roll, pitch, yaw = (sp.sympify(v) for v in rpy)
        placed = ReferenceFrame(f"P{i + 1}_{k + 1}")
        placed.orient_body_fixed(frame, (yaw, pitch, roll), "ZYX")
        offset = sum((sp.sympify(c) * e for c, e in zip(xyz, (frame.x, frame.y, frame.z))),
                     sp.S.Zero * frame.x)
        point = point.locatenew(f"P{i + 1}_{k + 1}", offset)
        frame = placed
    k_x, k_y, k_z = (sp.sympify(c) for c in link.axis)
    axis = k_x * frame.x + k_y * frame.y + k_z * frame.z
    link_frame = ReferenceFrame(f"L{i + 1}")
    if link.is_revolute:
        link_frame.orient_axis(frame, axis, qi)
        origin = point.locatenew(f"O{i + 1}", 0 * frame.x)
    else:
        link_frame.orient_axis(frame, axis, 0)
        origin = point.locatenew(f"O{i + 1}", qi * axis)
    return link_frame, axis, origin


def _vector(frame: ReferenceFrame, components: sp.Matrix):
    return components[0] * frame.x + components[1] * frame.y + components[2] * frame.z


def _time_functions(matrices) -> set:
    """Functions of time and their derivatives left in *matrices* (should be none).

    Walks each distinct subexpression once: the trees share most of their nodes,
    and a plain tree walk (``atoms``) would visit the shared ones many times.
    """
    seen, found = set(), set()
    stack = [entry for matrix in matrices for entry in matrix]
    while stack:
        expr = stack.pop()
        if expr in seen:
            continue
        seen.add(expr)
        if isinstance(expr, (sp.Derivative, AppliedUndef)):
            found.add(expr)
        else:
            stack.extend(expr.args)
    return found


def _renamed(robot: RobotSpec, mapping: dict) -> RobotSpec:
    """*robot* with symbols renamed (values only; no checks are needed for a renaming)."""
    def sub(expr):
        return sp.sympify(expr).xreplace(mapping)

    def sub_link(link):
        return replace(
            link, a=sub(link.a), alpha=sub(link.alpha), d=sub(link.d), theta=sub(link.theta),
            mass=sub(link.mass), com=tuple(map(sub, link.com)),
            inertia=tuple(map(sub, link.inertia)),
            motor=link.motor and replace(link.motor, inertia=sub(link.motor.inertia),
                                         gear=sub(link.motor.gear)),
            friction=link.friction and replace(
                link.friction, viscous=sub(link.friction.viscous),
                coulomb=tuple(map(sub, link.friction.coulomb))),
            origin=link.origin and tuple((tuple(map(sub, xyz)), tuple(map(sub, rpy)))
                                         for xyz, rpy in link.origin))

    return replace(robot, gravity=tuple(map(sub, robot.gravity)),
                   tool=tuple((tuple(map(sub, xyz)), tuple(map(sub, rpy)))
                              for xyz, rpy in robot.tool),
                   payload=robot.payload and robot.payload.mapped(sub),
                   links=tuple(map(sub_link, robot.links)),
                   params=tuple(mapping.get(p, p) for p in robot.params))


def derive(robot: RobotSpec) -> Dynamics:
    """Equations of motion of *robot* by Kane's method.

    Parameters
    ----------
    robot : RobotSpec

    Returns
    -------
    Dynamics
        ``M = ∂tau/∂qdd`` (KanesMethod's mass matrix) plus the motor inertia
        G²·Jm; ``G = tau(q, 0, 0)`` and the velocity-product vector
        ``c = tau(q, qd, 0) − G`` from ``tau = −(Fr + Fr*)``; ``C = ½ ∂c/∂qd``
        (Christoffel form); ``F`` the joint friction; ``tau`` the Kane torque
        plus G²·Jm·qdd and F. ``time_s`` is left to :func:`symdyn.methods.derive`.

    Raises
    ------
    SymdynError
        If a function of time survived the conversion to plain symbols (a bug).

    Examples
    --------
    >>> from symdyn.robot.reader import load_spec_text
    >>> robot = load_spec_text('''
    ... name: pendulum
    ... convention: standard
    ... parameters: [g, l, m]
    ... gravity: [0, -g, 0]
    ... links:
    ...   - {joint: revolute, a: l, alpha: 0, d: 0, theta: 0, mass: m, com: [0, 0, 0],
    ...      inertia: [0, 0, 0, 0, 0, 0]}
    ... ''')
    >>> dyn = derive(robot)
    >>> dyn.M, dyn.G
    (Matrix([[l**2*m]]), Matrix([[g*l*m*cos(q1)]]))
    """
    time = dynamicsymbols._t
    if time in robot.params:
        # A spec parameter named like sympy's time symbol would be differentiated as time.
        stand_in = sp.Dummy("t")
        dyn = derive(_renamed(robot, {time: stand_in}))
        back = {stand_in: time}
        return replace(dyn, robot=robot, params=robot.params,
                       **{name: matrix.xreplace(back) for name, matrix in dyn.terms().items()})
    return _derive(robot)


def _derive(robot: RobotSpec) -> Dynamics:
    time = dynamicsymbols._t
    system = build_system(robot, compact=True)
    n = robot.n
    kane = KanesMethod(system.base, q_ind=system.q, u_ind=system.u,
                       kd_eqs=[qi.diff(time) - ui for qi, ui in zip(system.q, system.u)])
    fr, frstar = kane.kanes_equations(system.bodies, system.loads)
    # Fr + Fr* = 0 with Fr* = -(MM u' + nonMM) and, here, Fr the weights only; the torque
    # that produces u' = qdd is tau = -(Fr + Fr*) = MM qdd + nonMM - Fr. MM
    # (``mass_matrix``) is assembled by KanesMethod from the partial velocities, nonMM
    # holds the velocity products (u' = 0) and -Fr = G, the gravity torque.
    udot_zero = dict.fromkeys((ui.diff(time) for ui in system.u), 0)
    mass = kane.mass_matrix
    velocity_products = (-frstar).xreplace(udot_zero)
    gravity = -fr

    # The names of the recursion are put back on symengine, each definition once, so
    # the result is the DAG of the recursion (the definitions are small; what they
    # refer to is shared, not copied), in plain symbols.
    q, qd, qdd = joint_symbols(n)
    se_q, se_qd, se_qdd = (to_symengine(list(x)) for x in (q, qd, qdd))
    memo: dict = {}
    for i in range(n):
        memo[system.q[i]] = se_q[i]
        memo[system.u[i]] = se_qd[i]
        memo[system.u[i].diff(time)] = se_qdd[i]
    for symbol, definition in system.definitions:
        memo[symbol] = to_symengine([definition], memo)[0]
    mass_se = to_symengine(list(mass), memo)
    bias_se = to_symengine(list(velocity_products), memo)
    gravity_se = to_symengine(list(gravity), memo)
    motors = motor_inertia_matrix(robot)
    motor_se = to_symengine(list(motors), memo)
    mass_se = [m + j for m, j in zip(mass_se, motor_se)]
    half = se.Rational(1, 2)
    # C = ½ ∂c/∂qd (see :func:`symdyn.dynamics.result.christoffel_from_bias`), the entries
    # differentiated together so that a shared part is differentiated once
    coriolis_se = [half * entry for row in symengine_jacobian(bias_se, se_qd) for entry in row]
    torque_se = [se.Add(*[mass_se[k * n + j] * se_qdd[j] for j in range(n)])
                 + bias_se[k] + gravity_se[k] for k in range(n)]
    symbols = list(q) + list(qd) + list(qdd) + list(robot.params)
    everything = mass_se + coriolis_se + list(gravity_se) + torque_se
    stray = set().union(*(e.free_symbols for e in everything)) - set(to_symengine(symbols))
    if stray:
        raise SymdynError("Kane's equations kept unknown symbols: "
                          + ", ".join(sorted(map(str, stray))))
    values = to_sympy(everything, symbols)
    M = sp.Matrix(n, n, values[:n * n])
    C = sp.Matrix(n, n, values[n * n:2 * n * n])
    G = sp.Matrix(values[2 * n * n:2 * n * n + n])
    leftover = _time_functions((M, C, G))
    if leftover:
        raise SymdynError("Kane's equations kept functions of time: "
                          + ", ".join(sorted(map(str, leftover))))
    F = friction_vector(robot, qd)
    tau = sp.Matrix(values[2 * n * n + n:]) + F
    return Dynamics(robot=robot, method="kane", q=q, qd=qd, qdd=qdd, M=M, C=C, G=G, F=F,
                    tau=tau, params=robot.params)
