"""The route choice on several processes: the same results as on one (issue 22).

``symdyn generate`` runs independent tasks (the derivations, the recursions, the
route choice of M and C beside that of tau, G and F) in forked workers
(:mod:`symdyn.parallel`). The files must not depend on the number of
processes: generated with ``SYMDYN_JOBS=1`` and ``SYMDYN_JOBS=2`` they are compared
byte for byte.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from symdyn.parallel import JOBS_VARIABLE, DecodedOnAccess, available_jobs, deferred, run_tasks


def _fails():
    raise ValueError("task failed on purpose")


class _CountsUnpickling:
    decoded = 0

    def __init__(self, value):
        self.value = value

    def __setstate__(self, state):
        type(self).decoded += 1
        self.__dict__.update(state)


def test_deferred_results_are_decoded_only_when_read():
    done = run_tasks({"big": lambda: deferred(_CountsUnpickling([1, 2, 3])),
                      "small": lambda: 7}, jobs=2)
    assert _CountsUnpickling.decoded == 0          # carried here as its pickle
    values = DecodedOnAccess(done)
    assert "big" in values and len(values) == 2 and _CountsUnpickling.decoded == 0
    assert values["big"].value == [1, 2, 3] and values["small"] == 7
    assert values["big"] is values["big"] and _CountsUnpickling.decoded == 1
    assert deferred("here") == "here"              # not in a worker: the value itself


def test_sympy_results_come_back_as_the_very_expressions_the_task_made():
    """Sums, products and powers cross back rebuilt from their arguments, not evaluated
    again: an unevaluated product stays one, and a derivation (Piecewise friction,
    motors, shared subexpressions) is the same tree as in the worker."""
    import sympy as sp

    from symdyn.methods import derive
    from symdyn.robot.loader import load_robot
    x, y = sp.symbols("x y")
    unevaluated = sp.Mul(2, sp.Add(x, y), evaluate=False)
    robot = load_robot("twolink")
    here = derive(robot, "lagrange")
    done = run_tasks({"expr": lambda: unevaluated, "dyn": lambda: derive(robot, "lagrange"),
                      "pid": lambda: os.getpid()}, jobs=2)
    assert done["pid"] != os.getpid()
    assert sp.srepr(done["expr"]) == sp.srepr(unevaluated) != sp.srepr(2 * (x + y))
    for name, matrix in here.terms().items():
        assert [sp.srepr(e) for e in done["dyn"].terms()[name]] == \
            [sp.srepr(e) for e in matrix], name


def test_run_tasks_returns_each_result_under_its_key_in_order():
    tasks = {"b": lambda: [os.getpid()], "a": lambda: sum(range(10)), "c": lambda: "c"}
    parallel = run_tasks(tasks, jobs=2)
    assert list(parallel) == ["b", "a", "c"]
    assert parallel["a"] == 45 and parallel["c"] == "c"
    assert parallel["b"] != [os.getpid()]          # ran in a worker, not here
    serial = run_tasks(tasks, jobs=1)
    assert serial["b"] == [os.getpid()] and serial["a"] == 45


def test_an_exception_of_a_task_is_raised_by_run_tasks():
    with pytest.raises(ValueError, match="on purpose"):
        run_tasks({"fine": lambda: 1, "broken": _fails}, jobs=2)


def test_jobs_come_from_the_environment(monkeypatch):
    monkeypatch.setenv(JOBS_VARIABLE, "3")
    assert available_jobs() == 3
    monkeypatch.setenv(JOBS_VARIABLE, "zero")
    with pytest.raises(ValueError, match=JOBS_VARIABLE):
        available_jobs()
    monkeypatch.delenv(JOBS_VARIABLE)
    assert available_jobs() >= 1


def _generate(robot: str, out, jobs: int):
    env = {**os.environ, JOBS_VARIABLE: str(jobs)}
    subprocess.run([sys.executable, "-m", "symdyn", "--quiet", "generate", robot, "--out",
                    str(out)], check=True, capture_output=True, env=env)
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


@pytest.mark.parametrize("robot", ["planar3", pytest.param("puma560", marks=pytest.mark.slow)])
def test_generated_files_do_not_depend_on_the_number_of_processes(robot, tmp_path):
    one = _generate(robot, tmp_path / "one", 1)
    two = _generate(robot, tmp_path / "two", 2)
    assert list(one) == list(two)
    for name in one:
        assert one[name] == two[name], name
