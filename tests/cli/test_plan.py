"""``symdyn plan``: the planned file read by ``symdyn analyse``, JSON output, exit codes."""

from __future__ import annotations

import json

import pytest

FROM = "0,-0.5,0,-2,0,1.5,0.5"
TO = "1.2,0.3,-0.6,-1.2,0.8,2.2,-0.4"


def test_plan_writes_a_file_that_analyse_reads(run, tmp_path):
    out = tmp_path / "plan.yaml"
    planned = run("plan", "panda", "--from", FROM, "--to", TO, "--duration", "2",
                  "--intervals", "20", "--out", str(out), "--json",
                  "--plots", str(tmp_path / "plots"))
    assert planned.returncode == 0, planned.stderr
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == [
        f"plan_{stem}.{kind}" for stem in ("angles", "torques", "velocities")
        for kind in ("png", "svg")]
    data = json.loads(planned.stdout)           # the Ipopt log went to stderr
    assert data["status"] == "Solve_Succeeded" and data["success"] is True
    assert data["robot"] == "panda" and data["intervals"] == 20
    assert "EXIT: Optimal Solution Found" in planned.stderr      # Ipopt's own log
    analysed = run("analyse", "panda", "--trajectory", str(out), "--json")
    assert analysed.returncode == 0, analysed.stderr
    energy = json.loads(analysed.stdout)
    assert len(energy["energy"]) == 7
    # the torques analyse computes along the file are the planned ones (limits respected)
    assert max(energy["tau_max"][:4]) <= 87 * (1 + 1e-3)


def test_quiet_plan_prints_one_line(run):
    out = run("plan", "twolink", "--from", "0,0", "--to", "1,-1", "--intervals", "10",
              "--route", "newton_euler", "--quiet")
    assert out.returncode == 0, out.stderr
    assert out.stderr == ""
    assert out.stdout.startswith("twolink: effort ") and "Solve_Succeeded" in out.stdout


@pytest.mark.parametrize("args, code, part", [
    (["--from", "0,0,0", "--to", TO], 2, "needs 7 values"),
    (["--from", FROM, "--to", "1,2,x,4,5,6,7"], 2, "not a comma-separated list"),
    (["--from", FROM], 2, "give --from and --to, or --waypoints"),
    (["--from", FROM, "--to", TO, "--objective", "fast"], 2, "'fast' is not one of"),
    (["--from", FROM, "--to", TO, "--duration", "-1"], 2, "must be > 0"),
    (["--from", FROM, "--to", TO, "--waypoints", "missing.yaml"], 2,
     "cannot read the trajectory file"),
    (["--from", FROM, "--to", "1.2,0.3,-0.6,0.5,0.8,2.2,-0.4"], 1,
     "goal: joint 4 at 0.5 is outside its position limits"),
])
def test_bad_requests(run, args, code, part):
    out = run("plan", "panda", *args)
    assert out.returncode == code, out.stderr
    assert part in out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.slow     # Ipopt's restoration phase proves the infeasibility (10-20 s)
def test_too_short_a_duration_exits_1(run):
    out = run("plan", "panda", "--from", FROM, "--to", TO, "--duration", "0.3",
              "--intervals", "20", "--quiet")
    assert out.returncode == 1
    assert "no feasible motion found: Ipopt" in out.stderr
    assert "Traceback" not in out.stderr


def test_simulate_plays_a_planned_file_as_a_torque_profile(run, tmp_path):
    out = tmp_path / "plan.yaml"
    planned = run("plan", "twolink", "--from", "0,0", "--to", "1,-1", "--duration", "1",
                  "--intervals", "80", "--route", "newton_euler", "--out", str(out), "--quiet")
    assert planned.returncode == 0, planned.stderr
    sim = run("simulate", "twolink", "--duration", "1", "--torque-from", str(out),
              "--route", "newton_euler", "--no-limits", "--json", "-")
    assert sim.returncode == 0, sim.stderr
    end = json.loads(sim.stdout)["q"][-1]
    assert end == pytest.approx([1, -1], abs=0.01)          # open loop, ends near the goal
