/* test_core_ext_envelope.c - the external torque's fixed-point envelope:
 * every torque the core accepts (|T| <= ext_torque_max_nm, any waveform,
 * its mean included) is carried by the fixed build's formats on top of
 * the engine's own excitation, and a saturation beyond it is flagged.
 *
 *  - The generator's l1 gains (tools/gen/gen_ext.c: a matrix exponential of
 *    the shaft coupled to the ring, summed with a modal bound of the tail)
 *    against the double core's own impulse response (its step: the Pade
 *    film solve, the film torque one step late), summed here over 2 s, the
 *    oil frozen at either end of the table: the generator's is not below
 *    the core's, and at most 2 % above.
 *  - The l1-extremal input: T sign(h(K - k)) of the row of each format
 *    that reaches furthest (the sign of its impulse response, reversed),
 *    which drives that row to T sum |h| at step K (Dahleh and Diaz-Bobillo,
 *    Control of Uncertain Systems, 1995, ch. 4), at the edge of the
 *    accepted range on top of the engine at full load: the fixed build
 *    against the double one, no saturation.
 *  - Square waves at every mode's frequency, with a mean, and a constant
 *    torque (the mean alone), at the edge of the range: likewise.
 *  - Beyond the range (the tables' clamp raised to what the input format
 *    holds): the extremal input saturates, and wherever the fixed build
 *    leaves the double one a saturation has been flagged.
 *  - The modal hold: a shaft without absolute damping (no restoring torque
 *    on its mean speed) under a constant torque; its speed settles at the
 *    closed form T / (J a) of the held rigid-body mode instead of growing
 *    without bound.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crankdamp.h"
#include "support_core.h"

#define XE_SECONDS 2.0       /* impulse response length: its tail is below 1e-3 */
#define XE_MAXQ (3 * CD_TABLE_MAX_MASS + CD_TABLE_MAX_SECTION + 6)
#define XE_RPM 1500.0

/* every carried quantity of an output, with its format kind (GEN_EXT_*) */
static int quantities(const cd_gen *g, const cd_host_output *o, double *y, int *kind)
{
    int n = 0, i;
    for (i = 0; i < g->model.n; ++i) {
        kind[n] = GEN_EXT_ANGLE;
        y[n++] = o->angle_rad[i];
        kind[n] = GEN_EXT_SPEED;
        y[n++] = o->speed_rad_per_s[i];
    }
    for (i = 0; i < g->n_section; ++i) {
        kind[n] = GEN_EXT_TORQUE;
        y[n++] = o->torque_nm[i];
    }
    if (g->has_damper) {
        kind[n] = GEN_EXT_ANGLE;
        y[n++] = o->ring_angle_rad;
        kind[n] = GEN_EXT_ANGLE;
        y[n++] = o->damper_rel_angle_rad;
        kind[n] = GEN_EXT_SPEED;
        y[n++] = o->ring_speed_rad_per_s;
        kind[n] = GEN_EXT_SPEED;
        y[n++] = o->damper_rel_speed_rad_per_s;
        kind[n] = GEN_EXT_INPUT;
        y[n++] = o->damper_torque_nm;
    }
    return n;
}

/* The tables of the reference with the oil temperature frozen (a huge
 * heat capacity), so that the film's coefficient stays at the table's
 * end the run starts at and the core is linear in the external torque. */
static cd_gen *frozen_reference(void)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    cd_gen *g;
    e->damper.heat_capacity_j_per_k = 1e15;
    g = sc_build_gen_default(e);
    free(e);
    return g;
}

/* The oil at the table's ends: [0] hottest (the film's c_lo), [1] coldest. */
static double end_temp(const cd_gen *g, int end)
{
    return end == 0 ? g->temp_max_degc : g->temp_min_degc;
}

/* The double core's impulse response: T0 over the first step, the engine
 * off; h[k * XE_MAXQ + q] quantity q after step k, per N m. */
static int impulse(const cd_gen *g, int end, long n, double *h, int *kind)
{
    cd_host_model *m = sc_create(g, CD_HOST_F64, end_temp(g, end));
    cd_host_input in;
    cd_host_output out;
    const double t0 = 100.0;
    double y[XE_MAXQ];
    long k;
    int nq = 0, q;
    sc_input(g, XE_RPM, 0.0, &in);
    in.engine_torque_off = 1;
    for (k = 0; k < n; ++k) {
        in.ext_torque_nm = k == 0 ? t0 : 0.0;
        cd_host_step(m, &in, &out);
        nq = quantities(g, &out, y, kind);
        for (q = 0; q < nq; ++q) {
            h[k * XE_MAXQ + q] = y[q] / t0;
        }
    }
    cd_host_destroy(m);
    return nq;
}

