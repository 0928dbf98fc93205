/* test_cli_doe_l18.c - `crankdamp doe --l18` through the binary, on
 * tests/data/doe_lanchester.ini (two 3-level factors: viscosity_mm2_per_s
 * 100, 1000, 10000 and ring_inertia_factor 0.5, 1, 2), judged on the
 * properties of the L18 orthogonal array and of the analysis of means,
 * recomputed here from the runs the command prints; and on
 * tables/ruby70.ini (no [doe]: the seven default factors of --l18, each of
 * 3 levels):
 *
 *  - 18 runs numbered 1..18, then the row 'confirm';
 *  - balance: each level of a 3-level column in 6 runs; orthogonality:
 *    each of the 9 pairs of levels of any two columns in 2 runs;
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
#define MAX_F 7
#define MAX_COL (1 + MAX_F + N_RESP)

typedef struct {
    const char *args;
    int n;                      /* factors, every one of 3 levels */
    const char *name[MAX_F];
    double level[MAX_F][3];
} study;

static char out[1 << 16], err[1 << 16];

/* a and b equal to the 9 significant digits the CSVs print, on the scale of s */
static int close_abs_rel(double a, double b, double s) { return fabs(a - b) <= 1e-8 * fabs(s) + 1e-15; }

/* the n comma-separated numbers of a line */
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

static int level_of(const study *st, int f, double v)
{
    int l;
    for (l = 0; l < 3; ++l) {
        if (v == st->level[f][l]) {
            return l;
        }
    }
    fail_msg("%s = %g is none of its levels", st->name[f], v);
    return -1;
}

/* the header: run, the factors in order, then the responses */
static const char *check_header(const study *st)
{
    const char *s = out;
    int f;
    assert_true(strncmp(s, "run,", 4) == 0);
    s += 4;
    for (f = 0; f < st->n; ++f) {
        size_t n = strlen(st->name[f]);
        assert_true(strncmp(s, st->name[f], n) == 0 && s[n] == ',');
        s += n + 1;
    }
    assert_true(strncmp(s, "eta_", 4) == 0);
    s = strchr(s, '\n');
    assert_non_null(s);
    return s + 1;
}

/* --range: per factor and response the three level means, the range and
 * (eta_mean) the best level, against mean */
static void check_range(const study *st, double mean[MAX_F][N_RESP][3], const int *best)
{
    char *range = sc_read_file(DIR_T "/range.csv", NULL);
    const char *s = strchr(range, '\n');
    int f, i, j, l;
    assert_non_null(s);
    ++s;
    for (f = 0; f < st->n; ++f) {
        for (i = 0; i < N_RESP; ++i) {
            double v[5], lo = fmin(fmin(mean[f][i][0], mean[f][i][1]), mean[f][i][2]);
            double hi = fmax(fmax(mean[f][i][0], mean[f][i][1]), mean[f][i][2]), sc = fmax(fabs(lo), fabs(hi));
            const char *c = strchr(s, ',');
            assert_true(strncmp(s, st->name[f], strlen(st->name[f])) == 0);
            c = strchr(c + 1, ','); /* after factor,response */
            assert_non_null(c);
            for (j = 0; j < 4; ++j) {
                char *end;
                v[j] = strtod(c + 1, &end);
                c = end;
                assert_true(*c == ',');
            }
            for (l = 0; l < 3; ++l) {
                if (!close_abs_rel(v[l], mean[f][i][l], sc)) {
                    fail_msg("%s response %d level %d: mean %.9g, by hand %.9g", st->name[f], i, l + 1, v[l],
                             mean[f][i][l]);
                }
            }
            assert_true(close_abs_rel(v[3], hi - lo, sc));
            if (i == 3) {
                v[4] = strtod(c + 1, NULL);
                assert_true(v[4] == st->level[f][best[f]]);
            } else {
                assert_true(c[1] == '\n');
            }
            s = strchr(s, '\n') + 1;
        }
    }
    assert_true(*s == '\0');
    free(range);
}

