"""Evaluation speed of the generated Puma 560 code against Pinocchio.

On the same seeded random states of the Puma 560 (``--states``, default 10,000):

1. the generated C, called in a C loop (a small harness compiled with
   ``-O3 -march=native``), against Pinocchio's C++ called in a C++ loop (our
   harness ``benchmarks/pinocchio_harness.cpp``, built here with the same flags
   against the headers of the pip ``pin`` wheel): ratios tau/rnea, M/crba,
   C/computeCoriolisMatrix, G/computeGeneralizedGravity and qdd/aba (targets
   0.25, 0.5, 0.5, -, 0.5);
2. the numpy module: ``tau`` on a batch of ``--numpy-states`` (default 10⁵)
   states, time per state against one ``pinocchio.rnea`` call from Python
   (target ≤ 0.5), both in this process, alternately, best of 5, in CPU time;
   and the peak
   resident memory of a fresh process making one call on 10⁶ states;
3. CasADi: time per call of the SX ``Function`` from Python and per state of
   ``Function.map(states)``.

Both C harnesses time the best of 7 passes over all states, each pass
repeating the states ``max(1, 200000 // K)`` times, and print ns per call; they
are run alternately ``--rounds`` times and each keeps its best, so that load
from other processes on a shared machine does not favour one of them.
Pinocchio has no friction; the generated tau and qdd include the Puma's
(12 compares and selects), so they do slightly more work than rnea/aba.

Usage::

    python benchmarks/evaluate.py [--states 10000] [--numpy-only] [--method cheapest]

By default it times the shipped files ``generated/puma560/`` (the drift test
keeps them equal to what ``symdyn generate puma560`` writes); ``--method M``
generates into a temporary directory first (``cheapest``, or one derivation).

The Pinocchio harness is built once (3 minutes or more) into
``benchmarks/build/`` and reused while the source, the flags and the ``pin``
version stay the same. It needs g++ and the headers of ``pin`` and
``cmeel-eigen`` (``pip install pin cmeel-eigen``); if something is missing the
script says so in one line and exits 2.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))          # the oracle adapters (tests/oracle)
sys.path.insert(0, str(ROOT))

import symdyn  # noqa: E402
from symdyn.codegen.render import sincos_helper_source  # noqa: E402
from symdyn.codegen.write import generate  # noqa: E402

HARNESS_SOURCE = Path(__file__).resolve().parent / "pinocchio_harness.cpp"
BUILD = Path(__file__).resolve().parent / "build"
CFLAGS = ["-O3", "-march=native", "-std=c99"]
CXXFLAGS = ["-O3", "-march=native", "-DNDEBUG", "-std=c++17",
            "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
            "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]


class Missing(Exception):
    """Something the benchmark needs is not installed (one line for the user)."""
TARGETS = {"tau": 0.25, "M": 0.5, "C": 0.5, "G": None, "qdd": 0.5}
PIN_NAMES = {"tau": "rnea", "M": "crba", "C": "coriolis", "G": "gravity", "qdd": "aba"}

# The C timing loop. It reads the same input file as Pinocchio's harness
# (model lines skipped) and times each generated function like pinbench does.
HARNESS = r"""#define _GNU_SOURCE 1
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "ROBOT.h"
#define N ROBOT_N
SYMDYN_SINCOS_HELPER
/* k sine-cosine pairs of the state's first k joint angles by the generated code's
   symdyn_sincos_n, in one call: what k pairs of a generated function cost alone
   (benchmarks/table.py, "sincos alone"); and by the C library's sincos, which it used
   before ("libm sincos") */
static void sincos_first(const double *q, int k, double *out) {
    double acc = 0, s[N], c[N];
    int j;
    symdyn_sincos_n(k, q, s, c);
    for (j = 0; j < k; j++) acc += s[j] * c[j];
    out[0] = acc;
}
static void libm_first(const double *q, int k, double *out) {
    double acc = 0, s, c;
    int j;
    for (j = 0; j < k; j++) { sincos(q[j], &s, &c); acc += s * c; }
    out[0] = acc;
}
static double now_ns(void) {
    struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}
