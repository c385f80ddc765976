"""Optimal motions: trajectory optimisation on the robot's generated CasADi functions.

:func:`plan` finds a joint motion from *start* to *goal* (optionally through the waypoints
of a task file, keeping their times) that minimises

- ``"effort"``: ``∫ ‖τ‖² dt``;
- ``"energy"``: the energy the drives draw, ``∫ Σᵢ softplus_ε(τᵢ q̇ᵢ) dt`` with
  ``softplus_ε(p) = ε·ln(1 + exp(p/ε))``, a smooth ``max(p, 0)`` (at most ``ε·ln 2``
  above it; ``ε = energy_smoothing``, 0.05 W by default); a robot with a DC-motor
  ``actuator`` on every joint instead minimises the electrical energy
  ``∫ Σᵢ (Rᵢ iᵢ² + Kbᵢ Gᵢ q̇ᵢ iᵢ) dt`` with ``iᵢ = τᵢ / (Gᵢ Ktᵢ)``;
- ``"time"``: the duration, under the velocity and torque limits;

subject to the position, velocity and torque limits of the spec (or given ones).

Transcription: direct collocation with a piecewise-linear acceleration. The decision
variables are ``q, q̇, q̈`` at ``intervals + 1`` knots; between knots q̈ is linear, so q̇
is quadratic and q cubic, and the collocation constraints integrate that exactly,
``q̇ₖ₊₁ = q̇ₖ + h (q̈ₖ + q̈ₖ₊₁)/2`` (the trapezoidal rule) and
``qₖ₊₁ = qₖ + h q̇ₖ + h² (2 q̈ₖ + q̈ₖ₊₁)/6``. The torque is the generated inverse
dynamics ``τ(q, q̇, q̈)`` (:func:`symdyn.run.runtime.casadi_functions`, the SX graph
inlined into the problem) at every knot and every interval midpoint (on the cubic), so
the integrals are Simpson's rule per interval (the Hermite–Simpson quadrature) and an
acceleration zig-zag between knots cannot hide from the cost. The position, velocity
and torque limits hold at the knots and the midpoints. Between those
samples the planned torque is linear (as :func:`symdyn.simulate` plays a profile). Ipopt (``casadi.nlpsol``, exact Hessian) solves it, warm-started
from the quintic (:func:`symdyn.trajectory.jtraj`) or the waypoint spline.

The solution is re-checked: ``τ`` by inverse dynamics at ten times the knot density along
the planned (cubic) motion, against the planned linear torque profile; the largest
difference relative to the largest planned torque is :attr:`Plan.dynamics_residual`.

Examples
--------
>>> import symdyn
>>> p = symdyn.optimal.plan("twolink", [0, 0], [1, -1], duration=1.0, intervals=20,
...                         route="newton_euler")
>>> p.success, p.q.shape, bool(abs(p.q[-1, 0] - 1) < 1e-9)
(True, (41, 2), True)
"""

from __future__ import annotations

import os
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from symdyn.errors import PlanningError, SymdynError
from symdyn.robot.loader import load_robot
from symdyn.robot.spec import RobotSpec
from symdyn.run.runtime import casadi_functions
from symdyn.run.trajectory import Trajectory, jtraj
from symdyn.run.trajectory import load as load_trajectory

__all__ = ["plan", "Plan", "OBJECTIVES", "spec_limits", "cubic_coefficients",
           "DEFAULT_ENERGY_SMOOTHING", "RECHECK_DENSITY", "save", "spec_has_parameters"]

OBJECTIVES = ("effort", "energy", "time")

#: Width ε (W) of the softplus that smooths ``max(τ q̇, 0)`` in the energy objective.
DEFAULT_ENERGY_SMOOTHING = 0.05

#: Points per interval at which the solution is re-checked by inverse dynamics.
RECHECK_DENSITY = 10

