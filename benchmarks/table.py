"""The performance table of issue 22 in one command: speed against Pinocchio, and model-change times.

1. **Generated C against Pinocchio's C++**, on the same seeded random states, for the
   Puma 560 (shipped spec; Pinocchio's model built from it, ``tests/oracle/pin_model.py``),
   the Panda and the iiwa14 (Pinocchio's own ``buildModelFromUrdf`` of the bundled URDF):
   ratios tau/rnea, M/crba, C/computeCoriolisMatrix and qdd/aba, each harness run
   alternately ``--rounds`` times keeping its best (``benchmarks/evaluate.py``). The
   code timed is the committed ``generated/ROBOT/`` (the drift test keeps it equal to
   what ``symdyn generate`` writes). Targets of issue 22 are printed beside.
   Under each robot, ``sincos alone``: the time of the sine-cosine pairs each
   function calls (``calls`` of ``generated/ROBOT/report.json``; the sines and cosines
   of as many joint angles of the same states by one call of the generated code's
   ``symdyn_sincos_n``, timed in the same harness as the functions), as a ratio of the
   same Pinocchio algorithm: the part of each ratio the sines and cosines take whatever the
   arithmetic costs. ``libm sincos``: the same pairs by the C library's ``sincos``
   (what Pinocchio calls, and the generated code before ``symdyn_sincos_n``).
2. **What a model change costs** (``--times``): wall and child CPU seconds of
   ``symdyn generate panda``, ``symdyn check`` and ``symdyn generate`` of the held-out
   generic 7-joint arm (``benchmarks/generic_arms.py``, seed 0), the first
   ``symdyn simulate`` of that arm with an empty build cache (the quick build and the
   compiler included), and ``symdyn generate`` of a CAD-style URDF if ``--cad`` names
   one. The load average is printed: on a shared machine the wall clock measures the
   others too.

Usage::

    python benchmarks/table.py [--pinbench PATH] [--states 5000] [--rounds 3] [--times]
                               [--cad tests/robot/urdf/cad_irb140.urdf]

``--pinbench`` takes a harness built by ``../shared/bench/build-pinbench``; without it
the harness of ``benchmarks/pinocchio_harness.cpp`` is built (minutes, once).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

#: robot -> (tau/rnea, M/crba, C/coriolis, qdd/aba) targets of issue 22 (Puma: its first row).
TARGETS = {"puma560": (0.14, 0.18, 0.08, 0.10), "panda": (0.10, 0.15, 0.25, 0.08),
           "iiwa14": (0.10, 0.15, 0.15, 0.08)}
COLUMNS = (("tau", "rnea"), ("M", "crba"), ("C", "coriolis"), ("qdd", "aba"))

import evaluate  # noqa: E402  (benchmarks/evaluate.py)
from urdf import timed  # noqa: E402  (benchmarks/urdf.py)


def sincos_pairs(name: str, function: str) -> int:
    """The sine-cosine pairs the shipped *function* calls (its report's counts)."""
    report = json.loads((ROOT / "generated" / name / "report.json").read_text())
    calls = report["emitted"][function].get("calls", {})
    return max(calls.get("sin", 0), calls.get("cos", 0))


def speed_ratios(name: str, args, pinbench: Path) -> tuple[dict[str, float], dict]:
    """Best-of-rounds ns per call of ours and Pinocchio's; the ratios of :data:`COLUMNS`,
    and the sine-cosine pairs' alone, ``{"sincos": ..., "libm": ...}`` (``sincos alone``
    and ``libm sincos`` of the module docstring)."""
    import oracle.pin_model as pin_model_module
    import pinocchio as pin

    import symdyn

    urdf = ROOT / "symdyn" / "robots" / "urdf" / f"{name}.urdf"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        spec = symdyn.load_robot(urdf if urdf.is_file() else name)
    original = pin_model_module.pin_model
    if urdf.is_file():          # Pinocchio's own reading of the URDF
        model = pin.buildModelFromUrdf(str(urdf))
        pin_model_module.pin_model = lambda _spec: (model, model.createData())
    try:
        with tempfile.TemporaryDirectory(prefix="symdyn-table-") as tmp:
            work = Path(tmp)
            q, qd, qdd = evaluate.states(spec, args.states)
            input_file = work / "states.txt"
            evaluate.write_input(input_file, spec, q, qd, qdd)
            harness = evaluate.compile_c(ROOT / "generated" / name, spec.name, work)
            ours, theirs = evaluate.best_alternating(pinbench, harness, input_file,
                                                     args.rounds)
    finally:
        pin_model_module.pin_model = original
    ratios = {f"{a}/{b}": ours[a] / theirs[b] for a, b in COLUMNS}
    floors = {}
    for kind in ("sincos", "libm"):
        floors[kind] = {f"{a}/{b}": ours.get(f"{kind}{sincos_pairs(spec.name, a)}", 0.0)
                        / theirs[b] for a, b in COLUMNS}
    return ratios, floors


def model_change_times(cad: Path | None) -> None:
    """Section 2 of the module docstring."""
    from generic_arms import generic_arm_text

    python = [sys.executable, "-W", "ignore", "-m", "symdyn", "-q"]
    with tempfile.TemporaryDirectory(prefix="symdyn-table-") as tmp:
        work = Path(tmp)
        arm = work / "generic7.yaml"
        arm.write_text(generic_arm_text(7))
        runs = [("generate panda", "≤ 20 s", python + ["generate", "panda", "--out",
                                                       str(work / "panda")], None),
                ("check generic 7-joint", "≤ 15 s", python + ["check", str(arm)], None),
                ("generate generic 7-joint", "≤ 30 s",
                 python + ["generate", str(arm), "--out", str(work / "g7")], None),
                ("first simulate generic 7-joint", "≤ 10 s",
                 python + ["simulate", str(arm), "--duration", "0.5"],
                 {"SYMDYN_CACHE_DIR": str(work / "cache")})]
        if cad is not None:
            runs.append((f"generate {cad.name}", "≤ 30 s",
                         python + ["generate", str(cad), "--out", str(work / "cad")], None))
        print(f"\nwhat a model change costs ({os.cpu_count()} cores; wall / child CPU)")
        for label, target, command, env in runs:
            load = os.getloadavg()[0]
            wall, cpu, code = timed(command, env)
            print(f"  {label:<34} {wall:7.1f} s wall {cpu:7.1f} s CPU   target {target}"
                  f"   (exit {code}; load {load:.1f} -> {os.getloadavg()[0]:.1f})", flush=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pinbench", type=Path, help="a built Pinocchio harness")
    parser.add_argument("--states", type=int, default=5000)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--robot", action="append", default=None,
                        help="repeatable; default: puma560, panda, iiwa14")
    parser.add_argument("--times", action="store_true", help="also time model changes")
    parser.add_argument("--cad", type=Path, default=None, help="a CAD-style URDF to generate")
    args = parser.parse_args(argv)
    pinbench = args.pinbench or evaluate.build_harness()
    print(f"generated C / Pinocchio C++, {args.states} seeded random states, best of "
          f"{args.rounds} alternating runs (load {os.getloadavg()[0]:.1f})")
    print(f"  {'robot':<9}" + "".join(f"{a + '/' + b:>16}" for a, b in COLUMNS))
    for name in args.robot or list(TARGETS):
        ratios, floors = speed_ratios(name, args, pinbench)
        targets = TARGETS.get(name, (None,) * 4)
        cells = []
        for (a, b), target in zip(COLUMNS, targets):
            ratio = ratios[f"{a}/{b}"]
            mark = "" if target is None else (" ok" if ratio <= target else " MISSED")
            cells.append(f"{ratio:.3f}{mark}".rjust(16))
        print(f"  {name:<9}" + "".join(cells), flush=True)
        for kind, label in (("sincos", "sincos alone"), ("libm", "libm sincos")):
            print(f"    {label:<13}" + "".join(f"{floors[kind][f'{a}/{b}']:.3f}".rjust(16)
                                            for a, b in COLUMNS), flush=True)
    print("  targets: " + "; ".join(f"{n} " + " ".join(f"{t:.2f}" for t in ts)
                                    for n, ts in TARGETS.items()))
    if args.times:
        model_change_times(args.cad)
    return 0


if __name__ == "__main__":
    sys.exit(main())
