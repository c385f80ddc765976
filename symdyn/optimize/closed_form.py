"""Closed forms: matrices expanded in the sines and cosines, reduced, in Horner form.

:func:`expand_outputs` expands matrices into polynomials of one
:class:`~symdyn.optimize.trigring.TrigRing` (reduced by ``c² + s² = 1`` as it goes; the
expensive step), :meth:`Expansion.closed_form` turns them into the cheapest
Program (both Pythagorean orders, with and without the angle sums of parallel
axes, Horner form, CSE), :func:`christoffel_expansion` adds C from M's expansion
by differentiating it in the ring, and :func:`closed_form_program` is the whole
route ``closed_form:<method>`` of :mod:`symdyn.optimize.routes`. :func:`normal_forms` gives
the expanded entries as expressions, for reading (``symdyn show``).

Examples
--------
>>> import symdyn
>>> from symdyn.program.opcount import count_ops
>>> dyn = symdyn.derive("twolink")
>>> inputs = {"q": tuple(dyn.q), "params": tuple(dyn.params)}
>>> program = closed_form_program(inputs, {"G": dyn.G}, symdyn.load_robot("twolink"))
>>> count_ops(program).mul <= count_ops(dyn.G).mul
True
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Iterable, Mapping

import sympy as sp

from symdyn.optimize.rewrites import ANGLE_SUMS, ROUTE_CSE_BACKENDS, finish_options, finish_trig
from symdyn.optimize.trigring import TooLarge, TrigRing, make_ring, trig_angles
from symdyn.program.cost import program_cost
from symdyn.program.cse import cse_program
from symdyn.program.form import Program
from symdyn.program.nodes import ProgramError
from symdyn.program.trig_names import trig_names
from symdyn.robot.spec import RobotSpec

__all__ = ["closed_form_program", "expand_outputs", "christoffel_expansion", "Expansion",
           "normal_forms"]


def closed_form_program(inputs: Mapping, outputs: Mapping, robot: RobotSpec | None = None, *,
                        linear_in: Iterable[sp.Symbol] = (), angle_sums: str = ANGLE_SUMS,
                        backends: Iterable[str] = ROUTE_CSE_BACKENDS, cse: bool = True,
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
        CSE backends to try (see :func:`symdyn.program.cse.cse_program`).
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
    expansion = expand_outputs(inputs, outputs, robot, angle_sums=angle_sums,
                               max_terms=max_terms)
    if stats is not None:
        stats["terms"] = expansion.terms
    return expansion.closed_form(linear_in=linear_in, backends=backends, cse=cse)


@dataclass(frozen=True)
class Expansion:
    """Matrices expanded into polynomials of one :class:`~symdyn.optimize.trigring.TrigRing`.

    The expansion is the expensive step of a closed form (:func:`expand_outputs`);
    :meth:`closed_form` turns polynomials of its ring into the cheapest Program.
    ``polys`` maps each output name to the polynomials of its entries (row-major),
    ``shapes`` to its shape.
    """

    inputs: Mapping
    ring: TrigRing
    polys: Mapping[str, tuple]
    shapes: Mapping[str, tuple[int, int]]
    singles: tuple
    sum_angles: tuple
    trig_assignments: tuple
    angle_sums: str

    @property
    def terms(self) -> int:
        """How many terms the expanded outputs hold."""
        return sum(len(p) for polys in self.polys.values() for p in polys)

    def generator(self, symbol: sp.Symbol):
        """The ring's generator for *symbol* (an input, a sine or a cosine)."""
        return self.ring.ring.gens[self.ring.index[symbol]]

    def with_output(self, name: str, polys, shape: tuple[int, int]) -> "Expansion":
        """This expansion with one more output, given by polynomials of its ring."""
        return replace(self, polys={**self.polys, name: tuple(polys)},
                       shapes={**self.shapes, name: shape})

    def closed_form(self, names: Iterable[str] | None = None, *,
                    linear_in: Iterable[sp.Symbol] = (),
                    backends: Iterable[str] = ROUTE_CSE_BACKENDS, cse: bool = True,
                    cache: dict | None = None) -> Program:
        """The cheapest closed form of the outputs *names* (default: all).

        Both Pythagorean orders are tried, with and without the angle sums, and
        (with *cse*) every CSE backend; the result is a function of the
        polynomials alone, so *cache* (a dict kept by the caller) may hand back
        the Program of equal polynomials computed before, e.g. for another
        method's matrices whose expansion came out the same.
        """
        names = tuple(self.polys) if names is None else tuple(names)
        linear_in, backends = list(linear_in), tuple(backends)
        # the ring of the generators these polynomials hold: the result depends on
        # them alone (a method whose matrices held cos q1 before it cancelled gives
        # the same closed form as one whose never did)
        full = self.ring
        polys = [p for n in names for p in self.polys[n]]
        held = {full.gens[k] for p in polys for m in p.itermonoms()
                for k, e in enumerate(m) if e}
        singles = [a for a in self.singles if a.cos in held or a.sin in held]
        kept = {a.arg for a in singles}
        sum_angles = []
        for angle in self.sum_angles:
            first, second, _ = angle.parts
            if first.arg in kept and second.arg in kept:
                sum_angles.append(angle)
                kept.add(angle.arg)
        named_constants = set(full.constants.values())
        others = [g for g in full.others if g in held and g not in named_constants]
        base = TrigRing(singles, [], others, "c", full.domain, full.constants)
        polys = [base.from_poly(p, full) for p in polys]
        named = {s for a in singles + sum_angles for s in (a.cos, a.sin)}
        trig_assignments = tuple(a for a in self.trig_assignments if a[0] in named)
        key = None
        if cache is not None:
            key = (names, tuple(self.shapes[n] for n in names), base.gens, base.domain,
                   tuple(base.constants.items()), tuple(sum_angles), tuple(linear_in),
                   backends, cse, self.angle_sums, trig_assignments,
                   tuple(frozenset(p.items()) for p in polys))
            if key in cache:
                return cache[key]
        best, best_cost = None, None
        variants = [(s, p) for s in ([True, False] if sum_angles else [False])
                    for p in ("c", "s")]
        for sums, pythagoras in variants:
            ring = TrigRing(singles, sum_angles if sums else [], others, pythagoras,
                            base.domain, base.constants)
            reduced = [ring.reduce(ring.from_poly(p, base)) for p in polys]
            forms = [ring.restore(ring.horner(p, linear_in)) for p in reduced]
            rebuilt, k = {}, 0
            for name in names:
                rows, cols = self.shapes[name]
                rebuilt[name] = sp.ImmutableMatrix(rows, cols, forms[k:k + rows * cols])
                k += rows * cols
            horner = Program(self.inputs, trig_assignments, rebuilt)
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
                for option in finish_options(self.angle_sums):
                    finished = finish_trig(candidate, sum_angles, option)
                    cost = program_cost(finished)
                    if best is None or cost < best_cost:
                        best, best_cost = finished, cost
        if cache is not None:
            cache[key] = best
        return best