#: Ipopt statuses that count as a solution.
_SOLVED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class Plan(Trajectory):
    """A planned motion: a :class:`~symdyn.run.trajectory.Trajectory` (sampled at the
    knots and the interval midpoints, ``2·intervals + 1`` samples; piecewise cubic between
    the knots, :attr:`breaks`) with its torques and how the solve went.

    Attributes
    ----------
    tau : ndarray (len(t), n)
        Inverse-dynamics torque at the samples (linear between them).
    objective_name : str
        ``"effort"``, ``"energy"`` (``"electrical energy"`` with motors) or ``"time"``.
    objective : float
        Its value as Ipopt minimised it: effort ∫‖τ‖²dt in N²·m²·s, energy in J, time in s.
    status : str
        Ipopt's return status (``"Solve_Succeeded"``, ``"Infeasible_Problem_Detected"``, …).
    success : bool
        Ipopt solved it (to its tolerance or the acceptable one).
    iterations : int
    solve_s : float
        Wall time of the Ipopt solve (building the problem not included).
    build_s : float
        Wall time of building the problem (loading the functions included).
    constraint_violation : float
        Largest violation of the constraints and bounds at the returned point.
    dynamics_residual : float
        Re-check: largest ``|τ_ID − τ_planned|`` at ``RECHECK_DENSITY`` points per interval,
        relative to the largest planned ``|τ|``.
    limits : dict
        The limits used: ``position`` (lower, upper), ``velocity``, ``torque`` ((n,) arrays,
        ``inf`` where none).
    """

    tau: np.ndarray
    objective_name: str
    objective: float
    status: str
    success: bool
    iterations: int
    solve_s: float
    build_s: float
    constraint_violation: float
    dynamics_residual: float
    limits: dict

    def resample(self, t) -> Trajectory:
        """The planned motion (a plain :class:`Trajectory`) at the times *t*."""
        t = np.asarray(t, dtype=float)
        q, qd, qdd = self.at(t)
        return Trajectory(t, q, qd, qdd, self.breaks, self.coeffs)

    def torque(self, t) -> np.ndarray:
        """The planned torque profile (linear between the knots) at the times *t*."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.stack([np.interp(t, self.t, self.tau[:, j]) for j in range(self.n)], axis=1)

    def summary(self) -> dict:
        """The numbers of the solve, JSON-ready (what ``symdyn plan --json`` prints)."""
        return {"objective": self.objective_name, "value": self.objective,
                "status": self.status, "success": self.success,
                "iterations": self.iterations, "solve_s": self.solve_s,
                "build_s": self.build_s, "duration": self.duration,
                "intervals": len(self.breaks) - 1,
                "constraint_violation": self.constraint_violation,
                "dynamics_residual": self.dynamics_residual,
                "tau_max": np.abs(self.tau).max(axis=0).tolist(),
                "qd_max": np.abs(self.qd).max(axis=0).tolist()}


def cubic_coefficients(h, q, qd, qdd) -> np.ndarray:
    """Coefficients (k, n, 6) of the cubics between knots with linear acceleration.

    *h* (k,) interval lengths; *q*, *qd*, *qdd* (k + 1, n) knot values. Quintic layout
    of :class:`~symdyn.run.trajectory.Trajectory` (the two top coefficients are zero).
    """
    h = np.asarray(h, dtype=float)[:, None]
    coeffs = np.zeros((len(h), q.shape[1], 6))
    coeffs[..., 0], coeffs[..., 1], coeffs[..., 2] = q[:-1], qd[:-1], qdd[:-1] / 2
    coeffs[..., 3] = (qdd[1:] - qdd[:-1]) / (6 * h)
    return coeffs


def _constant(value, what: str) -> float:
    if getattr(value, "free_symbols", None):
        raise SymdynError(f"the {what} depends on free parameters; substitute them first "
                          "(RobotSpec.substitute)")
    return float(value)


def spec_limits(robot: RobotSpec) -> dict:
    """The spec's position, velocity and torque limits as arrays, ``±inf`` where none.

    Examples
    --------
    >>> import symdyn
    >>> lim = spec_limits(symdyn.load_robot("panda"))
    >>> lim["torque"].tolist()
    [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
    """
    n = robot.n
    lower, upper = np.full(n, -np.inf), np.full(n, np.inf)
    velocity, torque = np.full(n, np.inf), np.full(n, np.inf)
    for j, link in enumerate(robot.links):
        if link.limits:
            lower[j], upper[j] = (_constant(x, f"position limit of joint {j + 1}")
                                  for x in link.limits)
        if link.velocity_limit is not None:
            velocity[j] = _constant(link.velocity_limit, f"velocity limit of joint {j + 1}")
        if link.torque_limit is not None:
            torque[j] = _constant(link.torque_limit, f"torque limit of joint {j + 1}")
    return {"position": (lower, upper), "velocity": velocity, "torque": torque}


def _chosen_limits(robot: RobotSpec, position, velocity, torque) -> dict:
    """The spec's limits with the given overrides (True: the spec's; False/None: none)."""
    n, spec = robot.n, spec_limits(robot)
    out = {}
    for key, given, unbounded in (("velocity", velocity, np.full(n, np.inf)),
                                  ("torque", torque, np.full(n, np.inf))):
        if given is True:
            out[key] = spec[key]
        elif given is False or given is None:
            out[key] = unbounded
        else:
            values = np.broadcast_to(np.asarray(given, dtype=float), (n,)).copy()
            if not np.all(values > 0):
                raise SymdynError(f"the {key} limits must be > 0, got {values.tolist()}")
            out[key] = values
    if position is True:
        out["position"] = spec["position"]
    elif position is False or position is None:
        out["position"] = (np.full(n, -np.inf), np.full(n, np.inf))
    else:
        lower, upper = (np.broadcast_to(np.asarray(x, dtype=float), (n,)).copy()
                        for x in position)
        if not np.all(lower < upper):
            raise SymdynError("position limits must be (lower, upper) with lower < upper")
        out["position"] = (lower, upper)
    return out


def _vector(value, n: int, what: str) -> np.ndarray:
    array = np.asarray(value, dtype=float).reshape(-1)
    if array.size != n or not np.all(np.isfinite(array)):
        raise SymdynError(f"{what} must be {n} finite numbers (one per joint), got "
                          f"{np.asarray(value).tolist()}")
    return array


def _outside(values, lower, upper, what: str, tol: float = 1e-9) -> None:
    """Refuse before solving: a point outside the position limits."""
    for j, (v, lo, hi) in enumerate(zip(values, lower, upper)):
        if v < lo - tol or v > hi + tol:
            raise PlanningError(f"{what}: joint {j + 1} at {v:.6g} is outside its position "
                                f"limits [{lo:.6g}, {hi:.6g}]; no motion can reach it",
                                status="outside_position_limits")


def _too_fast(values, velocity, what: str) -> None:
    for j, (v, vmax) in enumerate(zip(values, velocity)):
        if abs(v) > vmax * (1 + 1e-9):
            raise PlanningError(f"{what}: joint {j + 1} at {v:.6g} exceeds its velocity "
                                f"limit {vmax:.6g}", status="outside_velocity_limits")


def _knot_times(times: np.ndarray, intervals: int) -> tuple[np.ndarray, np.ndarray]:
    """Knot times with the waypoint *times* among them (intervals shared by length);
    returns ``(knots, index of each waypoint among the knots)``."""
    lengths = np.diff(times)
    per = np.maximum(1, np.round(intervals * lengths / lengths.sum()).astype(int))
    knots = [times[:1]]
    for i, count in enumerate(per):
        knots.append(np.linspace(times[i], times[i + 1], count + 1)[1:])
    return np.concatenate(knots), np.concatenate([[0], np.cumsum(per)])


def _waypoints(waypoints, n: int) -> tuple[np.ndarray, np.ndarray, Trajectory]:
    """Waypoint times and positions of a task (a file, a bundled task or a Trajectory)."""
    traj = waypoints if isinstance(waypoints, Trajectory) else \
        load_trajectory(waypoints, n=n)
    if traj.n != n:
        raise SymdynError(f"the waypoints have {traj.n} joints, the robot {n}")
    times = np.asarray(traj.breaks, dtype=float)
    points = np.vstack([traj.coeffs[:, :, 0], traj.at(times[-1])[0]])
    return times, points, traj


@contextmanager
def _stdout_to_stderr(active: bool):
    """Ipopt prints its log on file descriptor 1: send it to 2, keeping stdout for data."""
    if not active:
        yield
        return
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _motor_constants(robot: RobotSpec):
    """``(R, Kb, G, Kt)`` arrays when every joint has a DC-motor actuator, else None."""
    if not all(link.actuator is not None for link in robot.links):
        return None
    return tuple(np.array([_constant(getattr(link.actuator, key), f"actuator {key}")
                           for link in robot.links]) for key in ("R", "Kb", "gear", "Kt"))


def _midpoint(q, qd, qdd, qdd_next, h):
    """``(q, q̇, q̈)`` of the cubic (linear q̈) halfway through an interval of length *h*."""
    s = h / 2
    jerk = (qdd_next - qdd) / h
    return (q + qd * s + qdd * s ** 2 / 2 + jerk * s ** 3 / 6, qd + qdd * s + jerk * s ** 2 / 2,
            (qdd + qdd_next) / 2)


def _stage_functions(ca, tau_fn, n: int, objective: str | None, motors, smoothing: float):
    """The SX functions of one knot, ``(q, q̇, q̈) → (τ, integrand)``, and of one interval,
    ``(q, q̇, q̈ at both ends, h) → (τ and integrand at the midpoint, the 2n defects, q and q̇
    at the midpoint)``;
    mapped over the knots and intervals (*objective* None: no integrand)."""
    q, qd, qdd, q1, qd1, qdd1 = (ca.SX.sym(name, n) for name in
                                 ("q", "qd", "qdd", "q1", "qd1", "qdd1"))
    h = ca.SX.sym("h")

    def running(tau, speed):
        return ca.SX(0) if objective is None else \
            _running_cost(ca, objective, tau, speed, motors, smoothing)

    tau = tau_fn(q, qd, qdd)
    knot = ca.Function("knot", [q, qd, qdd], [tau, running(tau, qd)])
    qm, qdm, qddm = _midpoint(q, qd, qdd, qdd1, h)
    tau_mid = tau_fn(qm, qdm, qddm)
    defects = ca.vertcat(qd1 - qd - h * (qdd + qdd1) / 2,
                         q1 - q - h * qd - h ** 2 * (2 * qdd + qdd1) / 6)
    interval = ca.Function("interval", [q, qd, qdd, q1, qd1, qdd1, h],
                           [tau_mid, running(tau_mid, qdm), defects, qm, qdm])
    return knot, interval


def _running_cost(ca, objective: str, tau, qd, motors, smoothing: float):
    """The integrand at one knot (an SX expression)."""
    if objective == "effort":
        return ca.sumsqr(tau)
    if motors is not None:
        R, Kb, G, Kt = motors
        current = tau / (G * Kt)
        return ca.sum1(R * current ** 2 + Kb * G * qd * current)
    power = tau * qd
    # softplus_ε(p) = max(p, 0) + ε ln(1 + exp(-|p|/ε)): the same function, without overflow
    return ca.sum1(ca.fmax(power, 0) + smoothing * ca.log1p(ca.exp(-ca.fabs(power) / smoothing)))


def plan(robot, start=None, goal=None, duration: float | None = 2.0,
         objective: str = "effort", intervals: int = 50, *, waypoints=None,
         start_qd=None, goal_qd=None, position_limits=True, velocity_limit=True,
         torque_limit=True, energy_smoothing: float = DEFAULT_ENERGY_SMOOTHING,
         max_duration: float | None = None, route: str = "auto", verbose: bool = False,
         max_iter: int = 1000, tol: float = 1e-8,
         ipopt_options: dict | None = None, tau_function=None) -> Plan:
    """Plan an optimal motion by direct collocation and Ipopt (see the module text).

    Parameters
    ----------
    robot : str, Path or RobotSpec
        A bundled name, a spec path or a spec (numeric: no free parameters).
    start, goal : array (n,)
        Joint positions; with *waypoints* they default to its first and last waypoint.
    duration : float or None
        Motion time (s). With ``objective="time"`` it is the initial guess (None: the
        quintic slowed to the velocity limits, :func:`symdyn.trajectory.scale_to_limits`).
    objective : {"effort", "energy", "time"}
    intervals : int
        Collocation intervals (``intervals + 1`` knots).
    waypoints : str, Path or Trajectory, optional
        A task (the trajectory file format): the motion passes through its positions at
        its times (they become knots); *duration* is then the task's.
    start_qd, goal_qd : array (n,), optional
        Boundary velocities (default rest).
    position_limits, velocity_limit, torque_limit : True, False or values
        The spec's limits (True), none (False), or given ones: ``(lower, upper)`` for the
        positions, an (n,) array (or one number) for the others.
    energy_smoothing : float
        ε of the softplus in the mechanical energy objective (W).
    max_duration : float, optional
        Upper bound of the duration for ``objective="time"`` (default 20× the guess).
    route : str
        Which generated code (:func:`symdyn.run.runtime.load`'s routes).
    verbose : bool
        Print Ipopt's iteration log (on stderr).
    max_iter, tol, ipopt_options
        Ipopt's iteration limit and tolerance (also its constraint tolerance), and any
        other Ipopt options (``{"linear_solver": "ma57"}``).
    tau_function : casadi.Function, optional
        ``(q, q̇, q̈) → τ`` to use instead of the generated one (benchmarks/optimal.py
        solves the same problem on a generic recursive Newton–Euler graph this way).

    Returns
    -------
    Plan
        Whether or not Ipopt succeeded: see :attr:`Plan.success` and :attr:`Plan.status`.

    Raises
    ------
    PlanningError
        Before solving, when the request cannot be met: *start*, *goal* or a waypoint
        outside the position limits, a boundary velocity above its limit.
    SymdynError
        Bad arguments (unknown objective, wrong lengths, ``"time"`` without limits).

    Examples
    --------
    >>> import symdyn
    >>> fast = symdyn.optimal.plan("twolink", [0, 0], [1, 0], objective="time",
    ...     duration=None, intervals=20, velocity_limit=2.0, torque_limit=40.0,
    ...     route="newton_euler")
    >>> fast.success, bool(fast.duration < 1.0)
    (True, True)
    """
    import casadi as ca

    built = time.perf_counter()
    if objective not in OBJECTIVES:
        raise SymdynError(f"unknown objective {objective!r}; choose one of "
                          f"{', '.join(OBJECTIVES)}")
    if int(intervals) != intervals or intervals < 2:
        raise SymdynError(f"intervals must be an integer >= 2, got {intervals!r}")
    spec = robot if isinstance(robot, RobotSpec) else load_robot(robot)
    n = spec.n
    limits = _chosen_limits(spec, position_limits, velocity_limit, torque_limit)
    lower, upper = limits["position"]
    vmax, tmax = limits["velocity"], limits["torque"]
    qd0 = np.zeros(n) if start_qd is None else _vector(start_qd, n, "start_qd")
    qd1 = np.zeros(n) if goal_qd is None else _vector(goal_qd, n, "goal_qd")

    if waypoints is not None:
        times, points, guess = _waypoints(waypoints, n)
        for value, index, what in ((start, 0, "start"), (goal, -1, "goal")):
            if value is not None and not np.allclose(_vector(value, n, what), points[index]):
                raise SymdynError(f"{what} differs from the task's {'first' if index == 0 else 'last'} "
                                  "waypoint; leave it out to use the task's")
        if objective == "time":
            raise SymdynError("objective='time' frees the duration; a task keeps its "
                              "waypoint times (use effort or energy with waypoints)")
        knots, fixed = _knot_times(times, int(intervals))
        for k, point in zip(fixed, points):
            _outside(point, lower, upper, f"waypoint at t = {knots[k]:g} s")
        q_guess, qd_guess, qdd_guess = guess.at(knots)
    else:
        if start is None or goal is None:
            raise SymdynError("give start and goal (or waypoints)")
        q0, q1 = _vector(start, n, "start"), _vector(goal, n, "goal")
        _outside(q0, lower, upper, "start")
        _outside(q1, lower, upper, "goal")
        if objective == "time":
            if not (np.isfinite(vmax).any() or np.isfinite(tmax).any()):
                raise SymdynError("objective='time' needs velocity or torque limits (the "
                                  "spec has none; give velocity_limit= or torque_limit=)")
            if duration is None:
                from symdyn.run.trajectory import scale_to_limits
                slow = scale_to_limits(jtraj(q0, q1, np.linspace(0, 1, 201), qd0, qd1),
                                       np.where(np.isfinite(vmax), vmax, 1e6))
                duration = max(slow.duration, 0.1)
        if duration is None or not (np.isfinite(duration) and duration > 0):
            raise SymdynError(f"duration must be a positive number of seconds, got {duration!r}")
        knots = np.linspace(0.0, float(duration), int(intervals) + 1)
        fixed = np.array([0, int(intervals)])
        points = np.stack([q0, q1])
        guess = jtraj(q0, q1, knots, qd0, qd1)
        q_guess, qd_guess, qdd_guess = guess.q, guess.qd, guess.qdd
    _too_fast(qd0, vmax, "start_qd")
    _too_fast(qd1, vmax, "goal_qd")

    if tau_function is None:
        functions = casadi_functions(spec, route=route)
        if spec_has_parameters(functions):
            raise SymdynError(f"{spec.name} has free parameters; substitute them first "
                              "(RobotSpec.substitute)")
        tau_fn = functions["tau"]
    else:
        tau_fn = tau_function
    motors = _motor_constants(spec) if objective == "energy" else None
    count = len(knots)
    free_time = objective == "time"
    base = knots[-1] - knots[0]
    torque_rows = np.flatnonzero(np.isfinite(tmax)).tolist()
    speed_rows = np.flatnonzero(np.isfinite(vmax)).tolist()
    Q, QD, QDD = (ca.MX.sym(name, n, count) for name in ("q", "qd", "qdd"))
    T = ca.MX.sym("T") if free_time else None
    # interval lengths: fractions of the duration (free time) or the knots' own
    fractions = np.diff(knots)[None, :]
    h = T * fractions / base if free_time else ca.DM(fractions)
    knot, interval = _stage_functions(ca, tau_fn, n, None if free_time else objective,
                                      motors, energy_smoothing)
    tau_knots, run_knots = knot.map(count)(Q, QD, QDD)
    tau_mids, run_mids, defects, q_mids, qd_mids = interval.map(count - 1)(
        Q[:, :-1], QD[:, :-1], QDD[:, :-1], Q[:, 1:], QD[:, 1:], QDD[:, 1:], h)
    if free_time:
        cost = T
    else:   # Simpson's rule on every interval
        cost = ca.sum2(h / 6 * (run_knots[:, :-1] + 4 * run_mids + run_knots[:, 1:]))
    pieces, g_upper = [ca.vec(defects)], [np.zeros(2 * n * (count - 1))]
    if torque_rows:
        pieces += [ca.vec(tau_knots[torque_rows, :]), ca.vec(tau_mids[torque_rows, :])]
        g_upper += [np.tile(tmax[torque_rows], count), np.tile(tmax[torque_rows], count - 1)]
    if speed_rows:
        pieces.append(ca.vec(qd_mids[speed_rows, :]))
        g_upper.append(np.tile(vmax[speed_rows], count - 1))
    g_lower = [-bound for bound in g_upper]
    position_rows = np.flatnonzero(np.isfinite(lower) | np.isfinite(upper)).tolist()
    if position_rows:     # the cubic halfway between knots (the knots are bounded below)
        pieces.append(ca.vec(q_mids[position_rows, :]))
        g_lower.append(np.tile(np.where(np.isfinite(lower), lower, -1e20)[position_rows],
                               count - 1))
        g_upper.append(np.tile(np.where(np.isfinite(upper), upper, 1e20)[position_rows],
                               count - 1))
    g = ca.vertcat(*pieces)
    g_lower, g_upper = np.concatenate(g_lower), np.concatenate(g_upper)

    x = ca.vertcat(ca.vec(Q), ca.vec(QD), ca.vec(QDD), *([T] if free_time else []))
    big = 1e20
    q_lo, q_hi = (np.tile(np.where(np.isfinite(b), b, s * big)[:, None], (1, count))
                  for b, s in ((lower, -1), (upper, 1)))
    v_lo = np.tile(np.where(np.isfinite(vmax), -vmax, -big)[:, None], (1, count))
    v_hi = -v_lo
    for k, point in zip(fixed, points):
        q_lo[:, k] = q_hi[:, k] = point
    v_lo[:, 0] = v_hi[:, 0] = qd0
    v_lo[:, -1] = v_hi[:, -1] = qd1
    a_lo, a_hi = np.full((n, count), -big), np.full((n, count), big)
    x_lo = [q_lo.ravel("F"), v_lo.ravel("F"), a_lo.ravel("F")]
    x_hi = [q_hi.ravel("F"), v_hi.ravel("F"), a_hi.ravel("F")]
    x0 = [np.clip(q_guess.T, q_lo, q_hi).ravel("F"), np.clip(qd_guess.T, v_lo, v_hi).ravel("F"),
          qdd_guess.T.ravel("F")]
    if free_time:
        x_lo.append([1e-3 * base])
        x_hi.append([max_duration if max_duration is not None else 20 * base])
        x0.append([base])
    options = {"ipopt.max_iter": int(max_iter), "ipopt.tol": tol,
               "ipopt.constr_viol_tol": tol, "ipopt.print_level": 5 if verbose else 0,
               "ipopt.sb": "yes", "print_time": False,
               "expand": True}   # the MX of mapped stages inlined into one SX graph
    options.update({f"ipopt.{k}": v for k, v in (ipopt_options or {}).items()})
    solver = ca.nlpsol("plan", "ipopt", {"x": x, "f": cost, "g": g}, options)
    bounds = {"lbx": np.concatenate(x_lo), "ubx": np.concatenate(x_hi), "lbg": g_lower,
              "ubg": g_upper}
    build_s = time.perf_counter() - built
    started = time.perf_counter()
    with _stdout_to_stderr(verbose):
        solution = solver(x0=np.concatenate(x0), **bounds)
    solve_s = time.perf_counter() - started
    stats = solver.stats()
    return _result(spec, tau_fn, solution, stats, bounds, knots, free_time, n, count,
                   objective, motors, limits, solve_s, build_s)


def spec_has_parameters(functions: dict) -> bool:
    """Whether the generated functions take a ``params`` argument (free parameters)."""
    return functions["tau"].n_in() > 3


def _result(spec, tau_fn, solution, stats, bounds, knots, free_time, n, count, objective,
            motors, limits, solve_s, build_s) -> Plan:
    """The :class:`Plan` of an Ipopt solution, re-checked by inverse dynamics."""
    x = np.asarray(solution["x"]).ravel()
    g = np.asarray(solution["g"]).ravel()
    size = n * count
    q, qd, qdd = (x[i * size:(i + 1) * size].reshape(count, n) for i in range(3))
    t = knots.copy()
    if free_time:
        t = knots[0] + (knots - knots[0]) * x[-1] / (knots[-1] - knots[0])
    violation = max(float(np.max(np.maximum(bounds["lbx"] - x, 0), initial=0)),
                    float(np.max(np.maximum(x - bounds["ubx"], 0), initial=0)),
                    float(np.max(np.maximum(bounds["lbg"] - g, 0), initial=0)),
                    float(np.max(np.maximum(g - bounds["ubg"], 0), initial=0)))
    knot_times = t
    coeffs = cubic_coefficients(np.diff(knot_times), q, qd, qdd)
    motion = Trajectory(knot_times, q, qd, qdd, knot_times.copy(), coeffs)
    # the samples: knots and midpoints, where the problem evaluated the torque
    t = np.sort(np.concatenate([knot_times, (knot_times[1:] + knot_times[:-1]) / 2]))
    q, qd, qdd = motion.at(t)
    tau = np.asarray(tau_fn.map(len(t))(q.T, qd.T, qdd.T)).T
    dense = np.linspace(t[0], t[-1], RECHECK_DENSITY * (count - 1) + 1)
    dq, dqd, dqdd = motion.at(dense)
    dense_tau = np.asarray(tau_fn.map(len(dense))(dq.T, dqd.T, dqdd.T)).T
    planned = np.stack([np.interp(dense, t, tau[:, j]) for j in range(n)], axis=1)
    scale = max(float(np.abs(tau).max()), 1e-12)
    residual = float(np.abs(dense_tau - planned).max() / scale)
    name = "electrical energy" if motors is not None else objective
    status = stats.get("return_status", "unknown")
    return Plan(t=t, q=q, qd=qd, qdd=qdd, breaks=knot_times, coeffs=coeffs, tau=tau,
                objective_name=name, objective=float(solution["f"]), status=status,
                success=bool(stats.get("success", False)) or status in _SOLVED,
                iterations=int(stats.get("iter_count", -1)), solve_s=solve_s,
                build_s=build_s, constraint_violation=violation,
                dynamics_residual=residual, limits=limits)


def save(result: Plan, path, density: int = RECHECK_DENSITY) -> Path:
    """Write the planned motion as a trajectory file of dense ``samples:`` (see
    :func:`symdyn.run.trajectory.save_samples`), *density* samples per interval."""
    from symdyn.run.trajectory import save_samples
    dense = np.linspace(result.t[0], result.t[-1], density * (len(result.breaks) - 1) + 1)
    description = (f"planned by symdyn.optimal.plan: {result.objective_name} "
                   f"{result.objective:.6g}, Ipopt {result.status}")
    return save_samples(result.resample(dense), path, description=description)


