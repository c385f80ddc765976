"""What every CLI command shares: exit codes, the state of one run, the error wrapper.

Exit codes: 0 success, 1 a check failed, 2 bad input, 130 interrupted (Ctrl-C).
Errors are one paragraph on stderr, without a traceback unless ``--debug`` is
given (:func:`user_errors`). ``--quiet`` and ``--debug`` work before or after the
command name (:class:`Group` gives them to every command).
"""

from __future__ import annotations

import sys
import time
import warnings
from contextlib import contextmanager

import click

from symdyn.errors import SpecError, SpecWarning, SymdynError
from symdyn.robot.validation import NOTE_SEPARATOR

__all__ = ["EXIT_OK", "EXIT_CHECK_FAILED", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED",
           "CommandState", "user_errors", "Group", "ROBOT_HELP", "QUIET_HELP", "DEBUG_HELP",
           "joint_values"]

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def joint_values(text: str | None, what: str, n: int) -> list[float] | None:
    """A comma-separated option value of one number per joint (``--q0 0,0.5,...``).

    ``None`` stays ``None``; anything else that is not *n* numbers is a
    :class:`click.BadParameter` naming the option *what*.
    """
    if text is None:
        return None
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not a comma-separated list of numbers",
                                 param_hint=what) from None
    if len(values) != n:
        raise click.BadParameter(f"needs {n} values (one per joint), got {len(values)}",
                                 param_hint=what)
    return values


class CommandState:
    """What every command shares: --quiet, --debug, the start time and the warnings said."""

    def __init__(self, quiet: bool = False, debug: bool = False):
        self.quiet = quiet
        self.debug = debug
        self.started = time.perf_counter()
        self.warned: set[str] = set()   # each warning is printed once per command

    def warn(self, message) -> None:
        """Print a warning once per command (with the spec's note); nothing with --quiet."""
        if self.quiet:
            return
        text, _, note = str(message).partition(NOTE_SEPARATOR)
        for line, shown in ((text, f"warning: {text}"), (note, f"  the spec says: {note}")):
            if line and line not in self.warned:
                self.warned.add(line)
                click.echo(shown, err=True)

    def progress(self, message: str) -> None:
        if not self.quiet:
            elapsed = time.perf_counter() - self.started
            click.echo(f"[{elapsed:6.1f} s] {message} ...", err=True)


@contextmanager
def user_errors(state: CommandState):
    """Turn symdyn's errors into one clear paragraph and the right exit code."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", SpecWarning)
            warnings.showwarning = lambda message, *args, **kw: state.warn(message)
            yield
    except SpecError as exc:
        if state.debug:
            raise
        click.echo(f"error: {exc}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except SymdynError as exc:
        if state.debug:
            raise
        click.echo(f"error: {exc}", err=True)
        sys.exit(EXIT_BAD_INPUT)


ROBOT_HELP = ("ROBOT is a bundled robot name (see `symdyn robots`), a path to a spec file, "
              "or a path to a .urdf file (with --base/--tip to choose the chain).")
QUIET_HELP = "No progress messages and no warnings."
DEBUG_HELP = "Show tracebacks of errors."


def _set_flag(ctx: click.Context, param: click.Parameter, value: bool) -> None:
    if value:
        setattr(ctx.ensure_object(CommandState), param.name, True)


def _common_options() -> list[click.Option]:
    return [click.Option(["--quiet", "-q"], is_flag=True, expose_value=False,
                         callback=_set_flag, help=QUIET_HELP),
            click.Option(["--debug"], is_flag=True, expose_value=False, callback=_set_flag,
                         help=DEBUG_HELP)]


class Group(click.Group):
    """Gives every command ``--quiet`` and ``--debug``, and exits 130 on Ctrl-C."""

    def add_command(self, cmd: click.Command, name: str | None = None) -> None:
        have = {opt for param in cmd.params for opt in getattr(param, "opts", ())}
        cmd.params += [option for option in _common_options() if option.opts[0] not in have]
        super().add_command(cmd, name)

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            click.echo("\ninterrupted", err=True)
            sys.exit(EXIT_INTERRUPTED)
