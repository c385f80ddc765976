"""symdyn.optimal.plan: optimal motions by collocation and Ipopt on the generated CasADi code.

The planned torques are checked against Pinocchio's ``rnea`` (tests/oracle/pin_model.py
builds the model from the same spec, armature included) at the planned (q, q̇, q̈); the
quintic's effort is computed by Pinocchio too, densely, so the comparison does not rest on
the planner's own quadrature. The plans are computed once per module.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest

import symdyn
from symdyn.errors import PlanningError, SymdynError
from symdyn.run.optimal import plan, save, spec_limits
from symdyn.run.trajectory import jtraj
from symdyn.run.trajectory import load as load_trajectory

PANDA_START = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.5])
PANDA_GOAL = np.array([1.2, 0.3, -0.6, -1.2, 0.8, 2.2, -0.4])
PUMA_START = np.zeros(6)
PUMA_GOAL = np.array([0.8, -0.5, 0.6, 0.5, 0.4, -0.3])
INFEASIBLE = ("Infeasible_Problem_Detected", "Restoration_Failed",
              "Maximum_Iterations_Exceeded", "Local_Infeasibility")


def _quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*args, **kwargs)


def frictionless_puma():
    """The bundled Puma 560 (motor inertia kept) without its friction."""
    robot = _quiet(symdyn.load_robot, "puma560")
    return replace(robot, links=tuple(replace(link, friction=None) for link in robot.links))


ROBOTS = {"panda": (lambda: symdyn.load_robot("panda"), PANDA_START, PANDA_GOAL),
          "puma560_frictionless": (frictionless_puma, PUMA_START, PUMA_GOAL)}


@pytest.fixture(scope="module")
def effort_plans():
    """Rest to rest in 2 s, minimum effort, 50 intervals, for each robot of ROBOTS."""
    plans = {}
    for name, (make, start, goal) in ROBOTS.items():
        robot = make()
        plans[name] = (robot, _quiet(plan, robot, start, goal, duration=2.0,
                                     objective="effort", intervals=50))
    return plans


def _rnea(pin, robot, q, qd, qdd):
    from oracle.pin_model import pin_model
    model, data = pin_model(robot)
    return np.array([pin.rnea(model, data, *state).copy() for state in zip(q, qd, qdd)])


@pytest.mark.parametrize("name", list(ROBOTS))
def test_effort_plan_converges_at_rest_at_both_ends(effort_plans, name):
    _, result = effort_plans[name]
    _, start, goal = ROBOTS[name]
    assert result.success, result.status
    assert result.status == "Solve_Succeeded"
    assert result.iterations > 0 and result.solve_s > 0
    assert result.constraint_violation < 1e-6
    np.testing.assert_allclose(result.q[0], start, atol=1e-9)
    np.testing.assert_allclose(result.q[-1], goal, atol=1e-9)
    np.testing.assert_allclose(result.qd[[0, -1]], 0, atol=1e-9)
    assert result.duration == pytest.approx(2.0)
    assert len(result.breaks) == 51 and len(result.t) == 101      # knots and midpoints
    # the cubic between knots: the re-check at 10x density stays within a few per cent
    assert result.dynamics_residual < 0.1


@pytest.mark.parametrize("name", list(ROBOTS))
def test_planned_torque_is_pinocchio_rnea(effort_plans, name, pin):
    robot, result = effort_plans[name]
    expected = _rnea(pin, robot, result.q, result.qd, result.qdd)
    scale = np.abs(expected).max()
    assert np.abs(result.tau - expected).max() <= 1e-6 * scale


@pytest.mark.parametrize("name", list(ROBOTS))
def test_limits_hold(effort_plans, name):
    robot, result = effort_plans[name]
    limits = spec_limits(robot)
    lower, upper = limits["position"]
    assert np.all(result.q >= lower - 1e-6) and np.all(result.q <= upper + 1e-6)
    assert np.all(np.abs(result.qd) <= limits["velocity"] + 1e-6)
    assert np.all(np.abs(result.tau) <= limits["torque"] + 1e-6)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_effort_is_at_most_the_quintics(effort_plans, name, pin):
    """∫‖τ‖² dt by Pinocchio on 2001 samples, of the plan and of the quintic (its warm start)."""
    robot, result = effort_plans[name]
    _, start, goal = ROBOTS[name]
    t = np.linspace(0, 2, 2001)

    def effort(traj):
        q, qd, qdd = traj.at(t)
        return np.trapezoid((_rnea(pin, robot, q, qd, qdd) ** 2).sum(axis=1), t)

    planned, quintic = effort(result), effort(jtraj(start, goal, t))
    assert planned <= quintic
    assert result.objective == pytest.approx(planned, rel=1e-2)   # Simpson on the knots


@pytest.fixture(scope="module")
def panda_minimum_time():
    return plan("panda", PANDA_START, PANDA_GOAL, objective="time", duration=None,
                intervals=30)


def test_minimum_time_rides_a_limit(panda_minimum_time):
    result = panda_minimum_time
    assert result.success, result.status
    limits = result.limits
    ratio = max((np.abs(result.qd) / limits["velocity"]).max(),
                (np.abs(result.tau) / limits["torque"]).max())
    assert 0.99 <= ratio <= 1 + 1e-6
    assert result.objective == pytest.approx(result.duration)
    assert 0 < result.duration < 2.0


@pytest.mark.slow     # 10-25 s: Ipopt proves infeasibility through its restoration phase
def test_effort_below_the_minimum_time_is_infeasible(panda_minimum_time):
    """5 % below the minimum time no motion keeps the limits; 5 % above, one does."""
    short = plan("panda", PANDA_START, PANDA_GOAL, duration=0.95 * panda_minimum_time.duration,
                 intervals=30, max_iter=300)
    assert not short.success
    assert short.status in INFEASIBLE
    assert short.constraint_violation > 1e-6
    longer = plan("panda", PANDA_START, PANDA_GOAL,
                  duration=1.05 * panda_minimum_time.duration, intervals=30)
    assert longer.success, longer.status


def test_goal_outside_the_limits_is_refused_before_solving():
    goal = PANDA_GOAL.copy()
    goal[3] = 0.5                                   # joint 4 is limited to [-3.1416, -0.4]
    with pytest.raises(PlanningError, match="goal: joint 4 at 0.5 is outside its position "
                                            "limits") as info:
        plan("panda", PANDA_START, goal)
    assert info.value.status == "outside_position_limits"
    with pytest.raises(PlanningError, match="start_qd: joint 1"):
        plan("panda", PANDA_START, PANDA_GOAL, start_qd=[5, 0, 0, 0, 0, 0, 0])


@pytest.mark.parametrize("kwargs, message", [
    ({"objective": "fast"}, "unknown objective 'fast'"),
    ({"intervals": 1}, "intervals must be an integer >= 2"),
    ({"duration": -1.0}, "duration must be a positive number"),
    ({"goal": [0, 0]}, "goal must be 7 finite numbers"),
    ({"torque_limit": -3.0}, "the torque limits must be > 0"),
])
def test_bad_arguments(kwargs, message):
    args = {"robot": "panda", "start": PANDA_START, "goal": PANDA_GOAL, **kwargs}
    with pytest.raises(SymdynError, match=message):
        plan(**args)


def test_minimum_time_needs_limits():
    with pytest.raises(SymdynError, match="needs velocity or torque limits"):
        plan("twolink", [0, 0], [1, 1], objective="time", route="newton_euler")


def test_waypoints_keep_their_times(tmp_path):
    task = tmp_path / "task.yaml"
    task.write_text("waypoints:\n  - {t: 0, q: [0, 0]}\n  - {t: 0.6, q: [0.5, -0.4]}\n"
                    "  - {t: 1.5, q: [1, 0.2]}\n")
    result = plan("twolink", waypoints=task, intervals=30, route="newton_euler")
    assert result.success, result.status
    for t, q in ((0.6, [0.5, -0.4]), (1.5, [1, 0.2])):
        k = int(np.argmin(np.abs(result.breaks - t)))
        assert result.breaks[k] == pytest.approx(t, abs=1e-12)
        np.testing.assert_allclose(result.at([t])[0][0], q, atol=1e-9)
    quintic = load_trajectory(task)
    t = np.linspace(0, 1.5, 1501)
    rt = symdyn.runtime.load("twolink", route="newton_euler", backend="numpy")

    def effort(traj):
        q, qd, qdd = traj.at(t)
        return np.trapezoid((rt.tau(q, qd, qdd) ** 2).sum(axis=1), t)

    assert effort(result) <= effort(quintic)


def test_energy_plan_draws_less_than_the_quintic():
    """Mechanical energy drawn, ∫Σmax(τq̇, 0)dt, by the analysis of both motions."""
    start, goal = [0, 0], [1.2, -0.8]
    result = plan("twolink", start, goal, duration=1.5, objective="energy", intervals=40,
                  route="newton_euler")
    assert result.success, result.status
    assert result.objective_name == "energy"
    t = np.linspace(0, 1.5, 3001)
    planned = symdyn.analyse("twolink", result.resample(t), route="newton_euler",
                             backend="numpy")
    quintic = symdyn.analyse("twolink", jtraj(start, goal, t), route="newton_euler",
                             backend="numpy")
    assert planned.energy_drawn.sum() < quintic.energy_drawn.sum()
    # softplus (ε = 0.05 W: at most 2·ε·ln2·T = 0.1 J above max) and Simpson's rule on
    # the knots and midpoints of a kinked integrand, against the dense trapezoid
    assert result.objective == pytest.approx(planned.energy_drawn.sum(), rel=0.05)


def test_electrical_energy_with_motors():
    """cmu3 has a DC-motor actuator on every joint: the energy objective is electrical."""
    robot = symdyn.load_robot("cmu3")
    result = plan(robot, [0, 0, 0], [0.6, -0.4, 0.5], duration=1.5, objective="energy",
                  intervals=30)
    assert result.success, result.status
    assert result.objective_name == "electrical energy"
    R, Kb, G, Kt = (np.array([float(getattr(link.actuator, k)) for link in robot.links])
                    for k in ("R", "Kb", "gear", "Kt"))
    current = result.tau / (G * Kt)
    power = (R * current ** 2 + Kb * G * result.qd * current).sum(axis=1)
    knots = result.t[::2]
    h = np.diff(knots)
    simpson = float(np.sum(h / 6 * (power[0:-1:2] + 4 * power[1::2] + power[2::2])))
    assert result.objective == pytest.approx(simpson, rel=1e-9)


def test_saved_plan_is_read_back(effort_plans, tmp_path):
    _, result = effort_plans["panda"]
    path = save(result, tmp_path / "plan.yaml")
    again = load_trajectory(path, n=7)
    assert len(again.t) == 501
    t = np.linspace(0, 2, 777)
    for got, want in zip(again.at(t), result.at(t)):     # the cubic reproduced exactly
        np.testing.assert_allclose(got, want, atol=1e-9)


def test_simulating_the_planned_torque_follows_the_plan():
    """Open loop: forward dynamics under the planned (linear) torque profile stays on the
    plan, closer as the intervals shrink (second order: 20 → 80 intervals, 16× less)."""
    errors = []
    for intervals in (20, 80):
        result = plan("twolink", [0, 0], [1, -1], duration=1.0, intervals=intervals,
                      route="newton_euler")
        sim = symdyn.simulate("twolink", 1.0, [0, 0], torque=(result.t, result.tau),
                              route="newton_euler", t_eval=result.t)
        errors.append(np.abs(sim.q - result.q).max())
    assert errors[1] < 0.01 and errors[1] < errors[0] / 8
