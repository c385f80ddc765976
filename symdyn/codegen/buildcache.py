"""Building and caching a robot's generated code: the sources, and the compiled library.

The half of the runtime seam (:mod:`symdyn.run.runtime`) that touches the disk:

- :func:`generated_sources` writes the robot's C and numpy code under
  ``CACHE/sources/<key>/``, keyed by :func:`spec_fingerprint` (a hash of the
  spec's mathematical content, the route and symdyn's own source, so any change
  to the code generator gives a new key);
- :func:`compile_library` compiles it, with the batch loops and the adaptive
  Runge–Kutta integrator of ``templates/runtime/``, into ``CACHE/lib/<hash>/``,
  keyed by a hash of the C sources and the compiler command.

``CACHE`` is :func:`cache_dir`. Writes are lock-free and atomic: every entry is
written to a temporary name in the same folder and renamed into place, so
concurrent processes either find a complete entry or build their own identical one.

Examples
--------
>>> from symdyn.robot.loader import load_robot
>>> a = spec_fingerprint(load_robot("twolink"))
>>> a == spec_fingerprint(load_robot("twolink")) != spec_fingerprint(load_robot("twolink"), "kane")
True
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Callable, Mapping

import sympy as sp

from symdyn._version import __version__
from symdyn.dynamics.result import Dynamics
from symdyn.dynamics.signatures import DYNAMICS_FUNCTIONS, FUNCTION_INPUTS
from symdyn.errors import CodegenError
from symdyn.files import stage_files
from symdyn.robot.spec import RobotSpec

__all__ = ["cache_dir", "spec_fingerprint", "generated_sources", "compile_library",
           "ROUTES", "GENERATOR_MODULES", "generator_sources", "resolved_route"]

#: How the code to compile is built: ``"auto"`` (the default of the runtime: the
#: full build if one is cached, else the quick one), ``"cheapest"`` (the full build,
#: what ``symdyn generate`` emits: three derivations and the route search),
#: ``"quick"`` (the customised recursions only,
#: :func:`~symdyn.codegen.emission.quick_emission`: seconds on a 7-joint arm),
#: ``"quick+derivatives"`` (the same with ``tau_derivatives`` and ``qdd_derivatives``, what
#: an implicit integrator needs: a few seconds more), or one formulation's own Program.
ROUTES = ("auto", "cheapest", "quick", "quick+derivatives", "lagrange", "newton_euler", "kane")

_CFLAGS = ("-std=c99", "-O3", "-fPIC", "-shared")


# ------------------------------------------------------------------- cache
def cache_dir() -> Path:
    """The on-disk cache folder (created on first use).

    ``$SYMDYN_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/symdyn``, else
    ``~/.cache/symdyn``.
    """
    if os.environ.get("SYMDYN_CACHE_DIR"):
        return Path(os.environ["SYMDYN_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "symdyn"


#: The modules that produce the generated code; with every symdyn module they import,
#: directly or not, at module level or inside a function, they are the sources the cache
#: key covers (:func:`generator_sources`).
GENERATOR_MODULES = ("symdyn.codegen.write", "symdyn.codegen.buildcache")


def _imported_modules(path: Path, module: str, package_root: Path) -> set[str]:
    """The symdyn modules *path* imports (read from its source)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            names = [base] + [f"{base}.{alias.name}" for alias in node.names]
        found.update(name for name in names if name.split(".")[0] == "symdyn")
    return found


def _module_file(name: str, package_root: Path) -> Path | None:
    parts = name.split(".")[1:]
    if not parts:
        return package_root / "__init__.py"
    for candidate in (package_root.joinpath(*parts[:-1], parts[-1] + ".py"),
                      package_root.joinpath(*parts, "__init__.py")):
        if candidate.is_file():
            return candidate
    return None


def generator_sources() -> list[Path]:
    """The source files of :data:`GENERATOR_MODULES` and of every module they import.

    The closure is read from the ``import`` statements of the package's source
    (nothing is imported), so a module that starts shaping the generated code is
    covered as soon as something imports it; the ``__init__`` files of their
    packages (which run on every import of their modules) are included too.
    """
    package_root = Path(__file__).resolve().parents[1]
    seen: dict[str, Path] = {}
    todo = list(GENERATOR_MODULES)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        path = _module_file(name, package_root)
        if path is None:
            continue
        seen[name] = path
        todo.extend(_imported_modules(path, name, package_root))
    # the __init__ of every package on the way runs first; what the package root's own
    # functions import on demand (the public API of symdyn/__init__) is not followed
    parents = {".".join(name.split(".")[:k]) for name in seen for k in range(1, name.count(".") + 1)}
    for name in parents - set(seen):
        path = _module_file(name, package_root)
        if path is not None:
            seen[name] = path
    return sorted(seen.values())


