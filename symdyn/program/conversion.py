"""sympy ⇄ symengine conversion that keeps shared subexpressions shared.

The nested results of the derivations (a Lagrangian mass matrix built from
products of link Jacobians, a Newton–Euler recursion) are DAGs: the same
subexpression object occurs in many entries. ``symengine.sympify`` and
``sympy.sympify`` convert every occurrence again, which turns a DAG of a few
thousand nodes into a tree of millions. The converters here visit each distinct
node once (memoised by structural equality), so the cost and the memory of a
conversion grow with the DAG, and the result shares its subexpressions too.

This is the one converter pair of symdyn: the derivations, the numeric
evaluation of a derivation and the symengine CSE backend all use it.

- :class:`ToSymengine` converts sympy nodes; *symbols* may map sympy symbols to
  other symengine symbols (the CSE backend renames them ``v0, v1, …`` so that
  no name clashes with a temporary), and *atoms* replace whole nodes (named
  sines, cosines and Piecewise).
- :class:`ToSympy` converts back; symbols are restored by name (symengine keeps
  no assumptions, so a sympy symbol with assumptions would otherwise come back
  as a different one).
- ``strict=True`` raises :class:`UnsupportedNode` for a node outside the
  arithmetic, the numbers and :data:`SYMENGINE_FUNCTIONS`; otherwise such a node goes
  through ``sympify``.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x")
>>> shared = sp.sin(x) + 1
>>> expr = shared * (shared + x)
>>> back = to_sympy([to_symengine([expr])[0]])[0]
>>> sp.expand(back - expr)
0
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping

import symengine as se
import sympy as sp

from symdyn.program.walk import deep_recursion

__all__ = ["to_symengine", "to_sympy", "ToSymengine", "ToSympy", "UnsupportedNode",
           "SYMENGINE_FUNCTIONS"]

#: sympy function classes and the name of the symengine function of each.
SYMENGINE_FUNCTIONS = {sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.asin: "asin", sp.acos: "acos",
             sp.atan: "atan", sp.atan2: "atan2", sp.sinh: "sinh", sp.cosh: "cosh",
             sp.tanh: "tanh", sp.exp: "exp", sp.log: "log", sp.Abs: "Abs",
             sp.sign: "sign", sp.floor: "floor", sp.ceiling: "ceiling",
             sp.Min: "Min", sp.Max: "Max"}
_BACK = {name: func for func, name in SYMENGINE_FUNCTIONS.items()}


class UnsupportedNode(Exception):
    """An expression node a strict conversion does not take (the node's class name)."""


class ToSymengine:
    """sympy → symengine, each distinct node once.

    Parameters
    ----------
    symbols : mapping, optional
        sympy Symbol → symengine symbol; without it a symbol keeps its name.
    atoms : mapping, optional
        Whole nodes (sines, cosines, Piecewise) replaced by the given values.
    strict : bool
        Raise :class:`UnsupportedNode` for nodes other than symbols, numbers,
        ``pi``, ``E``, ``+``, ``*``, ``**`` and :data:`SYMENGINE_FUNCTIONS`.
    memo : dict, optional
        Shared between converters to reuse the conversions of common subtrees.
    """

    def __init__(self, symbols: Mapping | None = None, atoms: Mapping | None = None, *,
                 strict: bool = False, memo: dict | None = None):
        self.symbols = symbols
        self.atoms = atoms or {}
        self.strict = strict
        self.memo = {} if memo is None else memo

    def __call__(self, node: Any):
        got = self.memo.get(node)
        if got is not None:
            return got
        if self.atoms and node in self.atoms:
            got = self.atoms[node]
        elif isinstance(node, sp.Symbol) and self.symbols is not None:
            got = self.symbols[node]
        elif isinstance(node, sp.Add):
            got = se.Add(*[self(a) for a in node.args])
        elif isinstance(node, sp.Mul):
            got = se.Mul(*[self(a) for a in node.args])
        elif isinstance(node, sp.Pow):
            got = se.Pow(self(node.base), self(node.exp))
        elif type(node) in SYMENGINE_FUNCTIONS and node.args:
            got = getattr(se, SYMENGINE_FUNCTIONS[type(node)])(*[self(a) for a in node.args])
        elif self.strict and not (isinstance(node, (sp.Symbol, sp.Number))
                                  or node is sp.pi or node is sp.E):
            raise UnsupportedNode(type(node).__name__)
        else:
            got = se.sympify(node)
        self.memo[node] = got
        return got

    def convert(self, exprs: Iterable) -> list:
        """Every expression of *exprs* (symengine ones are kept as they are)."""
        with deep_recursion():
            return [e if isinstance(e, se.Basic) else self(sp.sympify(e)) for e in exprs]


class ToSympy:
    """symengine → sympy, each distinct node once.

    Parameters
    ----------
    symbols : mapping of str to sympy.Symbol, or iterable of sympy.Symbol
        Symbols restored by name; another symbol becomes a plain ``Symbol`` (or,
        with *strict*, a KeyError: every name must be known). The mapping may
        still grow before the first call.
    strict : bool
        Raise :class:`UnsupportedNode` for a function outside :data:`SYMENGINE_FUNCTIONS`.
    memo : dict, optional
        Shared between converters to reuse conversions.
    """

    def __init__(self, symbols: Mapping[str, sp.Symbol] | Iterable[sp.Symbol] = (), *,
                 strict: bool = False, memo: dict | None = None):
        self.by_name = symbols if isinstance(symbols, Mapping) else \
            {s.name: s for s in symbols}
        self.strict = strict
        self.memo = {} if memo is None else memo

    def __call__(self, node: Any) -> sp.Expr:
        got = self.memo.get(node)
        if got is not None:
            return got
        kind = type(node).__name__
        if kind == "Symbol":
            name = str(node)
            got = self.by_name[name] if self.strict else \
                (self.by_name.get(name) or sp.Symbol(name))
        elif kind == "RealDouble":
            got = sp.Float(float(node))
        elif kind == "Add":
            got = sp.Add(*[self(a) for a in node.args])
        elif kind == "Mul":
            got = sp.Mul(*[self(a) for a in node.args])
        elif kind == "Pow":
            got = sp.Pow(*[self(a) for a in node.args])
        elif kind in _BACK and node.args:
            got = _BACK[kind](*[self(a) for a in node.args])
        elif self.strict and node.args:
            raise UnsupportedNode(kind)
        else:
            got = sp.sympify(node)
        self.memo[node] = got
        return got

    def convert(self, exprs: Iterable) -> list[sp.Expr]:
        """Every expression of *exprs*."""
        with deep_recursion():
            return [self(se.sympify(e)) for e in exprs]


def to_symengine(exprs: Iterable, memo: dict | None = None) -> list:
    """symengine expressions of sympy *exprs*, each distinct subtree converted once.

    Parameters
    ----------
    exprs : iterable of sympy expressions (numbers and plain symbols allowed)
    memo : dict, optional
        Shared between calls to reuse the conversions of common subtrees.

    Nodes outside the arithmetic and :data:`SYMENGINE_FUNCTIONS` (``Piecewise`` …) go
    through ``symengine.sympify``.
    """
    return ToSymengine(memo=memo).convert(exprs)


def to_sympy(exprs: Iterable, symbols: Iterable[sp.Symbol] = (), memo: dict | None = None
             ) -> list[sp.Expr]:
    """sympy expressions of symengine *exprs*, each distinct subtree converted once.

    Parameters
    ----------
    exprs : iterable of symengine expressions
    symbols : iterable of sympy.Symbol
        Symbols to restore by name (symengine keeps no assumptions, so a sympy
        symbol with assumptions would otherwise come back as a different one).
    memo : dict, optional
        Shared between calls to reuse conversions.
    """
    return ToSympy(symbols, memo=memo).convert(exprs)
