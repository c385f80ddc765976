"""The MPFR evaluator of the check against mpmath evaluating the same expressions."""

import random

import mpmath
import pytest
import sympy as sp

from symdyn.verify.high_precision import HighPrecisionEvaluator

x, y, z = sp.symbols("x y z", real=True)


def _random_expressions(rng, count=8, size=40):
    nodes = [x, y, z, sp.Rational(3, 7), sp.cos(sp.Rational(3, 10)), sp.sqrt(2)]
    for _ in range(size):
        a, b = rng.choice(nodes), rng.choice(nodes)
        op = rng.choice(["add", "mul", "sin", "cos", "square", "inverse", "half", "sub"])
        nodes.append({"add": lambda: a + b, "mul": lambda: a * b, "sin": lambda: sp.sin(a),
                      "cos": lambda: sp.cos(a), "square": lambda: a ** 2,
                      "inverse": lambda: 1 / (2 + a ** 2),
                      "half": lambda: (1 + a ** 2) ** sp.Rational(1, 2),
                      "sub": lambda: a - 2 * b}[op]())
    return nodes[-count:]


@pytest.mark.parametrize("digits", [30, 60])
def test_agrees_with_mpmath_at_the_working_precision(digits):
    rng = random.Random(digits)
    for trial in range(10):
        exprs = _random_expressions(rng)
        f = HighPrecisionEvaluator(exprs, [x, y, z])
        point = {x: rng.uniform(-2, 2), y: rng.uniform(-2, 2), z: rng.uniform(-2, 2)}
        got = f(point, digits)
        with mpmath.workdps(digits + 20):
            exact = {s: mpmath.mpf(repr(float(v))) for s, v in point.items()}
            for value, expr in zip(got, exprs):
                expected = sp.lambdify([x, y, z], expr, "mpmath")(exact[x], exact[y], exact[z])
                scale = max(abs(expected), 1)
                assert abs(value - expected) / scale < mpmath.mpf(10) ** (5 - digits), (expr,)


def test_a_piecewise_takes_the_branch_its_condition_selects():
    expr = sp.Piecewise((3 * x, y > 0), (-x, True)) + sp.sign(y) * z
    f = HighPrecisionEvaluator([expr], [x, y, z])
    assert f({x: 0.5, y: 1.0, z: 2.0})[0] == mpmath.mpf("3.5")
    assert f({x: 0.5, y: -1.0, z: 2.0})[0] == mpmath.mpf("-2.5")


def test_outputs_that_are_arguments_or_constants():
    f = HighPrecisionEvaluator([x, sp.Integer(0), sp.Rational(1, 3), sp.pi], [x])
    with mpmath.workdps(40):
        got = f({x: 0.25}, digits=40)
        assert got[:2] == [mpmath.mpf("0.25"), 0]
        assert abs(got[2] - mpmath.mpf(1) / 3) < mpmath.mpf(10) ** -38
        assert abs(got[3] - mpmath.pi) < mpmath.mpf(10) ** -38
