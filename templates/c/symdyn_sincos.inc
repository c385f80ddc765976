/*
 * The sine and cosine of a joint angle. symdyn_sincos is inline straight-line code,
 * so the compiler interleaves it with the dynamics around it. It is within 1 ulp of
 * the exact values (0.84 ulp at most on 8 million angles, tests/codegen/
 * test_sincos_helper.py) and gives way to the C library for |x| > 1e5, |x| < 2^-26,
 * infinities and NaN. Compile with -DSYMDYN_LIBM_SINCOS to use the C library's sincos
 * (or sin and cos) throughout, or define SYMDYN_SINCOS(x, s, c) yourself. Under
 * -ffast-math, which would reassociate the compensated steps below, the C library's
 * is used.
 *
 * x = k pi/2 + r with |r| <= pi/4: pi/2 is split into three parts, the first two of
 * 33 significant bits, so k times each is exact for |k| < 2^20 and r is carried as
 * hi + lo; sin r and cos r are their Taylor series to r^17 and r^18 (the first
 * omitted terms are below 2^-62 of the result); the quadrant of k swaps and negates.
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
    const double ps = z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880
        + z * (-1.0 / 39916800 + z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0
        + z * (1.0 / 355687428096000.0))))))));
    const double sine = hi + (hi * ps + lo * (1.0 - 0.5 * z));
    const double half = 0.5 * z;
    const double lead = 1.0 - half;
    const double pc = z * z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320
        + z * (-1.0 / 3628800 + z * (1.0 / 479001600 + z * (-1.0 / 87178291200.0
        + z * (1.0 / 20922789888000.0 + z * (-1.0 / 6402373705728000.0))))))));
    const double cosine = lead + (((1.0 - lead) - half) + (pc - hi * lo));
    const double sk = (k & 1) ? cosine : sine, ck = (k & 1) ? sine : cosine;
    *s = (k & 2) ? -sk : sk;
    *c = ((k + 1) & 2) ? -ck : ck;
}
