/* test_sweep_peaks.c - the sweep's peaks over the cycle (tools/physics/
 * sweep_peak.c, sweep_fft.c: an FFT of the order spectrum, Newton on the
 * series) and its CSV's numbers (tools/cli/cmd_sweep_fmt.c) against independent
 * references:
 *  - random spectra (engine-like and flat): the series evaluated with
 *    trigonometry at every point of a dense grid and refined by
 *    golden-section search; the FFT's samples against the series itself
 *    and against the DFT written out, pruned and not;
 *  - the reference engine's own spectra (every mass angle, twist and
 *    section torque with the ring and without, at speeds where two extremes
 *    are nearly as high) and a bare 9-mass train's under a torque: a dense
 *    grid of every order's sin and cos and golden-section search;
 *  - the numbers' text against snprintf("%.6g") and ("%.4g").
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

#include "cmd_sweep_shared.h"
#include "response.h"
#include "support_core.h"
#include "sweep.h"

/* ---- synthesis ------------------------------------------------------------ */

static unsigned long lcg(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return *s >> 33;
}

static double urand(unsigned long *s)
{
    return (double)lcg(s) / 2147483648.0;
}

static void check_spectra(int flat)
{
    sweep_fft *f = malloc(sizeof *f);
    double complex za[48], zb[48];
    unsigned long seed = flat ? 7 : 3;
    int trial, k, n = 48;
    double worst = 0.0;
    assert_non_null(f);
    sweep_fft_init(f);
    for (trial = 0; trial < 12; ++trial) {
        double fa, fb, da, db;
        for (k = 0; k < n; ++k) {
            double q = 0.5 * (k + 1);
            /* an engine-like spectrum (falling with order, the firing orders
             * of a six 3, 6, 9 strongest) or a flat one (every order alike:
             * many lobes of nearly the same height) */
            double amp = flat ? 1.0 : (fmod(q, 3.0) == 0.0 ? 5.0 : 1.0) / (q * q);
            za[k] = amp * urand(&seed) * cexp(I * 2.0 * CD_PI * urand(&seed));
            zb[k] = amp * urand(&seed) * cexp(I * 2.0 * CD_PI * urand(&seed));
        }
        sweep_peak2(f, za, zb, n, &fa, &fb);
        da = 0.5 * (sc_direct_extreme(za, n, 1.0) + sc_direct_extreme(za, n, -1.0));
        db = 0.5 * (sc_direct_extreme(zb, n, 1.0) + sc_direct_extreme(zb, n, -1.0));
        worst = fmax(worst, fmax(fabs(fa - da) / da, fabs(fb - db) / db));
    }
    printf("  %s spectra: worst relative difference fast / direct synthesis %.2e\n",
           flat ? "flat" : "engine-like", worst);
    assert_true(worst < 1e-9);
    free(f);
}

static void test_synthesis_engine_like(void **state)
{
    (void)state;
    check_spectra(0);
}

static void test_synthesis_flat(void **state)
{
    (void)state;
    check_spectra(1);
}

/* the coarse samples themselves are exactly the series at those angles */
static void test_samples_exact(void **state)
{
    sweep_fft *f = malloc(sizeof *f);
    double complex z[48];
    double v[SWEEP_N_SYNTH], worst = 0.0, scale = 0.0;
    unsigned long seed = 11;
    int k, i;
    (void)state;
    assert_non_null(f);
    sweep_fft_init(f);
    for (k = 0; k < 48; ++k) {
        z[k] = urand(&seed) * cexp(I * 2.0 * CD_PI * urand(&seed));
        scale += cabs(z[k]);
    }
    sweep_samples(f, z, 48, v);
    for (i = 0; i < SWEEP_N_SYNTH; ++i) {
        worst = fmax(worst, fabs(v[i] - sc_series(z, 48, 4.0 * CD_PI * i / SWEEP_N_SYNTH)));
    }
    assert_true(worst < 1e-12 * scale);
    free(f);
}

/* The transform (radix 4, its first stage pruned when the orders fill
 * less than a quarter of the spectrum) against the DFT written out, every
 * sample a sum of every order's sine and cosine, for numbers of orders on
 * either side of the pruning's limit (N/4) and up to the most a series
 * holds. */
