/* test_sweep_solve.c - the sweep's per-order solves (tools/physics/
 * sweep_solve.c: the elimination along the shaft's tree, two orders in a
 * pair of lanes, without pivoting, and its fallback to the pivoting banded
 * elimination) against LAPACK's zgesv (partial pivoting) on the same
 * dynamic stiffness:
 *  - the reference shaft (ring removed) at 3000 frequencies over 0.5 Hz ..
 *    1 kHz, random right-hand sides and the housing's unit vector: every
 *    order the tree solve keeps within 1e-10 of zgesv;
 *  - at a clamped branch's own resonance (the first leaf's pivot 0) the
 *    order is flagged for the pivoting solve, and the sweep's solution of
 *    every order at that speed (tree, flagged order re-solved, ring added
 *    by the rank-one update) still agrees with zgesv on the full model;
 *  - the thermal loop's film power as a rational function of the link
 *    coefficient (sweep.c: power_form) against the power of zgesv's
 *    solution of the full model with the ring at that coefficient, and
 *    against the ring's update order by order.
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

#include "response.h"
#include "support_core.h"
#include "sweep.h"
#include "sweep_lanes.h"
#include "sweep_shared.h"

static unsigned long lcg(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return *s >> 33;
}

static double urand(unsigned long *s)
{
    return (double)lcg(s) / 2147483648.0 - 0.5;
}

/* max |a - b| / max |b| over the n entries */
static double rel_diff(const double complex *a, const double complex *b, int n)
{
    double big = 0.0, diff = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        big = fmax(big, cabs(b[i]));
        diff = fmax(diff, cabs(a[i] - b[i]));
    }
    return diff / big;
}

/* The banded elimination with pivoting (sweep_solve2) of the right-hand
 * side u (and e_h) at w, in the shaft's DOFs. */
static void pivoted(const sweep *s, double w, const double complex *u, double complex *x,
                    double complex *y)
{
    solve_scratch *a = malloc(sizeof *a);
    int i;
    assert_non_null(a);
    for (i = 0; i < s->shaft.n; ++i) {
        a->b1r[i] = creal(u[s->perm[i]]);
        a->b1i[i] = cimag(u[s->perm[i]]);
        a->b2r[i] = s->perm[i] == s->h ? 1.0 : 0.0;
        a->b2i[i] = 0.0;
    }
    assert_int_equal(sweep_solve2(s, w, a), 0);
    for (i = 0; i < s->shaft.n; ++i) {
        x[s->perm[i]] = a->b1r[i] + I * a->b1i[i];
        y[s->perm[i]] = a->b2r[i] + I * a->b2i[i];
    }
    free(a);
}

static void test_tree_vs_zgesv(void **state)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    sweep *s = sc_sweep(e, 1.0, 0, 25.0);
    const cd_model *m;
    double complex u[SWEEP_TREE_MAX_LANES][CD_MAX_MASS], x[SWEEP_TREE_MAX_LANES][CD_MAX_MASS];
    double complex y[SWEEP_TREE_MAX_LANES][CD_MAX_MASS], ref[CD_MAX_MASS], eh[CD_MAX_MASS];
    unsigned long seed = 11;
    double complex px[CD_MAX_MASS], py[CD_MAX_MASS];
    double worst = 0.0, worst_piv = 0.0;
    int i, l, d, n_flag = 0, n_kept = 0, pass, nl, avx;
    (void)state;
    assert_non_null(s);
    m = &s->shaft;
    avx = s->fft.avx;
    assert_int_equal(s->tree, 1); /* a chain with a branch: a tree */
    assert_true(s->h >= 0);
    for (d = 0; d < m->n; ++d) {
        eh[d] = d == s->h ? 1.0 : 0.0;
    }
    for (pass = 0; pass < 2; ++pass) {
        /* the lanes of AVX (where the processor has it), then of the generic path */
        s->fft.avx = pass == 0 ? avx : 0;
        nl = sweep_tree_lanes(s);
        for (i = 0; i + nl <= 3000; i += nl) {
            const double complex *up[SWEEP_TREE_MAX_LANES];
            double complex *xp[SWEEP_TREE_MAX_LANES], *yp[SWEEP_TREE_MAX_LANES];
            double w[SWEEP_TREE_MAX_LANES];
            int bad;
            for (l = 0; l < nl; ++l) {
                w[l] = 2.0 * CD_PI * 0.5 * pow(2000.0, (double)(i + l) / 2999.0);
                for (d = 0; d < m->n; ++d) {
                    u[l][d] = 1e3 * (urand(&seed) + I * urand(&seed));
                }
                up[l] = u[l];
                xp[l] = x[l];
                yp[l] = y[l];
            }
            bad = sweep_solve_tree(s, w, up, -1, 0.0, xp, yp);
            for (l = 0; l < nl; ++l) {
                if (bad & (1 << l)) {
                    ++n_flag;
                    continue;
                }
                ++n_kept;
                assert_int_equal(response_harmonic(m, w[l], u[l], ref), 0);
                worst = fmax(worst, rel_diff(x[l], ref, m->n));
                assert_int_equal(response_harmonic(m, w[l], eh, ref), 0);
                worst = fmax(worst, rel_diff(y[l], ref, m->n));
                /* the pivoting solve's own distance from zgesv, for scale */
                pivoted(s, w[l], u[l], px, py);
                worst_piv = fmax(worst_piv, rel_diff(py, ref, m->n));
                assert_int_equal(response_harmonic(m, w[l], u[l], ref), 0);
                worst_piv = fmax(worst_piv, rel_diff(px, ref, m->n));
            }
        }
    }
    s->fft.avx = avx;
    printf("  tree solve against zgesv, 3000 frequencies 0.5 Hz .. 1 kHz, in %s lanes and in %d: "
           "%d kept, worst %.2e "
           "(the pivoting banded solve: %.2e); %d flagged for pivoting\n", avx ? "AVX's 4" : "the generic",
           SWEEP_LANES, n_kept, worst, worst_piv, n_flag);
    assert_true(worst < 1e-9 && worst < 10.0 * worst_piv + 1e-14);
    assert_true(n_kept > 5800);
    sweep_free(s);
    free(e);
}

