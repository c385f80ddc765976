"""The cheapest routes (symdyn.optimize.routes, symdyn.optimize.rewrites): every route equals the raw derivations, and the
Puma 560 counts stay within the targets of issue 3.

Equality is checked at seeded random states in 30-digit arithmetic: each route's Program
(Program.evaluate) against the sympy Dynamics of every method — not only the one it was
built from. The targets are operation counts, which are deterministic, so the regression
test is fair; a target that is missed fails here (it is never relaxed).
"""

from __future__ import annotations

import functools
import warnings
from unittest import mock

import mpmath
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import symdyn
from symdyn.dynamics.result import METHODS
from symdyn.methods.newton_euler_program import axisymmetric_end, inverse_dynamics_program
from symdyn.optimize.closed_form import closed_form_program
from symdyn.optimize.rewrites import fold_piecewise_constants, merge_programs, polish_program
from symdyn.optimize.route_builders import tau_program
from symdyn.optimize.routes import (
    OUTPUTS,
    cheapest_route,
    emission_program,
    route_candidates,
    route_programs,
)
from symdyn.optimize.trigring import TrigRing, _Angle, parallel_pairs
from symdyn.program.cost import weighted_cost
from symdyn.program.form import Program
from symdyn.program.ldlt import solve_cost
from symdyn.program.opcount import count_ops
from symdyn.robot.loader import load_robot
from symdyn.robot.parameters import symbolic_inertial
from symdyn.robot.reader import load_spec_text
from symdyn.verify.states import random_states

DIGITS = 30
TOLERANCE = 1e-20

# Issue 3, Puma 560 (standard DH, numeric parameters).
TAU_RIGID = {"mul": 208, "add": 166, "trig": 12}       # without motors and friction
MOTOR_EXTRA = 6                                        # + mults and adds for motor inertia
M_TOTAL, G_TOTAL, C_TOTAL = 200, 120, 1000              # mul + add
TAU_SYMBOLIC_MUL = 400                                 # all 60 inertial parameters symbolic
STANFORD_KANE_LEVINSON = {"mul": 646, "add": 394}


def _load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_robot(name)


@functools.lru_cache(maxsize=None)
def _robot(name):
    """The bundled robot *name*, loaded once for the module (the derivations below)."""
    return _load(name)


@functools.lru_cache(maxsize=None)
def _derived(name, method):
    """*name* derived by *method*, once for the module: the Puma 560, Stanford, polar and
    small arms serve several tests each."""
    return symdyn.derive(_robot(name), method)


def _models(name, methods=METHODS):
    return {method: _derived(name, method) for method in methods}


def _reference(dyn, names):
    inputs = {"q": tuple(dyn.q), "qd": tuple(dyn.qd), "qdd": tuple(dyn.qdd)}
    if dyn.params:
        inputs["params"] = tuple(dyn.params)
    bias = {"h": dyn.C * dyn.qd + dyn.G + dyn.F}
    return Program(inputs, (), {k: bias[k] if k == "h" else dyn.terms()[k] for k in names})


def assert_program_equals(program, models, names, robot, states=3, seed=11):
    """*program*'s outputs *names* equal every model's, at random states, to 30 digits."""
    samples = random_states(robot, states, seed)
    for method, dyn in models.items():
        reference = _reference(dyn, names)
        for state in samples:
            want = reference.evaluate(state, precision=DIGITS)
            got = program.evaluate(state, precision=DIGITS)
            for name in names:
                for a, b in zip(want[name].reshape(-1), got[name].reshape(-1)):
                    scale = max(abs(a), mpmath.mpf(1))
                    assert abs(a - b) / scale <= TOLERANCE, (method, name, a, b)


def _trig(ops) -> int:
    return ops.calls.get("sin", 0) + ops.calls.get("cos", 0)


# ------------------------------------------------------------------ Puma 560
@pytest.fixture(scope="module")
def puma():
    robot, models = _robot("puma560"), _models("puma560")
    candidates = route_candidates(robot, {"newton_euler": models["newton_euler"]},
                                  outputs=OUTPUTS + ("h",))
    return robot, models, candidates


