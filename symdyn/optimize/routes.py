"""The cheapest route to every emitted function.

Each function that is emitted (``M``, ``C``, ``G``, ``F``, ``tau``) can be
computed several ways; this module builds the candidates, counts them with
:func:`symdyn.program.opcount.count_ops` and keeps the cheapest by
:func:`symdyn.program.cost.weighted_cost`:

``newton_euler_program``
    the customised Newton–Euler recursion of
    :mod:`symdyn.methods.newton_euler_program`, polished by
    :func:`~symdyn.optimize.rewrites.polish_program` and :func:`~symdyn.optimize.rewrites.program_cse`
    (the route of ``tau`` and of the bias ``h = tau(q, qd, 0)``; with qd = qdd = 0
    it gives ``G``);
``newton_euler_crba``
    ``M`` by the customised composite-rigid-body algorithm of
    :mod:`symdyn.methods.crba_program` (the same frames and folding), polished;
``newton_euler_passes``
    ``M`` column by column from unit-acceleration passes of the same recursion
    (for comparison, on request);
``closed_form:<method>``
    the method's matrix in closed form (:func:`~symdyn.optimize.closed_form.closed_form_program`;
    the route of ``M``, ``C`` and ``G``; built once, as it does not depend on the
    method);
``cse:<method>``
    plain common-subexpression elimination of the method's matrix;
``kinematics_program``, ``kinematics_program_polished``
    the kinematic functions (:data:`KINEMATIC_OUTPUTS`) by the customised recursion of
    :mod:`symdyn.methods.kinematics_program`, CSE'd, without and with
    :func:`~symdyn.optimize.rewrites.polish_program`.

:func:`route_candidates` builds them all, with cost rules that skip routes which
cannot win; :func:`route_programs` keeps the cheapest Program per function and
:func:`emission_program` merges those into the one Program the code generators print.

Examples
--------
>>> import symdyn
>>> from symdyn.program.opcount import count_ops
>>> programs = route_programs(symdyn.load_robot("twolink"))
>>> sorted(programs)
['C', 'F', 'G', 'M', 'tau']
>>> count_ops(programs["G"]).mul <= count_ops(symdyn.derive("twolink").G).mul
True
"""

from __future__ import annotations

from typing import Iterable, Mapping

import sympy as sp

from symdyn.dynamics.result import Dynamics, joint_symbols, state_inputs
from symdyn.dynamics.signatures import KINEMATIC_FUNCTIONS
from symdyn.optimize.rewrites import (
    ANGLE_SUMS,
    ROUTE_CSE_BACKENDS,
    fold_piecewise_constants,
    merge_programs,
)
from symdyn.optimize.route_builders import (
    CSE_RAW_MARGIN,
    SYMPY_CSE_MARGIN,
    Route,
    SharedExpansion,
    closed_form_budget,
    closed_form_route,
    coriolis_recursion_program,
    crba_program,
    kinematics_route,
    mass_cap_for_coriolis,
    mass_matrix_passes,
    method_cse_routes,
    tau_program,
    timed_route,
)
from symdyn.program.cost import weighted_cost
from symdyn.program.cse import cse_program
from symdyn.program.form import Program
from symdyn.program.nodes import ProgramError
from symdyn.robot.loader import load_robot
from symdyn.robot.spec import RobotSpec

__all__ = ['Route', 'OUTPUTS', 'KINEMATIC_OUTPUTS', 'recursion_routes', 'recursion_tasks',
           'built_routes', 'emission_program', 'route_programs', 'route_candidates', 'cheapest_route']


#: The functions an emission Program computes, in order.
OUTPUTS = ("M", "C", "G", "F", "tau")

#: The kinematic functions every emission has too (forward kinematics, the tool
#: Jacobian, J̇q̇); their routes do not depend on the derivations.
KINEMATIC_OUTPUTS = KINEMATIC_FUNCTIONS


def _as_dynamics_dict(dynamics) -> dict[str, Dynamics]:
    if dynamics is None:
        return {}
    if isinstance(dynamics, Dynamics):
        return {dynamics.method: dynamics}
    return dict(dynamics)


