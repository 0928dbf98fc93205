/* test_cli_report_torque.c - section 8 of `crankdamp report` for an
 * excitation by --torque (the frequency-domain estimate; the real-time
 * core takes no such torque), through the binary, on tables/ruby70.ini
 * (tau_D = fatigue_limit_pa 185 MPa, Basquin k = sn_exponent 8, knee
 * sn_knee_cycles 1e6) and a two-point duty cycle, every figure of its
 * table by hand:
 *
 *  - tau_a: the sweep's largest section stress (`crankdamp sweep --torque
 *    --load`, column max_stress_pa) at the point's speed and load;
 *  - S = tau_D / tau_a; cycles/h = order x rpm x 60 (a q-th order does q
 *    cycles per revolution);
 *  - damage/h = cycles/h / N with N = knee (tau_D / tau_a)^k above the
 *    limit (mean 0, so no mean-stress correction), 0 below;
 *  - the summary: the lowest S, the hour-weighted damage per hour
 *    sum(d h) / sum(h) and the life sum(h) / sum(d h).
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

#define DIR_T "build/test_cli_report_torque"
#define TAU_D_PA 185e6
#define SN_K 8.0
#define SN_KNEE 1e6

static char scratch[1 << 16], sweep_csv[1 << 16];

static int close_rel(double a, double b, double tol) { return fabs(a - b) <= tol * fabs(b); }

/* max_stress_pa of `sweep --torque crank1:150` at rpm and load */
static double sweep_max_stress(double rpm, double load)
{
    char args[256];
    const char *h, *row;
    int k = 0, i;
    snprintf(args, sizeof args, "sweep tables/ruby70.ini --torque crank1:150 --rpm %g:%g:25 --load %g", rpm,
             rpm + 25.0, load);
    assert_int_equal(sc_run_cli(args, 1, sweep_csv, sizeof sweep_csv), 0);
    for (h = sweep_csv; strncmp(h, "max_stress_pa,", 14) != 0; h = strchr(h, ',') + 1, ++k) {
        assert_true(strcspn(h, ",") < strcspn(h, "\n"));
    }
    row = strchr(sweep_csv, '\n') + 1;
    assert_true(strtod(row, NULL) == rpm);
    for (i = 0; i < k; ++i) {
        row = strchr(row, ',') + 1;
    }
    return strtod(row, NULL);
}

/* the cells of the row of section 8's table that starts "| rpm |" */
static void row_cells(const char *md, double rpm, double *v, int n)
{
    char key[64];
    const char *s = strstr(md, "\n## 8 Fatigue\n"), *c;
    int k;
    assert_non_null(s);
    snprintf(key, sizeof key, "\n| %g |", rpm);
    s = strstr(s, key);
    assert_non_null(s);
    c = s + 1;
    for (k = 0; k < n; ++k) {
        v[k] = strtod(c + 1, NULL);
        c = strchr(c + 1, '|');
        assert_non_null(c);
    }
}

static void test_torque_fatigue(void **state)
{
    static const double rpm[2] = {1500.0, 2000.0}, load[2] = {1.0, 0.5}, hours[2] = {10.0, 5.0};
    char *md;
    const char *sum;
    double dh = 0.0, h = 0.0, s_min = HUGE_VAL, v;
    int i;
    (void)state;
    assert_int_equal(system("mkdir -p " DIR_T), 0);
    sc_write_file(DIR_T "/duty.csv", "rpm,load,hours\n1500,1,10\n2000,0.5,5\n");
    assert_int_equal(sc_run_cli("report tables/ruby70.ini -o " DIR_T "/r.md --torque crank1:150 --duty " DIR_T
                                "/duty.csv --no-plot",
                                2, scratch, sizeof scratch),
                     0);
    md = sc_read_file(DIR_T "/r.md", NULL);
    assert_non_null(strstr(md, "An excitation by --torque"));
    for (i = 0; i < 2; ++i) {
        /* | rpm | load | hours | section | tau_a | S | order | cycles/h | damage/h | */
        double c[9], tau, s, d, cyc;
        row_cells(md, rpm[i], c, 9);
        assert_true(c[1] == load[i] && c[2] == hours[i]);
        tau = sweep_max_stress(rpm[i], load[i]);
        assert_true(tau > TAU_D_PA); /* above the limit: a finite life */
        s = TAU_D_PA / tau;
        cyc = c[6] * rpm[i] * 60.0;
        d = cyc / (SN_KNEE * pow(s, SN_K));
        print_message("%g rpm: tau_a %.6g MPa (sweep %.6g), S %.6g, order %g, damage/h %.6g (by hand %.6g)\n",
                      rpm[i], c[4], tau * 1e-6, c[5], c[6], c[8], d);
        assert_true(close_rel(c[4] * 1e6, tau, 1e-5));
        assert_true(close_rel(c[5], s, 1e-5));
        assert_true(fmod(c[6] * 2.0, 1.0) == 0.0 && c[6] >= 0.5); /* a half order */
        assert_true(close_rel(c[7], cyc, 1e-5));
        assert_true(close_rel(c[8], d, 1e-4));
        dh += d * hours[i];
        h += hours[i];
        s_min = fmin(s_min, s);
    }
    sum = strstr(md, "\nLowest safety factor: ");
    assert_non_null(sum);
    v = strtod(sum + strlen("\nLowest safety factor: "), NULL);
    assert_true(close_rel(v, s_min, 1e-5));
    sum = strstr(sum, "Damage per hour of the duty cycle: ");
    assert_non_null(sum);
    v = strtod(sum + strlen("Damage per hour of the duty cycle: "), NULL);
    assert_true(close_rel(v, dh / h, 1e-4));
    sum = strstr(sum, "; life: ");
    assert_non_null(sum);
    v = strtod(sum + strlen("; life: "), NULL);
    assert_true(close_rel(v, h / dh, 1e-4));
    free(md);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torque_fatigue),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
