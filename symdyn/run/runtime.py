"""The one seam through which analysis runs a robot's generated code.

Trajectory analysis, simulation, model comparison, actuators and
identification never evaluate sympy expressions at run time: they call
:func:`load`, which

1. generates the robot's code with the code generator
   (:func:`symdyn.codegen.emission.cheapest_emission` — what ``symdyn generate``
   writes — or one formulation's :func:`symdyn.codegen.emission.method_emission`),
2. compiles the C, together with batch loops and an adaptive Runge–Kutta
   integrator (``templates/runtime/``), into a shared library with the system C
   compiler (``$CC``, default ``gcc``; ``-O3 -fPIC -shared``) and loads it with
   :mod:`ctypes` — or imports the numpy module (``backend="numpy"``), and
3. returns a :class:`Runtime`: vectorised, numpy-friendly ``M, C, G, F, tau,
   qdd`` over arrays of states, the raw C function pointers, and the
   integrator entry point that :mod:`symdyn.simulate` drives.

Builds are cached on disk (:mod:`symdyn.codegen.buildcache`), so a robot is derived and
compiled once:

- the generated sources under ``CACHE/sources/<key>/``, keyed by a hash of the
  spec's mathematical content, the route and symdyn's own source (any change to
  the code generator gives a new key), and
- the shared library under ``CACHE/lib/<hash>/``, keyed by a hash of the
  generated C source, the runtime helpers and the compiler command.

``CACHE`` is ``$SYMDYN_CACHE_DIR``, else ``$XDG_CACHE_HOME/symdyn``, else
``~/.cache/symdyn``. Writes are lock-free and atomic: every entry is written to
a temporary name in the same folder and renamed into place, so concurrent
processes either find a complete entry or build their own identical one.

Examples
--------
>>> import numpy as np, symdyn
>>> from symdyn import runtime
>>> rt = runtime.load("twolink", route="newton_euler")
>>> q = np.zeros((4, 2)); qd = np.ones((4, 2))
>>> rt.M(q).shape, rt.tau(q, qd, 0 * q).shape
((4, 2, 2), (4, 2))
>>> tau = rt.tau(q, qd, qd)
>>> bool(np.allclose(rt.qdd(q, qd, tau), qd))
True
"""

from __future__ import annotations

import ctypes
import json
import threading
from dataclasses import dataclass, field
from importlib import util as importlib_util
from pathlib import Path
from typing import Callable

import numpy as np

from symdyn.codegen.buildcache import (
    ROUTES,
    cache_dir,
    compile_library,
    generated_sources,
    resolved_route,
    spec_fingerprint,
)
from symdyn.dynamics.result import Dynamics
from symdyn.dynamics.signatures import (
    DERIVATIVE_FUNCTIONS,
    DYNAMICS_FUNCTIONS,
    FUNCTION_INPUTS,
    KINEMATIC_FUNCTIONS,
    KINEMATIC_INPUTS,
    RESULT_ARRAYS,
)
from symdyn.errors import CodegenError, SymdynError
from symdyn.robot.loader import load_robot
from symdyn.verify.singular_mass import refuse_forward_dynamics, singular_state_message

__all__ = ["load", "casadi_functions", "Runtime", "cache_dir", "spec_fingerprint", "generated_sources",
           "compile_library", "ROUTES", "RUNTIME_BACKENDS", "DYNAMICS_FUNCTIONS", "Tableau",
           "TorqueCallback", "IntegratorStats"]

#: Where the generated code runs: compiled C through ctypes, or the numpy module.
RUNTIME_BACKENDS = ("c", "numpy")

#: The motor-coupled functions of a robot with an actuator on every joint:
#: ``NAME_xdot(x, V, xdot)``, ``NAME_A(x, V, A)``, ``NAME_B(x, V, B)``.
COUPLED_NAMES = ("xdot", "A", "B")


_memo: dict[tuple, "Runtime"] = {}
_memo_lock = threading.Lock()