def recursion_routes(robot: RobotSpec | str, *, outputs: Iterable[str] = OUTPUTS,
                     angle_sums: str = ANGLE_SUMS, passes: bool = False, polish: bool = True
                     ) -> dict[str, list[Route]]:
    """The routes of each output built from the robot alone (no derivation needed).

    The customised recursions (``newton_euler_program`` for tau, h and G,
    ``newton_euler_crba`` and, with *passes*, ``newton_euler_passes`` for M,
    ``newton_euler_coriolis`` for C) and F's plain CSE. They can be built while the
    derivations run (:func:`symdyn.codegen.emission.cheapest_emission` does so on
    several cores); :func:`route_candidates` takes them as *built*. *polish* False
    leaves out :func:`~symdyn.optimize.rewrites.polish_program` (the quick build).

    Examples
    --------
    >>> built = recursion_routes("twolink", outputs=("M", "G"))
    >>> [route.name for route in built["M"]], [route.name for route in built["G"]]
    (['newton_euler_crba'], ['newton_euler_program'])
    """
    from symdyn.dynamics.result import friction_vector

    robot = load_robot(robot)
    inputs = state_inputs(robot)
    qd = list(joint_symbols(robot.n)[1])
    result: dict[str, list[Route]] = {}
    for output in outputs:
        routes: list[Route] = []
        if output == "tau":
            routes.append(timed_route(output, "newton_euler_program",
                                 lambda: tau_program(robot, angle_sums=angle_sums, polish=polish)))
        if output == "h":
            routes.append(timed_route(output, "newton_euler_program", lambda: tau_program(
                robot, acceleration=False, output="h", angle_sums=angle_sums, polish=polish)))
        if output == "G":
            routes.append(timed_route(output, "newton_euler_program", lambda: tau_program(
                robot, velocity=False, acceleration=False, motor=False, friction=False,
                output="G", angle_sums=angle_sums, polish=polish)))
        if output == "M":
            routes.append(timed_route(output, "newton_euler_crba",
                                 lambda: crba_program(robot, angle_sums=angle_sums, polish=polish)))
        if output == "C":
            routes.append(timed_route(output, "newton_euler_coriolis",
                                      lambda: coriolis_recursion_program(
                                          robot, angle_sums=angle_sums, polish=polish)))
        if output in KINEMATIC_OUTPUTS:
            # both routes start from the same recursion, built once (by the first)
            recursion: list[Program] = []
            for polished, name in ((False, "kinematics_program"),
                                   (True, "kinematics_program_polished")):
                if polished and not polish:
                    continue
                routes.append(timed_route(output, name, lambda polished=polished:
                                          _kinematics_route(robot, output, polished,
                                                            angle_sums, recursion)))
        if output == "M" and passes:
            routes.append(timed_route(output, "newton_euler_passes",
                                 lambda: mass_matrix_passes(robot, angle_sums)))
        if output == "F":
            friction = friction_vector(robot, sp.Matrix(qd)).applyfunc(fold_piecewise_constants)
            routes.append(timed_route(output, "cse:model", lambda: cse_program(
                inputs, {"F": friction}, backend="sympy")))
        result[output] = routes
    return result


def recursion_tasks(robot: RobotSpec, outputs: Iterable[str], polish: bool = True) -> dict:
    """:func:`recursion_routes` of *outputs* split into tasks of no arguments, longest first.

    C's recursion, M's, those of tau, G and F, the kinematic functions' (for
    :func:`symdyn.parallel.run_tasks`, beside the derivations); :func:`built_routes`
    joins their results.

    Examples
    --------
    >>> tasks = recursion_tasks("twolink", ("M", "G", "fk"))
    >>> list(tasks), sorted(built_routes({k: task() for k, task in tasks.items()}))
    (['recursions:M', 'recursions', 'recursions:kinematics'], ['G', 'M', 'fk'])
    """
    outputs = tuple(outputs)
    groups = {"recursions:C": ("C",), "recursions:M": ("M",),
              "recursions": tuple(o for o in outputs if o not in ("C", "M", *KINEMATIC_OUTPUTS)),
              "recursions:kinematics": tuple(o for o in outputs if o in KINEMATIC_OUTPUTS)}
    return {key: lambda part=part: recursion_routes(robot, outputs=part, polish=polish)
            for key, part in groups.items() if set(part) & set(outputs)}


def built_routes(done: Mapping[str, dict]) -> dict[str, list[Route]]:
    """The routes per output from the results of :func:`recursion_tasks` (other keys of
    *done*, the derivations run beside them, are left out)."""
    return {output: routes for key, result in done.items() if key.startswith("recursions")
            for output, routes in result.items()}


def _kinematics_route(robot: RobotSpec, output: str, polish: bool, angle_sums: str,
                      recursion: list) -> Program:
    """:func:`kinematics_route`, keeping in *recursion* (a list) the recursion it builds."""
    from symdyn.methods.kinematics_program import kinematics_program
    if not recursion:
        recursion.append(kinematics_program(robot, [output]))
    return kinematics_route(robot, output, polish=polish, angle_sums=angle_sums,
                            recursion=recursion[0])


