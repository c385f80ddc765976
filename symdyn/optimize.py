"""The cheapest route to every emitted function.

Each function that is emitted (``M``, ``C``, ``G``, ``F``, ``tau``) can be
computed several ways; this module builds the candidates, counts them with
:func:`symdyn.opcount.count_ops` and keeps the cheapest:

``newton_euler_program``
    the customised Newton–Euler recursion of
    :mod:`symdyn.methods.newton_euler_program`, polished by
    :func:`polish_program` and :func:`program_cse` (the route of ``tau`` and of the
    bias ``h = tau(q, qd, 0)``; with qd = qdd = 0 it gives ``G``);
``newton_euler_passes``
    ``M`` column by column from unit-acceleration passes of the same recursion
    (for comparison, on request);
``closed_form:<method>``
    the method's matrix expanded into a polynomial in the sines and cosines,
    reduced modulo ``c² + s² = 1`` and the angle-sum identities of parallel
    consecutive axes (``c2 c3 = c23 + s2 s3``, ``s2 c3 = s23 − c2 s3``), written
    in greedy Horner form and then CSE'd (the route of ``M``, ``C`` and ``G``;
    built once, as it does not depend on the method);
``cse:<method>``
    plain common-subexpression elimination of the method's matrix.

:func:`route_candidates` builds them all, :func:`route_programs` keeps the cheapest
Program per function and :func:`emission_program` merges those into the one
Program the code generators print.

The polynomial machinery is :class:`TrigRing`. Everything here is exact:
every route is an identity of the mathematics, and the test suite evaluates each
one against the derivations of all three methods at random states.

Operation counts are compared by :func:`symdyn.trigcost.weighted_cost`, the
one cost model of symdyn: multiplications, additions, divisions and other
calls weigh 1 each, a ``sin`` or ``cos`` call :data:`~symdyn.trigcost.TRIG_CALL_WEIGHT`
(measured by ``benchmarks/trigcost.py``). The sine and cosine of an angle sum
(``c23 = cos(q2 + q3)``) are either calls (``angle_sums="calls"``) or products
``c2 c3 − s2 s3`` (``"products"``); the default ``"cheapest"`` builds both and
keeps the cheaper by that model.

Examples
--------
>>> import symdyn
>>> from symdyn.opcount import count_ops
>>> programs = route_programs(symdyn.load_robot("twolink"))
>>> sorted(programs)
['C', 'F', 'G', 'M', 'tau']
>>> count_ops(programs["G"]).mul <= count_ops(symdyn.derive("twolink").G).mul
True
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Iterable, Mapping

import sympy as sp
from sympy import default_sort_key
from sympy.polys.domains import EX, QQ
from sympy.polys.polyerrors import CoercionFailed
from sympy.polys.rings import PolyRing

from .model import Dynamics, joint_symbols
from .opcount import OpCount, count_ops
from .program import Program, ProgramError, dag_nodes, substitute
from .simplify import cse_program, iter_cse_trials, trig_atoms_to_symbols, trig_names
from .spec import RobotSpec, load_robot
from .trigcost import weighted_cost

__all__ = ["Route", "TrigRing", "OUTPUTS", "emission_program", "route_programs",
           "route_candidates", "polish_program", "closed_form_program", "parallel_pairs",
           "merge_programs", "tau_program", "solve_cost", "fold_piecewise_constants",
           "program_cse", "cheapest_route", "closed_form_budget", "TooLarge"]

#: The functions an emission Program computes, in order.
OUTPUTS = ("M", "C", "G", "F", "tau")

#: Fast CSE backends (``sympy_basic`` takes a minute on the Puma's C).
CSE_BACKENDS = ("sympy", "symengine")

#: Largest polynomial (number of terms) :func:`polish_program` keeps per temporary.
POLISH_TERMS = 16


#: How the sine and cosine of an angle sum are computed unless told otherwise.
ANGLE_SUMS = "cheapest"


def _cost(obj) -> int:
    return weighted_cost(count_ops(obj))


def _finish_options(angle_sums: str) -> tuple[str, ...]:
    return ("calls", "products") if angle_sums == "cheapest" else (angle_sums,)


# ============================================================ trigonometric ring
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


def _fresh(base: str, taken: set) -> str:
    name = base
    while name in taken:
        name += "_"
    taken.add(name)
    return name


def _joint_of(arg: sp.Expr, q: Mapping[sp.Symbol, int]) -> int | None:
    """The joint of an angle ``q_i + constant``, else None."""
    symbols = [s for s in arg.free_symbols if s in q]
    if len(symbols) != 1 or len(arg.free_symbols) != 1:
        return None
    coeff = sp.expand(arg).coeff(symbols[0])
    return q[symbols[0]] if coeff == 1 else None


def _trig_angles(program: Program, robot: RobotSpec | None, sums: bool):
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
                symbol = sp.Symbol(_fresh(_PREFIXES[func] + suffix, taken), real=True)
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
                        cos = sp.Symbol(_fresh("c" + suffix, taken), real=True)
                        sin = sp.Symbol(_fresh("s" + suffix, taken), real=True)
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
                atoms: Mapping | None = None):
        """The polynomial of *expr*; *env* maps further symbols to polynomials.

        With *reduce*, every product is reduced by the identities as it is formed
        (keeps the polynomials of deeply nested expressions small). *atoms* maps
        sines and cosines of *expr* to their generators (as if they had been
        substituted, without rebuilding *expr*).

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
            if max_terms is not None and len(got) > max_terms:
                raise TooLarge(f"the expanded form exceeds {max_terms} terms")
            memo[node] = got
            return got

        return walk(sp.sympify(expr))

    def from_poly(self, poly, other: "TrigRing"):
        """*poly* of ring *other* as a polynomial of this ring (same or more generators)."""
        where = [self.index[g] for g in other.gens]
        size = len(self.gens)
        out = {}
        for m, c in poly.items():
            exponents = [0] * size
            for k, e in zip(where, m):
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
        if len(terms) <= 1:
            return self._sum(terms)
        counts = [0] * len(self.gens)
        for m in terms:
            for k, e in enumerate(m):
                if e:
                    counts[k] += 1
        best = max(range(len(self.gens)), key=lambda k: (counts[k], self._rank[k]))
        if counts[best] <= 1:
            return self._sum(terms)
        inner, rest = {}, {}
        for m, c in terms.items():
            if m[best]:
                reduced = list(m)
                reduced[best] -= 1
                inner[tuple(reduced)] = c
            else:
                rest[m] = c
        return self.gens[best] * self._horner(inner) + self._horner(rest)