static void test_fft_vs_direct_dft(void **state)
{
    static const int counts[] = {1, 2, 47, 48, 63, 64, 65, CD_RESP_MAX_ORDERS};
    sweep_fft *f = malloc(sizeof *f);
    double complex z[CD_RESP_MAX_ORDERS];
    double v[SWEEP_N_SYNTH];
    unsigned long seed = 17;
    int c, k, i;
    (void)state;
    assert_non_null(f);
    sweep_fft_init(f);
    for (c = 0; c < (int)(sizeof counts / sizeof counts[0]); ++c) {
        const int n = counts[c];
        double worst = 0.0, scale = 0.0;
        for (k = 0; k < n; ++k) {
            z[k] = (urand(&seed) - 0.5) + I * (urand(&seed) - 0.5);
            scale += cabs(z[k]);
        }
        sweep_samples(f, z, n, v);
        for (i = 0; i < SWEEP_N_SYNTH; ++i) {
            double x = 0.0;
            for (k = 0; k < n; ++k) {
                /* Im(z e^{i a}) at a = 2 pi (k + 1) i / N (th = 4 pi i / N, q = (k + 1) / 2) */
                double a = 2.0 * CD_PI * (double)((k + 1) * i) / SWEEP_N_SYNTH;
                x += creal(z[k]) * sin(a) + cimag(z[k]) * cos(a);
            }
            worst = fmax(worst, fabs(v[i] - x));
        }
        printf("  %2d orders: worst |FFT - direct DFT| %.2e of the spectrum's sum %.3g\n", n, worst,
               scale);
        assert_true(worst < 1e-13 * scale);
    }
    free(f);
}

/* ---- the engine's own spectra -------------------------------------------- */

static sweep *ruby_sweep(const cd_engine *e, double load, int misfire)
{
    return sc_sweep(e, load, misfire, 25.0);
}

#define DENSE_N 8192

/* sin and cos of q th on a dense grid over the cycle, q = 0.5 .. 24 */
typedef struct {
    double c[CD_RESP_MAX_ORDERS][DENSE_N], s[CD_RESP_MAX_ORDERS][DENSE_N];
} dense_grid;

static dense_grid *dense_new(int n_orders)
{
    dense_grid *g = malloc(sizeof *g);
    int k, i;
    assert_non_null(g);
    for (k = 0; k < n_orders; ++k) {
        for (i = 0; i < DENSE_N; ++i) {
            double a = 0.5 * (k + 1) * 4.0 * CD_PI * i / DENSE_N;
            g->c[k][i] = cos(a);
            g->s[k][i] = sin(a);
        }
    }
    return g;
}

/* sign * the series' extreme: the best point of the dense grid (every
 * order's sin and cos at every point), then golden-section search over the
 * grid cells on either side of it (Press et al., Numerical Recipes, 10.2) */
static double dense_extreme(const dense_grid *g, const double complex *z, int n, double sign)
{
    const double h = 4.0 * CD_PI / DENSE_N, gr = 0.5 * (sqrt(5.0) - 1.0);
    double best = -HUGE_VAL, a, b;
    int i, k, ib = 0, it;
    for (i = 0; i < DENSE_N; ++i) {
        double v = 0.0;
        for (k = 0; k < n; ++k) {
            v += creal(z[k]) * g->s[k][i] + cimag(z[k]) * g->c[k][i];
        }
        if (sign * v > best) {
            best = sign * v;
            ib = i;
        }
    }
    a = h * (ib - 1);
    b = h * (ib + 1);
    for (it = 0; it < 200 && b - a > 1e-14; ++it) {
        double c = b - gr * (b - a), d = a + gr * (b - a);
        if (sign * sc_series(z, n, c) > sign * sc_series(z, n, d)) {
            b = d;
        } else {
            a = c;
        }
    }
    return fmax(best, sign * sc_series(z, n, 0.5 * (a + b)));
}

static double dense_peak(const dense_grid *g, const double complex *z, int n)
{
    return 0.5 * (dense_extreme(g, z, n, 1.0) + dense_extreme(g, z, n, -1.0));
}

/* The relative difference of a sweep peak from the dense search's on the
 * phasors z; NAN peaks (absent) are skipped. */
static double peak_diff(const dense_grid *g, const double complex *z, int n, double fast)
{
    double ref;
    if (isnan(fast)) {
        return 0.0;
    }
    ref = dense_peak(g, z, n);
    return fabs(fast - ref) / ref;
}

