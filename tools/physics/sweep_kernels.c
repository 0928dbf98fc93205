/* sweep_kernels.c - the loops of the peaks' search that run over every
 * order or every sample (internal to tools/physics/sweep*.c, declared in
 * sweep_shared.h): in SWEEP_LANES lanes, and where the processor has AVX
 * (sweep_fft.avx) in its four, compiled for AVX alone: every operation
 * rounds alike and every sum is grouped alike, so both give the same
 * bits (tests/test_sweep_lanes.c). */
#include "sweep_shared.h"
#include "sweep_lanes.h"

#include <math.h>
#include <string.h>
#if SWEEP_AVX
#include <immintrin.h>
#endif

/* The sums of |z|, q^2 |z|, q^3 |z| and q^5 |z| (|z| as |Re| + |Im|, a
 * bound) over the orders of a series: bounds of |v| and its derivatives;
 * each place k mod 4 summed apart, then (0 + 1) + (2 + 3) (the AVX path's
 * grouping: the same bits). */
#if SWEEP_AVX
SWEEP_AVX_ATTR static sweep_norms norms_avx(const sweep_fft *f, const sweep_series *z, int n_orders)
{
    const __m256d sgn = _mm256_set1_pd(-0.0);
    __m256d a0 = _mm256_setzero_pd(), a2 = a0, a3 = a0, a5 = a0;
    double t0[4], t2[4], t3[4], t5[4];
    sweep_norms nm;
    int k;
    for (k = 0; k < n_orders; k += 4) {
        __m256d a = _mm256_add_pd(_mm256_andnot_pd(sgn, _mm256_loadu_pd(z->re + k)),
                                  _mm256_andnot_pd(sgn, _mm256_loadu_pd(z->im + k)));
        __m256d t = _mm256_mul_pd(_mm256_loadu_pd(f->q2 + k), a);
        a0 = _mm256_add_pd(a0, a);
        a2 = _mm256_add_pd(a2, t);
        a3 = _mm256_add_pd(a3, _mm256_mul_pd(_mm256_loadu_pd(f->q1 + k), t));
        a5 = _mm256_add_pd(a5, _mm256_mul_pd(_mm256_loadu_pd(f->q3 + k), t));
    }
    _mm256_storeu_pd(t0, a0);
    _mm256_storeu_pd(t2, a2);
    _mm256_storeu_pd(t3, a3);
    _mm256_storeu_pd(t5, a5);
    nm.a0 = (t0[0] + t0[1]) + (t0[2] + t0[3]);
    nm.a2 = (t2[0] + t2[1]) + (t2[2] + t2[3]);
    nm.a3 = (t3[0] + t3[1]) + (t3[2] + t3[3]);
    nm.a5 = (t5[0] + t5[1]) + (t5[2] + t5[3]);
    return nm;
}
#endif

sweep_norms sweep_k_norms(const sweep_fft *f, const sweep_series *z, int n_orders)
{
    sweep_norms nm;
    double a0[4] = {0.0, 0.0, 0.0, 0.0}, a2[4] = {0.0, 0.0, 0.0, 0.0};
    double a3[4] = {0.0, 0.0, 0.0, 0.0}, a5[4] = {0.0, 0.0, 0.0, 0.0};
    int k0, l;
#if SWEEP_AVX
    if (f->avx) {
        return norms_avx(f, z, n_orders);
    }
#endif
    for (k0 = 0; k0 < n_orders; k0 += 4) { /* the zeros after the last order (SWEEP_PAD) */
        for (l = 0; l < 4; ++l) {
            const int k = k0 + l;
            double a = fabs(z->re[k]) + fabs(z->im[k]), t = f->q2[k] * a;
            a0[l] += a;
            a2[l] += t;
            a3[l] += f->q1[k] * t;
            a5[l] += f->q3[k] * t;
        }
    }
    nm.a0 = (a0[0] + a0[1]) + (a0[2] + a0[3]);
    nm.a2 = (a2[0] + a2[1]) + (a2[2] + a2[3]);
    nm.a3 = (a3[0] + a3[1]) + (a3[2] + a3[3]);
    nm.a5 = (a5[0] + a5[1]) + (a5[2] + a5[3]);
    return nm;
}

