"""The generated derivatives of the dynamics against Pinocchio.

* ``tau_derivatives`` (∂τ/∂q, ∂τ/∂q̇) against ``pinocchio.computeRNEADerivatives``, plus
  the viscous friction's B·G² on the diagonal of ∂τ/∂q̇ where the spec has friction
  (Pinocchio models none; Coulomb friction is constant on each side of q̇ = 0 and adds
  nothing);
* ``qdd_derivatives`` (∂q̈/∂q, ∂q̈/∂q̇, M⁻¹) against ``pinocchio.computeABADerivatives``
  at the torque that reaches the links, ``tau − F(q̇)`` (F from the spec's friction
  fields: viscous B·G²·q̇, Coulomb |G|·Tc±), with ``− M⁻¹·B·G²`` added to ∂q̈/∂q̇ for the
  viscous friction; the motors' inertia is Pinocchio's armature.

Both on the model ``oracle.pin_model`` builds from the spec (no one here wrote Pinocchio),
at seeded random states, relative error ≤ 1e-10 (of the largest entry, floor 1); for
``qdd_derivatives`` ≤ max(1e-10, 100·cond(M)·eps), the accuracy of a backward-stable solve
(the emitted code solves against the LDLᵀ factors of M, Pinocchio runs ABA: both are
accurate to about cond(M)·eps, and cond(M) reaches 1e8 on irb140_simplified_consistent),
and no comparison where M is singular to working precision (cond > 1e12:
irb140_simplified):

* every bundled robot, from the committed ``generated/`` code: C (strict flags, ctypes),
  numpy and CasADi;
* random arms of 1–7 joints in both DH conventions (revolute and prismatic joints, motors,
  viscous and Coulomb friction, a random tool frame, ``oracle.random_arms``), the two
  functions generated here by the quick build's construction
  (:func:`symdyn.codegen.emission.derivative_functions`) for C, numpy, CasADi and JAX.
  No payload: symdyn has no payload parameters yet.
"""

from __future__ import annotations

import ctypes
import importlib.util
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest
from oracle.random_arms import ARMS, random_dh_arm, write_functions
from oracle.specs import physical_parameter_values
from require_oracles import oracle

from symdyn.codegen.emission import derivative_functions
from symdyn.robot.loader import bundled_robots, load_robot

pytestmark = pytest.mark.oracle

ROOT = Path(__file__).resolve().parents[2]
STRICT = ["gcc", "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-pedantic"]


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem + "_derivatives", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _parameter_values(robot, rng) -> list[float]:
    """Physically valid values for polar's inertial parameters (masses in [1, 3],
    diagonally dominant inertias), lengths in ±0.3."""
    return physical_parameter_values(robot.params, rng)


def _relative(got, expected) -> float:
    got, expected = np.asarray(got, float), np.asarray(expected, float)
    return float(np.max(np.abs(got - expected)) / max(1.0, np.max(np.abs(expected))))


def _viscous(robot) -> np.ndarray:
    """diag(B·G²): the viscous friction's ∂F/∂q̇ (Pinocchio models no friction)."""
    return np.diag([float(link.friction.viscous * link.gear ** 2) if link.friction else 0.0
                    for link in robot.links])


def _friction(robot, qd) -> np.ndarray:
    """F(q̇) = B·G²·q̇ + |G|·Tc± (Tc+ for q̇ > 0, Tc− otherwise), per joint."""
    return np.array([float(link.friction.viscous * link.gear ** 2) * v
                     + float(abs(link.gear) * link.friction.coulomb[0 if v > 0 else 1])
                     if link.friction else 0.0 for link, v in zip(robot.links, qd)])


def _pin_tau_derivatives(pin, model, data, robot, q, qd, qdd):
    """Pinocchio's ∂τ/∂q, ∂τ/∂q̇ (RNEA derivatives), the viscous friction added."""
    n = robot.n
    dq, dqd, _ = pin.computeRNEADerivatives(model, data, q, qd, qdd)
    return np.asarray(dq).reshape(n, n), np.asarray(dqd).reshape(n, n) + _viscous(robot)


def _pin_qdd_derivatives(pin, model, data, robot, q, qd, tau):
    """Pinocchio's ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹ (ABA derivatives) at the torque reaching the links,
    tau − F(q̇), with −M⁻¹·B·G² added to ∂q̈/∂q̇; and cond(M)."""
    pin.computeABADerivatives(model, data, q, qd, tau - _friction(robot, qd))
    minv = np.triu(np.asarray(data.Minv))
    minv = minv + np.triu(minv, 1).T
    expected = (np.asarray(data.ddq_dq), np.asarray(data.ddq_dv) - minv @ _viscous(robot), minv)
    return expected, np.linalg.cond(np.linalg.inv(minv))


