"""``symdyn plan``: an optimal motion by collocation and Ipopt (:func:`symdyn.optimal.plan`).

Exit codes as every command: 0 planned, 1 no feasible motion (Ipopt's status and the
reason on stderr; also a goal outside the position limits), 2 bad input.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from symdyn.cli.common import EXIT_CHECK_FAILED, joint_values
from symdyn.codegen.buildcache import ROUTES
from symdyn.errors import PlanningError
from symdyn.plotting import pyplot
from symdyn.run.optimal import OBJECTIVES

__all__ = ["plan_command", "plot_plan"]


def plot_plan(result, folder, formats=("png", "svg")) -> list[Path]:
    """Angles, velocities and torques of a :class:`~symdyn.run.optimal.Plan` (with its
    velocity and torque limits dashed), one figure each, PNG and SVG in *folder*."""
    plt = pyplot("--plots")
    import numpy as np
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    dense = result.resample(np.linspace(result.t[0], result.t[-1], 10 * len(result.t)))
    written = []
    for stem, t, values, label, bound in (
            ("angles", dense.t, dense.q, "q (rad)", None),
            ("velocities", dense.t, dense.qd, "qd (rad/s)", result.limits["velocity"]),
            ("torques", result.t, result.tau, "tau (N m)", result.limits["torque"])):
        fig, ax = plt.subplots(figsize=(8, 4))
        for j in range(result.n):
            line, = ax.plot(t, values[:, j], label=f"joint {j + 1}")
            if bound is not None and np.isfinite(bound[j]):
                for sign in (1, -1):
                    ax.axhline(sign * bound[j], color=line.get_color(), ls=":", lw=0.8)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(label)
        ax.set_title(f"{result.objective_name}-optimal motion ({result.status})")
        ax.legend(fontsize="small", ncol=2)
        fig.tight_layout()
        for fmt in formats:
            path = folder / f"plan_{stem}.{fmt}"
            fig.savefig(path, format=fmt, metadata={"Date": None} if fmt == "svg" else None)
            written.append(path)
        plt.close(fig)
    return written


def plan_command(user_errors) -> click.Command:
    """The ``plan`` command, sharing the main group's error wrapper *user_errors*."""

    @click.command("plan")
    @click.argument("robot")
    @click.option("--from", "start", default=None, metavar="A,B,..",
                  help="Start joint positions (rad or m); default the task's first waypoint.")
    @click.option("--to", "goal", default=None, metavar="A,B,..",
                  help="Goal joint positions; default the task's last waypoint.")
    @click.option("--duration", type=float, default=None,
                  help="Motion time in s (default 2; with --objective time the first guess).")
    @click.option("--objective", type=click.Choice(OBJECTIVES), default="effort",
                  show_default=True, help="effort = ∫|tau|² dt; energy = energy the drives "
                  "draw (electrical with motors); time = shortest under the limits.")
    @click.option("--intervals", type=click.IntRange(2, 2000), default=50, show_default=True,
                  help="Collocation intervals.")
    @click.option("--waypoints", default=None, metavar="TASK.yaml",
                  help="Pass through the waypoints of this task at its times.")
    @click.option("--out", default=None, metavar="TRAJ.yaml",
                  help="Write the motion as a trajectory file of dense samples "
                  "(read by analyse, compare, simulate --torque-from).")
    @click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
    @click.option("--plots", default=None, metavar="DIR",
                  help="Save plots of angles, velocities and torques (PNG and SVG) here.")
    @click.option("--route", default="auto", show_default=True, type=click.Choice(ROUTES),
                  help="Which generated code (as for analyse).")
    @click.pass_obj
    def plan(state, robot, start, goal, duration, objective, intervals, waypoints, out,
             as_json, plots, route):
        """Plan an optimal motion of ROBOT from --from to --to (or through --waypoints).

        Direct collocation on the generated CasADi functions, solved by Ipopt, whose
        iteration log is shown on stderr (not with --quiet). The position, velocity
        and torque limits of the spec are constraints. Exit 1 when no motion within
        the limits exists (a duration below the minimum time, a goal outside the
        limits).

        \b
        Examples:
          symdyn plan panda --from 0,-0.5,0,-2,0,1.5,0.5 --to 1,0,-0.5,-1.5,0.5,2,0 --out p.yaml
          symdyn plan panda --from 0,0,0,-1,0,1,0 --to 1,0,0,-1,0,1,0 --objective time
        """
        from symdyn.robot.loader import load_robot
        from symdyn.run.optimal import plan as run
        from symdyn.run.optimal import save
        with user_errors(state):
            spec = load_robot(robot)
            if waypoints is None and (start is None or goal is None):
                raise click.UsageError("give --from and --to, or --waypoints")
            q0, q1 = joint_values(start, "--from", spec.n), joint_values(goal, "--to", spec.n)
            if duration is None and objective != "time" and waypoints is None:
                duration = 2.0
            if duration is not None and not duration > 0:
                raise click.BadParameter("must be > 0 (s)", param_hint="--duration")
            state.progress(f"planning a {objective}-optimal motion of {spec.name} "
                           f"({intervals} intervals, Ipopt)")
            try:
                result = run(spec, q0, q1, duration=duration, objective=objective,
                             intervals=intervals, waypoints=waypoints, route=route,
                             verbose=not state.quiet)
            except PlanningError as exc:
                if state.debug:
                    raise
                click.echo(f"error: {exc} (status {exc.status})", err=True)
                sys.exit(EXIT_CHECK_FAILED)
            if out:
                save(result, out)
                state.progress(f"wrote {out}")
            written = plot_plan(result, plots) if plots else []
        summary = result.summary()
        if as_json:
            click.echo(json.dumps({"robot": spec.name, **summary}, indent=1))
        else:
            click.echo(f"{spec.name}: {summary['objective']} {summary['value']:.6g} over "
                       f"{summary['duration']:.6g} s; Ipopt {summary['status']} after "
                       f"{summary['iterations']} iterations in {summary['solve_s']:.2f} s; "
                       f"constraint violation {summary['constraint_violation']:.2g}, "
                       f"dynamics re-check {summary['dynamics_residual']:.2g} (relative)")
        if written:
            state.progress("plots: " + ", ".join(p.name for p in written))
        if not result.success:
            click.echo(f"error: no feasible motion found: Ipopt {result.status} (constraint "
                       f"violation {result.constraint_violation:.3g}); a longer --duration "
                       "or a goal further inside the limits may be feasible", err=True)
            sys.exit(EXIT_CHECK_FAILED)

    return plan