def _constant_atoms(exprs, skip: Mapping | None = None) -> dict[sp.Expr, sp.Symbol]:
    """Irrational constants (``pi``, ``sqrt(2)``, ``cos(7/20)``, floats) of *exprs*, each
    with a generator symbol: arithmetic over sympy's EX domain is very slow. Nodes in
    *skip* (sines and cosines named elsewhere) are not looked into."""
    found = {}
    skip = skip or {}
    seen: set[int] = set()
    stack = [sp.sympify(e) for e in exprs]
    while stack:                    # one walk (by identity) over all of them
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if skip and type(node) in (sp.sin, sp.cos) and node in skip:
            continue
        stack.extend(node.args)
        if node.is_Rational or node.is_Symbol or node.free_symbols:
            continue
        if isinstance(node, (sp.NumberSymbol, sp.Float)) or node.is_Pow \
                or isinstance(node, sp.Function):
            found[node] = None
    return {atom: sp.Symbol(f"_k{k}") for k, atom in
            enumerate(sorted(found, key=default_sort_key))}


class TooLarge(ValueError):
    """An expansion went over its budget of terms (the route is not worth building)."""


def _make_ring(singles, sums, others, pythagoras, exprs, env=None,
               max_terms: int | None = None, atoms: Mapping | None = None
               ) -> tuple[TrigRing, list]:
    """A ring over QQ (irrational constants as generators; EX if that fails) and the
    polynomials of *exprs*; :class:`TooLarge` when they hold more than *max_terms* terms.
    *atoms*: see :meth:`TrigRing.to_poly`."""
    exprs = list(exprs)
    constants = _constant_atoms(exprs, atoms)
    for domain in (QQ, EX):
        ring = TrigRing(singles, sums, others, pythagoras, domain,
                        constants if domain == QQ else None)
        try:
            memo: dict = {}
            polys, total = [], 0
            for e in exprs:
                polys.append(ring.to_poly(e, env, memo, reduce=True, max_terms=max_terms,
                                          atoms=atoms))
                total += len(polys[-1])
                if max_terms is not None and total > max_terms:
                    raise TooLarge(f"the expanded form exceeds {max_terms} terms")
            return ring, polys
        except TooLarge:
            raise
        except ValueError:
            continue
    raise ValueError("not polynomial in the sines, cosines and inputs")


# ============================================================ program utilities
def _angle_sums_as_products(program: Program, sums) -> Program:
    """Define each angle-sum sine/cosine from the products of its parts."""
    mapping = {}
    for angle in sums:
        first, second, sign = angle.parts
        mapping[angle.cos] = first.cos * second.cos - sign * first.sin * second.sin
        mapping[angle.sin] = first.sin * second.cos + sign * first.cos * second.sin
    assignments = []
    for target, expr in program.assignments:
        assignments.append((target, mapping.get(target, expr)))
    # the parts must come before: move trig assignments of single angles to the top
    trig = [a for a in assignments if type(a[1]) in (sp.sin, sp.cos)]
    rest = [a for a in assignments if type(a[1]) not in (sp.sin, sp.cos)]
    return Program(program.inputs, tuple(trig + rest), program.outputs).prune()


def _share_angle_arguments(program: Program) -> Program:
    """Name the argument of sin/cos once when both are taken of the same sum (``q23 = q2 + q3``)."""
    uses: dict = {}
    for target, expr in program.assignments:
        if type(expr) in (sp.sin, sp.cos) and expr.args[0].is_Add:
            uses[expr.args[0]] = uses.get(expr.args[0], 0) + 1
    shared = sorted((arg for arg, count in uses.items() if count > 1), key=default_sort_key)
    if not shared:
        return program
    taken = {s.name for s in program.input_symbols} | {t.name for t in program.temporaries}
    names = {}
    for arg in shared:
        digits = "".join(s.name[1:] for s in sorted(arg.free_symbols, key=default_sort_key)
                         if s.name.startswith("q") and s.name[1:].isdigit())
        names[arg] = sp.Symbol(_fresh("q" + digits if digits else "a_x", taken), real=True)
    defined: set = set()
    assignments = []
    for target, expr in program.assignments:
        if type(expr) in (sp.sin, sp.cos) and expr.args[0] in names:
            arg = expr.args[0]
            if arg not in defined:
                defined.add(arg)
                assignments.append((names[arg], arg))
            assignments.append((target, type(expr)(names[arg])))
        else:
            assignments.append((target, expr))
    return Program(program.inputs, tuple(assignments), program.outputs)


def _inline_atoms(program: Program) -> Program:
    """Substitute temporaries defined as a bare symbol or number (aliases) into their users."""
    subs: dict = {}
    memo: dict = {}
    kept = []
    for target, expr in program.assignments:
        expr = substitute(expr, subs, memo) if subs else expr
        if expr.is_Atom and not isinstance(expr, sp.NumberSymbol):
            subs[target] = expr
            memo.clear()
        elif expr.is_Mul and len(expr.args) == 2 and expr.args[0] == -1 and expr.args[1].is_Atom:
            subs[target] = expr          # a negated symbol is free where it is used
            memo.clear()
        else:
            kept.append((target, expr))
    if not subs:
        return program
    outputs = {n: substitute(m, subs) for n, m in program.outputs.items()}
    return Program(program.inputs, tuple(kept), outputs)