# ------------------------------------------------------- C integrator types
TorqueCallback = ctypes.CFUNCTYPE(None, ctypes.c_double, ctypes.POINTER(ctypes.c_double),
                                  ctypes.POINTER(ctypes.c_double),
                                  ctypes.POINTER(ctypes.c_double))
"""C type of a torque callback ``void f(double t, const double *q, const double *qd, double *tau)``."""

_P = ctypes.POINTER(ctypes.c_double)


class Tableau(ctypes.Structure):
    """An explicit embedded Runge–Kutta method, as the C integrator takes it."""

    _fields_ = [("n_stages", ctypes.c_int), ("error_order", ctypes.c_int),
                ("dop853", ctypes.c_int), ("A", _P), ("B", _P), ("C", _P), ("E", _P),
                ("E3", _P), ("E5", _P)]


class _Torque(ctypes.Structure):
    _fields_ = [("mode", ctypes.c_int), ("count", ctypes.c_long), ("times", _P),
                ("values", _P), ("fn", TorqueCallback), ("friction", _P),
                ("friction_velocity", ctypes.c_double)]


def _set_friction(spec: _Torque, friction, keep: list) -> None:
    """Let the C integrator subtract the smoothed Coulomb torque of *friction* (a
    :class:`~symdyn.run.friction.SmoothFriction`) from the applied one; None: nothing."""
    if friction is None or not friction.smoothed:
        return
    coefficients = friction.packed()
    keep.append(coefficients)
    spec.friction, spec.friction_velocity = _ptr(coefficients), friction.velocity_scale


class _Options(ctypes.Structure):
    _fields_ = [("rtol", ctypes.c_double), ("atol", ctypes.c_double),
                ("max_step", ctypes.c_double), ("lower", _P), ("upper", _P)]


class IntegratorStats(ctypes.Structure):
    """Counters of one C integration: evaluations, accepted and rejected steps, event."""

    _fields_ = [("nfev", ctypes.c_long), ("accepted", ctypes.c_long),
                ("rejected", ctypes.c_long), ("event_joint", ctypes.c_int),
                ("event_side", ctypes.c_int)]


def _ptr(array: np.ndarray | None):
    return None if array is None else array.ctypes.data_as(_P)


