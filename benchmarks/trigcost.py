"""What a sine, cosine or sincos call costs, in arithmetic operations.

The cost model of :mod:`symdyn.program.cost` weighs a ``sin`` or ``cos`` call as
``TRIG_CALL_WEIGHT`` multiplications. This script measures the ratio it stands
for, in C compiled as the benchmarks compile generated code
(``gcc -O3 -march=native -std=c99``):

* ``op`` — one multiplication or addition of straight-line code with the
  instruction-level parallelism of generated dynamics (four independent
  multiply-add chains, 256 operations per element, no FMA contraction, which
  ``-std=c99`` turns off);
* ``sin``, ``cos`` — one libm call on an angle in [-pi, pi];
* ``sincos`` — the pair by one libm ``sincos`` call;
* ``symdyn_sincos`` — one pair by one call of the generated code's own inline
  helper ``symdyn_sincos_n`` (``templates/c/symdyn_sincos.inc``; every generated
  sine and cosine is of such a pair);
* ``symdyn_sincos_n4`` — per pair, four pairs by one call, the way a generated
  function takes the sines and cosines of its joint angles (the compiler computes
  several angles per instruction);
* numpy: ``np.sin`` and a multiplication of two arrays of 4096 angles, per
  element.

Each is the best of 7 passes over 4096 seeded random angles, repeated to about
0.1 s. It prints the times (ns) and the weights (call time / op time); the
model's weight is compared with the measured sin/cos weight (half a pair in a block of
four, the way a generated function takes its angles), and both with what the weight
decides: a pair of an angle sum, or the 6 operations of the angle-sum formulas.

Usage::

    python benchmarks/trigcost.py

On a shared machine the absolute times move with the load; the ratios, from
the same process and the same loop structure, move much less.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from symdyn.codegen.render import sincos_helper_source  # noqa: E402
from symdyn.program.cost import TRIG_CALL_WEIGHT  # noqa: E402

CFLAGS = ["-O3", "-march=native", "-std=c99"]

KERNELS = r"""#define _GNU_SOURCE 1
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#define K 4096
static double now_ns(void) {
    struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}
/* 4 independent chains of 32 multiply-adds: 256 operations; not inlined, so that
   it is not vectorised across elements (generated code runs one state per call) */
