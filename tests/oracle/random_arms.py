"""Random DH arms for the oracle tests, and generated code of chosen functions of them.

:func:`random_dh_arm` draws an arm of n joints (revolute twice as often as prismatic) in
one DH convention from :func:`oracle.specs.random_spec_text` (random lengths, offsets,
twists, masses, realisable inertias, motors, optionally friction, a random gravity) and
gives it a random tool frame (a translation within ±0.3 m and roll, pitch, yaw within
±π, exact rationals) and, when asked, a payload at the tool frame whose ten values are
declared parameters (``mP, cPx, …, IxzP``: one library for any payload). :func:`write_functions` prints given Programs for the targets as
``symdyn generate`` would (:func:`symdyn.codegen.targets.prepare_functions` and
``render_target``), without the rest of an emission. Shared by the kinematics and the
derivatives tests of ``tests/codegen``.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace
from typing import Mapping

import numpy as np
import sympy as sp

from oracle.specs import random_spec_text
from symdyn.codegen.targets import prepare_functions, render_target
from symdyn.robot.expressions import parameter_symbol
from symdyn.robot.reader import load_spec_text
from symdyn.robot.spec import PayloadSpec

__all__ = ["ARMS", "PAYLOAD_PARAMETERS", "random_tool", "random_dh_arm", "with_payload",
           "write_functions"]

#: The payload's parameters of :func:`with_payload`, named so that
#: :func:`oracle.specs.physical_parameter_values` draws a mass, a centre of mass and a
#: diagonally dominant inertia for them.
PAYLOAD_PARAMETERS = ("mP", "cPx", "cPy", "cPz", "IxxP", "IyyP", "IzzP", "IxyP", "IyzP", "IxzP")

#: (joints, convention) of the random arms: 1–7 joints, both DH conventions.
ARMS = [(n, convention) for n in range(1, 8) for convention in ("standard", "modified")]


def random_tool(rng: np.random.Generator) -> tuple:
    """A random tool frame ``((xyz, rpy),)``, exact rationals."""
    xyz = tuple(sp.Rational(int(v), 1000) for v in rng.integers(-300, 300, 3))
    rpy = tuple(sp.Rational(int(v), 100) for v in rng.integers(-314, 314, 3))
    return ((xyz, rpy),)


def random_dh_arm(rng: np.random.Generator, n: int, convention: str, *,
                  friction: bool = False, payload: bool = False, name: str = "arm"):
    """A random n-joint arm with a random tool (and a payload given as parameters, if
    *payload*), and its joint string (``"RPR"`` …)."""
    joints = "".join(rng.choice(["R", "R", "P"]) for _ in range(n))
    text = random_spec_text(rng, n, convention, joints, friction=friction, name=name)
    robot = replace(load_spec_text(text, f"{name}.yaml"), tool=random_tool(rng))
    return (with_payload(robot) if payload else robot), joints


def with_payload(robot):
    """*robot* with a payload at its tool frame, its ten values the declared parameters
    :data:`PAYLOAD_PARAMETERS`, appended to the robot's own."""
    symbols = tuple(parameter_symbol(name) for name in PAYLOAD_PARAMETERS)
    return replace(robot, payload=PayloadSpec(symbols[0], symbols[1:4], symbols[4:]),
                   params=robot.params + symbols)


def write_functions(robot, functions: Mapping, folder: Path,
                    targets=("c", "numpy", "casadi"), methods: Mapping | None = None,
                    routes: Mapping | None = None) -> None:
    """Write the code of *functions* (name → finished Program) for each target."""
    emission = SimpleNamespace(
        dyn=SimpleNamespace(params=robot.params), params=robot.params,
        functions=dict(functions), methods=dict(methods or {}), routes=dict(routes or {}))
    printed = prepare_functions(emission)
    for target in targets:
        for file, text in render_target(target, robot, printed, robot.params).items():
            (Path(folder) / file).write_text(text)
