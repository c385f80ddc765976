"""symengine expressions as a tape: a flat list of operations, one per distinct node.

The derivations hand out shared DAGs (:mod:`symdyn.program.conversion` keeps their
sharing in symengine), and symengine compares nodes by structure, so walking the
expressions once with a table of the nodes met makes each distinct subexpression one
step. On these DAGs that costs a fraction of a common-subexpression elimination
(0.2–0.3 s against 0.9–2.9 s for the checked outputs of a generic 7-joint arm) and
leaves nothing shared to find. Subexpressions without a symbol (``cos(3/10)``,
``sqrt(2)``) are single constant steps; each evaluator gives them its own number
type. The evaluators built on it are
:class:`symdyn.dynamics.numeric.NumpyEvaluator` (numpy arrays of states) and
:class:`symdyn.verify.high_precision.HighPrecisionEvaluator` (MPFR numbers).

Examples
--------
>>> import symengine as se
>>> x, y = se.symbols("x y")
>>> tape = Tape([x, y], [se.sin(x) * y + 1, se.sin(x) * y])
>>> [(step.kind, step.arguments) for step in tape.steps]
[('const', ()), ('call', (0,)), ('Mul', (1, 3)), ('Add', (2, 4))]
>>> tape.outputs
[5, 4]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

from symdyn.program.walk import deep_recursion

__all__ = ["Step", "Tape", "RELATIONS", "TRUTH_VALUES"]


#: symengine's truth values, by class name (a Piecewise's decided conditions).
TRUTH_VALUES = ("BooleanTrue", "BooleanFalse")

#: symengine's relations, by class name (their truth values are kept as constants).
RELATIONS = ("StrictLessThan", "LessThan", "Equality", "Unequality")


@dataclass(frozen=True)
class Step:
    """One operation of a :class:`Tape`.

    Attributes
    ----------
    kind : str
        ``"const"`` (*node* has no symbol), ``"Add"``, ``"Mul"``, ``"Pow"``,
        ``"Piecewise"`` (arguments: value, condition, value, condition, …), one of
        :data:`RELATIONS`, or ``"call"`` (a function of its arguments: ``sin``, ``Abs`` …).
    node : symengine expression
        The subexpression the step computes.
    arguments : tuple of int
        The slots of its arguments: the tape's arguments first, then one per step.
    """

    kind: str
    node: Any
    arguments: tuple[int, ...]

    @property
    def name(self) -> str:
        """The class name of the node (``"sin"``, ``"Abs"``, ``"StrictLessThan"`` …)."""
        return type(self.node).__name__


class Tape:
    """The distinct nodes of symengine expressions in evaluation order.

    Parameters
    ----------
    args : sequence of symengine symbols
        The arguments: slots ``0 … len(args) - 1``.
    exprs : sequence of symengine expressions
        In nothing but *args*.

    Attributes
    ----------
    steps : list of Step
        Slot ``len(args) + k`` holds the value of ``steps[k]``.
    outputs : list of int
        The slot of each expression.

    Raises
    ------
    TypeError
        For a symbol that is not among *args*.
    """

    def __init__(self, args: Sequence, exprs: Sequence):
        self.n_args = len(args)
        self.steps: list[Step] = []
        self._slots: dict = {a: k for k, a in enumerate(args)}
        with deep_recursion():
            self.outputs = [self._emit(e) for e in exprs]
        del self._slots

    def _emit(self, node) -> int:
        got = self._slots.get(node)
        if got is not None:
            return got
        kind = type(node).__name__
        if not node.args or kind in TRUTH_VALUES:
            if kind in ("Symbol", "Dummy"):
                raise TypeError(f"{node} is no argument of the function")
            step = Step("const", node, ())
        else:
            ids = tuple(self._emit(a) for a in node.args)
            # a constant subexpression is known constant from its parts' steps, without
            # walking the subtree again
            if all(self.is_constant(i) for i in ids):
                step = Step("const", node, ())
            elif kind in ("Add", "Mul", "Pow", "Piecewise") or kind in RELATIONS:
                step = Step(kind, node, ids)
            else:
                step = Step("call", node, ids)
        self.steps.append(step)
        index = self.n_args + len(self.steps) - 1
        self._slots[node] = index
        return index

    def is_constant(self, index: int) -> bool:
        """Slot *index* holds a constant step."""
        return index >= self.n_args and self.steps[index - self.n_args].kind == "const"

    def needed(self, outputs: Sequence[int]) -> int:
        """How many non-constant steps the expressions at positions *outputs* (of
        :attr:`outputs`) need: the size of their own tape.

        Examples
        --------
        >>> import symengine as se
        >>> x, y = se.symbols("x y")
        >>> tape = Tape([x, y], [se.sin(x) * y + 1, x * y])
        >>> len(tape.steps), tape.needed([1]), tape.needed([0])
        (5, 1, 3)
        """
        seen: set[int] = set()
        pending = [self.outputs[k] for k in outputs]
        while pending:
            slot = pending.pop()
            if slot < self.n_args or slot in seen:
                continue
            seen.add(slot)
            pending.extend(self.steps[slot - self.n_args].arguments)
        return sum(not self.is_constant(slot) for slot in seen)
