"""Generated code — C (compiled with strict flags, loaded with ctypes), numpy and CasADi —
against the sympy model and the oracles, plus the emitter's guarantees.

* **The model**: every target's M, C, G, F, tau equal the derived sympy matrices,
  evaluated independently in 30-digit arithmetic by :meth:`symdyn.program.form.Program.compile`
  on the raw (un-CSE'd) expressions, at seeded random states, relative error ≤ 1e-12;
  ``qdd`` equals the 30-digit solve of ``M qdd = tau − h`` (within the conditioning of
  M) and inverts ``tau``.
* **Oracles**: the Puma 560 against ``roboticstoolbox.models.DH.Puma560()``
  (``rne`` includes the friction, ``inertia``, ``gravload``); random robots against
  Pinocchio built from the same spec (``rnea`` + F, ``crba``, gravity, ``aba``).
* **Free parameters**: ``polar`` (all 20 inertial parameters symbolic) and a spec with
  named parameters in lengths, masses, motors and friction take ``params`` in every
  target and agree.
* The emitter: deterministic output identical to the committed ``generated/``, atomic
  writes, comment escaping, templates found in an installed wheel, the CLI.
"""

from __future__ import annotations

import ctypes
import functools
import importlib.util
import json
import os
import re
import subprocess
import sys
import warnings
import zipfile
import zlib
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
from oracle.evaluate import assert_close  # noqa: E402
from oracle.specs import random_inertia, random_spec_text  # noqa: E402

import symdyn
from symdyn.codegen.emission import QDD_DERIVATIVES_ROUTE, finish_function
from symdyn.codegen.printers import CPrinter, NumpyPrinter, float_literal
from symdyn.codegen.render import c_comment_lines, py_comment_lines
from symdyn.codegen.write import build_program, emit, write_directory
from symdyn.optimize.route_builders import (
    kinematics_route,
    qdd_derivatives_route,
    tau_derivatives_route,
)
from symdyn.errors import CodegenError
from symdyn.program.form import Program
from symdyn.program.opcount import count_ops
from symdyn.robot.reader import load_spec_text

