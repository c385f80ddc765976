"""A customised recursive Newton–Euler that writes its own straight-line Program.

Where :mod:`symdyn.methods.newton_euler` builds nested expressions for the proofs,
this module is written for code generation: every step is expanded, numeric
constants and the structural zeros and ones of the specific robot are folded, and
every nonzero component of ω, ω̇, a, F, N, f, n gets its own named
intermediate — those names *are* the Program's assignments. Choices that make
the code cheaper:

* each joint's sine and cosine is one assignment, and only if used;
* ``U = [ω̇]× + [ω]×²`` is formed once per link from the six products ω_jω_k,
  since both the origin acceleration (``U·r``) and the inertial force
  ``F = m·a + U·(m·r_c)`` need it;
* moments are taken about the centre of mass and shifted,
  ``n_i = R (n_{i+1} + r_{i+1} × f_{i+1}) + r_c × F_i + N_i``, and the shifted
  vector in brackets is also the moment about the joint of link i+1 in the
  standard convention, so the joint torque is one component of it;
* every linear combination is collected by its coefficients before it is named:
  terms whose coefficients are equal up to sign share one multiplication, and a
  coefficient that is an expression of the free parameters (``m·c_x``,
  ``I_zz − I_yy``) is named once and reused. With this the Euler moment
  ``I ω̇ + ω × I ω`` is written over the entries of U (for instance
  ``I_xy (ω̇_y − ω_x ω_z) = −I_xy U_zx``);
* a last link whose mass distribution is symmetric about its own joint axis
  (centre of mass on the axis, equal transverse moments of inertia — a wrist
  flange) is computed in a frame that does not turn with its joint: its forces do
  not depend on q_n, so the rotation by q_n is never formed.

The result is checked against the symbolic models by the test suite, like
everything else emitted.
"""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from symdyn.dynamics.result import friction_vector, joint_symbols, motor_inertia_matrix
from symdyn.methods.spatial import cross, mat_vec, transpose_vec
from symdyn.program.form import Program
from symdyn.program.walk import substitute
from symdyn.robot.bodies import link_bodies
from symdyn.robot.kinematics import link_transform, rot_x
from symdyn.robot.spec import LinkSpec, RobotSpec

__all__ = ["inverse_dynamics_program", "ProgramBuilder", "axisymmetric_end", "joint_placeholders",
           "robot_frames", "finish_program"]