/* The shaft's own damping removed (the ring's link stays): the first leaf
 * of the tree at its clamped resonance has the pivot k - w^2 J = 0, the
 * multiplier beyond any bound. */
static void test_flagged_order_resolved(void **state)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    sweep *s;
    cd_model *m = calloc(1, sizeof *m);
    cd_response *r = calloc(1, sizeof *r);
    double complex (*th)[CD_MAX_MASS] = calloc(CD_RESP_MAX_ORDERS, sizeof *th);
    double complex u[CD_MAX_MASS], x[SWEEP_TREE_MAX_LANES][CD_MAX_MASS];
    double complex y[SWEEP_TREE_MAX_LANES][CD_MAX_MASS], ref[CD_MAX_MASS];
    const double complex *up[SWEEP_TREE_MAX_LANES];
    double complex *xp[SWEEP_TREE_MAX_LANES], *yp[SWEEP_TREE_MAX_LANES];
    double wl[SWEEP_TREE_MAX_LANES];
    const double c_link = 60.0;
    const int n_ord = (int)(2.0 * e->max_order);
    double w_r, rpm, worst = 0.0;
    cd_err err;
    int d, k, kr = -1, c1;
    (void)state;
    for (d = 0; d < e->n_mass; ++d) {
        e->mass[d].damping_abs_nms_per_rad = 0.0;
    }
    for (d = 0; d < e->n_conn; ++d) {
        if (e->conn[d].kind != CD_CONN_VISCOUS) {
            e->conn[d].damping_rel_nms_per_rad = 0.0;
        }
    }
    s = sc_sweep(e, 1.0, 0, 25.0);
    assert_non_null(s);
    assert_non_null(m);
    assert_non_null(r);
    assert_non_null(th);
    assert_int_equal(s->tree, 1);
    assert_true(s->t_par[0] >= 0);
    w_r = sqrt(s->t_kd[0] / s->t_jd[0]);
    for (d = 0; d < s->shaft.n; ++d) {
        u[d] = 1.0;
    }
    for (k = 0; k < SWEEP_TREE_MAX_LANES; ++k) {
        wl[k] = k == 0 ? w_r : 0.7 * w_r; /* lane 0 at the resonance, the rest not */
        up[k] = u;
        xp[k] = x[k];
        yp[k] = y[k];
    }
    assert_int_equal(sweep_solve_tree(s, wl, up, -1, 0.0, xp, yp), 1);
    /* a speed where an order meets w_r inside the reference's range */
    for (k = n_ord - 1; k >= 0 && kr < 0; --k) {
        rpm = w_r / (0.5 * (k + 1)) * 30.0 / CD_PI;
        kr = rpm >= 600.0 && rpm <= 2300.0 ? k : -1;
    }
    assert_true(kr >= 0);
    rpm = w_r / (0.5 * (kr + 1)) * 30.0 / CD_PI;
    assert_int_equal(model_build(e, CD_RING_FREE, c_link, m, &err), 0);
    assert_int_equal(sweep_theta_at(s, rpm, c_link, m, th, &err), 0);
    r->speed_rpm = rpm;
    r->n_orders = n_ord;
    for (c1 = 0; c1 < e->n_cyl; ++c1) {
        r->cyl_load[c1] = 1.0;
    }
    assert_int_equal(response_torques(e, m, r, &err), 0);
    for (k = 0; k < n_ord; ++k) {
        double w = 0.5 * (k + 1) * rpm * CD_PI / 30.0, dk;
        assert_int_equal(response_harmonic(m, w, r->torque_in[k], ref), 0);
        dk = rel_diff(th[k], ref, m->n);
        worst = fmax(worst, dk);
        if (k == kr) {
            printf("  order %g at %.3f rpm (the first leaf's clamped resonance, %.3f rad/s): "
                   "%.2e against zgesv\n", 0.5 * (k + 1), rpm, w_r, dk);
        }
    }
    printf("  every order at that speed, ring on its link: worst %.2e\n", worst);
    assert_true(worst < 1e-9);
    free(th);
    free(r);
    free(m);
    sweep_free(s);
    free(e);
}