def test_puma_every_route_equals_every_method(puma):
    robot, models, candidates = puma
    for output, routes in candidates.items():
        assert routes, output
        for route in routes:
            assert route.program is not None, (output, route.name, route.note)
            assert_program_equals(route.program, models, [output], robot, states=2)


def test_expansions_of_every_method_are_one_polynomial(puma):
    """The expanded M, C, G of the three methods are equal polynomials (the normal form
    modulo c² + s² = 1 is unique), so tau − F assembled as M·qdd + C·qd + G in the ring
    is the expansion of each method's own tau, and a closed form built once serves all."""
    from symdyn.dynamics.result import state_inputs as _inputs
    from symdyn.optimize.closed_form import expand_outputs
    robot, models, _ = puma
    cache: dict = {}
    programs = {}
    for method, dyn in models.items():
        terms = dyn.terms()
        inputs = _inputs(dyn)
        expansion = expand_outputs(inputs, {k: terms[k] for k in ("M", "C", "G")}, robot)
        direct = expand_outputs(inputs, {"tau": dyn.tau - dyn.F}, robot)
        m, c, g = (expansion.polys[k] for k in ("M", "C", "G"))
        n = robot.n
        tau = [expansion.ring.reduce(sum((m[i * n + j] * expansion.generator(dyn.qdd[j])
                                          + c[i * n + j] * expansion.generator(dyn.qd[j])
                                          for j in range(n)), g[i])) for i in range(n)]
        for assembled, expanded in zip(tau, direct.polys["tau"]):
            assert sp.expand(expansion.ring.to_expr(assembled)
                             - direct.ring.to_expr(expanded)) == 0, method
        programs[method] = expansion.closed_form(["C"], linear_in=dyn.qd, cse=False,
                                                 cache=cache)
    assert len(cache) == 1          # Lagrange's C (which held cos q1 before it cancelled) too
    assert_program_equals(programs["kane"], models, ["C"], robot, states=2)


@pytest.mark.parametrize("name", ["twolink", "stanford", "puma560", "cmu3", "ur5e",
                                  pytest.param("panda", marks=pytest.mark.slow),   # 7 joints
                                  pytest.param("generic4-standard", marks=pytest.mark.slow),
                                  "generic4-modified"])
def test_crba_program_is_every_methods_m(name):
    """The composite-rigid-body program (standard, modified and URDF frames, prismatic
    joints, motors, an axisymmetric end) equals M of every derivation, to 30 digits."""
    from symdyn.methods.crba_program import mass_matrix_program
    if name.startswith("generic"):
        import sys
        from pathlib import Path
        sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
        from generic_arms import generic_arm_text
        n, convention = int(name[7]), name.split("-")[1]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            robot = load_spec_text(generic_arm_text(n, convention=convention))
        models = {m: symdyn.derive(robot, m) for m in ("lagrange", "newton_euler")}
    else:
        robot, models = _robot(name), _models(name, ("lagrange", "newton_euler"))
    program = mass_matrix_program(robot)
    assert set(program.input_symbols) >= set(models["lagrange"].q)
    assert_program_equals(program, models, ["M"], robot, states=2)


def test_puma_tau_target():
    robot = _load("puma560")
    rigid = count_ops(tau_program(robot.without_motors()))
    assert rigid.div == 0
    assert _trig(rigid) <= TAU_RIGID["trig"]
    assert rigid.mul <= TAU_RIGID["mul"] and rigid.add <= TAU_RIGID["add"], rigid
    motor = count_ops(tau_program(robot, friction=False))
    assert motor.mul <= TAU_RIGID["mul"] + MOTOR_EXTRA, motor
    assert motor.add <= TAU_RIGID["add"] + MOTOR_EXTRA, motor
    assert motor.div == 0 and _trig(motor) <= TAU_RIGID["trig"]


def test_puma_matrix_targets(puma):
    robot, models, candidates = puma
    for name, limit in (("M", M_TOTAL), ("G", G_TOTAL), ("C", C_TOTAL)):
        ops = count_ops(cheapest_route(candidates[name]).program)
        assert ops.mul + ops.add <= limit, (name, ops)
        assert ops.div == 0


def test_puma_symbolic_parameters_target():
    robot = symbolic_inertial(_load("puma560"))
    assert len(robot.params) == 60
    ops = count_ops(tau_program(robot, motor=False, friction=False))
    assert ops.mul <= TAU_SYMBOLIC_MUL, ops
    assert ops.div == 0