def fold_piecewise_constants(expr: sp.Expr) -> sp.Expr:
    """Multiply constant factors into the branches of a Piecewise (``2·(a if c else b)``).

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> fold_piecewise_constants(3 * sp.Piecewise((1, x > 0), (-2, True)) + x)
    x + Piecewise((3, x > 0), (-6, True))
    """
    def fold(node):
        if node.is_Mul:
            constant, rest = node.as_coeff_Mul()
            if isinstance(rest, sp.Piecewise) and constant != 1:
                return sp.Piecewise(*[(constant * e, c) for e, c in rest.args])
        return None

    memo: dict = {}

    def walk(node):
        got = memo.get(node)
        if got is not None:
            return got
        folded = fold(node)
        if folded is not None:
            got = folded
        elif node.args and isinstance(node, sp.Expr):
            args = [walk(a) for a in node.args]
            got = node.func(*args) if any(a is not b for a, b in zip(args, node.args)) \
                else node
        else:
            got = node
        memo[node] = got
        return got

    return walk(expr)


def program_cse(program: Program) -> Program:
    """CSE across all assignments and outputs of a Program (temporaries are atoms).

    Each new temporary is placed just before its first user; the result is kept
    only if it is cheaper.

    Examples
    --------
    >>> x, y, t0, t1 = sp.symbols("x y t0 t1")
    >>> p = Program({"v": (x, y)}, [(t0, 3 * x * y + 1), (t1, 3 * x * y * t0)], {"z": t1})
    >>> print(program_cse(p).assignments)
    ((t2, 3*x*y), (t0, t2 + 1), (t1, t0*t2))
    """
    exprs = [e for _, e in program.assignments] + [e for m in program.outputs.values()
                                                   for e in m]
    if not exprs:
        return program
    taken = {s.name for s in program.input_symbols} | {t.name for t in program.temporaries}
    number = [len(program.assignments)]

    def fresh():
        while True:
            name = f"t{number[0]}"
            number[0] += 1
            if name not in taken:
                taken.add(name)
                return sp.Symbol(name, real=True)

    names = iter(fresh, None)
    try:
        replacements, reduced = sp.cse(exprs, symbols=names, optimizations=None,
                                       order="none", list=True)
    except Exception:           # noqa: BLE001 - CSE is an optimisation only
        return program
    if not replacements:
        return program
    new = {z for z, _ in replacements}
    first: dict = {}
    for index, expr in enumerate(reduced):
        for symbol in expr.free_symbols & new:
            first[symbol] = min(first.get(symbol, index), index)
    for z, expr in reversed(replacements):
        if z not in first:
            continue                    # unused (dropped by the final prune)
        for symbol in expr.free_symbols & new:
            first[symbol] = min(first.get(symbol, first[z]), first[z])
    count = len(program.assignments)
    assignments = []
    for index in range(count + 1):
        assignments += [(z, e) for z, e in replacements if first.get(z) == index or
                        (index == count and first.get(z, count) >= count)]
        if index < count:
            assignments.append((program.assignments[index][0], reduced[index]))
    outputs, k = {}, count
    for name, m in program.outputs.items():
        outputs[name] = sp.ImmutableMatrix(m.rows, m.cols, reduced[k:k + m.rows * m.cols])
        k += m.rows * m.cols
    candidate = Program(program.inputs, tuple(assignments), outputs).prune()
    return candidate if _cost(candidate) < _cost(program) else program


def _finish_trig(program: Program, sums, angle_sums: str) -> Program:
    """Prune; compute angle sums from products if asked; name shared angle arguments."""
    program = _inline_atoms(program)
    if angle_sums == "products" and sums:
        program = _angle_sums_as_products(program, sums)
    return _share_angle_arguments(program.prune())


def merge_programs(programs: Mapping[str, Program]) -> Program:
    """One Program computing every output of several, sharing equal assignments.

    Assignments with the same expression (after renaming) are kept once; a
    temporary whose name is taken is renamed ``<key>_<name>`` (``C_t5``).
    ``merged.select(name)`` computes each output exactly as its own program did.

    Parameters
    ----------
    programs : mapping of str to Program
        Keys are identifiers; output names must not repeat between programs.

    Examples
    --------
    >>> x, t0 = sp.symbols("x t0")
    >>> a = Program({"x": (x,)}, [(t0, sp.sin(x))], {"A": t0 + 1})
    >>> b = Program({"x": (x,)}, [(t0, sp.sin(x))], {"B": t0 * 2})
    >>> merge_programs({"a": a, "b": b}).assignments
    ((t0, sin(x)),)
    """
    inputs: dict = {}
    for program in programs.values():
        for group, symbols in program.inputs.items():
            if group not in inputs:
                inputs[group] = tuple(symbols)
            elif tuple(inputs[group]) != tuple(symbols):
                raise ProgramError(f"input group {group!r} differs between programs")
    taken = {s.name for group in inputs.values() for s in group}
    by_value: dict = {}
    assignments: list = []
    outputs: dict = {}
    for key, program in programs.items():
        mapping: dict = {}
        memo: dict = {}
        for target, expr in program.assignments:
            expr = substitute(expr, mapping, memo) if mapping else expr
            if expr in by_value:
                mapping[target] = by_value[expr]
                memo.clear()
                continue
            if target.name in taken:
                new = sp.Symbol(_fresh(f"{key}_{target.name}", taken), **target.assumptions0)
                mapping[target] = new
                memo.clear()
                target = new
            else:
                taken.add(target.name)
            by_value[expr] = target
            assignments.append((target, expr))
        for name, matrix in program.outputs.items():
            if name in outputs:
                raise ProgramError(f"output {name!r} is computed by two programs")
            outputs[name] = substitute(matrix, mapping) if mapping else matrix
    return Program(inputs, tuple(assignments), outputs)