/* Every mass angle, twist about the shaft's mean and section torque of
 * case cs at one speed against the dense search on the sweep's own phasors
 * (th: the full model's DOFs, the ring's NAN without it). */
static double check_case_peaks(const dense_grid *g, const cd_engine *e, const cd_model *m,
                               double complex th[][CD_MAX_MASS], int n, const sweep_result *res,
                               int cs)
{
    double complex z[CD_RESP_MAX_ORDERS], mean[CD_RESP_MAX_ORDERS];
    const int ring = e->damper.present ? e->damper.ring : -1; /* left out of the mean */
    double worst = 0.0, jt = 0.0;
    int i, j, k, d;
    for (d = 0; d < m->n; ++d) {
        jt += m->mass_of_dof[d] == ring ? 0.0 : m->j_kgm2[d];
    }
    for (k = 0; k < n; ++k) {
        mean[k] = 0.0;
        for (d = 0; d < m->n; ++d) {
            if (m->mass_of_dof[d] != ring) {
                mean[k] += m->j_kgm2[d] * th[k][d] / jt;
            }
        }
    }
    for (i = 0; i < e->n_mass; ++i) {
        d = m->dof_of_mass[i];
        for (k = 0; k < n; ++k) {
            z[k] = th[k][d];
        }
        worst = fmax(worst, peak_diff(g, z, n, res->angle_amp_rad[cs][i]));
        for (k = 0; k < n; ++k) {
            z[k] = th[k][d] - mean[k];
        }
        worst = fmax(worst, peak_diff(g, z, n, res->twist_amp_rad[cs][i]));
    }
    for (j = 0; j < e->n_conn; ++j) {
        const cd_conn *c = &e->conn[j];
        if (c->kind == CD_CONN_VISCOUS) {
            continue;
        }
        for (k = 0; k < n; ++k) {
            z[k] = th[k][m->dof_of_mass[c->a]] - th[k][m->dof_of_mass[c->b]];
        }
        worst = fmax(worst, peak_diff(g, z, n, res->torque_amp_nm[cs][j] / c->stiffness_nm_per_rad));
    }
    return worst;
}

/* The sweep's peaks of every signal, with the ring and without, at speeds
 * where the engine's spectra have extremes of nearly equal height (where a
 * coarser or a less careful search picked the lower one), against the
 * dense search. */
static void test_peaks_engine_vs_dense(void **state)
{
    static const double rpm[] = {918.0, 1240.0, 1268.0, 1738.0, 1859.0, 2168.0};
    cd_engine *e = sc_load_engine(SC_RUBY);
    sweep *s = ruby_sweep(e, 1.0, 0);
    sweep_result *res = calloc(1, sizeof *res);
    cd_model *m = calloc(1, sizeof *m);
    double complex (*th)[CD_MAX_MASS] = calloc(CD_RESP_MAX_ORDERS, sizeof *th);
    const int n = (int)(2.0 * e->max_order);
    dense_grid *g = dense_new(n);
    cd_err err;
    double worst = 0.0;
    int i, k, d;
    (void)state;
    assert_non_null(res);
    assert_non_null(m);
    assert_non_null(th);
    for (i = 0; i < 6; ++i) {
        assert_int_equal(sweep_point(s, rpm[i], res, &err), 0);
        assert_int_equal(model_build(e, CD_RING_FREE, res->link_c_nms_per_rad, m, &err), 0);
        assert_int_equal(sweep_theta_at(s, rpm[i], res->link_c_nms_per_rad, m, th, &err), 0);
        worst = fmax(worst, check_case_peaks(g, e, m, th, n, res, 0));
        /* without the ring: the same shaft solved with the ring's link at 0
         * and the ring's phasors left out */
        assert_int_equal(sweep_theta_at(s, rpm[i], 0.0, m, th, &err), 0);
        for (k = 0; k < n; ++k) {
            for (d = 0; d < m->n; ++d) {
                if (m->mass_of_dof[d] == e->damper.ring) {
                    th[k][d] = NAN;
                }
            }
        }
        worst = fmax(worst, check_case_peaks(g, e, m, th, n, res, 1));
    }
    printf("  peaks of every signal at 6 speeds, with and without the ring, against a dense search: "
           "worst %.2e\n", worst);
    assert_true(worst < 1e-9);
    free(g);
    free(th);
    free(m);
    free(res);
    sweep_free(s);
    free(e);
}