def test_puma_symbolic_parameters_tau_equals_derivation():
    robot = symbolic_inertial(_load("puma560"))
    program = tau_program(robot, motor=False, friction=False)
    assert program.inputs["params"] == robot.params
    model = symdyn.derive(robot, "newton_euler")
    assert_program_equals(program, {"newton_euler": model}, ["tau"], robot, states=2)


def test_stanford_tau_below_kane_levinson():
    robot = _robot("stanford")
    ops = count_ops(tau_program(robot))
    assert ops.mul < STANFORD_KANE_LEVINSON["mul"] and ops.add < STANFORD_KANE_LEVINSON["add"]
    model = _derived("stanford", "kane")
    assert_program_equals(tau_program(robot), {"kane": model}, ["tau"], robot, states=2)


def test_puma_emission_program_selects_each_route(puma):
    robot, models, candidates = puma
    program = emission_program(robot, candidates=candidates)
    assert list(program.outputs) == list(OUTPUTS)
    assert program.outputs["M"].shape == (6, 6) and program.outputs["tau"].shape == (6, 1)
    for name in OUTPUTS:
        best = min(weighted_cost(r.ops) for r in candidates[name] if r.ops is not None)
        assert weighted_cost(count_ops(program.select(name))) == best, name
    assert_program_equals(program, {"kane": models["kane"]}, list(OUTPUTS), robot, states=2)


# ------------------------------------------------------------------ small robots
@pytest.mark.parametrize("name", ["twolink", "planar3", "polar",
                                  pytest.param("stanford", marks=pytest.mark.slow)])
def test_bundled_routes_equal_all_methods(name):
    robot, models = _robot(name), _models(name)
    candidates = route_candidates(robot, models, outputs=OUTPUTS + ("h",), passes=True)
    for output, routes in candidates.items():
        for route in routes:
            assert route.program is not None, (name, output, route.name, route.note)
            assert_program_equals(route.program, models, [output], robot)
    program = emission_program(robot, models)
    if robot.params:
        assert program.inputs["params"] == robot.params
    assert_program_equals(program, models, list(OUTPUTS), robot)


def _random_spec(draw) -> str:
    n = draw(st.integers(1, 3))
    convention = draw(st.sampled_from(["standard", "modified"]))
    number = st.sampled_from(["0", "0.1", "-0.2", "0.35", "pi/2", "-pi/2", "pi/3", "0"])
    rows = []
    for _ in range(n):
        joint = draw(st.sampled_from(["revolute", "revolute", "prismatic"]))
        a, alpha, d, theta = (draw(number) for _ in range(4))
        mass = draw(st.sampled_from(["0.5", "1", "2.5"]))
        com = [draw(st.sampled_from(["0", "0.1", "-0.05"])) for _ in range(3)]
        ixx, iyy, izz = (draw(st.sampled_from(["0.02", "0.03", "0.04"])) for _ in range(3))
        ixy = draw(st.sampled_from(["0", "0.001", "-0.002"]))
        extra = draw(st.sampled_from(["", ", motor: {inertia: 1e-4, gear: -20}, friction: "
                                          "{viscous: 1e-3, coulomb: [0.1, -0.2]}"]))
        rows.append(f"  - {{joint: {joint}, a: {a}, alpha: {alpha}, d: {d}, theta: {theta}, "
                    f"mass: {mass}, com: [{', '.join(com)}], "
                    f"inertia: [{ixx}, {iyy}, {izz}, {ixy}, 0, 0]{extra}}}")
    symbolic = draw(st.sampled_from(["", "", "parameters: symbolic\n"]))
    return (f"name: random_arm\nconvention: {convention}\n{symbolic}"
            "gravity: [0.5, -1, -9.81]\nlinks:\n" + "\n".join(rows) + "\n")


