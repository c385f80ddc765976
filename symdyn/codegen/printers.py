"""Expression printers of the four targets: C99, numpy, JAX and CasADi.

Each printer subclasses one of sympy's code printers and adds the rules all
symdyn targets share (:class:`ProgramPrinting`):

* every symbol is printed through an explicit name map — an input becomes its
  array slot (``q[0]``, ``params[3]``), a temporary its (safe) local name — and
  a symbol missing from the map is an error, never silently printed;
* numbers (integers, rationals, floats, ``pi``) and constant subtrees
  (``sqrt(2)/3``, ``cos(pi/7)``) become double literals, written with
  :func:`float_literal` (Python's ``repr``: the shortest text that reads back
  as the same double, at most 17 significant digits);
* a sum is led by a positive term where it has one (``b - a``, not ``-a + b``);
* a product's rational coefficient is one literal factor (``0.4318*x``, not
  ``2159*x/5000``), its negative powers one denominator (``x/(y*z)``);
* an integer power is multiplication along the addition chain that
  :func:`symdyn.program.opcount.addition_chain` counts (``x**2`` → ``x*x``,
  ``x**4`` → ``(x*x)*(x*x)``), so printed code does what opcount counted;
* ``Piecewise`` is the target's select: a C ternary, ``np.where`` (numpy prints
  the Coulomb-friction form ``(a, x > 0), (b, x < 0), (0, True)`` as
  ``a*(x > 0) + b*(x < 0)``, which is exact and faster), ``jnp.where`` (JAX prints
  the Coulomb form as numpy does, with ``jnp``), ``ca.if_else``.

Printers print *expressions*; statements, declarations and file structure are
laid out by the jinja2 templates from what :mod:`symdyn.codegen.targets`
collects with these printers.

Examples
--------
>>> import sympy as sp
>>> x, y = sp.symbols("x y")
>>> c = CPrinter({x: "q[0]", y: "t0"})
>>> c.code(sp.Rational(1, 2) * x**2 - y / 3 + sp.Abs(y))
'0.5*q[0]*q[0] - 0.33333333333333331*t0 + fabs(t0)'
"""

from __future__ import annotations

import math
from typing import Mapping

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.numpy import JaxPrinter as SympyJaxPrinter
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from symdyn.codegen.printed_parts import (ADD_PRECEDENCE, MUL_PRECEDENCE, constant_value,
                                           product_parts, product_precedence, sum_parts)
from symdyn.errors import CodegenError
from symdyn.program.nodes import FUNCTION_NAMES
from symdyn.program.opcount import addition_chain

__all__ = ["float_literal", "ProgramPrinting", "CPrinter", "NumpyPrinter", "JaxPrinter",
           "CasadiPrinter", "C_RESERVED", "PYTHON_RESERVED"]


def float_literal(value) -> str:
    """The double nearest to *value*, as text that reads back exactly (C and Python).

    Digits are those of Python's ``repr`` padded to 17 significant digits, so
    every literal has the same, platform-independent form.

    Examples
    --------
    >>> float_literal(sp.Rational(2159, 5000)), float_literal(2), float_literal(1e-5)
    ('0.43180000000000002', '2.0', '1.0000000000000001e-05')
    >>> float(float_literal(sp.Rational(1, 3))) == 1 / 3
    True
    """
    if isinstance(value, sp.Rational):
        number = int(value.p) / int(value.q)          # correctly rounded
    elif isinstance(value, sp.Basic):
        number = constant_value(value)
    else:
        number = float(value)
    if not math.isfinite(number):
        raise CodegenError(f"the constant {value} is not a finite double")
    if number == int(number) and abs(number) < 2 ** 53:
        return f"{int(number)}.0"
    text = f"{number:.17g}"
    if "e" not in text and "." not in text:
        text += ".0"
    if float(text) != number:                  # paranoia: never print an inexact literal
        raise CodegenError(f"cannot print {number!r} exactly")
    return text



