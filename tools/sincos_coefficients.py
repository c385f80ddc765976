"""The polynomial coefficients of ``symdyn_sincos_n`` (templates/c/symdyn_sincos.inc).

With ``z = r²`` on ``[0, (π/4)²]`` (a little beyond, for the rounding of the reduced
angle), ``sin r = r + r·z·P(z)`` and ``cos r = 1 − z/2 + z²·Q(z)``; P and Q, of degree
5, are mpmath's Chebyshev fits (``mpmath.chebyfit``, 50 digits) of

    P(z) = (sin √z / √z − 1) / z,      Q(z) = (cos √z − 1 + z/2) / z²,

rounded to doubles. The fits' own errors, printed below, are a few 1e-17 of P and 1e-18
of Q, so under 0.1 ulp of the sine and cosine; the helper's measured error (at most
0.88 ulp) is checked by tests/codegen/test_sincos_helper.py, which also checks that the
coefficients in the template are these.

Usage::

    python tools/sincos_coefficients.py
"""

from __future__ import annotations

import mpmath

#: Degree of P and Q.
DEGREE = 5


def coefficients() -> dict[str, tuple[tuple[float, ...], float]]:
    """``{"P": (coefficients from z⁰ up, error), "Q": (...)}``, as doubles."""
    mpmath.mp.dps = 50
    top = (mpmath.pi / 4) ** 2 * mpmath.mpf("1.0001")

    def p(z):
        if z == 0:
            return mpmath.mpf(-1) / 6
        r = mpmath.sqrt(z)
        return (mpmath.sin(r) / r - 1) / z

    def q(z):
        if z == 0:
            return mpmath.mpf(1) / 24
        r = mpmath.sqrt(z)
        return (mpmath.cos(r) - 1 + z / 2) / z ** 2

    result = {}
    for name, function in (("P", p), ("Q", q)):
        poly, error = mpmath.chebyfit(function, [0, top], DEGREE + 1, error=True)
        result[name] = (tuple(float(c) for c in reversed(poly)), float(error))
    return result


def main() -> int:
    for name, (values, error) in coefficients().items():
        print(f"{name}: " + ", ".join(repr(v) for v in values) + f"   (fit error {error:.2e})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
