/* test_core_sma.c - the SMA variable radial gap of the core in each number
 * type (tables/sod_r70_6c.ini: gap 0.1 mm martensite, 0.1667 mm
 * austenite; As 45, Af 60, Ms 42, Mf 30 degC), against the transformation
 * rules written out here from the description's numbers:
 *
 *  - start: the SMA in equilibrium on its cooling branch, fraction 0 at or
 *    below Mf, (T - Mf) / (Ms - Mf) between, 1 at or above Ms;
 *  - every step: the fraction f follows the heating branch
 *    h(T) = (T - As) / (Af - As) upwards and the cooling branch
 *    c(T) = (T - Mf) / (Ms - Mf) downwards, each held in [0, 1], and stays
 *    between them: f = min(max(f_prev, h(T)), c(T)) at the step's oil
 *    temperature (hysteresis);
 *  - the radial gap linear in the fraction: h = h_cold + f (h_hot - h_cold),
 *    the film's gap over a step being that of the fraction at its start.
 *
 * The oil is driven through the whole loop in two seconds of engine time:
 * the damper's heat capacity is cut (in memory) to 0.5 J/K, the engine
 * stopped (no film heat) and the crank nose and the air set to 75 degC,
 * then to 20 degC.  The double build ran these paths before (the CLI's
 * sim on the SOD description); float and fixed had never run them.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "crankdamp.h"
#include "support_core.h"

/* tables/sod_r70_6c.ini [sma] */
#define AS_DEGC 45.0
#define AF_DEGC 60.0
#define MS_DEGC 42.0
#define MF_DEGC 30.0
#define GAP_COLD_M 1.0e-4
#define GAP_HOT_M 1.667e-4

static double clamp01(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }

static double start_fraction(double t) { return clamp01((t - MF_DEGC) / (MS_DEGC - MF_DEGC)); }

static double gap_of(double f) { return GAP_COLD_M + f * (GAP_HOT_M - GAP_COLD_M); }

/* fraction tolerance of a build: double's rounding; float's 24 bits and
 * fixed's Q30 fraction of a temperature in its own format (one rounding of
 * the branch's product each) */
static double tol_of(cd_host_type type) { return type == CD_HOST_F64 ? 1e-12 : 2e-6; }

static cd_gen *sod_fast_gen(void)
{
    cd_engine *e = sc_load_engine(SC_SOD);
    cd_gen *g;
    assert_true(e->damper.sma.present);
    assert_true(e->damper.sma.austenite_start_degc == AS_DEGC && e->damper.sma.martensite_finish_degc == MF_DEGC);
    e->damper.heat_capacity_j_per_k = 0.5;
    g = sc_build_gen_default(e);
    free(e);
    return g;
}

/* The start fraction and gap at temperatures below Mf, between Mf and Ms,
 * and above Ms, in every build. */
static void test_start(void **state)
{
    static const double temps[] = {20.0, 30.0, 33.0, 36.0, 41.5, 42.0, 50.0, 70.0};
    cd_gen *g = sod_fast_gen();
    size_t i;
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        const cd_host_type type = sc_all_types[k];
        for (i = 0; i < sizeof temps / sizeof temps[0]; ++i) {
            cd_host_model *m = sc_create(g, type, temps[i]);
            cd_host_input in;
            cd_host_output o;
            double f;
            /* one step with the engine stopped: the oil moves by micro-kelvin */
            sc_input(g, 0.0, 0.0, &in);
            in.engine_torque_off = 1;
            in.air_temp_degc = in.engine_temp_degc = temps[i];
            cd_host_step(m, &in, &o);
            f = start_fraction(temps[i]);
            if (fabs(o.sma_fraction - f) > tol_of(type) || fabs(o.gap_radial_m - gap_of(f)) > 1e-6 * GAP_COLD_M) {
                fail_msg("%s at %g degC: fraction %.9g (want %.9g), gap %.9g m (want %.9g)",
                         cd_host_type_name(type), temps[i], o.sma_fraction, f, o.gap_radial_m, gap_of(f));
            }
            cd_host_destroy(m);
        }
    }
    free(g);
}

/* The whole loop: heating to 75 degC, cooling to 20 degC, every step's
 * fraction against the hysteresis rule on the step's oil temperature, the
 * gap against the fraction; the loop closed (0 -> 1 -> 0) and open between
 * the branches (at 50 degC the fraction is below 1 while heating and 1
 * while cooling). */
static void test_loop(void **state)
{
    cd_gen *g = sod_fast_gen();
    const long n_half = (long)lround(1.0 / g->ssm.step_s); /* 1 s each way */
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        const cd_host_type type = sc_all_types[k];
        cd_host_model *m = sc_create(g, type, 20.0);
        cd_host_input in;
        cd_host_output o;
        double f_ref = start_fraction(20.0), f_prev = f_ref, f_max = 0.0, f_heat_50 = -1.0, f_cool_50 = -1.0, t_prev = 20.0;
        double err_max = 0.0, gap_err_max = 0.0;
        unsigned flags = 0u;
        long i;
        sc_input(g, 0.0, 0.0, &in);
        in.engine_torque_off = 1;
        for (i = 0; i < 2 * n_half; ++i) {
            double t;
            in.air_temp_degc = in.engine_temp_degc = i < n_half ? 75.0 : 20.0;
            cd_host_step(m, &in, &o);
            flags |= o.flags;
            t = o.oil_temp_degc;
            f_ref = fmin(fmax(f_ref, clamp01((t - AS_DEGC) / (AF_DEGC - AS_DEGC))),
                         clamp01((t - MF_DEGC) / (MS_DEGC - MF_DEGC)));
            err_max = fmax(err_max, fabs(o.sma_fraction - f_ref));
            /* the gap is the film's over the step: the fraction at its start */
            gap_err_max = fmax(gap_err_max, fabs(o.gap_radial_m - gap_of(f_prev)));
            f_prev = o.sma_fraction;
            f_max = fmax(f_max, o.sma_fraction);
            if (i < n_half && t_prev < 50.0 && t >= 50.0) {
                f_heat_50 = o.sma_fraction;
            }
            if (i >= n_half && t_prev > 50.0 && t <= 50.0) {
                f_cool_50 = o.sma_fraction;
            }
            t_prev = t;
        }
        print_message("%s: fraction off the rule by %.3g at most, gap off the fraction by %.3g m; at 50 degC "
                      "%.4f heating, %.4f cooling; end %.3f degC, fraction %.4g\n",
                      cd_host_type_name(type), err_max, gap_err_max, f_heat_50, f_cool_50, o.oil_temp_degc,
                      o.sma_fraction);
        assert_true(err_max <= tol_of(type));
        assert_true(gap_err_max <= 1e-6 * GAP_COLD_M);
        /* the loop run through: austenite at 75, martensite back at 20 */
        assert_true(f_max >= 1.0 - tol_of(type));
        assert_true(o.oil_temp_degc < MF_DEGC);
        assert_true(o.sma_fraction <= tol_of(type));
        /* hysteresis: at 50 degC h = 1/3 heating, c = 1 cooling */
        assert_true(fabs(f_heat_50 - (50.0 - AS_DEGC) / (AF_DEGC - AS_DEGC)) < 0.01);
        assert_true(f_cool_50 >= 1.0 - tol_of(type));
        assert_true((flags & CD_FLAG_SATURATED) == 0u);
        cd_host_destroy(m);
    }
    free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_start),
        cmocka_unit_test(test_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
