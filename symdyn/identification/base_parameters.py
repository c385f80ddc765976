"""Base (identifiable) inertial parameters: ``tau = Y_b · pi_b``.

Not every standard parameter changes the torques independently: some columns of
Y are identically zero, and others are fixed linear combinations of the rest.
The base parameters are a minimal set of linear combinations of the standard
ones that still give ``tau``. symdyn computes them two independent ways and
cross-checks them:

* **Numerical rank** (Gautier 1991): Y is evaluated at ``samples`` seeded random
  states, stacked, and factored by QR with column pivoting; the rank is the
  number of diagonal entries of R with ``|R_kk| > tolerance·|R_00|``
  (default tolerance 1e-9: in double precision the structurally zero ones are
  about 1e-15 of R_00, the smallest kept ones about 1e-4 on the bundled robots).
* **Regrouping rules** (Gautier & Khalil 1990, Mayeda et al. 1990), applied
  from the last joint down. Let F_j be a frame of link j on the joint-j axis
  (z along it): frame j in the modified convention, frame j−1 turned and slid by
  the joint in the standard one. For a *revolute* joint, a point mass at F_j's
  origin, a first moment along its z and an inertia ``diag(1, 1, 0)`` in F_j
  move exactly as if they were fixed to link j−1 (they are symmetric about the
  joint axis and that inertia sees no joint rate), so ``m_j``, one first moment and
  one inertia entry of link j are regrouped into link j−1 (into nothing for
  joint 1: the base does not move). For a *prismatic* joint the six inertia
  entries of link j are regrouped (link j turns exactly like link j−1).
  Each rule is an exact null vector of Y; eliminating its pivot turns the other
  parameters it touches into the grouped combinations. Then the remaining
  columns that vanish identically are removed, each with the reason read off
  the energy (a component of ω, of the origin velocity or of gravity that is
  always zero). Dependencies the rules do not cover (special geometry) are
  found by the numerical rank on what is left and reported as such.

The two counts must agree (:attr:`BaseParameters.agrees`).

Examples
--------
>>> import symdyn
>>> base = symdyn.regressor(symdyn.load_robot("twolink")).base()
>>> base.count, base.numeric_rank
(6, 6)
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
import sympy as sp

from symdyn.errors import SymdynError
from symdyn.identification.regrouping import (
    frame_change,
    joint_frames,
    motor_rules,
    omega_along_axes,
    payload_rules,
    regrouping_rules,
)
from symdyn.identification.standard_parameters import INERTIA_ENTRIES, LINK_PARAMETERS

__all__ = ['BaseParameters', 'base_parameters', 'numerical_rank', 'DEFAULT_TOLERANCE',
           'NAMES_NOTE']


DEFAULT_TOLERANCE = 1e-9


DEFAULT_SAMPLES = 60


def numerical_rank(W: np.ndarray, tolerance: float = DEFAULT_TOLERANCE):
    """Rank of W by QR with column pivoting: ``|R_kk| > tolerance·|R_00|``.

    Returns
    -------
    (int, ndarray, ndarray)
        The rank, the column permutation and ``|diag(R)|`` (in pivot order).
    """
    _, R, perm = scipy.linalg.qr(W, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    if diag.size == 0 or diag[0] == 0:
        return 0, perm, diag
    return int(np.sum(diag > tolerance * diag[0])), perm, diag


#: What a base parameter's name means, printed under :meth:`BaseParameters.table`.
NAMES_NOTE = (
    "names: each base parameter is named after the standard parameter whose column it "
    "keeps, taken in the joint frame F_j of its link (z along joint j's axis: for standard "
    "DH, link frame j moved back by Tx(a_j)·Rx(alpha_j) to the joint; for modified DH, "
    "link frame j itself), where the regrouping rules hold. So a name without R can equal "
    "a combination of the spec's link-frame parameters (on the Puma 560, XZ3 = -XY3 + "
    "0.0203·my3: link 3's XZ about F_3 is its -XY about link frame 3 shifted by a3 = "
    "0.0203 m). R marks a name into which the rules regrouped other parameters (ZZ1R = "
    "Ia1 + YY1 + YY2 + ...): only the sum is identifiable. [values] are the robot's.")


@dataclass(frozen=True)
class BaseParameters:
    """``tau = Y_b · pi_b`` with ``pi_b = K · pi``.

    Attributes
    ----------
    Y : sympy.Matrix
        n × count, ``Y_b = Y·G`` with the exact p × count matrix :attr:`columns` (G):
        the kept columns of Y in joint-frame coordinates (F_j; frame j itself in
        the modified convention).
    names : tuple of str
        Name of each base parameter: the standard parameter whose column it keeps,
        with ``R`` appended when other parameters were grouped into it.
    combinations : tuple of sympy.Expr
        Each base parameter as a linear combination of the standard symbols.
    parameters : tuple of sympy.Expr
        The robot's values of the base parameters.
    count : int
    numeric_rank : int
        Rank of the stacked Y (QR with column pivoting, :attr:`tolerance`).
    removed : tuple of (str, str)
        Standard parameters whose column is identically zero, and why.
    regrouped : tuple of (str, str)
        Standard parameters eliminated by a rule, and the rule.
    numeric_only : tuple of str
        Parameters eliminated by the numerical rank where no rule applied (special
        geometry with prismatic joints); their coefficients are least-squares values
        rounded to the nearest simple rational within 1e-12, so for these (and only
        these) ``Y_b·pi_b = tau`` holds to about 1e-12, not exactly.
    """

    regressor: Any           #: the Regressor the base parameters are of
    Y: sp.Matrix
    names: tuple[str, ...]
    combinations: tuple[sp.Expr, ...]
    parameters: tuple[sp.Expr, ...]
    kept: tuple[int, ...]
    columns: sp.Matrix
    numeric_rank: int
    tolerance: float
    removed: tuple[tuple[str, str], ...] = ()
    regrouped: tuple[tuple[str, str], ...] = ()
    numeric_only: tuple[str, ...] = ()
    singular_values: tuple[float, ...] = field(default=(), repr=False)

    @property
    def count(self) -> int:
        return len(self.names)

    @property
    def agrees(self) -> bool:
        """The rule-based set has exactly as many parameters as the numerical rank."""
        return self.count == self.numeric_rank

    @property
    def symbols(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(n) for n in self.names)

    def tau(self) -> sp.Matrix:
        """``Y_b·pi_b`` with the robot's values."""
        return self.Y * sp.Matrix(self.parameters)

    def numeric(self):
        """Float evaluator of Y_b: ``f(q, qd, qdd)`` (N, n) arrays → (N, n, count)."""
        evaluate = self.regressor.numeric()
        G = np.array(self.columns.evalf(), dtype=float)
        return lambda q, qd, qdd: evaluate(q, qd, qdd) @ G

    def matrix(self) -> sp.Matrix:
        """K (count × p, exact) with ``pi_b = K·pi``."""
        index = {s: k for k, s in enumerate(self.regressor.symbols)}
        K = sp.zeros(self.count, self.regressor.p)
        for row, combo in enumerate(self.combinations):
            for term, coeff in sp.expand(combo).as_coefficients_dict().items():
                K[row, index[term]] = coeff
        return K

    def table(self) -> str:
        """Plain text: each base parameter with its combination, then what was dropped."""
        width = max(len(n) for n in self.names) if self.names else 4
        lines = [f"{self.regressor.robot.name}: {self.count} base parameters of "
                 f"{self.regressor.p} standard ones (numerical rank {self.numeric_rank}, "
                 f"QR with column pivoting, tolerance {self.tolerance:.0e})"]
        for name, combo, value in zip(self.names, self.combinations, self.parameters):
            shown = sp.sstr(value) if not isinstance(value, sp.Basic) or value.free_symbols \
                else f"{float(value):.6g}"
            lines.append(f"  {name:<{width}} = {sp.sstr(combo)}   [{shown}]")
        if self.removed:
            lines.append("zero columns removed:")
            lines += [f"  {name}: {reason}" for name, reason in self.removed]
        if self.numeric_only:
            lines.append("eliminated by the numerical rank only (no rule applies; "
                         "coefficients rounded to rationals within 1e-12): "
                         + ", ".join(self.numeric_only))
        lines += textwrap.wrap(NAMES_NOTE, 100,
                               subsequent_indent="  ")
        return "\n".join(lines)


