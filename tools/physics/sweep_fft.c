/* sweep_fft.c - the samples of a series of half orders over the 720-deg
 * cycle by one inverse FFT of its order spectrum (see sweep.h; internal:
 * sweep_shared.h): radix 4, decimation in frequency, the first stage
 * pruned to the quarters of the spectrum that hold the orders. */
#include "sweep_shared.h"
#include "sweep_lanes.h"

#include <math.h>

/* The transform is radix 4 throughout: NS a power of 4 (a negative array
 * size stops the compilation otherwise). */
typedef char sweep_ns_power_of_4[(NS & (NS - 1)) == 0 && (NS & 0x55555555) != 0 ? 1 : -1];

void sweep_fft_init(sweep_fft *f)
{
    int i, len, off = 0, digits = 0;
    while ((1 << (2 * digits)) < NS) {
        ++digits;
    }
    /* output place p holds sample n = pos[p], the base-4 digits of p
     * reversed (and the reversal is its own inverse) */
    for (i = 0; i < NS; ++i) {
        int r = 0, b, x = i;
        for (b = 0; b < digits; ++b) {
            r = 4 * r + (x & 3);
            x >>= 2;
        }
        f->pos[i] = r;
    }
    /* the twiddles W_len^{k r} = e^{+2 pi i k r / len}, r = 1, 2, 3, of
     * the stage of length len at off + (r - 1) len / 4 + k: computed once */
    for (len = NS; len >= 16; len >>= 2) {
        const int q = len / 4;
        for (i = 0; i < q; ++i) {
            int r;
            for (r = 1; r <= 3; ++r) {
                double a = 2.0 * CD_PI * (double)(i * r) / (double)len;
                f->tw_re[off + (r - 1) * q + i] = cos(a);
                f->tw_im[off + (r - 1) * q + i] = sin(a);
            }
        }
        off += 3 * q;
    }
#if SWEEP_AVX
    f->avx = __builtin_cpu_supports("avx") ? 1 : 0;
#else
    f->avx = 0;
#endif
    for (i = 0; i < NS; ++i) {
        f->hc[i] = cos(2.0 * CD_PI * (double)i / (double)NS);
        f->hs[i] = sin(2.0 * CD_PI * (double)i / (double)NS);
    }
    for (i = 0; i < CD_RESP_MAX_ORDERS + SWEEP_PAD; ++i) {
        double q = i < CD_RESP_MAX_ORDERS ? 0.5 * (double)(i + 1) : 0.0;
        f->q1[i] = q;
        f->q2[i] = q * q;
        f->q3[i] = q * q * q;
    }
}

void sweep_series_set(sweep_series *z, const double complex *c, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        z->re[k] = creal(c[k]);
        z->im[k] = cimag(c[k]);
    }
    sweep_series_pad(z, n);
}

void sweep_series_pad(sweep_series *z, int n)
{
    int k;
    for (k = n; k < n + SWEEP_PAD; ++k) {
        z->re[k] = 0.0;
        z->im[k] = 0.0;
    }
}

/* y times the twiddles at wr, wi (SWEEP_LANES of them), into re[i], im[i]
 * (lane values yr, yi; tr, ti, w_r, w_i scratch of the caller) */
#define TWIDDLE_STORE(i, yr, yi, wr, wi)              \
    do {                                              \
        LANE_LOAD(w_r, wr);                           \
        LANE_LOAD(w_i, wi);                           \
        tr = (yr) * w_r - (yi) * w_i;                 \
        ti = (yr) * w_i + (yi) * w_r;                 \
        LANE_STORE(re + (i), tr);                     \
        LANE_STORE(im + (i), ti);                     \
    } while (0)

/* The last stage (length 4, twiddles 1): additions only. */
static void stage4(double *restrict re, double *restrict im)
{
    int b0;
    for (b0 = 0; b0 < NS; b0 += 4) {
        double s0r = re[b0] + re[b0 + 2], s0i = im[b0] + im[b0 + 2];
        double d0r = re[b0] - re[b0 + 2], d0i = im[b0] - im[b0 + 2];
        double s1r = re[b0 + 1] + re[b0 + 3], s1i = im[b0 + 1] + im[b0 + 3];
        double d1r = re[b0 + 1] - re[b0 + 3], d1i = im[b0 + 1] - im[b0 + 3];
        re[b0] = s0r + s1r;
        im[b0] = s0i + s1i;
        re[b0 + 1] = d0r - d1i;
        im[b0 + 1] = d0i + d1r;
        re[b0 + 2] = s0r - s1r;
        im[b0 + 2] = s0i - s1i;
        re[b0 + 3] = d0r + d1i;
        im[b0 + 3] = d0i - d1r;
    }
}

