"""Command-line interface: ``symdyn robots | check | show | report | generate | new``.

Exit codes: 0 success, 1 a check failed, 2 bad input, 130 interrupted (Ctrl-C).
Errors are one paragraph on stderr, without a traceback unless ``--debug`` is
given. ``--quiet`` and ``--debug`` work before or after the command name.
"""

from __future__ import annotations

import inspect
import sys
import warnings

import click

from symdyn._version import __version__
from symdyn.cli.common import (
    DEBUG_HELP,
    EXIT_CHECK_FAILED,
    EXIT_OK,
    QUIET_HELP,
    ROBOT_HELP,
    CommandState,
    Group,
    user_errors,
)
from symdyn.cli.urdf_import import chain_options, import_urdf
from symdyn.codegen.targets import TARGETS
from symdyn.dynamics.result import METHODS
from symdyn.errors import SpecError, SpecWarning
from symdyn.robot.loader import bundled_robots, load_robot
from symdyn.verify.equivalence import MIN_DIGITS, TOLERANCE_HEADROOM


@click.group(cls=Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="symdyn")
@click.option("--quiet", "-q", is_flag=True, help=QUIET_HELP)
@click.option("--debug", is_flag=True, help=DEBUG_HELP)
@click.pass_context
def main(ctx: click.Context, quiet: bool, debug: bool) -> None:
    """Closed-form robot dynamics tau = M(q) qdd + C(q,qd) qd + G(q) + F(qd),
    derived by Lagrange, Newton-Euler and Kane, proven equal, emitted as code.

    \b
    Examples:
      symdyn robots
      symdyn check puma560
      symdyn generate puma560
      symdyn report puma560
      symdyn show twolink --term M
      symdyn new myarm
      symdyn simulate puma560 --duration 1 --friction off
      symdyn analyse irb140_semidetailed --trajectory irb140_table1_30s
      symdyn compare irb140_semidetailed irb140_detailed --trajectory irb140_table1_30s
      symdyn identify examples/identify_joint3.yaml
    """
    ctx.obj = CommandState(quiet=quiet, debug=debug)


def _free_parameters(spec) -> str:
    names = ", ".join(p.name for p in spec.params)
    return f"free parameters ({len(spec.params)}): {names}" if names else \
        "free parameters: none"


@main.command()
def robots() -> None:
    """List the bundled robots, one line each: joints, DH convention, what it is.

    `symdyn show ROBOT --info` prints a robot's full description.

    \b
    Example:
      symdyn robots
      symdyn show puma560 --info
    """
    from symdyn.cli.terminal import summary_line
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpecWarning)
        specs = [load_robot(name) for name in bundled_robots()]
    name_width = max(len(spec.name) for spec in specs)
    types_width = max(len(spec.joint_types) for spec in specs)
    for spec in specs:
        click.echo(summary_line(spec, name_width=name_width, types_width=types_width))


def _at_least_one_state(ctx, param, value: int) -> int:
    if value < 1:
        raise click.BadParameter(f"{value} states compare nothing; give at least 1")
    return value


def _enough_digits(ctx, param, value: int) -> int:
    if value < MIN_DIGITS:
        raise click.BadParameter(
            f"{value} digits are too few: the comparison needs at least {MIN_DIGITS} (its "
            f"tolerance is 10^-(digits - {TOLERANCE_HEADROOM})), or the rounding error of "
            "the evaluation would read as a disagreement")
    return value


@main.command()
@click.argument("robot")
@click.option("--strict", is_flag=True, help="Treat physically doubtful data as an error.")
@click.option("--method", "methods", multiple=True, type=click.Choice(METHODS),
              help="Method to include (repeatable; default: all three).")
@click.option("--states", default=20, show_default=True, callback=_at_least_one_state,
              help="Number of random states (at least 1).")
@click.option("--digits", default=30, show_default=True, callback=_enough_digits,
              help=f"Decimal digits of precision (at least {MIN_DIGITS}; the tolerance is "
                   f"10^-(digits - {TOLERANCE_HEADROOM}), relative).")
