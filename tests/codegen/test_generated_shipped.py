"""The committed ``generated/`` code, as shipped, against outside oracles and an outside count.

* **Oracles**: for every bundled robot the committed
  ``generated/NAME/NAME.c`` is compiled (gcc, strict flags) and called through
  ctypes, and the committed ``NAME_numpy.py`` and ``NAME_casadi.py`` are
  imported; at seeded random states each one's M, C, G, F and tau are compared
  with roboticstoolbox-python (``inertia``, ``coriolis``, ``gravload``,
  ``-friction``, ``rne`` with friction) and with Pinocchio (``crba``,
  ``computeCoriolisMatrix``, ``computeGeneralizedGravity``, ``rnea`` + F), and
  ``qdd`` with Pinocchio's ``aba`` of the rigid-body torque and by inverting
  tau. A robot with free parameters (``polar``) is evaluated with seeded
  random, physically valid values, the oracles built from the spec with the
  same values substituted.
* **Counted = printed**: the operations of every committed C function
  are counted from the C syntax tree (pycparser; ``*`` a multiplication,
  binary ``+``/``-`` an addition, ``/`` a division, unary minus free, ``?:`` a
  select, relational operators a compare, ``SYMDYN_SINCOS_N(n, ...)`` n sines and n
  cosines (the file's static ``symdyn_sincos_n`` is that call's body, not a function
  of the report), other calls by name), independently of ``symdyn.program.opcount``, and
  compared with the counts ``report.json`` gives for that function.
"""

from __future__ import annotations

import ctypes
import importlib.util
import json
import shutil
import subprocess
import warnings
import zlib
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from oracle.evaluate import assert_close  # noqa: E402
from oracle.specs import physical_parameter_values  # noqa: E402