/* the sums of lane group g of series_sums: orders k + g SWEEP_LANES .. */
#define SERIES_GROUP(g)                                               \
    do {                                                              \
        const int kg = k + (g) * SWEEP_LANES;                         \
        sweep_lane zr, zi, q1, q2, tr, ti, u, w, t;                   \
        LANE_LOAD(zr, z->re + kg);                                    \
        LANE_LOAD(zi, z->im + kg);                                    \
        LANE_LOAD(q1, f->q1 + kg);                                    \
        LANE_LOAD(q2, f->q2 + kg);                                    \
        tr = zr * c[g] - zi * s[g];                                   \
        ti = zr * s[g] + zi * c[g];                                   \
        u = q1 * tr;                                                  \
        w = q2 * ti;                                                  \
        v[0][g] = v[0][g] + ti;                                       \
        v[1][g] = v[1][g] + u;                                        \
        v[2][g] = v[2][g] + w;                                        \
        v[3][g] = v[3][g] + q2 * u;                                   \
        v[4][g] = v[4][g] + q2 * w;                                   \
        t = c[g] * cs - s[g] * ss;                                    \
        s[g] = s[g] * cs + c[g] * ss;                                 \
        c[g] = t;                                                     \
    } while (0)

#define N_GROUP (4 / SWEEP_LANES)

/* the five sums of the series at the powers p[j] = e^{i (j + 1) th / 2},
 * into sum[m][j]: the sum of the orders k = j mod 4 */
static void series_sums(const sweep_fft *f, const sweep_series *z, int n_orders, double p[4][2],
                        double sum[5][4])
{
    sweep_lane c[N_GROUP], s[N_GROUP], cs, ss, v[5][N_GROUP];
    int k, g, j, m;
    for (g = 0; g < N_GROUP; ++g) {
        double cg[SWEEP_LANES], sg[SWEEP_LANES];
        for (j = 0; j < SWEEP_LANES; ++j) {
            cg[j] = p[g * SWEEP_LANES + j][0];
            sg[j] = p[g * SWEEP_LANES + j][1];
        }
        LANE_LOAD(c[g], cg);
        LANE_LOAD(s[g], sg);
    }
    cs = c[0] - c[0] + p[3][0]; /* the step e^{2 i th} in every lane */
    ss = s[0] - s[0] + p[3][1];
    for (m = 0; m < 5; ++m) {
        for (g = 0; g < N_GROUP; ++g) {
            v[m][g] = cs - cs;
        }
    }
    for (k = 0; k < n_orders; k += 4) {
        SERIES_GROUP(0);
#if SWEEP_LANES == 2
        SERIES_GROUP(1);
#else
        SERIES_GROUP(1);
        SERIES_GROUP(2);
        SERIES_GROUP(3);
#endif
    }
    for (m = 0; m < 5; ++m) {
        for (g = 0; g < N_GROUP; ++g) {
            LANE_STORE(&sum[m][g * SWEEP_LANES], v[m][g]);
        }
    }
}

#if SWEEP_AVX
/* series_sums with the four places in one AVX register */
SWEEP_AVX_ATTR static void series_sums_avx(const sweep_fft *f, const sweep_series *z, int n_orders,
                                           double p[4][2], double out[5])
{
    sweep_lane4 c, s, cs, ss, v0, v1, v2, v3, v4;
    double cg[4], sg[4];
    int k, j;
    for (j = 0; j < 4; ++j) {
        cg[j] = p[j][0];
        sg[j] = p[j][1];
    }
    LANE_LOAD(c, cg);
    LANE_LOAD(s, sg);
    cs = c - c + p[3][0];
    ss = s - s + p[3][1];
    v0 = v1 = v2 = v3 = v4 = cs - cs;
    for (k = 0; k < n_orders; k += 4) {
        sweep_lane4 zr, zi, q1, q2, tr, ti, u, w, t;
        LANE_LOAD(zr, z->re + k);
        LANE_LOAD(zi, z->im + k);
        LANE_LOAD(q1, f->q1 + k);
        LANE_LOAD(q2, f->q2 + k);
        tr = zr * c - zi * s;
        ti = zr * s + zi * c;
        u = q1 * tr;
        w = q2 * ti;
        v0 = v0 + ti;
        v1 = v1 + u;
        v2 = v2 + w;
        v3 = v3 + q2 * u;
        v4 = v4 + q2 * w;
        t = c * cs - s * ss;
        s = s * cs + c * ss;
        c = t;
    }
    /* (0 + 1) + (2 + 3) of each in the registers: hadd forms the pairs,
     * the halves' sum the rest (the same additions as the generic path's) */
    {
        __m256d h01 = _mm256_hadd_pd(v0, v1), h23 = _mm256_hadd_pd(v2, v3);
        __m256d h44 = _mm256_hadd_pd(v4, v4);
        __m128d ra = _mm_add_pd(_mm256_castpd256_pd128(h01), _mm256_extractf128_pd(h01, 1));
        __m128d rb = _mm_add_pd(_mm256_castpd256_pd128(h23), _mm256_extractf128_pd(h23, 1));
        __m128d rc = _mm_add_pd(_mm256_castpd256_pd128(h44), _mm256_extractf128_pd(h44, 1));
        _mm_storeu_pd(out, ra);
        _mm_storeu_pd(out + 2, rb);
        out[4] = _mm_cvtsd_f64(rc);
    }
}
#endif