#: Names a C temporary must not take (keywords, math.h, the generated functions' arguments).
C_RESERVED = frozenset(
    "auto break case char const continue default do double else enum extern float for goto "
    "if inline int long register restrict return short signed sizeof static struct switch "
    "typedef union unsigned void volatile while _Bool _Complex _Imaginary "
    "sin cos tan asin acos atan atan2 sinh cosh tanh exp log sqrt cbrt pow fabs floor ceil "
    "fmin fmax sincos copysign symdyn_sincos_n symdyn_libm_sincos_n NAN INFINITY HUGE_VAL "
    "q qd qdd tau params M C G F h".split())

#: Names a Python temporary must not take (keywords, builtins used, module aliases, arguments).
PYTHON_RESERVED = frozenset(
    "False None True and as assert async await break class continue def del elif else "
    "except finally for from global if import in is lambda nonlocal not or pass raise "
    "return try while with yield match case "
    "np numpy jnp jax ca casadi math abs float int len range "
    "q qd qdd tau params out M C G F h".split())



class ProgramPrinting:
    """Rules shared by every symdyn printer (a mixin in front of a sympy printer).

    Parameters
    ----------
    names : mapping of sympy.Symbol to str
        The text of every symbol the printed expressions may contain.
    """

    #: target name of each function of :data:`symdyn.program.nodes.FUNCTION_NAMES` (by C name)
    function_names: Mapping[str, str] = {}

    def __init__(self, names: Mapping[sp.Symbol, str], settings=None):
        super().__init__(settings or {})
        self._names = dict(names)

    # ------------------------------------------------------------- entry point
    def code(self, expr) -> str:
        """The target text of one expression."""
        try:
            return self._print(sp.sympify(expr))
        except RecursionError:
            raise CodegenError("an expression is nested too deeply to print; run CSE "
                               "first") from None

    def _print(self, expr, **kwargs):
        if isinstance(expr, sp.Expr) and not expr.is_Atom and not expr.free_symbols \
                and not isinstance(expr, sp.Piecewise):
            return self._constant(expr)                     # folded, as opcount assumes
        name = FUNCTION_NAMES.get(type(expr))
        if name is not None:
            return self._call(name, [self._print(a) for a in expr.args])
        return super()._print(expr, **kwargs)

    def emptyPrinter(self, expr):
        raise CodegenError(f"cannot print {type(expr).__name__} ({expr}) as "
                           f"{type(self).__name__[:-7] or 'code'}")

    # ------------------------------------------------------------------ leaves
    def _print_Symbol(self, expr):
        try:
            return self._names[expr]
        except KeyError:
            raise CodegenError(f"the symbol {expr.name!r} is neither an input nor a "
                               "temporary of the Program being printed") from None

    def _constant(self, value) -> str:
        return float_literal(value)

    def _print_Integer(self, expr):
        return self._constant(expr)

    _print_Rational = _print_Integer
    _print_Float = _print_Integer
    _print_NumberSymbol = _print_Integer
    _print_Pi = _print_Integer
    _print_Exp1 = _print_Integer
    _print_Zero = _print_Integer
    _print_One = _print_Integer
    _print_NegativeOne = _print_Integer
    _print_Half = _print_Integer

    def _print_NaN(self, expr):
        raise CodegenError("NaN cannot be emitted")

    _print_Infinity = _print_NaN
    _print_NegativeInfinity = _print_NaN
    _print_ComplexInfinity = _print_NaN

    # -------------------------------------------------------------- arithmetic
    def parenthesize(self, item, level, strict=False):
        # sympy's rule, with the precedence asked once and products' signs read directly
        rank = product_precedence(item)
        if rank < level or (not strict and rank <= level):
            return f"({self._print(item)})"
        return self._print(item)

    def _factor(self, expr) -> str:
        return self.parenthesize(expr, MUL_PRECEDENCE)

    def _print_Add(self, expr):
        terms, constant = sum_parts(expr)
        if len(terms) > 1:
            text = self._joined_terms(terms)
        else:
            text = self._print(terms[0])
        if constant != 0:
            literal = self._constant(constant)
            text += f" - {literal[1:]}" if literal.startswith("-") else f" + {literal}"
        return text

    def _joined_terms(self, terms) -> str:
        # sympy's StrPrinter._print_Add of the terms in this order, with product_precedence
        parts = []
        for term in terms:
            text = self._print(term)
            if text.startswith("-") and not term.is_Add:
                sign, text = "-", text[1:]
            else:
                sign = "+"
            if term.is_Add or product_precedence(term) < ADD_PRECEDENCE:
                text = f"({text})"
            parts += [sign, text]
        lead = parts.pop(0)
        return ("" if lead == "+" else lead) + " ".join(parts)

    def _print_Mul(self, expr):
        sign, constant, numerator, denominator = product_parts(expr)
        parts = [] if constant == 1 else [self._constant(constant)]
        parts += [self._factor(f) for f in numerator]
        text = "*".join(parts) if parts else self._constant(1)
        if denominator:
            lone = len(denominator) == 1 and (
                denominator[0].is_Symbol or denominator[0].is_Add
                or isinstance(denominator[0], sp.Piecewise)
                or type(denominator[0]) in FUNCTION_NAMES)
            below = "*".join(self._factor(f) for f in denominator)
            text = f"{text}/{below}" if lone else f"{text}/({below})"
        return sign + text

    def _chain(self, base: str, k: int) -> str:
        """``base**k`` by multiplications along the shortest addition chain of k."""
        chain = addition_chain(k)
        powers = {1: base}
        for step in chain[1:]:
            for a in chain:
                if a in powers and step - a in powers:
                    left, right = powers[a], powers[step - a]
                    wrap = lambda t, e: t if e == 1 else f"({t})"  # noqa: E731
                    powers[step] = f"{wrap(left, a)}*{wrap(right, step - a)}"
                    break
        return powers[k]

    def _print_Pow(self, expr):
        base, exp = expr.base, expr.exp
        if exp.is_Integer:
            k = int(exp)
            text = self._chain(self.parenthesize(base, MUL_PRECEDENCE + 1), abs(k))
            if k < 0:
                return f"{self._constant(1)}/({text})" if abs(k) > 1 or not base.is_Symbol \
                    else f"{self._constant(1)}/{text}"
            return text
        if exp.is_Rational and exp.q == 2:
            whole = abs(exp.p) // 2
            root = self._call("sqrt", [self._print(base)])
            text = root if not whole else \
                f"{self._chain(self.parenthesize(base, MUL_PRECEDENCE + 1), whole)}*{root}"
            return f"{self._constant(1)}/({text})" if exp < 0 else text
        if exp.is_Rational and exp.q == 3 and abs(exp.p) == 1:
            root = self._call("cbrt", [self._print(base)])
            return f"{self._constant(1)}/{root}" if exp < 0 else root
        return self._call("pow", [self._print(base), self._print(exp)])

    # --------------------------------------------------------------- selection
    def _print_Piecewise(self, expr):
        pairs = list(expr.args)
        if pairs[-1].cond is sp.true:
            tail = self._print(pairs.pop().expr)
        else:
            tail = self._nan()
        for value, cond in reversed(pairs):
            tail = self._select(self._print(cond), self._print(value), tail)
        return tail

    def _print_Relational(self, expr):
        return f"{self._print(expr.lhs)} {expr.rel_op} {self._print(expr.rhs)}"

    # ------------------------------------------------------- target specifics
    def _call(self, name: str, args: list[str]) -> str:
        if name in ("fmin", "fmax") and len(args) > 2:
            return self._call(name, [args[0], self._call(name, args[1:])])
        target = self.function_names.get(name, name)
        return f"{target}({', '.join(args)})"

    def _select(self, cond: str, yes: str, no: str) -> str:
        raise NotImplementedError

    def _nan(self) -> str:
        raise NotImplementedError