import symdyn

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"
SHIPPED = tuple(sorted(p.name for p in GENERATED.iterdir() if p.is_dir()))
STRICT = ["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
ARGS = {"M": ("q",), "C": ("q", "qd"), "G": ("q",), "F": ("qd",), "tau": ("q", "qd", "qdd"),
        "qdd": ("q", "qd", "tau")}
RTOL = 1e-10
STATES = 3


def test_every_bundled_robot_is_shipped():
    assert SHIPPED == tuple(sorted(symdyn.bundled_robots()))


# ------------------------------------------------------------------ loading the shipped code
def _spec(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symdyn.SpecWarning)
        return symdyn.load_robot(name)


def _parameter_values(spec) -> dict:
    """Seeded, physically valid values of the free parameters (polar: all inertial ones)."""
    rng = np.random.default_rng(zlib.crc32(spec.name.encode()))
    drawn = physical_parameter_values(spec.params, rng)
    # rounded: the values are printed into the harness sources
    values = {p.name: round(v, 4 if p.name[:3] in ("Ixy", "Iyz", "Ixz") else 3)
              for p, v in zip(spec.params, drawn)}
    return values


class Shipped:
    """One robot's committed code: the C library (compiled from the committed file in a
    temporary directory), the numpy and the CasADi module, and the oracles."""

    def __init__(self, name: str, work: Path):
        self.name = name
        self.spec = _spec(name)
        self.n = self.spec.n
        values = _parameter_values(self.spec)
        self.params = np.array([values[p.name] for p in self.spec.params]) \
            if self.spec.params else None
        self.numeric = self.spec.substitute(values) if values else self.spec
        copy = work / name
        shutil.copytree(GENERATED / name, copy)          # no build products in generated/
        library = copy / f"lib{name}.so"
        subprocess.run(STRICT + ["-shared", "-fPIC", str(copy / f"{name}.c"), "-o",
                                 str(library), "-lm"], check=True, capture_output=True)
        self.lib = ctypes.CDLL(str(library))
        self.numpy = self._import(copy / f"{name}_numpy.py")
        self.casadi = self._import(copy / f"{name}_casadi.py").functions()

    @staticmethod
    def _import(path: Path):
        spec = importlib.util.spec_from_file_location(f"_shipped_{path.stem}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    def _shape(self, fn):
        return (self.n, self.n) if fn in ("M", "C") else (self.n,)

    def c(self, fn, *arrays):
        pointer = ctypes.POINTER(ctypes.c_double)
        out = np.full(self._shape(fn), np.nan)
        args = [np.ascontiguousarray(a, dtype=float) for a in arrays] + [out]
        if self.params is not None:
            args.append(np.ascontiguousarray(self.params))
        function = getattr(self.lib, f"{self.name}_{fn}")
        function.restype = None
        function(*[a.ctypes.data_as(pointer) for a in args])
        return out

    def np(self, fn, *arrays):
        extra = {"params": self.params} if self.params is not None else {}
        return getattr(self.numpy, fn)(*arrays, **extra)

    def ca(self, fn, *arrays):
        extra = [self.params] if self.params is not None else []
        return np.array(self.casadi[fn](*arrays, *extra)).reshape(self._shape(fn))


@pytest.fixture(scope="session")
def shipped(tmp_path_factory):
    work = tmp_path_factory.mktemp("shipped")
    cache: dict = {}

    def get(name: str) -> Shipped:
        if name not in cache:
            cache[name] = Shipped(name, work)
        return cache[name]
    return get


def _states(spec, count: int, seed: int):
    rng = np.random.default_rng(seed)
    low = np.array([float(l.limits[0]) if l.limits else -np.pi for l in spec.links])
    high = np.array([float(l.limits[1]) if l.limits else np.pi for l in spec.links])
    return [(rng.uniform(low, high), rng.uniform(-2, 2, spec.n), rng.uniform(-2, 2, spec.n))
            for _ in range(count)]


# ------------------------------------------------------------------ against the oracles
@pytest.mark.oracle
@pytest.mark.parametrize("target", ["c", "numpy", "casadi"])
@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_code_matches_pinocchio_and_roboticstoolbox(pin, request, shipped, name,
                                                           target):
    from oracle.pin_model import pin_dynamics, pin_model

    code = shipped(name)
    call = {"c": code.c, "numpy": code.np, "casadi": code.ca}[target]
    model, data = pin_model(code.numeric)
    # roboticstoolbox-python's DH models cannot hold URDF joint placements: those arms are
    # compared with Pinocchio here (and with Pinocchio's own URDF reader in
    # tests/robot/test_urdf.py), and need no roboticstoolbox
    robot = None
    if code.spec.convention != "urdf":
        request.getfixturevalue("rtb")
        from oracle.rtb_model import rtb_robot
        robot = rtb_robot(code.numeric)
    singular: list[str] = []
    for k, (q, qd, qdd) in enumerate(_states(code.spec, STATES, seed=13)):
        where = f"{name}/{target} state {k}"
        ref = pin_dynamics(model, data, q, qd, qdd)
        M, C, G, F = call("M", q), call("C", q, qd), call("G", q), call("F", qd)
        tau = call("tau", q, qd, qdd)
        scale = np.linalg.norm(ref.M) * (1 + np.linalg.norm(qd)) ** 2
        # Pinocchio (no friction in its algorithms: F is added)
        assert_close(M, ref.M, RTOL, what=f"M vs crba, {where}")
        assert_close(C, ref.C, RTOL, floor=1e-6 * scale, what=f"C vs computeCoriolisMatrix, {where}")
        assert_close(G, ref.G, RTOL, floor=1e-9 * scale, what=f"G vs gravity, {where}")
        assert_close(tau, ref.tau + F, RTOL, floor=1e-9 * scale, what=f"tau vs rnea + F, {where}")
        # roboticstoolbox-python (rne includes the friction; friction() is -F)
        if robot is not None:
            assert_close(tau, robot.rne(q, qd, qdd), RTOL, floor=1e-9 * scale,
                         what=f"tau vs rne, {where}")
            assert_close(M, robot.inertia(q), RTOL, what=f"M vs inertia, {where}")
            assert_close(G, robot.gravload(q), RTOL, floor=1e-9 * scale,
                         what=f"G vs gravload, {where}")
            assert_close(F, -np.asarray(robot.friction(qd), float), RTOL, floor=1e-12,
                         what=f"F vs -friction, {where}")
            assert_close(C, robot.coriolis(q, qd), RTOL, floor=1e-6 * scale,
                         what=f"C vs coriolis, {where}")
        # forward dynamics: Pinocchio's aba of the rigid torque, and tau(qdd(tau)) = tau
        cond = np.linalg.cond(ref.M)
        if cond > 1e12:
            # M is singular to working precision (irb140_simplified: the published rods
            # carry no inertia about joint 1's axis, smallest eigenvalue about -1e-12), so
            # qdd is not determined and neither aba nor the LDLT solve is meaningful there.
            singular.append(where)
            continue
        tol = max(RTOL, 100 * cond * np.finfo(float).eps)
        got = call("qdd", q, qd, ref.tau + F)
        assert_close(got, ref.qdd_aba, tol, floor=1e-9, what=f"qdd vs aba, {where}")
        assert_close(got, qdd, tol, floor=1e-9, what=f"qdd inverts tau, {where}")
        assert_close(call("tau", q, qd, got), ref.tau + F, tol, floor=1e-9 * scale,
                     what=f"tau(qdd(tau)), {where}")
    # only published non-physical data may have a singular M
    assert not singular or code.spec.physical == "warn" or name == "irb140_simplified", singular


@pytest.mark.parametrize("name", [pytest.param(name, marks=pytest.mark.slow)
                                  # the largest C file: compiling it is most of the test
                                  if name == "panda" else name for name in SHIPPED])
def test_shipped_numpy_broadcasts_like_the_shipped_c(shipped, name):
    """One batched numpy call equals the C called state by state (all six functions)."""
    code = shipped(name)
    states = _states(code.spec, 5, seed=31)
    q, qd, qdd = (np.array([s[i] for s in states]) for i in range(3))
    inputs = {"q": q, "qd": qd, "qdd": qdd, "tau": qdd}
    for fn, args in ARGS.items():
        batch = code.np(fn, *(inputs[a] for a in args))
        for k in range(len(states)):
            one = code.c(fn, *(inputs[a][k] for a in args))
            assert_close(batch[k], one, 1e-12, floor=1e-12, what=f"{name} {fn} state {k}")


# ------------------------------------------------------------------ counted = printed
_C_OPERATORS = {"*": "mul", "+": "add", "-": "add", "/": "div", "<": "cmp", ">": "cmp",
                "<=": "cmp", ">=": "cmp", "==": "cmp", "!=": "cmp"}


def _c_function_counts(path: Path) -> dict[str, Counter]:
    """Operations per C function, counted on pycparser's syntax tree of the file."""
    from pycparser import c_ast, c_parser

    # comments and preprocessor lines out (gcc -fpreprocessed does not expand macros)
    text = subprocess.run(["gcc", "-fpreprocessed", "-dD", "-E", "-P", str(path)],
                          check=True, capture_output=True, text=True).stdout
    text = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))

    class Visitor(c_ast.NodeVisitor):
        def __init__(self):
            self.counts = Counter()

        def visit_BinaryOp(self, node):
            if node.op in _C_OPERATORS:
                self.counts[_C_OPERATORS[node.op]] += 1
            self.generic_visit(node)

        def visit_TernaryOp(self, node):
            self.counts["select"] += 1
            self.generic_visit(node)

        def visit_FuncCall(self, node):
            name = node.name.name
            if name == "SYMDYN_SINCOS_N":
                pairs = int(node.args.exprs[0].value)
                self.counts["sin"] += pairs
                self.counts["cos"] += pairs
            else:
                self.counts[name] += 1
            self.generic_visit(node)

    result = {}
    for item in c_parser.CParser().parse(text).ext:
        # the file's own static helpers (symdyn_sincos_n and its C library fallback) are
        # what SYMDYN_SINCOS_N counts as sines and cosines, not functions of the report
        if isinstance(item, c_ast.FuncDef) and "static" not in item.decl.storage:
            visitor = Visitor()
            visitor.visit(item.body)
            result[item.decl.name] = visitor.counts
    return result


