/* test_cli_excitation.c - `crankdamp excitation --summary` through the
 * binary on tables/ruby70.ini (bore 0.107 m, stroke 0.129 m, six
 * cylinders, rated 257 kW at 2300 rpm, operating range 600..2300 rpm), its
 * figures against hand arithmetic on each other and the description:
 *
 *  - imep = W / V_d with V_d = pi / 4 bore^2 stroke;
 *  - all firing: indicated power = n_cyl W rpm / 120 (four-stroke: one
 *    cycle per two revolutions); mean torque x omega = indicated power;
 *    brake = mechanical efficiency x indicated; brake / rated;
 *  - cylinders 3 and 5 misfiring: listed; the fired cylinders' work W
 *    unchanged; the indicated power that of 4 fired cylinders plus two
 *    motored cycles, whose net work is small (under 2 % of W each);
 *  - a speed outside the operating range: computed, with a note naming
 *    the range.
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

#define PI 3.14159265358979323846

static char out[1 << 14], err[1 << 14];

static int close_rel(double a, double b, double tol) { return fabs(a - b) <= tol * fabs(b); }

/* the number after "key: " in out */
static double value(const char *key)
{
    char pat[96];
    const char *s;
    snprintf(pat, sizeof pat, "\n%s: ", key);
    s = strstr(out, pat);
    if (s == NULL) {
        fail_msg("no '%s' in:\n%s", key, out);
    }
    return strtod(s + strlen(pat), NULL);
}

static void test_summary(void **state)
{
    const double vd = PI / 4.0 * 0.107 * 0.107 * 0.129, rpm = 1500.0, omega = rpm * 2.0 * PI / 60.0;
    double w, p_all, p_mis;
    (void)state;
    assert_int_equal(sc_run_cli("excitation tables/ruby70.ini --rpm 1500 --summary", 1, out, sizeof out), 0);
    assert_non_null(strstr(out, "\nmisfiring_cylinders:\n"));
    w = value("indicated_work_per_cylinder_j");
    p_all = value("indicated_power_w");
    assert_true(close_rel(value("imep_pa"), w / vd, 1e-5));
    assert_true(close_rel(p_all, 6.0 * w * rpm / 120.0, 1e-5));
    assert_true(close_rel(value("mean_torque_nm") * omega, p_all, 1e-5));
    assert_true(close_rel(value("brake_power_w"), value("mechanical_efficiency") * p_all, 1e-5));
    assert_true(close_rel(value("rated_power_w"), 257000.0, 1e-12));
    assert_non_null(strstr(out, "(brake / rated = "));
    assert_true(close_rel(strtod(strstr(out, "(brake / rated = ") + 17, NULL), value("brake_power_w") / 257000.0,
                          1e-3));

    assert_int_equal(
        sc_run_cli("excitation tables/ruby70.ini --rpm 1500 --summary --misfire 3 --misfire 5", 1, out, sizeof out),
        0);
    assert_non_null(strstr(out, "\nmisfiring_cylinders: 3 5\n"));
    assert_true(close_rel(value("indicated_work_per_cylinder_j"), w, 1e-9));
    p_mis = value("indicated_power_w");
    assert_true(close_rel(value("mean_torque_nm") * omega, p_mis, 1e-5));
    print_message("indicated power %.6g W all firing, %.6g W with 3 and 5 misfiring (4/6 of all: %.6g W)\n", p_all,
                  p_mis, p_all * 4.0 / 6.0);
    assert_true(fabs(p_mis - 4.0 / 6.0 * p_all) < 2.0 * 0.02 * w * rpm / 120.0);
}

static void test_outside_range(void **state)
{
    (void)state;
    assert_int_equal(sc_run_cli("excitation tables/ruby70.ini --rpm 3000 --summary", 2, err, sizeof err), 0);
    assert_non_null(strstr(err, "crankdamp excitation: note: 3000 rpm is outside the operating range 600..2300 rpm\n"));
    assert_int_equal(sc_run_cli("excitation tables/ruby70.ini --rpm 3000 --summary", 1, out, sizeof out), 0);
    assert_true(close_rel(value("speed_rpm"), 3000.0, 1e-12));
    /* inside the range: no note */
    assert_int_equal(sc_run_cli("excitation tables/ruby70.ini --rpm 2300 --summary", 2, err, sizeof err), 0);
    assert_null(strstr(err, "note:"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_summary),
        cmocka_unit_test(test_outside_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
