"""Exact rewrites of a Program: closed forms, polishing, CSE, merging.

The building blocks of the route choice (:mod:`symdyn.routes`):

:func:`closed_form_program`
    a matrix expanded into a polynomial in the sines and cosines, reduced
    modulo ``c² + s² = 1`` and the angle-sum identities of parallel consecutive
    axes (``c2 c3 = c23 + s2 s3``, ``s2 c3 = s23 − c2 s3``; :class:`symdyn.trigring.TrigRing`),
    written in greedy Horner form and then CSE'd;
:func:`polish_program`
    the same expansion applied to the small temporaries of a Program (the
    customised Newton–Euler recursion), where it pays;
:func:`program_cse`, :func:`merge_programs`
    common-subexpression elimination of a Program, and several Programs as one.

Everything here is exact: every rewrite is an identity of the mathematics, and
the test suite evaluates each route against the derivations of all three
methods at random states.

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
from sympy import default_sort_key
from sympy.polys.domains import QQ
from sympy.polys.polyerrors import CoercionFailed

from .model import joint_symbols
from .opcount import count_ops
from .program import Program, ProgramError, substitute
from .simplify import cse_program, trig_names
from .spec import RobotSpec
from .trigcost import weighted_cost
from .trigring import TooLarge, TrigRing, _constant_atoms, _fresh, _make_ring, _trig_angles

__all__ = ["closed_form_program", "expand_outputs", "christoffel_expansion", "Expansion",
           "normal_forms", "polish_program", "merge_programs", "program_cse",
           "fold_piecewise_constants", "TooLarge", "CSE_BACKENDS", "ANGLE_SUMS"]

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
    expansion = expand_outputs(inputs, outputs, robot, angle_sums=angle_sums,
                               max_terms=max_terms)
    if stats is not None:
        stats["terms"] = expansion.terms
    return expansion.closed_form(linear_in=linear_in, backends=backends, cse=cse)


@dataclass(frozen=True)
class Expansion:
    """Matrices expanded into polynomials of one :class:`~symdyn.trigring.TrigRing`.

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
                    backends: Iterable[str] = CSE_BACKENDS, cse: bool = True,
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
        best = None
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
                for option in _finish_options(self.angle_sums):
                    finished = _finish_trig(candidate, sum_angles, option)
                    if best is None or _cost(finished) < _cost(best):
                        best = finished
        if cache is not None:
            cache[key] = best
        return best


def expand_outputs(inputs: Mapping, outputs: Mapping, robot: RobotSpec | None = None, *,
                   angle_sums: str = ANGLE_SUMS, max_terms: int | None = None) -> Expansion:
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
        :class:`~symdyn.trigring.TooLarge` as soon as the polynomials hold more terms.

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
    singles, sum_angles, new = _trig_angles(prepared, robot, use_sums)
    base, base_polys = _make_ring(singles, [], list(prepared.input_symbols), "c", entries,
                                  max_terms=max_terms, atoms=atoms)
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
        derivative this does not know; :class:`~symdyn.trigring.TooLarge` when C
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

    The same expressions as :func:`symdyn.simplify.pythagoras_normal_form` (the normal
    form is unique), computed in the polynomial ring with one memo of the shared
    subexpressions: the Puma 560's Lagrange M takes 0.2 s instead of 48 s. Falls back
    to :func:`~symdyn.simplify.pythagoras_normal_form` for what is not polynomial in
    the sines, cosines and inputs.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> normal_forms([sp.sin(x)**2 * (1 + sp.cos(x)) + sp.cos(x)**3], {"q": (x,)})
    [sin(x)**2 + cos(x)]
    """
    from .simplify import pythagoras_normal_form

    entries = [sp.sympify(e) for e in entries]
    try:
        expansion = expand_outputs(inputs, {"E": sp.Matrix(len(entries), 1, entries)}, robot,
                                   angle_sums="none")
    except ValueError:
        return [pythagoras_normal_form(e) for e in entries]
    ring = expansion.ring
    trig = dict(expansion.trig_assignments)
    return [ring.restore(ring.to_expr(p)).xreplace(trig) for p in expansion.polys["E"]]