class ProgramBuilder:
    """Collects assignments ``name = expanded expression``, naming only what needs a name.

    Numbers, symbols and negated symbols are returned as they are; anything
    else becomes a new temporary (an expression already named, or its negation,
    returns the existing name).

    Parameters
    ----------
    prefix : str
        Temporaries are called ``<prefix>0, <prefix>1, …``.
    params : iterable of sympy.Symbol
        Free parameters of the model. Products and sums of them are coefficients
        (named once, like ``m2*cx2``), never features to collect by.

    Examples
    --------
    >>> x, y, m = sp.symbols("x y m")
    >>> build = ProgramBuilder(params=[m])
    >>> build.name(3 * x / 7 - 3 * y / 7)
    t1
    >>> build.assignments
    [(t0, x - y), (t1, 3*t0/7)]
    """

    def __init__(self, prefix: str = "t", params=()):
        self.prefix = prefix
        self.assignments: list[tuple[sp.Symbol, sp.Expr]] = []
        self._count = 0
        self._by_value: dict[sp.Expr, sp.Symbol] = {}
        self._constant: set[sp.Symbol] = set(params)

    # ------------------------------------------------------------ coefficients
    def _is_coefficient(self, factor: sp.Expr) -> bool:
        """Numbers, constants (``sqrt(2)``), parameters and their integer powers."""
        if isinstance(factor, sp.Symbol):
            return factor in self._constant
        if not factor.free_symbols:
            return True
        if factor.is_Pow:
            return factor.exp.is_Integer and self._is_coefficient(factor.base)
        return False

    def _split(self, term: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
        """``term = coefficient · feature``: numbers and parameters vs. the rest."""
        coefficient, feature = [], []
        for factor in sp.Mul.make_args(term):
            (coefficient if self._is_coefficient(factor) else feature).append(factor)
        return sp.Mul(*coefficient), sp.Mul(*feature)

    def _parameter(self, primitive: sp.Expr) -> sp.Expr:
        """A parameter expression as one symbol (named once) or as it is if atomic."""
        if primitive.is_Atom or not primitive.free_symbols:
            return primitive
        return self.name(primitive)

    def _collect(self, expr: sp.Expr) -> sp.Expr:
        """Group the terms of a sum whose coefficients agree up to a number.

        Terms are collected by feature (the non-parameter part); features whose
        numeric coefficients are equal up to sign share one multiplication, and
        features whose parameter coefficients are proportional share one named
        coefficient and one multiplication.
        """
        by_feature: dict[sp.Expr, sp.Expr] = {}
        for term in sp.Add.make_args(expr):
            coefficient, feature = self._split(term)
            by_feature[feature] = by_feature.get(feature, sp.Integer(0)) + coefficient
        groups: dict[tuple, list[tuple[sp.Expr, sp.Expr]]] = {}
        for feature, coefficient in by_feature.items():
            coefficient = sp.expand(coefficient)
            if coefficient == 0:
                continue
            if coefficient.is_Number:
                key, inner = ("number", abs(coefficient)), sp.sign(coefficient)
            else:
                content, primitive = coefficient.as_content_primitive()
                if primitive.could_extract_minus_sign():
                    content, primitive = -content, -primitive
                key, inner = ("parameter", primitive), content
            groups.setdefault(key, []).append((inner, feature))
        terms = []
        for (kind, value), members in groups.items():
            if kind == "number":
                scale, parts = value, members
            else:
                numbers = [abs(inner) for inner, _ in members]
                common = max(sorted(set(numbers)), key=numbers.count)
                scale = common * self._parameter(value)
                parts = [(inner / common, feature) for inner, feature in members]
            if len(parts) == 1:
                inner, feature = parts[0]
                terms.append(scale * inner * feature)
                continue
            combination = sp.Add(*[inner * feature for inner, feature in parts])
            terms.append(combination if scale == 1 else scale * self.name(combination))
        return sp.Add(*terms)

    # ------------------------------------------------------------------ naming
    def name(self, expr: sp.Expr, label: str | None = None) -> sp.Expr:
        """Return a symbol (or number, or ±symbol) equal to *expr*, naming it if needed."""
        expr = sp.expand(expr)
        if expr.is_Number or expr.is_Symbol or (-expr).is_Symbol:
            return expr
        if expr in self._by_value:
            return self._by_value[expr]
        if (-expr) in self._by_value:
            return -self._by_value[-expr]
        if all(s in self._constant for s in expr.free_symbols):
            grouped = expr                      # a parameter expression: a coefficient
        elif expr.is_Add:
            grouped = self._collect(expr)
        else:
            grouped = self._product(expr)
        if grouped != expr:
            if grouped.is_Number or grouped.is_Symbol or (-grouped).is_Symbol:
                return grouped
            if grouped in self._by_value:
                return self._by_value[grouped]
        symbol = sp.Symbol(label if label else f"{self.prefix}{self._count}")
        if not label:
            self._count += 1
        self.assignments.append((symbol, grouped))
        self._by_value[expr] = symbol
        self._by_value[grouped] = symbol
        if all(s in self._constant for s in grouped.free_symbols):
            self._constant.add(symbol)
        return symbol

    def _product(self, expr: sp.Expr) -> sp.Expr:
        """A product whose parameter part has several factors gets it named once."""
        if not expr.is_Mul:
            return expr
        coefficient, feature = self._split(expr)
        if feature == 1:
            return expr
        number, rest = coefficient.as_coeff_Mul()
        return number * self._parameter(rest) * feature

    def vector(self, values) -> list[sp.Expr]:
        """Name every component of *values*."""
        return [self.name(v) for v in values]








_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def _products(build: ProgramBuilder, omega) -> dict:
    """The six named products ω_jω_k (both index orders map to the same name)."""
    p = {}
    for a, b in _PAIRS:
        p[a, b] = p[b, a] = build.name(omega[a] * omega[b])
    return p


def _gyroscopic(inertia: sp.Matrix, products: dict) -> list[sp.Expr]:
    """ω × (I ω) as a linear combination of the products ω_jω_k.

    Each component is a quadratic form in ω, so with the products already named
    it costs one multiplication per distinct coefficient.
    """
    w = sp.symbols("w0:3")
    spin = inertia * sp.Matrix(w)
    out = []
    for component in sp.Matrix(w).cross(spin):
        poly = sp.Poly(sp.expand(component), *w)
        total = sp.Integer(0)
        for monomial, coeff in poly.terms():
            if coeff == 0:
                continue
            a, b = [k for k, e in enumerate(monomial) for _ in range(e)]
            total += coeff * products[a, b]
        out.append(total)
    return out


def _u_matrix(build: ProgramBuilder, p: dict, omega_dot):
    """Entries of U = [ω̇]× + [ω]×² from the named products ω_jω_k."""
    dx, dy, dz = omega_dot
    u = [[build.name(-(p[1, 1] + p[2, 2])), build.name(p[0, 1] - dz), build.name(p[0, 2] + dy)],
         [build.name(p[0, 1] + dz), build.name(-(p[0, 0] + p[2, 2])), build.name(p[1, 2] - dx)],
         [build.name(p[0, 2] - dy), build.name(p[1, 2] + dx), build.name(-(p[0, 0] + p[1, 1]))]]
    return u


def _u_times(u, vector):
    return [sum(u[r][k] * vector[k] for k in range(3)) for r in range(3)]


# ------------------------------------------------------------- axisymmetric end
def _joint_to_link(link: LinkSpec, convention: str) -> tuple[sp.Matrix, sp.Matrix]:
    """Rotation and translation from the frame turning with a revolute joint to the link frame.

    Standard DH: ``A = Rz(q) · [Rz(θ) Tz(d) Tx(a) Rx(α)]``; modified DH:
    ``A = [Rx(α) Tx(a)] · Rz(q) · [Rz(θ) Tz(d)]``; the bracket after ``Rz(q)`` is
    returned.
    """
    if convention == "urdf":
        return sp.eye(3), sp.zeros(3, 1)        # frame i turns with its joint
    theta, d = sp.sympify(link.theta), sp.sympify(link.d)
    rz = sp.Matrix([[sp.cos(theta), -sp.sin(theta), 0], [sp.sin(theta), sp.cos(theta), 0],
                    [0, 0, 1]])
    if convention == "standard":
        a, alpha = sp.sympify(link.a), sp.sympify(link.alpha)
        return rz * rot_x(alpha), sp.Matrix([a * sp.cos(theta), a * sp.sin(theta), d])
    return rz, sp.Matrix([0, 0, d])


def _in_joint_frame(link: LinkSpec, convention: str, simplify: bool = True
                    ) -> tuple[sp.Matrix, sp.Matrix]:
    rotation, translation = _joint_to_link(link, convention)
    com = rotation * sp.Matrix(link.com) + translation
    inertia = rotation * link.inertia_matrix * rotation.T
    if simplify:
        com, inertia = com.applyfunc(sp.simplify), inertia.applyfunc(sp.simplify)
    return com, inertia


def axisymmetric_end(link: LinkSpec, convention: str) -> bool:
    """True if a revolute link's mass distribution is invariant under turning about its axis.

    That is: in the frame turning with the joint, the centre of mass lies on the
    axis and the inertia tensor is ``diag(I_t, I_t, I_a)``.

    Examples
    --------
    >>> link = LinkSpec("revolute", a=0, alpha=0, d=0, theta=0, mass=1, com=(0, 0, 1),
    ...                 inertia=(2, 2, 1, 0, 0, 0))
    >>> axisymmetric_end(link, "standard")
    True
    """
    if not link.is_revolute:
        return False
    com, inertia = _in_joint_frame(link, convention, simplify=False)
    if convention == "urdf":
        k = sp.Matrix(link.axis)
        along = (k.T * inertia * k)[0]
        across = (inertia.trace() - along) / 2
        symmetric = across * (sp.eye(3) - k * k.T) + along * k * k.T
        return all(_is_zero(e) for e in (*com.cross(k), *(inertia - symmetric)))
    return all(_is_zero(e) for e in (com[0], com[1], inertia[0, 1], inertia[0, 2],
                                     inertia[1, 2], inertia[0, 0] - inertia[1, 1]))


def _is_zero(expr) -> bool:
    """Whether *expr* is exactly zero.

    A constant that is clearly nonzero at 30 digits is not (``sympy.simplify`` of
    the rotated inertia of a generic link, ``cos(1.570712)`` and all, takes
    seconds); anything else is decided exactly by ``sympy.simplify``.

    Examples
    --------
    >>> _is_zero(sp.cos(sp.Rational(1570712, 10**6))), _is_zero(sp.cos(sp.pi / 2))
    (False, True)
    """
    expr = sp.sympify(expr)
    if expr.is_number:
        value = sp.N(expr, 30)
        if value.is_Number and abs(value) > sp.Float("1e-20", 30):
            return False
    return sp.simplify(expr) == 0


def _end_link(link: LinkSpec, convention: str) -> LinkSpec:
    """The same link described in the frame turning with its joint (nothing after Rz(q))."""
    com, inertia = _in_joint_frame(link, convention)
    zero = sp.Integer(0)
    changes = dict(theta=zero, d=zero, com=tuple(com),
                   inertia=(inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1],
                            inertia[1, 2], inertia[0, 2]))
    if convention == "standard":
        changes.update(a=zero, alpha=zero)
    return replace(link, **changes)