@pytest.mark.parametrize("name", bundled_robots())
def test_generated_derivatives_agree_with_pinocchio(pin, name, rng, tmp_path):
    from oracle.pin_model import pin_model
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot(name)
        values = _parameter_values(robot, rng)
        fixed = robot.substitute(dict(zip(robot.params, values))) if robot.params else robot
    n = robot.n
    source = ROOT / "generated" / name
    library = tmp_path / f"lib{name}.so"
    done = subprocess.run(STRICT + ["-shared", "-fPIC", str(source / f"{name}.c"), "-o",
                                    str(library), "-lm"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lib = ctypes.CDLL(str(library))
    tau_derivatives = getattr(lib, f"{name}_tau_derivatives")
    tau_derivatives.restype = None
    numpy_module = _load(source / f"{name}_numpy.py")
    casadi_functions = _load(source / f"{name}_casadi.py").functions()
    assert casadi_functions["tau_derivatives"].name_out() == ["dtau_dq", "dtau_dqd"]
    # a robot whose M is singular at every q has no forward dynamics, nor its derivatives
    forward_dynamics = hasattr(numpy_module, "qdd")
    assert forward_dynamics == hasattr(numpy_module, "qdd_derivatives")
    if forward_dynamics:
        qdd_derivatives = getattr(lib, f"{name}_qdd_derivatives")
        qdd_derivatives.restype = None
        assert casadi_functions["qdd_derivatives"].name_out() == ["dqdd_dq", "dqdd_dqd",
                                                                  "Minv"]
    params = np.array(values) if robot.params else None
    model, data = pin_model(fixed)            # motor inertia: the armature

    def pointer(array):
        return array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    extra = [pointer(params)] if params is not None else []
    kwargs = {"params": params} if params is not None else {}
    casadi_params = [params] if params is not None else []
    singular = []
    for _ in range(3):
        q, qd, qdd = rng.uniform(-2, 2, (3, n))
        expected = _pin_tau_derivatives(pin, model, data, fixed, q, qd, qdd)
        a, b = np.full(n * n, np.nan), np.full(n * n, np.nan)
        arrays = [np.ascontiguousarray(x) for x in (q, qd, qdd)]
        tau_derivatives(*[pointer(x) for x in arrays], pointer(a), pointer(b), *extra)
        got = {"c": (a.reshape(n, n), b.reshape(n, n)),
               "numpy": numpy_module.tau_derivatives(q, qd, qdd, **kwargs),
               "casadi": tuple(np.array(x) for x in casadi_functions["tau_derivatives"](
                   q, qd, qdd, *casadi_params))}
        for target, (got_q, got_qd) in got.items():
            assert _relative(got_q, expected[0]) <= 1e-10, f"{name} {target} dtau_dq"
            assert _relative(got_qd, expected[1]) <= 1e-10, f"{name} {target} dtau_dqd"
        if not forward_dynamics:
            continue
        tau = rng.uniform(-5, 5, n)
        expected, cond = _pin_qdd_derivatives(pin, model, data, fixed, q, qd, tau)
        outs = [np.full(n * n, np.nan) for _ in range(3)]
        arrays = [np.ascontiguousarray(x) for x in (q, qd, tau)]
        qdd_derivatives(*[pointer(x) for x in arrays], *[pointer(x) for x in outs], *extra)
        got = {"c": tuple(x.reshape(n, n) for x in outs),
               "numpy": numpy_module.qdd_derivatives(q, qd, tau, **kwargs),
               "casadi": tuple(np.array(x) for x in casadi_functions["qdd_derivatives"](
                   q, qd, tau, *casadi_params))}
        # a backward-stable solve is accurate to about cond(M)·eps, as qdd itself
        # (test_generated_shipped); an M singular to working precision
        # (irb140_simplified's rods) determines neither qdd nor its derivatives
        if cond > 1e12:
            singular.append(cond)
            continue
        tolerance = max(1e-10, 100 * cond * np.finfo(float).eps)
        for target, results in got.items():
            for label, value, reference in zip(("dqdd_dq", "dqdd_dqd", "Minv"), results,
                                               expected):
                assert _relative(value, reference) <= tolerance, \
                    f"{name} {target} {label} (cond M = {cond:.3g})"
    assert not singular or name == "irb140_simplified", singular


def test_numpy_tau_derivatives_broadcast(rng):
    module = _load(ROOT / "generated" / "puma560" / "puma560_numpy.py")
    q, qd, qdd = rng.uniform(-1, 1, (3, 4, 5, 6))
    dq, dqd = module.tau_derivatives(q, qd, qdd)
    assert dq.shape == dqd.shape == (4, 5, 6, 6)
    one_q, one_qd = module.tau_derivatives(q[2, 3], qd[2, 3], qdd[2, 3])
    assert np.array_equal(one_q, dq[2, 3]) and np.array_equal(one_qd, dqd[2, 3])


# ------------------------------------------------------------------ random arms, generated here
TARGETS = ("c", "numpy", "casadi", "jax")


class GeneratedDerivatives:
    """``tau_derivatives`` and ``qdd_derivatives`` of one robot, generated into *folder* for
    every target, called alike: ``tau(target, q, qd, qdd)``, ``qdd(target, q, qd, tau)``."""

    def __init__(self, robot, folder: Path, params=None):
        self.n, self.name, self.folder = robot.n, robot.name, folder
        self.params = None if params is None else np.asarray(params, dtype=float)
        functions = derivative_functions(robot)
        assert set(functions) == {"tau_derivatives", "qdd_derivatives"}
        write_functions(robot, functions, folder, targets=TARGETS)
        library = folder / f"lib{robot.name}.so"
        done = subprocess.run(STRICT + ["-shared", "-fPIC", str(folder / f"{robot.name}.c"),
                                        "-o", str(library), "-lm"],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        self.lib = ctypes.CDLL(str(library))
        self.numpy = _load(folder / f"{robot.name}_numpy.py")
        self.casadi = _load(folder / f"{robot.name}_casadi.py").functions()
        self._jax = None

    def _c(self, function: str, inputs, outputs: int):
        pointer = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
        outs = [np.full(self.n * self.n, np.nan) for _ in range(outputs)]
        arrays = [np.ascontiguousarray(x, dtype=float) for x in inputs]
        call = getattr(self.lib, f"{self.name}_{function}")
        call.restype = None
        extra = [] if self.params is None else [pointer(self.params)]
        call(*[pointer(x) for x in arrays], *[pointer(x) for x in outs], *extra)
        return tuple(x.reshape(self.n, self.n) for x in outs)

    def call(self, target: str, function: str, *inputs):
        outputs = 2 if function == "tau_derivatives" else 3
        if target == "c":
            return self._c(function, inputs, outputs)
        keywords = {} if self.params is None else {"params": self.params}
        if target == "numpy":
            return getattr(self.numpy, function)(*inputs, **keywords)
        if target == "casadi":
            extra = [] if self.params is None else [self.params]
            return tuple(np.array(x) for x in self.casadi[function](*inputs, *extra))
        if self._jax is None:                 # jax is an optional extra: this target only
            jax = oracle("jax")
            self._jax = (jax, _load(self.folder / f"{self.name}_jax.py"))
        jax, module = self._jax
        with jax.enable_x64(True):            # float64 here only; the module leaves it alone
            return tuple(np.asarray(x) for x in getattr(module, function)(*inputs, **keywords))


@pytest.fixture(scope="module")
def random_arm(tmp_path_factory):
    """``random_arm(n, convention)`` → (robot with the payload's values put in, joints,
    generated code called with those values), made once each (the four targets' tests of
    one arm share it)."""
    made: dict = {}

    def get(n: int, convention: str):
        if (n, convention) not in made:
            rng = np.random.default_rng(2000 * n + len(convention))
            robot, joints = random_dh_arm(rng, n, convention, friction=True, payload=True)
            values = physical_parameter_values(robot.params, rng)
            fixed = robot.substitute(dict(zip(robot.params, values)))
            folder = tmp_path_factory.mktemp(f"arm{n}{convention}")
            made[(n, convention)] = fixed, joints, GeneratedDerivatives(robot, folder, values)
        return made[(n, convention)]
    return get


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("n, convention", [
    pytest.param(n, c, marks=pytest.mark.slow) if n >= 4 else (n, c) for n, c in ARMS])
def test_random_dh_arm_derivatives_agree_with_pinocchio(pin, random_arm, n, convention, target):
    """Random arms with motors (Pinocchio's armature), viscous and Coulomb friction, a tool
    frame and a payload at it given as parameters (one more Pinocchio body at the tool)."""
    from oracle.pin_model import pin_model
    robot, joints, generated = random_arm(n, convention)
    model, data = pin_model(robot)
    states = np.random.default_rng([2000 * n + len(convention), TARGETS.index(target)])
    for _ in range(3):
        q, qd, qdd = states.uniform(-2, 2, (3, n))
        tau = states.uniform(-5, 5, n)
        what = f"{joints} {convention} {target}"
        expected = _pin_tau_derivatives(pin, model, data, robot, q, qd, qdd)
        got = generated.call(target, "tau_derivatives", q, qd, qdd)
        for label, value, reference in zip(("dtau_dq", "dtau_dqd"), got, expected):
            assert _relative(value, reference) <= 1e-10, f"{what} {label}"
        expected, cond = _pin_qdd_derivatives(pin, model, data, robot, q, qd, tau)
        assert cond < 1e12, f"{what}: M singular to working precision (cond {cond:.3g})"
        tolerance = max(1e-10, 100 * cond * np.finfo(float).eps)
        got = generated.call(target, "qdd_derivatives", q, qd, tau)
        for label, value, reference in zip(("dqdd_dq", "dqdd_dqd", "Minv"), got, expected):
            assert _relative(value, reference) <= tolerance, \
                f"{what} {label} (cond M = {cond:.3g})"