# ------------------------------------------------------------------ runtime
@dataclass
class Runtime:
    """A robot's generated code, loaded and ready to evaluate.

    Every function takes arrays of shape ``(..., n)`` (leading axes broadcast)
    and returns ``(..., n, n)`` for ``M`` and ``C``, ``(..., n)`` otherwise. A
    model with free parameters takes ``params=`` (length ``len(params)``, in
    :attr:`params` order).

    Attributes
    ----------
    name : str
    n : int
    params : tuple of str
        Free parameter names.
    backend : {"c", "numpy"}
    route : str
    ops : dict
        Operation counts per function (``symdyn.program.opcount``), as in ``report.json``.
    methods : dict
        The formulation each function's code came from.
    sources : Path
        Cache folder of the generated sources.
    library : Path or None
        The shared library (C backend).
    lib : ctypes.CDLL or None
        The loaded library; ``lib.NAME_M`` etc. are the generated functions and
        ``lib.symdyn_*_batch`` the batch loops.
    raw : dict
        ``{"M": ctypes function, ...}``: the generated C functions themselves
        (``raw["qdd"]`` is ``NAME_qdd(const double *q, const double *qd,
        const double *tau, double *qdd[, const double *params])``); a robot
        with an actuator on every joint also has ``"xdot"``, ``"A"``, ``"B"``
        (except from the quick build, which leaves them out)
        (``NAME_xdot(const double *x, const double *V, double *xdot[, params])``,
        see :mod:`symdyn.dynamics.actuators`; the numpy backend's module has them too).
    """

    name: str
    n: int
    params: tuple
    backend: str
    route: str
    ops: dict
    methods: dict
    sources: Path
    library: Path | None = None
    lib: ctypes.CDLL | None = None
    raw: dict = field(default_factory=dict)
    module: object = None

    # ---- helpers
    def _params(self, params) -> np.ndarray | None:
        if not self.params:
            if params is not None and len(np.atleast_1d(params)):
                raise SymdynError(f"{self.name} has no free parameters; params= is not used")
            return None
        if params is None:
            raise SymdynError(f"{self.name} has free parameters {', '.join(self.params)}: "
                              "give params= in that order")
        values = np.ascontiguousarray(params, dtype=float).reshape(-1)
        if values.size != len(self.params):
            raise SymdynError(f"params= needs {len(self.params)} values "
                              f"({', '.join(self.params)}), got {values.size}")
        return values

    def _arrays(self, named):
        arrays = []
        for label, value in named:
            array = np.asarray(value, dtype=float)
            if array.ndim == 0 or array.shape[-1] != self.n:
                raise ValueError(f"{label} must have shape (..., {self.n}), got {array.shape}")
            arrays.append(array)
        lead = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
        flat = [np.ascontiguousarray(np.broadcast_to(a, lead + (self.n,))).reshape(-1, self.n)
                for a in arrays]
        return lead, flat

    def _call(self, function: str, named, params, matrix: bool):
        p = self._params(params)
        if self.backend == "numpy":
            kwargs = {"params": p} if self.params else {}
            return getattr(self.module, function)(*(v for _, v in named), **kwargs)
        lead, flat = self._arrays(named)
        count = flat[0].shape[0]
        shape = (count, self.n, self.n) if matrix else (count, self.n)
        out = np.empty(shape)
        getattr(self.lib, f"symdyn_{function}_batch")(
            ctypes.c_long(count), *(_ptr(a) for a in flat), _ptr(out), _ptr(p))
        return out.reshape(lead + shape[1:])

    # ---- the six functions
    def M(self, q, params=None) -> np.ndarray:
        """Joint-space inertia matrix (motor inertia included), shape ``(..., n, n)``."""
        return self._call("M", [("q", q)], params, True)

    def C(self, q, qd, params=None) -> np.ndarray:
        """Coriolis/centrifugal matrix (Christoffel form), shape ``(..., n, n)``."""
        return self._call("C", [("q", q), ("qd", qd)], params, True)

    def G(self, q, params=None) -> np.ndarray:
        """Gravity torque, shape ``(..., n)``."""
        return self._call("G", [("q", q)], params, False)

    def F(self, qd, params=None) -> np.ndarray:
        """Friction torque the actuators supply, shape ``(..., n)``."""
        return self._call("F", [("qd", qd)], params, False)

    def tau(self, q, qd, qdd, params=None) -> np.ndarray:
        """Inverse dynamics ``M qdd + C qd + G + F``, shape ``(..., n)``."""
        return self._call("tau", [("q", q), ("qd", qd), ("qdd", qdd)], params, False)

    def qdd(self, q, qd, tau, params=None) -> np.ndarray:
        """Forward dynamics ``M⁻¹ (tau − C qd − G − F)``, shape ``(..., n)``.

        Raises
        ------
        SymdynError
            Where M is singular to working precision at a finite state (qdd not finite).
        """
        out = self._call("qdd", [("q", q), ("qd", qd), ("tau", tau)], params, False)
        finite = np.isfinite(out).all(axis=-1)
        if not finite.all():
            inputs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (q, qd, tau)))
            given = np.all([np.isfinite(a).all(axis=-1) for a in inputs], axis=0)
            bad = np.argwhere(np.broadcast_to(given & ~finite, finite.shape))
            if bad.size:
                index = tuple(int(i) for i in bad[0])
                where = f"q = {np.asarray(inputs[0])[index].round(6).tolist()}" if index \
                    else f"q = {np.asarray(inputs[0]).round(6).tolist()}"
                raise SymdynError(singular_state_message(self.name, where))
        return out

    # ---- the kinematics and the derivatives: C functions called state by state
    def _each_state(self, function: str, named, params, shapes) -> tuple[np.ndarray, ...]:
        """The result arrays of *function* (each of its *shapes* per state) at every state.

        The kinematics are in every build, the derivatives in every build but the quick
        one (``load(..., derivatives=True)``).
        """
        p = self._params(params)
        if self.backend == "numpy" and hasattr(self.module, function):
            kwargs = {"params": p} if self.params else {}
            got = getattr(self.module, function)(*(v for _, v in named), **kwargs)
            return (np.asarray(got),) if len(shapes) == 1 else tuple(np.asarray(a) for a in got)
        fn = self.raw.get(function)
        if fn is None:
            hint = ": load it with derivatives=True" if function in DERIVATIVE_FUNCTIONS else ""
            raise CodegenError(f"the {self.route} build of {self.name} has no {function}{hint}")
        lead, flat = self._arrays(named)
        outs = [np.empty((flat[0].shape[0],) + shape) for shape in shapes]
        extra = (_ptr(p),) if p is not None else ()
        for k in range(flat[0].shape[0]):
            fn(*(_ptr(a[k]) for a in flat), *(_ptr(out[k]) for out in outs), *extra)
        return tuple(out.reshape(lead + shape) for out, shape in zip(outs, shapes))

    def _kinematics(self, function: str, named, params, shape) -> np.ndarray:
        return self._each_state(function, named, params, (shape,))[0]

    def fk(self, q, params=None) -> np.ndarray:
        """Transforms of link frames 1..n and of the tool frame in the base frame,
        shape ``(..., n + 1, 4, 4)``."""
        return self._kinematics("fk", [("q", q)], params, (self.n + 1, 4, 4))

    def jacobian(self, q, params=None) -> np.ndarray:
        """The tool frame's geometric Jacobian, rows [linear; angular] in base-frame
        axes (Pinocchio's LOCAL_WORLD_ALIGNED), shape ``(..., 6, n)``."""
        return self._kinematics("jacobian", [("q", q)], params, (6, self.n))

    def jacobian_dot_qd(self, q, qd, params=None) -> np.ndarray:
        """``J̇ q̇``, the tool's classical acceleration at ``q̈ = 0``, shape ``(..., 6)``."""
        return self._kinematics("jacobian_dot_qd", [("q", q), ("qd", qd)], params, (6,))

    # ---- the derivatives
    def _derivatives(self, function: str, named, params) -> tuple[np.ndarray, ...]:
        """The result arrays of a derivative function, each ``(..., n, n)``."""
        return self._each_state(function, named, params,
                                ((self.n, self.n),) * len(RESULT_ARRAYS[function]))

    def tau_derivatives(self, q, qd, qdd, params=None) -> tuple[np.ndarray, np.ndarray]:
        """``(∂τ/∂q, ∂τ/∂q̇)``, each ``(..., n, n)`` (a build with derivatives)."""
        return self._derivatives("tau_derivatives", [("q", q), ("qd", qd), ("qdd", qdd)],
                                 params)

    def qdd_derivatives(self, q, qd, tau, params=None) -> tuple[np.ndarray, ...]:
        """``(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)``, each ``(..., n, n)`` (a build with derivatives)."""
        return self._derivatives("qdd_derivatives", [("q", q), ("qd", qd), ("tau", tau)],
                                 params)

    # ---- the compiled integrator
    def integrate(self, tableau: Tableau, t0: float, t1: float, y0, *, rtol: float,
                  atol: float, max_step: float = np.inf, t_eval=None, torque=None,
                  limits=None, params=None, capacity: int = 4096,
                  max_points: int = 200_000, friction=None):
        """Run the C integrator from ``y0 = (q0, qd0)``; see :mod:`symdyn.simulate`.

        Parameters
        ----------
        tableau : Tableau
        t0, t1 : float
        y0 : array (2n,)
        t_eval : array, optional
            Store only these times (the steps are cut to land on them).
        torque : None, (times, values) or TorqueCallback
            Zero torque, a sampled profile (piecewise linear, held at the ends),
            or a C callback.
        limits : (lower, upper), optional
            Stop at the first time a joint leaves its limits.
        friction : symdyn.run.friction.SmoothFriction, optional
            Subtract its smoothed Coulomb torque from the applied one (for code
            generated without the Coulomb part; the stored ``tau`` stays the
            applied torque).

        Returns
        -------
        (t, y, tau, status, stats)
            ``t`` (k,), ``y`` (k, 2n), ``tau`` (k, n), the C status (0 done,
            2 step too small, 3 joint limit, 4 more than *max_points* steps: the
            first *max_points* are returned) and an :class:`IntegratorStats`.
        """
        if self.lib is None:
            raise SymdynError("the compiled integrator needs backend='c'")
        p = self._params(params)
        y0 = np.ascontiguousarray(y0, dtype=float).reshape(-1)
        keep = []
        spec = _Torque(0, 0, None, None, TorqueCallback())
        if isinstance(torque, TorqueCallback):
            spec.mode, spec.fn = 2, torque
        elif torque is not None:
            times = np.ascontiguousarray(torque[0], dtype=float)
            values = np.ascontiguousarray(torque[1], dtype=float).reshape(len(times), self.n)
            keep += [times, values]
            spec.mode, spec.count, spec.times, spec.values = 1, len(times), _ptr(times), \
                _ptr(values)
        _set_friction(spec, friction, keep)
        options = _Options(rtol, atol, max_step, None, None)
        if limits is not None:
            lower = np.ascontiguousarray(limits[0], dtype=float)
            upper = np.ascontiguousarray(limits[1], dtype=float)
            keep += [lower, upper]
            options.lower, options.upper = _ptr(lower), _ptr(upper)
        evals = None if t_eval is None else np.ascontiguousarray(t_eval, dtype=float)
        n_eval = 0 if evals is None else len(evals)
        if evals is not None:
            capacity = max(n_eval, 1)
        else:
            capacity = max(1, min(capacity, max_points))
        while True:
            t_out = np.empty(capacity)
            y_out = np.empty((capacity, 2 * self.n))
            tau_out = np.empty((capacity, self.n))
            stats = IntegratorStats()
            status = ctypes.c_int(0)
            count = self.lib.symdyn_integrate(
                ctypes.byref(tableau), ctypes.byref(spec), _ptr(p), ctypes.byref(options),
                ctypes.c_double(t0), ctypes.c_double(t1), _ptr(y0), ctypes.c_long(n_eval),
                _ptr(evals), ctypes.c_long(capacity), _ptr(t_out), _ptr(y_out),
                _ptr(tau_out), ctypes.byref(stats), ctypes.byref(status))
            if status.value != 1 or evals is not None:
                break
            if capacity >= max_points:
                status = ctypes.c_int(4)
                break
            capacity = min(4 * capacity, max_points)
        return t_out[:count], y_out[:count], tau_out[:count], status.value, stats

    def integrate_batch(self, tableau: Tableau, t0: float, t1: float, y0s, t_eval, *,
                        rtol: float, atol: float, max_step: float = np.inf, torque=None,
                        limits=None, params=None, friction=None):
        """The C integrator from many initial states, stored at the times *t_eval*.

        *friction* as in :meth:`integrate`.

        Returns
        -------
        (y, status, nfev)
            ``y`` (count, len(t_eval), 2n) (NaN after a stop), status (count,)
            and evaluations (count,).
        """
        if self.lib is None:
            raise SymdynError("the compiled integrator needs backend='c'")
        p = self._params(params)
        y0s = np.ascontiguousarray(y0s, dtype=float).reshape(-1, 2 * self.n)
        evals = np.ascontiguousarray(t_eval, dtype=float)
        count = y0s.shape[0]
        spec = _Torque(0, 0, None, None, TorqueCallback())
        keep = []
        if torque is not None:
            times = np.ascontiguousarray(torque[0], dtype=float)
            values = np.ascontiguousarray(torque[1], dtype=float).reshape(len(times), self.n)
            keep += [times, values]
            spec.mode, spec.count, spec.times, spec.values = 1, len(times), _ptr(times), \
                _ptr(values)
        _set_friction(spec, friction, keep)
        options = _Options(rtol, atol, max_step, None, None)
        if limits is not None:
            lower = np.ascontiguousarray(limits[0], dtype=float)
            upper = np.ascontiguousarray(limits[1], dtype=float)
            keep += [lower, upper]
            options.lower, options.upper = _ptr(lower), _ptr(upper)
        y_out = np.full((count, len(evals), 2 * self.n), np.nan)
        scratch = np.empty(max(len(evals), 1))
        stats = (IntegratorStats * count)()
        statuses = np.zeros(count, dtype=np.intc)
        self.lib.symdyn_integrate_batch(
            ctypes.byref(tableau), ctypes.byref(spec), _ptr(p), ctypes.byref(options),
            ctypes.c_double(t0), ctypes.c_double(t1), ctypes.c_long(count), _ptr(y0s),
            ctypes.c_long(len(evals)), _ptr(evals), _ptr(scratch), _ptr(y_out), stats,
            statuses.ctypes.data_as(ctypes.POINTER(ctypes.c_int)))
        return y_out, statuses, np.array([s.nfev for s in stats])