def route_candidates(robot: RobotSpec | str, dynamics=None, *,
                     outputs: Iterable[str] = OUTPUTS, angle_sums: str = ANGLE_SUMS,
                     passes: bool = False, cse_routes: bool = True,
                     cse_backends: Iterable[str] = ROUTE_CSE_BACKENDS, prune: bool = True,
                     built: Mapping[str, list[Route]] | None = None,
                     progress=None) -> dict[str, list[Route]]:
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
        Any of ``M, C, G, F, tau``, ``h`` (the bias ``C·qd + G + F``) and the
        :data:`KINEMATIC_OUTPUTS`.
    angle_sums : {"cheapest", "calls", "products", "none"}
    passes : bool
        Also build M from n unit-acceleration Newton–Euler passes (for the report).
    cse_routes : bool
        Include plain CSE of each method's matrices.
    cse_backends : iterable of str
        Backends of the plain CSE routes.
    prune : bool
        Skip sympy's CSE of a matrix whose symengine CSE costs more than
        :data:`SYMPY_CSE_MARGIN` times the best route built so far, and every CSE
        of a matrix whose raw count is over :data:`CSE_RAW_MARGIN` times that best
        (False builds them anyway, for measuring the rules). Every closed form is
        given up past its budget of terms (:func:`closed_form_budget`), a rule on
        cost, not on time. C's closed form is built from M's expansion by
        differentiating it (:func:`~symdyn.optimize.closed_form.christoffel_expansion`),
        not by expanding the derived C again; it is not built when M's expansion is
        over 1/n of C's budget, as C holds about n times M's terms.
    built : mapping of str to list of Route, optional
        The routes of :func:`recursion_routes` for these outputs, if built already
        (with the same *angle_sums* and *passes*); built here otherwise.
    progress : callable, optional
        Called with each output's name before its routes are built.

    Returns
    -------
    dict of str to list of Route
        Per output, the routes in the order tried; the cheapest is chosen by
        :func:`route_programs`. The result depends only on the arguments, not on
        which outputs are asked together: outputs may be split between processes.
    """
    from symdyn.methods import derive

    robot = load_robot(robot)
    outputs = tuple(outputs)
    models = _as_dynamics_dict(dynamics)
    if not models:
        models = {"newton_euler": derive(robot, "newton_euler")}
    # The closed form does not depend on the method (the normal form is unique), so it
    # is built once, from the derivation that converts fastest: Lagrange's matrices are
    # expanded polynomials already.
    closed_from = next(((m, models[m]) for m in ("lagrange", "newton_euler", "kane")
                        if m in models), next(iter(models.items())))
    inputs = state_inputs(robot)
    q, qd = (list(s) for s in joint_symbols(robot.n)[:2])
    missing = [o for o in outputs if built is None or o not in built]
    built = {**(built or {}), **(recursion_routes(robot, outputs=missing, angle_sums=angle_sums,
                                                  passes=passes) if missing else {})}
    say = progress or (lambda message: None)
    routes: dict[str, list[Route]] = {}
    cse_lists: dict[str, list[Route]] = {}
    for output in outputs:
        say(output)
        routes[output] = list(built[output])
        cse_lists[output] = []
        if output in ("M", "C", "G", "tau") and cse_routes:
            cse_lists[output] = method_cse_routes(
                output, models, inputs, tuple(cse_backends), angle_sums, routes[output],
                margin=SYMPY_CSE_MARGIN if prune else None,
                raw_margin=CSE_RAW_MARGIN if prune else None)
    # The closed forms come last, once every budget is known: M's and C's both expand
    # the derived M, which is then expanded once, within the larger of their budgets.
    method, dyn = closed_from
    budgets = {output: closed_form_budget(routes[output] + cse_lists[output], output)
               for output in outputs if output in ("M", "C", "G")}
    mass_budgets = [budgets["M"]] if "M" in budgets else []
    if "C" in budgets:
        mass_budgets.append(mass_cap_for_coriolis(budgets["C"], robot.n))
    shared = SharedExpansion(dyn, inputs, robot, angle_sums, mass_budgets)
    for output, budget in budgets.items():
        routes[output].append(timed_route(
            output, f"closed_form:{method}", lambda output=output, budget=budget:
            closed_form_route(output, dyn, inputs, robot, q, qd, budget, angle_sums, shared)))
    return {output: routes[output] + cse_lists[output] for output in outputs}


def cheapest_route(routes: list[Route]) -> Route:
    """The usable route of least :func:`~symdyn.program.cost.weighted_cost` (ties: the earlier).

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
    return Program(state_inputs(robot), merged.assignments,
                   {name: merged.outputs[name] for name in outputs})
