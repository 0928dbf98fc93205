/* test_sweep_lanes.c - the sweep's AVX path (tools/physics/sweep_lanes.h:
 * the FFT's stages, the series' sums and the samples' extremes in four
 * lanes) against its generic path (two lanes, or one), which the other
 * tests judge against independent references: the same bits, so that a
 * result does not depend on the processor.
 *  - random spectra of 1 .. 96 half orders, engine-like and flat: every
 *    sample of the transform and both peaks;
 *  - the reference engine at 40 speeds with the thermal fixed point, with
 *    a misfire and on the load schedule: every field of every result.
 * Where the processor has no AVX both paths are the generic one and the
 * test says so.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "support_core.h"
#include "sweep.h"
#include "sweep_shared.h"

static unsigned long lcg(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return *s >> 33;
}

static double urand(unsigned long *s)
{
    return (double)lcg(s) / 2147483648.0;
}

static void say_path(const sweep_fft *f)
{
    printf("  this processor: %s\n", f->avx ? "AVX, both paths compared"
                                            : "no AVX, the generic path twice");
}

static void test_spectra_same_bits(void **state)
{
    sweep_fft *f = malloc(sizeof *f);
    double complex za[CD_RESP_MAX_ORDERS], zb[CD_RESP_MAX_ORDERS];
    double va[SWEEP_N_SYNTH], vb[SWEEP_N_SYNTH];
    unsigned long seed = 17;
    int n, k, flat, avx, differ = 0, cases = 0;
    (void)state;
    assert_non_null(f);
    sweep_fft_init(f);
    avx = f->avx;
    say_path(f);
    for (n = 1; n < SWEEP_N_SYNTH / 2 && n <= CD_RESP_MAX_ORDERS; n += 5) {
        for (flat = 0; flat < 2; ++flat) {
            double pa[2], pb[2];
            for (k = 0; k < n; ++k) {
                double q = 0.5 * (k + 1), amp = flat ? 1.0 : (fmod(q, 3.0) == 0.0 ? 5.0 : 1.0) / (q * q);
                za[k] = amp * urand(&seed) * cexp(I * 2.0 * CD_PI * urand(&seed));
                zb[k] = amp * urand(&seed) * cexp(I * 2.0 * CD_PI * urand(&seed));
            }
            f->avx = avx;
            sweep_samples(f, za, n, va);
            sweep_peak2(f, za, zb, n, &pa[0], &pa[1]);
            f->avx = 0;
            sweep_samples(f, za, n, vb);
            sweep_peak2(f, za, zb, n, &pb[0], &pb[1]);
            differ += memcmp(va, vb, sizeof va) != 0;
            differ += memcmp(pa, pb, sizeof pa) != 0;
            ++cases;
        }
    }
    printf("  %d spectra (1 .. 96 orders): samples and peaks differing in any bit: %d\n", cases, differ);
    assert_int_equal(differ, 0);
    free(f);
}

/* every speed's result of the reference's sweep (at load, misfire) with
 * the AVX path and with the generic one, bit for bit */
static int engine_differ(const cd_engine *e, double load, int misfire)
{
    sweep *a = sc_sweep(e, load, misfire, 25.0), *b = sc_sweep(e, load, misfire, 25.0);
    sweep_result *ra = calloc(1, sizeof *ra), *rb = calloc(1, sizeof *rb);
    cd_err err;
    int i, differ = 0;
    assert_non_null(a);
    assert_non_null(b);
    assert_non_null(ra);
    assert_non_null(rb);
    b->fft.avx = 0;
    for (i = 0; i < 40; ++i) {
        double rpm = 600.0 + 43.3 * i;
        /* the same bytes everywhere, padding too, before the fields are set */
        memset(ra, 0, sizeof *ra);
        memset(rb, 0, sizeof *rb);
        assert_int_equal(sweep_point(a, rpm, ra, &err), 0);
        assert_int_equal(sweep_point(b, rpm, rb, &err), 0);
        differ += memcmp(ra, rb, sizeof *ra) != 0;
    }
    free(ra);
    free(rb);
    sweep_free(a);
    sweep_free(b);
    return differ;
}

static void test_engine_same_bits(void **state)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    int differ = engine_differ(e, 1.0, 0) + engine_differ(e, 1.0, 3) + engine_differ(e, -1.0, 0);
    (void)state;
    printf("  the reference at 3 x 40 speeds (full load, cylinder 3 misfiring, the schedule): "
           "results differing in any bit: %d\n", differ);
    assert_int_equal(differ, 0);
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spectra_same_bits),
        cmocka_unit_test(test_engine_same_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