def _bind(lib: ctypes.CDLL, name: str, nparams: int) -> dict:
    double_p = ctypes.POINTER(ctypes.c_double)
    raw = {}
    for function in DYNAMICS_FUNCTIONS:
        fn = getattr(lib, f"{name}_{function}")
        fn.restype = None
        fn.argtypes = [double_p] * (len(FUNCTION_INPUTS[function]) + 1 + (1 if nparams else 0))
        raw[function] = fn
    for function in DYNAMICS_FUNCTIONS:
        batch = getattr(lib, f"symdyn_{function}_batch")
        batch.restype = None
        batch.argtypes = [ctypes.c_long] + [double_p] * (len(FUNCTION_INPUTS[function]) + 2)
    # the functions only some builds have, by their number of array arguments: the
    # motor-coupled model (actuated robots, not the quick build), the kinematics (every
    # build), the derivatives (every build but the quick one)
    optional = {**{function: 3 for function in COUPLED_NAMES},
                **{function: len(KINEMATIC_INPUTS[function]) + 1
                   for function in KINEMATIC_FUNCTIONS},
                **{function: 3 + len(RESULT_ARRAYS[function])
                   for function in DERIVATIVE_FUNCTIONS}}
    for function, arrays in optional.items():
        fn = getattr(lib, f"{name}_{function}", None)
        if fn is not None:
            fn.restype = None
            fn.argtypes = [double_p] * (arrays + (1 if nparams else 0))
            raw[function] = fn
    if hasattr(lib, "symdyn_coupled_rk4"):           # actuated robots (symdyn_coupled.c)
        lib.symdyn_coupled_rk4.restype = ctypes.c_int
    lib.symdyn_integrate.restype = ctypes.c_long
    lib.symdyn_integrate_batch.restype = ctypes.c_long
    return raw