ROOT = Path(__file__).resolve().parents[2]
STRICT = ["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
TARGETS = ("c", "numpy", "casadi")
ALL_BUNDLED = tuple(symdyn.bundled_robots())
# The URDF arms (7-joint, full inertia tensors) are checked against Pinocchio's own URDF
# reader in test_urdf.py, on the committed code; re-deriving them here for the 30-digit
# model comparison would cost minutes each. The drift test below covers all robots.
BUNDLED = tuple(name for name in ALL_BUNDLED
                if not (ROOT / "symdyn" / "robots" / "urdf" / f"{name}.urdf").exists())
RTOL = 1e-12
STATES = 4
DIGITS = 30

# A 2-link arm whose lengths, masses, motors and friction are named parameters.
SYMBOLIC_SPEC = """
name: symarm
description: two links with named parameters everywhere
convention: modified
parameters: [g0, m1, l1, j1, jm1, gr1, b1, tc1, m2, j2, b2]
gravity: [0, 0, -g0]
links:
  - {joint: revolute, a: 0, alpha: 0, d: 0, theta: 0, mass: m1, com: [l1, 0, 0],
     inertia: [0, 0, j1, 0, 0, 0], motor: {inertia: jm1, gear: gr1},
     friction: {viscous: b1, coulomb: [tc1, -tc1]}}
  - {joint: prismatic, a: l1, alpha: -pi/2, d: 0, theta: 0, mass: m2, com: [0, 0, 0],
     inertia: [j2, j2, j2, 0, 0, 0], friction: {viscous: b2, coulomb: [0.1, -0.2]}}
"""
SYMBOLIC_VALUES = {"g0": 9.81, "m1": 2.0, "l1": 0.4, "j1": 0.05, "jm1": 2e-4, "gr1": -30.0,
                   "b1": 1e-3, "tc1": 0.3, "m2": 1.5, "j2": 0.02, "b2": 0.5}

# Random robots: (name, joints, convention, seed)
RANDOM = (("rand_rpr", "RPR", "standard", 11), ("rand_prrp", "PRRP", "modified", 12),
          ("rand_rrrr", "RRRR", "modified", 13))


# ------------------------------------------------------------------ models
def _spec(key: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symdyn.SpecWarning)
        if key in BUNDLED:
            return symdyn.load_robot(key)
    if key == "symarm":
        return load_spec_text(SYMBOLIC_SPEC, source="symarm.yaml")
    for name, joints, convention, seed in RANDOM:
        if key == name:
            rng = np.random.default_rng(seed)
            return load_spec_text(random_spec_text(rng, len(joints), convention, joints,
                                                   friction=True, name=name),
                                  source=f"{name}.yaml")
    raise KeyError(key)


def _param_values(dyn) -> np.ndarray:
    """Physically sensible values for the free parameters (M positive definite)."""
    if not dyn.params:
        return np.zeros(0)
    if dyn.robot.name == "symarm":
        return np.array([SYMBOLIC_VALUES[p.name] for p in dyn.params])
    rng = np.random.default_rng(zlib.crc32(dyn.robot.name.encode()))
    values = {}
    for i in range(1, dyn.n + 1):
        mass = rng.uniform(1, 3)
        inertia = random_inertia(rng, mass, 0.2)
        values.update({f"m{i}": mass, f"Ixx{i}": inertia[0, 0], f"Iyy{i}": inertia[1, 1],
                       f"Izz{i}": inertia[2, 2], f"Ixy{i}": inertia[0, 1],
                       f"Iyz{i}": inertia[1, 2], f"Ixz{i}": inertia[0, 2]})
        for axis in "xyz":
            values[f"c{axis}{i}"] = rng.uniform(-0.1, 0.1)
    return np.array([values[p.name] for p in dyn.params])


class Model:
    """A derived robot, its emitted Program and an independent 30-digit reference."""

    def __init__(self, key: str):
        self.key = key
        self.spec = _spec(key)
        self.dyn = symdyn.derive(self.spec, "newton_euler")
        self.n = self.dyn.n
        self.program = build_program(self.dyn)
        self.params = _param_values(self.dyn)
        inputs = {"q": tuple(self.dyn.q), "qd": tuple(self.dyn.qd), "qdd": tuple(self.dyn.qdd)}
        if self.dyn.params:
            inputs["params"] = tuple(self.dyn.params)
        self.reference = Program(inputs, (), self.dyn.terms()).compile(precision=DIGITS)

    def states(self, count: int = STATES, seed: int = 0):
        rng = np.random.default_rng(zlib.crc32(f"{self.key}/{seed}".encode()))
        for _ in range(count):
            q = rng.uniform(-np.pi, np.pi, self.n)
            qd = rng.uniform(-2, 2, self.n)       # nonzero: Coulomb friction has a sign
            qdd = rng.uniform(-2, 2, self.n)
            yield q, qd, qdd

    def exact(self, q, qd, qdd) -> dict:
        """M, C, G, F, tau as mpmath matrices and h = tau at qdd = 0."""
        values = {"q": q, "qd": qd, "qdd": qdd}
        if self.dyn.params:
            values["params"] = self.params
        with mpmath.workdps(DIGITS):
            out = {k: mpmath.matrix(v.tolist()) for k, v in self.reference(values).items()}
            values["qdd"] = np.zeros(self.n)
            out["h"] = mpmath.matrix(self.reference(values)["tau"].tolist())
        return out

    def expected(self, q, qd, qdd, tau_in) -> dict:
        exact = self.exact(q, qd, qdd)
        with mpmath.workdps(DIGITS):
            rhs = mpmath.matrix([mpmath.mpf(float(t)) for t in tau_in]) - exact["h"]
            qdd_exact = mpmath.lu_solve(exact["M"], rhs)
            result = {k: np.array(exact[k].tolist(), dtype=float)
                      for k in ("M", "C", "G", "F", "tau")}
            result["qdd"] = np.array(qdd_exact.tolist(), dtype=float)
        result = {k: (v.reshape(self.n) if k not in ("M", "C") else v.reshape(self.n, self.n))
                  for k, v in result.items()}
        return result


@functools.lru_cache(maxsize=None)
def model(key: str) -> Model:
    return Model(key)


# ------------------------------------------------------------------ targets
class CTarget:
    """The generated C compiled (strict flags) into a shared library, called via ctypes."""

    ARGS = {"M": ("q",), "C": ("q", "qd"), "G": ("q",), "F": ("qd",),
            "tau": ("q", "qd", "qdd"), "qdd": ("q", "qd", "tau")}

    def __init__(self, directory: Path, name: str, n: int, has_params: bool):
        self.n = n
        library = directory / f"lib{name}.so"
        self.compile = subprocess.run(STRICT + ["-shared", "-fPIC", str(directory / f"{name}.c"),
                                                "-o", str(library), "-lm"],
                                      capture_output=True, text=True)
        assert self.compile.returncode == 0, self.compile.stderr
        self.lib = ctypes.CDLL(str(library))
        self.has_params = has_params
        pointer = ctypes.POINTER(ctypes.c_double)
        self.functions = {}
        for fn, args in self.ARGS.items():
            function = getattr(self.lib, f"{name}_{fn}")
            function.argtypes = [pointer] * (len(args) + 1 + has_params)
            function.restype = None
            self.functions[fn] = function

    @staticmethod
    def _ptr(array):
        return array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def call(self, fn, *arrays, params=None):
        size = self.n * self.n if fn in ("M", "C") else self.n
        out = np.full(size, np.nan)
        inputs = [np.ascontiguousarray(a, dtype=float) for a in arrays]
        extra = [np.ascontiguousarray(params, dtype=float)] if self.has_params else []
        self.functions[fn](*[self._ptr(a) for a in inputs], self._ptr(out),
                           *[self._ptr(a) for a in extra])
        return out.reshape(self.n, self.n) if fn in ("M", "C") else out


class NumpyTarget:
    def __init__(self, path: Path, has_params: bool):
        self.module = _load(path)
        self.has_params = has_params

    def call(self, fn, *arrays, params=None):
        kwargs = {"params": params} if self.has_params else {}
        return getattr(self.module, fn)(*arrays, **kwargs)


class CasadiTarget:
    def __init__(self, path: Path, has_params: bool):
        self.module = _load(path)
        self.functions = self.module.functions()
        self.has_params = has_params

    def call(self, fn, *arrays, params=None):
        extra = [params] if self.has_params else []
        value = np.array(self.functions[fn](*arrays, *extra))
        return value if fn in ("M", "C") else value.reshape(-1)


def _load(path: Path):
    label = f"_symdyn_test_{path.stem}_{zlib.crc32(str(path).encode()):x}"
    spec = importlib.util.spec_from_file_location(label, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def workdir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("codegen")


_ARTIFACTS: dict = {}


def artifacts(workdir: Path, key: str) -> dict:
    """Emit every target of *key* once per session and load them."""
    if key not in _ARTIFACTS:
        m = model(key)
        out = workdir / key
        emit(m.dyn, "all", out, program=m.program)
        has = bool(m.dyn.params)
        name = m.spec.name
        _ARTIFACTS[key] = {
            "dir": out,
            "c": CTarget(out, name, m.n, has),
            "numpy": NumpyTarget(out / f"{name}_numpy.py", has),
            "casadi": CasadiTarget(out / f"{name}_casadi.py", has),
        }
    return _ARTIFACTS[key]


def evaluate(target, m: Model, q, qd, qdd, tau_in) -> dict:
    p = m.params if m.dyn.params else None
    return {"M": target.call("M", q, params=p), "C": target.call("C", q, qd, params=p),
            "G": target.call("G", q, params=p), "F": target.call("F", qd, params=p),
            "tau": target.call("tau", q, qd, qdd, params=p),
            "qdd": target.call("qdd", q, qd, tau_in, params=p)}


def check_against_model(target, m: Model, what: str):
    for k, (q, qd, qdd) in enumerate(m.states()):
        tau_in = m.expected(q, qd, qdd, np.zeros(m.n))["tau"]     # a consistent torque
        want = m.expected(q, qd, qdd, tau_in)
        got = evaluate(target, m, q, qd, qdd, tau_in)
        where = f"{what} state {k}"
        scale = np.linalg.norm(want["M"]) * (1 + np.linalg.norm(qd)) ** 2
        for term in ("M", "C", "G", "F", "tau"):
            assert_close(got[term], want[term], RTOL, floor=1e-3 * scale, what=f"{term} {where}")
        # qdd: a backward-stable solve is accurate to about cond(M) * eps
        cond = np.linalg.cond(want["M"])
        assert_close(got["qdd"], want["qdd"], max(RTOL, 50 * cond * np.finfo(float).eps),
                     floor=1e-3, what=f"qdd {where} (cond M = {cond:.3g})")
        # qdd inverts tau: tau(q, qd, qdd(q, qd, tau_in)) == tau_in
        p = m.params if m.dyn.params else None
        back = target.call("tau", q, qd, got["qdd"], params=p)
        assert_close(back, tau_in, RTOL * max(1.0, cond / 1e3), floor=1e-3 * scale,
                     what=f"tau(qdd(tau)) {where}")


# ------------------------------------------------------------------ against the model
@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("key", BUNDLED)
def test_bundled_robot_matches_model(workdir, key, target):
    check_against_model(artifacts(workdir, key)[target], model(key), f"{key}/{target}")


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("key", [r[0] for r in RANDOM] + ["symarm"])
def test_random_and_symbolic_robots_match_model(workdir, key, target):
    check_against_model(artifacts(workdir, key)[target], model(key), f"{key}/{target}")


@pytest.mark.parametrize("key", BUNDLED)
def test_c_compiles_without_any_diagnostic(workdir, key):
    built = artifacts(workdir, key)["c"].compile
    assert built.stderr == "" and built.stdout == "", built.stderr


# ------------------------------------------------------------------ against oracles
@pytest.mark.oracle
@pytest.mark.parametrize("target", TARGETS)
def test_puma560_matches_roboticstoolbox(rtb, workdir, target):
    robot = rtb.models.DH.Puma560()
    code = artifacts(workdir, "puma560")[target]
    rng = np.random.default_rng(560)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, (3, 6))
        assert_close(code.call("tau", q, qd, qdd), robot.rne(q, qd, qdd), 1e-12,
                     what=f"tau vs rne at {q}")
        assert_close(code.call("M", q), robot.inertia(q), 1e-12, what=f"M vs inertia at {q}")
        assert_close(code.call("G", q), robot.gravload(q), 1e-12, what=f"G vs gravload at {q}")
        assert_close(code.call("F", qd), -robot.friction(qd), 1e-12, what="F vs -friction")
        assert_close(code.call("C", q, qd), robot.coriolis(q, qd), 1e-12,
                     floor=1e-3, what=f"C vs coriolis at {q}")
        tau = robot.rne(q, qd, qdd)
        assert_close(code.call("qdd", q, qd, tau), qdd, 1e-10, what="qdd of rne's tau")


@pytest.mark.oracle
@pytest.mark.parametrize("key", [r[0] for r in RANDOM])
def test_random_robots_match_pinocchio(pin, workdir, key):
    from oracle.pin_model import pin_dynamics, pin_model
    m = model(key)
    code = artifacts(workdir, key)["c"]
    reference, data = pin_model(m.spec)
    for q, qd, qdd in m.states(3, seed=1):
        ref = pin_dynamics(reference, data, q, qd, qdd)
        friction = code.call("F", qd)
        assert_close(code.call("M", q), ref.M, 1e-10, what="M vs crba")
        assert_close(code.call("G", q), ref.G, 1e-10, what="G vs gravity")
        assert_close(code.call("tau", q, qd, qdd) - friction, ref.tau, 1e-10,
                     what="tau - F vs rnea")
        assert_close(code.call("C", q, qd), ref.C, 1e-10, floor=1e-3, what="C vs Coriolis")


# ------------------------------------------------------------------ free parameters
@pytest.mark.parametrize("key", ["polar", "symarm"])
def test_params_are_taken_by_every_target_and_used(workdir, key):
    m = model(key)
    built = artifacts(workdir, key)
    assert m.dyn.params
    header = (built["dir"] / f"{key}.h").read_text()
    for fn in ("M", "C", "G", "F", "tau", "qdd"):
        assert re.search(rf"void {key}_{fn}\([^)]*double \*{fn}, const double \*params\);",
                         header), fn
    for k, p in enumerate(m.dyn.params):
        assert f"params[{k}] = {p.name}" in header
    module = built["numpy"].module
    assert module.PARAMS == tuple(p.name for p in m.dyn.params)
    q, qd, qdd = next(m.states())
    with pytest.raises(TypeError):
        module.M(q)                                  # params is required
    with pytest.raises(ValueError):
        module.M(q, params=m.params[:-1])
    other = m.params * 1.1
    for target in TARGETS:
        code = built[target]
        assert not np.allclose(code.call("tau", q, qd, qdd, params=m.params),
                               code.call("tau", q, qd, qdd, params=other))
    assert np.allclose(built["c"].call("tau", q, qd, qdd, params=other),
                       built["numpy"].call("tau", q, qd, qdd, params=other), rtol=1e-13)
    assert np.allclose(built["c"].call("tau", q, qd, qdd, params=other),
                       built["casadi"].call("tau", q, qd, qdd, params=other), rtol=1e-13)


# ------------------------------------------------------------------ numpy specifics
def test_numpy_broadcasts_over_leading_axes_and_blocks(workdir):
    module = artifacts(workdir, "puma560")["numpy"].module
    c = artifacts(workdir, "puma560")["c"]
    rng = np.random.default_rng(7)
    count = 2 * module.BLOCK + 3                        # crosses block boundaries
    q = rng.uniform(-3, 3, (count, 6))
    qd = rng.uniform(-2, 2, (count, 6))
    qdd = rng.uniform(-2, 2, (count, 6))
    tau = module.tau(q, qd, qdd)
    assert tau.shape == (count, 6)
    for i in (0, module.BLOCK - 1, module.BLOCK, count - 1):
        np.testing.assert_allclose(tau[i], c.call("tau", q[i], qd[i], qdd[i]), rtol=1e-13,
                                   atol=1e-12)
    grid = q[:12].reshape(3, 4, 6)
    M = module.M(grid)
    assert M.shape == (3, 4, 6, 6)
    np.testing.assert_allclose(M[2, 1], c.call("M", grid[2, 1]), rtol=1e-13, atol=1e-14)
    C = module.C(grid, qd[0])                            # qd broadcasts against q
    assert C.shape == (3, 4, 6, 6)
    np.testing.assert_allclose(C[1, 3], c.call("C", grid[1, 3], qd[0]), rtol=1e-12,
                               atol=1e-13)
    assert module.G(q[0]).shape == (6,)
    assert module.qdd(q[:5], qd[:5], tau[:5]).shape == (5, 6)
    np.testing.assert_allclose(module.qdd(q[:5], qd[:5], tau[:5]), qdd[:5], rtol=1e-9,
                               atol=1e-9)
    assert module.M(np.zeros((0, 6))).shape == (0, 6, 6)
    with pytest.raises(ValueError):
        module.M(np.zeros(5))


def test_numpy_module_imports_no_sympy(workdir):
    path = artifacts(workdir, "puma560")["dir"] / "puma560_numpy.py"
    script = ("import importlib.util, sys\n"
              f"spec = importlib.util.spec_from_file_location('m', {str(path)!r})\n"
              "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
              "m.tau([0.1] * 6, [0.2] * 6, [0.3] * 6)\n"
              "assert 'sympy' not in sys.modules and 'symdyn' not in sys.modules\n")
    subprocess.run([sys.executable, "-c", script], check=True)


def test_numpy_one_call_on_a_million_puma_states_stays_under_1_gb(workdir):
    """Peak resident memory of a fresh process evaluating C (the largest) on 10⁶ states."""
    path = artifacts(workdir, "puma560")["dir"] / "puma560_numpy.py"
    script = f"""
import importlib.util, resource, numpy as np
spec = importlib.util.spec_from_file_location("m", {str(path)!r})
m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)
rng = np.random.default_rng(3)
q = rng.uniform(-3, 3, (1_000_000, 6)); qd = rng.uniform(-2, 2, (1_000_000, 6))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
C = m.C(q, qd)
assert C.shape == (1_000_000, 6, 6) and np.isfinite(C[-1]).all()
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(before * 1024, after * 1024)
"""
    before, after = map(int, subprocess.run([sys.executable, "-c", script], check=True,
                                            capture_output=True, text=True).stdout.split())
    assert after <= 1e9, f"peak RSS {after / 1e6:.0f} MB"
    # the output alone is 288 MB; the evaluation itself must add little more
    assert after - before <= 288e6 + 200e6, f"{(after - before) / 1e6:.0f} MB for one call"


# ------------------------------------------------------------------ CasADi specifics
def test_casadi_functions_jacobians_and_codegen(workdir, tmp_path, monkeypatch):
    import casadi as ca
    functions = artifacts(workdir, "puma560")["casadi"].functions
    assert sorted(functions) == sorted(["M", "C", "G", "F", "tau", "qdd", "fk", "jacobian",
                                        "jacobian_dot_qd", "tau_derivatives",
                                        "qdd_derivatives"])
    for name, f in functions.items():
        assert isinstance(f, ca.Function) and f.name() == name
        assert f.is_a("SXFunction")
    tau = functions["tau"]
    q = ca.SX.sym("q", 6)
    qd = ca.SX.sym("qd", 6)
    qdd = ca.SX.sym("qdd", 6)
    jac = ca.Function("J", [q, qd, qdd], [ca.jacobian(tau(q, qd, qdd), q)])
    x0, v0, a0 = np.array([0.3, -0.5, 0.7, 0.2, -0.4, 0.9]), np.full(6, 0.5), np.full(6, -0.3)
    numeric = np.array(jac(x0, v0, a0))
    step = 1e-6
    for j in range(6):
        e = np.zeros(6)
        e[j] = step
        fd = (np.array(tau(x0 + e, v0, a0)) - np.array(tau(x0 - e, v0, a0))).ravel() / (2 * step)
        np.testing.assert_allclose(numeric[:, j], fd, rtol=1e-6, atol=1e-6)
    assert tau.jacobian().n_out() == 3                  # casadi's own Jacobian function
    # CasADi's own differentiation of the emitted fk and jacobian: the linear rows of the
    # tool Jacobian are d(tool position)/dq, and J̇q̇ is d(J qd)/dq · qd
    fk, jacobian = functions["fk"], functions["jacobian"]
    derivative = ca.Function("dp", [q], [ca.jacobian(fk(q)[24:27, 3], q)])
    np.testing.assert_allclose(np.array(derivative(x0)), np.array(jacobian(x0))[:3],
                               rtol=1e-12, atol=1e-12)
    bias = ca.Function("b", [q, qd], [ca.jtimes(ca.mtimes(jacobian(q), qd), q, qd)])
    np.testing.assert_allclose(np.array(bias(x0, v0)),
                               np.array(functions["jacobian_dot_qd"](x0, v0)),
                               rtol=1e-12, atol=1e-12)
    # and the emitted tau_derivatives are CasADi's Jacobians of the emitted tau
    automatic = ca.Function("d", [q, qd, qdd], [ca.jacobian(tau(q, qd, qdd), q),
                                                ca.jacobian(tau(q, qd, qdd), qd)])
    for emitted, reference in zip(functions["tau_derivatives"](x0, v0, a0),
                                  automatic(x0, v0, a0)):
        np.testing.assert_allclose(np.array(emitted), np.array(reference), rtol=1e-10,
                                   atol=1e-10)
    # and the emitted qdd_derivatives are CasADi's Jacobians of the emitted qdd
    u = ca.SX.sym("u", 6)
    qdd_of = functions["qdd"](q, qd, u)
    automatic = ca.Function("d", [q, qd, u], [ca.jacobian(qdd_of, q), ca.jacobian(qdd_of, qd),
                                              ca.jacobian(qdd_of, u)])
    for emitted, reference in zip(functions["qdd_derivatives"](x0, v0, a0),
                                  automatic(x0, v0, a0)):
        scale = max(1.0, float(np.max(np.abs(np.array(reference)))))
        np.testing.assert_allclose(np.array(emitted), np.array(reference), rtol=1e-10,
                                   atol=1e-10 * scale)
    monkeypatch.chdir(tmp_path)
    name = functions["qdd"].generate("puma560_qdd_gen.c")
    source = tmp_path / name
    assert source.is_file() and "casadi" in source.read_text()
    subprocess.run(["gcc", "-std=c99", "-O1", "-c", str(source), "-o",
                    str(tmp_path / "gen.o")], check=True)


# ------------------------------------------------------------------ trig and counts
def test_c_computes_each_joint_sine_and_cosine_once_and_skips_unused_joints(workdir):
    source = (artifacts(workdir, "puma560")["dir"] / "puma560.c").read_text()
    body = source[source.index("void puma560_tau("):source.index("void puma560_qdd(")]
    blocks = re.findall(r"SYMDYN_SINCOS_N\((\d+), (\w+),", body)
    angles = [angle.strip() for _, array in blocks for angle in
              re.search(rf"{array}\[\d+\] = \{{(.*)\}};", body).group(1).split(",")]
    assert sum(int(n) for n, _ in blocks) == len(angles)
    assert sorted(angles) == [f"q[{k}]" for k in range(1, 6)]    # q1 does not appear
    assert not re.search(r"\b(sin|cos)\(", body)
    assert "pow(" not in source


def test_report_counts_what_was_emitted(workdir):
    m = model("puma560")
    directory = artifacts(workdir, "puma560")["dir"]
    report = json.loads((directory / "report.json").read_text())
    assert list(report)[:4] == ["robot", "n", "emitted", "methods"]
    assert "times_s" not in report           # measured times only in `symdyn report`
    assert report["robot"] == "puma560" and report["n"] == 6
    assert list(report["emitted"]) == ["M", "C", "G", "F", "tau", "qdd", "fk", "jacobian",
                                       "jacobian_dot_qd", "tau_derivatives", "qdd_derivatives"]
    derivatives = report["emitted"].pop("tau_derivatives")
    assert derivatives["route"] == "forward_mode(cse:newton_euler)"
    route = tau_derivatives_route(m.program.select("tau"))
    assert {k: derivatives[k] for k in ("mul", "add", "div", "calls")} == \
        count_ops(finish_function(route, "tau_derivatives")).to_dict()
    forward = report["emitted"].pop("qdd_derivatives")
    assert forward["route"] == QDD_DERIVATIVES_ROUTE
    inputs = m.program.inputs
    forward_route = qdd_derivatives_route(m.program, route, inputs["qdd"], inputs["tau"])
    assert {k: forward[k] for k in ("mul", "add", "div", "calls")} == \
        count_ops(finish_function(forward_route, "qdd_derivatives")).to_dict()
    for name in ("fk", "jacobian", "jacobian_dot_qd"):
        counts = report["emitted"].pop(name)
        assert counts["method"] == "kinematics"
        polish = counts["route"] == "kinematics_program_polished"
        assert polish or counts["route"] == "kinematics_program"
        route = kinematics_route(m.dyn.robot, name, polish=polish)
        assert {k: counts[k] for k in ("mul", "add", "div", "calls")} == \
            count_ops(finish_function(route, name)).to_dict()
    for name, counts in report["emitted"].items():
        assert counts["method"] == "newton_euler"
        assert counts["route"] == ("cse:newton_euler" if name != "qdd" else counts["route"])
        expected = count_ops(finish_function(m.program, name)).to_dict()
        assert {k: counts[k] for k in ("mul", "add", "div", "calls")} == expected
    for term in ("M", "C", "G", "F", "tau"):
        entry = report["methods"]["newton_euler"][term]
        assert set(entry) == {"raw", "cse"}
        assert set(entry["raw"]) == {"mul", "add", "div", "calls"}
    assert report["files"] == ["puma560.c", "puma560.h", "puma560_casadi.py",
                               "puma560_jax.py", "puma560_numpy.py"]
    for path in directory.iterdir():
        if path.suffix in (".c", ".h", ".py", ".md"):
            first = path.read_text().splitlines()[0]
            assert "generated by symdyn " + symdyn.__version__ + \
                " from symdyn/robots/puma560.yaml, do not edit" in first, path.name
    text = (directory / "puma560.c").read_text()
    assert f"puma560_tau  {count_ops(finish_function(m.program, 'tau'))}" in text


# ------------------------------------------------------------------ printers
def test_float_literals_are_exact_and_integer_powers_are_multiplications():
    for value in (sp.Rational(2159, 5000), sp.Rational(1, 3), sp.Rational(-7, 1024),
                  sp.Float("1e-300"), sp.Integer(3) ** 40, sp.pi):
        text = float_literal(value)
        assert float(text) == float(value) and len(text.replace("-", "")) <= 24
    x, y = sp.symbols("x y")
    c = CPrinter({x: "q[0]", y: "t"})
    assert c.code(x ** 2) == "q[0]*q[0]"
    assert c.code(x ** 4) == "(q[0]*q[0])*(q[0]*q[0])"
    assert c.code(y / x ** 3) == "t/(q[0]*(q[0]*q[0]))"
    assert c.code(x + sp.pi + 1) == "q[0] + 4.1415926535897931"
    assert c.code(sp.sqrt(2) * x / 3) == "0.47140452079103168*q[0]"
    assert c.code(sp.Piecewise((1, x > 0), (0, True)) * y) == "t*(q[0] > 0.0 ? 1.0 : 0.0)"
    with pytest.raises(CodegenError):
        c.code(x + sp.Symbol("unknown"))
    assert NumpyPrinter({x: "q[0]"}).code(sp.Abs(x) * sp.sin(x)) == \
        "np.abs(q[0])*np.sin(q[0])"


# ------------------------------------------------------------------ escaping
EVIL = ('ends */ a comment /* and ??/ trigraph\nline two\r\nimport os; os.system("x")'
        '\u2028third """ quote \\')


def test_spec_text_cannot_escape_comments(tmp_path):
    text = ("name: evil\ndescription: " + json.dumps(EVIL) + "\nconvention: standard\n"
            "links:\n  - {joint: revolute, a: 1, alpha: 0, d: 0, theta: 0, mass: 1,"
            " com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}\n")
    spec = load_spec_text(text, source='odd*/ name"\n.yaml')
    dyn = symdyn.derive(spec, "newton_euler")
    emit(dyn, "all", tmp_path / "evil")
    c = (tmp_path / "evil" / "evil.c").read_text()
    h = (tmp_path / "evil" / "evil.h").read_text()
    assert h.count("*/") == h.count("/*") and "??" not in h
    subprocess.run(STRICT + ["-c", str(tmp_path / "evil" / "evil.c"), "-o",
                             str(tmp_path / "evil.o")], check=True, capture_output=True)
    assert "odd* / name\" .yaml" in c.splitlines()[0]
    for suffix in ("numpy", "casadi"):
        path = tmp_path / "evil" / f"evil_{suffix}.py"
        module = _load(path)
        assert module.N == 1
        lines = path.read_text().splitlines()
        assert any("import os" in line and line.startswith("#") for line in lines)
        assert not any(line.startswith("import os") for line in lines)
    assert c_comment_lines("a*/b") == ["a* /b"]
    assert py_comment_lines("a\rb\x0cc\x85d") == ["a", "b", "c", "d"]


# ------------------------------------------------------------------ determinism, files
@pytest.mark.slow     # minutes: regenerates every bundled robot
def test_generated_directory_is_up_to_date(tmp_path):
    """Regenerate every bundled robot (through the CLI, in fresh processes) and diff.

    One ``symdyn generate ROBOT`` process per robot, two at a time (the machine has two
    cores): the same code path as ``generate --all``, in half the wall-clock time.
    """
    from concurrent.futures import ThreadPoolExecutor

    out = tmp_path / "generated"

    def regenerate(robot: str):
        return subprocess.run([sys.executable, "-m", "symdyn.cli.commands", "--quiet", "generate",
                               robot, "--out", str(out / robot)],
                              capture_output=True, text=True, cwd=tmp_path)

    with ThreadPoolExecutor(max_workers=2) as pool:
        runs = dict(zip(ALL_BUNDLED, pool.map(regenerate, ALL_BUNDLED)))
    failed = {robot: run.stderr for robot, run in runs.items() if run.returncode}
    assert failed == {}
    committed = ROOT / "generated"
    assert sorted(p.name for p in out.iterdir()) == sorted(ALL_BUNDLED)
    for robot in ALL_BUNDLED:
        fresh = sorted(p.name for p in (out / robot).iterdir())
        assert fresh == sorted(p.name for p in (committed / robot).iterdir()), robot
        for name in fresh:                   # byte for byte: nothing is masked
            new = (out / robot / name).read_bytes()
            old = (committed / robot / name).read_bytes()
            assert new == old, f"generated/{robot}/{name} is out of date: run " \
                               "symdyn generate --all"


def test_python_api_writes_what_the_cli_writes(tmp_path):
    """symdyn.generate (the README's Python example) = `symdyn generate`."""
    symdyn.generate("twolink", "all", tmp_path / "api")
    subprocess.run([sys.executable, "-m", "symdyn", "--quiet", "generate", "twolink", "--out",
                    str(tmp_path / "cli")], check=True, capture_output=True, cwd=tmp_path)
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "api").iterdir())
    for name in names:
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert (tmp_path / "api" / "twolink.c").read_bytes() == \
        (ROOT / "generated" / "twolink" / "twolink.c").read_bytes()