static void check_study(const study *st)
{
    static double run[N_RUNS][MAX_COL], mean[MAX_F][N_RESP][3];
    double confirm[MAX_COL];
    int lv[N_RUNS][MAX_F], count[MAX_F][3], best[MAX_F];
    const int n_col = 1 + st->n + N_RESP;
    char args[512];
    const char *s;
    int r, f, g, l, i, j;
    assert_int_equal(system("mkdir -p " DIR_T), 0);
    snprintf(args, sizeof args, "%s --l18 --range " DIR_T "/range.csv", st->args);
    assert_int_equal(sc_run_cli(args, 1, out, sizeof out), 0);
    s = check_header(st);
    memset(count, 0, sizeof count);
    for (r = 0; r < N_RUNS; ++r) {
        s = parse_row(s, run[r], n_col);
        assert_true(run[r][0] == (double)(r + 1));
        for (f = 0; f < st->n; ++f) {
            lv[r][f] = level_of(st, f, run[r][1 + f]);
            ++count[f][lv[r][f]];
        }
    }
    assert_true(strncmp(s, "confirm,", 8) == 0);
    s = parse_row(s + 8, confirm + 1, n_col - 1);
    assert_true(*s == '\0');
    /* balance, and orthogonality of every pair of columns */
    for (f = 0; f < st->n; ++f) {
        for (l = 0; l < 3; ++l) {
            assert_int_equal(count[f][l], 6);
        }
        for (g = 0; g < f; ++g) {
            int pair[3][3] = {{0}};
            for (r = 0; r < N_RUNS; ++r) {
                ++pair[lv[r][f]][lv[r][g]];
            }
            for (l = 0; l < 3; ++l) {
                for (j = 0; j < 3; ++j) {
                    assert_int_equal(pair[l][j], 2);
                }
            }
        }
    }
    /* the responses of a combination are the same in every run of it */
    for (r = 0; r < N_RUNS; ++r) {
        for (j = 0; j < r; ++j) {
            if (memcmp(lv[j], lv[r], (size_t)st->n * sizeof lv[r][0]) == 0) {
                for (i = 0; i < N_RESP; ++i) {
                    assert_true(run[j][1 + st->n + i] == run[r][1 + st->n + i]);
                }
            }
        }
    }
    /* the analysis of means, by hand */
    for (f = 0; f < st->n; ++f) {
        for (i = 0; i < N_RESP; ++i) {
            for (l = 0; l < 3; ++l) {
                double sum = 0.0;
                for (r = 0; r < N_RUNS; ++r) {
                    sum += lv[r][f] == l ? run[r][1 + st->n + i] : 0.0;
                }
                mean[f][i][l] = sum / 6.0;
            }
        }
        best[f] = 0;
        for (l = 1; l < 3; ++l) {
            best[f] = mean[f][3][l] > mean[f][3][best[f]] ? l : best[f];
        }
    }
    check_range(st, mean, best);
    /* the confirmation run at the best levels; the same figures as a run
     * of that combination when the array has one */
    for (f = 0; f < st->n; ++f) {
        assert_true(confirm[1 + f] == st->level[f][best[f]]);
    }
    for (r = 0; r < N_RUNS && memcmp(lv[r], best, (size_t)st->n * sizeof best[0]) != 0; ++r) {
    }
    for (i = 0; r < N_RUNS && i < N_RESP; ++i) {
        assert_true(close_abs_rel(confirm[1 + st->n + i], run[r][1 + st->n + i], run[r][1 + st->n + i]));
    }
    /* stderr names the study */
    snprintf(args, sizeof args, "%s --l18", st->args);
    assert_int_equal(sc_run_cli(args, 2, err, sizeof err), 0);
    assert_non_null(strstr(err, "crankdamp doe: L18, 18 runs; best combination (highest mean eta_mean): "));
}

/* the description's [doe]: two factors, so the runs repeat combinations */
static void test_l18_two_factors(void **state)
{
    static const study st = {"doe tests/data/doe_lanchester.ini --torque main:100",
                             2,
                             {"viscosity_mm2_per_s", "ring_inertia_factor"},
                             {{100.0, 1000.0, 10000.0}, {0.5, 1.0, 2.0}}};
    (void)state;
    check_study(&st);
}

/* no [doe]: the seven default factors of --l18 (doe --help), levels
 * 1000, 1600, 2200 mm2/s and 0.85, 1, 1.15 */
static void test_l18_defaults(void **state)
{
    static const study st = {"doe tables/ruby70.ini",
                             7,
                             {"viscosity_mm2_per_s", "ring_inertia_factor", "front_stiffness_factor",
                              "radial_gap_factor", "axial_gap_factor", "convection_factor", "heat_path_factor"},
                             {{1000.0, 1600.0, 2200.0},
                              {0.85, 1.0, 1.15},
                              {0.85, 1.0, 1.15},
                              {0.85, 1.0, 1.15},
                              {0.85, 1.0, 1.15},
                              {0.85, 1.0, 1.15},
                              {0.85, 1.0, 1.15}}};
    (void)state;
    check_study(&st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_l18_two_factors),
        cmocka_unit_test(test_l18_defaults),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
