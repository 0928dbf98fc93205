/* test_core_stress.c - the core's over-stress criterion (CD_FLAG_OVER_STRESS,
 * core/crankdamp.h): the alternating nominal shear stress of a section,
 * |T - T_mean| 16 / (pi d^3) (no stress factor, no mean), against the
 * alternating allowable (the material's allowable_stress_pa), as class
 * rules state their limits for the vibratory stress (IACS UR M68).
 *
 * The case: the Ruby 7.0 reference at 2300 rpm and full load with one
 * section given a diameter, flywheel-coupling, which carries the brake
 * torque (a mean of about 1050 N m) with a small vibration on it (about
 * 90 N m).  The reference is the test's own: the section's mean torque is
 * the average of its torque over one engine cycle of the settled run
 * (the cycle mean of a linear system's periodic response is its static
 * response to the mean input, so it is the mean the criterion needs), its
 * alternating nominal stress the largest |T - mean| over the next two
 * cycles times 16 / (pi d^3) from the CSV's diameter.  With the allowable
 * 3 % above that no step flags, although the mean stress alone is ten
 * times the allowable (and the instantaneous stress with the factor, the
 * criterion before, is above it every step); 3 % below it the flag rises.
 * Every number type.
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

#include "crankdamp.h"
#include "support_core.h"

#define RPM 2300.0
#define SETTLE_STEPS 20000L /* 1 s at 50 us: the start's transient has died out */
#define SECTION "flywheel-coupling"

/* The reference with only SECTION able to carry a stress. */
static cd_engine *one_section_engine(int *conn)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    int i;
    *conn = -1;
    for (i = 0; i < e->n_conn; ++i) {
        if (strcmp(e->conn[i].name, SECTION) == 0) {
            *conn = i;
        } else {
            e->conn[i].diameter_m = 0.0;
        }
    }
    assert_true(*conn >= 0 && e->conn[*conn].diameter_m > 0.0);
    return e;
}

static int section_index(const cd_gen *g)
{
    int i;
    for (i = 0; i < g->n_section; ++i) {
        if (strcmp(g->section_name[i], SECTION) == 0) {
            return i;
        }
    }
    fail_msg("no section %s", SECTION);
    return -1;
}

typedef struct {
    double mean_nm, alt_nm, abs_max_nm; /* cycle mean, largest |T - mean|, largest |T| */
    unsigned flags;                     /* OR over the two measured cycles */
} stress_run;

static stress_run run(const cd_gen *g, cd_host_type type, int sec, unsigned fire_mask)
{
    const long cycle = (long)floor(120.0 / RPM / g->ssm.step_s);
    cd_host_model *m = sc_create(g, type, 60.0);
    cd_host_input in;
    cd_host_output out;
    stress_run r;
    double sum = 0.0;
    long s;
    memset(&r, 0, sizeof r);
    sc_input(g, RPM, 1.0, &in);
    in.fire_mask = fire_mask;
    for (s = 0; s < SETTLE_STEPS; ++s) {
        cd_host_step(m, &in, &out);
    }
    for (s = 0; s < cycle; ++s) {
        cd_host_step(m, &in, &out);
        sum += out.torque_nm[sec];
        r.flags |= out.flags;
    }
    r.mean_nm = sum / (double)cycle;
    r.flags = 0u;
    for (s = 0; s < 2 * cycle; ++s) {
        cd_host_step(m, &in, &out);
        r.alt_nm = fmax(r.alt_nm, fabs(out.torque_nm[sec] - r.mean_nm));
        r.abs_max_nm = fmax(r.abs_max_nm, fabs(out.torque_nm[sec]));
        r.flags |= out.flags;
    }
    cd_host_destroy(m);
    return r;
}

/* The criterion at a fire mask: no flag 3 % above the alternating nominal
 * stress, the flag 3 % below it, in every number type. */