@click.option("--seed", default=0, show_default=True, help="Seed of the random states.")
@click.option("--symbolic/--no-symbolic", default=None,
              help="Prove differences zero symbolically (default: robots of up to 3 joints).")
@click.option("--derivatives/--no-derivatives", default=True, show_default=True,
              help="Compare the emitted tau_derivatives and qdd_derivatives with the "
                   "methods' symbolic derivatives (about half the time of a 7-joint "
                   "check).")
@chain_options
@click.pass_obj
def check(state: CommandState, robot: str, strict: bool, methods, states: int, digits: int,
          seed: int, symbolic, derivatives: bool, base, tip) -> None:
    """Derive ROBOT by every method and prove the results agree.

    Compares M, C*qd, G and tau between the methods at random states in high
    precision, checks that M is symmetric positive definite and that
    Mdot - 2C is skew-symmetric, and compares the emitted derivatives
    (tau_derivatives, qdd_derivatives) with each method's symbolic derivatives
    at the same states (--no-derivatives leaves that out). Exits 1 if anything
    disagrees.

    \b
    Example:
      symdyn check puma560
    """
    from symdyn.codegen.emission import derivative_functions
    from symdyn.verify.equivalence import check_equivalence
    methods = tuple(dict.fromkeys(methods)) or METHODS
    if len(methods) < 2:
        raise click.BadParameter(f"{methods[0]} alone compares nothing; give at least two "
                                 "methods, or none for all three", param_hint="--method")
    with user_errors(state):
        spec = load_robot(robot, strict=strict, base=base, tip=tip)
        click.echo(_free_parameters(spec))
        result = check_equivalence(spec, methods=methods, states=states,
                                   digits=digits, seed=seed, symbolic=symbolic,
                                   derivatives=derivative_functions if derivatives else None,
                                   progress=state.progress)
    click.echo(result.table())
    sys.exit(EXIT_OK if result.ok else EXIT_CHECK_FAILED)


main.help = inspect.cleandoc(main.help or "") + "\n\n" + ROBOT_HELP   # dedented before joining


SHOW_LIMIT = 4000  # operations of an entry above which `show` does not expand it


def _parse_entry(text: str | None, term: str, n: int):
    if text is None:
        return None
    try:
        parts = [int(p) for p in text.split(",")]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not i or i,j (1-based)", param_hint="--entry")
    rows, cols = {"M": (n, n), "C": (n, n), "fk": (4, 4), "jacobian": (6, n)}.get(term, (n, 1))
    if len(parts) == 1 and cols == 1:
        parts.append(1)
    if len(parts) != 2 or not (1 <= parts[0] <= rows and 1 <= parts[1] <= cols):
        raise click.BadParameter(f"{text!r} is outside the {rows}x{cols} matrix {term} "
                                 "(indices are 1-based)", param_hint="--entry")
    return parts[0] - 1, parts[1] - 1


@main.command()
@click.argument("robot")
@click.option("--term", type=click.Choice(["M", "C", "G", "F", "tau", "fk", "jacobian"]),
              default="M", show_default=True,
              help="Which term to show: fk is the tool frame's 4x4 transform in the base "
              "frame, jacobian its 6xn geometric Jacobian (rows linear velocity, then angular "
              "velocity, base-frame axes).")
@click.option("--entry", default=None, metavar="I[,J]",
              help="One entry, 1-based (e.g. 1,2 for M, C, fk or jacobian, 3 for G).")
@click.option("--method", type=click.Choice(METHODS), default="lagrange", show_default=True,
              help="Formulation to show the term of (fk and jacobian do not depend on it).")
@click.option("--latex", is_flag=True, help="Print LaTeX instead of text.")
@click.option("--info", is_flag=True,
              help="Print the robot's description, DH table and parameters instead.")
@click.option("--strict", is_flag=True, help="Treat physically doubtful data as an error.")
@chain_options
@click.option("--dh", is_flag=True, help="Print the robot's standard and modified DH tables "
              "(or why it has none) instead of a term.")