def _inputs_of(robot: RobotSpec) -> dict:
    q, qd, qdd = joint_symbols(robot.n)
    inputs = {"q": tuple(q), "qd": tuple(qd), "qdd": tuple(qdd)}
    if robot.params:
        inputs["params"] = tuple(robot.params)
    return inputs


# ============================================================ polishing
def polish_program(program: Program, robot: RobotSpec | None = None, *,
                   angle_sums: str = ANGLE_SUMS, max_terms: int = POLISH_TERMS) -> Program:
    """Rewrite temporaries through their polynomial value where that is cheaper.

    Every temporary whose value is a small polynomial in the sines, cosines and
    inputs (at most *max_terms* terms after the trigonometric reductions of
    :class:`TrigRing`, angle sums of parallel axes included) is

    * replaced by a multiple of an earlier temporary of the same value up to a
      constant factor (value numbering modulo the identities: ``−(ω_x² + ω_y²)``
      of two links may both be ``−qd1²``), or
    * rewritten in Horner form of that polynomial (``c3·qd1·s2 + s3·qd1·c2`` is
      ``qd1·s23``),

    whichever is cheapest, if cheaper than its definition. Unused temporaries
    are dropped. The result equals the input as a function.

    Parameters
    ----------
    program : Program
    robot : RobotSpec, optional
        Gives the joints and their parallel axes (no angle sums without it).
    angle_sums : {"cheapest", "calls", "products", "none"}
        How the sine and cosine of an angle sum are computed, or not to use them.
    max_terms : int

    Returns
    -------
    Program
    """
    best = program
    options = ["none"] if angle_sums == "none" or robot is None else \
        ["none", *_finish_options(angle_sums)]
    for option in options:
        try:
            polished, sum_angles = _polish(program, robot, option != "none", max_terms)
        except ValueError:
            continue
        candidate = _finish_trig(polished, sum_angles, option)
        if _cost(candidate) < _cost(best):
            best = candidate
    return best


def _polish(program: Program, robot, sums: bool, max_terms: int) -> Program:
    singles, sum_angles, new = _trig_angles(program, robot, sums)
    trig_symbols = {a.cos for a in singles + sum_angles} | {a.sin for a in singles + sum_angles}
    base = Program(program.inputs, tuple(new) + program.assignments, program.outputs)
    others = list(program.input_symbols)
    constants = _constant_atoms(e for _, e in program.assignments)
    result = None
    for pythagoras in ("c", "s"):
        ring = TrigRing(singles, sum_angles, others, pythagoras, QQ, constants)
        env: dict = {}
        seen: dict = {}
        assignments = []
        for target, expr in base.assignments:
            if target in trig_symbols:
                assignments.append((target, expr))
                continue
            poly = None
            try:
                poly = ring.reduce(ring.to_poly(expr, env))
                if len(poly) > max_terms:
                    poly = None
            except (ValueError, CoercionFailed):
                poly = None
            env[target] = poly
            if poly is None:
                assignments.append((target, expr))
                continue
            if not poly:
                assignments.append((target, sp.Integer(0)))
                continue
            current = _cost(expr)
            lead = poly.LC
            key = tuple(sorted(poly.monic().items()))
            # the Horner form first: on a tie it keeps no earlier temporary alive
            options = [ring.restore(ring.horner(poly))]
            if key in seen:
                other, other_lead = seen[key]
                factor = ring.domain.to_sympy(ring.domain.quo(lead, other_lead))
                options.append(factor * other)
            else:
                seen[key] = (target, lead)
            cheapest = min(options, key=_cost)
            if _cost(cheapest) < current:
                expr = cheapest
            assignments.append((target, expr))
        candidate = Program(program.inputs, tuple(assignments), program.outputs)
        if result is None or _cost(candidate.prune()) < _cost(result.prune()):
            result = candidate
    return result, sum_angles


