"""The cost model of sine and cosine calls, and angle sums from products where cheaper.

One model serves the optimiser (:mod:`symdyn.optimize.routes`, which ranks routes by
:func:`weighted_cost`) and the emitted functions (:func:`angle_sums_from_products`,
applied by :mod:`symdyn.codegen.emission` before the code is counted and printed):

* every multiplication, addition and division weighs 1;
* a ``sin`` or ``cos`` call weighs :data:`TRIG_CALL_WEIGHT` = 20 (the generated C
  computes the sines and cosines of a function's angles together, by its inline
  ``symdyn_sincos_n``, so a pair weighs 40);
* every other call (``cmp``, ``select``, ``fabs``, ``sqrt`` …) weighs 1.

``benchmarks/trigcost.py`` measures what the weight stands for. On the
development machine (2 cores, gcc -O3 -march=native -std=c99, 2026-12-25) a lone
``symdyn_sincos_n`` pair took 49 times the time of one arithmetic operation of
straight-line code, a pair among four in one call 25 (the compiler computes four
angles per instruction), libm's ``sincos`` 70, a lone ``sin`` 50, and numpy's
``np.sin`` 18 times a multiplication of the same arrays. A pair's weight of 40 is
above the block's 25: what the model trades is a pair for the 6 operations of the
angle-sum formulas below, which both weights and every measurement decide the
same way.

With this model the sine and cosine of an angle sum (``s23 = sin(q2 + q3)``)
come from the angle-sum formulas whenever the function computes those of q2
and of q3 anyway (4 multiplications and 2 additions instead of a call pair)::

    sin(a + b) = sin a cos b + cos a sin b
    cos(a + b) = cos a cos b − sin a sin b

Differences (``q2 − q3``) and longer sums (``q2 + q3 + q4`` from ``s23`` and
``s4``) are handled the same way; an angle is a sum of ±input symbols, or a
temporary holding one (``q23 = q2 + q3``).

Examples
--------
>>> from symdyn.program.opcount import OpCount, count_ops
>>> weighted_cost(OpCount(mul=4, add=2)) < weighted_cost(OpCount(add=1, calls={"sin": 1, "cos": 1}))
True
"""

from __future__ import annotations

import sympy as sp

from symdyn.program.form import Program
from symdyn.program.opcount import OpCount, count_ops

__all__ = ["TRIG_CALL_WEIGHT", "TRIG_CALLS", "weighted_cost", "program_cost",
           "angle_sums_from_products"]

#: Weight of one ``sin`` or ``cos`` call, in arithmetic operations (see the module text).
TRIG_CALL_WEIGHT = 20

#: The calls weighed by :data:`TRIG_CALL_WEIGHT`.
TRIG_CALLS = ("sin", "cos")


def weighted_cost(ops: OpCount) -> int:
    """Arithmetic plus every call, a sine or cosine weighing :data:`TRIG_CALL_WEIGHT`.

    Examples
    --------
    >>> weighted_cost(OpCount(mul=3, add=1, calls={"sin": 2, "select": 1}))
    45
    """
    calls = sum(v * (TRIG_CALL_WEIGHT if k in TRIG_CALLS else 1) for k, v in ops.calls.items())
    return ops.arithmetic + calls


def program_cost(obj) -> int:
    """:func:`weighted_cost` of :func:`~symdyn.program.opcount.count_ops` of a Program or expression."""
    return weighted_cost(count_ops(obj))


def _terms(arg: sp.Expr, inputs: set) -> tuple[tuple[int, sp.Symbol], ...] | None:
    """``arg`` as ((±1, symbol), …) sorted by symbol name, or None if it is not such a sum."""
    terms = []
    for term in sp.Add.make_args(arg):
        coeff, rest = term.as_coeff_Mul()
        if rest not in inputs or coeff not in (1, -1):
            return None
        terms.append((int(coeff), rest))
    return tuple(sorted(terms, key=lambda t: t[1].name))


def angle_sums_from_products(program: Program) -> Program:
    """Replace ``sin``/``cos`` of angle sums by products of computed sines and cosines.

    An assignment ``sin(a + b)`` or ``cos(a + b)`` is rewritten when the sine
    and the cosine of ``a`` (one angle) and of ``b`` (the rest of the sum) are
    both assigned earlier, so the rewrite never needs a new call; by the cost
    model it saves two calls for at most four multiplications and two
    additions each pair. The result is pruned (a temporary ``q23 = q2 + q3``
    that only fed the calls goes).

    Examples
    --------
    >>> import sympy as sp
    >>> q2, q3 = sp.symbols("q2 q3")
    >>> s2, c2, s3, c3, s23, c23 = sp.symbols("s2 c2 s3 c3 s23 c23")
    >>> p = Program({"q": (q2, q3)},
    ...             [(s2, sp.sin(q2)), (c2, sp.cos(q2)), (s3, sp.sin(q3)), (c3, sp.cos(q3)),
    ...              (s23, sp.sin(q2 + q3)), (c23, sp.cos(q2 + q3))],
    ...             {"y": [s23 * c2, c23 + s3 * c3]})
    >>> [e for _, e in angle_sums_from_products(p).assignments][4:]
    [c2*s3 + c3*s2, c2*c3 - s2*s3]
    """
    inputs = set(program.input_symbols)
    angles = {}                                   # temporaries holding a sum of inputs
    for target, expr in program.assignments:
        if expr.is_Add and _terms(expr, inputs) is not None:
            angles[target] = expr
    changed = False
    assignments = []
    available: dict[tuple, dict] = {}             # terms → {"sin": symbol, "cos": symbol}
    for target, expr in program.assignments:
        new = expr
        if isinstance(expr, (sp.sin, sp.cos)):
            terms = _terms(angles.get(expr.args[0], expr.args[0]), inputs)
            if terms is not None and len(terms) > 1:
                split = _split(terms, available)
                if split is not None:
                    (sa, ca), (sb, cb), sign = split
                    if isinstance(expr, sp.sin):
                        new = sa * cb + sign * ca * sb
                    else:
                        new = ca * cb - sign * sa * sb
                    changed = True
            if terms is not None:
                kind = "sin" if isinstance(expr, sp.sin) else "cos"
                available.setdefault(terms, {})[kind] = target
        assignments.append((target, new))
    if not changed:
        return program
    return Program(program.inputs, tuple(assignments), program.outputs).prune()


def _split(terms, available):
    """((sin a, cos a), (sin b, cos b), sign of b) with a one angle and b the rest."""
    for k, (coeff, symbol) in enumerate(terms):
        one = ((1, symbol),)
        rest = terms[:k] + terms[k + 1:]
        if one not in available or set(available[one]) != {"sin", "cos"}:
            continue
        flipped = tuple((-c, s) for c, s in rest)
        for candidate, sign in ((rest, 1), (flipped, -1)):
            pair = available.get(candidate)
            if pair is not None and set(pair) == {"sin", "cos"}:
                sa, ca = available[one]["sin"], available[one]["cos"]
                if coeff < 0:                       # sin(−x) = −sin x
                    sa = -sa
                # b = sign·candidate: sin b = sign·sin(candidate), cos b = cos(candidate)
                return (sa, ca), (pair["sin"], pair["cos"]), sign
    return None