typedef struct {
    double l1;  /* sum |h| of the row, per N m */
    int end, q; /* oil end and quantity */
} xe_worst;

/* Per format kind, the row of the double core's impulse responses (both
 * oil ends) with the largest l1 norm. */
static void worst_rows(const cd_gen *g, long n, double *h[2], xe_worst *w)
{
    int kind[XE_MAXQ], end, q, k, nq = 0;
    for (k = 0; k < GEN_EXT_N; ++k) {
        w[k].l1 = 0.0;
        w[k].end = w[k].q = -1;
    }
    for (end = 0; end < 2; ++end) {
        nq = impulse(g, end, n, h[end], kind);
        for (q = 0; q < nq; ++q) {
            double s = 0.0;
            long i;
            for (i = 0; i < n; ++i) {
                s += fabs(h[end][i * XE_MAXQ + q]);
            }
            if (s > w[kind[q]].l1) {
                w[kind[q]].l1 = s;
                w[kind[q]].end = end;
                w[kind[q]].q = q;
            }
        }
    }
}

static const char *const kind_name[GEN_EXT_N] = {"state", "angle", "speed", "torque", "stress",
                                                 "film torque"};

static void test_l1_gains_against_core(void **state)
{
    cd_gen *g = frozen_reference();
    const long n = (long)(XE_SECONDS / g->ssm.step_s);
    double *h[2];
    xe_worst w[GEN_EXT_N];
    int k;
    (void)state;
    h[0] = malloc((size_t)n * XE_MAXQ * sizeof *h[0]);
    h[1] = malloc((size_t)n * XE_MAXQ * sizeof *h[1]);
    assert_true(h[0] != NULL && h[1] != NULL);
    worst_rows(g, n, h, w);
    for (k = GEN_EXT_ANGLE; k < GEN_EXT_N; ++k) {
        double rel;
        if (k == GEN_EXT_STRESS) {
            continue; /* the torques' rows times a constant */
        }
        rel = w[k].l1 / g->ext_l1[k] - 1.0;
        print_message("l1 gain per N m, %-11s: core %.5g, generator %.5g (%+.2f %%)\n", kind_name[k],
                      w[k].l1, g->ext_l1[k], 100.0 * rel);
        /* the generator's is an upper bound (within 1 %) of the exact
         * discretisation's; the core's step differs from that slightly */
        assert_true(rel < 0.005 && rel > -0.02);
    }
    free(h[0]);
    free(h[1]);
    free(g);
}

/* The full scale of each kind's format (the largest value it holds). */
static void full_scales(const cd_gen *g, double *fs)
{
    const double top = 2147483647.0;
    fs[GEN_EXT_STATE] = 0.0;
    fs[GEN_EXT_ANGLE] = ldexp(top, -g->q_angle);
    fs[GEN_EXT_SPEED] = ldexp(top, -g->q_speed);
    fs[GEN_EXT_TORQUE] = ldexp(top, -g->q_torque);
    fs[GEN_EXT_STRESS] = ldexp(top, -g->q_stress);
    fs[GEN_EXT_INPUT] = ldexp(top, -g->q_input);
}

/* Run the double and the fixed build on the same external torque u[0 ..
 * n) with the engine at full load and the oil at end: per kind the
 * largest difference relative to the largest double value of that kind,
 * the flags of the fixed run, and the count of steps at which a fixed
 * value left the double one by more than tol of its format's full scale
 * (a saturation's error, far above any rounding) while no step so far had
 * flagged a saturation. */
typedef struct {
    double diff[GEN_EXT_N], peak[GEN_EXT_N];
    unsigned flags;
    long unflagged; /* steps off the double run with no saturation flagged so far */
} xe_cmp;

static void compare_runs(const cd_gen *g, int end, const double *u, long n, double tol, xe_cmp *c)
{
    cd_host_model *md = sc_create(g, CD_HOST_F64, end_temp(g, end));
    cd_host_model *mq = sc_create(g, CD_HOST_Q31, end_temp(g, end));
    cd_host_input in;
    cd_host_output od, oq;
    double yd[XE_MAXQ], yq[XE_MAXQ];
    int kind[XE_MAXQ], q, nq;
    double fs[GEN_EXT_N];
    long k;
    memset(c, 0, sizeof *c);
    full_scales(g, fs);
    sc_input(g, XE_RPM, 1.0, &in);
    for (k = 0; k < n; ++k) {
        int off = 0;
        in.ext_torque_nm = u[k];
        cd_host_step(md, &in, &od);
        cd_host_step(mq, &in, &oq);
        c->flags |= oq.flags;
        nq = quantities(g, &od, yd, kind);
        (void)quantities(g, &oq, yq, kind);
        for (q = 0; q < nq; ++q) {
            double d = fabs(yq[q] - yd[q]);
            c->diff[kind[q]] = fmax(c->diff[kind[q]], d);
            c->peak[kind[q]] = fmax(c->peak[kind[q]], fabs(yd[q]));
            off = off || d > tol * fs[kind[q]];
        }
        if (off && (c->flags & CD_FLAG_SATURATED) == 0u) {
            ++c->unflagged;
        }
    }
    for (q = 0; q < GEN_EXT_N; ++q) {
        c->diff[q] = c->peak[q] > 0.0 ? c->diff[q] / c->peak[q] : 0.0;
    }
    cd_host_destroy(md);
    cd_host_destroy(mq);
}