int main(int argc, char **argv) {
    FILE *in = fopen(argv[1], "r");
    int n; double g[3]; long K, i, j, r, pass;
    char line[4096];
    if (!in || fscanf(in, "%d %lf %lf %lf", &n, &g[0], &g[1], &g[2]) != 4 || n != N) return 1;
    if (!fgets(line, sizeof line, in)) return 1;
    for (i = 0; i < n; i++) if (!fgets(line, sizeof line, in)) return 1;
    if (fscanf(in, "%ld", &K) != 1) return 1;
    double *Q = malloc(sizeof(double) * N * K), *V = malloc(sizeof(double) * N * K);
    double *A = malloc(sizeof(double) * N * K), *T = malloc(sizeof(double) * N * K);
    double out[N * N];
    for (i = 0; i < K; i++) {
        for (j = 0; j < N; j++) if (fscanf(in, "%lf", &Q[i * N + j]) != 1) return 1;
        for (j = 0; j < N; j++) if (fscanf(in, "%lf", &V[i * N + j]) != 1) return 1;
        for (j = 0; j < N; j++) if (fscanf(in, "%lf", &A[i * N + j]) != 1) return 1;
        ROBOT_tau(&Q[i * N], &V[i * N], &A[i * N], &T[i * N]);
    }
    long reps = 200000 / K > 1 ? 200000 / K : 1;
    volatile double sink = 0;
#define BENCH(label, call) do { double best = 1e30; \
        for (pass = 0; pass < 7; pass++) { double t0 = now_ns(); \
            for (r = 0; r < reps; r++) for (i = 0; i < K; i++) { call; sink += out[0]; } \
            double t = (now_ns() - t0) / (double)(K * reps); if (t < best) best = t; } \
        printf("%s %.6g\n", label, best); } while (0)
    BENCH("tau", ROBOT_tau(&Q[i * N], &V[i * N], &A[i * N], out));
    BENCH("M", ROBOT_M(&Q[i * N], out));
    BENCH("C", ROBOT_C(&Q[i * N], &V[i * N], out));
    BENCH("G", ROBOT_G(&Q[i * N], out));
    BENCH("qdd", ROBOT_qdd(&Q[i * N], &V[i * N], &T[i * N], out));
    for (j = 1; j <= N; j++) {
        char label[32];
        snprintf(label, sizeof label, "sincos%ld", j);
        BENCH(label, sincos_first(&Q[i * N], (int)j, out));
        snprintf(label, sizeof label, "libm%ld", j);
        BENCH(label, libm_first(&Q[i * N], (int)j, out));
    }
    (void)sink;
    return 0;
}
"""


def states(spec, count: int, seed: int = 560) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seeded random states: q within the joint limits, qd and qdd in [-2, 2]."""
    rng = np.random.default_rng(seed)
    low = np.array([float(l.limits[0]) if l.limits else -np.pi for l in spec.links])
    high = np.array([float(l.limits[1]) if l.limits else np.pi for l in spec.links])
    q = rng.uniform(low, high, (count, spec.n))
    qd = rng.uniform(-2, 2, (count, spec.n))
    qdd = rng.uniform(-2, 2, (count, spec.n))
    return q, qd, qdd


def write_input(path: Path, spec, q, qd, qdd) -> None:
    """The Pinocchio harness's input file: the model (from the spec), then the states."""
    from oracle.pin_model import pin_model
    model, _ = pin_model(spec)
    lines = [f"{spec.n} " + " ".join(repr(float(g)) for g in model.gravity.linear)]
    for j in range(1, model.njoints):
        placement = model.jointPlacements[j]
        inertia = model.inertias[j]
        kind = 0 if "RZ" in model.joints[j].shortname() else 1
        I = inertia.inertia
        values = [kind, *placement.rotation.reshape(-1), *placement.translation,
                  inertia.mass, *inertia.lever, I[0, 0], I[0, 1], I[1, 1], I[0, 2], I[1, 2],
                  I[2, 2], model.armature[j - 1]]
        lines.append(" ".join(repr(float(v)) if not isinstance(v, int) else str(v)
                              for v in values))
    lines.append(str(len(q)))
    lines += [" ".join(repr(float(x)) for x in np.concatenate(s)) for s in zip(q, qd, qdd)]
    path.write_text("\n".join(lines) + "\n")


def parse_times(text: str) -> dict[str, float]:
    return {name: float(value) for name, value in
            (line.split() for line in text.splitlines() if line.strip())}