void sweep_k_series_sums(const sweep_fft *f, const sweep_series *z, int n_orders, double p[4][2],
                         double out[5])
{
    double sum[5][4];
    int m;
#if SWEEP_AVX
    if (f->avx) {
        series_sums_avx(f, z, n_orders, p, out);
        return;
    }
#endif
    series_sums(f, z, n_orders, p, sum);
    for (m = 0; m < 5; ++m) {
        out[m] = (sum[m][0] + sum[m][1]) + (sum[m][2] + sum[m][3]);
    }
}

#if SWEEP_AVX
/* block_extremes in AVX registers: the same extremes (max and min are
 * exact, m > x ? m : x is vmaxpd's rule as maxsd's) */
SWEEP_AVX_ATTR static void block_extremes_avx(const double *x, double *bmax, double *bmin)
{
    int b, i;
    for (b = 0; b < NS / SWEEP_BLOCK; ++b) {
        const double *xb = x + b * SWEEP_BLOCK;
        __m256d mx = _mm256_loadu_pd(xb), mn = mx;
        __m128d h, l;
        for (i = 4; i < SWEEP_BLOCK; i += 4) {
            __m256d v = _mm256_loadu_pd(xb + i);
            mx = _mm256_max_pd(mx, v);
            mn = _mm256_min_pd(mn, v);
        }
        h = _mm256_extractf128_pd(mx, 1);
        l = _mm256_castpd256_pd128(mx);
        l = _mm_max_pd(l, h);
        bmax[b] = _mm_cvtsd_f64(_mm_max_sd(l, _mm_unpackhi_pd(l, l)));
        h = _mm256_extractf128_pd(mn, 1);
        l = _mm256_castpd256_pd128(mn);
        l = _mm_min_pd(l, h);
        bmin[b] = _mm_cvtsd_f64(_mm_min_sd(l, _mm_unpackhi_pd(l, l)));
    }
}
#endif

/* The largest and the smallest sample of each block, without branches, in
 * four independent lanes (no lane waits for another; m = m > x ? m : x is
 * one maxsd with x from memory). */
static void block_extremes(const double *x, double *bmax, double *bmin)
{
    int b, i;
    for (b = 0; b < NS / SWEEP_BLOCK; ++b) {
        const double *xb = x + b * SWEEP_BLOCK;
        double mx0 = xb[0], mx1 = xb[1], mx2 = xb[2], mx3 = xb[3];
        double mn0 = xb[0], mn1 = xb[1], mn2 = xb[2], mn3 = xb[3];
        for (i = 4; i < SWEEP_BLOCK; i += 4) {
            mx0 = mx0 > xb[i] ? mx0 : xb[i];
            mx1 = mx1 > xb[i + 1] ? mx1 : xb[i + 1];
            mx2 = mx2 > xb[i + 2] ? mx2 : xb[i + 2];
            mx3 = mx3 > xb[i + 3] ? mx3 : xb[i + 3];
            mn0 = mn0 < xb[i] ? mn0 : xb[i];
            mn1 = mn1 < xb[i + 1] ? mn1 : xb[i + 1];
            mn2 = mn2 < xb[i + 2] ? mn2 : xb[i + 2];
            mn3 = mn3 < xb[i + 3] ? mn3 : xb[i + 3];
        }
        mx0 = mx1 > mx0 ? mx1 : mx0;
        mx2 = mx3 > mx2 ? mx3 : mx2;
        mn0 = mn1 < mn0 ? mn1 : mn0;
        mn2 = mn3 < mn2 ? mn3 : mn2;
        bmax[b] = mx2 > mx0 ? mx2 : mx0;
        bmin[b] = mn2 < mn0 ? mn2 : mn0;
    }
}

/* the first place of the value v among the n of a (n a multiple of 4; -1:
 * none, a NAN), by AVX's comparisons */
#if SWEEP_AVX
SWEEP_AVX_ATTR static int first_equal_avx(const double *a, int n, double v)
{
    const __m256d vv = _mm256_set1_pd(v);
    int i;
    for (i = 0; i < n; i += 4) {
        int m = _mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(a + i), vv, _CMP_EQ_OQ));
        if (m != 0) {
            return i + __builtin_ctz((unsigned)m);
        }
    }
    return -1;
}

/* the largest (sign 1) or smallest (-1) of the n values of a (n a multiple of 4) */
SWEEP_AVX_ATTR static double extreme_avx(const double *a, int n, double sign)
{
    __m256d m = _mm256_loadu_pd(a);
    __m128d l;
    double t[2];
    int i;
    for (i = 4; i < n; i += 4) {
        __m256d v = _mm256_loadu_pd(a + i);
        m = sign > 0.0 ? _mm256_max_pd(m, v) : _mm256_min_pd(m, v);
    }
    l = sign > 0.0 ? _mm_max_pd(_mm256_castpd256_pd128(m), _mm256_extractf128_pd(m, 1))
                   : _mm_min_pd(_mm256_castpd256_pd128(m), _mm256_extractf128_pd(m, 1));
    _mm_storeu_pd(t, l);
    return sign > 0.0 ? (t[1] > t[0] ? t[1] : t[0]) : (t[1] < t[0] ? t[1] : t[0]);
}
#endif

