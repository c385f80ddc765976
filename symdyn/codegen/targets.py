"""One configuration per target (C, numpy, CasADi, JAX): file names, symbol slots, statements
for the templates.

A target is a printer (:mod:`symdyn.codegen.printers`), a symbol-to-text map
and a set of templates. This module turns the emitted
:class:`~symdyn.program.form.Program` into plain data — per function its arguments,
its statements (``kind``, target, printed expression) and its results (output
slot, printed expression), plus its operation count — which the templates only
lay out.

The functions of docs/design.md and their inputs are :data:`SIGNATURES`; each is
the sub-program ``program.select(name)``, which must read only the inputs its
signature has.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import sympy as sp

from symdyn._version import __version__
from symdyn.codegen.printers import (
    C_RESERVED,
    PYTHON_RESERVED,
    CasadiPrinter,
    CPrinter,
    JaxPrinter,
    NumpyPrinter,
)
from symdyn.codegen.render import render
from symdyn.dynamics.signatures import (
    DERIVATIVE_INPUTS,
    FUNCTION_INPUTS,
    KINEMATIC_INPUTS,
    RESULT_ARRAYS,
    RESULT_NAMES,
)
from symdyn.errors import CodegenError
from symdyn.parallel import run_tasks
from symdyn.program.form import Program
from symdyn.program.opcount import OpCount, count_ops
from symdyn.robot.expressions import IDENTIFIER

__all__ = ["SIGNATURES", "TARGETS", "EmittedFunction", "prepare_functions", "render_target",
           "render_targets", "printed_function", "printing_tasks", "render_printed",
           "target_files"]

#: name → input groups of its signature (params, when present, always comes last): the
#: functions of the equations of motion, then the regressors and the motor-coupled model.
SIGNATURES: Mapping[str, tuple[str, ...]] = {
    **FUNCTION_INPUTS,
    "regressor": ("q", "qd", "qdd"),
    "regressor_base": ("q", "qd", "qdd"),
    # the DC-motor coupled model (robots with an actuator on every joint)
    "xdot": ("x", "V"),
    "A": ("x", "V"),
    "B": ("x", "V"),
    # kinematics of the link and tool frames
    **KINEMATIC_INPUTS,
    # derivatives of the dynamics
    **DERIVATIVE_INPUTS,
}

#: What each function returns, for comments and docstrings.
DESCRIPTIONS: Mapping[str, str] = {
    "M": "joint-space inertia matrix M(q), motor inertia included",
    "C": "Coriolis/centrifugal matrix C(q, qd) (Christoffel form, C qd = velocity terms)",
    "G": "gravity torque G(q)",
    "F": "friction torque F(qd) the actuators supply",
    "tau": "inverse dynamics tau = M qdd + C qd + G + F",
    "qdd": "forward dynamics qdd = M^-1 (tau - C qd - G - F), by an unrolled LDL^T solve",
    "regressor": "inertial-parameter regressor Y(q, qd, qdd), tau = Y pi (row-major n x p)",
    "regressor_base": "base-parameter regressor Y_b(q, qd, qdd), tau = Y_b pi_b (row-major)",
    "xdot": "motor-coupled state equations xdot = f(x, V), x = (q, qd, i), V the armature "
            "voltages",
    "A": "Jacobian A = d xdot / d x of the motor-coupled model (3n x 3n)",
    "B": "Jacobian B = d xdot / d V of the motor-coupled model (3n x n)",
    "fk": "forward kinematics: the 4 x 4 transforms of link frames 1..n and of the tool "
          "frame in the base frame ((n+1) x 4 x 4, row-major)",
    "jacobian": "geometric Jacobian of the tool frame (6 x n, row-major): rows linear "
                "velocity of the tool origin, then angular velocity, base-frame axes",
    "jacobian_dot_qd": "Jdot qd of the tool frame (6): its classical acceleration at "
                       "qdd = 0, rows linear then angular, base-frame axes",
    "tau_derivatives": "derivatives of inverse dynamics: dtau_dq = d tau / d q and dtau_dqd = "
                       "d tau / d qd (n x n each, row-major; d tau / d qdd is M), viscous "
                       "friction included, Coulomb friction contributing nothing (constant "
                       "on each side of qd = 0)",
    "qdd_derivatives": "derivatives of forward dynamics at qdd = M^-1 (tau - h): dqdd_dq = "
                       "d qdd / d q and dqdd_dqd = d qdd / d qd (-M^-1 times those of tau), "
                       "and Minv = M^-1 = d qdd / d tau (n x n each, row-major), by the "
                       "LDL^T factors of M",
}

def _result_shape(name: str, rows: int, cols: int) -> tuple[int, ...]:
    """The shape a numpy (and JAX) function returns per state: fk's stacked 4(n+1) x 4 matrix is
    (n+1, 4, 4), the Jacobian is 6 x n (also for n = 1), another column is a vector."""
    if name == "fk":
        return (rows // 4, 4, 4)
    if name == "jacobian" or name in RESULT_ARRAYS:
        return (rows, cols)
    return (rows, cols) if cols > 1 else (rows,)

TARGETS = ("c", "numpy", "casadi", "jax")



@dataclass(frozen=True)
class EmittedFunction:
    """One generated function: its sub-program and what it reads.

    Attributes
    ----------
    name : str
        ``M``, ``C``, ``G``, ``F``, ``tau`` or ``qdd``.
    program : Program
        The straight-line code of this function only, exactly as printed
        (:func:`symdyn.codegen.emission.finish_function`).
    inputs : tuple of str
        Input groups of the signature, in order (``params`` last when present).
    used : frozenset of str
        The input groups the code actually reads.
    ops : OpCount
        :func:`symdyn.program.opcount.count_ops` of :attr:`program`.
    method, route : str
        The derivation and the route the code came from.
    """

    name: str
    program: Program
    inputs: tuple[str, ...]
    used: frozenset
    ops: OpCount
    rows: int = 0
    cols: int = 0
    description: str = field(default="", compare=False)
    method: str = ""
    route: str = ""


def prepare_functions(emission) -> list[EmittedFunction]:
    """The functions of :data:`SIGNATURES` that *emission* has, as they are printed.

    Parameters
    ----------
    emission : symdyn.codegen.emission.Emission
        Its :attr:`~symdyn.codegen.emission.Emission.functions` are printed unchanged;
        each function's count is :func:`symdyn.program.opcount.count_ops` of that Program.

    Raises
    ------
    CodegenError
        If a function's code reads an input its signature does not have.
    """
    has_params = bool(emission.params)
    functions = []
    for name, groups in SIGNATURES.items():
        if name not in emission.functions:
            continue
        inputs = groups + (("params",) if has_params else ())
        sub = emission.functions[name]
        used = {group for group, symbols in sub.used_inputs().items() if symbols}
        extra = sorted(used - set(inputs))
        if extra:
            raise CodegenError(f"the emitted Program's {name} reads the input "
                               f"{', '.join(extra)}, which {name}({', '.join(inputs)}) "
                               "does not take")
        matrix = sub.outputs[RESULT_ARRAYS.get(name, (name,))[0]]
        functions.append(EmittedFunction(name, sub, inputs, frozenset(used), count_ops(sub),
                                         matrix.rows, matrix.cols, DESCRIPTIONS[name],
                                         emission.methods.get(name, ""),
                                         emission.routes.get(name, "")))
    return functions


# ----------------------------------------------------------------- symbol maps
def _local_names(program: Program, reserved: frozenset, taken_prefix: str) -> dict:
    """Safe, unique local names for the temporaries (deterministic, in order)."""
    names: dict = {}
    used: set[str] = set()
    for k, target in enumerate(program.temporaries):
        base = target.name if IDENTIFIER.match(target.name) else f"v{k}"
        name = base
        while name in reserved or name in used or name.startswith(taken_prefix):
            name += "_"
        used.add(name)
        names[target] = name
    return names


def _slots(program: Program, index: Callable[[str, int], str]) -> dict:
    return {symbol: index(group, k) for group, symbols in program.inputs.items()
            for k, symbol in enumerate(symbols)}


def _trig_partners(assignments) -> dict[int, int]:
    """Index of each sine assignment -> index of the cosine of the same angle, and back."""
    first: dict = {}
    for k, (_, expr) in enumerate(assignments):
        if isinstance(expr, (sp.sin, sp.cos)):
            first.setdefault((expr.args[0], type(expr)), k)
    partner: dict[int, int] = {}
    for (arg, kind), k in first.items():
        if kind is sp.sin and (arg, sp.cos) in first:
            partner[k] = first[arg, sp.cos]
            partner[first[arg, sp.cos]] = k
    return partner


def _statements(function: EmittedFunction, printer, names, pair_trig: bool,
                prefix: str = "") -> list[dict]:
    """The assignments as template data; with *pair_trig*, ``sincos`` blocks.

    A block computes the sines and cosines of several angles in one call: each pair
    (a sine and a cosine of one angle) moves up to just after the last assignment its
    angle reads, and the pairs that land at one place form one block, so that a
    function of joint angles makes one call for all of them. Only the order of the
    printed statements changes, not the Program. A block's arrays are named with
    *prefix*, which no temporary's name starts with.
    """
    assignments = function.program.assignments
    partner = _trig_partners(assignments) if pair_trig else {}
    position = {target: k for k, (target, _) in enumerate(assignments)}
    blocks: dict[int, list[dict]] = {}       # statement index -> pairs printed before it
    for k in sorted(partner):
        target, expr = assignments[k]
        if not isinstance(expr, sp.sin):
            continue
        reads = [position[s] for s in expr.args[0].free_symbols if s in position]
        # after what the angle reads; an angle of a sine or cosine stays where it is
        ready = (min(k, partner[k]) if any(j in partner for j in reads)
                 else max(reads, default=-1) + 1)
        blocks.setdefault(ready, []).append(
            {"arg": printer.code(expr.args[0]), "sin": names[target],
             "cos": names[assignments[partner[k]][0]]})
    labels = {k: f"{prefix}sincos{number}" for number, k in enumerate(sorted(blocks))}
    statements = []
    for k, (target, expr) in enumerate(assignments):
        if k in blocks:
            label = labels[k]
            statements.append({"kind": "sincos", "pairs": blocks[k], "angles": f"{label}_x",
                               "sines": f"{label}_s", "cosines": f"{label}_c"})
        if k not in partner:
            statements.append({"kind": "assign", "target": names[target],
                               "code": printer.code(expr)})
    return statements


def _mark_last_uses(function: EmittedFunction, statements: list[dict], names) -> None:
    """Add to each statement ``free``: the temporaries no later statement or result reads.

    The numpy template deletes them there, so that a block's arrays are released
    (and their memory reused, still in cache) as soon as they are dead.
    """
    assignments = function.program.assignments
    temporaries = {t for t, _ in assignments}
    live = set()
    for entry in (e for array in _arrays(function.name)
                  for e in function.program.outputs[array]):
        live |= entry.free_symbols & temporaries
    for statement, (target, expr) in zip(reversed(statements), reversed(assignments)):
        used = (expr.free_symbols & temporaries) - live
        statement["free"] = sorted(names[t] for t in used)
        live |= used
        if target not in live:
            statement["free"].append(names[target])     # dead on arrival (none after prune)


def _arrays(name: str) -> tuple[str, ...]:
    """The Program outputs a function writes: its own name, or several result arrays."""
    return RESULT_ARRAYS.get(name, (name,))


def _results(function: EmittedFunction, printer) -> list[dict]:
    """Each entry of the result: its ``array`` (the C argument), flat row-major ``index``,
    ``row``, ``col`` and its position ``at`` in the per-state shape the numpy function
    fills (the result arrays of a function with several stacked first)."""
    arrays = _arrays(function.name)
    results = []
    for number, array in enumerate(arrays):
        matrix = function.program.outputs[array]
        shape = _result_shape(function.name, matrix.rows, matrix.cols)
        for i in range(matrix.rows):
            for j in range(matrix.cols):
                index = i * matrix.cols + j
                at, rest = [], index
                for size in reversed(shape):
                    at.insert(0, rest % size)
                    rest //= size
                if len(arrays) > 1:
                    at.insert(0, number)
                results.append({"array": RESULT_NAMES.get(array, array), "index": index,
                                "output": number,
                                "var": f"out{number}" if len(arrays) > 1 else "out", "row": i, "col": j, "at": at,
                                "code": printer.code(matrix[i, j])})
    return results


def _function_data(function: EmittedFunction, printer_class, slot, reserved, prefix,
                   pair_trig: bool) -> dict:
    names = _local_names(function.program, reserved, prefix)
    names.update(_slots(function.program, slot))
    printer = printer_class(names)
    statements = _statements(function, printer, names, pair_trig, prefix)
    if not pair_trig:
        _mark_last_uses(function, statements, names)
    return {
        "name": function.name,
        "description": function.description,
        "inputs": [{"name": group, "used": group in function.used}
                   for group in function.inputs],
        "args": [group for group in function.inputs if group != "params"],
        "sizes": {group: _size_text(len(function.program.inputs.get(group, ())),
                                    function.program)
                  for group in function.inputs if group != "params"},
        "unused": [group for group in function.inputs if group not in function.used],
        "rows": function.rows, "cols": function.cols,
        "matrix": function.cols > 1,
        "shape": ([len(_arrays(function.name))] if len(_arrays(function.name)) > 1 else [])
        + list(_result_shape(function.name, function.rows, function.cols)),
        "result": RESULT_NAMES.get(function.name, function.name),
        "arrays": [{"name": RESULT_NAMES.get(a, a), "number": k,
                    "var": f"out{k}" if len(_arrays(function.name)) > 1 else "out",
                    "rows": function.program.outputs[a].rows,
                    "cols": function.program.outputs[a].cols,
                    "shape": list(_result_shape(function.name, function.program.outputs[a].rows,
                                                function.program.outputs[a].cols))}
                   for k, a in enumerate(_arrays(function.name))],
        "split": len(_arrays(function.name)) > 1,
        "statements": statements,
        "results": _results(function, printer),
        "ops": str(function.ops),
        "ops_dict": function.ops.to_dict(),
        "method": function.method,
        "route": function.route,
    }


def _size_text(size: int, program: Program) -> str:
    """An input's length as the templates write it: ``N`` or ``3 * N`` for the state."""
    n = len(program.inputs.get("q", ())) or len(program.inputs.get("V", ())) or size
    if size == n:
        return "N"
    if n and size % n == 0:
        return f"{size // n} * N"
    return str(size)