def _samples(reg, count: int, seed: int):
    rng = np.random.default_rng(seed)
    n = reg.n
    q = np.empty((count, n))
    for i, link in enumerate(reg.robot.links):
        q[:, i] = rng.uniform(-np.pi, np.pi, count) if link.is_revolute \
            else rng.uniform(-1.0, 1.0, count)
    return q, rng.uniform(-2, 2, (count, n)), rng.uniform(-2, 2, (count, n))


def _zero_reason(reg, index: int, kinematics) -> str:
    """Why column *index* vanishes, from which energy terms are identically zero."""
    omega, velocity, gravity = kinematics
    link = index // 10
    name = LINK_PARAMETERS[index % 10]
    axes = "xyz"
    zero_w = [axes[k] for k in range(3) if omega[link][k]]
    zero_v = [axes[k] for k in range(3) if velocity[link][k]]
    zero_g = [axes[k] for k in range(3) if gravity[link][k]]
    where = f"link {link + 1}"
    if name == "m":
        return (f"the origin of frame {link + 1} never moves and gravity does no work on a "
                "mass there")
    if name in ("mx", "my", "mz"):
        k = "xyz".index(name[1])
        return (f"{where}'s first moment along {axes[k]} enters the energy through "
                f"(v × ω)_{axes[k]} and g_{axes[k]}, and both are always zero "
                f"(ω has zero components {', '.join(zero_w) or 'none'}, the origin velocity "
                f"{', '.join(zero_v) or 'none'}, gravity in frame {link + 1} "
                f"{', '.join(zero_g) or 'none'})")
    r, c = INERTIA_ENTRIES[name]
    listed = " and ".join(f"ω_{a}" for a in zero_w) or "none"
    return (f"{where}'s kinetic energy has the term {name}·ω_{axes[r]}·ω_{axes[c]} (ω in "
            f"frame {link + 1}), and {listed} {'is' if len(zero_w) == 1 else 'are'} always "
            "zero")


