/*
 * The sines and cosines of a function's joint angles, all in one call:
 * symdyn_sincos_n(n, x, s, c) sets s[i] = sin x[i] and c[i] = cos x[i] for i < n.
 * It is inline straight-line code over the n angles, with no branch in the first
 * loop, so an optimising compiler computes several angles per instruction (gcc -O3:
 * two with SSE2, four with AVX2) and interleaves them with the dynamics around
 * them. It is within 1 ulp of the exact values (0.88 ulp at most on 8 million
 * angles, tests/codegen/test_sincos_helper.py); the second loop gives the angles
 * with |x| > 1e5, |x| < 2^-26, infinities and NaN to the C library. Compile with
 * -DSYMDYN_LIBM_SINCOS to use the C library's sincos (or sin and cos) throughout,
 * or define SYMDYN_SINCOS_N(n, x, s, c) yourself. Under -ffast-math, which would
 * reassociate the compensated steps below, the C library's is used.
 *
 * x = k pi/2 + r with |r| <= pi/4: k is y = x 2/pi rounded to the nearest integer
 * by adding and subtracting 1.5 * 2^52, whose low bits are then k's; pi/2 is split
 * into three parts, the first two of 33 significant bits, so k times each is exact
 * for |k| < 2^20 and r is carried as hi + lo; sin r = r + r^3 P(r^2) and
 * cos r = 1 - r^2/2 + r^4 Q(r^2), with P and Q of degree 5 fitted by
 * tools/sincos_coefficients.py (Chebyshev fits, errors under 0.1 ulp of the
 * result); bit 0 of k swaps sine and cosine and bits 1 of k and of k + 1 flip
 * their signs, by masks on the doubles' bits.
 */
static inline void symdyn_sincos_n(int n, const double *x, double *s, double *c)
{
    int i;
    for (i = 0; i < n; ++i) {
        union { double d; unsigned long long u; } shifted, sine, cosine, out_s, out_c;
        const double xi = x[i];
        shifted.d = xi * 0.63661977236758134 + 6755399441055744.0;
        const unsigned long long k = shifted.u;
        const double kd = shifted.d - 6755399441055744.0;
        const double t = xi - kd * 1.5707963267341256;
        const double w = kd * 6.077100506303966e-11;
        const double hi = t - w;
        const double lo = ((t - hi) - w) - kd * 2.0222662487959506e-21;
        const double z = hi * hi;
        const double ps = z * (-0.16666666666666666 + z * (0.008333333333330948
            + z * (-0.00019841269836756774 + z * (2.7557316101617874e-06
            + z * (-2.505113165023518e-08 + z * 1.5918115263265974e-10)))));
        sine.d = hi + (hi * ps + lo * (1.0 - 0.5 * z));
        const double half = 0.5 * z;
        const double lead = 1.0 - half;
        const double pc = z * z * (0.041666666666666664 + z * (-0.0013888888888887398
            + z * (2.480158729876456e-05 + z * (-2.7557317271145144e-07
            + z * (2.087614614655861e-09 + z * -1.1382623647474604e-11)))));
        cosine.d = lead + (((1.0 - lead) - half) + (pc - hi * lo));
        const unsigned long long swap = 0 - (k & 1);
        out_s.u = ((sine.u & ~swap) | (cosine.u & swap)) ^ ((k & 2) << 62);
        out_c.u = ((cosine.u & ~swap) | (sine.u & swap)) ^ (((k + 1) & 2) << 62);
        s[i] = out_s.d;
        c[i] = out_c.d;
    }
    for (i = 0; i < n; ++i) {
        if (!(fabs(x[i]) >= 1.4901161193847656e-08 && fabs(x[i]) <= 1.0e5)) {
            s[i] = sin(x[i]);
            c[i] = cos(x[i]);
        }
    }
}