def _context(robot, functions, params) -> dict:
    return {
        "version": __version__,
        "source": robot.source,
        "name": robot.name,
        "NAME": robot.name.upper(),
        "description": robot.description,
        "n": robot.n,
        "joint_types": robot.joint_types,
        "convention": robot.convention,
        "params": [p.name for p in params],
        "params_tuple": repr(tuple(p.name for p in params)),
        "nparams": len(params),
        "actuated": any(f.name == "xdot" for f in functions),
        "groups": _groups(functions),
        "summary": [{"name": f.name, "ops": str(f.ops), "method": f.method,
                     "route": f.route} for f in functions],
    }


def _groups(functions) -> list[dict]:
    """Every input group the functions take (params excepted), first use first, sized."""
    groups: dict[str, str] = {}
    for f in functions:
        for group in f.inputs:
            if group != "params" and group not in groups:
                groups[group] = _size_text(len(f.program.inputs.get(group, ())), f.program)
    return [{"name": name, "size": size} for name, size in groups.items()]


def _slot(group: str, k: int) -> str:
    return f"{group}[{k}]"


#: Per target: the printer, the names a local must not take, the prefix of its locals,
#: whether sines and cosines of one angle are printed as one ``sincos`` call, and the
#: templates of its files (file name with ``NAME`` for the robot's).
_TARGETS = {
    "c": (CPrinter, C_RESERVED, "NAME_", True,
          {"NAME.h": "c/NAME.h.j2", "NAME.c": "c/NAME.c.j2"}),
    "numpy": (NumpyPrinter, PYTHON_RESERVED, "_", False,
              {"NAME_numpy.py": "numpy/NAME_numpy.py.j2"}),
    "casadi": (CasadiPrinter, PYTHON_RESERVED, "_", False,
               {"NAME_casadi.py": "casadi/NAME_casadi.py.j2"}),
    "jax": (JaxPrinter, PYTHON_RESERVED, "_", False, {"NAME_jax.py": "jax/NAME_jax.py.j2"}),
}