/* The bare 9-mass train of the bench (no damper, no cylinders) shaken by
 * a torque at crank1, at speeds that include one (1061 rpm) where a
 * candidate's refinement starts from a parabola's vertex far outside its
 * sample (the series' half angle then taken for any angle), every signal
 * against the dense search. */
static void test_peaks_bare_torque_vs_dense(void **state)
{
    static const double rpm[] = {1000.0, 1061.0, 1500.0, 2550.0};
    cd_engine *e = sc_load_engine("tests/bench/ice9_mass_elastic.csv");
    sweep_result *res = calloc(1, sizeof *res);
    cd_model *m = calloc(1, sizeof *m);
    double complex (*th)[CD_MAX_MASS] = calloc(CD_RESP_MAX_ORDERS, sizeof *th);
    const int n = (int)(2.0 * e->max_order);
    dense_grid *g = dense_new(n);
    sweep_opts o;
    sweep *s;
    cd_err err;
    double worst = 0.0;
    int i;
    (void)state;
    assert_non_null(res);
    assert_non_null(m);
    assert_non_null(th);
    memset(&o, 0, sizeof o);
    o.load = 1.0;
    o.torque_mass = -1;
    for (i = 0; i < e->n_mass; ++i) {
        o.torque_mass = strcmp(e->mass[i].name, "crank1") == 0 ? i : o.torque_mass;
    }
    assert_true(o.torque_mass >= 0);
    o.torque_amp_nm = 100.0;
    o.air_degc = 25.0;
    o.engine_degc = 85.0;
    o.n_orders = n;
    s = sweep_new(e, &o, &err);
    assert_non_null(s);
    assert_int_equal(model_build(e, CD_RING_FREE, 0.0, m, &err), 0);
    for (i = 0; i < 4; ++i) {
        assert_int_equal(sweep_point(s, rpm[i], res, &err), 0);
        assert_int_equal(sweep_theta_at(s, rpm[i], 0.0, m, th, &err), 0);
        worst = fmax(worst, check_case_peaks(g, e, m, th, n, res, 0));
    }
    printf("  the bare 9-mass train with a torque at crank1, 4 speeds: every signal against a dense "
           "search: worst %.2e\n", worst);
    assert_true(worst < 1e-9);
    free(g);
    free(th);
    free(m);
    free(res);
    sweep_free(s);
    free(e);
}

/* ---- the CSV's numbers ---------------------------------------------------- */

/* sweep_fmt_g against the C library's printf on doubles of every magnitude
 * the CSV meets and beyond (1e-30 .. 1e30, both signs, some rounded to a
 * few decimals so that ties of the decimal rounding occur), precision 6 and
 * 4 (the CSV's), then every precision 1 .. 15, byte for byte. */
static void test_fmt_vs_printf(void **state)
{
    unsigned long seed = 5;
    char a[64], b[64];
    long i, bad = 0;
    (void)state;
    for (i = 0; i < 200000; ++i) {
        double m = urand(&seed), v = m * pow(10.0, (double)(lcg(&seed) % 61) - 30.0);
        int prec = i < 100000 ? ((lcg(&seed) & 1) ? 6 : 4) : 1 + (int)(lcg(&seed) % 15);
        if (lcg(&seed) % 5 == 0) {
            v = round(v * 1e4) / 1e4;
        }
        if (lcg(&seed) & 1) {
            v = -v;
        }
        sweep_fmt_g(a, v, prec);
        snprintf(b, sizeof b, "%.*g", prec, v);
        if (strcmp(a, b) != 0) {
            if (bad < 5) {
                printf("  %.17g: %s, printf %s\n", v, a, b);
            }
            ++bad;
        }
    }
    printf("  sweep_fmt_g against printf on 200000 doubles: %ld differ\n", bad);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_samples_exact),
        cmocka_unit_test(test_fft_vs_direct_dft),
        cmocka_unit_test(test_synthesis_engine_like),
        cmocka_unit_test(test_synthesis_flat),
        cmocka_unit_test(test_peaks_engine_vs_dense),
        cmocka_unit_test(test_peaks_bare_torque_vs_dense),
        cmocka_unit_test(test_fmt_vs_printf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
