"""The inertial-parameter regressor: ``tau = Y(q, qd, qdd) · pi``.

The dynamics of a rigid link are linear in its ten *standard* parameters, taken
about the origin of the link's own frame (not about its centre of mass):

    pi_i = [m, mx, my, mz, XX, YY, ZZ, XY, YZ, XZ]

with ``(mx, my, mz) = m·c`` and ``I_o = I_c + m(|c|²·1 − c·cᵀ)`` the inertia
tensor about origin i (entries of the tensor, ``XY = I_o[0, 1]``), all in link
frame i. Where the spec has them, each joint adds the reflected motor inertia
``Ia = G²·Jm``, the viscous coefficient ``Fv = B·G²`` and the Coulomb levels
``Fc+ = |G|·Tc+``, ``Fc- = |G|·Tc-`` (the spec's friction model: viscous B·G²·qd,
Coulomb |G|·Tc±).

Y is built from the Newton–Euler recursion written linearly in the
parameters: the forward pass gives each link's angular velocity ω, angular
acceleration ω̇ and origin acceleration a (gravity as a base acceleration) in its
own frame; the wrench a link needs at its origin is

    f = m·a + ω̇ × h + ω × (ω × h),    n = I_o·ω̇ + ω × (I_o·ω) + h × a

(h = m·c), linear in pi_i, so each parameter's column is one such wrench carried
back through the chain (rotated, moment shifted) and projected on the joint
axes. No parameter is ever multiplied by another, so Y has no parameters in it
(free geometric parameters of the spec stay).

A payload (the spec's ``payload``, fixed to the tool frame) adds ten columns for its
own parameters ``mP, mxP, …, XZP``, about the tool frame's origin in tool axes. It
moves with link n, so its columns are link n's taken through the exact change of
frame of :func:`~symdyn.identification.regrouping.transform_parameters` (tool frame
in link frame n): ``Y_P = Y_n·A``. The base parameters therefore regroup it into link n.

Examples
--------
>>> import symdyn
>>> reg = symdyn.regressor(symdyn.load_robot("twolink"))
>>> reg.Y.shape, reg.names[:4]
((2, 20), ('m1', 'mx1', 'my1', 'mz1'))
>>> dyn = symdyn.derive("twolink", "lagrange")
>>> import sympy as sp
>>> sp.simplify(reg.tau() - dyn.tau) == sp.zeros(2, 1)
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import symengine as se
import sympy as sp

from symdyn.dynamics.numeric import NumpyEvaluator
from symdyn.dynamics.result import joint_symbols
from symdyn.errors import SymdynError
from symdyn.identification.base_parameters import base_parameters
from symdyn.identification.standard_parameters import (
    INERTIA_ENTRIES,
    LINK_PARAMETERS,
    link_parameters,
    rigid_bodies,
    standard_parameters,
)
from symdyn.identification.regrouping import payload_map
from symdyn.methods.newton_euler import link_geometry, link_motions
from symdyn.methods.spatial import add, cross, dot, mat_vec, symengine_vector
from symdyn.program.conversion import to_sympy
from symdyn.robot.loader import load_robot
from symdyn.robot.spec import RobotSpec

__all__ = ["Regressor", "regressor", "link_parameters", "LINK_PARAMETERS",
           "standard_parameters"]

@dataclass(frozen=True)
class Regressor:
    """``tau = Y·pi`` for one robot.

    Attributes
    ----------
    robot : RobotSpec
    q, qd, qdd : sympy.Matrix
        The joint symbols (as in :class:`symdyn.dynamics.result.Dynamics`).
    Y : sympy.Matrix
        n × p regressor; entries in q, qd, qdd (and free geometric parameters).
    names : tuple of str
        Parameter names, ``m1, mx1, …, XZ1, m2, …``, the payload's ``mP, …, XZP``
        then ``Ia<j>``, ``Fv<j>``, ``Fcp<j>``, ``Fcm<j>`` for joints with motors / friction.
    symbols : tuple of sympy.Symbol
        One plain symbol per parameter, named as :attr:`names`.
    parameters : tuple of sympy.Expr
        The robot's values of the parameters (exact; expressions of the spec's
        free parameters where it has them).
    """

    robot: RobotSpec
    q: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    Y: sp.Matrix
    names: tuple[str, ...]
    parameters: tuple[sp.Expr, ...]
    symbols: tuple[sp.Symbol, ...] = field(default=())
    _rigid: tuple = field(default=(), repr=False, compare=False)

    def __post_init__(self):
        if not self.symbols:
            object.__setattr__(self, "symbols", tuple(sp.Symbol(n) for n in self.names))

    @property
    def n(self) -> int:
        return self.robot.n

    @property
    def p(self) -> int:
        """Number of parameters (columns of Y)."""
        return len(self.names)

    def tau(self, parameters=None) -> sp.Matrix:
        """``Y·pi`` with the robot's parameters (or the given ones, e.g. :attr:`symbols`)."""
        values = self.parameters if parameters is None else tuple(parameters)
        return self.Y * sp.Matrix(values)

    def numeric(self):
        """A float evaluator of Y: ``f(q, qd, qdd)`` with arrays (N, n) → (N, n, p).

        The rigid-body columns are evaluated by
        :class:`~symdyn.dynamics.numeric.NumpyEvaluator` (one numpy step per distinct
        node); motor and friction columns are filled in directly. Free geometric
        parameters of the spec must have been substituted first.
        """
        import numpy as np
        n, rigid = self.n, 10 * rigid_bodies(self.robot)
        args = [se.sympify(s) for s in (*self.q, *self.qd, *self.qdd)]
        entries = list(self._rigid) or [se.sympify(e) for e in self.Y[:, :rigid]]
        if self.robot.params:
            raise SymdynError("substitute the free parameters of the spec first "
                              "(RobotSpec.substitute) to evaluate Y numerically")
        kernel = NumpyEvaluator(args, entries)
        actuators = []
        for j, link in enumerate(self.robot.links):
            if link.motor is not None:
                actuators.append((j, "qdd"))
            if link.friction is not None:
                actuators += [(j, "qd"), (j, "plus"), (j, "minus")]

        def evaluate(q, qd, qdd):
            q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
            count = q.shape[0]
            out = np.zeros((count, n, self.p))
            out[:, :, :rigid] = np.asarray(kernel(np.hstack([q, qd, qdd]))).reshape(
                count, n, rigid)
            for k, (j, kind) in enumerate(actuators, start=rigid):
                out[:, j, k] = {"qdd": qdd[:, j], "qd": qd[:, j],
                                "plus": (qd[:, j] > 0).astype(float),
                                "minus": (qd[:, j] < 0).astype(float)}[kind]
            return out
        return evaluate

    def base(self, **options):
        """The base parameters: see :func:`symdyn.identification.base_parameters.base_parameters`."""
        return base_parameters(self, **options)


