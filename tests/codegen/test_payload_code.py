"""One generated library, any payload: M, C, G, tau and qdd against Pinocchio.

A random 3-joint arm whose payload (at a random tool frame) is given as the ten declared
parameters of :func:`oracle.random_arms.with_payload` is generated once by
``symdyn.generate`` for every target; two different payloads are then passed at run time
and compared with Pinocchio models that carry each payload as one more body at the tool
frame (``oracle.pin_model``: rnea, crba, computeCoriolisMatrix,
computeGeneralizedGravity, aba), relative error ≤ 1e-10. The derivatives of random arms
with a payload are compared in ``test_derivatives``.
"""

from __future__ import annotations

import ctypes
import importlib.util
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

from oracle.random_arms import random_dh_arm
from oracle.specs import physical_parameter_values
from require_oracles import oracle

pytestmark = pytest.mark.oracle

STRICT = ["gcc", "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-pedantic"]
#: function → (inputs, output shape per joint count)
FUNCTIONS = {"M": (("q",), "nn"), "C": (("q", "qd"), "nn"), "G": (("q",), "n"),
             "tau": (("q", "qd", "qdd"), "n"), "qdd": (("q", "qd", "tau"), "n")}


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem + "_payload", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module", params=["standard", "modified"])
def generated(request, tmp_path_factory):
    import symdyn
    rng = np.random.default_rng(2019 + len(request.param))
    robot, joints = random_dh_arm(rng, 3, request.param, payload=True, name="loaded")
    folder = tmp_path_factory.mktemp(f"payload_{request.param}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        symdyn.generate(robot, target="all", out=folder)
    library = folder / "libloaded.so"
    done = subprocess.run(STRICT + ["-shared", "-fPIC", str(folder / "loaded.c"), "-o",
                                    str(library), "-lm"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return robot, joints, folder, ctypes.CDLL(str(library)), rng


def _c(lib, name, n, inputs, params):
    pointer = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
    shape = (n, n) if FUNCTIONS[name][1] == "nn" else (n,)
    out = np.full(int(np.prod(shape)), np.nan)
    arrays = [np.ascontiguousarray(x, dtype=float) for x in inputs]
    function = getattr(lib, f"loaded_{name}")
    function.restype = None
    function(*[pointer(x) for x in arrays], pointer(out), pointer(params))
    return out.reshape(shape)


def test_one_library_serves_any_payload(pin, generated):
    from oracle.pin_model import pin_dynamics, pin_model
    robot, joints, folder, lib, rng = generated
    jax = oracle("jax")
    numpy_module = _load(folder / "loaded_numpy.py")
    casadi_functions = _load(folder / "loaded_casadi.py").functions()
    jax_module = _load(folder / "loaded_jax.py")
    n = robot.n
    for _ in range(2):                       # two payloads, the same generated code
        values = physical_parameter_values(robot.params, rng)
        params = np.array(values)
        model, data = pin_model(robot.substitute(dict(zip(robot.params, values))))
        for _ in range(2):
            q, qd, qdd = rng.uniform(-2, 2, (3, n))
            ref = pin_dynamics(model, data, q, qd, qdd)
            expected = {"M": ref.M, "C": ref.C, "G": ref.G, "tau": ref.tau, "qdd": qdd}
            state = {"q": q, "qd": qd, "qdd": qdd, "tau": ref.tau}
            for name, (inputs, _) in FUNCTIONS.items():
                args = [state[k] for k in inputs]
                with jax.enable_x64(True):
                    from_jax = np.asarray(getattr(jax_module, name)(*args, params=params))
                got = {"c": _c(lib, name, n, args, params),
                       "numpy": getattr(numpy_module, name)(*args, params=params),
                       "casadi": np.array(casadi_functions[name](*args, params)),
                       "jax": from_jax}
                want = np.asarray(expected[name], dtype=float)
                for target, value in got.items():
                    value = np.asarray(value, dtype=float).reshape(want.shape)
                    error = np.max(np.abs(value - want)) / max(1.0, np.max(np.abs(want)))
                    assert error <= 1e-10, f"{joints} {target} {name}: {error:.3g}"


def test_payload_moves_the_torque(pin, generated):
    """The comparison above can fail: Pinocchio without the payload body disagrees."""
    from dataclasses import replace

    from oracle.pin_model import pin_dynamics, pin_model
    robot, _, folder, lib, rng = generated
    values = physical_parameter_values(robot.params, rng)
    fixed = robot.substitute(dict(zip(robot.params, values)))
    model, data = pin_model(replace(fixed, payload=None))
    q, qd, qdd = rng.uniform(-2, 2, (3, robot.n))
    bare = pin_dynamics(model, data, q, qd, qdd).tau
    ours = _c(lib, "tau", robot.n, [q, qd, qdd], np.array(values))
    assert np.max(np.abs(ours - bare)) > 1e-3
