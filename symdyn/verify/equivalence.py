"""Cross-method checks: the three formulations must give the same equations of motion.

:func:`check_equivalence` derives a robot by every method and compares M, C·qd,
G and tau at seeded random states in high precision (mpmath, 30+ digits). For
robots with at most three joints it also proves symbolically that the
differences vanish: every entry of every method is reduced to its polynomial
normal form (:mod:`symdyn.verify.proof`; offsets, constant twists and free parameters
included) and the forms are compared; a comparison without a proof carries the
reason it was not attempted. Per method it checks the structural properties: M
symmetric and positive definite — or only semi-definite, when links carry no
inertia, which is reported but is no disagreement — and Ṁ − 2C skew-symmetric.
Given the emitted derivative Programs (``derivatives``), it compares them with every
method's symbolic derivatives at the same states (:mod:`symdyn.verify.derivatives`).
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping, Sequence

import mpmath
import sympy as sp

from symdyn.dynamics.result import METHODS, Dynamics
from symdyn.methods import derive
from symdyn.program.conversion import to_symengine
from symdyn.program.symengine_calculus import symengine_jacobian
from symdyn.program.form import Program
from symdyn.robot.inertia import RELATIVE_TOLERANCE
from symdyn.robot.loader import load_robot
from symdyn.robot.spec import RobotSpec
from symdyn.parallel import DecodedOnAccess, available_jobs, deferred, run_tasks
from symdyn.verify.derivatives import (
    DERIVATIVE_STATES,
    DERIVATIVE_STEPS,
    DerivativeComparison,
    compare_derivatives,
    jacobian_values,
)
from symdyn.verify.high_precision import HighPrecisionEvaluator
from symdyn.verify.proof import GiveUp, Prover, attempt_proof
from symdyn.verify.singular_mass import massless_links, rounding_links, semidefinite_message
from symdyn.verify.states import random_states

__all__ = ['check_equivalence', 'EquivalenceResult', 'TermComparison', 'PropertyCheck', 'tolerance_for', 'MIN_DIGITS', 'prove_zero', 'TERMS']


TERMS = ("M", "Cqd", "G", "tau")


#: Robots with at most this many joints get the symbolic proof by default.
SYMBOLIC_JOINTS = 3


#: Fewest decimal digits a comparison may run at: the tolerance is then 1e-10, still far
#: below any real difference between two derivations (those are of order 1).
MIN_DIGITS = 20


#: Decimal digits between the working precision and the tolerance, room for the rounding
#: of a long evaluation (the Puma 560 differs by about 1e-30 at 30 digits).
TOLERANCE_HEADROOM = 10


DEFAULT_TOLERANCE = 10.0 ** -(30 - TOLERANCE_HEADROOM)


def tolerance_for(digits: int) -> float:
    """The relative tolerance of a comparison at *digits* decimal digits.

    Examples
    --------
    >>> tolerance_for(30), tolerance_for(50)
    (1e-20, 1e-40)
    """
    return 10.0 ** -(digits - TOLERANCE_HEADROOM)


@dataclass(frozen=True)
class TermComparison:
    """Largest difference of one term between two methods over all states."""

    term: str
    method_a: str
    method_b: str
    max_abs: float
    max_rel: float
    ok: bool
    proved: bool | None = None  # symbolic proof: True, False, or None when not attempted
    proof_note: str = ""        # why a proof was not attempted (or what it found)


@dataclass(frozen=True)
class PropertyCheck:
    """Structural properties of one method's model over all states."""

    method: str
    max_asymmetry: float        # max |M − Mᵀ|
    min_eigenvalue: float       # smallest eigenvalue of M over the states
    max_skew_residual: float    # max |N + Nᵀ| with N = Ṁ − 2C, relative to |Ṁ| + |C|
    ok: bool
    semidefinite: bool = False  # M is singular (smallest eigenvalue 0), not indefinite