def _kinematic_zeros(reg, q, qd):
    """Per link: which components of ω, the origin velocity and gravity vanish identically."""
    import symengine as se

    from symdyn.methods.newton_euler import link_geometry
    from symdyn.methods.spatial import add, cross, mat_vec, scale, symengine_vector, transpose_vec
    robot = reg.robot
    geometry = link_geometry(robot, reg.q)
    standard = robot.convention == "standard"
    zero = [se.Integer(0)] * 3
    omega, velocity = zero, zero
    gravity = [se.sympify(g) for g in robot.gravity]
    rows = []
    for link, (rotation, offset, axis), rate in zip(robot.links, geometry,
                                                      symengine_vector(reg.qd)):
        omega_in = transpose_vec(rotation, omega)
        omega = add(omega_in, scale(rate, axis)) if link.is_revolute else omega_in
        carrier = omega if standard else omega_in
        velocity = add(transpose_vec(rotation, velocity), cross(carrier, offset))
        if not link.is_revolute:
            velocity = add(velocity, scale(rate, axis))
        gravity = transpose_vec(rotation, gravity)
        _, D = joint_frames(robot, len(rows))
        R_D = [[se.sympify(D[r, c]) for c in range(3)] for r in range(3)]
        from_origin = [-se.sympify(x) for x in (D[:3, :3].T * D[:3, 3])]
        rows.append(mat_vec(R_D, omega)
                    + mat_vec(R_D, add(velocity, cross(omega, from_origin)))
                    + mat_vec(R_D, gravity))
    args = [se.sympify(s) for s in (*reg.q, *reg.qd)]
    f = se.Lambdify(args, [x for row in rows for x in row])
    values = np.asarray(f(np.hstack([q, qd]))).reshape(len(q), robot.n, 9)
    scale = max(1.0, float(np.max(np.abs(values))))
    zero_mask = np.all(np.abs(values) < 1e-12 * scale, axis=0)
    return ([m[0:3] for m in zero_mask], [m[3:6] for m in zero_mask],
            [m[6:9] for m in zero_mask])


