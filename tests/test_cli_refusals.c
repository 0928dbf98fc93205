/* test_cli_refusals.c - the refusals the commands make after their
 * options parsed (combinations and values only the description can judge),
 * through the binary: each one's exit status (2 bad usage, 1 bad input),
 * its message as the CLI words it ("crankdamp CMD: WHAT: message" and the
 * usage line; "FILE: field: message"), and nothing on stdout.  And every
 * command that writes its result to stdout fails with 1 on a full disk
 * (/dev/full), naming stdout, instead of exiting 0 with the result lost.
 * And --torque's mass given by its index is the mass of that name.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "support_core.h"

#define DIR_T "build/test_cli_refusals"

static char out_buf[1 << 16], err_buf[1 << 16];

/* `CRANKDAMP ARGS` with stdout into out_buf and stderr into err_buf (the
 * stdout redirection may be overridden in ARGS); the exit status */
static int run(const char *args)
{
    const char *exe = getenv("CRANKDAMP");
    char cmd[2048];
    FILE *p, *f;
    size_t n;
    int st;
    assert_non_null(exe);
    snprintf(cmd, sizeof cmd, "'%s' %s 2>%s/err.txt", exe, args, DIR_T);
    p = popen(cmd, "r");
    assert_non_null(p);
    n = fread(out_buf, 1, sizeof out_buf - 1u, p);
    out_buf[n] = '\0';
    while (fread(err_buf, 1, sizeof err_buf, p) > 0u) {
        /* the rest of a long stdout read to its end (no SIGPIPE) */
    }
    st = pclose(p);
    f = fopen(DIR_T "/err.txt", "r");
    assert_non_null(f);
    n = fread(err_buf, 1, sizeof err_buf - 1u, f);
    err_buf[n] = '\0';
    fclose(f);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int setup(void **state)
{
    (void)state;
    return system("mkdir -p " DIR_T) == 0 ? 0 : -1;
}

typedef struct {
    const char *args;
    int status;
    const char *message; /* the first line of stderr, from its start */
} refusal;

#define R70 "tables/ruby70.ini"
#define BARE "tests/data/eng_bare.csv"

static void test_refusals(void **state)
{
    static const refusal cases[] = {
        /* sim: the torque's three fields, --duty alone, its two seconds, a cylinder of the engine */
        {"sim " R70 " --torque crank1:100 --seconds 0.01", 2,
         "crankdamp sim: --torque: expected MASS:AMP_NM:FREQ_HZ, got 'crank1:100'\n"},
        {"sim " R70 " --torque :100:5 --seconds 0.01", 2, "crankdamp sim: --torque: expected MASS:AMP_NM:FREQ_HZ, got ':100:5'\n"},
        {"sim " R70 " --torque crank1::5 --seconds 0.01", 2,
         "crankdamp sim: --torque: expected MASS:AMP_NM:FREQ_HZ, got 'crank1::5'\n"},
        {"sim " R70 " --torque crank1:abc:5 --seconds 0.01", 2,
         "crankdamp sim: --torque: expected MASS:AMP_NM:FREQ_HZ, got 'crank1:abc:5'\n"},
        {"sim " R70 " --torque crank1:100:5x --seconds 0.01", 2,
         "crankdamp sim: --torque: expected MASS:AMP_NM:FREQ_HZ, got 'crank1:100:5x'\n"},
        {"sim " R70 " --duty tests/data/fatigue_duty.csv --rpm 1000 --seconds 3", 2,
         "crankdamp sim: --duty: takes its speeds and loads from the CSV: no --rpm, --load, --torque or --out "
         "with it\n"},
        {"sim " R70 " --duty tests/data/fatigue_duty.csv --seconds 1", 2,
         "crankdamp sim: --seconds: 1 s: --duty needs at least 2 (the rates of the last second after one of "
         "settling)\n"},
        {"sim " R70 " --misfire 9 --rpm 1000 --load 1 --seconds 0.01", 2,
         "crankdamp sim: --misfire: cylinder 9, but the engine has 6 cylinders\n"},
        /* doe: the ring is no place for the excitation */
        {"doe tests/data/doe_lanchester.ini --sfa --torque damper_ring:100", 2,
         "crankdamp doe: --torque: expected MASS:AMP_NM with a mass of the shaft (not the ring), got "
         "'damper_ring:100'\n"},
        /* report: --torque's form and mass, --rpm's order, a bare CSV's speeds, a step too fine */
        {"report " R70 " -o " DIR_T "/never.md --torque crank1", 2,
         "crankdamp report: --torque: 'crank1' is not MASS:AMP_NM\n"},
        {"report " R70 " -o " DIR_T "/never.md --torque nosuch:100", 2,
         "crankdamp report: --torque: no shaft mass 'nosuch' in " R70 "\n"},
        {"report " R70 " -o " DIR_T "/never.md --rpm 5:1", 2,
         "crankdamp report: --rpm: '5:1' is not A:B with 0 < A <= B\n"},
        {"report " BARE " -o " DIR_T "/never.md --torque crank:100", 2,
         "crankdamp report: --rpm: " BARE " has no speed range (a bare CSV): give --rpm A:B\n"},
        {"report " R70 " -o " DIR_T "/never.md --step 0.01", 2,
         "crankdamp report: --step: 0.01 rpm gives more than 20000 speeds\n"},
        /* excitation: one kind of table */
        {"excitation " R70 " --rpm 1000 --summary --orders", 2, "crankdamp excitation: --summary: excludes --orders\n"},
        /* fatigue: a bare mass-elastic CSV has no cylinders to excite it */
        {"fatigue " BARE " --duty tests/data/fatigue_duty.csv", 1,
         BARE ": cylinders: fatigue needs an engine with cylinders\n"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const refusal *c = &cases[i];
        int rc = run(c->args);
        if (rc != c->status || strncmp(err_buf, c->message, strlen(c->message)) != 0 || out_buf[0] != '\0') {
            fail_msg("%s: exit %d (want %d), stdout '%.80s', stderr:\n%s\nwant:\n%s", c->args, rc, c->status,
                     out_buf, err_buf, c->message);
        }
        /* a usage error ends with the command's usage and the hint */
        if (c->status == 2) {
            char hint[64], *cmd_end = strchr(c->args, ' ');
            snprintf(hint, sizeof hint, "(crankdamp %.*s --help for more)\n", (int)(cmd_end - c->args), c->args);
            assert_non_null(strstr(err_buf, "\nusage: crankdamp "));
            assert_non_null(strstr(err_buf, hint));
        }
    }
    /* report's refusals come before any file is made */
    assert_int_equal(system("test ! -e " DIR_T "/never.md"), 0);
}

/* Every command with its result on stdout, into /dev/full: exit 1 and
 * stdout named as what failed. */
static void test_stdout_full(void **state)
{
    static const char *const cases[] = {
        "modes " R70,
        "campbell " R70,
        "excitation " R70 " --rpm 1000",
        "frf " R70 " --at crank1 --freq 10:12:1",
        /* more rows than one buffer of frf holds: the write that fails is a middle one */
        "frf " R70 " --at crank1 --freq 1:2000:0.5",
        "fatigue tests/data/fatigue_chain.ini",
        "rainflow tests/data/rainflow_astm.csv --column load",
        "doe tests/data/doe_lanchester.ini --sfa --torque main:100",
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char args[512], want[128];
        const char *sp = strchr(cases[i], ' ');
        int rc;
        snprintf(args, sizeof args, "%s > /dev/full", cases[i]);
        rc = run(args);
        snprintf(want, sizeof want, "crankdamp %.*s: stdout: write failed", (int)(sp - cases[i]), cases[i]);
        if (rc != 1 || strstr(err_buf, want) == NULL) {
            fail_msg("%s: exit %d (want 1), stderr:\n%s\nwant '%s'", args, rc, err_buf, want);
        }
        /* and the same command to a pipe succeeds: the failure is the disk's */
        assert_int_equal(run(cases[i]), 0);
        assert_true(strlen(out_buf) > 0u);
    }
}

/* --torque MASS:AMP_NM takes a mass by name or by its 0-based index in
 * the description (the loader's order): the same sweep either way; the
 * ring's index and one past the last mass refused as the names are. */
static void test_torque_by_index(void **state)
{
    static char by_name[1 << 16];
    cd_engine *e = sc_load_engine(R70);
    char args[256];
    int crank1, ring = e->damper.ring, k;
    (void)state;
    for (crank1 = 0; crank1 < e->n_mass && strcmp(e->mass[crank1].name, "crank1") != 0; ++crank1) {
    }
    assert_true(crank1 < e->n_mass && e->damper.present);
    assert_int_equal(run("sweep " R70 " --torque crank1:150 --rpm 1500:1550:25 --load 1"), 0);
    memcpy(by_name, out_buf, sizeof by_name);
    assert_true(strlen(by_name) > 100u);
    snprintf(args, sizeof args, "sweep " R70 " --torque %d:150 --rpm 1500:1550:25 --load 1", crank1);
    assert_int_equal(run(args), 0);
    assert_string_equal(out_buf, by_name);
    for (k = 0; k < 2; ++k) {
        char want[128];
        const int idx = k == 0 ? ring : e->n_mass;
        snprintf(args, sizeof args, "sweep " R70 " --torque %d:150 --rpm 1500:1550:25 --load 1", idx);
        snprintf(want, sizeof want, "crankdamp sweep: --torque: no shaft mass '%d' in " R70 "\n", idx);
        assert_int_equal(run(args), 2);
        assert_true(strncmp(err_buf, want, strlen(want)) == 0);
    }
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_stdout_full),
        cmocka_unit_test(test_torque_by_index),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
