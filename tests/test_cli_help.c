/* test_cli_help.c - what a command's --help says it writes is what it
 * writes, through the binary:
 *
 *  - campbell, rainflow: the CSV header the help quotes is the first line
 *    of the command's stdout;
 *  - fatigue: the two headers quoted (stdout and --points) are those of
 *    the two CSVs;
 *  - frf: the header's pattern, freq_hz, <mass>_rad_per_nm and
 *    <mass>_phase_deg for every mass in description order,
 *    <section>_nm_per_nm for every elastic section, spelled out from the
 *    description's masses and connections as the loader reads them;
 *  - doe: stdout starts "run," and ends with the row 'confirm'; the --range
 *    header is the one the help gives;
 *  - report: the sections the help lists, in order, are the report's
 *    "## N Title" headings, all of them.
 *
 * Each help text is wrapped at its own width: the comparisons join its
 * lines.  Every help exits 0 and ends with the exit statuses.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "support_core.h"

#define DIR_T "build/test_cli_help"

static char help[1 << 16], out[1 << 20];

static int setup(void **state)
{
    (void)state;
    return system("mkdir -p " DIR_T) == 0 ? 0 : -1;
}

/* `crankdamp CMD --help` into help */
static void get_help(const char *cmd)
{
    char args[64];
    snprintf(args, sizeof args, "%s --help", cmd);
    assert_int_equal(sc_run_cli(args, 1, help, sizeof help), 0);
    assert_non_null(strstr(help, "\nExit status: 0 ok, 1 bad input"));
}

/* The text of help after `after`, up to (not including) `until`, with
 * every newline and the indentation after it joined away ("a,\n  b" ->
 * "a,b"; "a\nb" -> "a b"), into dst. */
static void quoted(const char *after, const char *until, char *dst, size_t cap)
{
    const char *s = strstr(help, after), *e;
    size_t n = 0;
    if (s == NULL) {
        fail_msg("the help has no '%s':\n%s", after, help);
    }
    s += strlen(after);
    e = strstr(s, until);
    assert_non_null(e);
    for (; s < e && n + 1u < cap; ++s) {
        if (*s == '\n') {
            while (s + 1 < e && s[1] == ' ') {
                ++s;
            }
            if (n > 0u && dst[n - 1u] != ',') {
                dst[n++] = ' ';
            }
            continue;
        }
        dst[n++] = *s;
    }
    dst[n] = '\0';
}

/* The first line of text into dst. */
static void first_line(const char *text, char *dst, size_t cap)
{
    size_t n = strcspn(text, "\n");
    assert_true(n < cap);
    memcpy(dst, text, n);
    dst[n] = '\0';
}

static void assert_header(const char *doc, const char *csv)
{
    char line[4096];
    first_line(csv, line, sizeof line);
    if (strcmp(doc, line) != 0) {
        fail_msg("the help says '%s', the CSV's header is '%s'", doc, line);
    }
}

static void test_campbell_rainflow(void **state)
{
    char doc[512];
    (void)state;
    get_help("campbell");
    quoted("CSV on stdout:\n\n  ", "\n\n", doc, sizeof doc);
    assert_int_equal(sc_run_cli("campbell tables/ruby70.ini", 1, out, sizeof out), 0);
    assert_header(doc, out);
    get_help("rainflow");
    quoted("CSV on stdout, header exactly:\n\n  ", "\n\n", doc, sizeof doc);
    assert_int_equal(sc_run_cli("rainflow tests/data/rainflow_astm.csv --column load", 1, out, sizeof out), 0);
    assert_header(doc, out);
}

static void test_fatigue(void **state)
{
    char doc[512];
    char *points;
    (void)state;
    get_help("fatigue");
    assert_int_equal(
        sc_run_cli("fatigue tests/data/fatigue_chain.ini --points " DIR_T "/points.csv", 1, out, sizeof out), 0);
    quoted("one row per section with a diameter:\n  ", "\ndamage_per_h:", doc, sizeof doc);
    assert_header(doc, out);
    quoted("one row per duty point and section,\n  ", "\nOn stderr:", doc, sizeof doc);
    points = sc_read_file(DIR_T "/points.csv", NULL);
    assert_header(doc, points);
    free(points);
}