@pytest.mark.parametrize("name", SHIPPED)
def test_every_c_function_executes_what_the_report_counts(name):
    counted = _c_function_counts(GENERATED / name / f"{name}.c")
    report = json.loads((GENERATED / name / "report.json").read_text())["emitted"]
    assert sorted(counted) == sorted(f"{name}_{fn}" for fn in report)
    for fn, entry in report.items():
        c = counted[f"{name}_{fn}"]
        printed = {"mul": c["mul"], "add": c["add"], "div": c["div"],
                   "calls": {k: v for k, v in sorted(c.items())
                             if k not in ("mul", "add", "div") and v}}
        claimed = {"mul": entry["mul"], "add": entry["add"], "div": entry["div"],
                   "calls": {k: v for k, v in sorted(entry["calls"].items()) if v}}
        assert printed == claimed, f"{name}_{fn}: the C executes {printed}, report.json " \
                                   f"says {claimed}"


# ------------------------------------------------------------------ one trig cost model
def _angles(path: Path) -> dict[str, list[frozenset]]:
    """Per C function, the angles whose sincos it calls, each as a set of q slots."""
    from pycparser import c_ast, c_generator, c_parser

    text = subprocess.run(["gcc", "-fpreprocessed", "-dD", "-E", "-P", str(path)],
                          check=True, capture_output=True, text=True).stdout
    text = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))
    show = c_generator.CGenerator()

    def slots(node, sums) -> frozenset:
        if isinstance(node, c_ast.ID) and node.name in sums:
            return sums[node.name]
        if isinstance(node, c_ast.BinaryOp) and node.op in "+-":
            return slots(node.left, sums) | slots(node.right, sums)
        return frozenset([show.visit(node)])

    result = {}
    for item in c_parser.CParser().parse(text).ext:
        if not isinstance(item, c_ast.FuncDef) or "static" in item.decl.storage:
            continue
        sums, lists, angles = {}, {}, []
        for statement in item.body.block_items or ():
            if isinstance(statement, c_ast.Decl) and isinstance(statement.init, c_ast.BinaryOp) \
                    and statement.init.op in "+-":
                sums[statement.name] = slots(statement.init, sums)
            if isinstance(statement, c_ast.Decl) and isinstance(statement.init, c_ast.InitList):
                lists[statement.name] = statement.init.exprs
            if isinstance(statement, c_ast.FuncCall) and statement.name.name == "SYMDYN_SINCOS_N":
                block = lists[statement.args.exprs[1].name]
                assert int(statement.args.exprs[0].value) == len(block)
                angles.extend(slots(angle, sums) for angle in block)
        result[item.decl.name] = angles
    return result


@pytest.mark.parametrize("name", SHIPPED)
def test_no_shipped_function_calls_sincos_of_a_sum_whose_parts_it_has(name):
    """The cost model (a call weighs 20 operations) and the emitted code agree: the sine and
    cosine of q2 + q3 come from products whenever s2, c2, s3, c3 are computed."""
    from symdyn.program.cost import TRIG_CALL_WEIGHT
    assert 2 * TRIG_CALL_WEIGHT > 4 + 2          # a sincos pair costs more than the products
    for function, angles in _angles(GENERATED / name / f"{name}.c").items():
        singles = {next(iter(a)) for a in angles if len(a) == 1}
        for angle in angles:
            if len(angle) > 1:
                assert not all(part in singles for part in angle), \
                    f"{function} calls sincos of {sorted(angle)} and of every part"