def test_emit_is_byte_identical_on_rerun(tmp_path):
    dyn = symdyn.derive("twolink", "newton_euler")
    first = emit(dyn, "all", tmp_path / "a")
    emit(dyn, "all", tmp_path / "b")
    for path in first:
        assert path.read_bytes() == (tmp_path / "b" / path.name).read_bytes()
        text = path.read_text()
        assert str(tmp_path) not in text and str(ROOT) not in text


def test_a_failed_run_leaves_the_previous_output_untouched(tmp_path, monkeypatch):
    dyn = symdyn.derive("twolink", "newton_euler")
    out = tmp_path / "twolink"
    emit(dyn, "all", out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    # a Program whose M reads qd cannot be emitted as M(q): refused before writing
    q1, qd1 = dyn.q[0], dyn.qd[0]
    program = build_program(dyn)
    broken = Program(program.inputs, program.assignments,
                     {**program.outputs, "M": sp.ImmutableMatrix([[qd1, q1], [q1, q1]])})
    with pytest.raises(CodegenError, match="reads the input qd"):
        emit(dyn, "c", out, program=broken)
    # a failure while moving the new directory into place
    real_rename = os.rename

    def failing(src, dst):
        if str(src).endswith(".tmp"):
            raise OSError(28, "No space left on device")
        return real_rename(src, dst)

    monkeypatch.setattr(os, "rename", failing)
    with pytest.raises(CodegenError, match="No space left"):
        emit(dyn, "c", out)
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["twolink"]   # no leftovers
    # a successful run replaces the directory as a whole
    emit(dyn, "c", out)
    assert sorted(p.name for p in out.iterdir()) == ["report.json", "report.md",
                                                     "twolink.c", "twolink.h"]


def test_refuses_to_replace_a_directory_holding_other_files(tmp_path):
    (tmp_path / "mine.txt").write_text("keep me")
    with pytest.raises(CodegenError, match="mine.txt"):
        write_directory(tmp_path, {"twolink.c": ""}, "twolink")
    assert (tmp_path / "mine.txt").read_text() == "keep me"
    (tmp_path / "file").write_text("")
    with pytest.raises(CodegenError, match="not a directory"):
        write_directory(tmp_path / "file", {"twolink.c": ""}, "twolink")


def test_terms_can_come_from_other_derivations(tmp_path):
    """build_program(sources=) + emit(methods=): the seam for issue 3's cheapest route."""
    ne = model("twolink").dyn
    lagrange = symdyn.derive("twolink", "lagrange")
    program = build_program(ne, sources={"M": lagrange, "G": lagrange})
    methods = {"M": "lagrange", "G": "lagrange", "qdd": "lagrange+newton_euler"}
    emit(ne, "numpy", tmp_path / "mixed", program=program, methods=methods)
    report = json.loads((tmp_path / "mixed" / "report.json").read_text())
    assert {k: v["method"] for k, v in report["emitted"].items()} == \
        {"M": "lagrange", "C": "newton_euler", "G": "lagrange", "F": "newton_euler",
         "tau": "newton_euler", "qdd": "lagrange+newton_euler", "fk": "kinematics",
         "jacobian": "kinematics", "jacobian_dot_qd": "kinematics",
         "tau_derivatives": "newton_euler",
         "qdd_derivatives": "lagrange M, newton_euler tau"}
    assert "from lagrange, route" in (tmp_path / "mixed" / "twolink_numpy.py").read_text()
    check_against_model(NumpyTarget(tmp_path / "mixed" / "twolink_numpy.py", False),
                        model("twolink"), "mixed twolink")
    with pytest.raises(CodegenError, match="another robot"):
        build_program(ne, sources={"M": model("planar3").dyn})


@pytest.mark.parametrize("key", ["puma560", "polar"])
def test_forward_dynamics_is_appended_to_a_program_without_qdd(tmp_path, key):
    """A Program with only M..tau (e.g. issue 3's route) still gets NAME_qdd, from its tau."""
    m = model(key)
    inverse = m.program.select("M", "C", "G", "F", "tau")
    program = Program({k: v for k, v in inverse.inputs.items() if k != "tau"},
                      inverse.assignments, inverse.outputs)
    emit(m.dyn, "c", tmp_path / key, program=program)
    report = json.loads((tmp_path / key / "report.json").read_text())
    assert "qdd" in report["emitted"]
    target = CTarget(tmp_path / key, key, m.n, bool(m.dyn.params))
    check_against_model(target, m, f"{key} appended qdd")


def test_names_reach_code_only_as_identifiers(tmp_path):
    from dataclasses import replace
    dyn = symdyn.derive("twolink", "newton_euler")
    bad = replace(dyn, robot=replace(dyn.robot, name="x(); system"))
    with pytest.raises(CodegenError, match="not an identifier"):
        emit(bad, "c", tmp_path / "bad")
    assert not (tmp_path / "bad").exists()


def test_templates_are_found_in_an_installed_wheel(tmp_path):
    from hatchling.builders.wheel import WheelBuilder  # the dev extra has hatchling
    wheel = next(iter(WheelBuilder(str(ROOT)).build(directory=str(tmp_path),
                                                               versions=["standard"])))
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        archive.extractall(site)
    for name in ("c/NAME.h.j2", "c/NAME.c.j2", "numpy/NAME_numpy.py.j2",
                 "casadi/NAME_casadi.py.j2", "jax/NAME_jax.py.j2", "report/report.md.j2"):
        assert f"symdyn/templates/{name}" in names
    script = ("import symdyn.codegen.render as r, symdyn, pathlib, sys\n"
              "root = pathlib.Path(str(r.template_root()))\n"
              f"assert root == pathlib.Path({str(site)!r}) / 'symdyn' / 'templates', root\n"
              "dyn = symdyn.derive('twolink', 'lagrange')\n"
              f"symdyn.emit(dyn, 'c', {str(tmp_path / 'out')!r})\n")
    env = {**os.environ, "PYTHONPATH": str(site)}
    subprocess.run([sys.executable, "-c", script], check=True, env=env,
                   cwd=tmp_path)
    assert (tmp_path / "out" / "twolink.c").is_file()


# ------------------------------------------------------------------ CLI
def test_cli_generate(tmp_path):
    from click.testing import CliRunner

    from symdyn.cli.commands import main
    runner = CliRunner()
    result = runner.invoke(main, ["--quiet", "generate", "twolink", "--target", "numpy",
                                  "--method", "lagrange", "--out", str(tmp_path / "tw")])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in (tmp_path / "tw").iterdir()) == \
        ["report.json", "report.md", "twolink_numpy.py"]
    assert json.loads((tmp_path / "tw" / "report.json").read_text())["emitted"]["tau"][
        "method"] == "lagrange"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: Bad-Name\nconvention: standard\nlinks: []\n")
    result = runner.invoke(main, ["generate", str(bad), "--out", str(tmp_path / "x")])
    assert result.exit_code == 2
    assert "error: " in result.output and "Traceback" not in result.output
    assert not (tmp_path / "x").exists()
    for args in (["generate"], ["generate", "twolink", "--all"],
                 ["generate", "twolink", "--target", "fortran"]):
        assert runner.invoke(main, args).exit_code == 2, args
    with runner.isolated_filesystem(temp_dir=tmp_path):
        assert runner.invoke(main, ["-q", "generate", "twolink", "--target", "c"]).exit_code == 0
        assert Path("generated/twolink/twolink.c").is_file()
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    result = runner.invoke(main, ["generate", "twolink", "--out", str(tmp_path / "full")])
    assert result.exit_code == 2 and "notes.txt" in result.output


def test_kinematics_come_with_the_equations_of_motion_only():
    """fk, jacobian, J̇q̇, tau_derivatives and qdd_derivatives join every emission of M
    and tau; a Program of other functions (the regressors of `symdyn regressor --out`)
    is emitted as it is."""
    from symdyn.codegen.emission import method_emission
    dyn = model("twolink").dyn
    full = method_emission(dyn)
    assert list(full.functions)[-5:] == ["fk", "jacobian", "jacobian_dot_qd", "tau_derivatives",
                                         "qdd_derivatives"]
    assert full.routes["fk"].startswith("kinematics_program")
    gravity_only = method_emission(dyn, build_program(dyn).select("G"))
    assert list(gravity_only.functions) == ["G"]