static void test_frf(void **state)
{
    static char want[8192];
    cd_engine *e = sc_load_engine("tables/ruby70.ini");
    size_t n;
    int i;
    (void)state;
    get_help("frf");
    assert_non_null(strstr(help, "\n  freq_hz,<mass>_rad_per_nm,<mass>_phase_deg,...,<section>_nm_per_nm,...\n"));
    n = (size_t)snprintf(want, sizeof want, "freq_hz");
    for (i = 0; i < e->n_mass; ++i) {
        n += (size_t)snprintf(want + n, sizeof want - n, ",%s_rad_per_nm,%s_phase_deg", e->mass[i].name,
                              e->mass[i].name);
    }
    for (i = 0; i < e->n_conn; ++i) {
        if (e->conn[i].kind != CD_CONN_VISCOUS) {
            n += (size_t)snprintf(want + n, sizeof want - n, ",%s_nm_per_nm", e->conn[i].name);
        }
    }
    assert_true(n < sizeof want);
    assert_int_equal(sc_run_cli("frf tables/ruby70.ini --at crank1 --freq 10:12:1", 1, out, sizeof out), 0);
    assert_header(want, out);
    free(e);
}

static void test_doe(void **state)
{
    char doc[512];
    char *range;
    const char *last;
    size_t n;
    (void)state;
    get_help("doe");
    assert_non_null(strstr(help, "CSV on stdout: run,<factor>...,<responses>, one row per run"));
    assert_int_equal(sc_run_cli("doe tests/data/doe_lanchester.ini --sfa --torque main:100 --range " DIR_T
                                "/range.csv",
                                1, out, sizeof out),
                     0);
    assert_true(strncmp(out, "run,", 4) == 0);
    n = strlen(out);
    assert_true(n > 1u && out[n - 1u] == '\n');
    for (last = out + n - 1u; last > out && last[-1] != '\n'; --last) {
    }
    assert_true(strncmp(last, "confirm,", 8) == 0);
    quoted("--range CSV: ", " (analysis of means", doc, sizeof doc);
    range = sc_read_file(DIR_T "/range.csv", NULL);
    assert_header(doc, range);
    free(range);
}

static void test_report(void **state)
{
    char doc[1024];
    char *md, *item, *save = NULL;
    const char *at;
    int n_items = 0, n_headings = 0;
    (void)state;
    get_help("report");
    quoted("\nsections: ", ".\n", doc, sizeof doc);
    assert_int_equal(sc_run_cli("report tables/ruby70.ini -o " DIR_T "/r.md --no-plot", 1, out, sizeof out), 0);
    md = sc_read_file(DIR_T "/r.md", NULL);
    at = md;
    for (item = strtok_r(doc, ",", &save); item != NULL; item = strtok_r(NULL, ",", &save)) {
        char heading[128];
        const char *h;
        while (*item == ' ') {
            ++item;
        }
        snprintf(heading, sizeof heading, "\n## %s\n", item);
        h = strstr(at, heading);
        if (h == NULL) {
            fail_msg("the help's section '%s' is not the report's next heading", item);
        }
        at = h + 1;
        ++n_items;
    }
    for (at = strstr(md, "\n## "); at != NULL; at = strstr(at + 1, "\n## ")) {
        ++n_headings;
    }
    assert_int_equal(n_items, 8);
    assert_int_equal(n_headings, n_items);
    free(md);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_campbell_rainflow),
        cmocka_unit_test(test_fatigue),
        cmocka_unit_test(test_frf),
        cmocka_unit_test(test_doe),
        cmocka_unit_test(test_report),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
