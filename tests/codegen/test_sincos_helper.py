"""The sines and cosines the generated C computes (``symdyn_sincos_n``,
templates/c/symdyn_sincos.inc).

Every generated C function takes its joint sines and cosines from this inline helper,
several angles per call, unless compiled with ``-DSYMDYN_LIBM_SINCOS``. Its claim, in the comment above it in
every generated file: within 1 ulp of the exact values, and the C library's own
result for |x| > 1e5, |x| < 2^-26, infinities and NaN. The oracles are mpmath at 60
digits (every point near a multiple of pi/2 and a random sample) and the x87
``sinl``/``cosl`` of numpy's long double (two million random points), not the C
library the helper is meant to replace. It is compiled as the runtime compiles
generated code (``-std=c99 -O3``) and as the benchmarks do (``-O3 -march=native``,
where gcc contracts products and sums into fused multiply-adds).
"""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import mpmath
import numpy as np
import pytest

from symdyn.codegen.render import sincos_helper_source

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")

HARNESS = """
#define _GNU_SOURCE 1
#include <math.h>
{helper}
void many(long n, int width, const double *x, double *s, double *c)
{{
    for (long i = 0; i < n; i += width)
        symdyn_sincos_n(n - i < width ? (int)(n - i) : width, x + i, s + i, c + i);
}}
"""

#: Angles per call in the accuracy tests: a 7-joint arm's block (a vector of four, then
#: the rest, with gcc -O3 -march=native).
WIDTH = 7

FLAGS = {"runtime": ["-std=c99", "-O3"], "native": ["-std=c99", "-O3", "-march=native"]}


@pytest.fixture(scope="module", params=sorted(FLAGS))
def helper(request, tmp_path_factory):
    """``helper(x) -> (sin x, cos x)`` by the compiled symdyn_sincos."""
    directory = tmp_path_factory.mktemp(f"sincos_{request.param}")
    text = sincos_helper_source()
    source = directory / "harness.c"
    source.write_text(HARNESS.format(helper=text), encoding="utf-8")
    library = directory / "harness.so"
    subprocess.run(["gcc", *FLAGS[request.param], "-Wall", "-Wextra", "-Werror", "-fPIC",
                    "-shared", str(source), "-o", str(library), "-lm"], check=True)
    lib = ctypes.CDLL(str(library))
    pointer = ctypes.POINTER(ctypes.c_double)
    lib.many.argtypes = [ctypes.c_long, ctypes.c_int, pointer, pointer, pointer]

    def run(x, width=WIDTH):
        x = np.ascontiguousarray(x, dtype=np.float64)
        s, c = np.empty_like(x), np.empty_like(x)
        lib.many(x.size, width, *(a.ctypes.data_as(pointer) for a in (x, s, c)))
        return s, c
    return run


