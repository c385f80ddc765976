"""What symdyn emits for a robot: every function's straight-line code, its route, its count.

One :class:`Emission` is the single source of the numbers ``symdyn generate``
writes and ``symdyn report`` prints: the code generators print
:attr:`Emission.functions`, and every count in ``report.json``, ``report.md``,
the headers of the generated files and ``symdyn report`` is
:func:`symdyn.program.opcount.count_ops` of those same Programs.

* :func:`cheapest_emission` — every function by its cheapest route across the
  three derivations (:mod:`symdyn.optimize.routes`, ranked by the cost model of
  :mod:`symdyn.program.cost`); what ``symdyn generate`` writes by default.
* :func:`method_emission` — one derivation's own matrices after CSE
  (:func:`build_program`), or any Program given; ``symdyn generate --method M``.

In both, forward dynamics ``qdd`` is the LDLᵀ solve of M against
``tau − tau(q, qd, 0)`` appended to the emitted M and tau
(:func:`symdyn.program.ldlt.append_forward_dynamics`), and each function
is finished by :func:`finish_function`: the sine and cosine of an angle sum
come from products where the function has the parts
(:func:`symdyn.program.cost.angle_sums_from_products`), and the base of an integer
power that is not a symbol gets a temporary (``(a + b)**2`` would be printed
``(a + b)*(a + b)``, which executes the addition twice).

Examples
--------
>>> import symdyn
>>> emission = method_emission(symdyn.derive("twolink", "newton_euler"))
>>> list(emission.functions), emission.routes["tau"]
(['M', 'C', 'G', 'F', 'tau', 'qdd', 'fk', 'jacobian', 'jacobian_dot_qd', 'tau_derivatives', 'qdd_derivatives'], 'cse:newton_euler')

Both add the kinematic functions ``fk``, ``jacobian`` and ``jacobian_dot_qd``
(:mod:`symdyn.methods.kinematics_program`), each by the cheapest of its routes
(they do not depend on the derivation), ``tau_derivatives``, the forward-mode
derivative of the emitted tau (:func:`symdyn.optimize.route_builders.tau_derivatives_route`),
and ``qdd_derivatives``, those of forward dynamics by the LDLᵀ factors of the emitted M
(:func:`symdyn.optimize.route_builders.qdd_derivatives_route`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping

import sympy as sp

from symdyn.dynamics.result import Dynamics, state_inputs
from symdyn.dynamics.signatures import DYNAMICS_FUNCTIONS, KINEMATIC_FUNCTIONS, RESULT_ARRAYS
from symdyn.errors import CodegenError
from symdyn.program.cost import angle_sums_from_products
from symdyn.program.cse import cse_program
from symdyn.program.form import Program, joined
from symdyn.program.ldlt import append_forward_dynamics, forward_dynamics_program, torque_symbols
from symdyn.program.nodes import ProgramError
from symdyn.program.opcount import OpCount, count_ops
from symdyn.program.trig_names import trig_atoms_to_symbols
from symdyn.program.walk import substitute
from symdyn.robot.spec import RobotSpec

__all__ = ["Emission", "QDD_ROUTE", "QDD_DERIVATIVES_ROUTE", "cheapest_emission", "quick_emission", "derivative_functions", "method_emission",
           "build_program", "program_inputs", "finish_function", "hoist_power_bases"]


#: The motor-coupled functions of a robot with an actuator on every joint
#: (:func:`symdyn.dynamics.actuators.actuated_program`): ``xdot(x, V)``, ``A``, ``B``.
COUPLED = ("xdot", "A", "B")

#: The route of forward dynamics (always the same construction).
QDD_ROUTE = "ldlt(M, tau at qdd=0)"

#: The route of the derivatives of forward dynamics: M's LDLᵀ factors solving
#: ``-d tau/d q``, ``-d tau/d qd`` (tau_derivatives at qdd*) and the unit vectors.
QDD_DERIVATIVES_ROUTE = "ldlt(M, -tau_derivatives at qdd)"


@dataclass(frozen=True)
class Emission:
    """The emitted code of one robot and where each function came from.

    Attributes
    ----------
    dyn : Dynamics or None
        The derivation whose symbols and parameters the code uses (any of the
        three: they share symbols); None for the quick build, which derives
        nothing (its symbols are the spec's: :func:`~symdyn.dynamics.result.state_inputs`).
    program : Program
        Every function together (inputs ``q, qd, qdd, tau[, params]``).
    functions : mapping of str to Program
        Per function, exactly the Program that is printed and counted.
    routes : mapping of str to str
        Per function, the route (``"closed_form:lagrange"``, ``"newton_euler_program"``,
        ``"cse:kane"``, :data:`QDD_ROUTE` …).
    methods : mapping of str to str
        Per function, the derivation its route starts from (``"model"`` for F,
        which every method takes from the spec).
    candidates : mapping of str to list of Route
        Every route tried per function (empty for :func:`method_emission`).
    models : mapping of str to Dynamics
        The derivations that were made.
    spec : RobotSpec or None
        The robot, when there is no *dyn*.
    """

    dyn: Dynamics | None
    program: Program
    functions: Mapping[str, Program]
    routes: Mapping[str, str]
    methods: Mapping[str, str]
    candidates: Mapping[str, list] = field(default_factory=dict)
    models: Mapping[str, Dynamics] = field(default_factory=dict)
    spec: RobotSpec | None = None

    @property
    def robot(self) -> RobotSpec:
        return self.dyn.robot if self.dyn is not None else self.spec

    @property
    def params(self) -> tuple:
        """The free parameters the code takes (``params``), in order."""
        return tuple(self.dyn.params if self.dyn is not None else self.spec.params)

    def ops(self, name: str) -> OpCount:
        """The operation count of function *name*, as printed."""
        return count_ops(self.functions[name])


# ------------------------------------------------------------------ finishing
def hoist_power_bases(program: Program, prefix: str = "tp") -> Program:
    """Give the base of every repeated-multiplication power its own temporary.

    A power ``b**k`` (|k| ≥ 2, or ``k = m + 1/2`` with m ≥ 1) is printed as
    multiplications of its base; when the base is not a symbol it would be
    printed, and executed, more than once. The base becomes a temporary
    assigned just before its first user, so that the printed code executes
    exactly what :func:`symdyn.program.opcount.count_ops` counts.

    Examples
    --------
    >>> a, b, t0 = sp.symbols("a b t0")
    >>> p = hoist_power_bases(Program({"x": (a, b)}, [(t0, (a + b) ** 2)], {"y": t0 + a}))
    >>> p.assignments
    ((tp0, a + b), (t0, tp0**2))

    A constant power is left alone: the printers fold it into one number.

    >>> hoist_power_bases(Program({"x": (a,)}, [(t0, a * sp.cos(sp.Rational(3, 10)) ** 2)],
    ...                           {"y": t0})).assignments
    ((t0, a*cos(3/10)**2),)
    """
    taken = {s.name for s in program.input_symbols} | {t.name for t in program.temporaries}
    counter = [0]
    names: dict = {}

    def fresh() -> sp.Symbol:
        while f"{prefix}{counter[0]}" in taken:
            counter[0] += 1
        name = f"{prefix}{counter[0]}"
        taken.add(name)
        return sp.Symbol(name, real=True)

    def repeats(node) -> bool:
        exp = node.exp
        if not node.is_Pow or node.base.is_Atom or not exp.is_Rational:
            return False
        if not node.free_symbols:
            return False        # a constant: the printers fold it to one number
        if exp.is_Integer:
            return abs(int(exp)) >= 2
        return exp.q == 2 and abs(exp.p) >= 3

    def rewrite(expr, pending: list, memo: dict):
        got = memo.get(expr)
        if got is not None:
            return got
        if not expr.args or not isinstance(expr, sp.Basic):
            return expr
        args = [rewrite(a, pending, memo) for a in expr.args]
        new = expr.func(*args) if any(a is not b for a, b in zip(args, expr.args)) else expr
        if isinstance(new, sp.Pow) and repeats(new):
            base = new.base
            symbol = names.get(base)
            if symbol is None:
                symbol = names[base] = fresh()
                pending.append((symbol, base))
            new = sp.Pow(symbol, new.exp)
        memo[expr] = new
        return new

    memo: dict = {}
    assignments = []
    changed = False
    for target, expr in program.assignments:
        pending: list = []
        new = rewrite(expr, pending, memo)
        changed |= new is not expr
        assignments += pending + [(target, new)]
    outputs = {}
    for name, matrix in program.outputs.items():
        pending = []
        entries = [rewrite(e, pending, memo) for e in matrix]
        changed |= any(a is not b for a, b in zip(entries, matrix))
        assignments += pending
        outputs[name] = sp.ImmutableMatrix(matrix.rows, matrix.cols, entries)
    if not changed:
        return program
    return Program(program.inputs, tuple(assignments), outputs)


def finish_function(program: Program, name: str) -> Program:
    """The printed Program of function *name*: its sub-program, trig rewrite, power bases.

    Examples
    --------
    >>> q1, s1 = sp.symbols("q1 s1")
    >>> p = Program({"q": (q1,)}, [(s1, sp.sin(q1))], {"G": [(s1 + 1) ** 2], "M": [[1]]})
    >>> finish_function(p, "G").assignments
    ((s1, sin(q1)), (tp0, s1 + 1))
    """
    arrays = RESULT_ARRAYS.get(name, (name,))
    return hoist_power_bases(angle_sums_from_products(program.select(*arrays)))


# ------------------------------------------------------------------ CSE of one derivation
def program_inputs(dyn: Dynamics | RobotSpec) -> dict[str, tuple[sp.Symbol, ...]]:
    """Input groups of the emitted Program: ``q, qd, qdd, tau`` and ``params`` if any.

    ``tau`` (the torques forward dynamics takes) are new symbols ``tau1 …``,
    renamed should a parameter already use the name.
    """
    inputs = state_inputs(dyn)
    taken = [s.name for group in inputs.values() for s in group]
    torques = torque_symbols(dyn.n, taken)
    return {"q": inputs["q"], "qd": inputs["qd"], "qdd": inputs["qdd"], "tau": torques,
            **({"params": inputs["params"]} if dyn.params else {})}


def _prefix(base: str, names: Iterable[str]) -> str:
    """A temporary prefix no existing name looks like (``<prefix><digits>``)."""
    names = list(names)
    prefix = base
    while any(re.fullmatch(rf"{re.escape(prefix)}\d+", n) for n in names):
        prefix += "_"
    return prefix


def _cse(program: Program, prefix: str, backend: str) -> Program:
    try:
        return cse_program(program, backend=backend, temp_prefix=prefix, trig=False)
    except ProgramError:
        if backend == "sympy":
            raise
        return cse_program(program, backend="sympy", temp_prefix=prefix, trig=False)


def build_program(dyn: Dynamics, *, backend: str = "symengine",
                  sources: Mapping[str, Dynamics] | None = None,
                  forward_dynamics: bool = True) -> Program:
    """One derivation's matrices after CSE: outputs ``M, C, G, F, tau, qdd``.

    M is symmetric (the equivalence check proves it), so only its lower
    triangle is computed and mirrored. Each sine and cosine of a joint angle
    is one temporary (``s2 = sin(q2)``), shared by all functions; then every
    function is reduced by common-subexpression elimination on its own
    (temporaries ``tm0…`` for M, ``tc0…`` for C, ``tg…``, ``tf…``, ``tt…``).
    Forward dynamics CSEs M together with the bias ``h = tau(qdd = 0)``
    (``tq…``) and appends the LDLᵀ solve of :mod:`symdyn.program.ldlt`.

    Parameters
    ----------
    dyn : Dynamics
    backend : str
        CSE backend of :func:`symdyn.program.cse.cse_program`; falls back to
        ``"sympy"`` where the backend cannot take an expression.
    sources : mapping of str to Dynamics, optional
        Take a term (``"M"``, ``"C"``, ``"G"``, ``"F"``, ``"tau"``) from another
        derivation of the same robot instead of *dyn*; forward dynamics uses the
        M and tau sources.
    forward_dynamics : bool
        False leaves ``qdd`` out (an M singular for every q has no forward dynamics,
        :func:`symdyn.verify.singular_mass.forward_dynamics_refusal`).

    Returns
    -------
    Program
        Inputs ``q, qd, qdd, tau[, params]``; outputs ``M`` (n×n), ``C`` (n×n),
        ``G``, ``F``, ``tau``, ``qdd`` (n×1).
    """
    inputs = program_inputs(dyn)
    source = {term: (sources or {}).get(term, dyn) for term in ("M", "C", "G", "F", "tau")}
    for term, other in source.items():
        if other.robot != dyn.robot or tuple(other.q) != tuple(dyn.q) \
                or tuple(other.params) != tuple(dyn.params):
            raise CodegenError(f"the source of {term} is a derivation of another robot")
    bias = substitute(source["tau"].tau, {s: sp.S.Zero for s in dyn.qdd})
    n = dyn.n
    full = source["M"].M
    mass = sp.ImmutableMatrix(n, n, lambda i, j: full[max(i, j), min(i, j)])
    terms = {"M": mass, "C": source["C"].C, "G": source["G"].G, "F": source["F"].F,
             "tau": source["tau"].tau, "h": bias}
    base = trig_atoms_to_symbols(Program(inputs, (), terms))
    prelude = base.assignments
    names = [s.name for group in inputs.values() for s in group] + \
        [t.name for t, _ in prelude]
    parts: dict[str, Program] = {}
    for key, letter in (("M", "m"), ("C", "c"), ("G", "g"), ("F", "f"), ("tau", "t")):
        prefix = _prefix(f"t{letter}", names)
        parts[key] = _cse(Program(inputs, prelude, {key: base.outputs[key]}), prefix, backend)
    if not forward_dynamics:
        return joined(inputs, prelude, parts)
    prefix = _prefix("tq", names)
    both = _cse(Program(inputs, prelude, {"M": base.outputs["M"], "h": base.outputs["h"]}),
                prefix, backend)
    parts["qdd"] = forward_dynamics_program(both, inputs["tau"])
    return joined(inputs, prelude, parts)


# ------------------------------------------------------------------ the two emissions
def _complete(system: Dynamics | RobotSpec, program: Program) -> Program:
    """*program* with forward dynamics appended if it has M and tau but no qdd."""
    if "qdd" not in program.outputs and {"M", "tau"} <= set(program.outputs):
        torques = program.inputs.get("tau") or program_inputs(system)["tau"]
        program = append_forward_dynamics(program, state_inputs(system)["qdd"],
                                          tuple(torques))
    return program


def _functions(program: Program) -> dict[str, Program]:
    """Every output of *program* as a printed function: :data:`DYNAMICS_FUNCTIONS` first, in order."""
    names = [name for name in DYNAMICS_FUNCTIONS if name in program.outputs]
    names += [name for name in program.outputs if name not in DYNAMICS_FUNCTIONS]
    return {name: finish_function(program, name) for name in names}


def _add_coupled(functions: dict, routes: dict, methods: dict, source: Dynamics) -> None:
    """Add ``xdot, A, B`` of the motor-coupled model built from *source* (in place)."""
    from symdyn.dynamics.actuators import actuated_program
    coupled = actuated_program(source)
    for name in COUPLED:
        functions[name] = finish_function(coupled, name)
        routes[name] = f"actuated:{source.method}"
        methods[name] = source.method


def _add_kinematics(functions: dict, routes: dict, methods: dict, candidates: dict,
                    robot) -> None:
    """Add ``fk, jacobian, jacobian_dot_qd``, each by its cheapest route (in place)."""
    from symdyn.optimize.routes import cheapest_route, recursion_routes
    built = recursion_routes(robot, outputs=KINEMATIC_FUNCTIONS)
    for name in KINEMATIC_FUNCTIONS:
        best = cheapest_route(built[name])
        functions[name] = finish_function(best.program, name)
        routes[name] = best.name
        methods[name] = best.method
        candidates[name] = built[name]


def _add_derivatives(functions: dict, routes: dict, methods: dict, program: Program,
                     derivatives: Program | None = None) -> None:
    """Add ``tau_derivatives``, the forward-mode derivatives of the emitted tau, and
    ``qdd_derivatives`` where there is forward dynamics (in place).

    *derivatives*: :func:`~symdyn.optimize.route_builders.tau_derivatives_route` of tau's
    route, if made already (by :func:`cheapest_emission`, beside the other routes).
    """
    from symdyn.optimize.route_builders import qdd_derivatives_route, tau_derivatives_route
    if derivatives is None:
        derivatives = tau_derivatives_route(program.select("tau"))
    functions["tau_derivatives"] = finish_function(derivatives, "tau_derivatives")
    routes["tau_derivatives"] = f"forward_mode({routes['tau']})"
    methods["tau_derivatives"] = methods["tau"]
    if "qdd" not in program.outputs:
        return                      # an M singular at every q has no forward dynamics
    accelerations = tuple(program.inputs["qdd"])
    torques = tuple(program.inputs["tau"])
    qdd_derivatives = qdd_derivatives_route(program, derivatives, accelerations, torques)
    functions["qdd_derivatives"] = finish_function(qdd_derivatives, "qdd_derivatives")
    routes["qdd_derivatives"] = QDD_DERIVATIVES_ROUTE
    methods["qdd_derivatives"] = f"{methods['M']} M, {methods['tau']} tau"


def method_emission(dyn: Dynamics, program: Program | None = None, *,
                    methods: Mapping[str, str] | None = None,
                    routes: Mapping[str, str] | None = None,
                    actuated: Dynamics | None = None,
                    forward_dynamics: bool = True, kinematics: bool = True) -> Emission:
    """The emission of one derivation (default: :func:`build_program` of *dyn*).

    Parameters
    ----------
    dyn : Dynamics
    program : Program, optional
        Any Program with (some of) the outputs ``M, C, G, F, tau, qdd``; without
        ``qdd`` but with ``M`` and ``tau``, forward dynamics is appended.
    methods, routes : mapping of str to str, optional
        The derivation and route each function came from, when *program* mixes
        derivations (default: ``dyn.method`` and ``cse:<method>``, qdd
        :data:`QDD_ROUTE` when appended here).
    actuated : Dynamics, optional
        For a robot with an actuator on every joint, the derivation the
        motor-coupled ``xdot, A, B`` are built from (default *dyn*); they are
        added whenever the emission has M and tau and forward dynamics.
    forward_dynamics : bool
        False: no ``qdd`` (and no motor-coupled model), for an M singular at every q.
    kinematics : bool
        Add the kinematic functions and ``tau_derivatives`` (default) to an emission of the equations of motion
        (one with M and tau, like the motor-coupled model) that has none of them; a
        Program of other functions (the regressors) is emitted as it is.
    """
    appended = program is not None and "qdd" not in program.outputs
    if program is None:
        program = build_program(dyn, forward_dynamics=forward_dynamics)
    elif forward_dynamics:
        program = _complete(dyn, program)
    functions = _functions(program)
    default_route = f"cse:{dyn.method}"
    method_of = {name: (methods or {}).get(name, dyn.method) for name in functions}
    route_of = {name: (routes or {}).get(name, default_route) for name in functions}
    if appended and "qdd" in functions and "qdd" not in (routes or {}):
        route_of["qdd"] = QDD_ROUTE
    if dyn.robot.actuated and {"M", "tau", "qdd"} <= set(functions):
        _add_coupled(functions, route_of, method_of, actuated or dyn)
    candidates: dict = {}
    if kinematics and {"M", "tau"} <= set(functions) \
            and not set(KINEMATIC_FUNCTIONS) & set(functions):
        _add_kinematics(functions, route_of, method_of, candidates, dyn.robot)
        _add_derivatives(functions, route_of, method_of, program)
    return Emission(dyn, program, functions, route_of, method_of, candidates,
                    {dyn.method: dyn})


def _assembled(system: Dynamics | RobotSpec, best: Mapping, forward_dynamics: bool = True):
    """One Program of the routes *best* (output -> Route), forward dynamics appended,
    and the route and method of every function."""
    from symdyn.optimize.rewrites import merge_programs
    merged = merge_programs({name: route.program for name, route in best.items()})
    program = _complete(system, merged) if forward_dynamics else merged
    routes = {name: route.name for name, route in best.items()}
    methods = {name: route.method for name, route in best.items()}
    if forward_dynamics:
        routes["qdd"] = QDD_ROUTE
        methods["qdd"] = f"{methods['M']} M, {methods['tau']} tau"
    return program, routes, methods


def quick_emission(robot, *, derivatives: bool = False,
                   progress: Callable[[str], None] | None = None) -> Emission:
    """Every function by the customised recursions, without the closed-form search.

    The quick build of interactive use (``runtime.load(route="quick")``, and
    ``route="auto"`` when no full build is cached): ``tau`` and ``G`` by the
    Newton–Euler program, ``M`` by the composite-rigid-body program, ``C`` by the
    Coriolis recursion, ``qdd`` by LDLᵀ of those, the kinematic functions by their
    recursion, each by CSE without the polish
    of the full build (5–10 % more operations than those routes there); all exact.
    No symbolic derivation is made (the symbols are the spec's); C's recursion runs
    beside the others on a second core. The motor-coupled ``xdot, A, B`` are left
    out (they differentiate the symbolic M and h, the slow part of a build):
    :class:`symdyn.motors.coupled_arm.CoupledArm` builds its own. With *derivatives*,
    ``tau_derivatives`` and ``qdd_derivatives`` are added (as in every other emission;
    a few seconds more on a 7-joint arm).

    Examples
    --------
    >>> emission = quick_emission("twolink")
    >>> emission.routes["C"], emission.routes["M"], emission.dyn is None
    ('newton_euler_coriolis', 'newton_euler_crba', True)
    """
    from symdyn.optimize.routes import OUTPUTS, built_routes, cheapest_route, recursion_tasks
    from symdyn.parallel import available_jobs, run_tasks
    from symdyn.robot.loader import load_robot

    say = progress or (lambda message: None)
    spec = load_robot(robot)
    jobs = available_jobs()
    say(f"building the recursive programs of {spec.name} (quick build"
        f"{f', {jobs} processes' if jobs > 1 else ''})")
    emitted = OUTPUTS + KINEMATIC_FUNCTIONS
    found = built_routes(run_tasks(recursion_tasks(spec, emitted, polish=False), jobs))
    candidates = {output: found[output] for output in emitted}
    best = {output: cheapest_route(candidates[output]) for output in emitted}
    program, routes, methods = _assembled(spec, best)
    functions = _functions(program)
    if derivatives:
        say(f"differentiating the programs of {spec.name}")
        _add_derivatives(functions, routes, methods, program)
    return Emission(None, program, functions, routes, methods, candidates, {}, spec=spec)


def derivative_functions(robot) -> dict[str, Program]:
    """``tau_derivatives`` and ``qdd_derivatives`` as the quick build emits them.

    tau by the Newton–Euler program and M by the composite-rigid-body program,
    unpolished (:func:`quick_emission`'s routes), forward dynamics appended, then the
    derivatives by the construction of every emission (forward mode through tau,
    the LDLᵀ of M); what ``symdyn check`` compares with the methods' symbolic
    derivatives (:mod:`symdyn.verify.derivatives`). Only ``tau_derivatives`` where
    forward dynamics is refused (M singular at every q, as ``symdyn generate`` does).

    Examples
    --------
    >>> sorted(derivative_functions("twolink"))
    ['qdd_derivatives', 'tau_derivatives']
    """
    from symdyn.optimize.routes import cheapest_route, recursion_routes
    from symdyn.robot.loader import load_robot
    from symdyn.verify.singular_mass import forward_dynamics_refusal
    spec = load_robot(robot)
    found = recursion_routes(spec, outputs=("M", "tau"), polish=False)
    program, routes, methods = _assembled(spec, {o: cheapest_route(r) for o, r in found.items()},
                                          forward_dynamics=forward_dynamics_refusal(spec) is None)
    functions: dict[str, Program] = {}
    _add_derivatives(functions, routes, methods, program)
    return functions


def cheapest_emission(robot, models: Mapping[str, Dynamics] | None = None, *,
                      progress: Callable[[str], None] | None = None,
                      forward_dynamics: bool = True) -> Emission:
    """Every function by its cheapest route (what ``symdyn generate`` writes).

    Parameters
    ----------
    robot : RobotSpec or str
    models : mapping of str to Dynamics, optional
        Derivations already made; the missing ones of the three are derived.
    progress : callable, optional
    forward_dynamics : bool
        False: no ``qdd`` (and no motor-coupled model), for an M singular at every q.

    Examples
    --------
    >>> emission = cheapest_emission("twolink")
    >>> emission.routes["tau"], emission.routes["M"], emission.methods["G"]
    ('newton_euler_program', 'newton_euler_crba', 'lagrange')
    """
    from symdyn.methods import derive
    from symdyn.optimize.route_builders import tau_derivatives_route
    from symdyn.optimize.routes import (OUTPUTS, built_routes, cheapest_route, recursion_tasks,
                                        route_candidates)
    from symdyn.parallel import available_jobs, run_tasks
    from symdyn.robot.loader import load_robot

    say = progress or (lambda message: None)
    spec = load_robot(robot)
    models = dict(models or {})
    jobs = available_jobs()
    processes = f" ({jobs} processes)" if jobs > 1 else ""
    emitted = OUTPUTS + KINEMATIC_FUNCTIONS
    # The recursions need no derivation: they are built while the robot is derived.
    # Longest first (the workers take them in this order): the recursions of C, M and
    # tau, Kane, Lagrange, the kinematic recursions, Newton-Euler.
    tasks = {**recursion_tasks(spec, emitted), **{m: lambda m=m: derive(spec, m) for m in
                                                   ("kane", "lagrange", "newton_euler")
                                                   if m not in models}}
    tasks = {k: tasks[k] for k in ("recursions:C", "recursions:M", "recursions", "kane",
                                   "lagrange", "recursions:kinematics", "newton_euler")
             if k in tasks}
    derived = [m for m in ("lagrange", "newton_euler", "kane") if m in tasks]
    say(f"deriving {spec.name} by {', '.join(derived) or 'no method'} and building the "
        f"recursive routes{processes}")
    done = run_tasks(tasks, jobs)
    models.update({method: done[method] for method in derived})
    built = built_routes(done)
    say(f"choosing the cheapest routes of M, C, G, F, tau and differentiating tau{processes}")

    def tau_group():
        # tau's derivatives follow tau's route: differentiated here, where it is chosen
        part = route_candidates(spec, models, outputs=("tau",), built=built)
        return part, tau_derivatives_route(cheapest_route(part["tau"]).program)

    # M and C in one task: C's closed form expands M as M's does (each within its own
    # budget), so the two are best kept in one process. G last, to whichever worker is
    # free first: M and C take longer than tau and its derivatives on some arms (generic
    # 7-joint arm, one process: 6.0 s against 4.4 s) and shorter on others (the CAD
    # URDF: 2.8 s against 5.5 s); G takes 0.9 s, F nothing.
    parts = run_tasks({"M C F": lambda: route_candidates(
        spec, models, outputs=("M", "C", "F"), built=built), "tau": tau_group,
        "G": lambda: route_candidates(spec, models, outputs=("G",), built=built)}, jobs)
    derivatives = parts["tau"][1]
    found = {**parts["M C F"], **parts["tau"][0], **parts["G"]}
    # the kinematic functions have only their recursions (no derivation gives them)
    found.update({output: built[output] for output in KINEMATIC_FUNCTIONS})
    candidates = {output: found[output] for output in emitted}
    best = {output: cheapest_route(candidates[output]) for output in emitted}
    dyn = models["newton_euler"]
    program, routes, methods = _assembled(dyn, best, forward_dynamics)
    functions = _functions(program)
    _add_derivatives(functions, routes, methods, program, derivatives)
    if spec.actuated and forward_dynamics:
        say("building the motor-coupled model xdot, A, B")
        _add_coupled(functions, routes, methods, models["lagrange"])
    return Emission(dyn, program, functions, routes, methods, candidates, models)