class CPrinter(ProgramPrinting, C99CodePrinter):
    """C99: ``fabs``, ternary selects, double literals, no ``pow`` for integer powers.

    Examples
    --------
    >>> import sympy as sp
    >>> v, w = sp.symbols("v w")
    >>> p = CPrinter({v: "qd[0]", w: "t1"})
    >>> p.code(sp.Piecewise((sp.Rational(79, 200), v > 0), (-sp.Rational(87, 200), v < 0),
    ...                     (0, True)) * w)
    't1*(qd[0] > 0.0 ? 0.39500000000000002 : (qd[0] < 0.0 ? -0.435 : 0.0))'
    >>> p.code(1 / (v * w) ** 2)
    '1.0/(qd[0]*qd[0]*t1*t1)'
    """

    def _call(self, name, args):
        if name == "sign":
            (arg,) = args
            return f"(double)(({arg} > 0.0) - ({arg} < 0.0))"
        return super()._call(name, args)

    def _select(self, cond, yes, no):
        return f"({cond} ? {yes} : {no})"

    def _nan(self):
        return "NAN"

    def _print_BooleanTrue(self, expr):
        return "1"

    def _print_BooleanFalse(self, expr):
        return "0"

    def _print_And(self, expr):
        return " && ".join(f"({self._print(a)})" for a in expr.args)

    def _print_Or(self, expr):
        return " || ".join(f"({self._print(a)})" for a in expr.args)

    def _print_Not(self, expr):
        return f"!({self._print(expr.args[0])})"