# ============================================================ closed forms
def closed_form_program(inputs: Mapping, outputs: Mapping, robot: RobotSpec | None = None, *,
                        linear_in: Iterable[sp.Symbol] = (), angle_sums: str = ANGLE_SUMS,
                        backends: Iterable[str] = CSE_BACKENDS, cse: bool = True,
                        max_terms: int | None = None, stats: dict | None = None) -> Program:
    """Expanded closed form, reduced by the trigonometric identities, in Horner form, CSE'd.

    Parameters
    ----------
    inputs : mapping of str to symbols
    outputs : mapping of str to matrix
        Polynomials in sines and cosines of the inputs (as the methods give them).
    robot : RobotSpec, optional
        For the parallel axes whose angle sums are used.
    linear_in : iterable of sympy.Symbol
        Symbols every output is linear in (the joint rates for C): each entry is
        written ``Σ_i qd_i · (Horner form of its coefficient)``, which lets CSE
        share the coefficients (the Christoffel symbols) between entries.
    angle_sums : {"cheapest", "calls", "products", "none"}
    backends : iterable of str
        CSE backends to try (see :func:`symdyn.simplify.cse_program`).
    cse : bool
        False gives the per-entry Horner forms without CSE (the "simplified" count).
    max_terms : int, optional
        Give up (:class:`TooLarge`, a ValueError) as soon as the expanded
        polynomials hold more terms than this: expanding a generic arm's
        matrices costs far more than it saves.
    stats : dict, optional
        Receives ``"terms"``: how many terms the expanded outputs hold.

    Returns
    -------
    Program
        The cheapest of the variants tried (both Pythagorean orders, with and
        without angle sums).

    Raises
    ------
    ValueError
        If the outputs are not polynomial in the sines, cosines and inputs.
    """
    # the sines and cosines are named, not substituted: to_poly maps them to generators
    raw = Program(inputs, (), outputs)
    pairs, atoms = trig_names(raw)
    prepared = Program(inputs, pairs, raw.outputs if not pairs else
                       {n: sp.zeros(*m.shape) for n, m in raw.outputs.items()})
    entries = [e for m in raw.outputs.values() for e in m]
    linear_in = list(linear_in)
    best = None
    use_sums = angle_sums != "none" and robot is not None
    singles, sum_angles, new = _trig_angles(prepared, robot, use_sums)
    trig_assignments = tuple(prepared.assignments) + tuple(new)
    others = list(prepared.input_symbols)
    # one conversion (the expensive step), reduced by c² + s² = 1 as it goes
    base, base_polys = _make_ring(singles, [], others, "c", entries, max_terms=max_terms,
                                  atoms=atoms)
    if stats is not None:
        stats["terms"] = sum(len(p) for p in base_polys)
    variants = [(s, p) for s in ([True, False] if sum_angles else [False]) for p in ("c", "s")]
    for sums, pythagoras in variants:
        ring = TrigRing(singles, sum_angles if sums else [], others, pythagoras, base.domain,
                        base.constants)
        reduced = [ring.reduce(ring.from_poly(p, base)) for p in base_polys]
        forms = [ring.restore(ring.horner(p, linear_in)) for p in reduced]
        rebuilt, k = {}, 0
        for name, m in prepared.outputs.items():
            rebuilt[name] = sp.ImmutableMatrix(m.rows, m.cols, forms[k:k + m.rows * m.cols])
            k += m.rows * m.cols
        horner = Program(prepared.inputs, trig_assignments, rebuilt)
        if cse:
            trials = []
            for backend in backends:
                try:
                    trials.append(cse_program(horner.prune(), backend=backend, trig=False))
                except ProgramError:
                    continue
            candidates = trials or [horner]
        else:
            candidates = [horner]
        for candidate in candidates:
            if candidate is not horner:    # CSE pruned the unused sines and cosines
                candidate = Program(candidate.inputs, trig_assignments + tuple(
                    a for a in candidate.assignments if a not in trig_assignments),
                    candidate.outputs)
            for option in _finish_options(angle_sums):
                finished = _finish_trig(candidate, sum_angles, option)
                if best is None or _cost(finished) < _cost(best):
                    best = finished
    return best


# ============================================================ routes
@dataclass(frozen=True)
class Route:
    """One way of computing one output, with its Program and operation count.

    Attributes
    ----------
    output : str
        ``"M"``, ``"C"``, ``"G"``, ``"F"`` or ``"tau"``.
    name : str
        The route, e.g. ``"newton_euler_program"``, ``"closed_form:lagrange"``,
        ``"cse:kane"``.
    program : Program or None
        None when the route does not apply (see *note*).
    ops : OpCount or None
    seconds : float
        Time to build the route.
    note : str
    """

    output: str
    name: str
    program: Program | None
    ops: OpCount | None
    seconds: float
    note: str = ""

    @property
    def method(self) -> str:
        """The formulation behind the route (``newton_euler`` for the NE programs)."""
        if self.name.startswith("newton_euler"):
            return "newton_euler"
        if ":" in self.name:
            return self.name.split(":", 1)[1]
        return self.name


def _timed(output: str, name: str, build) -> Route:
    start = time.perf_counter()
    try:
        program = build()
    except (ValueError, ProgramError) as exc:
        return Route(output, name, None, None, time.perf_counter() - start, str(exc))
    seconds = time.perf_counter() - start
    return Route(output, name, program, count_ops(program), seconds)


def tau_program(robot: RobotSpec, *, motor: bool = True, friction: bool = True,
                angle_sums: str = ANGLE_SUMS, **options) -> Program:
    """Inverse dynamics by the customised Newton–Euler recursion, polished.

    Parameters
    ----------
    robot : RobotSpec
    motor, friction : bool
        Include armature inertia and friction (as the emitted ``tau`` does).
    angle_sums : {"cheapest", "calls", "products", "none"}
        See :func:`polish_program`.
    **options
        Passed to :func:`symdyn.methods.newton_euler_program.inverse_dynamics_program`
        (``velocity``, ``acceleration``, ``gravity``, ``qdd``, ``output``).

    Returns
    -------
    Program

    Examples
    --------
    >>> from symdyn.opcount import count_ops
    >>> count_ops(tau_program(load_robot("twolink"))).div
    0
    """
    from .methods.newton_euler_program import inverse_dynamics_program
    program = inverse_dynamics_program(robot, motor=motor, friction=friction, **options)
    program = Program(program.inputs, program.assignments,
                      {k: m.applyfunc(fold_piecewise_constants)
                       for k, m in program.outputs.items()})
    program = polish_program(program, robot, angle_sums=angle_sums)
    return _inline_atoms(program_cse(program)).prune()


def _mass_matrix_passes(robot: RobotSpec, angle_sums: str) -> Program:
    """M column by column from unit-acceleration Newton–Euler passes (lower triangle)."""
    n = robot.n
    columns = {}
    for j in range(n):
        unit = [sp.Integer(1) if k == j else sp.Integer(0) for k in range(n)]
        columns[f"M{j}"] = tau_program(robot, friction=False, velocity=False, gravity=False,
                                       qdd=unit, output=f"M{j}", angle_sums=angle_sums)
    merged = merge_programs(columns)
    entries = [[None] * n for _ in range(n)]
    for j in range(n):
        column = merged.outputs[f"M{j}"]
        for k in range(j, n):
            entries[k][j] = entries[j][k] = column[k]
    return Program(merged.inputs, merged.assignments, {"M": sp.Matrix(entries)}).prune()


def _as_dynamics_dict(dynamics) -> dict[str, Dynamics]:
    if dynamics is None:
        return {}
    if isinstance(dynamics, Dynamics):
        return {dynamics.method: dynamics}
    return dict(dynamics)


def _matrix_of(dyn: Dynamics, output: str) -> sp.Matrix:
    return dyn.terms()[output]