def _code_hash() -> str:
    """Hash of the code generator's sources and of the templates: a new generator, a new key."""
    from symdyn.codegen.render import template_root
    digest = hashlib.sha256(__version__.encode())
    package = Path(__file__).resolve().parents[1]
    for path in generator_sources():
        digest.update(str(path.relative_to(package)).encode())
        digest.update(path.read_bytes())
    root = Path(str(template_root()))
    for item in sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts):
        digest.update(str(item.relative_to(root)).encode())
        digest.update(item.read_bytes())
    return digest.hexdigest()


_CODE_HASH: str | None = None


#: Spec fields that never reach the generated code: where the spec came from (stamps
#: name the file; the cache serves equal content from any file) and the warnings said.
_NOT_IN_KEY = ("source", "warnings")


def _canonical(value) -> str:
    """Text of *value* that is equal exactly when the values are: dataclasses field by
    field, sequences item by item, sympy objects by ``srepr``."""
    if dataclasses.is_dataclass(value):
        fields = [f.name for f in dataclasses.fields(value) if f.name not in _NOT_IN_KEY]
        return (f"{type(value).__name__}("
                + ", ".join(f"{name}={_canonical(getattr(value, name))}" for name in fields)
                + ")")
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_canonical(v) for v in value) + "]"
    if isinstance(value, sp.Basic):
        return sp.srepr(value)
    return repr(value)


def spec_fingerprint(spec: RobotSpec, route: str = "cheapest") -> str:
    """Hash of everything the generated code depends on (not the spec's file name).

    The key covers symdyn's version, the source of every module that shapes the
    generated code (:func:`generator_sources`), the templates, the route and every
    field of the spec but its source and warnings, so two specs with the same content
    give the same key whatever file they came from, and any other change gives another.
    """
    global _CODE_HASH
    if _CODE_HASH is None:
        _CODE_HASH = _code_hash()
    text = "\n".join([_CODE_HASH, route, _canonical(spec)])
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _write_entry(folder: Path, files: Mapping[str, str | bytes]) -> Path:
    """Write *files* as the cache entry *folder*, atomically (first complete one wins)."""
    if folder.is_dir():
        return folder
    staging = stage_files(folder, files)
    try:
        os.rename(staging, folder)
    except OSError:
        if not folder.is_dir():
            raise
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return folder


# --------------------------------------------------------- generated sources
def _emission(source: RobotSpec | Dynamics, route: str, say):
    """The :class:`~symdyn.codegen.emission.Emission` to compile: what ``symdyn generate`` writes."""
    from symdyn.codegen.emission import cheapest_emission, method_emission, quick_emission
    from symdyn.methods import derive

    if isinstance(source, Dynamics):
        say(f"building the program of {source.robot.name} ({source.method}, CSE)")
        return method_emission(source)
    if route == "cheapest":
        return cheapest_emission(source, progress=say)
    if route in ("quick", "quick+derivatives"):
        return quick_emission(source, derivatives=route == "quick+derivatives", progress=say)
    say(f"deriving {source.name} by {route}")
    dyn = derive(source, route)
    say(f"building the program of {source.name} ({route}, CSE)")
    return method_emission(dyn)


def resolved_route(spec: RobotSpec, route: str, derivatives: bool = False) -> str:
    """*route*, with ``"auto"`` made ``"cheapest"`` if that build is cached, else ``"quick"``.

    With *derivatives* (code that must have ``tau_derivatives`` and ``qdd_derivatives``,
    which every build but the quick one has), ``"quick"`` becomes ``"quick+derivatives"``.
    """
    if route == "auto":
        cached = cache_dir() / "sources" / spec_fingerprint(spec, "cheapest") / "meta.json"
        route = "cheapest" if cached.is_file() else "quick"
    return "quick+derivatives" if derivatives and route == "quick" else route


