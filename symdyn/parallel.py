"""Independent tasks on several cores, with the results of one.

``symdyn generate`` derives a robot three ways and builds routes that do not
depend on each other (:mod:`symdyn.optimize.routes`), and ``symdyn check`` derives,
compiles and evaluates each method on its own (:mod:`symdyn.verify.equivalence`);
:func:`run_tasks` runs such tasks in forked worker processes and returns what each
returned, keyed as given. It sits below every layer, beside ``errors`` and ``files``.
Every task is a pure function of the spec, so the files written are the same
whatever the number of processes (a test generates with one and with two and
compares the bytes); only the wall time changes.

A task's result comes back as its pickle, with sympy's sums, products and powers
rebuilt from their arguments rather than evaluated again: the parent gets the very
expressions the task made, in a tenth of the time sympy's own pickling takes to sort
them again. :func:`deferred` keeps a result encoded until it is read.

The number of processes is :func:`available_jobs`: the ``SYMDYN_JOBS`` environment
variable if set, else the CPUs this process may run on. Where ``fork`` is not
available (Windows, macOS's default) the tasks run one after the other.

Examples
--------
>>> run_tasks({"a": lambda: 1 + 1, "b": lambda: "two"}, jobs=2)
{'a': 2, 'b': 'two'}
>>> run_tasks({"a": lambda: 1 + 1}, jobs=1)
{'a': 2}
"""

from __future__ import annotations

import io
import multiprocessing
import os
import pickle
from typing import Any, Callable, Iterator, Mapping

__all__ = ["JOBS_VARIABLE", "available_jobs", "run_tasks", "deferred", "DecodedOnAccess"]

#: Environment variable that sets how many processes the route choice uses (1: none).
JOBS_VARIABLE = "SYMDYN_JOBS"

# The tasks of the running :func:`run_tasks`, inherited by the forked workers (a
# closure cannot be pickled to a worker; a fork copies it).
_pending: dict[str, Callable[[], Any]] = {}


def available_jobs() -> int:
    """``SYMDYN_JOBS`` if set (a positive integer), else the CPUs this process may use.

    Raises
    ------
    ValueError
        When ``SYMDYN_JOBS`` is not a positive integer.
    """
    value = os.environ.get(JOBS_VARIABLE, "").strip()
    if value:
        if not value.isdigit() or int(value) < 1:
            raise ValueError(f"{JOBS_VARIABLE}={value!r}: expected a positive integer")
        return int(value)
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:          # not on Linux
        return max(1, os.cpu_count() or 1)


def _run_pending(key: str):
    return _Pickled(_pending[key]())


def run_tasks(tasks: Mapping[str, Callable[[], Any]], jobs: int | None = None) -> dict[str, Any]:
    """Run every task (a callable of no arguments) and return its result under its key.

    Parameters
    ----------
    tasks : mapping of str to callable
        Give the longest first: workers take them in this order.
    jobs : int, optional
        Processes to use (default :func:`available_jobs`). With 1, or one task, or
        no ``fork``, the tasks run here, in order.

    Returns
    -------
    dict
        The results, in the order of *tasks*. An exception of a task is raised here.
    """
    global _pending
    jobs = available_jobs() if jobs is None else jobs
    keys = list(tasks)
    if jobs <= 1 or len(keys) <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        return {key: tasks[key]() for key in keys}
    _pending = dict(tasks)
    try:
        with multiprocessing.get_context("fork").Pool(min(jobs, len(keys))) as pool:
            futures = {key: pool.apply_async(_run_pending, (key,)) for key in keys}
            return {key: futures[key].get().value() for key in keys}
    finally:
        _pending = {}


def _sum(args, commutative):
    import sympy
    return sympy.Add._from_args(args, commutative)


def _product(args, commutative):
    import sympy
    return sympy.Mul._from_args(args, commutative)


def _power(base, exponent):
    import sympy
    return sympy.Pow(base, exponent, evaluate=False)


def _dispatch_table() -> dict:
    """The pickling of sympy's sums, products and powers as their arguments, rebuilt
    without evaluating again. A task's sympy results are canonical already, so the
    rebuilt objects are the very expressions the task made; sympy's own pickling calls
    ``Add(*args)``, whose sorting and flattening took 1.0–1.3 s of the parent's time per
    derivation of a 7-joint arm (0.1–0.2 s this way)."""
    import copyreg

    import sympy
    table = copyreg.dispatch_table.copy()
    table[sympy.Add] = lambda e: (_sum, (e.args, e.is_commutative))
    table[sympy.Mul] = lambda e: (_product, (e.args, e.is_commutative))
    table[sympy.Pow] = lambda e: (_power, e.args)
    return table


class _Pickled:
    """A task's value carried as its pickle (see :func:`deferred`, :func:`_dispatch_table`)."""

    __slots__ = ("data",)

    def __init__(self, value: Any):
        buffer = io.BytesIO()
        pickler = pickle.Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL)
        pickler.dispatch_table = _dispatch_table()
        pickler.dump(value)
        self.data = buffer.getvalue()

    def value(self) -> Any:
        return pickle.loads(self.data)


def deferred(value: Any) -> Any:
    """*value*, to be returned by a task, decoded by the parent only when it is used.

    :func:`run_tasks` decodes every result in the parent when it gathers them; for a
    large sympy result the parent may never look at (a derivation of a 7-joint arm),
    this keeps it as its pickle, which :class:`DecodedOnAccess` decodes on first
    access. Outside a worker *value* is returned as it is.

    Examples
    --------
    >>> deferred([1, 2])
    [1, 2]
    >>> done = run_tasks({"a": lambda: deferred("big"), "b": lambda: 2}, jobs=2)
    >>> DecodedOnAccess({"a": done["a"]})["a"]
    'big'
    """
    return _Pickled(value) if multiprocessing.parent_process() is not None else value


class DecodedOnAccess(Mapping):
    """A mapping whose :func:`deferred` values are decoded when first read."""

    def __init__(self, values: Mapping[str, Any] | None = None):
        self._values = dict(values or {})

    def __getitem__(self, key: str) -> Any:
        value = self._values[key]
        if isinstance(value, _Pickled):
            value = self._values[key] = value.value()
        return value

    def __setitem__(self, key: str, value: Any) -> None:
        self._values[key] = value

    def __contains__(self, key: object) -> bool:     # without decoding
        return key in self._values

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        return f"DecodedOnAccess({list(self._values)})"