def expand_outputs(inputs: Mapping, outputs: Mapping, robot: RobotSpec | None = None, *,
                   angle_sums: str = ANGLE_SUMS, max_terms: int | None = None,
                   peak: list | None = None) -> Expansion:
    """Expand matrices into polynomials of one ring, reduced by ``c² + s² = 1`` as it goes.

    Parameters
    ----------
    inputs : mapping of str to symbols
    outputs : mapping of str to matrix
        Polynomials in sines and cosines of the inputs (as the methods give them).
    robot : RobotSpec, optional
        For the parallel axes whose angle sums the closed forms may use.
    angle_sums : {"cheapest", "calls", "products", "none"}
    max_terms : int, optional
        :class:`~symdyn.optimize.trigring.TooLarge` as soon as the polynomials hold more terms.
    peak : list, optional
        One element, raised to the largest count tested against *max_terms*
        (see :func:`~symdyn.optimize.trigring.make_ring`).

    Returns
    -------
    Expansion

    Examples
    --------
    >>> import symdyn
    >>> dyn = symdyn.derive("twolink")
    >>> expansion = expand_outputs({"q": tuple(dyn.q), "params": tuple(dyn.params)},
    ...                            {"G": dyn.G}, symdyn.load_robot("twolink"))
    >>> [len(p) for p in expansion.polys["G"]]
    [3, 2]
    """
    # the sines and cosines are named, not substituted: to_poly maps them to generators
    raw = Program(inputs, (), outputs)
    pairs, atoms = trig_names(raw)
    prepared = Program(inputs, pairs, raw.outputs if not pairs else
                       {n: sp.zeros(*m.shape) for n, m in raw.outputs.items()})
    entries = [e for m in raw.outputs.values() for e in m]
    use_sums = angle_sums != "none" and robot is not None
    singles, sum_angles, new = trig_angles(prepared, robot, use_sums)
    base, base_polys = make_ring(singles, [], list(prepared.input_symbols), "c", entries,
                                  max_terms=max_terms, atoms=atoms, peak=peak)
    polys, shapes, k = {}, {}, 0
    for name, m in prepared.outputs.items():
        polys[name] = tuple(base_polys[k:k + m.rows * m.cols])
        shapes[name] = m.shape
        k += m.rows * m.cols
    return Expansion(prepared.inputs, base, polys, shapes, tuple(singles), tuple(sum_angles),
                     tuple(prepared.assignments) + tuple(new), angle_sums)