def _configuration(target: str):
    try:
        return _TARGETS[target]
    except KeyError:
        raise CodegenError(f"unknown target {target!r}; choose one of "
                           f"{', '.join(TARGETS)} or all") from None


def printed_function(target: str, robot, function: EmittedFunction) -> dict:
    """What the templates of *target* lay out for one function: its statements and
    results printed, its signature (a pure function of the function and the robot's name).
    """
    printer, reserved, prefix, pair_trig, _ = _configuration(target)
    return _function_data(function, printer, _slot, reserved,
                          prefix.replace("NAME", robot.name), pair_trig)


def render_target(target: str, robot, functions: list[EmittedFunction],
                  params, printed: list[dict] | None = None) -> dict[str, str]:
    """File name → text of one target's files.

    Parameters
    ----------
    target : {"c", "numpy", "casadi", "jax"}
    robot : RobotSpec
    functions : list of EmittedFunction
    params : sequence of sympy.Symbol
        The model's free parameters (``dyn.params`` order).
    printed : list of dict, optional
        :func:`printed_function` of each function for this target, if printed already
        (by :func:`printing_tasks`).
    """
    templates = _configuration(target)[4]
    context = _context(robot, functions, params)
    context["functions"] = list(printed) if printed is not None else \
        [printed_function(target, robot, f) for f in functions]
    return {file.replace("NAME", robot.name): render(template, **context)
            for file, template in templates.items()}