@pytest.mark.slow        # every route of six random arms, each derived twice
@given(st.data())
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_random_robots_every_route_equals_the_derivations(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_spec_text(_random_spec(data.draw), source="random.yaml")
    models = {method: symdyn.derive(robot, method) for method in ("newton_euler", "lagrange")}
    # Every route is built, the closed forms too: their budget of terms is a policy on
    # time (a random arm may go over it), not part of what is checked here.
    import symdyn.optimize.route_builders as routes_module
    with mock.patch.object(routes_module, "CLOSED_FORM_MIN_TERMS", 10 ** 7):
        candidates = route_candidates(robot, {"newton_euler": models["newton_euler"]},
                                      outputs=OUTPUTS + ("h",), passes=True)
    for output, routes in candidates.items():
        for route in routes:
            assert route.program is not None, (output, route.name, route.note)
            assert_program_equals(route.program, models, [output], robot, states=2)


def test_constant_matrix_still_gets_its_cse_route():
    """A one-link arm's M is a constant: its best route costs nothing, and the raw-size
    rule must still build the CSE route of each method (hypothesis found this arm)."""
    spec = ("name: one_link\nconvention: standard\ngravity: [0.5, -1, -9.81]\nlinks:\n"
            "  - {joint: revolute, a: 0.1, alpha: 0, d: 0, theta: 0, mass: 0.5, "
            "com: [0, 0, 0], inertia: [0.02, 0.02, 0.02, 0, 0, 0]}\n")
    robot = load_spec_text(spec, source="one_link.yaml")
    models = {method: symdyn.derive(robot, method) for method in ("newton_euler", "lagrange")}
    candidates = route_candidates(robot, {"newton_euler": models["newton_euler"]},
                                  outputs=("M",), passes=True)
    assert min(weighted_cost(r.ops) for r in candidates["M"] if r.ops is not None) == 0
    for route in candidates["M"]:
        assert route.program is not None, (route.name, route.note)
        assert_program_equals(route.program, models, ["M"], robot, states=2)


# ------------------------------------------------------------------ the pieces
def test_trig_ring_reduces_angle_sums():
    q2, q3 = sp.symbols("q2 q3")
    c2, s2, c3, s3, c23, s23 = sp.symbols("c2 s2 c3 s3 c23 s23")
    a2, a3 = _Angle(q2, c2, s2, (1,)), _Angle(q3, c3, s3, (2,))
    total = _Angle(q2 + q3, c23, s23, (1, 2), (a2, a3, 1))
    ring = TrigRing([a2, a3], [total], [sp.Symbol("qd1")])
    expr = sp.Symbol("qd1") * (s2 * c3 + c2 * s3) + c2 ** 2 + s2 ** 2
    assert ring.to_expr(ring.reduce(ring.to_poly(expr))) == sp.Symbol("qd1") * s23 + 1
    assert ring.to_expr(ring.reduce(ring.to_poly(c2 * c3 - s2 * s3))) == c23


def test_parallel_pairs():
    assert parallel_pairs(_load("puma560")) == [(1, 2, 1)]
    assert parallel_pairs(_load("planar3")) == [(0, 1, 1), (1, 2, 1)]
    assert parallel_pairs(_load("stanford")) == []


def test_polish_uses_angle_sums_and_value_numbering():
    robot = _load("planar3")
    q1, q2 = sp.symbols("q1 q2")
    qd1 = sp.Symbol("qd1")
    t0, t1, t2, t3 = sp.symbols("t0 t1 t2 t3")
    c1, s1, c2, s2 = (sp.Symbol(n, real=True) for n in ("c1", "s1", "c2", "s2"))
    program = Program({"q": (q1, q2, sp.Symbol("q3")), "qd": (qd1,)},
                      [(c1, sp.cos(q1)), (s1, sp.sin(q1)), (c2, sp.cos(q2)), (s2, sp.sin(q2)),
                       (t0, qd1 * c1), (t1, qd1 * s1), (t2, t0 * s2 + t1 * c2),
                       (t3, -(t0 ** 2) - t1 ** 2)],
                      {"y": sp.Matrix([t2, t3, qd1 ** 2])})
    polished = polish_program(program, robot)
    assert count_ops(polished).total < count_ops(program).total
    for q in ([0.3, -1.1, 0.2, 0.7], [2.0, 0.4, -0.5, -1.3]):
        values = dict(zip((q1, q2, sp.Symbol("q3"), qd1), q))
        a, b = program.evaluate(values)["y"], polished.evaluate(values)["y"]
        assert abs(a - b).max() < 1e-14


def test_closed_form_of_a_two_link_arm():
    robot, model = _robot("twolink"), _derived("twolink", "lagrange")
    inputs = {"q": tuple(model.q), "qd": tuple(model.qd), "qdd": tuple(model.qdd)}
    program = closed_form_program(inputs, {"M": model.M}, robot)
    assert count_ops(program).total <= count_ops(model.M).total
    assert_program_equals(program, {"lagrange": model}, ["M"], robot)


def test_merge_programs_keeps_each_route():
    robot = _load("twolink")
    programs = route_programs(robot)
    merged = merge_programs(programs)
    for name, program in programs.items():
        assert count_ops(merged.select(name)) == count_ops(program)


def test_axisymmetric_end_is_detected():
    puma = _load("puma560")
    assert axisymmetric_end(puma.links[-1], "standard")
    assert not axisymmetric_end(puma.links[1], "standard")
    # the same tau with and without the shortcut
    with_shortcut = inverse_dynamics_program(puma)
    without = inverse_dynamics_program(puma, axisymmetric=False)
    assert count_ops(with_shortcut).mul < count_ops(without).mul
    for state in random_states(puma, 2, seed=3):
        a = with_shortcut.evaluate(state)["tau"]
        b = without.evaluate(state)["tau"]
        assert abs(a - b).max() < 1e-12 * max(1.0, abs(a).max())


def test_fold_piecewise_constants():
    x = sp.Symbol("x")
    folded = fold_piecewise_constants(2 * sp.Piecewise((1, x > 0), (-3, True)))
    assert count_ops(folded).mul == 0
    assert folded.subs(x, 1) == 2 and folded.subs(x, -1) == -6


def test_solve_cost_grows_like_n_cubed():
    small, large = solve_cost(2), solve_cost(6)
    assert small.div == 2 and large.div == 6
    assert large.mul > 10 * small.mul
    assert solve_cost(3, "cholesky").calls["sqrt"] == 3


# ------------------------------------------------------------------ pruning rules
def _choices(candidates):
    return {out: (cheapest_route(routes).name, count_ops(cheapest_route(routes).program))
            for out, routes in candidates.items()}


@pytest.fixture(scope="module")
def polar_models():
    return _robot("polar"), _models("polar")


def test_pruning_keeps_the_unpruned_choice(polar_models):
    robot, models = polar_models
    pruned = route_candidates(robot, models)
    full = route_candidates(robot, models, prune=False)
    assert _choices(pruned) == _choices(full)
    # the sympy-margin rule did skip work here (e.g. tau: symengine's CSE of the
    # Lagrange form costs more than 1.25 times the newton_euler_program built first)
    notes = [r.note for routes in pruned.values() for r in routes]
    assert any("sympy CSE not tried" in note for note in notes)
    assert not any("not tried" in r.note for routes in full.values() for r in routes)


def test_c_closed_form_skipped_when_m_expands_over_its_share(polar_models, monkeypatch):
    """C holds about n times M's terms: past 1/n of C's budget M is not expanded for it."""
    import symdyn.optimize.route_builders as routes_module
    robot, models = polar_models
    monkeypatch.setattr(routes_module, "CLOSED_FORM_MIN_TERMS", 0)
    monkeypatch.setattr(routes_module, "CLOSED_FORM_TERMS_PER_OP", 0.05)
    monkeypatch.setattr(routes_module, "CLOSED_FORM_C_TERMS_PER_OP", 0.05)
    pruned = route_candidates(robot, models, outputs=("M", "C"))
    full = route_candidates(robot, models, outputs=("M", "C"), prune=False)
    closed = {out: next(r for r in routes if r.name.startswith("closed_form"))
              for out, routes in pruned.items()}
    assert closed["M"].program is None and "exceeds" in closed["M"].note
    assert closed["C"].program is None and closed["C"].note.startswith("not built: M expands to more than")
    assert _choices(pruned) == _choices(full)


def test_c_closed_form_needs_m_expansion_not_m_closed_form(polar_models, monkeypatch):
    """M's closed form over its own budget (the CRBA route is cheaper) still leaves C's."""
    import symdyn.optimize.route_builders as routes_module
    robot, models = polar_models
    monkeypatch.setattr(routes_module, "CLOSED_FORM_MIN_TERMS", 0)
    monkeypatch.setattr(routes_module, "CLOSED_FORM_TERMS_PER_OP", 0.05)
    candidates = route_candidates(robot, models, outputs=("M", "C"))
    closed = {out: next(r for r in routes if r.name.startswith("closed_form"))
              for out, routes in candidates.items()}
    assert closed["M"].program is None
    assert closed["C"].program is not None
    assert_program_equals(closed["C"].program, models, ["C"], robot, states=2)


@pytest.mark.parametrize("name", [pytest.param("puma560", marks=pytest.mark.slow), "stanford"])
def test_christoffel_symbols_of_m_are_every_methods_c(name):
    """C from M's expansion (ring derivatives, prismatic joints too) is the expansion of
    each method's own C, as polynomials."""
    from symdyn.dynamics.result import state_inputs as _inputs
    from symdyn.optimize.closed_form import christoffel_expansion, expand_outputs
    robot = _robot(name)
    for method in METHODS:
        dyn = _derived(name, method)
        inputs = _inputs(dyn)
        built = christoffel_expansion(expand_outputs(inputs, {"M": dyn.M}, robot),
                                      dyn.q, dyn.qd)
        direct = expand_outputs(inputs, {"C": dyn.C}, robot)
        for a, b in zip(built.polys["C"], direct.polys["C"]):
            assert sp.expand(built.ring.to_expr(a) - direct.ring.to_expr(b)) == 0, method


def test_c_closed_form_is_built_from_m(polar_models, monkeypatch):
    """C's closed form differentiates an expansion of M; the derived C is never expanded,
    and M is expanded once for M's route and C's (within the larger budget)."""
    import symdyn.optimize.route_builders as routes_module
    robot, models = polar_models
    expanded = []
    original = routes_module.expand_outputs
    monkeypatch.setattr(routes_module, "expand_outputs",
                        lambda inputs, outputs, *a, **kw: expanded.append(set(outputs))
                        or original(inputs, outputs, *a, **kw))
    candidates = route_candidates(robot, models, outputs=("M", "C"))
    assert expanded == [{"M"}]
    closed = next(r for r in candidates["C"] if r.name.startswith("closed_form"))
    assert_program_equals(closed.program, models, ["C"], robot, states=2)
    # C's route alone (another process, no M route) is the same route
    alone = route_candidates(robot, models, outputs=("C",))["C"]
    assert [(r.name, r.ops, r.note) for r in alone] == \
        [(r.name, r.ops, r.note) for r in candidates["C"]]


@pytest.mark.parametrize("name", ["twolink", "polar"])
def test_shared_expansion_gives_each_budget_its_own_outcome(name):
    """One expansion of M serves every budget: each get() is what expand_outputs with that
    max_terms gives, the same polynomials or TooLarge with the same message, whatever
    the order of the budgets and the budget the expansion was made with."""
    from symdyn.dynamics.result import state_inputs as _inputs
    from symdyn.optimize.closed_form import expand_outputs
    from symdyn.optimize.rewrites import ANGLE_SUMS
    from symdyn.optimize.route_builders import SharedExpansion
    from symdyn.optimize.trigring import TooLarge
    robot = _robot(name)
    dyn = _derived(name, "lagrange")
    inputs = _inputs(dyn)
    peak = [0]
    expand_outputs(inputs, {"M": dyn.M}, robot, peak=peak)
    assert peak[0] > 2
    budgets = [1, peak[0] - 1, peak[0], peak[0] + 5, None]

    def direct(budget):
        try:
            return expand_outputs(inputs, {"M": dyn.M}, robot, max_terms=budget).polys["M"]
        except TooLarge as exc:
            return str(exc)

    expected = {b: direct(b) for b in budgets}
    assert isinstance(expected[peak[0] - 1], str) and not isinstance(expected[peak[0]], str)
    for planned in ([], [1], [peak[0] - 1], [None], budgets):
        for order in (budgets, budgets[::-1]):
            shared = SharedExpansion(dyn, inputs, robot, ANGLE_SUMS, planned)
            for budget in order:
                try:
                    got = shared.get(budget).polys["M"]
                except TooLarge as exc:
                    got = str(exc)
                assert got == expected[budget], (planned, order, budget)