def route_candidates(robot: RobotSpec | str, dynamics=None, *,
                     outputs: Iterable[str] = OUTPUTS, angle_sums: str = ANGLE_SUMS,
                     passes: bool = False, cse_routes: bool = True,
                     cse_backends: Iterable[str] = CSE_BACKENDS, prune: bool = True
                     ) -> dict[str, list[Route]]:
    """Every route tried for each output, with its Program, count and time.

    Parameters
    ----------
    robot : RobotSpec or str
    dynamics : Dynamics or mapping of method to Dynamics, optional
        Derivations to build the routes from: a plain-CSE route per derivation,
        and one closed form (from Lagrange's if given, else Newton–Euler's; it
        does not depend on the method, the normal form modulo ``c² + s² = 1``
        being unique). By default the robot is derived by the (symbolic)
        Newton–Euler method, the fastest and most robust derivation.
    outputs : iterable of str
        Any of ``M, C, G, F, tau`` and ``h`` (the bias ``C·qd + G + F``).
    angle_sums : {"cheapest", "calls", "products", "none"}
    passes : bool
        Also build M from n unit-acceleration Newton–Euler passes (for the report).
    cse_routes : bool
        Include plain CSE of each method's matrices.
    cse_backends : iterable of str
        Backends of the plain CSE routes.
    prune : bool
        Skip the routes that cannot win by the two cost rules below (False builds
        everything, for measuring the rules): sympy's CSE of a matrix whose
        symengine CSE costs more than :data:`SYMPY_CSE_MARGIN` times the best
        route built so far, and the closed form of ``C`` when that of ``M`` went
        over its budget (:data:`CLOSED_FORM_TERMS_PER_OP`): C's expansion holds
        the derivatives of M's expanded entries by every joint angle (its
        Christoffel symbols), so it is larger still.

    Returns
    -------
    dict of str to list of Route
        Per output, the routes in the order tried; the cheapest is chosen by
        :func:`route_programs`.
    """
    from .methods import derive
    from .model import friction_vector

    robot = load_robot(robot)
    models = _as_dynamics_dict(dynamics)
    if not models:
        models = {"newton_euler": derive(robot, "newton_euler")}
    # The closed form does not depend on the method (the normal form is unique), so it
    # is built once, from the derivation that converts fastest: Lagrange's matrices are
    # expanded polynomials already.
    closed_from = next(((m, models[m]) for m in ("lagrange", "newton_euler", "kane")
                        if m in models), next(iter(models.items())))
    inputs = _inputs_of(robot)
    qd = list(joint_symbols(robot.n)[1])
    result: dict[str, list[Route]] = {}
    too_large: dict[str, str] = {}       # outputs whose closed form went over budget
    expanded: dict[str, int] = {}        # terms of the closed forms built
    for output in outputs:
        routes: list[Route] = []
        if output == "tau":
            routes.append(_timed(output, "newton_euler_program",
                                 lambda: tau_program(robot, angle_sums=angle_sums)))
        if output == "h":
            routes.append(_timed(output, "newton_euler_program", lambda: tau_program(
                robot, acceleration=False, output="h", angle_sums=angle_sums)))
        if output == "G":
            routes.append(_timed(output, "newton_euler_program", lambda: tau_program(
                robot, velocity=False, acceleration=False, motor=False, friction=False,
                output="G", angle_sums=angle_sums)))
        if output == "M" and passes:
            routes.append(_timed(output, "newton_euler_passes",
                                 lambda: _mass_matrix_passes(robot, angle_sums)))
        if output == "F":
            friction = friction_vector(robot, sp.Matrix(qd)).applyfunc(fold_piecewise_constants)
            routes.append(_timed(output, "cse:model", lambda: cse_program(
                inputs, {"F": friction}, backend="sympy")))
        cse_list: list[Route] = []
        if output in ("M", "C", "G", "tau") and cse_routes:
            cse_list = _cse_routes(output, models, inputs, tuple(cse_backends), angle_sums,
                                   routes, margin=SYMPY_CSE_MARGIN if prune else None)
        if output in ("M", "C", "G"):
            method, dyn = closed_from
            name = f"closed_form:{method}"
            budget = closed_form_budget(routes + cse_list)
            # C holds the derivatives of M's entries by every joint angle (its Christoffel
            # symbols): measured, its expansion holds about n times M's terms (4.7 × on the
            # Puma 560, 6.5 × on the iiwa14)
            predicted = robot.n * expanded["M"] if "M" in expanded else None
            if prune and output == "C" and "M" in too_large:
                routes.append(Route(output, name, None, None, 0.0,
                                    "not built: the closed form of M went over its budget ("
                                    + too_large["M"] + ")"))
            elif prune and output == "C" and predicted is not None and budget is not None \
                    and CLOSED_FORM_MIN_TERMS < budget < predicted:     # small: always try
                routes.append(Route(output, name, None, None, 0.0,
                                    f"not built: predicted to expand to about {predicted} "
                                    f"terms ({robot.n} × M's {expanded['M']}), over its "
                                    f"budget of {budget}"))
            else:
                matrix = _matrix_of(dyn, output)

                def closed(m=matrix, budget=budget):
                    stats: dict = {}
                    try:
                        program = closed_form_program(
                            inputs, {output: m}, robot, linear_in=qd if output == "C" else (),
                            angle_sums=angle_sums, max_terms=budget, stats=stats)
                    except TooLarge as exc:
                        too_large[output] = str(exc)
                        raise
                    expanded[output] = stats["terms"]
                    return program
                routes.append(_timed(output, name, closed))
        result[output] = routes + cse_list
    return result