def printing_tasks(targets, robot, functions: list[EmittedFunction]
                   ) -> dict[str, Callable[[], dict]]:
    """Tasks that print every function for every target, for :func:`symdyn.parallel.run_tasks`;
    :func:`render_printed` lays their results out as files.

    A task prints a group of functions for all the targets: the first target printed in
    a process pays sympy's first look at every expression (about half the printing), and
    the targets then share it. The derivatives and tau, which they contain, are one group
    (the longest, first); the other functions the other.
    """
    for target in targets:
        _configuration(target)
    derivatives = [k for k, f in enumerate(functions)
                   if f.name.endswith("_derivatives") or f.name == "tau"]
    groups = [g for g in (derivatives, [k for k in range(len(functions))
                                        if k not in derivatives]) if g]
    return {f"print {','.join(functions[k].name for k in group)}":
            lambda group=group: {k: {t: printed_function(t, robot, functions[k])
                                     for t in targets} for k in group}
            for group in groups}


def render_printed(targets, robot, functions: list[EmittedFunction], params,
                   done: Mapping[str, dict]) -> dict[str, str]:
    """File name → text of every target's files, from the results of
    :func:`printing_tasks` (*done*, by task name; other keys ignored)."""
    printed: dict[int, dict] = {}
    for key, value in done.items():
        if key.startswith("print "):
            printed.update(value)
    return {name: text for target in targets
            for name, text in render_target(target, robot, functions, params,
                                            [printed[k][target] for k in
                                             range(len(functions))]).items()}


def target_files(target: str, name: str) -> tuple[str, ...]:
    """The file names *target* writes for robot *name*.

    Examples
    --------
    >>> target_files("c", "puma560")
    ('puma560.h', 'puma560.c')
    """
    return tuple(file.replace("NAME", name) for file in _configuration(target)[4])


def render_targets(targets, robot, functions: list[EmittedFunction], params) -> dict[str, str]:
    """File name → text of the files of every target in *targets*, in that order.

    The functions print in groups (:func:`printing_tasks`), on several cores where there
    are (:func:`symdyn.parallel.run_tasks`); the files are the same either way.
    """
    return render_printed(targets, robot, functions, params,
                          run_tasks(printing_tasks(targets, robot, functions)))