@dataclass(frozen=True)
class EquivalenceResult:
    """Outcome of :func:`check_equivalence`.

    Attributes
    ----------
    ok : bool
        Every comparison and every property check passed.
    comparisons : tuple of TermComparison
    properties : tuple of PropertyCheck
    times_s : dict
        Derivation time per method, the time of building the derivative Programs
        (when checked) and the time of the checks.
    derivatives : tuple of DerivativeComparison
        The emitted derivatives against each method's (empty when not checked).
    """

    robot: str
    n: int
    methods: tuple[str, ...]
    states: int
    digits: int
    tolerance: float
    comparisons: tuple[TermComparison, ...]
    properties: tuple[PropertyCheck, ...]
    times_s: dict = field(default_factory=dict)
    dynamics: Mapping = field(default_factory=dict, repr=False, compare=False)

    massless: tuple[int, ...] = ()   # 1-based links without mass, inertia or motor
    rounding: tuple[int, ...] = ()   # 1-based links whose inertia is negative at rounding level
    derivatives: tuple[DerivativeComparison, ...] = ()
    derivatives_notes: tuple[str, ...] = ()   # what was not compared with the derivatives, why

    @property
    def ok(self) -> bool:
        return all(c.ok and c.proved is not False for c in self.comparisons) and \
            all(p.ok for p in self.properties) and all(d.ok for d in self.derivatives)

    @property
    def proven(self) -> int:
        """Comparisons proven symbolically (every entry's difference reduces to zero)."""
        return sum(c.proved is True for c in self.comparisons)

    @property
    def singular(self) -> bool:
        """The methods' M are only positive semi-definite (some are singular)."""
        return any(p.semidefinite for p in self.properties)

    def summary(self) -> str:
        """One paragraph: the verdict, what was proven and what was only compared."""
        total = len(self.comparisons)
        numeric_ok = sum(c.ok for c in self.comparisons)
        if not self.ok:
            verdict = "DISAGREEMENT"
        elif total == 0:
            verdict = "properties hold (one method: nothing compared)"
        else:
            verdict = "all methods agree"
        lines = [f"result: {verdict}"]
        if self.singular and self.ok:
            lines = [f"result: {'methods agree; ' if total else ''}"
                     + semidefinite_message(self.massless, self.rounding)]
        if total:
            lines.append(f"compared at {self.states} random states ({self.digits} digits): "
                         f"{numeric_ok} of {total} within {self.tolerance:.0e}")
            lines.append(f"proven symbolically: {self.proven} of {total}")
            reasons = sorted({c.proof_note for c in self.comparisons
                              if c.proved is None and c.proof_note})
            for reason in reasons:
                lines.append(f"  not attempted: {reason}")
        if self.derivatives:
            functions = ", ".join(dict.fromkeys(d.function for d in self.derivatives))
            against = ", ".join(dict.fromkeys(d.method for d in self.derivatives))
            lines.append(f"emitted derivatives ({functions}) against the symbolic derivatives "
                         f"of {against}: {sum(d.ok for d in self.derivatives)} of "
                         f"{len(self.derivatives)} within {self.tolerance:.0e}")
        for note in self.derivatives_notes:
            lines.append(f"  not compared: {note}")
        return "\n".join(lines)

    def table(self) -> str:
        """Plain-text report: one row per term and method pair, then the properties."""
        lines = [f"{self.robot}: {self.n} joints, {self.states} random states at "
                 f"{self.digits} digits, tolerance {self.tolerance:.0e} (relative)"]
        header = f"{'term':<5} {'methods':<26} {'max abs diff':>13} {'max rel diff':>13}  proof"
        lines += ["", header, "-" * len(header)]
        for c in self.comparisons:
            proof = {True: "proven", False: "NONZERO", None: "not attempted"}[c.proved]
            flag = "" if c.ok and c.proved is not False else "   <-- DISAGREE"
            lines.append(f"{c.term:<5} {c.method_a + ' vs ' + c.method_b:<26} "
                         f"{c.max_abs:>13.3e} {c.max_rel:>13.3e}  {proof}{flag}")
        header = f"{'method':<13} {'max|M-M^T|':>11} {'min eig M':>11} {'skew(Mdot-2C)':>14}"
        lines += ["", header, "-" * len(header)]
        for p in self.properties:
            flag = "" if p.ok else "   <-- FAILED"
            if p.ok and p.semidefinite:
                flag = "   (M singular)"
            lines.append(f"{p.method:<13} {p.max_asymmetry:>11.2e} {p.min_eigenvalue:>11.4g} "
                         f"{p.max_skew_residual:>14.2e}{flag}")
        if self.derivatives:
            header = (f"{'derivative':<25} {'emitted vs':<13} {'max abs diff':>13} "
                      f"{'max rel diff':>13}")
            lines += ["", header, "-" * len(header)]
            for d in self.derivatives:
                flag = "" if d.ok else "   <-- DISAGREE"
                lines.append(f"{d.function + ' ' + d.output:<25} {d.method:<13} "
                             f"{d.max_abs:>13.3e} {d.max_rel:>13.3e}{flag}")
        lines += ["", "times: " + ", ".join(f"{k} {v:.2f} s" for k, v in self.times_s.items()),
                  self.summary()]
        return "\n".join(lines)


