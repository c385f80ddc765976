"""Model-fidelity comparison: the same trajectory through several models of one robot.

:func:`compare` analyses every model along the trajectory (:func:`symdyn.analyse`,
on the generated code) and reports, against a reference model, per joint the RMS
and the largest torque difference, the energy ``E_i = ∫ tau_i qd_i dt`` (signed,
and drawn: positive power only) with its relative difference, and per model the
derivation time (Newton–Euler, sympy), the operation count of the generated
``tau`` and the time to evaluate it along the whole trajectory (best of
``repeats`` runs, measured in the same process for every model). As the IRB 140 study
does for the ABB IRB 140 (its Table III detailed / semi-detailed / simplified
sets). Output: :meth:`Comparison.table` (text or Markdown), :meth:`Comparison.to_dict`
(``symdyn compare --json``) and :meth:`Comparison.plots` (PNG and SVG).

Examples
--------
>>> import numpy as np, symdyn
>>> from symdyn import trajectory
>>> traj = trajectory.jtraj([0, 0], [1, 1], np.linspace(0, 1, 201))
>>> result = compare(["twolink", "twolink"], traj, route="newton_euler", repeats=1)
>>> result.models["twolink"]["tau_max_diff"]
[0.0, 0.0]
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from symdyn.errors import SpecWarning, SymdynError
from symdyn.plotting import pyplot
from symdyn.robot.loader import load_robot
from symdyn.run.analysis import Analysis, analyse
from symdyn.run.trajectory import Trajectory

__all__ = ["Comparison", "compare", "relative_difference"]


def relative_difference(value: float, reference: float) -> float:
    """``(value − reference) / |reference|`` (NaN when the reference is 0)."""
    return float((value - reference) / abs(reference)) if reference != 0 else float("nan")


@dataclass
class Comparison:
    """The result of :func:`compare`.

    Attributes
    ----------
    reference : str
        Name of the reference model.
    models : dict
        Per model name: ``energy``, ``energy_drawn`` (n), ``energy_total``,
        ``energy_drawn_total``, ``energy_rel_diff``, ``energy_drawn_rel_diff``
        (relative to the reference, totals), ``energy_joint_rel_diff`` (n),
        ``tau_rms_diff``, ``tau_max_diff`` (n, against the reference),
        ``ops`` (``{"tau": {"mul", "add"}}``), ``eval_s``, ``derive_s``, ``nonphysical``.
    analyses : dict of Analysis
    trajectory : Trajectory
    """

    reference: str
    models: dict
    analyses: dict = field(repr=False)
    trajectory: Trajectory = field(repr=False)

    def to_dict(self) -> dict:
        """``{"reference": NAME, "models": {NAME: {...}}}`` (docs/design.md)."""
        return {"reference": self.reference, "models": self.models,
                "samples": int(len(self.trajectory.t)),
                "duration_s": float(self.trajectory.duration)}

    def table(self, markdown: bool = False) -> str:
        """Per-model summary and per-joint torque differences, as text or Markdown."""
        names = list(self.models)
        n = self.trajectory.n
        head = ["model", "E total (J)", "ΔE vs ref", "E drawn (J)", "ΔE drawn", "tau mul/add",
                "eval (ms)", "eval vs fastest", "derive (s)"]
        fastest = min(m["eval_s"] for m in self.models.values())
        rows = []
        for name in names:
            m = self.models[name]
            rows.append([name + (" (ref)" if name == self.reference else "")
                         + (" [non-physical]" if m["nonphysical"] else ""),
                         f"{m['energy_total']:.4g}", _percent(m["energy_rel_diff"]),
                         f"{m['energy_drawn_total']:.4g}", _percent(m["energy_drawn_rel_diff"]),
                         f"{m['ops']['tau']['mul']}/{m['ops']['tau']['add']}",
                         f"{1e3 * m['eval_s']:.2f}", _percent(m["eval_s"] / fastest - 1),
                         f"{m['derive_s']:.2f}"])
        joint_head = ["model"] + [f"E{j + 1} (J)" for j in range(n)] + \
            [f"rms Δτ{j + 1}" for j in range(n)] + [f"max Δτ{j + 1}" for j in range(n)]
        joint_rows = [[name] + [f"{e:.4g}" for e in self.models[name]["energy"]]
                      + [f"{e:.3g}" for e in self.models[name]["tau_rms_diff"]]
                      + [f"{e:.3g}" for e in self.models[name]["tau_max_diff"]]
                      for name in names]
        title = (f"{len(names)} models along {len(self.trajectory.t)} samples "
                 f"({self.trajectory.duration:g} s); reference {self.reference}; "
                 "E = ∫ tau·qd dt (signed), drawn = ∫ max(tau·qd, 0) dt; torques in N·m")
        return "\n\n".join([title, _layout(head, rows, markdown),
                            _layout(joint_head, joint_rows, markdown)]) + "\n"

    def plots(self, folder, formats=("png", "svg")) -> list[Path]:
        """Angles, velocities, accelerations, torques and cumulative energy (the IRB 140 study
        Figs. 8–15), one figure each, saved as PNG and SVG in *folder*."""
        plt = pyplot("the comparison's plots")
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        traj = self.trajectory
        n = traj.n
        written = []

        def save(fig, stem):
            for fmt in formats:
                path = folder / f"{stem}.{fmt}"
                fig.savefig(path, format=fmt, metadata={"Date": None} if fmt == "svg" else None)
                written.append(path)
            plt.close(fig)

        for stem, values, label in (("angles", traj.q, "q (rad)"),
                                    ("velocities", traj.qd, "qd (rad/s)"),
                                    ("accelerations", traj.qdd, "qdd (rad/s²)")):
            fig, ax = plt.subplots(figsize=(8, 4))
            for j in range(n):
                ax.plot(traj.t, values[:, j], label=f"joint {j + 1}")
            ax.set_xlabel("t (s)")
            ax.set_ylabel(label)
            ax.legend(fontsize="small", ncol=min(n, 6))
            ax.grid(alpha=0.3)
            save(fig, stem)
        for stem, key, label in (("torque", "tau", "τ (N·m)"),
                                 ("energy", "energy", "∫ τ·qd dt (J)")):
            fig, axes = plt.subplots(n, 1, figsize=(8, 2.0 * n), sharex=True, squeeze=False)
            for name, a in self.analyses.items():
                values = a.tau if key == "tau" else a.cumulative_energy()
                for j in range(n):
                    axes[j, 0].plot(a.t, values[:, j], label=name)
                    axes[j, 0].set_ylabel(f"joint {j + 1}")
            axes[0, 0].set_title(label)
            axes[0, 0].legend(fontsize="small")
            axes[-1, 0].set_xlabel("t (s)")
            save(fig, stem)
        fig, ax = plt.subplots(figsize=(8, 4))
        for name, a in self.analyses.items():
            ax.plot(a.t, a.cumulative_energy().sum(axis=1), label=name)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("total ∫ τ·qd dt (J)")
        ax.legend(fontsize="small")
        ax.grid(alpha=0.3)
        save(fig, "energy_total")
        return written


def _percent(x: float) -> str:
    return "—" if x != x else f"{100 * x:+.2f} %"


def _layout(head, rows, markdown: bool) -> str:
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(row) + " |" for row in rows]
        return "\n".join(lines)
    widths = [max(len(str(r[i])) for r in [head] + rows) for i in range(len(head))]
    fmt = lambda row: "  ".join(str(c).rjust(w) if k else str(c).ljust(w)  # noqa: E731
                                for k, (c, w) in enumerate(zip(row, widths)))
    return "\n".join([fmt(head), "  ".join("-" * w for w in widths)] + [fmt(r) for r in rows])


def _eval_time(runtime, traj: Trajectory, repeats: int) -> float:
    best = np.inf
    for _ in range(max(repeats, 1)):
        started = time.perf_counter()
        runtime.tau(traj.q, traj.qd, traj.qdd)
        best = min(best, time.perf_counter() - started)
    return float(best)


def compare(robots, traj: Trajectory, reference=None, *, route: str = "auto",
            backend: str = "c", repeats: int = 5, progress=None) -> Comparison:
    """Run *traj* through every model in *robots* and compare them with *reference*.

    Parameters
    ----------
    robots : sequence of str, Path or RobotSpec
        Models of the same robot (same number of joints). Specs with
        ``physical: warn`` are accepted (inverse dynamics only).
    traj : Trajectory
    reference : str or RobotSpec, optional
        The model differences are taken against (default: the first); by name
        if it is one of *robots*, else it is added.
    route, backend : str
        Passed to :func:`symdyn.run.runtime.load`.
    repeats : int
        Evaluation-time runs per model (the best is reported).

    Returns
    -------
    Comparison
    """
    from symdyn.methods import derive
    from symdyn.run import runtime as rt_module
    say = progress or (lambda message: None)
    specs = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpecWarning)
        for robot in robots:
            specs.append(load_robot(robot))
        ref_spec = specs[0] if reference is None else None
        if reference is not None:
            named = {s.name: s for s in specs}
            key = reference if isinstance(reference, str) else None
            ref_spec = named.get(key) if key in named else load_robot(reference)
            if ref_spec.name not in named:
                specs.insert(0, ref_spec)
    if not specs:
        raise SymdynError("compare needs at least one model")
    unique: dict = {}
    for spec in specs:
        if spec.name in unique and rt_module.spec_fingerprint(spec) != \
                rt_module.spec_fingerprint(unique[spec.name]):
            raise SymdynError(f"two different models are named {spec.name}; give each "
                              "spec its own name")
        unique.setdefault(spec.name, spec)
    specs = list(unique.values())
    n = specs[0].n
    for spec in specs:
        if spec.n != n:
            raise SymdynError(f"{spec.name} has {spec.n} joints, {specs[0].name} {n}: "
                              "compare models of one robot")
    analyses: dict[str, Analysis] = {}
    extra: dict[str, dict] = {}
    for spec in specs:
        say(f"analysing {spec.name}")
        rt = rt_module.load(spec, route=route, backend=backend, progress=say)
        started = time.perf_counter()
        derive(spec, "newton_euler")
        derive_s = time.perf_counter() - started
        analyses[spec.name] = analyse(spec, traj, runtime=rt, inertia=False)
        extra[spec.name] = {"eval_s": _eval_time(rt, traj, repeats), "derive_s": derive_s,
                            "nonphysical": list(spec.nonphysical)}
    ref = analyses[ref_spec.name]
    models = {}
    for name, a in analyses.items():
        diff = a.tau - ref.tau
        models[name] = {
            "energy": a.energy.tolist(), "energy_drawn": a.energy_drawn.tolist(),
            "energy_total": a.energy_total, "energy_drawn_total": a.energy_drawn_total,
            "energy_rel_diff": relative_difference(a.energy_total, ref.energy_total),
            "energy_drawn_rel_diff": relative_difference(a.energy_drawn_total,
                                                         ref.energy_drawn_total),
            "energy_joint_rel_diff": [relative_difference(e, r)
                                      for e, r in zip(a.energy, ref.energy)],
            "tau_rms_diff": np.sqrt(np.mean(diff ** 2, axis=0)).tolist(),
            "tau_max_diff": np.abs(diff).max(axis=0).tolist(),
            "ops": {"tau": {"mul": a.ops["tau"]["mul"], "add": a.ops["tau"]["add"]}},
            **extra[name]}
    return Comparison(ref_spec.name, models, analyses, traj)

