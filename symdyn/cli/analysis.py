"""CLI commands on the generated code: ``symdyn simulate | analyse | compare``.

Registered on the main group by :func:`register` (one line in :mod:`symdyn.cli.commands`).
They share the main group's error handling: bad input exits 2 with one paragraph.
"""

from __future__ import annotations

import importlib.util
import inspect
import json
import sys

import click

from symdyn.cli.common import joint_values
from symdyn.codegen.buildcache import ROUTES
from symdyn.errors import SymdynError
from symdyn.run.friction import DEFAULT_VELOCITY_SCALE

__all__ = ["register"]

ROUTE_HELP = ("Which generated code to run: auto = the full build of 'symdyn generate' "
              "if it is cached, else the quick build; cheapest = the full build (made now "
              "if not cached: the three derivations and the route search, tens of seconds "
              "on a 7-joint arm); quick = the customised recursions only (seconds); or one "
              "formulation's own code.")


def _dump(data, target: str | None) -> None:
    text = json.dumps(data, indent=1, allow_nan=True)
    if target in (None, "-"):
        click.echo(text)
    else:
        with open(target, "w", encoding="utf-8") as handle:
            handle.write(text + "\n")


def _failure(sim, unsmoothed_coulomb: bool) -> str:
    """Why a simulation failed and what to try, in the command's own flags."""
    where = f"stopped at t = {sim.t[-1]:.6g} s after {len(sim.t)} steps"
    if sim.failure == "solver":
        what = f"scipy's {sim.method} gave up at t = {sim.t[-1]:.6g} s ({sim.message})"
    elif sim.failure == "step_size":
        what = f"{where}: the step size fell below the resolution of t"
    else:
        what = f"{where}: the problem is stiff or discontinuous"
    advice = ["--method Radau" if sim.method != "Radau" else "--method BDF"]
    if unsmoothed_coulomb:
        advice.insert(0, f"--friction-velocity {DEFAULT_VELOCITY_SCALE:g} (Coulomb friction "
                         "smoothed; it chatters at rest without)")
    advice += ["--friction off", "a shorter --duration"]
    return f"{what}; try " + ", ".join(advice[:-1]) + " or " + advice[-1]