# --------------------------------------------------------------------------- symbolic proof

def prove_zero(expr: sp.Expr, robot: RobotSpec) -> bool | None:
    """Decide exactly whether *expr* (in q, qd, qdd, params) is identically zero.

    See :mod:`symdyn.verify.proof`: sines and cosines of the joint angles (offsets
    expanded by the addition formulas) and of constant angles become polynomial
    generators, and the polynomial is reduced to its normal form modulo
    ``c² + s² − 1``. Returns None when no proof was attempted (friction terms,
    a division by a parameter, a normal form too large).
    """
    return attempt_proof(expr, robot)[0]


def _proofs(models: dict, methods, robot: RobotSpec, say) -> dict:
    """Per (term, a, b): (verdict, note), comparing the normal forms of every entry."""
    terms = {}
    for method in methods:
        dyn = models[method]
        terms[method] = {"M": list(dyn.M), "Cqd": list(dyn.C * dyn.qd), "G": list(dyn.G),
                         "tau": list(dyn.tau - dyn.F)}
    everything = [e for by_term in terms.values() for entries in by_term.values()
                  for e in entries]
    prover = Prover(robot, *Prover.scan(everything, robot))
    forms: dict = {}
    for method in methods:
        say(f"normal form of the {method} terms")
        for term, entries in terms[method].items():
            try:
                forms[(method, term)] = ([prover.to_poly(e) for e in entries], "")
            except GiveUp as exc:
                forms[(method, term)] = (None, str(exc))
    out = {}
    for a, b in itertools.combinations(methods, 2):
        for term in TERMS:
            (fa, na), (fb, nb) = forms[(a, term)], forms[(b, term)]
            if fa is None or fb is None:
                out[(term, a, b)] = (None, na or nb)
            elif term == "tau" and list(models[a].F) != list(models[b].F):
                out[(term, a, b)] = (None, "the friction terms differ in form")
            elif all(x == y for x, y in zip(fa, fb)):
                out[(term, a, b)] = (True, "")
            elif prover.atoms:
                out[(term, a, b)] = (None, "nonzero normal form, but the constants "
                                     + ", ".join(map(str, prover.atoms))
                                     + " may obey further identities")
            else:
                out[(term, a, b)] = (False, "nonzero normal form")
    return out


# --------------------------------------------------------------------------- the check

def _checked_outputs(dyn: Dynamics) -> list:
    """symengine expressions of M, C·qd, G, tau, Ṁ = Σ_k ∂M/∂q_k qd_k and C, flattened."""
    import symengine as se
    n = dyn.n
    memo: dict = {}
    conv = lambda matrix: to_symengine(list(matrix), memo)
    mass, coriolis = conv(dyn.M), conv(dyn.C)
    q, qd = conv(dyn.q), conv(dyn.qd)
    cqd = [sum((coriolis[i * n + j] * qd[j] for j in range(n)), se.Integer(0))
           for i in range(n)]
    partials = symengine_jacobian(mass, q, memo={})
    mdot = [sum((row[k] * qd[k] for k in range(n)), se.Integer(0)) for row in partials]
    return mass + cqd + conv(dyn.G) + conv(dyn.tau) + mdot + coriolis


def _timed(build: Callable):
    """``(build(), seconds)``."""
    start = time.perf_counter()
    return build(), time.perf_counter() - start


