"""The figures README quotes are what the software prints: each is recomputed here from the
command, file or function README names as its source, and compared with README's text at the
precision README quotes. (Machine-dependent timings are not here: README labels each with the
benchmark script that measured it.)"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

import symdyn

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def readme() -> str:
    """README's text with its line breaks and runs of spaces as single spaces."""
    return " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())


def _numbers(text: str) -> list[float]:
    return [float(x.replace("−", "-")) for x in re.findall(r"[−+-]?\d+(?:\.\d+)?", text)]


def _decimals(text: str) -> list[int]:
    return [len(x.split(".")[1]) if "." in x else 0
            for x in re.findall(r"[−+-]?\d+(?:\.\d+)?", text)]


def _quoted(readme: str, pattern: str) -> tuple[str, ...]:
    match = re.search(pattern, readme)
    assert match, f"README no longer has the sentence {pattern!r}"
    return match.groups()


def _agree(quoted: str, computed: list[float], zero: float = 0.0) -> None:
    """Each quoted number is the computed one rounded to the decimals quoted (a quoted 0
    stands for a value within *zero* of it)."""
    values, places = _numbers(quoted), _decimals(quoted)
    assert len(values) == len(computed), (quoted, computed)
    for value, digits, exact in zip(values, places, computed):
        if value == 0 and zero:
            assert abs(exact) < zero, (quoted, computed)
        else:
            assert value == round(exact, digits), (quoted, computed)


@pytest.fixture(scope="module")
def identification_rows():
    from symdyn.motors.experiment_plan import load_plan, run_plan
    return {plan: run_plan(load_plan(str(ROOT / "examples" / f"{plan}.yaml")), workers=1)
            for plan in ("identify_joint3", "identify_sampling")}


def test_identification_paragraph(readme, identification_rows):
    """`symdyn identify examples/identify_joint3.yaml` and `.../identify_sampling.yaml`
    (the rows the command prints), as README's identification paragraph quotes them."""
    identified, angles, linearised = _quoted(
        readme, r"prints s₂ ([−+\d., ]+?) 1/s at θ₃ = ([\d, ]+)°, against ([−+\d., ]+?) "
                r"linearised")
    rows = {round(r["q0_deg"][2]): r for r in identification_rows["identify_joint3"]}
    picked = [rows[int(a)] for a in _numbers(angles)]
    assert all(r["status"] == "ok" for r in picked)
    _agree(identified, [r["s2"] for r in picked])
    _agree(linearised, [r["lin_s2"] for r in picked], zero=1e-9)

    zeros = {r["dt"]: r["z0"] for r in identification_rows["identify_sampling"]}
    at_5, at_10 = _quoted(readme, r"non-minimum-phase zero at ([−\d.]+) for T = 5 ms and "
                                  r"([−\d.]+) for T = 10 ms")
    _agree(f"{at_5} {at_10}", [zeros[0.005], zeros[0.01]])
    at_2_5, at_20 = _quoted(readme, r"as T grows \(([−\d.]+) at T = 2\.5 ms, ([−\d.]+) at "
                                    r"20 ms\)")
    _agree(f"{at_2_5} {at_20}", [zeros[0.0025], zeros[0.02]])
    assert sorted(zeros) == [0.0025, 0.005, 0.01, 0.02]
    assert [zeros[t] for t in sorted(zeros)] == sorted(zeros.values())   # towards the circle


def _pairs(entry: dict) -> int:
    assert entry["calls"]["sin"] == entry["calls"]["cos"]
    return entry["calls"]["sin"]


def test_generated_puma_counts(readme):
    """The counts of the committed generated/puma560/report.json (what `symdyn report
    puma560` prints), as README's *Generated code* paragraph quotes them."""
    emitted = json.loads((ROOT / "generated" / "puma560" / "report.json").read_text())["emitted"]
    tau, M, C, G, qdd = (emitted[f] for f in ("tau", "M", "C", "G", "qdd"))
    assert (f"and {tau['mul']} / {tau['add']} / {_pairs(tau)} pairs with motor inertia and "
            f"friction (plus {tau['calls']['cmp']} compares and selects") in readme
    assert tau["calls"]["cmp"] == tau["calls"]["select"]
    assert (f"M takes {M['mul']} / {M['add']} / {_pairs(M)} pairs, C {C['mul']} / "
            f"{C['add']} / {_pairs(C)} pairs, G {G['mul']} / {G['add']} / {_pairs(G)} pairs, "
            f"forward dynamics {qdd['mul']} / {qdd['add']} / {_pairs(qdd)} pairs and "
            f"{qdd['div']} divisions") in readme


@pytest.mark.slow     # generates the rigid Puma 560 (the route search, about half a minute)
def test_rigid_puma_tau_count(readme, tmp_path):
    """"197 multiplications, 163 additions and 4 sine/cosine pairs ... for the rigid arm":
    the cheapest tau of the Puma 560 without motors and friction, as `symdyn generate`
    writes it."""
    from symdyn.codegen.write import generate
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rigid = symdyn.load_robot("puma560").without_motors()
    generate(rigid, "cheapest", "c", tmp_path / "rigid")
    tau = json.loads((tmp_path / "rigid" / "report.json").read_text())["emitted"]["tau"]
    assert (f"inverse dynamics takes {tau['mul']} multiplications, {tau['add']} additions "
            f"and {_pairs(tau)} sine/cosine pairs (computed together by `symdyn_sincos_n`) "
            "for the rigid arm") in readme