def christoffel_expansion(expansion: Expansion, q, qd, *, max_terms: int | None = None,
                          name: str = "M") -> Expansion:
    """*expansion* with ``C`` added: the Christoffel symbols of its expanded ``M``.

    ``C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) qd_k``, differentiated
    in the ring (``∂c_k/∂q_k = −s_k``, ``∂s_k/∂q_k = c_k``, ``∂q_k/∂q_k = 1`` for a
    prismatic joint) and reduced. This is Lagrange's C, and every method's (each
    gives ``C = ½ ∂(C·qd)/∂qd``, which the symmetry of the Christoffel symbols in
    their last two indices makes the same matrix); as the reduced polynomial is
    unique, it equals the expansion of the derived C, for a fraction of the time
    (the Franka Panda: 1.5 s, where expanding Lagrange's C took minutes).

    Raises
    ------
    ValueError
        If an angle of the ring is not one joint's (``q_i + constant``), whose
        derivative this does not know; :class:`~symdyn.optimize.trigring.TooLarge` when C
        holds more than *max_terms* terms.

    Examples
    --------
    >>> import symdyn
    >>> dyn = symdyn.derive("twolink")
    >>> inputs = {"q": tuple(dyn.q), "qd": tuple(dyn.qd), "params": tuple(dyn.params)}
    >>> robot = symdyn.load_robot("twolink")
    >>> ex = christoffel_expansion(expand_outputs(inputs, {"M": dyn.M}, robot), dyn.q, dyn.qd)
    >>> trig = {s: f(a.arg) for a in ex.singles for s, f in ((a.cos, sp.cos), (a.sin, sp.sin))}
    >>> sp.simplify(ex.ring.to_expr(ex.polys["C"][0]).xreplace(trig) - dyn.C[0, 0])
    0
    """
    ring = expansion.ring
    gens = ring.ring.gens
    n = len(q)
    if any(not a.joints and a.arg.free_symbols & set(q) for a in expansion.singles):
        raise ValueError("an angle of several joints: its derivative is not written here")
    by_joint = {a.joints[0]: a for a in expansion.singles if len(a.joints) == 1}
    m = expansion.polys[name]

    def derivative(poly, k):
        out = ring.ring.zero
        angle = by_joint.get(k)
        if angle is not None:
            cos, sin = (gens[ring.index[s]] for s in (angle.cos, angle.sin))
            out += poly.diff(cos) * -sin + poly.diff(sin) * cos
        if q[k] in ring.index:
            out += poly.diff(gens[ring.index[q[k]]])
        return ring.reduce(out)

    dm = [[[None] * n for _ in range(n)] for _ in range(n)]     # dm[k][i][j] = ∂M_ij/∂q_k
    for k in range(n):
        for i in range(n):
            for j in range(i, n):
                dm[k][i][j] = dm[k][j][i] = derivative(m[i * n + j], k)
    half = ring.domain.convert(sp.Rational(1, 2))
    rates = [gens[ring.index[r]] for r in qd]
    c, total = [], 0
    for i in range(n):
        for j in range(n):
            entry = ring.ring.zero
            for k in range(n):
                entry += (dm[k][i][j] + dm[j][i][k] - dm[i][j][k]) * rates[k]
            c.append(ring.reduce(entry * half))
            total += len(c[-1])
            if max_terms is not None and total > max_terms:
                raise TooLarge(f"the expanded form exceeds {max_terms} terms")
    return expansion.with_output("C", c, (n, n))


def normal_forms(entries, inputs: Mapping, robot: RobotSpec | None = None) -> list[sp.Expr]:
    """Each expression of *entries* expanded, with ``cos² = 1 − sin²`` applied throughout.

    The same expressions as :func:`pythagoras_normal_form` (the normal
    form is unique), computed in the polynomial ring with one memo of the shared
    subexpressions: the Puma 560's Lagrange M takes 0.2 s instead of 48 s. Falls back
    to :func:`pythagoras_normal_form` for what is not polynomial in
    the sines, cosines and inputs.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> normal_forms([sp.sin(x)**2 * (1 + sp.cos(x)) + sp.cos(x)**3], {"q": (x,)})
    [sin(x)**2 + cos(x)]
    """

    entries = [sp.sympify(e) for e in entries]
    try:
        expansion = expand_outputs(inputs, {"E": sp.Matrix(len(entries), 1, entries)}, robot,
                                   angle_sums="none")
    except ValueError:
        return [pythagoras_normal_form(e) for e in entries]
    ring = expansion.ring
    trig = dict(expansion.trig_assignments)
    return [ring.restore(ring.to_expr(p)).xreplace(trig) for p in expansion.polys["E"]]


def pythagoras_normal_form(expr: sp.Expr) -> sp.Expr:
    """Expanded *expr* with every ``cos(x)**k`` (k ≥ 2) rewritten by ``cos² = 1 − sin²``.

    The normal form modulo ``cos² + sin² − 1`` (unique: the rule is a Gröbner basis),
    for reading a nested derivation as a textbook expression.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> pythagoras_normal_form(sp.sin(x)**2 * (1 + sp.cos(x)) + sp.cos(x)**3)
    sin(x)**2 + cos(x)
    """
    def rule(node):
        k = int(node.exp)
        return sp.cos(node.base.args[0]) ** (k % 2) * (1 - sp.sin(node.base.args[0]) ** 2) ** (k // 2)

    expanded = sp.expand(expr)
    is_cos_power = lambda node: (node.is_Pow and isinstance(node.base, sp.cos)
                                 and node.exp.is_Integer and node.exp >= 2)
    while expanded.has(sp.cos) and any(is_cos_power(a) for a in expanded.atoms(sp.Pow)):
        expanded = sp.expand(expanded.replace(is_cos_power, rule))
    return expanded