#: The closed form is abandoned once its expansion holds more terms than this many
#: times the operations of the cheapest route already built. Measured: on the Puma 560
#: the expansions hold 258 (M), 1,210 (C) and 24 (G) terms and win (192, 712, 19
#: operations against CSE's larger counts); on a generic 4-joint arm they hold
#: 2,477 and 4,393 terms and lose (1,538 and 2,251 operations against 565 and 1,115
#: for CSE of the nested Lagrange form) after 27 s and 63 s. The Franka Panda's M
#: expands to 5,413 terms and wins with 1,358 operations (661/697) against 2,212 for the
#: best CSE (1,243/969): 2 would have abandoned it, 3 keeps it.
CLOSED_FORM_TERMS_PER_OP = 3
#: ... and never below this many terms (small robots: always try).
CLOSED_FORM_MIN_TERMS = 2000


#: Above this many distinct subexpressions only symengine's CSE is tried: sympy's
#: (tree_cse and its rebuild) is superlinear on the nested forms of generic arms
#: (minutes on a generic 5-joint arm, where symengine takes a second).
SYMPY_CSE_NODES = 20_000


def cse_backends_for(matrix, backends: Iterable[str] = CSE_BACKENDS) -> tuple[str, ...]:
    """The CSE backends worth trying on *matrix*, by the size of its shared form."""
    backends = tuple(backends)
    if "symengine" not in backends:
        return backends
    nodes: set = set()
    stack = [sp.sympify(e) for e in matrix]
    while stack and len(nodes) <= SYMPY_CSE_NODES:
        node = stack.pop()
        if node in nodes:
            continue
        nodes.add(node)
        stack.extend(node.args)
    return ("symengine",) if len(nodes) > SYMPY_CSE_NODES else backends


def closed_form_budget(routes: Iterable[Route]) -> int | None:
    """Most terms the closed form may expand to, from the cheapest of *routes*."""
    totals = [r.ops.total for r in routes if r.ops is not None]
    if not totals:
        return None
    return max(CLOSED_FORM_MIN_TERMS, CLOSED_FORM_TERMS_PER_OP * min(totals))


#: sympy's CSE (the slower backend) is run on a method's matrix only when symengine's
#: result costs at most this many times the cheapest route already built for that
#: output (symengine's CSE of every method included). Measured by
#: ``benchmarks/routes.py --backends`` on the bundled robots up to six joints (M, C, G,
#: tau of all three methods, 168 pairs): sympy's result was never below 0.822 times
#: symengine's (polar's Lagrange C, 74 against 90; 0.92–0.99 on the larger arms; on
#: the Panda's Lagrange C and tau sympy's is the larger), so a symengine result
#: above 1/0.822 = 1.22 times the best cannot lead to the winner; 1.25 keeps a margin.
SYMPY_CSE_MARGIN = 1.25


def _cse_routes(output: str, models: Mapping[str, Dynamics], inputs, backends: tuple,
                angle_sums: str, built: list[Route], margin: float | None = SYMPY_CSE_MARGIN
                ) -> list[Route]:
    """The plain-CSE route of each derivation of *output*.

    symengine's CSE runs first on every method's matrix; the other backends run
    on a matrix only when that result costs at most *margin* times the cheapest of
    *built* and of those results (*margin* None: always). A cost rule, so the choice
    is deterministic. Per method the cheapest backend is kept (ties: the earlier of
    *backends*).
    """
    first = ("symengine",) if "symengine" in backends else ()
    staged = []
    for method, dyn in models.items():
        start = time.perf_counter()
        name = f"cse:{method}"
        try:
            matrix = _matrix_of(dyn, output)
            chosen = cse_backends_for(matrix, backends)
            runs = iter_cse_trials(inputs, {output: matrix},
                                   backends=[b for b in first if b in chosen]
                                   + [b for b in chosen if b not in first])
            trials = [next(runs)] if first and first[0] in chosen else list(runs)
            usable = [t for t in trials if t.program is not None]
            if first and not usable:
                trials += list(runs)       # symengine could not take it: the others must
            staged.append([method, name, chosen, runs, trials, start, None])
        except (ValueError, ProgramError) as exc:
            staged.append([method, name, (), None, [], start, str(exc)])
        staged[-1][5] = time.perf_counter() - start

    def finished(trials, chosen):
        usable = [t for t in trials if t.program is not None]
        if not usable:
            raise ProgramError("no CSE backend could take the expressions")
        best = min(usable, key=lambda t: (_cost(t.program), chosen.index(t.backend)))
        return _finish_trig(best.program, (), angle_sums)

    provisional, done = {}, {}
    for method, name, chosen, runs, trials, seconds, error in staged:
        if error is None and any(t.program is not None for t in trials):
            done[method] = finished(trials, chosen)
            provisional[method] = _cost(done[method])
    costs = [weighted_cost(r.ops) for r in built if r.ops is not None] + \
        list(provisional.values())
    bound = margin * min(costs) if costs and margin is not None else None
    routes = []
    for method, name, chosen, runs, trials, seconds, error in staged:
        if error is not None:
            routes.append(Route(output, name, None, None, seconds, error))
            continue
        start = time.perf_counter()
        try:
            program = done.get(method)
            if len(trials) < len(chosen) and (method not in provisional or bound is None
                                              or provisional[method] <= bound):
                trials += list(runs)
                program = finished(trials, chosen)
            elif program is None:
                program = finished(trials, chosen)
        except (ValueError, ProgramError) as exc:
            routes.append(Route(output, name, None, None,
                                seconds + time.perf_counter() - start, str(exc)))
            continue
        skipped = [b for b in chosen if b not in {t.backend for t in trials}]
        note = (f"{', '.join(skipped)} CSE not tried: symengine's costs more than "
                f"{margin} times the best route") if skipped else ""
        routes.append(Route(output, name, program, count_ops(program),
                            seconds + time.perf_counter() - start, note))
    return routes


def _best_cse(inputs, outputs, backends=CSE_BACKENDS) -> Program:
    best = None
    for backend in backends:
        try:
            program = cse_program(inputs, outputs, backend=backend)
        except ProgramError:
            continue
        if best is None or _cost(program) < _cost(best):
            best = program
    if best is None:
        raise ProgramError("no CSE backend could take the expressions")
    return best