@click.pass_obj
def show(state: CommandState, robot: str, term: str, entry, method: str, latex: bool, info: bool,
         base, tip, dh,
         strict: bool) -> None:
    """Print one term (or one entry) of ROBOT's equations of motion or kinematics, or its
    description.

    Entries are expanded and collected. A term too wide for the screen is
    printed entry by entry; one too long to read is refused with the size of
    every entry, and --entry picks one of them.

    \b
    Examples:
      symdyn show twolink --term M
      symdyn show puma560 --term G --entry 2 --latex
      symdyn show puma560 --term jacobian --entry 1,1
      symdyn show puma560 --info
    """
    import sympy as sp

    from symdyn.cli.terminal import render_term, robot_info
    from symdyn.dynamics.result import state_inputs
    from symdyn.methods import derive
    from symdyn.optimize.closed_form import normal_forms
    from symdyn.program.opcount import count_ops
    with user_errors(state):
        spec = load_robot(robot, strict=strict, base=base, tip=tip)
        if dh:
            from symdyn.robot.dh_extract import dh_tables, dh_text
            click.echo(dh_text(dh_tables(spec)), nl=False)
            return
        if info:
            click.echo(robot_info(spec))
            return
        index = _parse_entry(entry, term, spec.n)
        if term in ("fk", "jacobian"):
            from symdyn.dynamics.result import joint_symbols
            from symdyn.methods.kinematics_program import kinematics_program
            state.progress(f"building {term} by the kinematics recursion")
            program = kinematics_program(spec, [term])
            matrix = program.output_expressions()[term]
            if term == "fk":
                matrix = matrix[-4:, :]             # the tool frame
            rates, what = list(joint_symbols(spec.n)[1]), f"{term} of {spec.name}"
        else:
            state.progress(f"deriving by {method}")
            dyn = derive(spec, method)
            matrix = dyn.terms()[term]
            rates, what = list(dyn.qdd) + list(dyn.qd), f"{term} of {spec.name} by {method}"
        wanted = [(i, j) for i in range(matrix.rows) for j in range(matrix.cols)
                  if (index is None or (i, j) == index)
                  and count_ops(matrix[i, j]).total < SHOW_LIMIT]
        tidy = sp.Matrix(matrix)
        forms = normal_forms([matrix[k] for k in wanted], state_inputs(spec), spec)
        for key, form in zip(wanted, forms):
            tidy[key] = sp.collect(form, rates)
        click.echo(render_term(tidy, term, entry=index, latex=latex, what=what))


@main.command()
@click.argument("robot")
@click.option("--json", "as_json", is_flag=True, help="Print report.json instead of markdown.")
@click.option("--strict", is_flag=True, help="Treat physically doubtful data as an error.")
@chain_options
@click.pass_obj
def report(state: CommandState, robot: str, as_json: bool, strict: bool, base, tip) -> None:
    """Operation counts of ROBOT per method and function, raw, simplified and after CSE.

    \b
    Examples:
      symdyn report puma560
      symdyn report stanford --json
    """
    import json as json_module

    from symdyn.codegen.report import operation_report, report_markdown
    with user_errors(state):
        spec = load_robot(robot, strict=strict, base=base, tip=tip)
        data = operation_report(spec, progress=state.progress)
    click.echo(json_module.dumps(data, indent=2) if as_json else report_markdown(data))


@main.command()
@click.argument("name")
@click.option("--links", default=2, show_default=True, help="Number of link rows.")
@click.option("--convention", type=click.Choice(["standard", "modified"]), default="standard",
              show_default=True, help="DH convention of the table.")
@click.option("--out", type=click.Path(), default=None,
              help="File to write (default NAME.yaml); never overwritten.")
