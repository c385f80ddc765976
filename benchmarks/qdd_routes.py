"""Forward dynamics two ways: the emitted LDLᵀ route against the articulated-body program.

Issue 22 asks for cheaper forward dynamics on 6–7 joints and names a customised
articulated-body algorithm as a candidate route. This script counts, per robot, the
operations of

* ``ldlt``: the ``qdd`` function as ``symdyn generate`` emits it — the LDLᵀ factors of
  the emitted M solving ``tau − h`` with h the emitted tau at ``qdd = 0``
  (:func:`symdyn.program.ldlt.append_forward_dynamics`, on the route choice's M and tau);
* ``aba``: :func:`symdyn.methods.articulated_program.articulated_body_program`, polished
  and CSE'd like the other recursions (:func:`symdyn.optimize.route_builders.articulated_body_route`),

both as multiplications, additions, divisions and sine-cosine pairs, and the weighted cost
of the route choice (:func:`symdyn.program.cost.weighted_cost`). The bundled robots' ldlt
counts are those of ``generated/ROBOT/report.json`` (the drift test keeps them equal to
what ``symdyn generate`` writes). ``--generic N...`` adds the held-out generic arms of
``benchmarks/generic_arms.py`` with N joints, where the ldlt route is the unpolished
quick build's (:func:`symdyn.codegen.emission.quick_emission`: the composite-rigid-body M
and the Newton–Euler h) and so is the aba route, to find where the two cross.

Usage::

    python benchmarks/qdd_routes.py [--robot NAME ...] [--generic 7 9 11 13]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

ROBOTS = ("puma560", "stanford", "ur5e", "iiwa14", "panda")


def _line(label: str, ops, seconds: float | None = None) -> str:
    from symdyn.program.cost import weighted_cost
    pairs = max(ops.calls.get("sin", 0), ops.calls.get("cos", 0))
    took = "" if seconds is None else f"   built in {seconds:5.1f} s"
    return (f"    {label:<6} {ops.mul:5d} mul {ops.add:5d} add {ops.div:2d} div {pairs:2d} pairs"
            f"   weighted {weighted_cost(ops):6d}{took}")


def _shipped(name: str):
    from symdyn.program.opcount import OpCount
    entry = json.loads((ROOT / "generated" / name / "report.json").read_text())["emitted"]["qdd"]
    return OpCount(mul=entry["mul"], add=entry["add"], div=entry["div"],
                   calls=dict(entry["calls"]))


def _quick_ldlt(robot):
    from symdyn.codegen.emission import quick_emission
    from symdyn.program.opcount import count_ops
    return count_ops(quick_emission(robot).functions["qdd"])


def main(argv=None) -> int:
    from symdyn.optimize.route_builders import articulated_body_route
    from symdyn.program.cost import weighted_cost
    from symdyn.program.opcount import count_ops
    from symdyn.robot.loader import load_robot

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robot", action="append", default=None,
                        help="a bundled robot (repeatable; default: " + ", ".join(ROBOTS) + ")")
    parser.add_argument("--generic", type=int, nargs="*", default=[],
                        help="joint counts of generic arms to add")
    args = parser.parse_args(argv)
    cases = [(name, None) for name in (args.robot or ROBOTS)] + \
        [(f"generic {n}", n) for n in args.generic]
    print("qdd: operations of the LDLT route and of the articulated-body program")
    for label, joints in cases:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if joints is None:
                robot = load_robot(label)
            else:
                from generic_arms import generic_arm
                robot = generic_arm(joints)
        polish = joints is None
        start = time.perf_counter()
        aba = count_ops(articulated_body_route(robot, polish=polish))
        seconds = time.perf_counter() - start
        ldlt = _shipped(label) if joints is None else _quick_ldlt(robot)
        print(f"  {label} ({robot.n} joints{'' if polish else ', unpolished'}): aba / ldlt "
              f"= {weighted_cost(aba) / weighted_cost(ldlt):.2f}")
        print(_line("ldlt", ldlt))
        print(_line("aba", aba, seconds), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