def compile_c(code_dir: Path, name: str, work: Path) -> Path:
    """Compile the harness against the generated C; return the binary."""
    harness = work / "harness.c"
    helper = sincos_helper_source()
    harness.write_text(HARNESS.replace("ROBOT_N", f"{name.upper()}_N").replace("ROBOT", name)
                       .replace("SYMDYN_SINCOS_HELPER", helper))
    binary = work / "harness"
    subprocess.run(["gcc", *CFLAGS, f"-I{code_dir}", str(harness), str(code_dir / f"{name}.c"),
                    "-o", str(binary), "-lm"], check=True)
    return binary


def run(binary: Path, input_file: Path) -> dict[str, float]:
    return parse_times(subprocess.run([str(binary), str(input_file)], check=True,
                                      capture_output=True, text=True).stdout)


def best_alternating(theirs: Path, ours: Path, input_file: Path,
                     rounds: int) -> tuple[dict[str, float], dict[str, float]]:
    """Run two harnesses alternately *rounds* times; each one's best ns per function.

    Alternating keeps the load of other processes on a shared machine from favouring
    either. Returns ``(ours, theirs)``.
    """
    best_ours: dict[str, float] = {}
    best_theirs: dict[str, float] = {}
    for _ in range(rounds):
        for binary, best in ((theirs, best_theirs), (ours, best_ours)):
            best.update({k: min(v, best.get(k, v)) for k, v in run(binary, input_file).items()})
    return best_ours, best_theirs


def _pin_include() -> Path:
    """The include directory of the pip ``pin`` wheel (cmeel prefix), with Eigen in it."""
    try:
        import cmeel
        prefix = Path(cmeel.__path__[0] + ".prefix")
    except ImportError:
        import sysconfig
        prefix = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    include = prefix / "include"
    if not (include / "pinocchio").is_dir():
        raise Missing(f"Pinocchio's C++ headers are not in {include}: pip install pin")
    if not (include / "eigen3" / "Eigen").is_dir():
        raise Missing(f"Eigen's headers are not in {include / 'eigen3'}: pip install cmeel-eigen")
    return include