def base_parameters(reg, *, samples: int = DEFAULT_SAMPLES, seed: int = 0,
                    tolerance: float = DEFAULT_TOLERANCE) -> BaseParameters:
    """Base parameters of a regressor (rules, zero columns, numerical rank; see module doc).

    Parameters
    ----------
    reg : Regressor
    samples : int
        Random states stacked for the numerical rank (``samples·n ≥ 2p`` is plenty).
    seed : int
    tolerance : float
        Relative threshold on the diagonal of R.

    Raises
    ------
    SymdynError
        If the spec has free parameters (substitute them first).
    """
    if reg.robot.params:
        raise SymdynError("base parameters need numbers for every parameter of the spec; "
                          "substitute them first (RobotSpec.substitute)")
    p, n = reg.p, reg.n
    evaluate = reg.numeric()
    q, qd, qdd = _samples(reg, samples, seed)
    W = evaluate(q, qd, qdd).reshape(samples * n, p)
    rank, _, diag = numerical_rank(W, tolerance)
    T, Tinv = frame_change(reg.robot, p)
    W = W @ np.array(Tinv.evalf(), dtype=float)          # columns of Y_F = Y·T⁻¹

    # 1. regrouping rules: Gaussian elimination with exact null vectors (F_j coordinates)
    K = {k: {l: T[k, l] for l in range(p) if T[k, l] != 0} for k in range(p)}
    alive = list(range(p))
    grouped: set[int] = set()
    regrouped = []
    rules = (payload_rules(reg.robot, T) + regrouping_rules(reg.robot, p)
             + motor_rules(reg, omega_along_axes(reg, q, qd)))
    for vector, pivot, text in rules:
        if pivot is None or pivot not in K:
            continue
        vk = vector[pivot]
        for l, vl in enumerate(vector):
            if l == pivot or vl == 0 or l not in K:
                continue
            factor = -vl / vk
            for key, coeff in K[pivot].items():
                K[l][key] = sp.expand(K[l].get(key, 0) + factor * coeff)
            grouped.add(l)
        regrouped.append((reg.names[pivot], text))
        del K[pivot]
        alive.remove(pivot)

    # 2. zero columns
    scale = float(np.max(np.abs(W))) if W.size else 1.0
    zero_cols = [k for k in alive if float(np.max(np.abs(W[:, k]))) <= 1e-12 * max(scale, 1)]
    kinematics = _kinematic_zeros(reg, q, qd) if zero_cols else None
    removed = []
    for k in zero_cols:
        removed.append((reg.names[k], _zero_reason(reg, k, kinematics)))
        del K[k]
        alive.remove(k)

    # 3. dependencies no rule covered: numerical rank on the remaining columns
    numeric_only = []
    sub = W[:, alive]
    sub_rank, perm, _ = numerical_rank(sub, tolerance)
    if sub_rank < len(alive):
        independent = sorted(perm[:sub_rank])
        dependent = sorted(perm[sub_rank:])
        A = sub[:, independent]
        for d in dependent:
            beta, *_ = np.linalg.lstsq(A, sub[:, d], rcond=None)
            for b, i in zip(beta, independent):
                if abs(b) > 1e-9:
                    exact = sp.nsimplify(float(b), rational=True, tolerance=1e-12)
                    target = alive[i]
                    for key, coeff in K[alive[d]].items():
                        K[target][key] = sp.expand(K[target].get(key, 0) + exact * coeff)
                    grouped.add(target)
            numeric_only.append(reg.names[alive[d]])
        for d in sorted((alive[d] for d in dependent), reverse=True):
            del K[d]
        alive = [alive[i] for i in independent]

    kept = tuple(alive)
    columns = Tinv[:, list(kept)]
    Yb = sp.Matrix(n, len(kept), lambda r, c: sum(
        (reg.Y[r, l] * columns[l, c] for l in range(p) if columns[l, c] != 0), sp.Integer(0)))
    symbols = reg.symbols
    combos = tuple(sum((coeff * symbols[key] for key, coeff in sorted(K[k].items())),
                       sp.Integer(0)) for k in kept)
    values = tuple(sp.expand(c.xreplace(dict(zip(symbols, reg.parameters)))) for c in combos)
    names = tuple(reg.names[k] + ("R" if k in grouped else "") for k in kept)
    return BaseParameters(regressor=reg, Y=Yb, names=names, columns=columns,
                          combinations=combos, parameters=values, kept=kept,
                          numeric_rank=rank, tolerance=tolerance, removed=tuple(removed),
                          regrouped=tuple(regrouped), numeric_only=tuple(numeric_only),
                          singular_values=tuple(float(x) for x in diag))


def regressor_program(base: BaseParameters, *, backend: str = "symengine"):
    """The Program of ``regressor`` (n × p) and ``regressor_base`` (n × count), after CSE.

    Inputs ``q, qd, qdd`` (and ``params`` when the spec has free parameters);
    each output is reduced by common-subexpression elimination on its own, so
    that each generated function is as cheap as CSE makes it.
    """
    from symdyn.program.cse import cse_program
    from symdyn.program.form import Program, joined
    from symdyn.program.trig_names import trig_atoms_to_symbols
    reg = base.regressor
    inputs = {"q": tuple(reg.q), "qd": tuple(reg.qd), "qdd": tuple(reg.qdd)}
    if reg.robot.params:
        inputs["params"] = tuple(reg.robot.params)
    terms = {"regressor": sp.ImmutableMatrix(reg.Y), "regressor_base": sp.ImmutableMatrix(base.Y)}
    prepared = trig_atoms_to_symbols(Program(inputs, (), terms))
    parts = {}
    for name, prefix in (("regressor", "ty"), ("regressor_base", "tb")):
        program = Program(inputs, prepared.assignments, {name: prepared.outputs[name]})
        parts[name] = cse_program(program, backend=backend, temp_prefix=prefix, trig=False)
    return joined(inputs, prepared.assignments, parts)
