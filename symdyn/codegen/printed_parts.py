"""The parts of a printed sum or product that depend neither on the target nor on names.

Every printer of :mod:`symdyn.codegen.printers` splits a sum into its terms in printing
order and its number terms, and a product into its sign, constant factor, numerator and
denominator. These parts are pure functions of the expression, memoised: a function's
statements are printed once per target, and the same constant subtrees (products of the
sines and cosines of a URDF's decimal rotations, each evaluated to 30 digits) recur
thousands of times. The text printed is the same with or without the memo; only the
time changes.

Signs are read from values: sympy's assumption system deduces every fact of a number
the first time one is asked (about 0.1 ms), and the printers meet thousands of distinct
numbers once each. :func:`negative_number`, :func:`extracts_minus` and
:func:`product_precedence` are sympy's own rules (``is_extended_negative``,
``could_extract_minus_sign``, ``precedence``) with that test; the tests hold them equal.

Examples
--------
>>> import sympy as sp
>>> x, y = sp.symbols("x y")
>>> sum_parts(3 - 2 * x + y)
((y, -2*x), 3)
>>> product_parts(-sp.Rational(3, 2) * x / y)
('-', 3/2, (x,), (y,))
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp
from sympy.printing.precedence import PRECEDENCE, precedence

__all__ = ["MUL_PRECEDENCE", "ADD_PRECEDENCE", "constant_value", "negated_constant",
           "negative_number", "extracts_minus", "product_precedence", "sum_parts",
           "product_parts"]


MUL_PRECEDENCE = PRECEDENCE["Mul"]
ADD_PRECEDENCE = PRECEDENCE["Add"]


_MEMO_SIZE = 1 << 16


_CONSTANT_VALUES: dict = {}


def constant_value(value: sp.Basic) -> float:
    """The double of a constant expression, by way of 30 significant digits (memoised)."""
    got = _CONSTANT_VALUES.get(value)
    if got is None:
        if len(_CONSTANT_VALUES) >= _MEMO_SIZE:
            _CONSTANT_VALUES.clear()
        got = _CONSTANT_VALUES[value] = float(sp.N(value, 30))
    return got


def negated_constant(value: sp.Expr) -> sp.Expr:
    """``-value``, its double known as the negated double of *value*: evaluating a
    negated sum or product negates every rounding, so the digits are the same."""
    negated = -value
    _CONSTANT_VALUES.setdefault(negated, -constant_value(value))
    return negated


def negative_number(value: sp.Number) -> bool:
    """``bool(value.is_extended_negative)`` for a sympy number, read from its value.

    sympy's assumption system deduces every fact of a number the first time one is asked
    (about 0.1 ms), and the printers meet thousands of distinct numbers once each.
    """
    if isinstance(value, sp.Rational):
        return value.p < 0
    if isinstance(value, sp.Float):
        return value._mpf_[0] == 1                          # the sign bit
    return bool(value.is_extended_negative)


def extracts_minus(expr: sp.Basic) -> bool:
    """``expr.could_extract_minus_sign()``, with the number tests of :func:`negative_number`."""
    if isinstance(expr, sp.Mul):
        lead = expr.args[0]
        # sympy: False where expr == -expr (zoo*x), else a negative leading number
        return lead.is_Number and negative_number(lead) and expr != -expr
    if isinstance(expr, sp.Number):
        return negative_number(expr)
    return expr.could_extract_minus_sign()


def product_precedence(item) -> int:
    """sympy's ``precedence(item)``, with :func:`extracts_minus` for a product."""
    if type(item) is sp.Mul:
        if any(hasattr(arg, "precedence") and isinstance(arg, sp.Function)
               and arg.precedence < MUL_PRECEDENCE for arg in item.args):
            return MUL_PRECEDENCE
        return ADD_PRECEDENCE if extracts_minus(item) else MUL_PRECEDENCE
    return precedence(item)


@lru_cache(maxsize=_MEMO_SIZE)
def sum_parts(expr: sp.Add) -> tuple[tuple[sp.Expr, ...], sp.Expr]:
    """The terms of *expr* with symbols, in printing order, and its number terms summed.

    sympy's order, but led by a positive term where there is one: ``b - a``
    rather than ``-a + b`` (in numpy a leading minus is one more array pass).
    """
    terms, constant = [], sp.S.Zero
    for term in expr.args:
        if term.free_symbols:
            terms.append(term)
        else:
            constant += term                      # all number terms fold into one
    if len(terms) > 1:
        ordered = sp.Add(*terms, evaluate=False).as_ordered_terms()
        lead = next((k for k, t in enumerate(ordered) if not extracts_minus(t)), 0)
        terms = [ordered[lead]] + ordered[:lead] + ordered[lead + 1:]
    return tuple(terms), constant


@lru_cache(maxsize=_MEMO_SIZE)
def product_parts(expr: sp.Mul) -> tuple[str, sp.Expr, tuple[sp.Expr, ...],
                                          tuple[sp.Expr, ...]]:
    """The sign, the positive constant factor, the numerator and the denominator of *expr*."""
    constant = sp.S.One
    numerator, denominator = [], []
    for factor in expr.args:
        if not factor.free_symbols:
            constant *= factor                    # one literal for all constants
        elif factor.is_Pow and (factor.exp.is_Rational or factor.exp.is_Float) \
                and negative_number(factor.exp):
            denominator.append(sp.Pow(factor.base, -factor.exp))
        else:
            numerator.append(factor)
    sign = ""
    if constant.is_Rational or constant.is_Float:    # finite: sympy has no infinite Float
        if negative_number(constant):
            sign, constant = "-", -constant
    elif constant.is_number and constant_value(constant) < 0:
        # the sign of the double the literal prints (a constant expression without
        # symbols: sines and cosines of a URDF's decimal rotations, their sums)
        sign, constant = "-", negated_constant(constant)
    return sign, constant, tuple(numerator), tuple(denominator)