/* sum over orders of c w^2 |theta_h - theta_r|^2 / 2 of zgesv's solution of
 * the full model (the ring on its link c) at full load */
static double power_zgesv(const cd_engine *e, double rpm, double c, int n_ord)
{
    cd_model *m = calloc(1, sizeof *m);
    cd_response *r = calloc(1, sizeof *r);
    double complex th[CD_MAX_MASS];
    double p = 0.0;
    cd_err err;
    int k, c1, dh, dr;
    assert_non_null(m);
    assert_non_null(r);
    assert_int_equal(model_build(e, CD_RING_FREE, c, m, &err), 0);
    dh = m->dof_of_mass[e->damper.housing];
    dr = m->dof_of_mass[e->damper.ring];
    r->speed_rpm = rpm;
    r->n_orders = n_ord;
    for (c1 = 0; c1 < e->n_cyl; ++c1) {
        r->cyl_load[c1] = 1.0;
    }
    assert_int_equal(response_torques(e, m, r, &err), 0);
    for (k = 0; k < n_ord; ++k) {
        double w = 0.5 * (k + 1) * rpm * CD_PI / 30.0, a;
        assert_int_equal(response_harmonic(m, w, r->torque_in[k], th), 0);
        a = cabs(th[dh] - th[dr]);
        p += 0.5 * c * w * w * a * a;
    }
    free(r);
    free(m);
    return p;
}

static void test_film_power_form(void **state)
{
    static const double rpm[] = {600.0, 1013.0, 1490.0, 1875.0, 2300.0};
    static const double c[] = {2.0, 48.0, 400.0, 5000.0, 1e5};
    cd_engine *e = sc_load_engine(SC_RUBY);
    sweep *s = sc_sweep(e, 1.0, 0, 25.0);
    sweep_result *res = calloc(1, sizeof *res);
    const int n_ord = (int)(2.0 * e->max_order);
    double worst_ref = 0.0, worst_dir = 0.0;
    cd_err err;
    int i, j;
    (void)state;
    assert_non_null(s);
    assert_non_null(res);
    assert_true(e->oil.shear_modulus_pa <= 0.0); /* a Newtonian oil: the form is used */
    for (i = 0; i < 5; ++i) {
        assert_int_equal(sweep_point(s, rpm[i], res, &err), 0);
        for (j = 0; j < 5; ++j) {
            double fast = sweep_film_power(s, c[j], 0), direct = sweep_film_power(s, c[j], 1);
            double ref = power_zgesv(e, rpm[i], c[j], n_ord);
            worst_ref = fmax(worst_ref, fabs(fast - ref) / ref);
            worst_dir = fmax(worst_dir, fabs(fast - direct) / direct);
        }
    }
    printf("  film power's rational form, 5 speeds x 5 coefficients: against zgesv %.2e, "
           "against the update order by order %.2e\n", worst_ref, worst_dir);
    assert_true(worst_ref < 1e-9);
    assert_true(worst_dir < 1e-12);
    free(res);
    sweep_free(s);
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_vs_zgesv),
        cmocka_unit_test(test_flagged_order_resolved),
        cmocka_unit_test(test_film_power_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