void sweep_k_extremes(const sweep_fft *f, const double *x, double *bmax, double *bmin, int *imax,
                      int *imin)
{
    int b, ia = 0, ib = 0;
    double xmax, xmin;
#if SWEEP_AVX
    if (f->avx) {
        int ja, jb;
        block_extremes_avx(x, bmax, bmin);
        /* the first block holding the extreme, then its first sample of it
         * (the generic loops' places); a NAN: those loops */
        xmax = extreme_avx(bmax, NS / SWEEP_BLOCK, 1.0);
        xmin = extreme_avx(bmin, NS / SWEEP_BLOCK, -1.0);
        ja = first_equal_avx(bmax, NS / SWEEP_BLOCK, xmax);
        jb = first_equal_avx(bmin, NS / SWEEP_BLOCK, xmin);
        if (ja >= 0 && jb >= 0) {
            ia = first_equal_avx(x + ja * SWEEP_BLOCK, SWEEP_BLOCK, xmax);
            ib = first_equal_avx(x + jb * SWEEP_BLOCK, SWEEP_BLOCK, xmin);
            if (ia >= 0 && ib >= 0) {
                *imax = ja * SWEEP_BLOCK + ia;
                *imin = jb * SWEEP_BLOCK + ib;
                return;
            }
        }
        ia = ib = 0;
    } else {
        block_extremes(x, bmax, bmin);
    }
#else
    (void)f;
    block_extremes(x, bmax, bmin);
#endif
    for (b = 1; b < NS / SWEEP_BLOCK; ++b) {
        ia = bmax[b] > bmax[ia] ? b : ia;
        ib = bmin[b] < bmin[ib] ? b : ib;
    }
    xmax = bmax[ia];
    xmin = bmin[ib];
    for (ia *= SWEEP_BLOCK; ia < NS - 1 && x[ia] != xmax; ++ia) {
    }
    for (ib *= SWEEP_BLOCK; ib < NS - 1 && x[ib] != xmin; ++ib) {
    }
    *imax = ia;
    *imin = ib;
}

#if SWEEP_AVX
SWEEP_AVX_ATTR static void diff_avx(const double *a, const double *b, double *out, int n)
{
    int i;
    for (i = 0; i < n; i += 4) {
        _mm256_storeu_pd(out + i, _mm256_sub_pd(_mm256_loadu_pd(a + i), _mm256_loadu_pd(b + i)));
    }
}
#endif

/* out = a - b, sample by sample */
void sweep_k_diff(const sweep_fft *f, const double *a, const double *b, double *out)
{
    sweep_k_sub(f, a, b, out, NS);
}

void sweep_k_sub(const sweep_fft *f, const double *a, const double *b, double *out, int n)
{
    int i;
#if SWEEP_AVX
    if (f->avx) {
        diff_avx(a, b, out, n);
        return;
    }
#else
    (void)f;
#endif
    for (i = 0; i < n; i += SWEEP_LANES) {
        sweep_lane x, y;
        LANE_LOAD(x, a + i);
        LANE_LOAD(y, b + i);
        x = x - y;
        LANE_STORE(out + i, x);
    }
}

/* the samples i of the block at xb (SWEEP_BLOCK of them) with
 * sign * xb[i] > thr (multiplying by sign = +-1 is exact): bit i */
#if SWEEP_AVX
SWEEP_AVX_ATTR static unsigned above_avx(const double *xb, double sign, double thr)
{
    const __m256d sv = _mm256_set1_pd(sign), tv = _mm256_set1_pd(thr);
    unsigned m = 0u;
    int i;
    for (i = 0; i < SWEEP_BLOCK; i += 4) {
        __m256d v = _mm256_mul_pd(sv, _mm256_loadu_pd(xb + i));
        m |= (unsigned)_mm256_movemask_pd(_mm256_cmp_pd(v, tv, _CMP_GT_OQ)) << i;
    }
    return m;
}
#endif

unsigned sweep_k_above(const sweep_fft *f, const double *xb, double sign, double thr)
{
    unsigned m = 0u;
    int i;
#if SWEEP_AVX
    if (f->avx) {
        return above_avx(xb, sign, thr);
    }
#else
    (void)f;
#endif
    for (i = 0; i < SWEEP_BLOCK; ++i) {
        m |= (sign * xb[i] > thr ? 1u : 0u) << i;
    }
    return m;
}