#: C math function → the array function of numpy and of jax.numpy (the same names).
_ARRAY_FUNCTIONS = {
    "sin": "sin", "cos": "cos", "tan": "tan", "asin": "arcsin", "acos": "arccos",
    "atan": "arctan", "atan2": "arctan2", "sinh": "sinh", "cosh": "cosh", "tanh": "tanh",
    "exp": "exp", "log": "log", "fabs": "abs", "sign": "sign", "floor": "floor",
    "ceil": "ceil", "fmin": "minimum", "fmax": "maximum", "sqrt": "sqrt", "cbrt": "cbrt",
    "pow": "power",
}
_NUMPY_FUNCTIONS = {name: f"np.{array}" for name, array in _ARRAY_FUNCTIONS.items()}


class _PythonRules:
    """Python-syntax pieces shared by the numpy and CasADi printers."""

    def _print_BooleanTrue(self, expr):
        return "True"

    def _print_BooleanFalse(self, expr):
        return "False"


def _opposite_strict(first, second) -> bool:
    """``x > c`` and ``x < c`` (in any spelling): two conditions that exclude each other."""
    strict = (sp.StrictGreaterThan, sp.StrictLessThan)
    if not (isinstance(first, strict) and isinstance(second, strict)):
        return False
    a, b = first.canonical, second.canonical
    return a.lhs == b.lhs and a.rhs == b.rhs and type(a) is not type(b)


class NumpyPrinter(_PythonRules, ProgramPrinting, NumPyPrinter):
    """numpy (``import numpy as np``): ufuncs that broadcast, ``np.where`` selects.

    Examples
    --------
    >>> import sympy as sp
    >>> v = sp.Symbol("v")
    >>> NumpyPrinter({v: "qd[0]"}).code(sp.Piecewise((1, v > 0), (0, True)) + sp.Abs(v))
    'np.where(qd[0] > 0.0, 1.0, 0.0) + np.abs(qd[0])'
    """

    function_names = _NUMPY_FUNCTIONS
    #: the module alias of the selects and logical functions printed below
    module = "np"

    def _print_Piecewise(self, expr):
        """``(a if x > c, b if x < c, else 0)`` — Coulomb friction — as ``a*(x > c) + b*(x < c)``.

        Exact (the conditions exclude each other, a and b are finite, the rest is
        0) and about three times faster than two nested ``np.where`` with scalar
        branches; the compares are the ones counted, the two selects become two
        multiplications and an addition of the compare results. Any other
        Piecewise is nested ``np.where``.
        """
        pairs = list(expr.args)
        if len(pairs) == 3 and pairs[2].cond is sp.true and pairs[2].expr == 0 and \
                all(p.expr.is_Number and p.expr.is_finite for p in pairs[:2]) and \
                _opposite_strict(pairs[0].cond, pairs[1].cond):
            parts = [f"{self._constant(value)}*({self._print(cond)})" for value, cond in pairs[:2]]
            if parts[1].startswith("-"):
                return f"({parts[0]} - {parts[1][1:]})"
            return f"({parts[0]} + {parts[1]})"
        return super()._print_Piecewise(expr)

    def _select(self, cond, yes, no):
        return f"{self.module}.where({cond}, {yes}, {no})"

    def _nan(self):
        return f"{self.module}.nan"

    def _print_And(self, expr):
        return self._fold(f"{self.module}.logical_and", expr.args)

    def _print_Or(self, expr):
        return self._fold(f"{self.module}.logical_or", expr.args)

    def _print_Not(self, expr):
        return f"{self.module}.logical_not({self._print(expr.args[0])})"

    def _fold(self, name, args):
        text = self._print(args[-1])
        for arg in reversed(args[:-1]):
            text = f"{name}({self._print(arg)}, {text})"
        return text


