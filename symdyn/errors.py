"""Exception and warning types of symdyn.

All errors raised for user input derive from :class:`SymdynError`, so a caller
(and the CLI) can catch one type and print a single clear paragraph.
"""

from __future__ import annotations

__all__ = ["SymdynError", "SpecError", "CodegenError", "PlanningError", "SpecWarning"]


class SymdynError(Exception):
    """Base class of every error symdyn raises on purpose."""


class SpecError(SymdynError, ValueError):
    """A robot specification is malformed or physically impossible.

    Parameters
    ----------
    message : str
        What is wrong and what is allowed.
    source : str, optional
        The file (or ``<string>``) the spec came from.
    link : int, optional
        1-based index of the offending link.
    field : str, optional
        Dotted name of the offending field, e.g. ``inertia`` or ``motor.gear``.

    Examples
    --------
    >>> err = SpecError("must be >= 0", source="arm.yaml", link=2, field="mass")
    >>> str(err)
    'arm.yaml: link 2: field mass: must be >= 0'
    """

    def __init__(self, message: str, *, source: str | None = None,
                 link: int | None = None, field: str | None = None):
        self.message = message
        self.source = source
        self.link = link
        self.field = field
        super().__init__(self._format())

    def _format(self) -> str:
        parts = []
        if self.source:
            parts.append(str(self.source))
        if self.link is not None:
            parts.append(f"link {self.link}")
        if self.field:
            parts.append(f"field {self.field}")
        parts.append(self.message)
        return ": ".join(parts)


class CodegenError(SymdynError):
    """Code generation could not produce or write its output."""


class PlanningError(SymdynError):
    """A motion that cannot be planned: a goal outside the limits, no feasible solution.

    ``status`` says which (``"outside_position_limits"``, or Ipopt's return status such
    as ``"Infeasible_Problem_Detected"``); the CLI exits 1 (the request failed), not 2.

    Examples
    --------
    >>> err = PlanningError("goal: joint 2 is outside its limits", status="outside_position_limits")
    >>> err.status
    'outside_position_limits'
    """

    def __init__(self, message: str, *, status: str = "infeasible"):
        self.status = status
        super().__init__(message)


class SpecWarning(UserWarning):
    """Physically doubtful but usable robot data (an error under ``strict``)."""