def _max_abs(values: Iterable) -> mpmath.mpf:
    return max((abs(v) for v in values), default=mpmath.mpf(0))


def check_equivalence(robot: RobotSpec | str, methods: Sequence[str] = METHODS, *,
                      states: int = 20, digits: int = 30, seed: int = 0,
                      tolerance: float | None = None, symbolic: bool | None = None,
                      dynamics: dict[str, Dynamics] | None = None,
                      derivatives: Callable[[RobotSpec], Mapping[str, Program]] | None = None,
                      progress: Callable[[str], None] | None = None) -> EquivalenceResult:
    """Derive *robot* by every method and check that the results agree.

    Parameters
    ----------
    robot : RobotSpec or str
        A spec or a bundled robot name or spec path.
    methods : sequence of str
        Methods to derive and compare, distinct; with only one nothing is compared
        and only the properties of its model are checked.
    states : int
        Number of seeded random states (at least 1; 20 by default).
    digits : int
        Working precision of the numerical comparison, in decimal digits
        (at least :data:`MIN_DIGITS`).
    seed : int
        Seed of the random states.
    tolerance : float, optional
        Largest accepted difference, relative to the size of the term;
        default :func:`tolerance_for` ``(digits)``.
    symbolic : bool, optional
        Prove the differences zero symbolically; default: when n ≤ 3.
    dynamics : dict, optional
        Already derived models by method name (not derived again); a name outside
        the three methods may be compared when its model is given here.
    derivatives : callable, optional
        Builds the emitted derivative Programs of the robot (``tau_derivatives`` and,
        with forward dynamics, ``qdd_derivatives``; ``symdyn check`` and
        :func:`symdyn.check_equivalence` pass
        :func:`symdyn.codegen.emission.derivative_functions`, a layer above this one);
        they are then compared with each method's symbolic derivatives at the states
        (:mod:`symdyn.verify.derivatives`). Built beside the derivations.
    progress : callable, optional
        Called with a short message before each long step.

    Returns
    -------
    EquivalenceResult

    Raises
    ------
    ValueError
        For no method, a repeated or unknown one, ``states < 1`` or
        ``digits < MIN_DIGITS``: such a check would compare nothing, or report a
        rounding error as a disagreement.

    Examples
    --------
    >>> result = check_equivalence("twolink", states=3)
    >>> result.ok
    True
    """
    methods = tuple(methods)
    # A name outside METHODS is fine when its model is given (e.g. the point-mass
    # derivation of symdyn.methods.point_masses.derive, compared with a rigid-body method).
    unknown = [m for m in methods if m not in METHODS and m not in (dynamics or {})]
    if unknown:
        raise ValueError(f"unknown method {unknown[0]!r}; methods are {', '.join(METHODS)}")
    if not methods or len(set(methods)) != len(methods):
        raise ValueError(f"give distinct methods (two or more to compare), got {methods}")
    if states < 1:
        raise ValueError(f"states must be at least 1, got {states}")
    if digits < MIN_DIGITS:
        raise ValueError(f"digits must be at least {MIN_DIGITS}, got {digits}")
    tolerance = tolerance_for(digits) if tolerance is None else tolerance
    robot = load_robot(robot)
    say = progress or (lambda message: None)
    skipped_note = ""
    if symbolic is None:
        symbolic = robot.n <= SYMBOLIC_JOINTS
        if not symbolic:
            skipped_note = (f"the proof is tried by default for up to {SYMBOLIC_JOINTS} joints "
                            f"(this robot has {robot.n}; --symbolic forces it)")
    elif not symbolic:
        skipped_note = "switched off (--no-symbolic)"
    times: dict[str, float] = {}
    models = DecodedOnAccess(dynamics)
    n = robot.n
    samples = random_states(robot, states, seed)

    def split(values):
        values = list(values)
        sizes = {"M": n * n, "Cqd": n, "G": n, "tau": n, "Mdot": n * n, "C": n * n}
        out, pos = {}, 0
        for key, size in sizes.items():
            out[key] = values[pos:pos + size]
            pos += size
        return out

    def variables(dyn: Dynamics) -> list:
        return list(dyn.q) + list(dyn.qd) + list(dyn.qdd) + list(robot.params)

    def evaluated(method: str):
        """Derive by *method* (unless given), compile for MPFR, evaluate every state
        (with *derivatives*, within the size rule, its τ's Jacobians too); the derivation
        made (None if given; decoded by the parent only if used), its seconds, the
        values, the seconds of the check and the steps."""
        dyn = models[method] if method in models else derive(robot, method)
        start = time.perf_counter()
        function = HighPrecisionEvaluator(_checked_outputs(dyn), variables(dyn))
        with mpmath.workdps(digits):
            values = [split(function(state, digits)) for state in samples]
        # The size rule reads the steps of τ alone (positions after M, C·qd and G).
        # Above it, the smallest method is differentiated all the same when no method
        # is within it; Kane's or Newton–Euler's nested form is the smallest on every
        # arm measured, so Kane's worker differentiates its τ beside the others instead
        # of after (up to twice the rule: the cost of a wrong guess stays bounded).
        steps = function.needed(range(n * n + 2 * n, n * n + 3 * n))
        if derivatives is not None and (steps <= DERIVATIVE_STEPS or (
                method == "kane" and steps <= 2 * DERIVATIVE_STEPS)):
            for value, jacobians in zip(values, jacobian_values(
                    dyn, variables(dyn), samples[:DERIVATIVE_STATES], digits)):
                value.update(jacobians)
        return (deferred(dyn) if method not in models else None, dyn.time_s, values,
                time.perf_counter() - start, steps)

    # Each method is independent: derived, compiled and evaluated in a process of its own
    # where there are cores (symdyn.parallel), longest first. On 6–7-joint arms (one
    # process, generic 7-joint arm): the derivative Programs 7-8 s, Kane's with its τ
    # differentiated 5.4 s, Newton–Euler's with its τ differentiated 4.9 s, Lagrange's
    # 3.7 s; on two cores that pairs them 8 + 3.7 and 5.4 + 4.9.
    derived = [m for m in methods if m not in models]
    if derived:
        say(f"deriving by {', '.join(derived)}")
    say(f"compiling for high-precision evaluation and evaluating at {states} random states"
        + (f" ({available_jobs()} processes)" if available_jobs() > 1 else ""))
    order = sorted(methods, key=lambda m: ("kane", "newton_euler", "lagrange").index(m)
                   if m in ("kane", "newton_euler", "lagrange") else -1)
    tasks = {}
    if derivatives is not None:
        # the longest task on 6-7-joint arms (5-10 s in one process): it goes first
        say("building the emitted derivative Programs")
        tasks["derivative programs"] = lambda: _timed(lambda: dict(derivatives(robot)))
    tasks.update({method: lambda method=method: evaluated(method) for method in order})
    done = run_tasks(tasks)
    programs, times_programs = done.pop("derivative programs", (None, None))
    # the checks' time, as when run one after the other: each method's compilation and
    # evaluation (not its derivation, timed apart), then the comparisons below
    checked = sum(task[3] for task in done.values())
    start = time.perf_counter()
    results: dict[str, list[dict]] = {}
    for method in methods:
        dyn, seconds, values, _, _ = done[method]
        if dyn is not None:
            models[method] = dyn
        results[method] = values
        times[method] = seconds
    if programs is not None:
        times["derivative programs"] = times_programs
    with mpmath.workdps(digits):

        comparisons = []
        proofs: dict[tuple[str, str, str], tuple[bool | None, str]] = {}
        if symbolic and len(methods) > 1:
            say("proving the differences zero symbolically")
            proofs = _proofs(models, methods, robot, say)
        for a, b in itertools.combinations(methods, 2):
            for term in TERMS:
                worst_abs, worst_rel = mpmath.mpf(0), mpmath.mpf(0)
                for ra, rb in zip(results[a], results[b]):
                    diff = _max_abs(x - y for x, y in zip(ra[term], rb[term]))
                    scale = max(_max_abs(ra[term]), _max_abs(rb[term]), mpmath.mpf(1))
                    worst_abs = max(worst_abs, diff)
                    worst_rel = max(worst_rel, diff / scale)
                comparisons.append(TermComparison(
                    term, a, b, float(worst_abs), float(worst_rel),
                    ok=worst_rel <= tolerance,
                    proved=proofs.get((term, a, b), (None, skipped_note))[0],
                    proof_note=proofs.get((term, a, b), (None, skipped_note))[1]))

        properties = []
        rounding = rounding_links(robot)
        for method in methods:
            asym = mpmath.mpf(0)
            min_eig = mpmath.inf
            skew = mpmath.mpf(0)
            for values in results[method]:
                matrix = mpmath.matrix(n, n)
                for k, v in enumerate(values["M"]):
                    matrix[k // n, k % n] = v
                asym = max(asym, _max_abs(matrix[i, j] - matrix[j, i]
                                          for i in range(n) for j in range(n)))
                symmetric = (matrix + matrix.T) / 2
                eigenvalues = mpmath.eigsy(symmetric, eigvals_only=True)
                min_eig = min(min_eig, min(eigenvalues))
                residual = [values["Mdot"][k] - 2 * values["C"][k] for k in range(n * n)]
                scale = max(_max_abs(values["Mdot"]), _max_abs(values["C"]), mpmath.mpf(1))
                skew = max(skew, _max_abs(residual[i * n + j] + residual[j * n + i]
                                          for i in range(n) for j in range(n)) / scale)
            scale_m = max(_max_abs(v for r in results[method] for v in r["M"]), mpmath.mpf(1))
            # An eigenvalue within rounding of zero is a singular M (massless links),
            # which the methods can agree on; a clearly negative one is an error. Where
            # the loader accepted inertias negative at the rounding level, "zero" is zero
            # to the data's precision (the loader's tolerance), not to the check's.
            zero = tolerance if not rounding else max(tolerance, RELATIVE_TOLERANCE)
            singular = abs(min_eig) <= zero * scale_m
            properties.append(PropertyCheck(
                method, float(asym), 0.0 if singular else float(min_eig), float(skew),
                ok=asym <= tolerance * scale_m and (min_eig > 0 or singular)
                and skew <= tolerance, semidefinite=bool(singular)))
    compared, notes = (), []
    if programs is not None:
        steps = {method: done[method][4] for method in methods}
        references = [m for m in methods if steps[m] <= DERIVATIVE_STEPS]
        if not references:          # none within the size rule: the smallest
            smallest = min(methods, key=lambda m: steps[m])
            if "dtau_dq" not in results[smallest][0]:
                say(f"differentiating the {smallest} tau")
                for value, jacobians in zip(results[smallest], jacobian_values(
                        models[smallest], variables(models[smallest]),
                        samples[:DERIVATIVE_STATES], digits)):
                    value.update(jacobians)
            references = [smallest]
        skipped = [m for m in methods if m not in references]
        if skipped:
            notes.append(", ".join(f"{m} (tau of {steps[m]} steps)" for m in skipped)
                         + f", not differentiated: tau above the {DERIVATIVE_STEPS} "
                         "steps of the size rule (differentiating it costs more than "
                         "the rest of the check)")
        say("comparing the emitted derivatives with the symbolic derivatives of "
            + ", ".join(references))
        if any(p.semidefinite for p in properties):
            programs = {k: v for k, v in programs.items() if k != "qdd_derivatives"}
            notes.append("qdd_derivatives: M is singular, so are the forward dynamics")
        elif "qdd_derivatives" not in programs:
            notes.append("qdd_derivatives: none was emitted")
        compared = compare_derivatives(
            programs, {m: results[m][:DERIVATIVE_STATES] for m in references},
            samples[:DERIVATIVE_STATES], n, digits, tolerance)
    times["checks"] = checked + time.perf_counter() - start
    return EquivalenceResult(robot=robot.name, n=n, methods=tuple(methods), states=states,
                             digits=digits, tolerance=tolerance,
                             comparisons=tuple(comparisons), properties=tuple(properties),
                             times_s=times, dynamics=models,
                             massless=massless_links(robot), rounding=rounding,
                             derivatives=compared, derivatives_notes=tuple(notes))