def _ulps(values: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """|values − exact| in units of the last place of exact rounded to double."""
    rounded = exact.astype(np.float64)
    return np.abs((values.astype(np.longdouble) - exact) /
                  np.spacing(np.abs(rounded)).astype(np.longdouble)).astype(np.float64)


def _mpmath_exact(x: np.ndarray):
    mpmath.mp.dps = 60
    sines = np.array([mpmath.sin(mpmath.mpf(float(v))) for v in x], dtype=object)
    cosines = np.array([mpmath.cos(mpmath.mpf(float(v))) for v in x], dtype=object)
    return sines, cosines


def _ulps_mp(values: np.ndarray, exact: np.ndarray) -> np.ndarray:
    rounded = np.array([float(e) for e in exact])
    return np.array([float(abs(mpmath.mpf(float(v)) - e)) for v, e in zip(values, exact)]) \
        / np.spacing(np.abs(rounded))


def test_within_one_ulp_next_to_multiples_of_half_pi(helper):
    """Where the reduced angle is smallest and the sine or cosine nearly vanishes: the
    doubles nearest k·pi/2 and their neighbours, for k up to 1e5 / (pi/2)."""
    mpmath.mp.dps = 60
    ks = np.unique(np.concatenate([np.arange(-64, 65), np.arange(-63660, 63661, 997)]))
    centres = np.array([float(k * mpmath.pi / 2) for k in ks])
    x = np.concatenate([np.nextafter(centres, np.inf * step) if step else centres
                        for step in (0, 1, -1)])
    x = x[(np.abs(x) >= 2.0 ** -26) & (np.abs(x) <= 1e5)]
    s, c = helper(x)
    exact_s, exact_c = _mpmath_exact(x)
    assert _ulps_mp(s, exact_s).max() <= 1.0
    assert _ulps_mp(c, exact_c).max() <= 1.0


def test_within_one_ulp_on_random_angles_by_mpmath(helper):
    rng = np.random.default_rng(7)
    x = np.concatenate([rng.uniform(-7, 7, 3000), rng.uniform(-1e5, 1e5, 3000),
                        rng.choice([-1, 1], 2000) * 2.0 ** rng.uniform(-26, 2, 2000)])
    s, c = helper(x)
    exact_s, exact_c = _mpmath_exact(x)
    assert _ulps_mp(s, exact_s).max() <= 1.0
    assert _ulps_mp(c, exact_c).max() <= 1.0


@pytest.mark.skipif(np.finfo(np.longdouble).nmant < 63, reason="needs an 80-bit long double")
def test_within_one_ulp_on_two_million_angles(helper):
    """Joint angles (|x| <= 2 pi, where robots live) and the whole reduced range."""
    rng = np.random.default_rng(11)
    x = np.concatenate([rng.uniform(-2 * np.pi, 2 * np.pi, 1_000_000),
                        rng.uniform(-1e5, 1e5, 1_000_000)])
    s, c = helper(x)
    wide = x.astype(np.longdouble)
    worst = max(_ulps(s, np.sin(wide)).max(), _ulps(c, np.cos(wide)).max())
    assert worst <= 1.0, worst
    assert worst > 0.3        # the measure sees rounding: the helper is not libm renamed


def test_gives_way_to_the_c_library_outside_its_range(helper):
    x = np.array([0.0, -0.0, 1e-300, -1e-12, 2.0 ** -27, 1.0000001e5, -3e5, 1e22, 1e300,
                  np.inf, -np.inf, np.nan])
    s, c = helper(x)
    np.testing.assert_array_equal(s, np.sin(x))
    np.testing.assert_array_equal(c, np.cos(x))
    assert np.signbit(s[1]) and not np.signbit(s[0])          # sin(-0) = -0


def test_every_block_width_gives_the_same_values_lane_by_lane(helper):
    """A call takes 1 to n angles; ones outside the range sit among ordinary ones. Each
    lane's result is the one it gets alone (the vector loop and its remainder agree,
    and the C library's values land only in their own lanes)."""
    rng = np.random.default_rng(3)
    x = rng.uniform(-4, 4, 97)
    x[[3, 10, 11, 40, 77]] = [0.0, -0.0, 1e22, np.nan, -np.inf]
    alone_s, alone_c = helper(x, width=1)
    for width in range(1, 12):
        s, c = helper(x, width=width)
        np.testing.assert_array_equal(s, alone_s)
        np.testing.assert_array_equal(c, alone_c)
    special = np.isin(np.arange(x.size), [3, 10, 11, 40, 77])
    np.testing.assert_array_equal(alone_s[special], np.sin(x[special]))
    np.testing.assert_array_equal(alone_c[special], np.cos(x[special]))


def test_the_edges_of_its_range_agree_with_the_exact_values(helper):
    x = np.array([2.0 ** -26, -2.0 ** -26, 1e5, -1e5, np.nextafter(1e5, 0), np.pi / 4,
                  np.nextafter(np.pi / 4, 4), 3 * np.pi / 4, np.pi, 2 * np.pi])
    s, c = helper(x)
    exact_s, exact_c = _mpmath_exact(x)
    assert _ulps_mp(s, exact_s).max() <= 1.0
    assert _ulps_mp(c, exact_c).max() <= 1.0


def test_its_coefficients_are_the_fits_of_tools_sincos_coefficients():
    """Every coefficient of P and Q in the template is the double of the fit the tool
    makes (no hand-copied digits)."""
    import importlib.util
    from pathlib import Path
    path = Path(__file__).resolve().parents[2] / "tools" / "sincos_coefficients.py"
    spec = importlib.util.spec_from_file_location("_sincos_coefficients", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    text = sincos_helper_source()
    for values, error in module.coefficients().values():
        assert error < 1e-16
        for value in values:
            assert repr(value) in text, value