def build_harness() -> Path:
    """Build (or reuse) benchmarks/build/pinocchio_harness-<key> and return it."""
    import hashlib
    import shutil
    compiler = shutil.which("g++")
    if compiler is None:
        raise Missing("no C++ compiler: the Pinocchio harness needs g++")
    include = _pin_include()
    try:
        from importlib.metadata import version
        pin_version = version("pin")
    except Exception:            # noqa: BLE001 - only names the cached build
        pin_version = "unknown"
    key = hashlib.sha256(HARNESS_SOURCE.read_bytes() + " ".join(CXXFLAGS).encode()
                         + str(include).encode() + pin_version.encode()).hexdigest()[:12]
    binary = BUILD / f"pinocchio_harness-{key}"
    if binary.exists():
        return binary
    BUILD.mkdir(exist_ok=True)
    print("building the Pinocchio harness (3 minutes or more; kept in benchmarks/build/) ...",
          file=sys.stderr)
    partial = binary.with_suffix(".part")
    done = subprocess.run([compiler, *CXXFLAGS, f"-I{include}", f"-I{include / 'eigen3'}",
                           str(HARNESS_SOURCE), "-o", str(partial)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["(no message)"])[-1]
        raise Missing(f"the Pinocchio harness does not compile against {include}: {last}")
    partial.rename(binary)
    return binary


def load_module(path: Path, label: str):
    spec = importlib.util.spec_from_file_location(label, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def best_of(function, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def numpy_bench(module, spec, count: int) -> dict[str, float]:
    q, qd, qdd = states(spec, count, seed=1)
    tau = module.tau(q, qd, qdd)
    calls = {"tau": lambda: module.tau(q, qd, qdd), "M": lambda: module.M(q),
             "C": lambda: module.C(q, qd), "G": lambda: module.G(q),
             "qdd": lambda: module.qdd(q, qd, tau)}
    return {name: best_of(call) / count * 1e9 for name, call in calls.items()}


MEMORY_SCRIPT = """
import importlib.util, resource, sys, numpy as np
spec = importlib.util.spec_from_file_location("m", sys.argv[1])
m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)
count = int(sys.argv[3])
rng = np.random.default_rng(2)
q, qd, qdd = (rng.uniform(-2, 2, (count, m.N)) for _ in range(3))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
result = {"tau": lambda: m.tau(q, qd, qdd), "M": lambda: m.M(q), "C": lambda: m.C(q, qd),
          "qdd": lambda: m.qdd(q, qd, qdd)}[sys.argv[2]]()
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(before / 1024, after / 1024, result.nbytes / 1e6)
"""


def numpy_memory(path: Path, count: int) -> dict[str, tuple[float, float, float]]:
    """Peak RSS (MB) of a fresh process making one call on *count* states.

    Returns (RSS before the call with the inputs allocated, peak RSS, size of the
    result) per function; Linux reports ``ru_maxrss`` in KiB.
    """
    result = {}
    for name in ("tau", "M", "C", "qdd"):
        out = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT, str(path), name, str(count)],
                             check=True, capture_output=True, text=True).stdout.split()
        result[name] = tuple(float(x) for x in out)
    return result


def casadi_bench(module, spec, count: int) -> dict[str, tuple[float, float]]:
    """(ns per Python call, ns per state of Function.map(count)) per function."""
    import casadi as ca
    functions = module.functions()
    q, qd, qdd = states(spec, count, seed=4)
    tau = np.array(functions["tau"].map(count)(ca.DM(q.T), ca.DM(qd.T), ca.DM(qdd.T))).T
    arguments = {"tau": (q, qd, qdd), "M": (q,), "C": (q, qd), "G": (q,), "qdd": (q, qd, tau)}
    result = {}
    calls = min(count, 2000)
    for name, args in arguments.items():
        f = functions[name]
        single = best_of(lambda: [f(*(a[i] for a in args)) for i in range(calls)]) / calls
        mapped = f.map(count)
        matrices = [ca.DM(a.T) for a in args]
        per_state = best_of(lambda: mapped(*matrices)) / count
        result[name] = (single * 1e9, per_state * 1e9)
    return result


def numpy_tau_ratio(module, spec, count: int, rounds: int = 5) -> tuple[float, float]:
    """(ns per state of ``module.tau`` on *count* states, ns per ``pinocchio.rnea`` call).

    Both from this process, alternately, each its best of *rounds* (friction is
    included in tau, as shipped; rnea has none). Timed in CPU time of this thread
    (``time.thread_time``): on a shared machine wall time also counts the time
    the process waits for a core, which says more about the other processes.
    """
    import pinocchio as pin
    from oracle.pin_model import pin_model
    model, data = pin_model(spec)
    q, qd, qdd = states(spec, count, seed=1)
    calls = min(count, 20_000)
    rnea = pin.rnea
    ours = theirs = float("inf")
    clock = time.thread_time
    for _ in range(rounds):
        start = clock()
        module.tau(q, qd, qdd)
        ours = min(ours, (clock() - start) / count)
        start = clock()
        for i in range(calls):
            rnea(model, data, q[i], qd[i], qdd[i])
        theirs = min(theirs, (clock() - start) / calls)
    return ours * 1e9, theirs * 1e9


def _require() -> None:
    missing = []
    for module, package in (("pinocchio", "pin"), ("casadi", "casadi")):
        try:
            importlib.import_module(module)
        except ImportError:
            missing.append(package)
    if missing:
        raise Missing(f"needs the Python packages {', '.join(missing)} "
                      "(pip install -e '.[oracle]')")
    import shutil
    if shutil.which("gcc") is None:
        raise Missing("no C compiler: the generated C is timed with gcc")


def _print_counts(code: Path) -> None:
    report = json.loads((code / "report.json").read_text())
    print(f"emitted code ({code}), ops per call:")
    for name, counts in report["emitted"].items():
        calls = ", ".join(f"{k} {v}" for k, v in counts["calls"].items() if v)
        print(f"  {name:<4} {counts['mul']:5d} mul {counts['add']:5d} add {counts['div']:2d} "
              f"div  {calls:<36} {counts['route']}")


def _numpy_section(code: Path, spec, args) -> None:
    module = load_module(code / "puma560_numpy.py", "puma560_numpy")
    tau_ns, rnea_ns = numpy_tau_ratio(module, spec, args.numpy_states)
    print(f"\nnumpy: {code / 'puma560_numpy.py'} tau, friction included, on a batch of "
          f"{args.numpy_states} random states: {tau_ns:.0f} ns per state; one pinocchio.rnea "
          f"call from Python: {rnea_ns:.0f} ns; ratio {tau_ns / rnea_ns:.3f} (target 0.5)")
    if args.numpy_only:
        return
    per_state = numpy_bench(module, spec, args.numpy_states)
    print(f"numpy, batch of {args.numpy_states} states, ns per state:")
    for name, value in per_state.items():
        print(f"  {name:<4} {value:8.1f}")
    peaks = numpy_memory(code / "puma560_numpy.py", args.memory_states)
    print(f"numpy, one call on {args.memory_states} states in a fresh process: peak RSS "
          "(target <= 1000 MB)")
    for name, (before, peak, size) in peaks.items():
        print(f"  {name:<4} {peak:8.0f} MB peak ({before:.0f} MB with the inputs before "
              f"the call, result {size:.0f} MB)")


def _c_section(code: Path, spec, args, work: Path) -> dict[str, float]:
    q, qd, qdd = states(spec, args.states)
    input_file = work / "states.txt"
    write_input(input_file, spec, q, qd, qdd)
    pinbench = args.pinbench or build_harness()
    harness = compile_c(code, "puma560", work)
    ours, pin = best_alternating(pinbench, harness, input_file, args.rounds)
    print(f"\nC: {code / 'puma560.c'}, Puma 560, {args.states} seeded random states, gcc "
          f"{' '.join(CFLAGS)}, best of {args.rounds} alternating runs")
    print(f"{'function':<6} {'symdyn ns':>10} {'pinocchio':>22} {'ns':>8} {'ratio':>7} "
          f"{'target':>7}")
    for name, target in TARGETS.items():
        ratio = ours[name] / pin[PIN_NAMES[name]]
        mark = "" if target is None else ("  ok" if ratio <= target else "  MISSED")
        print(f"{name:<6} {ours[name]:>10.1f} {PIN_NAMES[name]:>22} "
              f"{pin[PIN_NAMES[name]]:>8.1f} {ratio:>7.3f} "
              f"{'' if target is None else f'{target:.2f}':>7}{mark}")
    return pin


def _main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pinbench", type=Path,
                        help="an already built Pinocchio harness (default: build or reuse "
                             "benchmarks/build/pinocchio_harness-*)")
    parser.add_argument("--states", type=int, default=10_000)
    parser.add_argument("--numpy-states", type=int, default=100_000)
    parser.add_argument("--memory-states", type=int, default=1_000_000)
    parser.add_argument("--numpy-only", action="store_true",
                        help="only the numpy tau ratio (no C++ harness needed)")
    parser.add_argument("--method", default=None,
                        choices=("cheapest", "lagrange", "newton_euler", "kane"),
                        help="generate as `symdyn generate --method` instead of timing the "
                             "shipped generated/puma560")
    parser.add_argument("--rounds", type=int, default=3,
                        help="alternating runs of both C harnesses (the machine is shared)")
    args = parser.parse_args(argv)
    _require()

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symdyn.SpecWarning)
        spec = symdyn.load_robot("puma560")
    with tempfile.TemporaryDirectory(prefix="symdyn-bench-") as tmp:
        work = Path(tmp)
        if args.method is None:
            code = ROOT / "generated" / "puma560"
        else:
            code = work / "puma560"
            generate(spec, args.method, "all", code)
        _print_counts(code)
        if args.numpy_only:
            _numpy_section(code, spec, args)
            return 0
        pin = _c_section(code, spec, args, work)
        _numpy_section(code, spec, args)
        casadi_module = load_module(code / "puma560_casadi.py", "puma560_casadi")
        print(f"\nCasADi SX (ns): per Python call, per state of Function.map({args.states})")
        for name, (single, mapped) in casadi_bench(casadi_module, spec, args.states).items():
            print(f"  {name:<4} {single:10.0f} {mapped:10.1f}   pinocchio C++ "
                  f"{PIN_NAMES[name]} {pin[PIN_NAMES[name]]:.1f}")
    return 0


def main(argv=None) -> int:
    """Run the benchmark; a missing requirement is one line on stderr and exit code 2."""
    try:
        return _main(argv)
    except Missing as exc:
        print(f"benchmarks/evaluate.py: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