# ------------------------------------------------------------------ recursion
def joint_placeholders(robot: RobotSpec, links, q) -> tuple[dict, dict]:
    """Per revolute joint (not the axisymmetric end) two placeholders for its cosine and
    sine, and the values they stand for: ``({i: (c, s)}, {c: cos(θ + q), s: sin(θ + q)})``."""
    placeholders, trig_values = {}, {}
    for i, link in enumerate(links):
        if link.is_revolute and link is robot.links[i]:
            c, s = sp.Dummy(f"c{i + 1}"), sp.Dummy(f"s{i + 1}")
            placeholders[i] = (c, s)
            angle = link.theta + q[i]
            trig_values[c], trig_values[s] = sp.cos(angle), sp.sin(angle)
    return placeholders, trig_values


def robot_frames(robot: RobotSpec, q, axisymmetric: bool = True):
    """The links (an axisymmetric end in its joint frame), their geometry (see
    :func:`_geometry`) and the values of the sine and cosine placeholders it uses."""
    links = list(robot.links)
    # a payload rides on link n: its frame must turn with it
    if (axisymmetric and links and robot.payload is None
            and axisymmetric_end(links[-1], robot.convention)):
        links[-1] = _end_link(links[-1], robot.convention)
    placeholders, trig_values = joint_placeholders(robot, links, q)
    return links, _geometry(robot, links, q, placeholders), trig_values