@pytest.mark.slow     # the regressors of two six-joint arms, and the Puma's emitted code
def test_base_parameter_and_regressor_counts(readme, tmp_path):
    """"Puma 560: 36 base parameters for the rigid arm, 58 with armatures and friction;
    Stanford arm 33 / 37" (symdyn.regressor(...).base().count) and the operation counts of
    `symdyn regressor puma560 --out DIR` (its report.json)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        puma, stanford = symdyn.load_robot("puma560"), symdyn.load_robot("stanford")
        counts = [symdyn.regressor(robot).base().count
                  for robot in (puma.without_motors(), puma, stanford.without_motors(),
                                stanford)]
    assert (f"Puma 560: {counts[0]} base parameters for the rigid arm, {counts[1]} with "
            f"armatures and friction; Stanford arm {counts[2]} / {counts[3]}") in readme
    out = subprocess.run([sys.executable, "-m", "symdyn", "-q", "regressor", "puma560",
                          "--out", str(tmp_path / "reg")], capture_output=True, text=True,
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    emitted = json.loads((tmp_path / "reg" / "report.json").read_text())["emitted"]
    full, base = emitted["regressor"], emitted["regressor_base"]
    assert (f"writes `puma560_regressor` ({full['mul']} mul, {full['add']} add) and "
            f"`puma560_regressor_base` ({base['mul']} mul, {base['add']} add)") in readme


def test_check_summary_lines_and_the_pumas_largest_difference(readme):
    """The summary lines README quotes are `symdyn check planar3`'s, and the Puma's largest
    relative difference is what `symdyn check puma560` finds (seeded states, 30 digits)."""
    planar = symdyn.check_equivalence("planar3").table()
    for line in _quoted(readme, r'sums both up: "(compared at [^"]+)" and "(proven [^"]+)"'):
        assert line in planar, line
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        puma = symdyn.check_equivalence(symdyn.load_robot("puma560"))
    largest = max(c.max_rel for c in puma.comparisons)
    quoted, = _quoted(readme, r"Puma 560: largest relative difference (\de-\d+), `symdyn "
                              r"check puma560`")
    assert f"{largest:.0e}" == quoted


def _report(robot: str) -> dict:
    return json.loads((ROOT / "generated" / robot / "report.json").read_text())


def test_panda_counts_and_the_published_ones(readme):
    """The Panda's M and the Coriolis recursion of its C (generated/panda/report.json), its
    closed form not built, and the published counts README compares with
    (symdyn.codegen.published_counts)."""
    from symdyn.codegen.published_counts import LITERATURE, literature
    panda = _report("panda")
    M = panda["emitted"]["M"]
    assert M["route"] == "newton_euler_crba"
    assert f"(`newton_euler_crba`: Panda {M['mul']} / {M['add']};" in readme
    C = panda["emitted"]["C"]
    assert C["route"] == "newton_euler_coriolis"
    assert f"the Panda's C in {C['mul']} / {C['add']})" in readme
    closed = next(r for r in panda["routes"]["C"] if r["route"] == "closed_form:lagrange")
    assert "mul" not in closed and closed["note"].startswith("not built")
    assert "C's closed form is over its budget and not built" in readme
    corke = next(e for e in LITERATURE if e["key"] == "arm_corke")
    recursive = literature(6)[0]
    assert (f"Corke's ARM package, is {corke['mul']} / {corke['add']}; the recursive algorithm "
            f"needs {recursive['mul']} / {recursive['add']}") in readme


@pytest.mark.slow     # derives the Puma 560 and emits its Newton–Euler code
def test_one_derivations_own_code_count(readme, tmp_path):
    """"symdyn.emit(dyn) prints that one derivation's matrices after plain CSE (Puma 560 tau:
    473 / 370)": the Newton–Euler derivation's tau as emit writes it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dyn = symdyn.derive(symdyn.load_robot("puma560"), "newton_euler")
    symdyn.emit(dyn, target="c", out=tmp_path / "ne")
    tau = json.loads((tmp_path / "ne" / "report.json").read_text())["emitted"]["tau"]
    assert f"(Puma 560 tau: {tau['mul']} / {tau['add']})" in readme


def test_bundled_robots_table(readme):
    """Every row of README's *Bundled robots* table: joint types and convention of the spec,
    and every bundled robot in some row."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| (`[^|]+`) \| ([RP]+), (\w+) \|", text, flags=re.M)
    named = set()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for names, joints, convention in rows:
            for pattern in re.findall(r"`([^`]+)`", names):
                matching = [r for r in symdyn.bundled_robots()
                            if re.fullmatch(pattern.replace("*", ".*"), r)]
                assert matching, pattern
                for name in matching:
                    spec = symdyn.load_robot(name)
                    assert (spec.joint_types, spec.convention) == (joints, convention), name
                    named.add(name)
    assert named == set(symdyn.bundled_robots())


def test_irb140_link_1_eigenvalues(readme):
    """"Link 1 of the detailed and semi-detailed sets is not positive semi-definite
    (eigenvalues −3.6 and −0.053 kg·m²)": the smallest eigenvalue of each link-1 inertia."""
    import numpy as np
    quoted, = _quoted(readme, r"not positive semi-definite \(eigenvalues ([−\d., and]+) kg·m²\)")
    smallest = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in ("irb140_detailed", "irb140_semidetailed"):
            link = symdyn.load_robot(name).links[0]
            smallest.append(float(np.linalg.eigvalsh(
                np.array(link.inertia_matrix.evalf(), dtype=float)).min()))
    _agree(quoted.replace("and", " "), smallest)
