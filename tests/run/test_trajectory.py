"""Trajectories: quintic boundary conditions, the toolbox's jtraj, via points, scaling, files."""

from __future__ import annotations

import numpy as np
import pytest

from symdyn.errors import SpecError
from symdyn.run import trajectory as tr
from symdyn.run.trajectory import _evaluate


def test_quintic_boundary_conditions(rng):
    q0, q1, v0, v1, a0, a1 = (rng.uniform(-2, 2, 3) for _ in range(6))
    traj = tr.jtraj(q0, q1, np.linspace(1.0, 3.5, 41), qd0=v0, qd1=v1, qdd0=a0, qdd1=a1)
    for got, want in ((traj.q[0], q0), (traj.q[-1], q1), (traj.qd[0], v0), (traj.qd[-1], v1),
                      (traj.qdd[0], a0), (traj.qdd[-1], a1)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    # the derivatives are those of q: compare with central differences of the samples
    fine = traj.resample(np.linspace(1.0, 3.5, 25001))
    h = fine.t[1] - fine.t[0]
    np.testing.assert_allclose(np.gradient(fine.q, h, axis=0)[1:-1], fine.qd[1:-1], atol=1e-6)
    np.testing.assert_allclose(np.gradient(fine.qd, h, axis=0)[1:-1], fine.qdd[1:-1], atol=1e-5)


@pytest.mark.oracle
def test_jtraj_matches_the_toolbox(rtb):
    q0, q1 = np.array([0.0, 0.5, -1.0]), np.array([1.0, -0.5, 2.0])
    t = np.linspace(0, 2, 51)
    ours = tr.jtraj(q0, q1, t, qd0=[0.1, 0, 0], qd1=[0, 0.3, 0])
    theirs = rtb.jtraj(q0, q1, t, qd0=np.array([0.1, 0, 0]), qd1=np.array([0, 0.3, 0]))
    for a, b in ((ours.q, theirs.q), (ours.qd, theirs.qd), (ours.qdd, theirs.qdd)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    count = tr.jtraj(q0, q1, 20)                       # a number of steps: unit time
    np.testing.assert_allclose(count.q, rtb.jtraj(q0, q1, 20).q, atol=1e-12)
    assert count.t[-1] == 1.0


def test_via_points_are_continuous_to_the_snap():
    times = np.array([0.0, 1.0, 2.5, 4.0])
    points = np.array([[0, 0], [1, 2], [-1, 0], [0.5, 1.0]])
    traj = tr.via(times, points, sample_rate=200)
    np.testing.assert_allclose(traj.at(times)[0], points, atol=1e-12)
    for end in (0, -1):
        np.testing.assert_allclose(traj.qd[end], 0, atol=1e-12)
        np.testing.assert_allclose(traj.qdd[end], 0, atol=1e-12)
    for k in (1, 2):                      # both sides of every interior knot
        length = times[k] - times[k - 1]
        for order in range(5):
            left = _evaluate(traj.coeffs[k - 1][None], np.array([length]), order)
            right = _evaluate(traj.coeffs[k][None], np.array([0.0]), order)
            np.testing.assert_allclose(left, right, rtol=1e-9, atol=1e-9,
                                       err_msg=f"derivative {order} at knot {k}")


def test_scaling_to_limits():
    fast = tr.via([0, 1, 2], [[0.0, 0.0], [1.0, -2.0], [0.0, 1.0]], sample_rate=100)
    speed, accel = fast.extrema()
    dense = fast.resample(np.linspace(0, 2, 200001))
    np.testing.assert_allclose(speed, np.abs(dense.qd).max(axis=0), rtol=1e-6)
    np.testing.assert_allclose(accel, np.abs(dense.qdd).max(axis=0), rtol=1e-6)
    slow = tr.scale_to_limits(fast, qd_max=[1.0, 1.0], qdd_max=[1.0, 1.0])
    s_speed, s_accel = slow.extrema()
    assert np.all(s_speed <= 1 + 1e-9) and np.all(s_accel <= 1 + 1e-9)
    assert max(s_speed.max(), s_accel.max()) == pytest.approx(1.0, rel=1e-9)  # one is active
    k = slow.duration / fast.duration
    np.testing.assert_allclose(slow.at(k * 0.7)[0], fast.at(0.7)[0], atol=1e-12)
    assert tr.scale_to_limits(fast, qd_max=100, qdd_max=100) is fast


def test_bundled_task_file():
    traj = tr.load("irb140_table1_30s")
    assert traj.q.shape == (30001, 3) and traj.t[-1] == 30.0
    np.testing.assert_allclose(np.rad2deg(traj.q[0]), [-180, -90, -230])
    np.testing.assert_allclose(np.rad2deg(traj.q[-1]), [180, 110, 50])


@pytest.mark.parametrize("text, field, part", [
    ("waypoints: [{t: 0, q: [0]}]", "waypoints", "at least 2"),
    ("waypoints: [{t: 0, q: [0]}, {t: 0, q: [1]}]", "waypoints[1].t", "increase"),
    ("waypoints: [{t: 0, q: [0]}, {t: 1, q: [1, 2]}]", "waypoints[1].q", "has 2 joint values"),
    ("waypoints: [{t: 0, q: [0]}, {t: 1, q: [__import__]}]", "waypoints[1].q[0]", ""),
    ("waypoints: [{t: 0, q: [0]}, {t: 1, q: [1]}]\nsample_rate: -1", "sample_rate", "> 0"),
    ("waypoints: [{t: 0, q: [0]}, {t: 1, q: [1]}]\nspeed: 1", None, "unknown field"),
    ("waypoints: [{t: 0, q: [0]}, {time: 1, q: [1]}]", "waypoints[1]", "{t: time"),
])
def test_bad_task_files_name_the_field(tmp_path, text, field, part):
    path = tmp_path / "task.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        tr.load(path)
    assert info.value.source == "task.yaml" and info.value.field == field
    assert part in str(info.value)
    with pytest.raises(SpecError, match="robot has 2 joints"):
        good = tmp_path / "good.yaml"
        good.write_text("waypoints: [{t: 0, q: [0]}, {t: pi, q: [pi/2]}]\n")
        assert tr.load(good).t[-1] == pytest.approx(np.pi)
        tr.load(good, n=2)


def test_samples_file_round_trip(tmp_path):
    """save_samples writes dense samples; load reads them back as quintic Hermite segments,
    which reproduce the sampled quintic exactly between the samples."""
    traj = tr.jtraj([0.0, 1.0], [1.0, -0.5], np.linspace(0, 2, 41))
    path = tr.save_samples(traj, tmp_path / "dense.yaml", description="a quintic")
    again = tr.load(path, n=2)
    for key in ("t", "q", "qd", "qdd"):
        np.testing.assert_array_equal(getattr(again, key), getattr(traj, key))
    t = np.linspace(0, 2, 333)
    for got, want in zip(again.at(t), traj.at(t)):
        np.testing.assert_allclose(got, want, atol=1e-12)


_ROW = "[[0, 0], [1, 1]]"


@pytest.mark.parametrize("text, field, part", [
    ("samples: [1, 2]", "samples", "mapping of t, q, qd, qdd"),
    (f"samples: {{t: [0, 1], q: {_ROW}, qd: {_ROW}}}", "samples", "got t, q, qd"),
    ("samples: {t: [0], q: [[0, 0]], qd: [[0, 0]], qdd: [[0, 0]]}", "samples.t",
     "at least 2"),
    (f"samples: {{t: [0, 1, 1], q: {_ROW}, qd: {_ROW}, qdd: {_ROW}}}", "samples.t[2]",
     "times must increase"),
    (f"samples: {{t: [0, 1, 2], q: {_ROW}, qd: {_ROW}, qdd: {_ROW}}}", "samples.q",
     "needs 3 rows"),
    (f"samples: {{t: [0, 1], q: [[0, 0], [1]], qd: {_ROW}, qdd: {_ROW}}}", "samples.q[1]",
     "each row has 2 joint values"),
    (f"samples: {{t: [0, 1], q: {_ROW}, qd: [[0, x], [1, 1]], qdd: {_ROW}}}",
     "samples.qd[0][1]", "symbol"),
    (f"samples: {{t: [0, 1], q: {_ROW}, qd: {_ROW}, qdd: {_ROW}}}\nsample_rate: 5", None,
     "unknown field(s) sample_rate beside samples"),
])
def test_bad_samples_name_the_field(tmp_path, text, field, part):
    path = tmp_path / "dense.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        tr.load(path, n=2)
    assert info.value.source == "dense.yaml" and info.value.field == field
    assert part in str(info.value)