def generated_sources(robot: RobotSpec | Dynamics, route: str = "cheapest",
                      progress: Callable[[str], None] | None = None) -> Path:
    """The folder of the robot's generated C, numpy and CasADi code (built once, then cached).

    Parameters
    ----------
    robot : RobotSpec or Dynamics
        A spec (derived by *route*) or an existing derivation (its own method).
    route : str
        One of :data:`ROUTES`.

    Returns
    -------
    Path
        A folder holding ``NAME.h``, ``NAME.c``, ``NAME_numpy.py``, ``NAME_casadi.py``
        and ``meta.json`` (name, n, params, per-function operation counts and
        formulations, the route).
    """
    from symdyn.codegen.targets import prepare_functions, render_targets

    say = progress or (lambda message: None)
    if route not in ROUTES:
        raise CodegenError(f"unknown route {route!r}; choose one of {', '.join(ROUTES)}")
    spec = robot.robot if isinstance(robot, Dynamics) else robot
    route = route if isinstance(robot, Dynamics) else resolved_route(spec, route)
    key_route = f"dyn:{robot.method}" if isinstance(robot, Dynamics) else route
    folder = cache_dir() / "sources" / spec_fingerprint(spec, key_route)
    if (folder / "meta.json").is_file():
        return folder
    emission = _emission(robot, route, say)
    missing = [name for name in DYNAMICS_FUNCTIONS if name not in emission.functions]
    if missing:
        raise CodegenError(f"the program of {spec.name} lacks {', '.join(missing)}")
    functions = prepare_functions(emission)
    files = {}
    files.update(render_targets(("c", "numpy", "casadi"), spec, functions, emission.params))
    meta = {"name": spec.name, "n": spec.n, "params": [p.name for p in emission.params],
            "route": key_route, "symdyn": __version__,
            "actuated": "xdot" in emission.functions,
            "ops": {f.name: f.ops.to_dict() for f in functions},
            "methods": {f.name: f.method for f in functions}}
    files["meta.json"] = json.dumps(meta, indent=2, sort_keys=True) + "\n"
    return _write_entry(folder, files)


# ---------------------------------------------------------------- compiling
def _compiler() -> list[str]:
    return (os.environ.get("CC") or "gcc").split()


def compile_library(sources: Path, progress: Callable[[str], None] | None = None) -> Path:
    """Compile the robot code in *sources* with the runtime helpers; the cached ``.so``.

    The key is a hash of the C source, the header, the runtime helpers, the
    driver and the compiler command.

    Raises
    ------
    CodegenError
        If the compiler is missing or fails (its message is included).
    """
    from symdyn.codegen.render import render, template_root

    meta = json.loads((sources / "meta.json").read_text(encoding="utf-8"))
    name = meta["name"]
    functions = [{"name": f, "args": list(FUNCTION_INPUTS[f])} for f in DYNAMICS_FUNCTIONS]
    driver = render("runtime/driver.c.j2", name=name, n=meta["n"],
                    nparams=len(meta["params"]), functions=functions,
                    actuated=bool(meta.get("actuated")))
    helper = (template_root() / "runtime" / "symdyn_runtime.c").read_text(encoding="utf-8")
    coupled = ((template_root() / "runtime" / "symdyn_coupled.c").read_text(encoding="utf-8")
               if meta.get("actuated") else "")
    files = {f"{name}.c": (sources / f"{name}.c").read_text(encoding="utf-8"),
             f"{name}.h": (sources / f"{name}.h").read_text(encoding="utf-8"),
             "symdyn_runtime.c": helper, "driver.c": driver}
    if coupled:
        files["symdyn_coupled.c"] = coupled
    command = [*_compiler(), *_CFLAGS]
    digest = hashlib.sha256(" ".join(command).encode())
    for file_name in sorted(files):
        digest.update(file_name.encode() + b"\0" + files[file_name].encode() + b"\0")
    folder = cache_dir() / "lib" / digest.hexdigest()[:32]
    library = folder / f"lib{name}.so"
    if library.is_file():
        return library
    (progress or (lambda m: None))(f"compiling {name} (gcc {' '.join(_CFLAGS[1:3])})")
    with tempfile.TemporaryDirectory(prefix="symdyn-build-") as build:
        for file_name, text in files.items():
            Path(build, file_name).write_text(text, encoding="utf-8")
        out = Path(build, f"lib{name}.so")
        try:
            result = subprocess.run([*command, "-o", str(out), "driver.c", "-lm"], cwd=build,
                                    capture_output=True, text=True, timeout=600)
        except FileNotFoundError:
            raise CodegenError(f"no C compiler {_compiler()[0]!r} found (set CC, or use "
                               "backend='numpy')") from None
        if result.returncode != 0:
            raise CodegenError(f"compiling the generated code of {name} failed:\n"
                               f"{result.stderr.strip()[:4000]}")
        _write_entry(folder, {**files, f"lib{name}.so": out.read_bytes()})
    return library