def _import_numpy(path: Path, name: str):
    module_name = f"_symdyn_runtime_{name}_{path.parent.name}"
    spec = importlib_util.spec_from_file_location(module_name, path)
    module = importlib_util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load(robot, *, backend: str = "c", route: str = "auto", strict: bool = False,
         derivatives: bool = False,
         progress: Callable[[str], None] | None = None) -> Runtime:
    """Generate (or find cached), compile and load a robot's code.

    Parameters
    ----------
    robot : str, Path, RobotSpec or Dynamics
        A bundled name or spec path (loaded by :func:`symdyn.load_robot`), a
        spec, or a derivation (its own method's Program is emitted).
    backend : {"c", "numpy"}
        Compiled C through ctypes (fast; needs a C compiler) or the numpy module.
    route : str
        ``"auto"`` (default): the full build if it is cached, else the quick
        build; ``"cheapest"``: the full build, what ``symdyn generate`` emits (all
        three derivations and the route search, 10–30 s for a 6–7-joint arm the
        first time); ``"quick"``: the customised recursions only (a few seconds);
        or one formulation's own Program (:data:`ROUTES`).
    strict : bool
        Passed to :func:`symdyn.load_robot` for a name or path.
    derivatives : bool
        The code must have ``tau_derivatives`` and ``qdd_derivatives``
        (:meth:`Runtime.qdd_derivatives`): every build has them but the quick one,
        which becomes ``"quick+derivatives"``.
    progress : callable, optional
        Called with a message before each long step (derivation, compilation).

    Returns
    -------
    Runtime
        Memoised per process: loading the same robot twice returns the same object.

    Raises
    ------
    CodegenError
        Unknown backend or route, or the C compiler failed.
    """
    if backend not in RUNTIME_BACKENDS:
        raise CodegenError(f"unknown backend {backend!r}; choose one of {', '.join(RUNTIME_BACKENDS)}")
    if route not in ROUTES:
        raise CodegenError(f"unknown route {route!r}; choose one of {', '.join(ROUTES)}")
    source = robot if isinstance(robot, Dynamics) else load_robot(robot, strict=strict)
    spec = source.robot if isinstance(source, Dynamics) else source
    refuse_forward_dynamics(spec, "the runtime loads generated code, which always has qdd")
    if not isinstance(source, Dynamics):
        route = resolved_route(spec, route, derivatives)
    key_route = f"dyn:{source.method}" if isinstance(source, Dynamics) else route
    key = (spec_fingerprint(spec, key_route), backend, str(cache_dir()))
    with _memo_lock:
        if key in _memo:
            return _memo[key]
    folder = generated_sources(source, route, progress)
    meta = json.loads((folder / "meta.json").read_text(encoding="utf-8"))
    common = dict(name=meta["name"], n=meta["n"], params=tuple(meta["params"]),
                  backend=backend, route=meta["route"], ops=meta["ops"],
                  methods=meta["methods"], sources=folder)
    if backend == "c":
        library = compile_library(folder, progress)
        lib = ctypes.CDLL(str(library))
        runtime = Runtime(**common, library=library, lib=lib,
                          raw=_bind(lib, meta["name"], len(meta["params"])))
    else:
        module = _import_numpy(folder / f"{meta['name']}_numpy.py", meta["name"])
        runtime = Runtime(**common, module=module)
    with _memo_lock:
        _memo.setdefault(key, runtime)
        return _memo[key]


