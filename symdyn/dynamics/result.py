"""The frozen result shared by every formulation, and the pieces all of them need.

:class:`Dynamics` holds the mathematics of ``tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)``
as sympy matrices. Every method (Lagrange, Newton–Euler, Kane) returns one, so
they can be swapped and compared.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from symdyn.program.conversion import to_sympy
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.robot.spec import RobotSpec

__all__ = ["Dynamics", "joint_symbols", "friction_vector", "motor_inertia_matrix",
           "christoffel_from_bias", "jacobian", "state_inputs", "METHODS"]

METHODS = ("lagrange", "newton_euler", "kane")


def joint_symbols(n: int) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Column matrices of the plain symbols ``q1..qn``, ``qd1..qdn``, ``qdd1..qddn``.

    Every method uses exactly these symbols, so results compare directly. They
    carry no assumptions, so that expressions round-trip through symengine
    (which keeps none) unchanged.

    Examples
    --------
    >>> q, qd, qdd = joint_symbols(2)
    >>> q.T, qdd.T
    (Matrix([[q1, q2]]), Matrix([[qdd1, qdd2]]))
    """
    make = lambda prefix: sp.Matrix([sp.Symbol(f"{prefix}{i + 1}")
                                     for i in range(n)])
    return make("q"), make("qd"), make("qdd")


def state_inputs(system) -> dict[str, tuple[sp.Symbol, ...]]:
    """The input groups ``q, qd, qdd`` (and ``params`` if any) of a robot's Programs.

    *system* is a :class:`~symdyn.robot.spec.RobotSpec` (the symbols are
    :func:`joint_symbols`) or a :class:`Dynamics` (its own ``q``, ``qd``, ``qdd``).

    Examples
    --------
    >>> from symdyn.robot.loader import load_robot
    >>> state_inputs(load_robot("twolink"))["qd"]
    (qd1, qd2)
    """
    q, qd, qdd = (system.q, system.qd, system.qdd) if isinstance(system, Dynamics) \
        else joint_symbols(system.n)
    inputs = {"q": tuple(q), "qd": tuple(qd), "qdd": tuple(qdd)}
    if system.params:
        inputs["params"] = tuple(system.params)
    return inputs


def motor_inertia_matrix(robot: RobotSpec) -> sp.Matrix:
    """Diagonal matrix of reflected armature inertias G²·Jm (zero without motors)."""
    return sp.diag(*[(link.motor.gear ** 2 * link.motor.inertia) if link.motor else 0
                     for link in robot.links])


def friction_vector(robot: RobotSpec, qd: sp.Matrix) -> sp.Matrix:
    """Joint friction torque the actuators must supply, as in Corke's toolbox.

    ``F_i = B·G²·qd_i + |G|·Tc`` with ``Tc = Tc+`` for ``qd_i > 0``, ``Tc-`` for
    ``qd_i < 0`` and 0 at rest. A link without a ``friction`` entry contributes 0.
    """
    entries = []
    for link, rate in zip(robot.links, qd):
        if link.friction is None:
            entries.append(sp.Integer(0))
            continue
        gear = link.gear
        plus, minus = link.friction.coulomb
        coulomb = sp.Piecewise((plus, rate > 0), (minus, rate < 0), (0, True)) \
            if (plus != 0 or minus != 0) else sp.Integer(0)
        entries.append(link.friction.viscous * gear ** 2 * rate + sp.Abs(gear) * coulomb)
    return sp.Matrix(entries)


def jacobian(exprs: sp.Matrix, variables: sp.Matrix) -> sp.Matrix:
    """Jacobian of a column of expressions, differentiated by symengine when possible.

    sympy's ``diff`` re-walks deeply nested trees (such as the output of a
    symbolic Newton–Euler recursion) very slowly; symengine does the same
    differentiation in C++ two orders of magnitude faster. Expressions symengine
    cannot represent (e.g. ``Piecewise``) fall back to sympy.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> jacobian(sp.Matrix([x * y, sp.sin(x)]), sp.Matrix([x, y]))
    Matrix([
    [     y, x],
    [cos(x), 0]])
    """
    try:
        import symengine
        rows = symengine_jacobian([symengine.sympify(e) for e in exprs],
                                  [symengine.sympify(v) for v in variables])
        flat = to_sympy([entry for row in rows for entry in row], variables)
        return sp.Matrix(len(rows), len(variables), flat)
    except (ImportError, TypeError, NotImplementedError, RuntimeError, AttributeError):
        return sp.Matrix(exprs).jacobian(variables)


def christoffel_from_bias(bias: sp.Matrix, qd: sp.Matrix) -> sp.Matrix:
    """Christoffel-form C from the velocity-product vector c(q, qd) = C(q, qd)·qd.

    c is a quadratic form in qd whose coefficient tensor, the Christoffel symbols
    of the first kind Γ_kij, is symmetric in i and j. Hence
    ∂c_k/∂qd_j = 2 Σ_i Γ_kij qd_i = 2 C_kj, i.e. ``C = ½ ∂c/∂qd``. This yields the
    unique Christoffel C from Newton–Euler or Kane without touching M.
    """
    return jacobian(bias, qd) / 2


@dataclass(frozen=True)
class Dynamics:
    """Equations of motion of one robot by one method.

    Attributes
    ----------
    robot : RobotSpec
    method : str
        ``"lagrange"``, ``"newton_euler"`` or ``"kane"``.
    q, qd, qdd : sympy.Matrix
        n×1 columns of plain symbols (see :func:`joint_symbols`).
    M : sympy.Matrix
        n×n joint-space inertia matrix, motor inertia included.
    C : sympy.Matrix
        n×n Christoffel-form Coriolis/centrifugal matrix (Ṁ − 2C skew-symmetric).
    G : sympy.Matrix
        n×1 gravity torque.
    F : sympy.Matrix
        n×1 friction torque (zero when the spec has none).
    tau : sympy.Matrix
        n×1 inverse dynamics as the method produces it.
    params : tuple of sympy.Symbol
        Free parameters of the model, in the spec's order.
    time_s : float
        Wall time of the derivation.
    """

    robot: RobotSpec
    method: str
    q: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    M: sp.Matrix
    C: sp.Matrix
    G: sp.Matrix
    F: sp.Matrix
    tau: sp.Matrix
    params: tuple[sp.Symbol, ...]
    time_s: float = field(default=0.0, compare=False)

    @property
    def n(self) -> int:
        return self.robot.n

    @property
    def bias(self) -> sp.Matrix:
        """Velocity-product vector C·qd."""
        return self.C * self.qd

    def numeric(self):
        """Numerical evaluator of this model: ``.M(q)``, ``.C(q, qd)``, ``.G(q)``,
        ``.F(qd)``, ``.tau(q, qd, qdd)`` on numpy arrays (see :mod:`symdyn.dynamics.numeric`).

        Examples
        --------
        >>> import symdyn
        >>> symdyn.derive("twolink").numeric().G([0, 0]).round(2).tolist()
        [29.43, 9.81]
        """
        from symdyn.dynamics.numeric import NumericDynamics
        return NumericDynamics(self)

    def terms(self) -> dict[str, sp.Matrix]:
        """The named matrices ``M, C, G, F, tau`` in a fixed order."""
        return {"M": self.M, "C": self.C, "G": self.G, "F": self.F, "tau": self.tau}
