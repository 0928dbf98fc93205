/* test_cli_doe_l18.c - `crankdamp doe --l18` through the binary, on
 * tests/data/doe_lanchester.ini (two 3-level factors: viscosity_mm2_per_s
 * 100, 1000, 10000 and ring_inertia_factor 0.5, 1, 2), judged on the
 * properties of the L18 orthogonal array and of the analysis of means,
 * recomputed here from the runs the command prints:
 *
 *  - 18 runs numbered 1..18, then the row 'confirm';
 *  - balance: each level of a 3-level column in 6 runs; orthogonality:
 *    each of the 9 pairs of levels of the two columns in 2 runs;
 *  - a run's responses a function of its levels only (the runs that
 *    repeat a combination give the same figures);
 *  - --range: per factor and response the mean over the runs at each
 *    level, the range max - min of the three means, and for eta_mean the
 *    best level (highest mean);
 *  - 'confirm': the best levels, and the responses of the runs at them.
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

#define DIR_T "build/test_cli_doe_l18"
#define N_RUNS 18
#define N_RESP 6 /* eta at the three speeds, eta_mean, temp_rise_degc, stress_max_pa */
#define N_COL (1 + 2 + N_RESP)

static const double levels[2][3] = {{100.0, 1000.0, 10000.0}, {0.5, 1.0, 2.0}};
static const char *const factor_name[2] = {"viscosity_mm2_per_s", "ring_inertia_factor"};

static char out[1 << 16], err[1 << 16];

/* a and b equal to the 9 significant digits the CSVs print, on the scale of s */
static int close_abs_rel(double a, double b, double s) { return fabs(a - b) <= 1e-8 * fabs(s) + 1e-15; }

/* the n comma-separated numbers of a line (the first may be a word) */
static const char *parse_row(const char *s, double *v, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        char *end;
        v[k] = strtod(s, &end);
        s = end;
        if (k + 1 < n) {
            assert_true(*s == ',');
            ++s;
        }
    }
    assert_true(*s == '\n');
    return s + 1;
}

static int level_of(int f, double v)
{
    int l;
    for (l = 0; l < 3; ++l) {
        if (v == levels[f][l]) {
            return l;
        }
    }
    fail_msg("%s = %g is none of its levels", factor_name[f], v);
    return -1;
}

static void test_l18(void **state)
{
    double run[N_RUNS][N_COL], confirm[N_COL], mean[2][N_RESP][3];
    int lv[N_RUNS][2], count[2][3] = {{0}}, pair[3][3] = {{0}}, best[2];
    const char *s;
    char *range;
    int r, f, l, i, j;
    (void)state;
    assert_int_equal(system("mkdir -p " DIR_T), 0);
    assert_int_equal(sc_run_cli("doe tests/data/doe_lanchester.ini --l18 --torque main:100 --range " DIR_T
                                "/range.csv",
                                1, out, sizeof out),
                     0);
    s = strchr(out, '\n');
    assert_non_null(s);
    assert_true(strncmp(out, "run,viscosity_mm2_per_s,ring_inertia_factor,eta_", 48) == 0);
    ++s;
    for (r = 0; r < N_RUNS; ++r) {
        s = parse_row(s, run[r], N_COL);
        assert_true(run[r][0] == (double)(r + 1));
        for (f = 0; f < 2; ++f) {
            lv[r][f] = level_of(f, run[r][1 + f]);
            ++count[f][lv[r][f]];
        }
        ++pair[lv[r][0]][lv[r][1]];
    }
    assert_true(strncmp(s, "confirm,", 8) == 0);
    s = parse_row(s + 8, confirm + 1, N_COL - 1);
    assert_true(*s == '\0');
    /* balance and orthogonality */
    for (l = 0; l < 3; ++l) {
        assert_int_equal(count[0][l], 6);
        assert_int_equal(count[1][l], 6);
        for (j = 0; j < 3; ++j) {
            assert_int_equal(pair[l][j], 2);
        }
    }
    /* the responses of a combination are the same in every run of it */
    for (r = 0; r < N_RUNS; ++r) {
        for (j = 0; j < r; ++j) {
            if (lv[j][0] == lv[r][0] && lv[j][1] == lv[r][1]) {
                for (i = 0; i < N_RESP; ++i) {
                    assert_true(run[j][3 + i] == run[r][3 + i]);
                }
            }
        }
    }
    /* the analysis of means, by hand */
    for (f = 0; f < 2; ++f) {
        for (i = 0; i < N_RESP; ++i) {
            for (l = 0; l < 3; ++l) {
                double sum = 0.0;
                for (r = 0; r < N_RUNS; ++r) {
                    sum += lv[r][f] == l ? run[r][3 + i] : 0.0;
                }
                mean[f][i][l] = sum / 6.0;
            }
        }
        best[f] = 0;
        for (l = 1; l < 3; ++l) {
            best[f] = mean[f][3][l] > mean[f][3][best[f]] ? l : best[f];
        }
    }
    range = sc_read_file(DIR_T "/range.csv", NULL);
    s = strchr(range, '\n');
    assert_non_null(s);
    ++s;
    for (f = 0; f < 2; ++f) {
        for (i = 0; i < N_RESP; ++i) {
            double v[5], lo, hi;
            const char *c = strchr(s, ',');
            assert_true(strncmp(s, factor_name[f], strlen(factor_name[f])) == 0);
            c = strchr(c + 1, ','); /* after factor,response */
            assert_non_null(c);
            for (j = 0; j < 4; ++j) {
                char *end;
                v[j] = strtod(c + 1, &end);
                c = end;
                assert_true(*c == ',');
            }
            lo = fmin(fmin(mean[f][i][0], mean[f][i][1]), mean[f][i][2]);
            hi = fmax(fmax(mean[f][i][0], mean[f][i][1]), mean[f][i][2]);
            for (l = 0; l < 3; ++l) {
                if (!close_abs_rel(v[l], mean[f][i][l], fmax(fabs(lo), fabs(hi)))) {
                    fail_msg("%s response %d level %d: mean %.9g, by hand %.9g", factor_name[f], i, l + 1, v[l],
                             mean[f][i][l]);
                }
            }
            assert_true(close_abs_rel(v[3], hi - lo, fmax(fabs(lo), fabs(hi))));
            if (i == 3) {
                v[4] = strtod(c + 1, NULL);
                assert_true(v[4] == levels[f][best[f]]);
            } else {
                assert_true(c[1] == '\n');
            }
            s = strchr(s, '\n') + 1;
        }
    }
    assert_true(*s == '\0');
    free(range);
    /* the confirmation run at the best levels */
    for (r = 0; r < N_RUNS && !(lv[r][0] == best[0] && lv[r][1] == best[1]); ++r) {
    }
    assert_true(r < N_RUNS);
    for (f = 0; f < 2; ++f) {
        assert_true(confirm[1 + f] == levels[f][best[f]]);
    }
    for (i = 0; i < N_RESP; ++i) {
        assert_true(close_abs_rel(confirm[3 + i], run[r][3 + i], run[r][3 + i]));
    }
    /* stderr names the study */
    assert_int_equal(sc_run_cli("doe tests/data/doe_lanchester.ini --l18 --torque main:100", 2, err, sizeof err), 0);
    assert_non_null(strstr(err, "crankdamp doe: L18, 18 runs; best combination (highest mean eta_mean): "));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_l18),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
