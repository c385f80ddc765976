"""Polynomials in the sines and cosines of the joint angles, with their identities.

:class:`TrigRing` is the polynomial ring of the closed forms
(:func:`symdyn.optimize.closed_form.closed_form_program`): sines, cosines, joint rates and
parameters as generators, ``c² + s² = 1`` and the angle-sum identities of
parallel consecutive axes (:func:`parallel_pairs`) as rewriting rules, and a
greedy multivariate Horner form to print the result. Everything here is
exact: a reduced polynomial equals its input as a function.

Examples
--------
>>> c, s = sp.symbols("c s")
>>> ring = TrigRing([_Angle(sp.Symbol("q"), c, s, (0,))], [], [])
>>> ring.to_expr(ring.reduce(ring.to_poly(c ** 4 + 2 * c ** 2 * s ** 2 + s ** 4)))
1
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from itertools import chain
from typing import Iterable, Mapping

import sympy as sp
from sympy import default_sort_key
from sympy.polys.domains import EX, QQ
from sympy.polys.polyerrors import CoercionFailed
from sympy.polys.rings import PolyRing

from symdyn.dynamics.result import joint_symbols
from symdyn.program.form import Program
from symdyn.program.naming import fresh_name
from symdyn.robot.loader import load_robot  # noqa: F401 (the doctests)
from symdyn.robot.spec import RobotSpec

__all__ = ["TrigRing", "TooLarge", "parallel_pairs"]


@dataclass(frozen=True)
class _Angle:
    """One angle with the symbols of its cosine and sine.

    ``parts = (first, second, sign)`` for an angle sum ``first + sign·second``.
    """

    arg: sp.Expr
    cos: sp.Symbol
    sin: sp.Symbol
    joints: tuple[int, ...]
    parts: tuple | None = None


def parallel_pairs(robot: RobotSpec) -> list[tuple[int, int, int]]:
    """Consecutive revolute joints with parallel (+1) or antiparallel (−1) axes.

    Returns
    -------
    list of (i, i + 1, sign)
        0-based joint indices; their angles combine as ``q_i + sign·q_{i+1}``.

    Examples
    --------
    >>> parallel_pairs(load_robot("planar3"))
    [(0, 1, 1), (1, 2, 1)]
    """
    pairs = []
    links = robot.links
    if robot.convention == "urdf":
        return pairs      # angle sums are only recognised in DH tables
    for i in range(robot.n - 1):
        if not (links[i].is_revolute and links[i + 1].is_revolute):
            continue
        alpha = links[i].alpha if robot.convention == "standard" else links[i + 1].alpha
        alpha = sp.sympify(alpha)
        if alpha.free_symbols:
            continue
        cosine = sp.cos(alpha)
        if cosine in (1, -1):
            pairs.append((i, i + 1, int(cosine)))
    return pairs


_PREFIXES = {sp.cos: "c", sp.sin: "s"}


def _suffix(arg: sp.Expr, q: Mapping[sp.Symbol, int]) -> str | None:
    parts = []
    for term in sp.Add.make_args(arg):
        coeff, rest = term.as_coeff_Mul()
        if coeff not in (1, -1) or rest not in q:
            return None
        parts.append(("m" if coeff == -1 else "") + str(q[rest] + 1))
    if not parts or parts[0].startswith("m"):
        return None
    glue = "" if all(len(p.lstrip("m")) == 1 for p in parts) else "_"
    return glue.join(parts)


def _joint_of(arg: sp.Expr, q: Mapping[sp.Symbol, int]) -> int | None:
    """The joint of an angle ``q_i + constant``, else None."""
    symbols = [s for s in arg.free_symbols if s in q]
    if len(symbols) != 1 or len(arg.free_symbols) != 1:
        return None
    coeff = sp.expand(arg).coeff(symbols[0])
    return q[symbols[0]] if coeff == 1 else None


def trig_angles(program: Program, robot: RobotSpec | None, sums: bool):
    """Angles of the program's sine/cosine assignments, completed, plus angle sums.

    Returns (singles, sum_angles, new_assignments): new assignments define the
    symbols the program did not have yet (a missing sine or cosine, the sums).
    """
    n = robot.n if robot is not None else 0
    q = {s: i for i, s in enumerate(joint_symbols(n)[0])} if n else {}
    taken = {s.name for s in program.input_symbols} | {t.name for t in program.temporaries}
    by_arg: dict = {}
    for target, expr in program.assignments:
        if type(expr) in (sp.cos, sp.sin) and expr.args[0].free_symbols:
            entry = by_arg.setdefault(expr.args[0], {})
            entry.setdefault(type(expr), target)
    new = []
    singles = []
    for arg in sorted(by_arg, key=default_sort_key):
        entry = by_arg[arg]
        suffix = _suffix(arg, q) or "_x"
        for func in (sp.cos, sp.sin):
            if func not in entry:
                symbol = sp.Symbol(fresh_name(_PREFIXES[func] + suffix, taken), real=True)
                entry[func] = symbol
                new.append((symbol, func(arg)))
        joint = _joint_of(arg, q)
        singles.append(_Angle(arg, entry[sp.cos], entry[sp.sin],
                              (joint,) if joint is not None else ()))
    sum_angles = []
    if sums and robot is not None:
        by_joint = {a.joints[0]: a for a in singles if len(a.joints) == 1}
        runs: list[list[tuple[int, int]]] = []
        for i, j, sign in parallel_pairs(robot):
            if i in by_joint and j in by_joint:
                if runs and runs[-1][-1][0] == i:
                    runs[-1].append((j, sign))
                else:
                    runs.append([(i, 1), (j, sign)])
        existing = {a.arg: a for a in singles}
        for run in runs:
            # every contiguous sub-run [a..b] as ([a..b-1]) + joint b
            for start in range(len(run) - 1):
                first = by_joint[run[start][0]]
                total_sign = 1
                for k in range(start + 1, len(run)):
                    joint, sign = run[k]
                    total_sign *= sign
                    second = by_joint[joint]
                    arg = sp.expand(first.arg + total_sign * second.arg)
                    if arg in existing:
                        angle = existing[arg]
                        angle = _Angle(angle.arg, angle.cos, angle.sin,
                                       first.joints + second.joints,
                                       (first, second, total_sign))
                        singles = [a for a in singles if a.arg != arg]
                    else:
                        suffix = _suffix(arg, q) or "_x"
                        cos = sp.Symbol(fresh_name("c" + suffix, taken), real=True)
                        sin = sp.Symbol(fresh_name("s" + suffix, taken), real=True)
                        new += [(cos, sp.cos(arg)), (sin, sp.sin(arg))]
                        angle = _Angle(arg, cos, sin, first.joints + second.joints,
                                       (first, second, total_sign))
                    existing[arg] = angle
                    sum_angles.append(angle)
                    first = angle
    return singles, sum_angles, new


def _joint_rank(symbol: sp.Symbol) -> int:
    """The joint a generator belongs to, read off its name (``s23`` → 2, ``qd4`` → 4)."""
    digits = ""
    for ch in symbol.name.lstrip("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"):
        if not ch.isdigit():
            break
        digits += ch
    return int(digits[0]) if digits else 10 ** 6


class TrigRing:
    """Polynomials in sines, cosines and other symbols, with the trigonometric identities.

    Parameters
    ----------
    singles : list of _Angle
        Angles of single joints (and opaque angles).
    sums : list of _Angle
        Angle sums of parallel consecutive joints, each with its ``parts``.
    others : sequence of sympy.Symbol
        Every other generator (joint rates, accelerations, parameters …).
    pythagoras : {"c", "s"}
        Which square is eliminated: ``c² → 1 − s²`` or ``s² → 1 − c²``.

    Notes
    -----
    The generators are ordered (lex) so that the identities rewrite, for each
    sum ``A + σB``, ``C_A c_B → C_sum + σ S_A s_B`` and ``S_A c_B → S_sum − σ C_A s_B``
    (with ``"c"``; the sine forms with ``"s"``) and ``c² → 1 − s²``. The
    remainder on division by these is equal to the input as a function; it need
    not be unique, and it need not be the cheapest, which is why callers try both
    orders.

    Examples
    --------
    >>> c, s = sp.symbols("c s")
    >>> ring = TrigRing([_Angle(sp.Symbol("q"), c, s, (0,))], [], [])
    >>> ring.to_expr(ring.reduce(ring.to_poly(c ** 2 * s + s ** 3)))
    s
    """

    def __init__(self, singles, sums, others, pythagoras: str = "c", domain=QQ,
                 constants: Mapping[sp.Expr, sp.Symbol] | None = None):
        self.singles, self.sums, self.others = list(singles), list(sums), list(others)
        self.constants = dict(constants or {})
        self.others += [s for s in self.constants.values() if s not in self.others]
        self.pythagoras = pythagoras
        ordered = sorted(self.singles, key=lambda a: (a.joints or (-1,)), reverse=True)
        lead, follow = ("cos", "sin") if pythagoras == "c" else ("sin", "cos")
        gens = [getattr(a, lead) for a in ordered] + [getattr(a, follow) for a in ordered]
        for angle in sorted(self.sums, key=lambda a: len(a.joints)):
            gens += [getattr(angle, lead), getattr(angle, follow)]
        gens += [s for s in self.others if s not in gens]
        self.gens = tuple(gens)
        self.domain = domain
        self.ring = PolyRing(self.gens, domain, "lex")
        self.index = {g: k for k, g in enumerate(self.gens)}
        # Horner's tie-break: the generator of the earliest joint, then the earliest listed
        self._rank = [(-_joint_rank(g), -k) for k, g in enumerate(self.gens)]
        g = dict(zip(self.gens, self.ring.gens))
        basis = []
        for angle in self.singles + self.sums:
            basis.append(g[angle.cos] ** 2 + g[angle.sin] ** 2 - 1)
        for angle in self.sums:
            first, second, sign = angle.parts
            cf, sf, cs, ss = g[first.cos], g[first.sin], g[second.cos], g[second.sin]
            basis.append(g[angle.cos] - (cf * cs - sign * sf * ss))
            basis.append(g[angle.sin] - (sf * cs + sign * cf * ss))
        # identities of the irrational constants: cos(a)² + sin(a)² = 1, sqrt(b)² = b
        trig_constants: dict = {}
        for atom, symbol in self.constants.items():
            if type(atom) in (sp.cos, sp.sin):
                trig_constants.setdefault(atom.args[0], {})[type(atom)] = symbol
            elif atom.is_Pow and atom.exp == sp.S.Half and atom.base.is_Rational:
                basis.append(g[symbol] ** 2 - self.ring(self.domain.convert(atom.base)))
        for pair in trig_constants.values():
            if len(pair) == 2:
                basis.append(g[pair[sp.cos]] ** 2 + g[pair[sp.sin]] ** 2 - 1)
        self.basis = basis
        # the same identities as rewriting rules: leading monomial -> its replacement
        self._rules = []
        for element in basis:
            lead = element.LM
            scale = element.LC
            replacement = [(m, -c / scale) for m, c in element.items() if m != lead]
            self._rules.append((tuple((k, e) for k, e in enumerate(lead) if e), replacement))
        self._memo: dict = {}

    def _reduce_monomial(self, m: tuple) -> dict:
        got = self._memo.get(m)
        if got is not None:
            return got
        result = None
        for lead, replacement in self._rules:
            if all(m[k] >= e for k, e in lead):
                base = list(m)
                for k, e in lead:
                    base[k] -= e
                result = {}
                zero = self.domain.zero
                for delta, coeff in replacement:
                    target = tuple(b + d for b, d in zip(base, delta))
                    for m2, c2 in self._reduce_monomial(target).items():
                        value = result.get(m2, zero) + coeff * c2
                        if value:
                            result[m2] = value
                        else:
                            result.pop(m2, None)
                break
        if result is None:
            result = {m: self.domain.one}
        self._memo[m] = result
        return result

    # ------------------------------------------------------------ conversion
    def to_poly(self, expr: sp.Expr, env: Mapping | None = None, memo: dict | None = None,
                reduce: bool = False, max_terms: int | None = None,
                atoms: Mapping | None = None, peak: list | None = None):
        """The polynomial of *expr*; *env* maps further symbols to polynomials.

        With *reduce*, every product is reduced by the identities as it is formed
        (keeps the polynomials of deeply nested expressions small). *atoms* maps
        sines and cosines of *expr* to their generators (as if they had been
        substituted, without rebuilding *expr*). *peak*, a one-element list, is raised
        to the number of terms of every polynomial formed (see :func:`make_ring`).

        Raises
        ------
        ValueError
            If *expr* is not a polynomial over the generators (a division by a
            symbol, a Piecewise, an unknown symbol …).
        """
        env = env or {}
        memo = {} if memo is None else memo
        ring, domain = self.ring, self.domain
        gens = dict(zip(self.gens, ring.gens))
        constants = self.constants
        atoms = atoms or {}

        def constant(node):
            if node.is_Rational and domain == QQ:
                return ring(domain.convert(sp.Rational(node)))
            try:
                return ring(domain.from_sympy(node))
            except CoercionFailed:
                raise ValueError(f"constant {node} is not in {domain}") from None

        def walk(node):
            got = memo.get(node)
            if got is not None:
                return got
            if atoms and type(node) in (sp.sin, sp.cos) and node in atoms:
                got = gens[atoms[node]]
            elif node.is_Add:
                got = ring.zero
                for arg in node.args:
                    got = got + walk(arg)
            elif node.is_Mul:
                got = ring.one
                for arg in node.args:
                    got = got * walk(arg)
                    if reduce:
                        got = self.reduce(got)
            elif node in constants:
                got = gens[constants[node]]
            elif node.is_Pow and node.exp.is_Integer and node.exp >= 0:
                got = walk(node.base) ** int(node.exp)
                if reduce:
                    got = self.reduce(got)
            elif node.is_Symbol:
                if node in gens:
                    got = gens[node]
                elif env.get(node) is not None:
                    got = env[node]
                else:
                    raise ValueError(f"{node} is no generator and has no polynomial")
            elif node.is_Number or isinstance(node, sp.NumberSymbol):
                got = constant(node)
            elif not node.free_symbols:      # e.g. cos(pi/7), sqrt(2)
                got = constant(node)
            else:
                raise ValueError(f"not a polynomial node: {type(node).__name__}")
            if peak is not None and len(got) > peak[0]:
                peak[0] = len(got)
            if max_terms is not None and len(got) > max_terms:
                raise TooLarge(f"the expanded form exceeds {max_terms} terms")
            memo[node] = got
            return got

        return walk(sp.sympify(expr))

    def from_poly(self, poly, other: "TrigRing"):
        """*poly* of ring *other* as a polynomial of this ring.

        This ring may lack generators of *other* that *poly* does not hold.
        """
        where = [self.index.get(g) for g in other.gens]
        size = len(self.gens)
        out = {}
        for m, c in poly.items():
            exponents = [0] * size
            for k, e in zip(where, m):
                if e:
                    if k is None:
                        raise ValueError("the polynomial holds a generator this ring lacks")
                    exponents[k] = e
            out[tuple(exponents)] = c
        return self.ring.from_dict(out) if out else self.ring.zero

    def reduce(self, poly):
        """Remainder of *poly* on division by the trigonometric identities.

        The identities are applied as rewriting rules, monomial by monomial
        (memoised), which is much faster than general polynomial division.
        """
        if not self._rules:
            return poly
        zero = self.domain.zero
        out: dict = {}
        for m, c in poly.items():
            for m2, c2 in self._reduce_monomial(m).items():
                value = out.get(m2, zero) + c * c2
                if value:
                    out[m2] = value
                else:
                    out.pop(m2, None)
        return self.ring.from_dict(out) if out else self.ring.zero

    def restore(self, expr):
        """Put the irrational constants back in place of their generators."""
        if not self.constants:
            return expr
        back = {s: c for c, s in self.constants.items()}
        return expr.xreplace(back)

    def to_expr(self, poly) -> sp.Expr:
        """The expanded sympy expression of *poly*."""
        return self._sum(dict(poly.items()))

    def _coefficient(self, value) -> sp.Expr:
        return self.domain.to_sympy(value)

    def _monomial(self, exponents) -> sp.Expr:
        return sp.Mul(*[g ** e for g, e in zip(self.gens, exponents) if e])

    def _sum(self, terms: dict) -> sp.Expr:
        return sp.Add(*[self._coefficient(c) * self._monomial(m) for m, c in terms.items()])

    def horner(self, poly, first: Iterable[sp.Symbol] = ()) -> sp.Expr:
        """Greedy multivariate Horner form: factor out the generator in most terms.

        Parameters
        ----------
        poly : PolyElement
        first : iterable of sympy.Symbol
            Generators to factor out first when every term holds exactly one of
            them, to the first power (the joint rates of C, which is linear in them).

        Examples
        --------
        >>> x, y = sp.symbols("x y")
        >>> ring = TrigRing([], [], [x, y])
        >>> ring.horner(ring.to_poly(x**2*y + x*y + x))
        x*(y*(x + 1) + 1)
        """
        terms = dict(poly.items())
        first = [self.index[s] for s in first if s in self.index]
        if first and terms:
            split: dict[int, dict] = {}
            for m, c in terms.items():
                hits = [k for k in first if m[k]]
                if len(hits) != 1 or m[hits[0]] != 1:
                    split = {}
                    break
                reduced = list(m)
                reduced[hits[0]] = 0
                split.setdefault(hits[0], {})[tuple(reduced)] = c
            if split:
                return sp.Add(*[self.gens[k] * self._horner(split[k]) for k in sorted(split)])
        return self._horner(terms)

    def _horner(self, terms: dict) -> sp.Expr:
        # each term carries the generators it holds: a term has a few of the many
        # generators (joint rates, sines, parameters), and they are what is counted
        return self._horner_sparse([(m, c, tuple(k for k, e in enumerate(m) if e))
                                    for m, c in terms.items()])

    def _horner_sparse(self, items: list) -> sp.Expr:
        if len(items) <= 1:
            return self._sum({m: c for m, c, _ in items})
        counts = Counter(chain.from_iterable(held for _, _, held in items))
        rank = self._rank
        best = max(counts, key=lambda k: (counts[k], rank[k]))
        if counts[best] <= 1:
            return self._sum({m: c for m, c, _ in items})
        inner, rest = [], []
        for m, c, held in items:
            e = m[best]
            if e:
                reduced = m[:best] + (e - 1,) + m[best + 1:]
                inner.append((reduced, c, held if e > 1 else
                              tuple(k for k in held if k != best)))
            else:
                rest.append((m, c, held))
        return sp.Add(sp.Mul(self.gens[best], self._horner_sparse(inner)),
                      self._horner_sparse(rest))


def constant_atoms(exprs, skip: Mapping | None = None) -> dict[sp.Expr, sp.Symbol]:
    """Irrational constants (``pi``, ``sqrt(2)``, ``cos(7/20)``, floats) of *exprs*, each
    with a generator symbol: arithmetic over sympy's EX domain is very slow. Nodes in
    *skip* (sines and cosines named elsewhere) are not looked into."""
    found = {}
    skip = skip or {}
    # one walk over all of them, by identity, deciding bottom-up whether a node is
    # constant (asking each node for its free_symbols walks its whole subtree again)
    constant: dict[int, bool] = {}
    stack = [(sp.sympify(e), False) for e in exprs]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        if key in constant:
            continue
        if not children_done:
            if node.is_Symbol or (skip and type(node) in (sp.sin, sp.cos) and node in skip):
                constant[key] = False
            elif not node.args:
                constant[key] = True
                if isinstance(node, (sp.NumberSymbol, sp.Float)):
                    found[node] = None
            else:
                stack.append((node, True))
                stack.extend((arg, False) for arg in node.args if id(arg) not in constant)
            continue
        constant[key] = all(constant[id(arg)] for arg in node.args)
        if constant[key] and not node.is_Rational and (
                node.is_Pow or isinstance(node, (sp.Function, sp.NumberSymbol, sp.Float))):
            found[node] = None
    return {atom: sp.Symbol(f"_k{k}") for k, atom in
            enumerate(sorted(found, key=default_sort_key))}


class TooLarge(ValueError):
    """An expansion went over its budget of terms (the route is not worth building)."""


def make_ring(singles, sums, others, pythagoras, exprs, env=None,
               max_terms: int | None = None, atoms: Mapping | None = None,
               peak: list | None = None) -> tuple[TrigRing, list]:
    """A ring over QQ (irrational constants as generators; EX if that fails) and the
    polynomials of *exprs*; :class:`TooLarge` when they hold more than *max_terms* terms.
    *atoms*: see :meth:`TrigRing.to_poly`.

    *peak*, a one-element list, is raised to the largest count the budget was tested
    on: each polynomial formed, and the running total. The work does not depend on
    *max_terms* until TooLarge, so a run that ends (returns, or raises TooLarge past
    a budget B) tells the outcome for any budget: TooLarge exactly when *peak* ends
    above it (for a budget above B, only if this run returned). That lets one
    expansion serve several budgets (:class:`~symdyn.optimize.route_builders.SharedExpansion`)."""
    exprs = list(exprs)
    constants = constant_atoms(exprs, atoms)
    for domain in (QQ, EX):
        ring = TrigRing(singles, sums, others, pythagoras, domain,
                        constants if domain == QQ else None)
        try:
            memo: dict = {}
            polys, total = [], 0
            for e in exprs:
                polys.append(ring.to_poly(e, env, memo, reduce=True, max_terms=max_terms,
                                          atoms=atoms, peak=peak))
                total += len(polys[-1])
                if peak is not None and total > peak[0]:
                    peak[0] = total
                if max_terms is not None and total > max_terms:
                    raise TooLarge(f"the expanded form exceeds {max_terms} terms")
            return ring, polys
        except TooLarge:
            raise
        except ValueError:
            continue
    raise ValueError("not polynomial in the sines, cosines and inputs")