def finish_program(build: ProgramBuilder, inputs, outputs, trig_values) -> Program:
    """The Program of *build*'s assignments and *outputs*, the placeholders replaced by
    the sines and cosines (named once each, ``s2 = sin(q2)``), pruned."""
    from symdyn.program.trig_names import trig_atoms_to_symbols
    memo: dict = {}
    assignments = [(t, substitute(e, trig_values, memo)) for t, e in build.assignments]
    outputs = {k: substitute(m, trig_values, memo) for k, m in outputs.items()}
    return trig_atoms_to_symbols(Program(inputs, tuple(assignments), outputs).prune())


def _geometry(robot: RobotSpec, links, q, placeholders):
    """Per link: rotation (frame i in i-1), offset (origin i-1 → i, in frame i), axis."""
    standard = robot.convention == "standard"
    geometry = []
    for i, link in enumerate(links):
        cos_sin = placeholders.get(i)
        if link.is_revolute and cos_sin is None:
            cos_sin = (sp.Integer(1), sp.Integer(0))       # the axisymmetric end
        transform = link_transform(link, q[i], robot.convention, cos_sin)
        rotation = transform[:3, :3].applyfunc(sp.expand)
        offset = (rotation.T * transform[:3, 3]).applyfunc(sp.expand)
        if i in placeholders:
            # sin² + cos² = 1 folds the offset of a standard-DH link to a constant.
            c, s = cos_sin
            offset = offset.applyfunc(lambda e: sp.expand(e.subs(c ** 2, 1 - s ** 2)))
        if standard:
            axis = (rotation.T * sp.Matrix([0, 0, 1])).applyfunc(sp.expand)
        elif robot.convention == "urdf":
            axis = sp.Matrix(link.axis)
        else:
            axis = sp.Matrix([0, 0, 1])
        geometry.append((rotation, list(offset), list(axis)))
    return geometry