#if SWEEP_AVX
#include <immintrin.h>

/* the 4 x 4 doubles a[0..3] transposed (row j: lane j of each) */
#define TRANSPOSE4(a)                                                        \
    do {                                                                     \
        __m256d t0_ = _mm256_unpacklo_pd((a)[0], (a)[1]);                    \
        __m256d t1_ = _mm256_unpackhi_pd((a)[0], (a)[1]);                    \
        __m256d t2_ = _mm256_unpacklo_pd((a)[2], (a)[3]);                    \
        __m256d t3_ = _mm256_unpackhi_pd((a)[2], (a)[3]);                    \
        (a)[0] = _mm256_permute2f128_pd(t0_, t2_, 0x20);                     \
        (a)[1] = _mm256_permute2f128_pd(t1_, t3_, 0x20);                     \
        (a)[2] = _mm256_permute2f128_pd(t0_, t2_, 0x31);                     \
        (a)[3] = _mm256_permute2f128_pd(t1_, t3_, 0x31);                     \
    } while (0)

/* stage4 on four blocks at once: their elements transposed into lanes
 * (lane b: block b), the same additions lane by lane, transposed back */
SWEEP_AVX_ATTR static void stage4_avx(double *restrict re, double *restrict im)
{
    int b0, j;
    for (b0 = 0; b0 < NS; b0 += 16) {
        __m256d r[4], m[4], s0r, s0i, d0r, d0i, s1r, s1i, d1r, d1i;
        for (j = 0; j < 4; ++j) {
            r[j] = _mm256_loadu_pd(re + b0 + 4 * j);
            m[j] = _mm256_loadu_pd(im + b0 + 4 * j);
        }
        TRANSPOSE4(r);
        TRANSPOSE4(m);
        s0r = _mm256_add_pd(r[0], r[2]);
        s0i = _mm256_add_pd(m[0], m[2]);
        d0r = _mm256_sub_pd(r[0], r[2]);
        d0i = _mm256_sub_pd(m[0], m[2]);
        s1r = _mm256_add_pd(r[1], r[3]);
        s1i = _mm256_add_pd(m[1], m[3]);
        d1r = _mm256_sub_pd(r[1], r[3]);
        d1i = _mm256_sub_pd(m[1], m[3]);
        r[0] = _mm256_add_pd(s0r, s1r);
        m[0] = _mm256_add_pd(s0i, s1i);
        r[1] = _mm256_sub_pd(d0r, d1i);
        m[1] = _mm256_add_pd(d0i, d1r);
        r[2] = _mm256_sub_pd(s0r, s1r);
        m[2] = _mm256_sub_pd(s0i, s1i);
        r[3] = _mm256_add_pd(d0r, d1i);
        m[3] = _mm256_sub_pd(d0i, d1r);
        TRANSPOSE4(r);
        TRANSPOSE4(m);
        for (j = 0; j < 4; ++j) {
            _mm256_storeu_pd(re + b0 + 4 * j, r[j]);
            _mm256_storeu_pd(im + b0 + 4 * j, m[j]);
        }
    }
}
#endif

/* the stages in SWEEP_LANES lanes, and in the four of AVX where the
 * compiler can target it (sweep_lanes.h) */
#define FFT_LANE sweep_lane
#define FFT_W SWEEP_LANES
#define FFT_FN(name) name##_base
#define FFT_ATTR
#define FFT_STAGE4 stage4
#include "sweep_fft_stages.h"
#if SWEEP_AVX
#define FFT_LANE sweep_lane4
#define FFT_W 4
#define FFT_FN(name) name##_avx
#define FFT_ATTR SWEEP_AVX_ATTR
#define FFT_STAGE4 stage4_avx
#include "sweep_fft_stages.h"
#endif