/* The l1-extremal input of row q of h at amplitude t: u_k = t sign(h_{K-k}). */
static void extremal(const double *h, int q, long n, double t, double *u)
{
    long k;
    for (k = 0; k < n; ++k) {
        double v = h[(n - 1 - k) * XE_MAXQ + q];
        u[k] = v >= 0.0 ? t : -t;
    }
}

/* the edge of the accepted range, inside it by far less than the input's
 * resolution would round past */
static double edge_nm(const cd_gen *g)
{
    return g->ext_torque_max_nm * (1.0 - 1e-6);
}

static void test_extremal_inside(void **state)
{
    cd_gen *g = frozen_reference();
    const long n = (long)(XE_SECONDS / g->ssm.step_s);
    double *h[2], *u = malloc((size_t)n * sizeof *u);
    xe_worst w[GEN_EXT_N];
    int k;
    (void)state;
    h[0] = malloc((size_t)n * XE_MAXQ * sizeof *h[0]);
    h[1] = malloc((size_t)n * XE_MAXQ * sizeof *h[1]);
    assert_true(h[0] != NULL && h[1] != NULL && u != NULL);
    worst_rows(g, n, h, w);
    for (k = GEN_EXT_ANGLE; k < GEN_EXT_N; ++k) {
        xe_cmp c;
        if (w[k].q < 0) {
            continue;
        }
        extremal(h[w[k].end], w[k].q, n, edge_nm(g), u);
        compare_runs(g, w[k].end, u, n, 1e-2, &c);
        assert_int_equal(c.unflagged, 0);
        print_message("extremal input of the %-11s row at %.0f N m (oil %s): double peak %.4g, fixed "
                      "against double %.2e of it, flags 0x%x\n",
                      kind_name[k], edge_nm(g), w[k].end == 0 ? "hot" : "cold", c.peak[k], c.diff[k],
                      c.flags);
        assert_int_equal(c.flags & (CD_FLAG_SATURATED | CD_FLAG_TORQUE_CLAMPED), 0u);
        /* the row reached (about) T l1 on top of the engine's response */
        assert_true(c.peak[k] >= 0.9 * edge_nm(g) * w[k].l1);
        assert_true(c.diff[k] < 1e-3);
    }
    free(u);
    free(h[0]);
    free(h[1]);
    free(g);
}

static void test_square_waves_with_mean(void **state)
{
    cd_gen *g = frozen_reference();
    const double dt = g->ssm.step_s, t = edge_nm(g);
    const long n = (long)(1.0 / dt);
    double *u = malloc((size_t)n * sizeof *u);
    int b, end;
    (void)state;
    assert_non_null(u);
    for (end = 0; end < 2; ++end) {
        for (b = 0; b <= g->ssm.n_block; ++b) {
            /* b < n_block: the block's frequency (the rigid one: a constant
             * torque, the mean alone); between +T and -T/2: mean T/4 */
            double f = b < g->ssm.n_block ? g->ssm.block_im[b] / (2.0 * CD_PI) : 0.0;
            xe_cmp c;
            long k;
            int q, worst = GEN_EXT_ANGLE;
            for (k = 0; k < n; ++k) {
                u[k] = f > 0.0 ? (sin(2.0 * CD_PI * f * ((double)k + 0.5) * dt) >= 0.0 ? t : -0.5 * t) : t;
            }
            if (b < g->ssm.n_block && g->ssm.block_size[b] != 2) {
                continue; /* the rigid block: the constant torque below */
            }
            compare_runs(g, end, u, n, 1e-2, &c);
            assert_int_equal(c.unflagged, 0);
            for (q = GEN_EXT_ANGLE; q < GEN_EXT_N; ++q) {
                worst = c.diff[q] > c.diff[worst] ? q : worst;
            }
            print_message("%s %8.2f Hz (%+.0f / %+.0f N m), oil %s: fixed against double %.2e (%s), "
                          "flags 0x%x\n",
                          f > 0.0 ? "square wave" : "constant   ", f, t, f > 0.0 ? -0.5 * t : t,
                          end == 0 ? "hot" : "cold", c.diff[worst], kind_name[worst], c.flags);
            assert_int_equal(c.flags & (CD_FLAG_SATURATED | CD_FLAG_TORQUE_CLAMPED), 0u);
            assert_true(c.diff[worst] < 1e-3);
        }
    }
    free(u);
    free(g);
}

