"""symdyn: closed-form robot dynamics by Lagrange, Newton–Euler and Kane, proven equal.

This module is the public API. The package below it is one folder per layer
(``docs/architecture.md`` draws them): :mod:`symdyn.robot` (the robot as data),
:mod:`symdyn.program` (the straight-line Program), :mod:`symdyn.dynamics` (the
result of a derivation), :mod:`symdyn.methods` (the formulations),
:mod:`symdyn.verify`, :mod:`symdyn.optimize`, :mod:`symdyn.codegen`,
:mod:`symdyn.run`, :mod:`symdyn.motors`, :mod:`symdyn.identification` and
:mod:`symdyn.cli`.

The modules the documentation names at the top of the package
(``symdyn.trajectory``, ``symdyn.runtime``, ``symdyn.pointmass``,
``symdyn.identify``, ``symdyn.compare``, …) are the modules of their layers
under their documented names: ``symdyn.runtime.load`` and ``from
symdyn.identify import steiglitz_mcbride`` work, and load the module of
:data:`PUBLIC_MODULES` (the same module object, imported on first use).

Examples
--------
>>> import symdyn
>>> robot = symdyn.load_robot("twolink")
>>> dyn = symdyn.derive(robot, method="lagrange")
>>> dyn.M.shape
(2, 2)
>>> symdyn.runtime.__name__
'symdyn.run.runtime'
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys

from symdyn._version import __version__
from symdyn.dynamics.result import Dynamics
from symdyn.errors import CodegenError, PlanningError, SpecError, SpecWarning, SymdynError
from symdyn.methods import derive
from symdyn.robot.loader import bundled_robots, load_robot
from symdyn.robot.spec import RobotSpec

__all__ = ["__version__", "load_robot", "bundled_robots", "derive", "check_equivalence",
           "generate", "emit", "Dynamics", "RobotSpec", "SymdynError", "SpecError",
           "CodegenError", "PlanningError", "SpecWarning", "trajectory", "analyse", "simulate", "regressor",
           "pointmass", "optimal", "PUBLIC_MODULES"]

#: The documented module names at the top of the package, and the module each one is.
PUBLIC_MODULES = {
    "trajectory": "symdyn.run.trajectory",
    "runtime": "symdyn.run.runtime",
    "simulation": "symdyn.run.simulation",
    "analysis": "symdyn.run.analysis",
    "compare": "symdyn.run.compare",
    "optimal": "symdyn.run.optimal",
    "energy": "symdyn.run.energy",
    "pointmass": "symdyn.robot.point_masses",
    "inertia": "symdyn.robot.inertia",
    "urdf": "symdyn.robot.urdf",
    "dh_extract": "symdyn.robot.dh_extract",
    "opcount": "symdyn.program.opcount",
    "trigcost": "symdyn.program.cost",
    "routes": "symdyn.optimize.routes",
    "identify": "symdyn.motors.identify",
    "constrained": "symdyn.motors.constrained",
    "linearise": "symdyn.motors.linearise",
    "experiments": "symdyn.motors.experiments",
    "parameter_identification": "symdyn.identification.least_squares",
}


class _PublicModuleFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds ``symdyn.NAME`` of :data:`PUBLIC_MODULES` as the module of its layer."""

    def find_spec(self, fullname, path=None, target=None):
        package, _, name = fullname.partition(".")
        if package != __name__ or name not in PUBLIC_MODULES:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)

    def create_module(self, spec):
        module = importlib.import_module(PUBLIC_MODULES[spec.name.partition(".")[2]])
        spec.loader_state = module.__spec__
        return module

    def exec_module(self, module):
        """Nothing runs again; the module keeps the spec of its own name."""
        module.__spec__ = module.__spec__.loader_state


if not any(isinstance(finder, _PublicModuleFinder) for finder in sys.meta_path):
    sys.meta_path.append(_PublicModuleFinder())


def __getattr__(name):
    """``symdyn.runtime`` and the other :data:`PUBLIC_MODULES`, imported on first use."""
    if name in PUBLIC_MODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'symdyn' has no attribute {name!r}")


def regressor(robot):
    """The regressor ``tau = Y·pi``; see :func:`symdyn.identification.regressor.regressor`."""
    from symdyn.identification.regressor import regressor as _regressor
    return _regressor(robot)


def check_equivalence(robot, **options):
    """Derive by every method and compare, and compare the emitted derivatives with each
    method's symbolic ones, as ``symdyn check`` does; see
    :func:`symdyn.verify.equivalence.check_equivalence` (``derivatives`` defaults to
    :func:`symdyn.codegen.emission.derivative_functions`; ``derivatives=None`` leaves
    the derivatives out)."""
    from symdyn.codegen.emission import derivative_functions
    from symdyn.verify.equivalence import check_equivalence as _check
    options.setdefault("derivatives", derivative_functions)
    return _check(robot, **options)


def generate(robot, target="all", out=None, *, method="cheapest", **options):
    """Write the code ``symdyn generate`` writes; see :func:`symdyn.codegen.write.generate`.

    Every function comes by its cheapest route across the three derivations
    (``method="cheapest"``), with ``report.md``/``report.json``; *robot* is a
    bundled name, a spec path or a :class:`RobotSpec`.
    """
    from symdyn.codegen.write import generate as _generate
    return _generate(robot, method, target, out, **options)


def emit(dyn, target="c", out=None, **options):
    """Write the code of ONE derivation *dyn* (its matrices after CSE); see
    :func:`symdyn.codegen.write.emit`. The cheapest code is :func:`generate`."""
    from symdyn.codegen.write import emit as _emit
    return _emit(dyn, target=target, out=out, **options)


def analyse(robot, traj, **options):
    """Torques, gravity load, inertia and energy along a trajectory; see
    :func:`symdyn.run.analysis.analyse`."""
    from symdyn.run.analysis import analyse as _analyse
    return _analyse(robot, traj, **options)


def simulate(robot, duration, q0, qd0=None, torque=None, method="DOP853", rtol=1e-8,
             atol=1e-10, t_eval=None, **options):
    """Forward-dynamics simulation; see :func:`symdyn.run.simulation.simulate`."""
    from symdyn.run.simulation import simulate as _simulate
    return _simulate(robot, duration, q0, qd0=qd0, torque=torque, method=method, rtol=rtol,
                     atol=atol, t_eval=t_eval, **options)