@click.pass_obj
def new(state: CommandState, name: str, links: int, convention: str, out) -> None:
    """Write a commented spec NAME.yaml to start from: a working example robot.

    The template is a planar arm of uniform aluminium-like rods (one per link)
    that loads and checks as written; every field has a comment saying what it
    means and its unit. Replace the example values with your robot's.

    \b
    Example:
      symdyn new myarm --links 3 && symdyn check myarm.yaml
    """
    from pathlib import Path

    from symdyn.robot.template import spec_template
    with user_errors(state):
        text = spec_template(name, links=links, convention=convention)
        path = Path(out or f"{name}.yaml")
        try:
            with path.open("x", encoding="utf-8") as handle:
                handle.write(text)
        except FileExistsError:
            raise SpecError("exists already; symdyn new never overwrites a file",
                            source=str(path)) from None
        except OSError as exc:
            raise SpecError(f"cannot write: {exc.strerror}", source=str(path)) from None
    if not state.quiet:
        click.echo(f"wrote {path} (an example {links}-link arm): edit the values, then run "
                   f"`symdyn check {path}`", err=True)


@main.command()
@click.argument("robot", required=False)
@click.option("--method", type=click.Choice(("cheapest",) + METHODS), default="cheapest",
              show_default=True,
              help="Formulation the code is generated from; cheapest takes every function "
                   "from the route with the fewest operations.")
@click.option("--target", type=click.Choice(TARGETS + ("all",)), default="all",
              show_default=True, help="Which code to write (report.md/json always).")
@click.option("--out", type=click.Path(), default=None,
              help="Output directory (default generated/NAME; with --all the parent, "
                   "default generated).")
@click.option("--all", "all_robots", is_flag=True, help="Generate every bundled robot.")
@click.option("--strict", is_flag=True, help="Treat physically doubtful data as an error.")
@chain_options
@click.pass_obj
def generate(state: CommandState, robot, method: str, target: str, out, all_robots: bool,
             strict: bool, base, tip) -> None:
    """Generate C, numpy, CasADi and JAX code for ROBOT, with report.md/report.json.

    Writes NAME.h/NAME.c, NAME_numpy.py, NAME_casadi.py and NAME_jax.py into a temporary
    directory and moves it into place only when everything succeeded.

    \b
    Examples:
      symdyn generate puma560
      symdyn generate twolink --target c --out build/twolink
      symdyn generate --all
    """
    from pathlib import Path

    from symdyn.codegen.write import generate as generate_code
    if all_robots == bool(robot):
        raise click.UsageError("give either ROBOT or --all")
    names = bundled_robots() if all_robots else [robot]
    with user_errors(state):
        for name in names:
            if all_robots:
                destination = Path(out or "generated") / name
            else:
                destination = Path(out) if out else None
            spec = load_robot(name, strict=strict, base=base, tip=tip)
            if not state.quiet:
                click.echo(f"{spec.name}: {_free_parameters(spec)}", err=True)
            written = generate_code(spec, method, target, destination, strict=strict,
                                    progress=state.progress)
            if not state.quiet:
                click.echo(f"wrote {written[0].parent}: "
                           + ", ".join(p.name for p in written), err=True)


main.add_command(import_urdf)       # symdyn/cli/urdf_import.py

# simulate, analyse, compare (symdyn/cli/analysis.py)
from symdyn.cli.analysis import register as _register_analysis  # noqa: E402

_register_analysis(main, user_errors, ROBOT_HELP)

# Point-mass equivalents and the regressor: commands in symdyn/cli/regressor.py.
from symdyn.cli.regressor import pointmass as _pointmass  # noqa: E402
from symdyn.cli.regressor import regressor_command as _regressor

main.add_command(_pointmass)
main.add_command(_regressor)

# -- symdyn identify: implementation in cli_identify.py
from symdyn.cli.identify import identify_command  # noqa: E402

main.add_command(identify_command(user_errors))

# -- symdyn plan: implementation in symdyn/cli/plan.py
from symdyn.cli.plan import plan_command  # noqa: E402

main.add_command(plan_command(user_errors))


def run() -> None:  # pragma: no cover - console entry point wrapper
    main()


if __name__ == "__main__":  # pragma: no cover
    main()