def inverse_dynamics_program(robot: RobotSpec, *, motor: bool = True, friction: bool = True,
                             velocity: bool = True, acceleration: bool = True,
                             gravity: bool = True, qdd=None, axisymmetric: bool = True,
                             output: str = "tau") -> Program:
    """Straight-line Program of ``tau(q, qd, qdd)`` by a customised Newton–Euler recursion.

    Parameters
    ----------
    robot : RobotSpec
    motor : bool
        Add the armature torques G²·Jm·qdd.
    friction : bool
        Add the friction torques F(qd).
    velocity, acceleration, gravity : bool
        Switch off the joint rates (qd = 0), the joint accelerations (qdd = 0) or
        gravity: ``velocity=acceleration=False`` gives G(q), ``acceleration=False``
        the bias ``C(q, qd)·qd + G(q) (+ F)``.
    qdd : sequence, optional
        Values for the joint accelerations (e.g. a unit vector for one column of M);
        overrides *acceleration*.
    axisymmetric : bool
        Compute an axisymmetric last link in its joint frame (see the module notes).
    output : str
        Name of the single output.

    Returns
    -------
    Program
        Inputs ``q, qd, qdd`` (and ``params`` when the model has free parameters),
        one output (n×1); sines and cosines are named as by
        :func:`symdyn.program.trig_names.trig_atoms_to_symbols` (``s2 = sin(q2)``).

    Examples
    --------
    >>> from symdyn.robot.loader import load_robot
    >>> program = inverse_dynamics_program(load_robot("twolink"))
    >>> program.outputs["tau"].shape
    (2, 1)
    """
    n = robot.n
    q, qd_symbols, qdd_symbols = joint_symbols(n)
    qd = list(qd_symbols) if velocity else [sp.Integer(0)] * n
    if qdd is not None:
        qdd = [sp.sympify(v) for v in qdd]
    else:
        qdd = list(qdd_symbols) if acceleration else [sp.Integer(0)] * n
    build = ProgramBuilder(params=robot.params)
    standard = robot.convention == "standard"

    links, geometry, trig_values = robot_frames(robot, q, axisymmetric)

    zero = [sp.Integer(0)] * 3
    omega, omega_dot = zero, zero
    accel = [-sp.sympify(g) for g in robot.gravity] if gravity else zero
    previous_u = None
    bodies = link_bodies(robot, links)
    forces, moments = [], []
    for i, link in enumerate(links):
        rotation, offset, axis = geometry[i]
        omega_in = build.vector(transpose_vec(rotation, omega))
        omega_dot_in = build.vector(transpose_vec(rotation, omega_dot))
        if link.is_revolute:
            omega_new = build.vector([omega_in[k] + axis[k] * qd[i] for k in range(3)])
            turn = cross(omega_in, [a * qd[i] for a in axis])
            omega_dot_new = build.vector([omega_dot_in[k] + axis[k] * qdd[i] + turn[k]
                                          for k in range(3)])
        else:
            omega_new, omega_dot_new = omega_in, omega_dot_in
        products = _products(build, omega_new)
        u = _u_matrix(build, products, omega_dot_new)
        if standard:
            carried = _u_times(u, offset)
            accel = build.vector([e + f for e, f in
                                  zip(transpose_vec(rotation, accel), carried)])
        else:
            # Origin i is fixed in link i-1: a_i = Rᵀ(a_{i-1} + U_{i-1} p) with p in frame i-1.
            p = mat_vec(rotation, offset)
            moved = accel if previous_u is None else build.vector(
                [accel[k] + e for k, e in enumerate(_u_times(previous_u, p))])
            accel = build.vector(transpose_vec(rotation, moved))
        if not link.is_revolute:
            coriolis = cross(omega_new, [2 * a * qd[i] for a in axis])
            accel = build.vector([accel[k] + coriolis[k] + axis[k] * qdd[i] for k in range(3)])
        force_sum, moment_sum = None, None     # Σ f_b and Σ (c_b × f_b + n_b), frame i
        for body in bodies[i]:
            mass = sp.sympify(body.mass)
            first_moment = [mass * sp.sympify(c) for c in body.com]
            force = build.vector([mass * accel[k] + e
                                  for k, e in enumerate(_u_times(u, first_moment))])
            inertia = body.inertia_matrix
            moment = build.vector([e + f for e, f in zip(mat_vec(inertia, omega_dot_new),
                                                         _gyroscopic(inertia, products))])
            own = [a + b for a, b in zip(cross([sp.sympify(c) for c in body.com], force),
                                         moment)]
            if force_sum is None:
                force_sum, moment_sum = force, own
            else:
                force_sum = build.vector([a + b for a, b in zip(force_sum, force)])
                moment_sum = [a + b for a, b in zip(moment_sum, own)]
        forces.append(force_sum)
        moments.append(moment_sum)
        omega, omega_dot, previous_u = omega_new, omega_dot_new, u

    tau = [sp.Integer(0)] * n
    f_next = n_next = None
    for i in reversed(range(n)):
        link = links[i]
        if f_next is None:
            f_i = forces[i]
            n_i = build.vector(moments[i])
        else:
            rotation_next = geometry[i + 1][0]
            f_i = build.vector([a + b for a, b in zip(mat_vec(rotation_next, f_next),
                                                       forces[i])])
            n_i = build.vector([a + b for a, b in zip(mat_vec(rotation_next, n_next),
                                                       moments[i])])
        _, offset, axis = geometry[i]
        if i > 0:
            # Moment about origin i-1 (standard: the joint of link i) in frame i.
            shifted = build.vector([a + b for a, b in zip(n_i, cross(offset, f_i))])
        else:
            shifted = [a + b for a, b in zip(n_i, cross(offset, f_i))]
        joint_moment = shifted if standard else n_i
        if link.is_revolute:
            tau[i] = sum(a * m for a, m in zip(axis, joint_moment))
        else:
            tau[i] = sum(a * f for a, f in zip(axis, f_i))
        f_next, n_next = f_i, shifted
    extra = sp.zeros(n, 1)
    if motor:
        extra += motor_inertia_matrix(robot) * sp.Matrix(qdd)
    if friction and velocity:
        extra += friction_vector(robot, qd_symbols)
    column = sp.Matrix([build.name(t) if not sp.sympify(t).is_Atom else t for t in tau])
    outputs = {output: column + extra}
    inputs = {"q": tuple(q), "qd": tuple(qd_symbols), "qdd": tuple(qdd_symbols)}
    if robot.params:
        inputs["params"] = tuple(robot.params)
    return finish_program(build, inputs, outputs, trig_values)
