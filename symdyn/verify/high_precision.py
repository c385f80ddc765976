"""Evaluating a derivation's expressions in arbitrary precision (symengine + MPFR).

:class:`HighPrecisionEvaluator` is the evaluator of the equivalence check: the
nested expressions of a derivation become a tape of their distinct nodes
(:mod:`symdyn.program.tape`) once, and each evaluation runs its steps with MPFR
numbers of the requested precision, without building a sympy Program (which, for a
generic 6-joint arm, would take minutes). Straight-line Programs are evaluated by
:class:`symdyn.program.evaluate.ProgramEvaluator`.
"""

from __future__ import annotations

import functools
import operator
from typing import Callable, Sequence

import mpmath
import sympy as sp

from symdyn.program.conversion import to_symengine
from symdyn.program.tape import TRUTH_VALUES, Step, Tape

__all__ = ['HighPrecisionEvaluator']


# --------------------------------------------------------------------------- evaluation

_SUM = functools.partial(functools.reduce, operator.add)
_PRODUCT = functools.partial(functools.reduce, operator.mul)


def _piecewise(values: list):
    """The value of the first (value, condition) pair whose condition holds."""
    for k in range(0, len(values), 2):
        if bool(values[k + 1]):
            return values[k]
    raise ValueError("no condition of a Piecewise holds")


class HighPrecisionEvaluator:
    """Evaluate many expressions at many points in arbitrary precision (symengine + MPFR).

    The expressions become a tape of their distinct nodes once; each evaluation then
    runs it with MPFR numbers of the requested precision: sums, products and powers as
    MPFR arithmetic, functions (``sin``, ``cos`` …) by symengine's MPFR evaluation,
    constant subexpressions (``cos(3/10)``, ``sqrt(2)``) evaluated once per precision,
    integer and rational exponents kept exact.

    Attributes
    ----------
    steps : list of symdyn.program.tape.Step
        The tape: one step per distinct node of the expressions.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> f = HighPrecisionEvaluator([sp.sin(x) ** 2 + sp.cos(x) ** 2, x / 3], [x])
    >>> [mpmath.nstr(v, 25) for v in f({x: 0.5}, digits=30)]
    ['1.0', '0.1666666666666666666666667']
    """

    def __init__(self, exprs: Sequence, symbols: Sequence[sp.Symbol]):
        import symengine as se
        self._se = se
        self.symbols = [se.sympify(s) for s in symbols]
        self._names = [str(s) for s in symbols]
        self._tape = Tape(self.symbols, to_symengine(exprs))
        self.steps = self._tape.steps
        self._programs: dict[int, list[tuple[Callable, tuple[int, ...]]]] = {}

    def needed(self, outputs: Sequence[int]) -> int:
        """The steps the expressions at positions *outputs* need (constants not counted;
        :meth:`symdyn.program.tape.Tape.needed`)."""
        return self._tape.needed(outputs)

    def _operation(self, step: Step, bits: int) -> tuple[Callable, tuple[int, ...]]:
        """What computes *step* from the values of its argument slots, at *bits* bits."""
        if step.kind == "const":
            node = step.node
            if type(node).__name__ not in TRUTH_VALUES:
                node = node.evalf(bits, real=True)
            return (lambda values, value=node: value), ()
        if step.kind == "Add":
            return _SUM, step.arguments
        if step.kind == "Mul":
            return _PRODUCT, step.arguments
        if step.kind == "Piecewise":
            return _piecewise, step.arguments
        if step.kind == "Pow":
            base, exponent = step.arguments
            exact = self._tape.steps[exponent - self._tape.n_args].node \
                if self._tape.is_constant(exponent) else None
            if exact is not None and (exact.is_Integer or exact.is_Rational):
                return (lambda values, e=exact: values[0] ** e), (base,)
            return (lambda values: values[0] ** values[1]), step.arguments
        function = type(step.node)

        def call(values, function=function):
            value = function(*values)
            # a condition is already true or false; a function symengine keeps exact
            # at a number (none known, but cheap to guard) is evaluated
            return value if value.is_Number or type(value).__name__ in TRUTH_VALUES \
                else value.evalf(bits, real=True)
        return call, step.arguments

    def __call__(self, values: dict, digits: int = 30) -> list[mpmath.mpf]:
        se = self._se
        bits = int(digits * 3.33) + 16
        program = self._programs.get(bits)
        if program is None:
            program = self._programs[bits] = [self._operation(step, bits)
                                              for step in self.steps]
        by_name = {str(k): v for k, v in values.items()}
        slots = [se.RealMPFR(repr(float(by_name[name])), bits) for name in self._names]
        for operation, arguments in program:
            slots.append(operation([slots[i] for i in arguments]))
        out = []
        with mpmath.workprec(bits):  # mpf(str) parses at the current precision
            for index in self._tape.outputs:
                value = slots[index]
                if not value.is_Number:
                    value = value.evalf(bits, real=True)
                out.append(mpmath.mpf(str(value)) if not value.is_zero else mpmath.mpf(0))
        return out