__attribute__((noinline)) static double arith(double x, double y) {
    double a = x, b = y, c = x + 0.5, d = y - 0.5;
    int k;
    for (k = 0; k < 32; k++) {
        a = a * 0.999 + y; b = b * 0.998 - x; c = c * 0.997 + x; d = d * 0.996 - y;
    }
    return a + b + c + d;
}
#define OPS 259.0
__attribute__((noinline)) static void sincos_sum(double x, double *out) { double s, c; sincos(x, &s, &c); *out = s + c; }
SYMDYN_SINCOS_HELPER
__attribute__((noinline)) static void helper_sum(double x, double *out) { double s, c; symdyn_sincos_n(1, &x, &s, &c); *out = s + c; }
__attribute__((noinline)) static void block_sum(double x, double y, double *out) {
    const double a[4] = {x, y, x + 0.5, y - 0.5};
    double s[4], c[4];
    symdyn_sincos_n(4, a, s, c);
    *out = (s[0] + c[0]) + (s[1] + c[1]) + (s[2] + c[2]) + (s[3] + c[3]);
}
int main(void) {
    static double x[K], y[K], out[K];
    long i, r, reps;
    int pass;
    srand(7);
    for (i = 0; i < K; i++) {
        x[i] = 2.0 * M_PI * ((double)rand() / RAND_MAX) - M_PI;
        y[i] = 2.0 * M_PI * ((double)rand() / RAND_MAX) - M_PI;
    }
    volatile double sink = 0;
#define BENCH(label, body, per) do { double best = 1e30; reps = 1; \
        for (;;) { double t0 = now_ns(); \
            for (r = 0; r < reps; r++) { for (i = 0; i < K; i++) { body; } sink += out[r % K]; } \
            if (now_ns() - t0 > 2e7) break; reps *= 2; } \
        for (pass = 0; pass < 7; pass++) { double t0 = now_ns(); \
            for (r = 0; r < reps; r++) { for (i = 0; i < K; i++) { body; } sink += out[r % K]; } \
            double t = (now_ns() - t0) / (double)(K * reps) / (per); if (t < best) best = t; } \
        printf("%s %.6g\n", label, best); } while (0)
    BENCH("op", out[i] = arith(x[i], y[i]), OPS);
    BENCH("sin", out[i] = sin(x[i]), 1.0);
    BENCH("cos", out[i] = cos(x[i]), 1.0);
    BENCH("sincos", sincos_sum(x[i], &out[i]), 1.0);
    BENCH("symdyn_sincos", helper_sum(x[i], &out[i]), 1.0);
    BENCH("symdyn_sincos_n4", block_sum(x[i], y[i], &out[i]), 4.0);
    (void)sink;
    return 0;
}
"""


def c_times() -> dict[str, float]:
    """ns per op / call, measured by the C kernels above."""
    with tempfile.TemporaryDirectory(prefix="symdyn-trig-") as tmp:
        source = Path(tmp) / "trig.c"
        helper = sincos_helper_source()
        source.write_text(KERNELS.replace("SYMDYN_SINCOS_HELPER", helper))
        binary = Path(tmp) / "trig"
        subprocess.run(["gcc", *CFLAGS, str(source), "-o", str(binary), "-lm"], check=True)
        text = subprocess.run([str(binary)], check=True, capture_output=True, text=True).stdout
    return {name: float(value) for name, value in (line.split() for line in text.splitlines())}


def numpy_times(count: int = 4096, repeat: int = 7) -> dict[str, float]:
    """ns per element of ``np.sin``, ``np.cos`` and ``a * b`` on blocks of *count*."""
    rng = np.random.default_rng(7)
    x = rng.uniform(-np.pi, np.pi, count)
    y = rng.uniform(-np.pi, np.pi, count)
    calls = {"op": lambda: x * y, "sin": lambda: np.sin(x), "cos": lambda: np.cos(x)}
    result = {}
    for name, call in calls.items():
        loops = 200
        best = float("inf")
        for _ in range(repeat):
            start = time.perf_counter()
            for _ in range(loops):
                call()
            best = min(best, (time.perf_counter() - start) / loops / count * 1e9)
        result[name] = best
    return result


def main() -> int:
    c = c_times()
    npy = numpy_times()
    print(f"C, gcc {' '.join(CFLAGS)}: ns per operation or call (best of 7)")
    for name, value in c.items():
        print(f"  {name:<16} {value:8.3f} ns  = {value / c['op']:6.1f} ops")
    half = c["symdyn_sincos"] / 2 / c["op"]
    half_block = c["symdyn_sincos_n4"] / 2 / c["op"]
    print(f"  a sin or cos as half a symdyn_sincos pair: {half:.1f} ops, in a block of "
          f"four: {half_block:.1f} (half a libm sincos: {c['sincos'] / 2 / c['op']:.1f})")
    print("numpy, blocks of 4096: ns per element")
    for name, value in npy.items():
        print(f"  {name:<7} {value:8.3f} ns  = {value / npy['op']:6.1f} ops")
    print(f"cost model (symdyn.program.cost.TRIG_CALL_WEIGHT): {TRIG_CALL_WEIGHT} ops per sin "
          f"or cos call; measured {half_block:.1f} (C, half a pair of a block of four), "
          f"{half:.1f} (C, half a lone symdyn_sincos pair), "
          f"{c['sin'] / c['op']:.1f} (C, a lone libm call), "
          f"{npy['sin'] / npy['op']:.1f} (numpy)")
    # what the weight decides: a sine-cosine pair of an angle sum, or the 4 products and
    # 2 sums of the angle-sum formulas (symdyn.program.cost.angle_sums_from_products)
    pair = 2 * min(half_block, half, npy["sin"] / npy["op"])
    formulas = 6
    agree = (2 * TRIG_CALL_WEIGHT > formulas) == (pair > formulas)
    print(f"the cheapest measured pair ({pair:.1f} ops) and the model's ({2 * TRIG_CALL_WEIGHT}) "
          f"{'both exceed' if agree else 'DISAGREE about'} the {formulas} operations of the "
          "angle-sum formulas")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
