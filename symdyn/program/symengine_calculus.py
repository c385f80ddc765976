"""Derivatives of symengine DAGs: one derivative, and Jacobians that share their work.

The derivations and the checks differentiate the nested results of a recursion
(a Newton–Euler τ, a Lagrangian M) many times: every entry of a vector by every
variable. ``entry.diff(x)`` called entry by entry differentiates a subexpression
shared by many entries once *per entry*, and each call makes its own copy of the
derivative. The copies are equal but distinct objects, so every later step that
compares them (a memoised conversion, a CSE) compares whole subtrees, which on a
7-joint arm took seconds. :func:`symengine_jacobian` differentiates all entries in
one ``diff`` per variable, so a shared subexpression is differentiated once and
its derivative is one object wherever it occurs.

- :func:`symengine_jacobian` — ``∂values/∂variables`` as rows of symengine
  expressions, the same expressions as entry-by-entry ``diff`` gives.
- :func:`canonical` — an expression rebuilt so that a sum holds each term once
  (needed before symengine's ``cse``).
"""

from __future__ import annotations

from typing import Sequence

import symengine as se

from symdyn.program.walk import deep_recursion

__all__ = ["symengine_jacobian", "canonical"]


def canonical(expr, memo: dict | None = None):
    """*expr* with every sum and product made again from its arguments.

    symengine's ``diff`` can return a sum that holds one term twice, as two entries
    of its dictionary that compare unequal until something is substituted; its
    ``cse`` then keeps one of them (a derivative came out half its value at a state
    on a 2-joint arm whose Newton–Euler M has ``-(-q2 - 1/10)``). Making every sum
    again from its terms merges such terms. *memo* (shared between calls) rebuilds
    each distinct subtree once; a subtree that does not change is kept as the very
    object, so what CSE shares stays shared.

    Examples
    --------
    >>> x = se.Symbol("x")
    >>> canonical(x * (x + 1) + 2 * x)
    2*x + x*(1 + x)
    """
    memo = {} if memo is None else memo

    def rebuilt(node):
        got = memo.get(node)
        if got is not None:
            return got
        old = node.args
        new = [rebuilt(a) for a in old]
        if isinstance(node, se.Add):
            candidate = se.Add(*new)
            got = node if candidate == node else candidate
        elif all(a == b for a, b in zip(new, old)):
            got = node
        elif isinstance(node, se.Mul):
            got = se.Mul(*new)
        elif isinstance(node, se.Pow):
            got = se.Pow(*new)
        else:
            got = node.func(*new)
        memo[node] = got
        return got

    with deep_recursion():
        return rebuilt(expr)


def symengine_jacobian(values: Sequence, variables: Sequence, *,
                       memo: dict | None = None) -> list[list]:
    """``∂values[i]/∂variables[j]`` as ``len(values)`` rows of symengine expressions.

    The entries are differentiated together: one weight symbol ``w_i`` per entry,
    one ``diff`` of ``Σ_i w_i·values[i]`` per variable, and row i is the coefficient
    of ``w_i`` in each. symengine's ``diff`` memoises within a call, so a
    subexpression shared by many entries is differentiated once per variable and its
    derivative is one object in every row it occurs in; the expressions are those of
    ``values[i].diff(variables[j])``.

    Parameters
    ----------
    values : sequence of symengine expressions
    variables : sequence of symengine symbols
    memo : dict, optional
        Given, every entry is passed through :func:`canonical` with this memo (for
        results that go to symengine's ``cse``).

    Examples
    --------
    >>> x, y = se.symbols("x y")
    >>> symengine_jacobian([x * y, se.sin(x) + y ** 2], [x, y])
    [[y, x], [cos(x), 2*y]]
    """
    values = [se.sympify(v) for v in values]
    with deep_recursion():
        taken = {str(s) for v in values for s in v.free_symbols}
        # a name no spec can give (identifiers have no spaces), checked all the same
        prefix = "jacobian row "
        while any(name.startswith(prefix) for name in taken):
            prefix = "_" + prefix
        weights = [se.Symbol(f"{prefix}{i}") for i in range(len(values))]
        total = se.Add(*[w * v for w, v in zip(weights, values)])
        columns = [total.diff(x) for x in variables]
        rows = [[column.coeff(w) for column in columns] for w in weights]
        if memo is not None:
            rows = [[canonical(entry, memo) for entry in row] for row in rows]
    return rows