# ---------------------------------------------------------------------- the recursion

def _unit(k: int) -> list:
    return [se.Integer(1) if i == k else se.Integer(0) for i in range(3)]


def _column_wrenches(omega, omega_dot, accel) -> list[tuple[list, list]]:
    """(force, moment at the origin) of each of the ten parameters, in the link frame."""
    zero = [se.Integer(0)] * 3
    wrenches = [(accel, zero)]                                   # m
    for k in range(3):                                           # mx, my, mz
        h = _unit(k)
        force = add(cross(omega_dot, h), cross(omega, cross(omega, h)))
        wrenches.append((force, cross(h, accel)))
    for name in LINK_PARAMETERS[4:]:                             # XX … XZ
        r, c = INERTIA_ENTRIES[name]
        rows = [[se.Integer(0)] * 3 for _ in range(3)]
        rows[r][c] = se.Integer(1)
        rows[c][r] = se.Integer(1)
        moment = add(mat_vec(rows, omega_dot), cross(omega, mat_vec(rows, omega)))
        wrenches.append((zero, moment))
    return wrenches


def _joint_torque(robot: RobotSpec, geometry, j: int, force, moment):
    """Torque (force) of joint j from a wrench at origin j in frame j."""
    link = robot.links[j]
    _, offset, axis = geometry[j]
    if link.is_revolute:
        if robot.convention == "standard":
            moment = add(moment, cross(offset, force))
        return dot(axis, moment)
    return dot(axis, force)


def _regressor_entries(robot: RobotSpec, q, qd, qdd) -> list[list]:
    geometry = link_geometry(robot, q)
    states = link_motions(robot, geometry, symengine_vector(qd), symengine_vector(qdd))
    n = robot.n
    columns = []
    for i in range(n):
        for force, moment in _column_wrenches(*states[i]):
            column = [se.Integer(0)] * n
            for j in range(i, -1, -1):
                column[j] = _joint_torque(robot, geometry, j, force, moment)
                if j == 0:
                    break
                rotation, offset, _ = geometry[j]
                moment = mat_vec(rotation, add(moment, cross(offset, force)))
                force = mat_vec(rotation, force)
            columns.append(column)
    if robot.payload is not None:
        # the payload rides on link n: Y_P = Y_n · A (the change of frame, exact)
        carried = payload_map(robot)
        last = columns[-10:]
        for k in range(10):
            columns.append([se.Add(*[se.sympify(carried[l, k]) * last[l][r]
                                     for l in range(10) if carried[l, k] != 0])
                            for r in range(n)])
    return columns


def _actuator_columns(robot: RobotSpec, qd, qdd) -> list[list]:
    n = robot.n
    columns = []
    for j, link in enumerate(robot.links):
        def unit(value):
            column = [sp.Integer(0)] * n
            column[j] = value
            return column
        if link.motor is not None:
            columns.append(unit(qdd[j]))
        if link.friction is not None:
            columns += [unit(qd[j]),
                        unit(sp.Piecewise((1, qd[j] > 0), (0, True))),
                        unit(sp.Piecewise((1, qd[j] < 0), (0, True)))]
    return columns


def regressor(robot: RobotSpec | str) -> Regressor:
    """The regressor of *robot*, from the Newton–Euler recursion linear in the parameters.

    Parameters
    ----------
    robot : RobotSpec or str
        A spec, bundled name or spec path. Symbolic inertial parameters
        (``parameters: symbolic``) are fine: Y does not depend on them.

    Returns
    -------
    Regressor
    """
    robot = load_robot(robot)
    q, qd, qdd = joint_symbols(robot.n)
    symbols = list(q) + list(qd) + list(qdd) + list(robot.params)
    rigid = _regressor_entries(robot, q, qd, qdd)
    flat = to_sympy([entry for column in rigid for entry in column], symbols)
    row_major = tuple(rigid[c][r] for r in range(robot.n) for c in range(len(rigid)))
    n = robot.n
    columns = [flat[k * n:(k + 1) * n] for k in range(len(rigid))]
    columns += _actuator_columns(robot, qd, qdd)
    Y = sp.Matrix(n, len(columns), lambda r, c: columns[c][r])
    names, values = standard_parameters(robot)
    return Regressor(robot=robot, q=q, qd=qd, qdd=qdd, Y=Y, names=names, parameters=values,
                     _rigid=row_major)