static void test_beyond_range_flagged(void **state)
{
    cd_gen *g = frozen_reference();
    const long n = (long)(XE_SECONDS / g->ssm.step_s);
    double *h[2], *u = malloc((size_t)n * sizeof *u);
    /* the largest torque the input format holds */
    const double t_full = 0.999 * ldexp(2147483647.0, -g->q_input);
    xe_worst w[GEN_EXT_N];
    int k, saturated = 0;
    (void)state;
    h[0] = malloc((size_t)n * XE_MAXQ * sizeof *h[0]);
    h[1] = malloc((size_t)n * XE_MAXQ * sizeof *h[1]);
    assert_true(h[0] != NULL && h[1] != NULL && u != NULL);
    worst_rows(g, n, h, w);
    assert_true(t_full > 1.5 * g->ext_capacity_nm);
    g->ext_torque_max_nm = t_full;
    for (k = GEN_EXT_ANGLE; k < GEN_EXT_N; ++k) {
        xe_cmp c;
        if (w[k].q < 0) {
            continue;
        }
        extremal(h[w[k].end], w[k].q, n, t_full, u);
        compare_runs(g, w[k].end, u, n, 1e-2, &c);
        print_message("beyond the range: extremal input of the %-11s row at %.0f N m (%.2f x what the "
                      "formats carry): double peak %.4g, flags 0x%x, steps off the double run with no "
                      "saturation flagged %ld\n",
                      kind_name[k], t_full, t_full / g->ext_capacity_nm, c.peak[k], c.flags, c.unflagged);
        saturated |= (c.flags & CD_FLAG_SATURATED) != 0u;
        assert_int_equal(c.unflagged, 0);
    }
    /* the range is the formats' capacity: beyond it, something saturates */
    assert_true(saturated);
    free(u);
    free(h[0]);
    free(h[1]);
    free(g);
}

static void test_rigid_hold(void **state)
{
    cd_engine *e = sc_load_engine(SC_DENHARTOG);
    cd_gen *g = sc_build_gen(e, -1.0, "main");
    const double t = edge_nm(g);
    double j_shaft = 0.0, v_exact;
    long k, n;
    int i, ti;
    (void)state;
    for (i = 0; i < g->model.n; ++i) {
        j_shaft += g->model.j_kgm2[i];
    }
    /* no absolute damping: the hold is what relaxes the mean speed */
    assert_true(g->hold_applied);
    v_exact = t / (j_shaft * g->hold_rate_per_s);
    n = (long)(8.0 / g->hold_rate_per_s / g->ssm.step_s); /* 8 time constants */
    for (ti = 0; ti < 2; ++ti) {
        cd_host_model *m = sc_create(g, ti == 0 ? CD_HOST_F64 : CD_HOST_Q31, 40.0);
        cd_host_input in;
        cd_host_output out;
        unsigned flags = 0u;
        double worst = 0.0;
        sc_input(g, 1000.0, 0.0, &in);
        in.engine_torque_off = 1;
        in.ext_torque_nm = t;
        for (k = 0; k < n; ++k) {
            cd_host_step(m, &in, &out);
            flags |= out.flags;
        }
        for (i = 0; i < g->model.n; ++i) {
            worst = fmax(worst, fabs(out.speed_rad_per_s[i] / v_exact - 1.0));
        }
        print_message("constant %.0f N m on a shaft without absolute damping, %s: speeds after %.1f s "
                      "within %.3f %% of T / (J a) = %.5g rad/s (hold %.3g 1/s), flags 0x%x\n",
                      t, cd_host_type_name(ti == 0 ? CD_HOST_F64 : CD_HOST_Q31), (double)n * g->ssm.step_s,
                      100.0 * worst, v_exact, g->hold_rate_per_s, flags);
        assert_int_equal(flags & CD_FLAG_SATURATED, 0u);
        assert_true(worst < 0.01); /* e^-8 of the transient is left */
        cd_host_destroy(m);
    }
    free(g);
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_l1_gains_against_core),
        cmocka_unit_test(test_extremal_inside),
        cmocka_unit_test(test_square_waves_with_mean),
        cmocka_unit_test(test_beyond_range_flagged),
        cmocka_unit_test(test_rigid_hold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