static void check_criterion(cd_gen *g, int sec, double nominal, double scf, unsigned fire_mask)
{
    stress_run ref = run(g, CD_HOST_F64, sec, fire_mask);
    const double alt_pa = ref.alt_nm * nominal;
    int ty;
    print_message("%s at %.0f rpm, full load, fire mask 0x%x: mean %.1f N m (nominal %.3f MPa), "
                  "alternating %.2f N m (nominal %.4f MPa), largest |T| x factor %.3f MPa\n",
                  SECTION, RPM, fire_mask, ref.mean_nm, ref.mean_nm * nominal * 1e-6, ref.alt_nm,
                  alt_pa * 1e-6, ref.abs_max_nm * nominal * scf * 1e-6);
    /* the case is the one it is meant to be: a mean over twice the vibration,
     * so that a criterion on |T| or without the misfire's mean would flag at 1.03 x */
    assert_true(ref.mean_nm > 2.0 * ref.alt_nm && ref.alt_nm > 10.0);
    for (ty = 0; ty < 3; ++ty) {
        stress_run above, below;
        /* the allowable above the alternating stress, far below the mean's */
        g->stress_limit_pa = 1.03 * alt_pa;
        above = run(g, sc_all_types[ty], sec, fire_mask);
        g->stress_limit_pa = 0.97 * alt_pa;
        below = run(g, sc_all_types[ty], sec, fire_mask);
        print_message("%-6s: allowable 1.03 x alternating: %s; 0.97 x: %s (alternating %.2f N m)\n",
                      cd_host_type_name(sc_all_types[ty]),
                      (above.flags & CD_FLAG_OVER_STRESS) ? "FLAGGED" : "no flag",
                      (below.flags & CD_FLAG_OVER_STRESS) ? "flagged" : "NO FLAG", above.alt_nm);
        assert_true(fabs(above.alt_nm - ref.alt_nm) <= 0.005 * ref.alt_nm);
        assert_int_equal(above.flags & CD_FLAG_OVER_STRESS, 0);
        assert_int_equal(below.flags & CD_FLAG_OVER_STRESS, CD_FLAG_OVER_STRESS);
        assert_int_equal((above.flags | below.flags) & CD_FLAG_SATURATED, 0);
    }
}

/* The criterion on the one-section engine at a fire mask. */
static void criterion_at(unsigned fire_mask)
{
    int conn;
    cd_engine *e = one_section_engine(&conn);
    cd_gen *g = sc_build_gen(e, -1.0, NULL);
    const double d = e->conn[conn].diameter_m;
    check_criterion(g, section_index(g), 16.0 / (CD_PI * d * d * d), e->conn[conn].stress_factor, fire_mask);
    free(g);
    free(e);
}

static void test_alternating_criterion(void **state)
{
    (void)state;
    criterion_at(0x3fu);
}

/* The same with cylinder 6 misfiring: the section's mean is the firing
 * cylinders' and the motored one's (the misfire's path of the mean). */
static void test_alternating_misfire(void **state)
{
    (void)state;
    criterion_at(0x1fu);
}

/* Two misfiring cylinders (3 and 6): the read's path for more than one,
 * the mean through every misfiring cylinder's gain (misfire_means). */
static void test_alternating_two_misfires(void **state)
{
    (void)state;
    criterion_at(0x1bu);
}

/* The generator's side of the criterion: the static mean torque a section
 * carries per N m of a cylinder's mean, taken out at the load mass, is 1
 * for every cylinder ahead of the main shaft's sections after it, and 0
 * on the camshaft branch and ahead of the cylinders (a tree: the cut
 * separates the cylinder from the load or not). */
static void test_mean_gains(void **state)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    cd_gen *g = sc_build_gen(e, -1.0, NULL);
    int i, c;
    (void)state;
    for (i = 0; i < g->n_section; ++i) {
        double sum = 0.0;
        for (c = 0; c < g->n_cyl; ++c) {
            /* cylinder c + 1 acts on crank(c + 1), section crankK-... is
             * downstream of cylinders 1..K */
            double want = 0.0;
            int k;
            if (sscanf(g->section_name[i], "crank%d-", &k) == 1) {
                want = c < k ? 1.0 : 0.0;
            } else if (strcmp(g->section_name[i], "flywheel-coupling") == 0 ||
                       strcmp(g->section_name[i], "coupling-dyno") == 0) {
                want = 1.0;
            }
            assert_true(fabs(g->mean_gain[i][c] - want) <= 1e-9);
            sum += g->mean_gain[i][c];
        }
        assert_true(fabs(g->mean_gain_sum[i] - sum) <= 1e-12);
    }
    free(g);
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_alternating_criterion),
        cmocka_unit_test(test_alternating_misfire),
        cmocka_unit_test(test_alternating_two_misfires),
        cmocka_unit_test(test_mean_gains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