def cheapest_route(routes: list[Route]) -> Route:
    """The usable route of least :func:`~symdyn.trigcost.weighted_cost` (ties: the earlier).

    Raises
    ------
    ProgramError
        When no route computes the output.
    """
    usable = [r for r in routes if r.program is not None]
    if not usable:
        notes = "; ".join(f"{r.name}: {r.note}" for r in routes)
        raise ProgramError(f"no route computes {routes[0].output if routes else '?'} ({notes})")
    return min(usable, key=lambda r: (weighted_cost(r.ops), routes.index(r)))


def route_programs(robot: RobotSpec | str, dynamics=None, *,
                   outputs: Iterable[str] = OUTPUTS, angle_sums: str = ANGLE_SUMS
                   ) -> dict[str, Program]:
    """The cheapest Program of each output, each counted on its own.

    Parameters
    ----------
    robot : RobotSpec or str
    dynamics : Dynamics or mapping of method to Dynamics, optional
        See :func:`route_candidates`.
    outputs : iterable of str
    angle_sums : {"cheapest", "calls", "products", "none"}

    Returns
    -------
    dict of str to Program
        One Program per output, with that single output.
    """
    candidates = route_candidates(robot, dynamics, outputs=outputs, angle_sums=angle_sums)
    return {output: cheapest_route(routes).program for output, routes in candidates.items()}


def emission_program(robot: RobotSpec | str, dynamics=None, *,
                     outputs: Iterable[str] = OUTPUTS, angle_sums: str = ANGLE_SUMS,
                     candidates: Mapping[str, list[Route]] | None = None) -> Program:
    """ONE Program computing ``M``, ``C``, ``G``, ``F`` and ``tau``, each by its cheapest route.

    Assignments shared by the routes (the sines and cosines) are kept once;
    ``program.select(name)`` is the pruned program of one output, with exactly
    the operation count of its route.

    Parameters
    ----------
    robot : RobotSpec or str
    dynamics : Dynamics or mapping of method to Dynamics, optional
        See :func:`route_candidates`.
    outputs : iterable of str
        Default ``M, C, G, F, tau``; ``h`` (the bias) may be added.
    angle_sums : {"cheapest", "calls", "products", "none"}
    candidates : mapping of str to list of Route, optional
        Routes already built by :func:`route_candidates` (not built again).

    Returns
    -------
    Program
        Inputs ``q, qd, qdd`` (and ``params``); outputs in the order asked.

    Examples
    --------
    >>> program = emission_program("twolink")
    >>> [name for name in program.outputs]
    ['M', 'C', 'G', 'F', 'tau']
    """
    robot = load_robot(robot)
    outputs = tuple(outputs)
    if candidates is None:
        programs = route_programs(robot, dynamics, outputs=outputs, angle_sums=angle_sums)
    else:
        programs = {name: cheapest_route(candidates[name]).program for name in outputs}
    merged = merge_programs({name: programs[name] for name in outputs})
    return Program(_inputs_of(robot), merged.assignments,
                   {name: merged.outputs[name] for name in outputs})


# ============================================================ linear solve cost
def solve_cost(n: int, method: str = "ldlt") -> OpCount:
    """Operations of solving ``M x = b`` for a dense symmetric positive definite n×n M.

    Counted by building the factorisation and the two triangular solves as a
    Program over symbols and calling :func:`symdyn.opcount.count_ops` on it.

    Parameters
    ----------
    n : int
    method : {"ldlt", "cholesky"}
        ``M = L D Lᵀ`` (no square roots) or ``M = L Lᵀ`` (n square roots).

    Examples
    --------
    >>> print(solve_cost(2))
    7 mul, 3 add, 2 div
    """
    m = [[sp.Symbol(f"m{i}_{j}") for j in range(n)] for i in range(n)]
    b = [sp.Symbol(f"b{i}") for i in range(n)]
    assignments = []
    count = [0]

    def name(expr):
        symbol = sp.Symbol(f"t{count[0]}")
        count[0] += 1
        assignments.append((symbol, expr))
        return symbol

    L = [[None] * n for _ in range(n)]
    inv = [None] * n
    if method == "ldlt":
        d = [None] * n
        for j in range(n):
            w = [name(L[j][k] * d[k]) for k in range(j)]        # L_jk d_k
            d[j] = name(m[j][j] - sum(w[k] * L[j][k] for k in range(j)))
            inv[j] = name(1 / d[j])
            for i in range(j + 1, n):
                L[i][j] = name((m[i][j] - sum(L[i][k] * w[k] for k in range(j))) * inv[j])
        y = [None] * n
        for i in range(n):
            y[i] = name(b[i] - sum(L[i][k] * y[k] for k in range(i)))
        z = [name(y[i] * inv[i]) for i in range(n)]
        x = [None] * n
        for i in reversed(range(n)):
            x[i] = name(z[i] - sum(L[k][i] * x[k] for k in range(i + 1, n)))
    elif method == "cholesky":
        for j in range(n):
            diagonal = name(sp.sqrt(m[j][j] - sum(L[j][k] ** 2 for k in range(j))))
            inv[j] = name(1 / diagonal)
            for i in range(j + 1, n):
                L[i][j] = name((m[i][j] - sum(L[i][k] * L[j][k] for k in range(j))) * inv[j])
        y = [None] * n
        for i in range(n):
            y[i] = name((b[i] - sum(L[i][k] * y[k] for k in range(i))) * inv[i])
        x = [None] * n
        for i in reversed(range(n)):
            x[i] = name((y[i] - sum(L[k][i] * x[k] for k in range(i + 1, n))) * inv[i])
    else:
        raise ValueError(f"unknown method {method!r}; choose 'ldlt' or 'cholesky'")
    inputs = {"M": tuple(s for row in m for s in row), "b": tuple(b)}
    program = Program(inputs, tuple(assignments), {"x": sp.Matrix(x)})
    return count_ops(program)
