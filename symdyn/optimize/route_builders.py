"""Building one route: a Program for one output, by one recursion, closed form or CSE.

Each builder gives :class:`Route` objects (the Program, its count and its build
time) that :func:`symdyn.optimize.routes.route_candidates` compares. The budgets
here are the cost rules that stop building a route which cannot win; each is a
size rule measured on the bundled robots (see the comments), never a time limit,
so the choice stays deterministic.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Iterable, Mapping

import sympy as sp

from symdyn.dynamics.result import Dynamics
from symdyn.optimize.closed_form import christoffel_expansion, expand_outputs
from symdyn.optimize.rewrites import (
    ANGLE_SUMS,
    ROUTE_CSE_BACKENDS,
    finish_trig,
    fold_piecewise_constants,
    merge_programs,
    polish_program,
    program_cse,
)
from symdyn.optimize.trigring import TooLarge
from symdyn.program.cost import program_cost, weighted_cost
from symdyn.program.cse import cse_program, iter_cse_trials
from symdyn.program.form import Program
from symdyn.program.inline import inline_atoms
from symdyn.program.nodes import ProgramError
from symdyn.program.opcount import OpCount, count_ops
from symdyn.robot.spec import RobotSpec

__all__ = ['CSE_RAW_MARGIN', 'raw_operations', 'Route', 'matrix_of', 'tau_program', 'kinematics_route', 'tau_derivatives_route', 'qdd_derivatives_route', 'crba_program', 'coriolis_recursion_program', 'articulated_body_route', 'mass_matrix_passes', 'closed_form_route', 'SharedExpansion', 'mass_cap_for_coriolis', 'method_cse_routes', 'best_cse', 'cse_backends_for', 'closed_form_budget', 'CLOSED_FORM_TERMS_PER_OP', 'CLOSED_FORM_C_TERMS_PER_OP', 'CLOSED_FORM_MIN_TERMS', 'SYMPY_CSE_NODES', 'SYMPY_CSE_MARGIN']


def matrix_of(dyn: Dynamics, output: str) -> sp.Matrix:
    """The derived matrix of *output* (``M``, ``C``, ``G``, ``F``, ``tau``)."""
    return dyn.terms()[output]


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
        if self.name.startswith("kinematics"):
            return "kinematics"
        if ":" in self.name:
            return self.name.split(":", 1)[1]
        return self.name


def timed_route(output: str, name: str, build) -> Route:
    start = time.perf_counter()
    try:
        program = build()
    except (ValueError, ProgramError) as exc:
        return Route(output, name, None, None, time.perf_counter() - start, str(exc))
    seconds = time.perf_counter() - start
    return Route(output, name, program, count_ops(program), seconds)


def tau_program(robot: RobotSpec, *, motor: bool = True, friction: bool = True,
                angle_sums: str = ANGLE_SUMS, polish: bool = True, **options) -> Program:
    """Inverse dynamics by the customised Newton–Euler recursion, polished.

    Parameters
    ----------
    robot : RobotSpec
    motor, friction : bool
        Include armature inertia and friction (as the emitted ``tau`` does).
    angle_sums : {"cheapest", "calls", "products", "none"}
        See :func:`polish_program`.
    polish : bool
        Polish before the CSE (False: CSE only, about half the time, some 5–10 %
        more operations; the quick build).
    **options
        Passed to :func:`symdyn.methods.newton_euler_program.inverse_dynamics_program`
        (``velocity``, ``acceleration``, ``gravity``, ``qdd``, ``output``).

    Returns
    -------
    Program

    Examples
    --------
    >>> from symdyn.program.opcount import count_ops
    >>> from symdyn.robot.loader import load_robot
    >>> count_ops(tau_program(load_robot("twolink"))).div
    0
    """
    from symdyn.methods.newton_euler_program import inverse_dynamics_program
    program = inverse_dynamics_program(robot, motor=motor, friction=friction, **options)
    program = Program(program.inputs, program.assignments,
                      {k: m.applyfunc(fold_piecewise_constants)
                       for k, m in program.outputs.items()})
    return _finished(program, robot, angle_sums, polish)


def _finished(program: Program, robot: RobotSpec, angle_sums: str, polish: bool) -> Program:
    if polish:
        program = polish_program(program, robot, angle_sums=angle_sums)
    return inline_atoms(program_cse(program)).prune()


def kinematics_route(robot: RobotSpec, output: str, *, polish: bool = True,
                     angle_sums: str = ANGLE_SUMS, recursion: Program | None = None
                     ) -> Program:
    """A kinematic function (``fk``, ``jacobian``, ``jacobian_dot_qd``) by the customised
    recursion of :mod:`symdyn.methods.kinematics_program`, CSE'd across its assignments
    (the route ``kinematics_program``) and, with *polish*, first rewritten through the
    polynomial values of its temporaries (:func:`polish_program`; the route
    ``kinematics_program_polished``). Polishing finds the angle sums of parallel axes (the
    Puma 560's fk: 53 multiplications and 26 additions against 61 and 31) and may gain
    nothing elsewhere (the Panda's fk: 80 and 44 both ways); the cost model chooses.
    *recursion*, if given, is ``kinematics_program(robot, [output])`` already built
    (the two routes of an output start from the same one).

    Examples
    --------
    >>> from symdyn.program.opcount import count_ops
    >>> from symdyn.robot.loader import load_robot
    >>> count_ops(kinematics_route(load_robot("twolink"), "jacobian")).div
    0
    """
    from symdyn.methods.kinematics_program import kinematics_program
    if recursion is None:
        recursion = kinematics_program(robot, [output])
    return _finished(recursion, robot, angle_sums, polish)


def tau_derivatives_route(tau: Program) -> Program:
    """∂τ/∂q and ∂τ/∂q̇ (outputs ``dtau_dq``, ``dtau_dqd``) of a Program of ``tau``, by
    forward-mode accumulation through its assignments
    (:func:`symdyn.program.derivative.forward_derivatives`), CSE'd.

    Examples
    --------
    >>> from symdyn.program.opcount import count_ops
    >>> from symdyn.robot.loader import load_robot
    >>> d = tau_derivatives_route(tau_program(load_robot("twolink")))
    >>> [m.shape for m in d.outputs.values()]
    [(2, 2), (2, 2)]
    """
    from symdyn.program.derivative import forward_derivatives
    program = forward_derivatives(tau, "tau", {"dtau_dq": "q", "dtau_dqd": "qd"})
    return inline_atoms(program_cse(program)).prune()


def qdd_derivatives_route(program: Program, derivatives: Program,
                          accelerations, torques) -> Program:
    """∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ (outputs ``dqdd_dq``, ``dqdd_dqd``, ``Minv``) from the
    emitted M and tau (*program*) and tau's derivatives (*derivatives*,
    :func:`tau_derivatives_route`), by the LDLᵀ factors of M
    (:func:`symdyn.program.ldlt.forward_dynamics_derivatives`); what the two share
    (the sines and cosines, say) is computed once.

    Examples
    --------
    >>> from symdyn.dynamics.result import state_inputs
    >>> from symdyn.program.ldlt import torque_symbols
    >>> from symdyn.robot.loader import load_robot
    >>> robot = load_robot("twolink")
    >>> tau, mass = tau_program(robot), crba_program(robot)
    >>> d = qdd_derivatives_route(merge_programs({"M": mass, "tau": tau}),
    ...                           tau_derivatives_route(tau), state_inputs(robot)["qdd"],
    ...                           torque_symbols(robot.n))
    >>> [m.shape for m in d.outputs.values()]
    [(2, 2), (2, 2), (2, 2)]
    """
    from symdyn.program.ldlt import forward_dynamics_derivatives
    merged = merge_programs({"dynamics": program.select("M", "tau"), "d": derivatives})
    return inline_atoms(forward_dynamics_derivatives(merged, accelerations, torques)).prune()


def crba_program(robot: RobotSpec, *, motor: bool = True,
                 angle_sums: str = ANGLE_SUMS, polish: bool = True) -> Program:
    """M by the customised composite-rigid-body algorithm, polished (the route
    ``newton_euler_crba``; see :mod:`symdyn.methods.crba_program`).

    Examples
    --------
    >>> from symdyn.program.opcount import count_ops
    >>> from symdyn.robot.loader import load_robot
    >>> count_ops(crba_program(load_robot("twolink"))).div
    0
    """
    from symdyn.methods.crba_program import mass_matrix_program
    return _finished(mass_matrix_program(robot, motor=motor), robot, angle_sums, polish)


def coriolis_recursion_program(robot: RobotSpec, *, angle_sums: str = ANGLE_SUMS,
                               polish: bool = True) -> Program:
    """C by the customised composite recursion, polished (the route
    ``newton_euler_coriolis``; see :mod:`symdyn.methods.coriolis_program`).

    Examples
    --------
    >>> from symdyn.program.opcount import count_ops
    >>> from symdyn.robot.loader import load_robot
    >>> count_ops(coriolis_recursion_program(load_robot("twolink"))).div
    0
    """
    from symdyn.methods.coriolis_program import coriolis_program
    return _finished(coriolis_program(robot), robot, angle_sums, polish)


def articulated_body_route(robot: RobotSpec, *, angle_sums: str = ANGLE_SUMS,
                           polish: bool = True) -> Program:
    """qdd by the customised articulated-body algorithm (see
    :mod:`symdyn.methods.articulated_program`), polished and CSE'd as the other
    recursions; measured against the emitted LDLᵀ route by ``benchmarks/qdd_routes.py``.

    Examples
    --------
    >>> from symdyn.program.opcount import count_ops
    >>> from symdyn.robot.loader import load_robot
    >>> count_ops(articulated_body_route(load_robot("twolink"))).div
    1
    """
    from symdyn.methods.articulated_program import articulated_body_program
    return _finished(articulated_body_program(robot), robot, angle_sums, polish)


def mass_matrix_passes(robot: RobotSpec, angle_sums: str) -> Program:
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


class SharedExpansion:
    """The expansion of one derived M, made once for every budget asked of it.

    M's closed form and C's (built from M's expansion) expand the same M, each within
    its own budget of terms. The first :meth:`get` expands with the largest budget it
    is told of (*budgets*) and records the peak count
    (:func:`~symdyn.optimize.trigring.make_ring`); every :meth:`get` then gives exactly
    what an expansion within its own budget would: the Expansion, or TooLarge with
    the same message. A budget above the one expanded with, after that expansion gave
    up, expands again.

    Parameters
    ----------
    dyn : Dynamics
    inputs : mapping
    robot : RobotSpec
    angle_sums : str
    budgets : iterable of int or None
        The budgets the routes will ask for (None: unlimited).
    """

    def __init__(self, dyn: Dynamics, inputs, robot: RobotSpec, angle_sums: str,
                 budgets: Iterable[int | None] = ()):
        self._arguments = (inputs, {"M": matrix_of(dyn, "M")}, robot)
        self.angle_sums = angle_sums
        self._budgets = list(budgets)
        self._runs: list[tuple[int | None, object, int]] = []   # (budget, expansion, peak)

    def get(self, budget: int | None):
        """M's expansion within *budget* terms, or :class:`TooLarge` (as
        :func:`~symdyn.optimize.closed_form.expand_outputs` with ``max_terms=budget``)."""
        for used, expansion, peak in self._runs:
            # a run that finished decides every budget; one that gave up, those below it
            if expansion is not None or (budget is not None and used is not None
                                         and budget <= used):
                return self._outcome(budget, expansion, peak)
        caps = [budget] + (self._budgets if not self._runs else [])
        cap = None if None in caps else max(caps)
        peak = [0]
        try:
            expansion = expand_outputs(*self._arguments, angle_sums=self.angle_sums,
                                       max_terms=cap, peak=peak)
        except TooLarge:
            expansion = None
        self._runs.append((cap, expansion, peak[0]))
        return self._outcome(budget, expansion, peak[0])

    @staticmethod
    def _outcome(budget: int | None, expansion, peak: int):
        if expansion is None or (budget is not None and peak > budget):
            raise TooLarge(f"the expanded form exceeds {budget} terms")
        return expansion


def closed_form_route(output, dyn, inputs, robot, q, qd, budget, angle_sums,
                      shared: SharedExpansion | None = None) -> Program:
    """The closed form of *output* (M, C or G) of *dyn*, within *budget* terms.

    C is built from an expansion of M (:func:`~symdyn.optimize.closed_form.christoffel_expansion`),
    given up past :func:`mass_cap_for_coriolis` terms (C holds the derivatives of M's
    entries by every joint angle: about n times M's terms, 4.7 × on the Puma 560,
    8.3 × on the Panda). M's expansion is the same whether M's own route made it
    first or not: *shared* (a :class:`SharedExpansion` of this *dyn*) makes it once
    for both routes, each getting what its own budget gives.
    """
    shared = shared or SharedExpansion(dyn, inputs, robot, angle_sums)
    if output == "C":
        cap = mass_cap_for_coriolis(budget, robot.n)
        try:
            m_expansion = shared.get(cap)
        except TooLarge:
            raise TooLarge(f"not built: M expands to more than {cap} terms, 1/{robot.n} "
                           f"of C's budget of {budget}") from None
        try:
            expansion = christoffel_expansion(m_expansion, q, qd, max_terms=budget)
        except TooLarge:
            raise
        except ValueError:      # an angle of several joints: expand the derived C
            expansion = expand_outputs(inputs, {"C": matrix_of(dyn, "C")}, robot,
                                       angle_sums=angle_sums, max_terms=budget)
        return expansion.closed_form(["C"], linear_in=qd)
    if output == "M":
        return shared.get(budget).closed_form(["M"])
    expansion = expand_outputs(inputs, {output: matrix_of(dyn, output)}, robot,
                               angle_sums=angle_sums, max_terms=budget)
    return expansion.closed_form([output])


def mass_cap_for_coriolis(budget: int | None, n: int) -> int | None:
    """Most terms M's expansion may hold for C's closed form of *budget* terms."""
    return max(CLOSED_FORM_MIN_TERMS, budget // n) if budget is not None else None


#: The closed form is abandoned once its expansion holds more terms than this many
#: times the operations of the cheapest route already built. Measured: on the Puma 560
#: the expansions hold 258 (M), 1,210 (C) and 24 (G) terms and win (192, 712, 19
#: operations against CSE's larger counts); on a generic 4-joint arm they hold
#: 2,477 and 4,393 terms and lose (1,538 and 2,251 operations against 565 and 1,115
#: for CSE of the nested Lagrange form) after 27 s and 63 s. The Franka Panda's M
#: expands to 5,413 terms and wins with 1,358 operations (661/697) against 2,212 for the
#: best CSE (1,243/969): 2 would have abandoned it, 3 keeps it.
CLOSED_FORM_TERMS_PER_OP = 3


#: C's closed form may hold this many terms per operation of the cheapest route: C is
#: built from M's expansion (its Christoffel symbols, in seconds), and its Horner form,
#: factored by the joint rates and CSE'd, shares those symbols between entries, so it
#: shrinks more than M's. Measured: the Franka Panda's C holds 44,934 terms and wins
#: with 6,054 operations (3,170/2,884, 7.4 terms per operation) against 7,930 for the
#: best CSE (4,299/3,631), in 15 s; the Puma 560's holds 1,210 terms for 717.
CLOSED_FORM_C_TERMS_PER_OP = 10


#: ... and never below this many terms (small robots: always try).
CLOSED_FORM_MIN_TERMS = 2000


#: Above this many distinct subexpressions only symengine's CSE is tried: sympy's
#: (tree_cse and its rebuild) is superlinear on the nested forms of generic arms
#: (minutes on a generic 5-joint arm, where symengine takes a second).
SYMPY_CSE_NODES = 20_000


def cse_backends_for(matrix, backends: Iterable[str] = ROUTE_CSE_BACKENDS) -> tuple[str, ...]:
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


def closed_form_budget(routes: Iterable[Route], output: str = "M") -> int | None:
    """Most terms the closed form of *output* may expand to, from the cheapest of *routes*."""
    totals = [r.ops.total for r in routes if r.ops is not None]
    if not totals:
        return None
    per_op = CLOSED_FORM_C_TERMS_PER_OP if output == "C" else CLOSED_FORM_TERMS_PER_OP
    return max(CLOSED_FORM_MIN_TERMS, per_op * min(totals))


#: sympy's CSE (the slower backend) is run on a method's matrix only when symengine's
#: result costs at most this many times the cheapest route already built for that
#: output (symengine's CSE of every method included). Measured by
#: ``benchmarks/routes.py --backends`` on the bundled robots up to six joints (M, C, G,
#: tau of all three methods, 168 pairs): sympy's result was never below 0.822 times
#: symengine's (polar's Lagrange C, 74 against 90; 0.92–0.99 on the larger arms; on
#: the Panda's Lagrange C and tau sympy's is the larger), so a symengine result
#: above 1/0.822 = 1.22 times the best cannot lead to the winner; 1.25 keeps a margin.
SYMPY_CSE_MARGIN = 1.25


#: Plain CSE of a method's matrix is not run when the matrix as derived counts more
#: than this many operations (``mul + add + div + calls``) per unit of
#: :func:`~symdyn.program.cost.weighted_cost` of the cheapest route already built:
#: to win, CSE would have to shrink it by more than this factor. Measured by
#: ``benchmarks/routes.py --compression`` on the bundled robots (all three methods'
#: M, C, G and tau, without pruning): plain CSE never shrank a matrix by more than
#: 540 times (the Panda's Lagrange C, 14.2 million operations to 26,343), and on
#: every robot where a plain-CSE route won, its raw count was at most 1.1 times the
#: best other route's cost. 2,000 keeps almost four times the largest shrinkage
#: seen; on the Panda it skips the Lagrange C and tau (7,000 and 34,600 times the
#: best), which took a third of ``symdyn generate panda``.
CSE_RAW_MARGIN = 2000


def raw_operations(matrix) -> int:
    """``mul + add + div`` and every call of *matrix* as it is (what CSE starts from)."""
    ops = count_ops(matrix)
    return ops.mul + ops.add + ops.div + sum(ops.calls.values())


def method_cse_routes(output: str, models: Mapping[str, Dynamics], inputs, backends: tuple,
                angle_sums: str, built: list[Route], margin: float | None = SYMPY_CSE_MARGIN,
                raw_margin: float | None = CSE_RAW_MARGIN) -> list[Route]:
    """The plain-CSE route of each derivation of *output*.

    symengine's CSE runs first on every method's matrix; the other backends run
    on a matrix only when that result costs at most *margin* times the cheapest of
    *built* and of those results (*margin* None: always). No CSE runs on a matrix
    whose raw count is over *raw_margin* times the cheapest of *built*, taken as at
    least one operation (:data:`CSE_RAW_MARGIN`; None: always run). Cost rules, so the choice is
    deterministic. Per method the cheapest backend is kept (ties: the earlier of
    *backends*).
    """
    first = ("symengine",) if "symengine" in backends else ()
    built_costs = [weighted_cost(r.ops) for r in built if r.ops is not None]
    # A best route of no operations (a constant matrix) bounds by one operation: a
    # raw matrix that small is always worth a CSE run, and none is refused for it.
    raw_bound = raw_margin * max(min(built_costs), 1) \
        if built_costs and raw_margin is not None else None
    staged = []
    for method, dyn in models.items():
        start = time.perf_counter()
        name = f"cse:{method}"
        try:
            matrix = matrix_of(dyn, output)
            raw = raw_operations(matrix) if raw_bound is not None else 0
            if raw_bound is not None and raw > raw_bound:
                raise ProgramError(
                    f"not built: the matrix as derived counts {raw:,} "
                    f"operations, over {raw_margin:,} times the best route's cost "
                    f"({min(built_costs):,}); plain CSE cannot shrink it that far")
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
        best = min(usable, key=lambda t: (program_cost(t.program), chosen.index(t.backend)))
        return finish_trig(best.program, (), angle_sums)

    provisional, done = {}, {}
    for method, name, chosen, runs, trials, seconds, error in staged:
        if error is None and any(t.program is not None for t in trials):
            done[method] = finished(trials, chosen)
            provisional[method] = program_cost(done[method])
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


def best_cse(inputs, outputs, backends=ROUTE_CSE_BACKENDS) -> Program:
    best = None
    for backend in backends:
        try:
            program = cse_program(inputs, outputs, backend=backend)
        except ProgramError:
            continue
        if best is None or program_cost(program) < program_cost(best):
            best = program
    if best is None:
        raise ProgramError("no CSE backend could take the expressions")
    return best
