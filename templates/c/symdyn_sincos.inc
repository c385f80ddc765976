/*
 * The sine and cosine of a joint angle. symdyn_sincos is inline straight-line code,
 * so the compiler interleaves it with the dynamics around it. It is within 1 ulp of
 * the exact values (0.86 ulp at most on 8 million angles, tests/codegen/
 * test_sincos_helper.py) and gives way to the C library for |x| > 1e5, |x| < 2^-26,
 * infinities and NaN. Compile with -DSYMDYN_LIBM_SINCOS to use the C library's sincos
 * (or sin and cos) throughout, or define SYMDYN_SINCOS(x, s, c) yourself. Under
 * -ffast-math, which would reassociate the compensated steps below, the C library's
 * is used.
 *
 * x = k pi/2 + r with |r| <= pi/4: pi/2 is split into three parts, the first two of
 * 33 significant bits, so k times each is exact for |k| < 2^20 and r is carried as
 * hi + lo; sin r = r + r^3 P(r^2) and cos r = 1 - r^2/2 + r^4 Q(r^2), with P and Q
 * of degree 5 fitted by tools/sincos_coefficients.py (Chebyshev fits, errors under
 * 0.1 ulp of the result); the quadrant of k swaps and negates.
 */
static inline void symdyn_sincos(double x, double *s, double *c)
{
    if (!(fabs(x) >= 1.4901161193847656e-08 && fabs(x) <= 1.0e5)) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    const double y = x * 0.63661977236758134;
    const long long k = (long long)(y + copysign(0.5, y));
    const double kd = (double)k;
    const double t = x - kd * 1.5707963267341256;
    const double w = kd * 6.077100506303966e-11;
    const double hi = t - w;
    const double lo = ((t - hi) - w) - kd * 2.0222662487959506e-21;
    const double z = hi * hi;
    const double ps = z * (-0.16666666666666666 + z * (0.008333333333330948
        + z * (-0.00019841269836756774 + z * (2.7557316101617874e-06
        + z * (-2.505113165023518e-08 + z * 1.5918115263265974e-10)))));
    const double sine = hi + (hi * ps + lo * (1.0 - 0.5 * z));
    const double half = 0.5 * z;
    const double lead = 1.0 - half;
    const double pc = z * z * (0.041666666666666664 + z * (-0.0013888888888887398
        + z * (2.480158729876456e-05 + z * (-2.7557317271145144e-07
        + z * (2.087614614655861e-09 + z * -1.1382623647474604e-11)))));
    const double cosine = lead + (((1.0 - lead) - half) + (pc - hi * lo));
    const double sk = (k & 1) ? cosine : sine, ck = (k & 1) ? sine : cosine;
    *s = (k & 2) ? -sk : sk;
    *c = ((k + 1) & 2) ? -ck : ck;
}
