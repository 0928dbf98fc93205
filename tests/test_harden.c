/* test_harden.c - a hostile or careless user against the command line
 * (through the binary when CRANKDAMP names it) and the readers and writers
 * below it: every input that once hung a command, made it compute NaN,
 * clamp silently, destroy an unrelated file, leave a temporary, write C
 * that a path could inject into, or echo control bytes, now gets a clear
 * refusal or a complete output.
 *
 * Judged from outside: exit statuses, what is on the disk afterwards,
 * whether the C compiler takes the generated files, and byte patterns. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cd_err.h"
#include "engine.h"
#include "gen_tables.h"
#include "outfile.h"

#define RUBY "tables/ruby70.ini"

static char out_buf[65536];

/* Run a shell command line (printf-style) with a 60 s limit; its stdout
 * and stderr into out_buf; returns the exit status (124: timed out). */
static int run(const char *fmt, ...)
{
    char cmd[8192], line[9000];
    va_list ap;
    FILE *p;
    size_t n;
    int st;
    va_start(ap, fmt);
    (void)vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    (void)snprintf(line, sizeof line, "timeout 60 sh -c '%s' 2>&1", cmd);
    p = popen(line, "r");
    assert_non_null(p);
    n = fread(out_buf, 1, sizeof out_buf - 1u, p);
    out_buf[n] = '\0';
    st = pclose(p);
    assert_true(WIFEXITED(st));
    return WEXITSTATUS(st);
}

static const char *exe(void)
{
    const char *e = getenv("CRANKDAMP");
    if (e == NULL) {
        skip();
    }
    return e;
}

static void scratch(char *dir)
{
    strcpy(dir, "/tmp/cd_test_harden_XXXXXX");
    assert_non_null(mkdtemp(dir));
}

static void drop(const char *dir)
{
    (void)run("rm -rf \"%s\"", dir);
}

/* ---- hangs, NaN and silent clamps: refused, naming the option --------- */

static void test_options_refused(void **state)
{
    static const struct {
        const char *args, *says;
    } cases[] = {
        {"sim " RUBY " --seconds 0.01 --load 0.5 --rpm 1e-300", "--rpm: 1e-300 is out of range"},
        {"sim " RUBY " --seconds 0.01 --load 0.5 --rpm 100000", "--rpm: 100000 is out of range"},
        {"sim " RUBY " --seconds 0.01 --load 0.5 --rpm 2000 --air-temp -300", "--air-temp"},
        {"sim " RUBY " --seconds 0.01 --load 0.5 --rpm 2000 --engine-temp 1e300", "--engine-temp"},
        {"sim " RUBY " --seconds 0.01 --load 0.5 --rpm 2000 --oil-temp 900", "--oil-temp"},
        {"sim " RUBY " --seconds 0.01 --torque crank1:1e200:1", "--torque: amplitude"},
        {"sim " RUBY " --seconds 0.01 --torque crank1:1:1e300", "--torque: frequency"},
        {"sim " RUBY " --seconds 0.01 --torque crank1:1:1e-300", "--torque: frequency"},
        {"sim " RUBY " --seconds 0.01 --load 0.5 --rpm 2000 --every 1e20", "--every"},
        {"sweep " RUBY " --step 1e-300", "--step: 1e-300 rpm gives more than"},
        {"sweep " RUBY " --to 1e300", "--step: 25 rpm gives more than"},
    };
    const char *x = exe();
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        int rc = run("\"%s\" %s", x, cases[i].args);
        if (rc != 2 || strstr(out_buf, cases[i].says) == NULL) {
            print_error("%s: exit %d: %s\n", cases[i].args, rc, out_buf);
        }
        assert_int_equal(rc, 2);
        assert_non_null(strstr(out_buf, cases[i].says));
    }
}

/* A speed above the tables' limit runs clamped, and says so: the summary
 * gives the speed the core ran at, not the one asked for. */
static void test_rpm_clamped(void **state)
{
    const char *x = exe();
    (void)state;
    assert_int_equal(run("\"%s\" sim " RUBY " --seconds 0.01 --load 0.5 --rpm 2900", x), 0);
    assert_non_null(strstr(out_buf, "warning: --rpm 2900 is above the tables' speed limit 2875"));
    assert_non_null(strstr(out_buf, "2875.0 rpm (clamped from --rpm)"));
    assert_null(strstr(out_buf, "2900.0 rpm"));
}

