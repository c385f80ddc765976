"""Fast numerical evaluation of a :class:`~symdyn.dynamics.result.Dynamics` (``dyn.numeric()``).

Each term is converted to symengine keeping its shared subexpressions shared
(:mod:`symdyn.program.conversion`) and turned into a flat list of numpy operations, one
per distinct node (constant subexpressions folded), that runs on whole arrays
of states at once. Preparing an evaluator therefore costs time proportional to
the shared form of the expressions — a few tenths of a second per term for a
7-joint arm whose C would print as hundreds of thousands of operations — and
nothing is compiled.
For operation-optimised compiled code use ``symdyn generate``.

Examples
--------
>>> import numpy as np, symdyn
>>> num = symdyn.derive("twolink", "lagrange").numeric()
>>> num.M(np.zeros(2)).round(6).tolist()
[[5.0, 2.0], [2.0, 1.0]]
>>> num.tau(np.zeros((4, 2)), np.zeros((4, 2)), np.zeros((4, 2))).shape
(4, 2)
"""

from __future__ import annotations

import functools
import operator

import numpy as np
import symengine as se  # noqa: F401 (the doctests)

from symdyn.dynamics.signatures import FUNCTION_INPUTS
from symdyn.program.conversion import to_symengine
from symdyn.program.tape import TRUTH_VALUES, Tape

__all__ = ["NumericDynamics", "NumpyEvaluator"]

_CALLS = {"sin": np.sin, "cos": np.cos, "tan": np.tan, "exp": np.exp, "log": np.log,
          "Abs": np.abs, "sqrt": np.sqrt, "asin": np.arcsin, "acos": np.arccos,
          "atan": np.arctan, "sign": np.sign}
_RELATIONS = {"StrictLessThan": np.less, "LessThan": np.less_equal,
              "Equality": np.equal, "Unequality": np.not_equal}


class NumpyEvaluator:
    """symengine expressions of some arguments as a list of vectorised numpy steps.

    Parameters
    ----------
    args : sequence of symengine symbols
    exprs : sequence of symengine expressions

    Examples
    --------
    >>> x, y = se.symbols("x y")
    >>> f = NumpyEvaluator([x, y], [se.sin(x) * y + 1, (x + y) ** 2])
    >>> f(np.array([[0.0, 2.0], [1.0, 1.0]])).round(3).tolist()
    [[1.0, 4.0], [1.841, 4.0]]
    """

    def __init__(self, args, exprs):
        # Each distinct node becomes one step (symdyn.program.tape): the derivations
        # hand out shared DAGs already, on which a CSE pass costs more than it finds.
        tape = Tape(args, exprs)
        self.n_args = tape.n_args
        self.outputs = tape.outputs
        self.steps: list[tuple] = []
        for step in tape.steps:
            if step.kind == "const":
                kind = step.name
                value = float(kind == "BooleanTrue") if kind in TRUTH_VALUES \
                    else float(step.node)
                self.steps.append(("const", value, ()))
            elif step.kind in ("Add", "Mul", "Pow", "Piecewise"):
                self.steps.append((step.kind, None, step.arguments))
            elif step.name in _CALLS:
                self.steps.append(("call", _CALLS[step.name], step.arguments[:1]))
            elif step.name in _RELATIONS:
                self.steps.append(("call2", _RELATIONS[step.name], step.arguments))
            else:
                raise TypeError(f"cannot evaluate a {step.name} numerically")

    def __call__(self, values: np.ndarray) -> np.ndarray:
        """*values* of shape (states, args) → outputs of shape (states, outputs)."""
        values = np.asarray(values, dtype=float)
        slots = [values[:, k] for k in range(self.n_args)]
        ones = np.ones(values.shape[0])
        for kind, payload, ids in self.steps:
            if kind == "const":
                slots.append(payload * ones)
            elif kind == "Add":
                slots.append(functools.reduce(operator.add, [slots[i] for i in ids]))
            elif kind == "Mul":
                slots.append(functools.reduce(operator.mul, [slots[i] for i in ids]))
            elif kind == "Pow":
                slots.append(np.power(slots[ids[0]], slots[ids[1]]))
            elif kind == "call":
                slots.append(payload(slots[ids[0]]))
            elif kind == "call2":
                slots.append(payload(slots[ids[0]], slots[ids[1]]).astype(float))
            else:   # Piecewise: value, condition, value, condition, ...
                pairs = [(slots[ids[k]], slots[ids[k + 1]] != 0) for k in range(0, len(ids), 2)]
                slots.append(np.select([c for _, c in pairs], [v for v, _ in pairs], np.nan))
        return np.stack([slots[i] * ones for i in self.outputs], axis=-1)


class NumericDynamics:
    """``M(q)``, ``C(q, qd)``, ``G(q)``, ``F(qd)``, ``tau(q, qd, qdd)`` as numpy functions.

    Arguments are arrays of shape ``(n,)`` or ``(..., n)`` (broadcast over the
    leading axes); a model with free parameters takes ``params=`` (in
    ``dyn.params`` order). Each function is prepared on its first call.
    """

    def __init__(self, dyn):
        self.dyn = dyn
        self.n = dyn.n
        self._functions: dict = {}
        self._memo: dict = {}

    def _function(self, name: str) -> NumpyEvaluator:
        got = self._functions.get(name)
        if got is None:
            dyn = self.dyn
            symbols = {"q": dyn.q, "qd": dyn.qd, "qdd": dyn.qdd}
            args = [s for part in FUNCTION_INPUTS[name] for s in symbols[part]] + list(dyn.params)
            got = NumpyEvaluator(to_symengine(args, self._memo),
                               to_symengine(list(dyn.terms()[name]), self._memo))
            self._functions[name] = got
        return got

    def _call(self, name: str, values, params):
        arrays = [np.asarray(v, dtype=float) for v in values]
        if self.dyn.params:
            if params is None:
                raise TypeError(f"{name}() needs params= (the model has free parameters "
                                + ", ".join(map(str, self.dyn.params)) + ")")
            arrays.append(np.asarray(params, dtype=float))
        lead = np.broadcast_shapes(*[a.shape[:-1] for a in arrays])
        stacked = np.concatenate([np.broadcast_to(a, lead + a.shape[-1:]) for a in arrays],
                                 axis=-1)
        flat = self._function(name)(stacked.reshape(-1, stacked.shape[-1]))
        rows, cols = self.dyn.terms()[name].shape
        shape = lead + ((rows, cols) if name in ("M", "C") else (rows,))
        return flat.reshape(shape)

    def M(self, q, params=None):
        """Joint-space inertia matrix, shape (..., n, n)."""
        return self._call("M", [q], params)

    def C(self, q, qd, params=None):
        """Christoffel-form Coriolis matrix, shape (..., n, n)."""
        return self._call("C", [q, qd], params)

    def G(self, q, params=None):
        """Gravity torque, shape (..., n)."""
        return self._call("G", [q], params)

    def F(self, qd, params=None):
        """Friction torque, shape (..., n)."""
        return self._call("F", [qd], params)

    def tau(self, q, qd, qdd, params=None):
        """Inverse dynamics, shape (..., n)."""
        return self._call("tau", [q, qd, qdd], params)