def register(main, user_errors, robot_help: str) -> None:
    """Add the three commands to the click group *main*."""

    @main.command()
    @click.argument("robot")
    @click.option("--duration", type=float, required=True, help="Simulated time (s).")
    @click.option("--q0", default=None, metavar="A,B,..", help="Initial joint positions "
                  "(default 0).")
    @click.option("--qd0", default=None, metavar="A,B,..", help="Initial joint velocities "
                  "(default 0).")
    @click.option("--method", default="DOP853", show_default=True,
                  type=click.Choice(["RK45", "DOP853", "Radau", "RK23", "BDF", "LSODA"]))
    @click.option("--rtol", default=1e-8, show_default=True)
    @click.option("--atol", default=1e-10, show_default=True)
    @click.option("--friction", type=click.Choice(["model", "off", "viscous"]),
                  default="model", show_default=True,
                  help="The spec's friction (its Coulomb part smoothed near rest, see "
                       "--friction-velocity), none (motor inertia kept), or viscous only.")
    @click.option("--friction-velocity", default=DEFAULT_VELOCITY_SCALE, show_default=True,
                  type=click.FloatRange(min=0), metavar="V",
                  help="Joint rate (rad/s, m/s) below which the Coulomb friction is "
                       "smoothed (tanh(qd/V)); 0 keeps its jump at rest, which "
                       "adaptive integrators chatter on.")
    @click.option("--no-limits", is_flag=True, help="Do not stop at the joint limits.")
    @click.option("--samples", default=0, help="Output at this many equally spaced times "
                  "(default: every integrator step).")
    @click.option("--route", default="auto", show_default=True, type=click.Choice(ROUTES),
                  help=ROUTE_HELP)
    @click.option("--json", "json_file", default=None, metavar="FILE",
                  help="Write t, q, qd (and tau, status) as JSON to FILE ('-': stdout).")
    @click.option("--torque-from", "torque_file", default=None, metavar="TRAJ.yaml",
                  help="Apply the inverse-dynamics torque along this trajectory file (a "
                  "planned motion of 'symdyn plan --out', or a task) as a piecewise-linear "
                  "torque profile, starting from its first q and qd unless --q0/--qd0.")
    @click.pass_obj
    def simulate(state, robot, duration, q0, qd0, method, rtol, atol, friction,
                 friction_velocity, no_limits, samples, route, json_file, torque_file):
        """Simulate ROBOT from rest (or --q0/--qd0) with zero torque for --duration s.

        Uses the generated forward dynamics in a compiled Dormand-Prince
        integrator (RK45, DOP853) or scipy's solve_ivp (other methods); stops
        at the first joint limit unless --no-limits. Coulomb friction is
        smoothed below --friction-velocity (tanh of the joint rate over it), so
        that every method steps through the instants a joint comes to rest;
        friction then only ever removes energy.

        \b
        Example:
          symdyn simulate puma560 --duration 1 --friction off --json fall.json
          symdyn simulate panda --duration 2 --torque-from plan.yaml --json -
        """
        import numpy as np

        from symdyn.robot.loader import load_robot
        from symdyn.run.simulation import simulate as run
        with user_errors(state):
            spec = load_robot(robot)
            start = joint_values(q0, "--q0", spec.n) or [0.0] * spec.n
            rates = joint_values(qd0, "--qd0", spec.n)
            torque = None
            if torque_file:
                from symdyn.run.analysis import analyse
                from symdyn.run.trajectory import load
                profile = load(torque_file, n=spec.n)
                torque = (profile.t, analyse(spec, profile, route=route).tau)
                start = joint_values(q0, "--q0", spec.n) or profile.q[0]
                rates = joint_values(qd0, "--qd0", spec.n) or profile.qd[0]
            t_eval = np.linspace(0, duration, samples) if samples > 1 else None
            state.progress(f"simulating {spec.name} for {duration:g} s")
            sim = run(spec, duration, start, rates, torque=torque, method=method, rtol=rtol,
                      atol=atol, t_eval=t_eval, limits=not no_limits,
                      friction={"model": True, "off": False}.get(friction, friction),
                      friction_velocity=friction_velocity, route=route,
                      progress=state.progress)
        failed = sim.status == "failed"
        unsmoothed = friction == "model" and friction_velocity == 0 and any(
            link.friction and any(c != 0 for c in link.friction.coulomb) for link in spec.links)
        outcome = _failure(sim, unsmoothed) if failed else sim.message
        click.echo(f"{sim.robot}: {sim.status} ({outcome}); {len(sim.t)} points, "
                   f"{sim.nfev} evaluations of qdd, {1e3 * sim.wall_s:.2f} ms "
                   f"({sim.integrator} {sim.method})", err=json_file in (None, "-"))
        click.echo("q(end) = [" + ", ".join(f"{v:.6g}" for v in sim.q[-1]) + "]",
                   err=json_file in (None, "-"))
        if json_file:
            _dump(sim.to_dict(), json_file)
        if failed:
            sys.exit(1)

    @main.command()
    @click.argument("robot")
    @click.option("--trajectory", "trajectory_file", required=True, metavar="FILE",
                  help="Waypoint file (task.yaml) or a bundled task name.")
    @click.option("--route", default="auto", show_default=True, type=click.Choice(ROUTES),
                  help=ROUTE_HELP)
    @click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
    @click.pass_obj
    def analyse(state, robot, trajectory_file, route, as_json):
        """Torques, gravity load, M11 ratio, power and energy of ROBOT along a trajectory.

        \b
        Example:
          symdyn analyse irb140_semidetailed --trajectory irb140_table1_30s
        """
        from symdyn.robot.loader import load_robot
        from symdyn.run.analysis import analyse as run
        from symdyn.run.trajectory import load
        with user_errors(state):
            spec = load_robot(robot)
            traj = load(trajectory_file, n=spec.n)
            state.progress(f"analysing {spec.name} along {len(traj.t)} samples")
            result = run(spec, traj, route=route, progress=state.progress)
        data = result.to_dict()
        data["inertia_ratio_M11"] = result.inertia_ratio(0)
        if as_json:
            _dump(data, None)
            return
        click.echo(f"{spec.name}: {len(traj.t)} samples over {traj.duration:g} s; generated "
                   f"code evaluated in {1e3 * result.eval_s:.1f} ms")
        click.echo(f"{'joint':>5} {'E (J)':>12} {'E drawn (J)':>12} {'E friction':>11} "
                   f"{'E motor':>10} {'max|tau|':>10} {'rms tau':>10}")
        for j in range(spec.n):
            click.echo(f"{j + 1:>5} {data['energy'][j]:>12.5g} {data['energy_drawn'][j]:>12.5g}"
                       f" {data['energy_friction'][j]:>11.4g} {data['energy_motor'][j]:>10.4g}"
                       f" {data['tau_max'][j]:>10.4g} {data['tau_rms'][j]:>10.4g}")
        click.echo(f"total E = {data['energy_total']:.6g} J, drawn = "
                   f"{data['energy_drawn_total']:.6g} J; M11 max/min = "
                   f"{data['inertia_ratio_M11']:.4g}")

    @main.command()
    @click.argument("specs", nargs=-1, required=True)
    @click.option("--trajectory", "trajectory_file", required=True, metavar="FILE",
                  help="Waypoint file (task.yaml) or a bundled task name.")
    @click.option("--reference", default=None, help="Model the differences are taken "
                  "against (default: the first).")
    @click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
    @click.option("--markdown", is_flag=True, help="Print the table as Markdown.")
    @click.option("--plots", default=None, metavar="DIR", help="Save PNG and SVG plots here.")
    @click.option("--repeats", default=5, show_default=True,
                  help="Evaluation-time runs per model (best reported).")
    @click.option("--route", default="auto", show_default=True, type=click.Choice(ROUTES),
                  help=ROUTE_HELP)
    @click.pass_obj
    def compare(state, specs, trajectory_file, reference, as_json, markdown, plots, repeats,
                route):
        """Run one trajectory through several models of a robot and compare them.

        Per joint: torque RMS and max differences against the reference,
        energy (signed and drawn) with relative differences; per model the
        derivation time, operation count and evaluation time of tau.

        \b
        Example:
          symdyn compare irb140_semidetailed irb140_detailed irb140_simplified \\
              --trajectory irb140_table1_30s --plots plots/
        """
        from symdyn.robot.loader import load_robot
        from symdyn.run.compare import compare as run
        from symdyn.run.trajectory import load
        with user_errors(state):
            if plots and importlib.util.find_spec("matplotlib") is None:   # before the work
                raise SymdynError("--plots needs matplotlib, a dependency of symdyn that is "
                                  "missing here: pip install matplotlib")
            first = load_robot(specs[0])
            traj = load(trajectory_file, n=first.n)
            result = run(list(specs), traj, reference, repeats=repeats, route=route,
                         progress=state.progress)
            written = result.plots(plots) if plots else []
        if as_json:
            _dump(result.to_dict(), None)
        else:
            click.echo(result.table(markdown=markdown))
        for path in written:
            state.progress(f"wrote {path}")

    for command in (simulate, analyse, compare):     # cleandoc first: click dedents the
        command.help = inspect.cleandoc(command.help or "") + "\n\n" + robot_help  # whole