/* A description at the edge of every bound still generates tables in
 * bounded time, and the tables are finite (gen_check). */
static void test_speed_range_edge(void **state)
{
    char dir[64];
    const char *x = exe();
    (void)state;
    scratch(dir);
    assert_int_equal(run("sed \"s/^speed_max_rpm.*/speed_max_rpm = 30000/\" " RUBY
                         " > %s/wide.ini && cp tables/ruby70_mass_elastic.csv %s/",
                         dir, dir),
                     0);
    assert_int_equal(run("\"%s\" tables %s/wide.ini -o %s --quiet", x, dir, dir), 0);
    drop(dir);
}

/* ---- outputs: complete or absent, never redirected ------------------------ */

static void test_sim_out(void **state)
{
    char dir[64], longname[400];
    const char *x = exe();
    struct stat st;
    (void)state;
    scratch(dir);
    /* a path past the old 271-character buffer, whose first 271
     * characters are an unrelated file: that file must survive */
    memset(longname, 'f', 244);
    longname[244] = '\0';
    assert_int_equal(run("echo precious > %s/%s", dir, longname), 0);
    assert_int_equal(run("\"%s\" sim " RUBY " --rpm 2000 --load 0.5 --seconds 0.005 "
                         "--out %s/%sgggggggggg",
                         x, dir, longname),
                     0);
    assert_int_equal(run("cat %s/%s", dir, longname), 0);
    assert_string_equal(out_buf, "precious\n");
    assert_int_equal(run("head -c 4 %s/%sgggggggggg", dir, longname), 0);
    assert_string_equal(out_buf, "t_s,");
    /* a symbolic link is followed: the link stays, its file is replaced */
    assert_int_equal(run("echo old > %s/target && ln -s target %s/link", dir, dir), 0);
    assert_int_equal(run("\"%s\" sim " RUBY " --rpm 2000 --load 0.5 --seconds 0.005 --out %s/link",
                         x, dir),
                     0);
    assert_int_equal(lstat(strcat(strcpy(longname, dir), "/link"), &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_int_equal(run("head -c 4 %s/target", dir), 0);
    assert_string_equal(out_buf, "t_s,");
    /* --out - streams the CSV on stdout, the summary on stderr */
    assert_int_equal(run("\"%s\" sim " RUBY " --rpm 2000 --load 0.5 --seconds 0.005 --out - "
                         "2>/dev/null | head -c 4", x),
                     0);
    assert_string_equal(out_buf, "t_s,");
    /* a write failure names its reason, exits non-zero, and a signal
     * leaves no temporary */
    assert_int_equal(run("\"%s\" sim " RUBY " --rpm 2000 --load 0.5 --seconds 0.005 --out /dev/full",
                         x),
                     1);
    assert_non_null(strstr(out_buf, "No space left on device"));
    /* the signal once the run has started writing (its warning seen; up
     * to 50 s, so that a slow build or a busy machine does not decide) */
    (void)run("\"%s\" sim " RUBY " --rpm 2000 --load 0.5 --seconds 3600 --out %s/big.csv 2> %s/err & "
              "p=$!; i=0; while [ $i -lt 500 ] && ! grep -q \"will hold\" %s/err; do sleep 0.1; i=$((i+1)); done; "
              "kill -TERM $p; wait; cat %s/err",
              x, dir, dir, dir, dir);
    assert_non_null(strstr(out_buf, "warning: --out will hold"));
    assert_int_equal(run("ls -A %s | grep -v -e ^fff -e ^link$ -e ^target$ -e ^err$", dir), 1);
    assert_string_equal(out_buf, "");
    drop(dir);
}

/* Every command's stdout to a full disk: exit non-zero, with the reason. */
static void test_stdout_full(void **state)
{
    static const char *const cmds[] = {
        "modes " RUBY, "excitation " RUBY " --rpm 2000", "viscosity " RUBY,
        "sweep " RUBY " --step 200", "campbell " RUBY,
        "sim " RUBY " --rpm 2000 --load 0.5 --seconds 0.005", "--version"};
    const char *x = exe();
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cmds / sizeof cmds[0]; ++i) {
        int rc = run("\"%s\" %s > /dev/full", x, cmds[i]);
        if (rc != 1) {
            print_error("%s: exit %d: %s\n", cmds[i], rc, out_buf);
        }
        assert_int_equal(rc, 1);
        assert_non_null(strstr(out_buf, "stdout: write failed"));
    }
}

/* tables -o: DIR created; a name that is no C identifier made one; a path
 * with a comment end and a newline cannot inject a declaration; a header
 * of another generation is refused by the source at compile time. */
static void test_tables_out(void **state)
{
    char dir[64];
    const char *x = exe();
    (void)state;
    scratch(dir);
    assert_int_equal(run("mkdir -p \"%s/x*/\nextern int injected; /*\" && "
                         "cp " RUBY " \"%s/x*/\nextern int injected; /*/2.0L.ini\" && "
                         "cp tables/ruby70_mass_elastic.csv \"%s/x*/\nextern int injected; /*/\"",
                         dir, dir, dir),
                     0);
    assert_int_equal(run("\"%s\" tables \"%s/x*/\nextern int injected; /*/2.0L.ini\" -o %s/new "
                         "--quiet --a2l",
                         x, dir, dir),
                     0);
    assert_non_null(strstr(out_buf, "named 'e_2_0l'"));
    assert_int_equal(run("cc -std=c99 -Wall -Wextra -Werror -Icore -I%s/new -c %s/new/cd_e_2_0l.c "
                         "-o %s/t.o",
                         dir, dir, dir),
                     0);
    /* the declaration the path carries does not exist in the header */
    assert_int_equal(run("printf \"#include \\\"cd_e_2_0l.h\\\"\\nint probe(void);\\n"
                         "int probe(void) { return injected; }\\n\" > %s/p.c && "
                         "cc -std=c99 -Icore -I%s/new -c %s/p.c -o %s/p.o",
                         dir, dir, dir, dir),
                     1);
    assert_int_equal(run("grep -c \"^extern int injected\" %s/new/*", dir), 1);
    /* a pair of two generations does not compile */
    assert_int_equal(run("mkdir %s/v2 && cp tables/ruby70_mass_elastic.csv %s/v2/ && "
                         "sed \"s/^step_s.*/step_s = 4e-5/\" " RUBY " > %s/v2/ruby70.ini && "
                         "\"%s\" tables " RUBY " -o %s/g1 --quiet && "
                         "\"%s\" tables %s/v2/ruby70.ini -o %s/g2 --quiet && "
                         "cp %s/g1/cd_ruby70.h %s/g2/",
                         dir, dir, dir, x, dir, x, dir, dir, dir, dir),
                     0);
    assert_int_equal(run("cc -std=c99 -Icore -I%s/g2 -c %s/g2/cd_ruby70.c -o %s/m.o", dir, dir, dir),
                     1);
    assert_non_null(strstr(out_buf, "is not the header generated with"));
    /* no parent: a clear refusal */
    assert_int_equal(run("\"%s\" tables " RUBY " -o %s/no/such", x, dir), 2);
    assert_non_null(strstr(out_buf, "nor one its parent could hold"));
    /* a description that fails leaves no new DIR */
    assert_int_equal(run("\"%s\" tables tests/data/eng_good_trace.csv -o %s/made", x, dir), 1);
    assert_int_equal(run("test -e %s/made", dir), 1);
    assert_int_equal(run("ls -A %s/new %s/g1 %s/g2 | grep \"^[.]\"", dir, dir, dir), 1);
    drop(dir);
}

/* The escapes themselves, byte for byte. */
static void test_escapes(void **state)
{
    char out[256];
    (void)state;
    assert_string_equal(gen_comment_text("a*/b/*c\nd\\?\?/", out, sizeof out),
                        "a\\x2a/b\\x2f*c\\x0ad\\x5c\\x3f?/");
    assert_string_equal(gen_a2l_text("a\"b\\c\x01", out, sizeof out), "a_b_c_");
}

/* The writer itself: what it refuses, and that an abort or a failed
 * pair leaves the destination as it was and no temporary. */
static void test_outfile(void **state)
{
    char dir[64], a[128], b[128];
    cd_outfile o, p;
    cd_err err;
    (void)state;
    scratch(dir);
    memset(&err, 0, sizeof err);
    assert_int_not_equal(cd_out_open(&o, dir, &err), 0);
    assert_non_null(strstr(err.msg, "is a directory"));
    assert_int_not_equal(cd_out_open(&o, "", &err), 0);
    (void)snprintf(a, sizeof a, "%s/dangling", dir);
    assert_int_equal(symlink("no-such-file", a), 0);
    assert_int_not_equal(cd_out_open(&o, a, &err), 0);
    assert_non_null(strstr(err.msg, "symbolic link to a missing"));
    /* abort: the old content stays, the temporary goes */
    (void)snprintf(a, sizeof a, "%s/keep", dir);
    assert_int_equal(run("echo old > %s", a), 0);
    assert_int_equal(cd_out_open(&o, a, &err), 0);
    assert_true(o.tmp[0] != '\0');
    fputs("new\n", o.f);
    cd_out_abort(&o);
    assert_int_equal(run("cat %s; ls -A %s | grep -c \"^[.]\"", a, dir), 1);
    assert_string_equal(out_buf, "old\n0\n");
    /* a read-only file is not replaced (as fopen would not write it) */
    if (geteuid() != 0) {
        assert_int_equal(chmod(a, 0444), 0);
        assert_int_not_equal(cd_out_open(&o, a, &err), 0);
        assert_non_null(strstr(err.msg, "Permission denied"));
        assert_int_equal(chmod(a, 0644), 0);
    }
    /* a pair: both renamed */
    (void)snprintf(b, sizeof b, "%s/second", dir);
    assert_int_equal(cd_out_open(&o, a, &err), 0);
    assert_int_equal(cd_out_open(&p, b, &err), 0);
    fputs("one\n", o.f);
    fputs("two\n", p.f);
    assert_int_equal(cd_out_commit_pair(&o, &p, &err), 0);
    assert_int_equal(run("cat %s %s", a, b), 0);
    assert_string_equal(out_buf, "one\ntwo\n");
    /* "-" is stdout, never closed by the writer */
    assert_int_equal(cd_out_open(&o, "-", &err), 0);
    assert_true(o.is_stdout && o.f == stdout);
    assert_int_equal(cd_out_commit(&o, &err), 0);
    /* mkdir: an existing file is no directory; an existing folder is fine */
    assert_int_not_equal(cd_out_mkdir(a, &err), 0);
    assert_int_equal(cd_out_mkdir(dir, &err), 0);
    drop(dir);
}

/* ---- readers ---------------------------------------------------------------- */

static void test_readers(void **state)
{
    char dir[64], path[128];
    cd_engine *e = calloc(1, sizeof *e);
    cd_err err;
    char *buf = NULL;
    size_t len = 0;
    FILE *mem;
    (void)state;
    assert_non_null(e);
    (void)alarm(30); /* a reader that blocks on the FIFO fails, not hangs */
    scratch(dir);
    /* a FIFO and a directory are refused at once, by name */
    (void)snprintf(path, sizeof path, "%s/fifo", dir);
    assert_int_equal(mkfifo(path, 0600), 0);
    assert_int_not_equal(engine_load(path, e, &err), 0);
    assert_non_null(strstr(err.msg, "FIFO"));
    assert_int_not_equal(engine_load(dir, e, &err), 0);
    assert_non_null(strstr(err.msg, "directory"));
    /* a BOM before an INI: still an INI */
    assert_int_equal(run("printf \"\\357\\273\\277\" > %s/bom.ini && cat " RUBY " >> %s/bom.ini && "
                         "cp tables/ruby70_mass_elastic.csv %s/",
                         dir, dir, dir),
                     0);
    (void)snprintf(path, sizeof path, "%s/bom.ini", dir);
    memset(e, 0, sizeof *e);
    assert_int_equal(engine_load(path, e, &err), 0);
    assert_int_equal(e->csv_only, 0);
    assert_int_equal(e->n_cyl, 6);
    /* control bytes of an input are escaped in the message */
    memset(&err, 0, sizeof err);
    (void)cd_err_set(&err, "f\x1b[2J.ini", 3, "k\x07", "'%s' bad", "v\rw\xc3\xa9\xff");
    mem = open_memstream(&buf, &len);
    assert_non_null(mem);
    cd_err_print(&err, mem);
    assert_int_equal(fclose(mem), 0);
    assert_string_equal(buf, "f\\x1b[2J.ini:3: k\\x07: 'v\\x0dw\xc3\xa9\\xff' bad\n");
    free(buf);
    free(e);
    drop(dir);
    (void)alarm(0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options_refused), cmocka_unit_test(test_rpm_clamped),
        cmocka_unit_test(test_speed_range_edge),
        cmocka_unit_test(test_sim_out),         cmocka_unit_test(test_stdout_full),
        cmocka_unit_test(test_tables_out),      cmocka_unit_test(test_escapes),
        cmocka_unit_test(test_outfile),
        cmocka_unit_test(test_readers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
