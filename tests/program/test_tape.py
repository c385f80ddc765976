"""The tape of symengine expressions: one step per distinct node, constants folded."""

import random

import numpy as np
import pytest
import symengine as se

from symdyn.dynamics.numeric import NumpyEvaluator
from symdyn.program.tape import Tape


def _random_dag(symbols, rng, size=60):
    """A DAG in which later nodes reuse earlier ones (as the derivations' do)."""
    nodes = list(symbols) + [se.Rational(rng.randint(1, 9), rng.randint(1, 9))]
    for _ in range(size):
        a, b = rng.choice(nodes), rng.choice(nodes)
        op = rng.choice(["add", "mul", "sin", "pow"])
        nodes.append({"add": lambda: a + b, "mul": lambda: a * b, "sin": lambda: se.sin(a),
                      "pow": lambda: se.sin(a) ** 2}[op]())
    return nodes[-8:]


def _distinct_nodes(exprs):
    seen = set()
    pending = list(exprs)
    while pending:
        node = pending.pop()
        if node not in seen:
            seen.add(node)
            pending.extend(node.args)
    return seen


def test_each_distinct_node_is_one_step():
    rng = random.Random(3)
    x, y, z = se.symbols("x y z")
    for _ in range(20):
        exprs = _random_dag([x, y, z], rng)
        tape = Tape([x, y, z], exprs)
        # the distinct non-argument nodes, less those folded into a constant ancestor
        constants = [s.node for s in tape.steps if s.kind == "const"]
        folded = set().union(*(_distinct_nodes(c.args) for c in constants)) - \
            {s.node for s in tape.steps}
        assert len(tape.steps) == len(_distinct_nodes(exprs) - {x, y, z} - folded)
        assert len({s.node for s in tape.steps}) == len(tape.steps)


def test_equal_subtrees_built_apart_are_one_step():
    x, y = se.symbols("x y")
    first, second = se.sin(x) * y + x, se.sin(x) * y + x   # two objects, one structure
    tape = Tape([x, y], [first * 2, second * 3])
    assert sum(s.kind == "Add" for s in tape.steps) == 1
    assert tape.needed([0]) == tape.needed([1]) == 4


def test_constant_subexpressions_are_single_steps():
    x = se.Symbol("x")
    tape = Tape([x], [se.cos(se.Rational(3, 10)) * se.sqrt(2) * x])
    kinds = [s.kind for s in tape.steps]
    assert kinds.count("Mul") == 1 and tape.needed([0]) == 1
    assert all(k in ("const", "Mul") for k in kinds)


def test_a_symbol_outside_the_arguments_is_refused():
    x, y = se.symbols("x y")
    with pytest.raises(TypeError, match="y is no argument"):
        Tape([x], [x * y])


def test_numpy_evaluation_of_the_tape_equals_symengine():
    rng = random.Random(5)
    x, y, z = se.symbols("x y z")
    points = np.random.default_rng(0).uniform(-1, 1, (4, 3))
    for _ in range(10):
        exprs = _random_dag([x, y, z], rng, size=30)
        got = NumpyEvaluator([x, y, z], exprs)(points)
        for row, point in zip(got, points):
            values = {x: se.RealDouble(point[0]), y: se.RealDouble(point[1]),
                      z: se.RealDouble(point[2])}
            expected = [float(e.xreplace(values)) for e in exprs]
            np.testing.assert_allclose(row, expected, rtol=1e-12, atol=1e-12)