def casadi_functions(robot, *, route: str = "auto", strict: bool = False,
                     progress: Callable[[str], None] | None = None) -> dict:
    """The robot's generated CasADi functions, from the same cached build as :func:`load`.

    Parameters
    ----------
    robot, route, strict, progress
        As for :func:`load`.

    Returns
    -------
    dict of casadi.Function
        ``functions()`` of the build's ``NAME_casadi.py`` (SX): ``M``, ``C``, ``G``, ``F``,
        ``tau``, ``qdd``, the kinematics and, in every build but the quick one, the
        derivatives; inputs are column vectors (and ``params`` last, with free parameters).

    Examples
    --------
    >>> fns = casadi_functions("twolink", route="newton_euler")
    >>> [float(x) for x in fns["G"]([0, 0]).full().ravel()] == list(load(
    ...     "twolink", route="newton_euler").G([0.0, 0.0]))
    True
    """
    if route not in ROUTES:
        raise CodegenError(f"unknown route {route!r}; choose one of {', '.join(ROUTES)}")
    source = robot if isinstance(robot, Dynamics) else load_robot(robot, strict=strict)
    if not isinstance(source, Dynamics):
        route = resolved_route(source, route)
    folder = generated_sources(source, route, progress)
    meta = json.loads((folder / "meta.json").read_text(encoding="utf-8"))
    path = folder / f"{meta['name']}_casadi.py"
    if not path.is_file():
        raise CodegenError(f"the cached build {folder} has no {path.name}")
    return _import_numpy(path, meta["name"]).functions()
