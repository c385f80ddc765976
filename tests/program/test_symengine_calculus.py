"""symengine_jacobian gives the Jacobian of entry-by-entry diff, and shares its work."""

import random

import symengine as se
import sympy as sp

from symdyn.methods import newton_euler
from symdyn.dynamics.result import joint_symbols
from symdyn.program.conversion import to_sympy
from symdyn.program.symengine_calculus import canonical, symengine_jacobian
from symdyn.robot.loader import load_robot


def _random_dag(variables, size, seed):
    """A random DAG of sums, products, powers and sines over *variables*: each new node
    reuses earlier ones, so subexpressions are shared as in a recursion."""
    rng = random.Random(seed)
    nodes = list(variables) + [se.Integer(2), se.Rational(1, 3)]
    for _ in range(size):
        a, b = rng.choice(nodes), rng.choice(nodes)
        kind = rng.randrange(4)
        nodes.append(a + b if kind == 0 else a * b if kind == 1
                     else se.sin(a) * b if kind == 2 else a ** 2 - b)
    return nodes[-6:]


def test_matches_entry_by_entry_diff_on_random_dags():
    x, y, z = se.symbols("x y z")
    for seed in range(5):
        values = _random_dag([x, y, z], 40, seed)
        rows = symengine_jacobian(values, [x, y, z])
        assert len(rows) == len(values) and all(len(row) == 3 for row in rows)
        for value, row in zip(values, rows):
            for variable, entry in zip([x, y, z], row):
                assert se.expand(entry - value.diff(variable)) == 0


def test_zero_constant_and_linear_entries():
    x, y = se.symbols("x y")
    rows = symengine_jacobian([se.Integer(3), x, x * y, y], [x, y])
    assert rows == [[0, 0], [1, 0], [y, x], [0, 1]]


def test_weights_never_clash_with_the_expressions_symbols():
    # an expression that holds a symbol named like the first weight
    x = se.Symbol("x")
    clash = se.Symbol("jacobian row 0")
    rows = symengine_jacobian([clash * x, x ** 2], [x, clash])
    assert rows == [[clash, x], [2 * x, 0]]


def test_newton_euler_mass_matrix_equals_entry_by_entry_diff():
    """On the Puma 560's recursion, the sympy M of the shared Jacobian is the very
    expression entry-by-entry diff gives (the generated files rest on it)."""
    robot = load_robot("puma560")
    q, qd, qdd = joint_symbols(robot.n)
    zero = [se.Integer(0)] * robot.n
    inertial = newton_euler._recursion(robot, q, zero, newton_euler.symengine_vector(qdd),
                                       gravity=False)
    names = [se.sympify(v) for v in qdd]
    symbols = list(q) + list(qdd)
    shared = to_sympy([e for row in symengine_jacobian(inertial, names) for e in row], symbols)
    separate = to_sympy([v.diff(x) for v in inertial for x in names], symbols)
    assert [_structure(a) for a in shared] == [_structure(b) for b in separate]


def _structure(expr, memo=None):
    """A digest of the expression tree, each distinct node visited once (a plain
    ``srepr`` or ``==`` walks the shared DAG as a tree)."""
    import hashlib
    memo = {} if memo is None else memo
    key = id(expr)
    if key not in memo:
        text = type(expr).__name__ + (
            "(" + ",".join(_structure(a, memo) for a in expr.args) + ")" if expr.args
            else ":" + sp.srepr(expr))
        memo[key] = (hashlib.sha256(text.encode()).hexdigest(), expr)
    return memo[key][0]


def test_canonical_memo_rebuilds_and_keeps_unchanged_objects():
    x, y = se.symbols("x y")
    expr = x * (x + 1) + se.sin(y)
    memo = {}
    assert canonical(expr, memo) == expr
    assert canonical(expr, memo) is memo[expr]
    rows = symengine_jacobian([expr], [x, y], memo={})
    assert se.expand(rows[0][0] - (2 * x + 1)) == 0 and rows[0][1] == se.cos(y)
