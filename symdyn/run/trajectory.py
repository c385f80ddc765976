"""Joint-space trajectories: quintic segments, via points, time scaling, task files.

A :class:`Trajectory` is a piecewise quintic polynomial in time (breakpoints and
per-segment coefficients) together with its samples ``t, q, qd, qdd`` (arrays of
shape ``(len(t), n)``).

- :func:`jtraj` — one quintic from ``q0`` to ``q1`` with the semantics of Corke's
  toolbox ``jtraj`` (zero end velocities and accelerations unless given; ``t``
  an array of times or a number of samples over unit time).
- :func:`via` — quintic segments through waypoints, at rest at the first and the
  last, with velocity, acceleration, jerk and snap continuous through the others
  (the complete quintic interpolating spline: one banded linear solve).
- :func:`scale_to_limits` — the same path slowed down uniformly until every joint
  keeps within given speed and acceleration limits.
- :func:`load` — a ``task.yaml`` waypoint file (docs/design.md):
  ``waypoints: [{t: 0, q: [...]}, ...]``, ``sample_rate`` in Hz (default 1000).
  Values may be numbers or restricted expressions (``pi/2``). Or dense
  ``samples: {t: [...], q: [[..], ...], qd: [...], qdd: [...]}`` (a planned motion, as
  :func:`save_samples` writes it): quintic Hermite segments between the samples
  (:func:`from_samples`).

Examples
--------
>>> import numpy as np
>>> traj = jtraj([0, 0], [1, -1], np.linspace(0, 2, 5))
>>> traj.q.shape, float(traj.q[-1, 0]), float(traj.qd[0, 1])
((5, 2), 1.0, 0.0)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from symdyn.errors import SpecError

__all__ = ["Trajectory", "jtraj", "via", "scale_to_limits", "load", "bundled_tasks",
           "from_samples", "save_samples",
           "quintic_coefficients",
           "DEFAULT_SAMPLE_RATE"]

DEFAULT_SAMPLE_RATE = 1000.0
_MAX_SAMPLES = 20_000_000


def quintic_coefficients(q0, qd0, qdd0, q1, qd1, qdd1, duration) -> np.ndarray:
    """Coefficients ``c[..., k]`` of ``q(s) = Σ c_k s^k`` on ``0 ≤ s ≤ duration``.

    The unique quintic with the given position, velocity and acceleration at
    both ends (arrays broadcast; the last axis of the result has 6 entries).
    """
    q0, qd0, qdd0, q1, qd1, qdd1 = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (q0, qd0, qdd0, q1, qd1, qdd1)))
    T = float(duration)
    dq = q1 - q0
    c0, c1, c2 = q0, qd0, qdd0 / 2
    c3 = (20 * dq - (8 * qd1 + 12 * qd0) * T - (3 * qdd0 - qdd1) * T ** 2) / (2 * T ** 3)
    c4 = (-30 * dq + (14 * qd1 + 16 * qd0) * T + (3 * qdd0 - 2 * qdd1) * T ** 2) / (2 * T ** 4)
    c5 = (12 * dq - 6 * (qd1 + qd0) * T - (qdd0 - qdd1) * T ** 2) / (2 * T ** 5)
    return np.stack([c0, c1, c2, c3, c4, c5], axis=-1)


def _evaluate(coeffs: np.ndarray, s: np.ndarray, order: int) -> np.ndarray:
    """Derivative *order* of the quintics ``coeffs`` (m, n, 6) at local times s (m,)."""
    out = np.zeros(coeffs.shape[:-1])
    for k in range(5, order - 1, -1):
        factor = np.prod(np.arange(k - order + 1, k + 1)) if order else 1.0
        out = out * s[:, None] + factor * coeffs[..., k]
    return out


@dataclass(frozen=True)
class Trajectory:
    """A sampled piecewise-quintic joint trajectory.

    Attributes
    ----------
    t : ndarray (m,)
    q, qd, qdd : ndarray (m, n)
    breaks : ndarray (k + 1,)
        Segment boundaries in time.
    coeffs : ndarray (k, n, 6)
        ``q_j(t) = Σ coeffs[i, j, p] (t − breaks[i])^p`` on segment i.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    breaks: np.ndarray
    coeffs: np.ndarray

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.q.shape[1]

    @property
    def duration(self) -> float:
        """Time from the first to the last breakpoint."""
        return float(self.breaks[-1] - self.breaks[0])

    def at(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` at the times *t* (held constant outside the breakpoints)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tc = np.clip(t, self.breaks[0], self.breaks[-1])
        index = np.clip(np.searchsorted(self.breaks, tc, side="right") - 1, 0,
                        len(self.coeffs) - 1)
        s = tc - self.breaks[index]
        coeffs = self.coeffs[index]
        q = _evaluate(coeffs, s, 0)
        outside = (t < self.breaks[0]) | (t > self.breaks[-1])
        qd, qdd = _evaluate(coeffs, s, 1), _evaluate(coeffs, s, 2)
        qd[outside] = 0.0
        qdd[outside] = 0.0
        return q, qd, qdd

    def resample(self, t) -> "Trajectory":
        """The same path sampled at the times *t*."""
        t = np.asarray(t, dtype=float)
        q, qd, qdd = self.at(t)
        return replace(self, t=t, q=q, qd=qd, qdd=qdd)

    def extrema(self) -> tuple[np.ndarray, np.ndarray]:
        """Exact largest ``|qd|`` and ``|qdd|`` per joint over the whole path (n,), (n,).

        From the roots of the next derivative on every segment, not from the samples.
        """
        speed = np.zeros(self.n)
        accel = np.zeros(self.n)
        for i, seg in enumerate(self.coeffs):
            length = self.breaks[i + 1] - self.breaks[i]
            for j in range(self.n):
                c = seg[j]
                d1 = np.polynomial.Polynomial(c).deriv(1)
                d2, d3 = d1.deriv(1), d1.deriv(2)
                for poly, nxt, store in ((d1, d2, speed), (d2, d3, accel)):
                    cands = [0.0, length] + [r.real for r in nxt.roots()
                                             if abs(r.imag) < 1e-12 and 0 <= r.real <= length]
                    store[j] = max(store[j], max(abs(poly(s)) for s in cands))
        return speed, accel


def _times(t) -> tuple[np.ndarray, float, float]:
    """Sample times, start and duration from jtraj's ``t`` (an array or a count)."""
    if np.isscalar(t) and float(t) == int(t) and not isinstance(t, float):
        count = int(t)
        if count < 2:
            raise ValueError("jtraj needs at least 2 samples")
        return np.linspace(0.0, 1.0, count), 0.0, 1.0
    times = np.asarray(t, dtype=float).reshape(-1)
    if times.size < 2 or np.any(np.diff(times) <= 0) or not np.all(np.isfinite(times)):
        raise ValueError("jtraj needs an increasing array of at least 2 finite times")
    return times, float(times[0]), float(times[-1] - times[0])


def _vector(value, n: int | None, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=float).reshape(-1)
    if n is not None and array.size != n:
        raise ValueError(f"{name} must have {n} entries, got {array.size}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite")
    return array


def jtraj(q0, q1, t, qd0=None, qd1=None, qdd0=None, qdd1=None) -> Trajectory:
    """Quintic joint trajectory from *q0* to *q1* (toolbox ``jtraj`` semantics).

    Parameters
    ----------
    q0, q1 : array (n,)
    t : int or array
        Number of samples over unit time, or the sample times (the segment runs
        from ``t[0]`` to ``t[-1]``).
    qd0, qd1 : array (n,), optional
        End velocities (default zero), in units per the time unit of *t*.
    qdd0, qdd1 : array (n,), optional
        End accelerations (default zero; the toolbox has no such option).

    Returns
    -------
    Trajectory

    Examples
    --------
    >>> traj = jtraj([0.0], [1.0], 11)
    >>> round(float(traj.q[5, 0]), 12), round(float(traj.qd[5, 0]), 12)
    (0.5, 1.875)
    """
    q0 = _vector(q0, None, "q0")
    n = q0.size
    q1 = _vector(q1, n, "q1")
    zero = np.zeros(n)
    ends = [zero if v is None else _vector(v, n, name)
            for v, name in ((qd0, "qd0"), (qd1, "qd1"), (qdd0, "qdd0"), (qdd1, "qdd1"))]
    times, start, duration = _times(t)
    coeffs = quintic_coefficients(q0, ends[0], ends[2], q1, ends[1], ends[3], duration)
    breaks = np.array([start, start + duration])
    traj = Trajectory(times, *(np.empty((0, n)),) * 3, breaks, coeffs[None])
    return traj.resample(times)


def _spline_knots(times: np.ndarray, points: np.ndarray):
    """Velocities and accelerations at the knots of the complete quintic spline.

    Rest (zero velocity and acceleration) at both ends; at every interior knot
    the jerk and the snap of the two neighbouring segments agree. The knot
    values are linear in the unknowns, so the system is assembled from the
    affine map of the unknowns to the jerk/snap mismatches.
    """
    k, n = points.shape
    inner = k - 2
    v = np.zeros((k, n))
    a = np.zeros((k, n))
    if inner <= 0:
        return v, a
    durations = np.diff(times)

    def mismatch(vi, ai):
        vv = np.zeros((k, vi.shape[1]))
        aa = np.zeros((k, vi.shape[1]))
        vv[1:-1], aa[1:-1] = vi, ai
        res = []
        for j in range(1, k - 1):
            left = quintic_coefficients(points[j - 1], vv[j - 1], aa[j - 1], points[j], vv[j],
                                        aa[j], durations[j - 1])
            right = quintic_coefficients(points[j], vv[j], aa[j], points[j + 1], vv[j + 1],
                                         aa[j + 1], durations[j])
            T = durations[j - 1]
            jerk_l = 6 * left[..., 3] + 24 * left[..., 4] * T + 60 * left[..., 5] * T ** 2
            snap_l = 24 * left[..., 4] + 120 * left[..., 5] * T
            res += [jerk_l - 6 * right[..., 3], snap_l - 24 * right[..., 4]]
        return np.stack(res)                      # (2·inner, n)

    base = mismatch(np.zeros((inner, n)), np.zeros((inner, n)))
    columns = []
    for m in range(2 * inner):
        unit = np.zeros(2 * inner)
        unit[m] = 1.0
        # Evaluate with points fixed; subtract base for the linear part (same for all joints).
        vi = np.repeat(unit[:inner, None], n, axis=1)
        ai = np.repeat(unit[inner:, None], n, axis=1)
        columns.append((mismatch(vi, ai) - base)[:, 0])
    matrix = np.stack(columns, axis=1)
    solution = np.linalg.solve(matrix, -base)      # (2·inner, n)
    v[1:-1], a[1:-1] = solution[:inner], solution[inner:]
    return v, a


def via(times, points, sample_rate: float = DEFAULT_SAMPLE_RATE) -> Trajectory:
    """Quintic segments through waypoints, continuous up to the snap.

    Parameters
    ----------
    times : array (k,)
        Increasing waypoint times.
    points : array (k, n)
        Joint positions at the waypoints.
    sample_rate : float
        Samples per time unit (Hz); the samples include both ends.

    Returns
    -------
    Trajectory
        At rest at the first and last waypoint; velocity, acceleration, jerk and
        snap continuous through the others (for two waypoints, :func:`jtraj`).

    Examples
    --------
    >>> traj = via([0, 1, 3], [[0.0], [1.0], [0.0]], sample_rate=100)
    >>> len(traj.t), float(traj.q[100, 0])
    (301, 1.0)
    """
    times = _vector(times, None, "times")
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[0] != times.size:
        raise ValueError(f"points must have shape ({times.size}, n), got {points.shape}")
    if times.size < 2 or np.any(np.diff(times) <= 0):
        raise ValueError("waypoint times must increase and there must be at least 2")
    if not (np.isfinite(sample_rate) and sample_rate > 0):
        raise ValueError("sample_rate must be positive")
    v, a = _spline_knots(times, points)
    coeffs = np.stack([quintic_coefficients(points[i], v[i], a[i], points[i + 1], v[i + 1],
                                            a[i + 1], times[i + 1] - times[i])
                       for i in range(times.size - 1)])
    count = int(round((times[-1] - times[0]) * sample_rate)) + 1
    if count > _MAX_SAMPLES:
        raise ValueError(f"{count} samples is more than {_MAX_SAMPLES}; lower sample_rate")
    samples = np.linspace(times[0], times[-1], max(count, 2))
    n = points.shape[1]
    traj = Trajectory(samples, *(np.empty((0, n)),) * 3, times.copy(), coeffs)
    return traj.resample(samples)


def scale_to_limits(traj: Trajectory, qd_max, qdd_max=None) -> Trajectory:
    """The same path, slowed uniformly so that ``|qd| ≤ qd_max`` and ``|qdd| ≤ qdd_max``.

    Time is stretched by ``k = max(1, max_j |qd_j|/qd_max_j, sqrt(max_j |qdd_j|/qdd_max_j))``
    (exact extrema, :meth:`Trajectory.extrema`): velocities scale by 1/k,
    accelerations by 1/k². A path already within its limits is returned as it
    is. The samples keep their rate (the count grows by k).

    Examples
    --------
    >>> fast = jtraj([0.0], [1.0], np.linspace(0, 1, 11))
    >>> slow = scale_to_limits(fast, qd_max=[0.5])
    >>> round(slow.duration, 6), round(float(slow.extrema()[0][0]), 6)
    (3.75, 0.5)
    """
    n = traj.n
    qd_max = np.broadcast_to(np.asarray(qd_max, dtype=float), (n,))
    speed, accel = traj.extrema()
    factor = max(1.0, float(np.max(speed / qd_max)))
    if qdd_max is not None:
        qdd_max = np.broadcast_to(np.asarray(qdd_max, dtype=float), (n,))
        factor = max(factor, float(np.sqrt(np.max(accel / qdd_max))))
    if np.any(qd_max <= 0) or (qdd_max is not None and np.any(qdd_max <= 0)):
        raise ValueError("limits must be positive")
    if factor == 1.0:
        return traj
    start = traj.breaks[0]
    breaks = start + (traj.breaks - start) * factor
    powers = factor ** -np.arange(6)
    coeffs = traj.coeffs * powers
    rate = (len(traj.t) - 1) / max(traj.t[-1] - traj.t[0], 1e-300)
    count = int(round((breaks[-1] - breaks[0]) * rate)) + 1
    samples = np.linspace(breaks[0], breaks[-1], max(count, 2))
    return Trajectory(samples, traj.q[:0], traj.qd[:0], traj.qdd[:0], breaks,
                      coeffs).resample(samples)


# ------------------------------------------------------------- task files
def _number(ctx: str, raw, field: str) -> float:
    from symdyn.robot.expressions import ExpressionError, parse_expression
    if isinstance(raw, bool):
        raise SpecError(f"expected a number, got {raw!r}", source=ctx, field=field)
    if isinstance(raw, (int, float)):
        value = float(raw)
    elif isinstance(raw, str):
        try:
            expr = parse_expression(raw)
        except ExpressionError as exc:
            raise SpecError(f"{exc}", source=ctx, field=field) from None
        if expr.free_symbols:
            raise SpecError(f"expected a number, got the symbol(s) in {raw!r}", source=ctx,
                            field=field)
        value = float(expr)
    else:
        raise SpecError(f"expected a number, got {type(raw).__name__}", source=ctx,
                        field=field)
    if not np.isfinite(value):
        raise SpecError("expected a finite number", source=ctx, field=field)
    return value


def bundled_tasks() -> list[str]:
    """Names of the trajectory files shipped in ``symdyn/tasks/``."""
    from importlib import resources
    folder = resources.files("symdyn") / "tasks"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml")) \
        if folder.is_dir() else []


def _bundled_task(path):
    from importlib import resources
    text = str(path)
    if "/" not in text and "\\" not in text and not text.endswith((".yaml", ".yml")) \
            and text in bundled_tasks():
        return Path(str(resources.files("symdyn") / "tasks" / f"{text}.yaml"))
    return path


def load(path, n: int | None = None) -> Trajectory:
    """Read a waypoint file and return its sampled trajectory.

    Parameters
    ----------
    path : str or Path
        A bundled task name (:func:`bundled_tasks`, e.g. ``irb140_table1_30s``) or a
        YAML file: ``waypoints: [{t: 0, q: [...]}, ...]``, optional ``sample_rate``
        (Hz, default 1000), optional ``units: deg`` (angles in degrees),
        optional ``description``.
    n : int, optional
        Required number of joints.

    Raises
    ------
    SpecError
        Naming the file and the field (``waypoints[3].q``) for every bad entry.
    """
    import yaml
    path = _bundled_task(path)
    source = Path(path).name
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise SpecError(f"cannot read the trajectory file: {exc.strerror or exc}",
                        source=str(path)) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SpecError(f"not valid YAML: {str(exc).splitlines()[0]}", source=source) from None
    if isinstance(data, dict) and "samples" in data:
        return _read_samples(data, source, n)
    if not isinstance(data, dict) or "waypoints" not in data:
        raise SpecError("a trajectory file is a mapping with a waypoints list or samples",
                        source=source)
    unknown = sorted(set(data) - {"waypoints", "sample_rate", "units", "description"})
    if unknown:
        raise SpecError(f"unknown field(s) {', '.join(map(str, unknown))}; allowed are "
                        "waypoints, sample_rate, units, description", source=source)
    units = data.get("units", "rad")
    if units not in ("rad", "deg"):
        raise SpecError(f"units must be rad or deg, got {units!r}", source=source,
                        field="units")
    rate = _number(source, data.get("sample_rate", DEFAULT_SAMPLE_RATE), "sample_rate")
    if rate <= 0:
        raise SpecError("sample_rate must be > 0 (Hz)", source=source, field="sample_rate")
    raw = data["waypoints"]
    if not isinstance(raw, list) or len(raw) < 2:
        raise SpecError("waypoints must be a list of at least 2 entries {t: .., q: [..]}",
                        source=source, field="waypoints")
    times, points = [], []
    for k, entry in enumerate(raw):
        where = f"waypoints[{k}]"
        if not isinstance(entry, dict) or set(entry) != {"t", "q"}:
            raise SpecError("each waypoint is {t: time, q: [joint values]}", source=source,
                            field=where)
        times.append(_number(source, entry["t"], f"{where}.t"))
        q = entry["q"]
        if not isinstance(q, list) or not q:
            raise SpecError("q must be a list of joint values", source=source,
                            field=f"{where}.q")
        points.append([_number(source, v, f"{where}.q[{i}]") for i, v in enumerate(q)])
        if len(points[-1]) != len(points[0]):
            raise SpecError(f"has {len(points[-1])} joint values, the first waypoint "
                            f"{len(points[0])}", source=source, field=f"{where}.q")
        if k and times[-1] <= times[-2]:
            raise SpecError("waypoint times must increase", source=source, field=f"{where}.t")
    if n is not None and len(points[0]) != n:
        raise SpecError(f"the waypoints have {len(points[0])} joint values, the robot has "
                        f"{n} joints", source=source, field="waypoints")
    points = np.array(points)
    if units == "deg":
        points = np.deg2rad(points)
    if (times[-1] - times[0]) * rate + 1 > _MAX_SAMPLES:
        raise SpecError(f"more than {_MAX_SAMPLES} samples; lower sample_rate",
                        source=source, field="sample_rate")
    return via(times, points, sample_rate=rate)


# ------------------------------------------------------------ dense samples
def from_samples(t, q, qd, qdd) -> Trajectory:
    """The trajectory through dense samples: one quintic per interval matching q, q̇ and
    q̈ at both ends (so a piecewise cubic or quintic is reproduced exactly).

    Examples
    --------
    >>> fine = jtraj([0.0], [1.0], np.linspace(0, 2, 5))
    >>> again = from_samples(fine.t, fine.q, fine.qd, fine.qdd)
    >>> bool(np.allclose(again.at([0.7])[0], fine.at([0.7])[0]))
    True
    """
    t = np.asarray(t, dtype=float)
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    h = np.diff(t)[:, None]
    # each interval in its own unit time s = (t - t_i)/h_i, then scaled back by h_i^k
    unit = quintic_coefficients(q[:-1], qd[:-1] * h, qdd[:-1] * h ** 2, q[1:], qd[1:] * h,
                                qdd[1:] * h ** 2, 1.0)
    coeffs = unit / h[..., None] ** np.arange(6)
    return Trajectory(t, q, qd, qdd, t.copy(), coeffs)


def save_samples(traj: Trajectory, path, description: str | None = None) -> Path:
    """Write *traj*'s samples as a trajectory file ``samples: {t, q, qd, qdd}``
    (read back by :func:`load`), full double precision.

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "quintic.yaml")
    >>> traj = jtraj([0.0, 1.0], [1.0, 0.0], np.linspace(0, 1, 11))
    >>> _ = save_samples(traj, path)
    >>> bool(np.array_equal(load(path).q, traj.q))
    True
    """
    import yaml
    data = {}
    if description:
        data["description"] = description
    data["samples"] = {"t": [float(x) for x in traj.t],
                       **{key: [[float(x) for x in row] for row in getattr(traj, key)]
                          for key in ("q", "qd", "qdd")}}
    path = Path(path)
    path.write_text(yaml.safe_dump(data, sort_keys=False, default_flow_style=None,
                                   width=1000), encoding="utf-8")
    return path


def _read_samples(data: dict, source: str, n: int | None) -> Trajectory:
    """``samples: {t, q, qd, qdd}`` of a trajectory file, validated."""
    unknown = sorted(set(data) - {"samples", "description"})
    if unknown:
        raise SpecError(f"unknown field(s) {', '.join(map(str, unknown))} beside samples; "
                        "allowed is description", source=source)
    raw = data["samples"]
    keys = ("t", "q", "qd", "qdd")
    if not isinstance(raw, dict) or set(raw) != set(keys):
        got = ", ".join(map(str, raw)) if isinstance(raw, dict) else type(raw).__name__
        raise SpecError(f"samples is a mapping of t, q, qd, qdd; got {got}", source=source,
                        field="samples")
    times = raw["t"]
    if not isinstance(times, list) or len(times) < 2:
        raise SpecError("t must be a list of at least 2 times", source=source,
                        field="samples.t")
    t = np.array([_number(source, v, f"samples.t[{i}]") for i, v in enumerate(times)])
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        raise SpecError(f"times must increase: t[{bad[0] + 1}] = {t[bad[0] + 1]:g} after "
                        f"{t[bad[0]]:g}", source=source, field=f"samples.t[{bad[0] + 1}]")
    arrays = {}
    for key in keys[1:]:
        rows = raw[key]
        if not isinstance(rows, list) or len(rows) != len(t):
            count = len(rows) if isinstance(rows, list) else type(rows).__name__
            raise SpecError(f"needs {len(t)} rows (one per time), got {count}",
                            source=source, field=f"samples.{key}")
        width = n if n is not None else (len(rows[0]) if isinstance(rows[0], list) else 0)
        values = []
        for i, row in enumerate(rows):
            if not isinstance(row, list) or len(row) != width or not row:
                raise SpecError(f"each row has {width} joint values (the robot's joints), "
                                f"got {row!r:.60}", source=source, field=f"samples.{key}[{i}]")
            values.append([_number(source, v, f"samples.{key}[{i}][{j}]")
                           for j, v in enumerate(row)])
        arrays[key] = np.array(values)
    return from_samples(t, arrays["q"], arrays["qd"], arrays["qdd"])