_JAX_FUNCTIONS = {name: f"jnp.{array}" for name, array in _ARRAY_FUNCTIONS.items()}


class JaxPrinter(NumpyPrinter, SympyJaxPrinter):
    """JAX (``import jax.numpy as jnp``): the numpy rules with ``jnp`` functions.

    Everything printed is a pure ``jax.numpy`` expression (no assignment into an
    array), so the generated functions trace under ``jax.jit``, ``jax.vmap`` and
    ``jax.grad``. The Coulomb-friction form ``a*(x > c) + b*(x < c)`` is kept: the
    compares carry no derivative, as the jump of Coulomb friction has none. Any
    other Piecewise is nested ``jnp.where``.

    Examples
    --------
    >>> import sympy as sp
    >>> v, w = sp.symbols("v w")
    >>> p = JaxPrinter({v: "qd[0]", w: "t0"})
    >>> p.code(sp.Piecewise((w, v > 0), (0, True)) + sp.Abs(v) * sp.sin(w))
    'jnp.where(qd[0] > 0.0, t0, 0.0) + jnp.abs(qd[0])*jnp.sin(t0)'
    >>> p.code(sp.Piecewise((sp.Rational(79, 200), v > 0), (-sp.Rational(87, 200), v < 0),
    ...                     (0, True)))
    '(0.39500000000000002*(qd[0] > 0.0) - 0.435*(qd[0] < 0.0))'
    """

    function_names = _JAX_FUNCTIONS
    module = "jnp"


_CASADI_FUNCTIONS = {
    "sin": "ca.sin", "cos": "ca.cos", "tan": "ca.tan", "asin": "ca.asin", "acos": "ca.acos",
    "atan": "ca.atan", "atan2": "ca.atan2", "sinh": "ca.sinh", "cosh": "ca.cosh",
    "tanh": "ca.tanh", "exp": "ca.exp", "log": "ca.log", "fabs": "ca.fabs",
    "sign": "ca.sign", "floor": "ca.floor", "ceil": "ca.ceil", "fmin": "ca.fmin",
    "fmax": "ca.fmax", "sqrt": "ca.sqrt", "pow": "ca.power",
}


class CasadiPrinter(_PythonRules, ProgramPrinting, PythonCodePrinter):
    """CasADi SX (``import casadi as ca``): ``ca.sin``, ``ca.if_else`` selects.

    Examples
    --------
    >>> import sympy as sp
    >>> v, w = sp.symbols("v w")
    >>> CasadiPrinter({v: "qd[0]", w: "t0"}).code(sp.Piecewise((w, v > 0), (0, True)) * sp.sin(w))
    'ca.if_else(qd[0] > 0.0, t0, 0.0)*ca.sin(t0)'
    """

    function_names = _CASADI_FUNCTIONS

    def _call(self, name, args):
        if name == "cbrt":
            (arg,) = args
            return f"ca.sign({arg})*ca.power(ca.fabs({arg}), {float_literal(sp.Rational(1, 3))})"
        return super()._call(name, args)

    def _select(self, cond, yes, no):
        return f"ca.if_else({cond}, {yes}, {no})"

    def _nan(self):
        return "ca.nan"

    def _print_And(self, expr):
        return self._fold("ca.logic_and", expr.args)

    def _print_Or(self, expr):
        return self._fold("ca.logic_or", expr.args)

    def _print_Not(self, expr):
        return f"ca.logic_not({self._print(expr.args[0])})"

    def _fold(self, name, args):
        text = self._print(args[-1])
        for arg in reversed(args[:-1]):
            text = f"{name}({self._print(arg)}, {text})"
        return text