#if SWEEP_AVX
/* The spectrum's bins k0 .. k0 + 3 (and NS - k0 - 3 .. NS - k0) of
 * sweep_synth2 from orders k0 .. k0 + 3, every one of them present, in AVX
 * registers: the same operations as the loop there. */
SWEEP_AVX_ATTR static void spectrum4_avx(const sweep_series *za, const sweep_series *zb, int k0,
                                         double *re, double *im)
{
    const __m256d h = _mm256_set1_pd(0.5), mh = _mm256_set1_pd(-0.5);
    __m256d ar = _mm256_mul_pd(h, _mm256_loadu_pd(za->im + k0 - 1));
    __m256d ai = _mm256_mul_pd(mh, _mm256_loadu_pd(za->re + k0 - 1));
    __m256d br = _mm256_setzero_pd(), bi = br, lo_r, lo_i, hi_r, hi_i;
    if (zb != NULL) {
        br = _mm256_mul_pd(h, _mm256_loadu_pd(zb->im + k0 - 1));
        bi = _mm256_mul_pd(mh, _mm256_loadu_pd(zb->re + k0 - 1));
    }
    lo_r = _mm256_sub_pd(ar, bi);
    lo_i = _mm256_add_pd(ai, br);
    hi_r = _mm256_add_pd(ar, bi);
    hi_i = _mm256_add_pd(_mm256_sub_pd(_mm256_setzero_pd(), ai), br);
    _mm256_storeu_pd(re + k0, lo_r);
    _mm256_storeu_pd(im + k0, lo_i);
    /* bins NS - k0 .. NS - k0 - 3 in descending order: the four reversed */
    hi_r = _mm256_permute_pd(_mm256_permute2f128_pd(hi_r, hi_r, 1), 0x5);
    hi_i = _mm256_permute_pd(_mm256_permute2f128_pd(hi_i, hi_i, 1), 0x5);
    _mm256_storeu_pd(re + NS - k0 - 3, hi_r);
    _mm256_storeu_pd(im + NS - k0 - 3, hi_i);
}
#endif

void sweep_synth2(const sweep_fft *f, const sweep_series *za, const sweep_series *zb,
                  int n_orders, double *re, double *im)
{
    const int pruned = n_orders < NS / 4, top = pruned ? NS / 4 : NS / 2;
    int k, k1 = 1;
    /* the spectrum of a real signal sum_k Im(z_k e^{i k n 2pi/N}) is
     * z_k / (2i) at +k and its conjugate at -k; b rides on the imaginary
     * part: S[k] = A + i B, S[N-k] = conj(A) + i conj(B); every bin the
     * first stage reads is written, zeros too (up to k = N/4 when pruned,
     * else all) */
    re[0] = 0.0;
    im[0] = 0.0;
#if SWEEP_AVX
    if (f->avx) {
        for (; k1 + 3 <= n_orders && k1 + 3 <= top; k1 += 4) {
            spectrum4_avx(za, zb, k1, re, im);
        }
    }
#endif
    for (k = k1; k <= top; ++k) {
        /* A = za / (2i) = (Im za - i Re za) / 2 */
        double ar = 0.0, ai = 0.0, br = 0.0, bi = 0.0;
        if (k <= n_orders) {
            ar = 0.5 * za->im[k - 1];
            ai = -0.5 * za->re[k - 1];
            if (zb != NULL) {
                br = 0.5 * zb->im[k - 1];
                bi = -0.5 * zb->re[k - 1];
            }
        }
        re[k] = ar - bi;
        im[k] = ai + br;
        re[NS - k] = ar + bi;
        im[NS - k] = -ai + br;
    }
#if SWEEP_AVX
    if (f->avx) {
        ifft4_avx(f, re, im, pruned);
        return;
    }
#endif
    ifft4_base(f, re, im, pruned);
}

void sweep_samples(const sweep_fft *f, const double complex *z, int n_orders, double *v)
{
    double re[NS], im[NS];
    sweep_series zs;
    int p;
    sweep_series_set(&zs, z, n_orders);
    sweep_synth2(f, &zs, NULL, n_orders, re, im);
    for (p = 0; p < NS; ++p) {
        v[f->pos[p]] = re[p];
    }
}
