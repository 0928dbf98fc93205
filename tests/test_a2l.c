/* test_a2l.c - the ASAP2 file of `crankdamp tables --a2l` (tools/gen/gen_a2l.c)
 * read back by a small grammar check written here: every /begin has its
 * /end, every COMPU_METHOD, COMPU_VTAB and RECORD_LAYOUT that an object
 * names is defined, every MEASUREMENT's conversion gives phys = raw / 2^q
 * for the Q format of that output on sample raw values, and every offset of
 * a SYMBOL_LINK is the offset the Cortex-M compiler itself gives the member
 * (a C file of compile-time checks built with arm-none-eabi-gcc). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support_a2l.h"
#include "support_core.h"

#include "gen_a2l.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_NAMES 256

/* the file as tokens: the tests' reader (tests/support_a2l.c) */
typedef sa_file a2l_file;

static void load(a2l_file *a, const char *path)
{
    sa_load(a, path);
}

static int is(const a2l_file *a, int i, const char *s)
{
    return sa_is(a, i, s);
}

/* /begin X ... /end X nest properly and the file is one PROJECT. */
static void check_blocks(const a2l_file *a)
{
    const char *stack[32];
    int depth = 0, i;
    assert_true(is(a, 0, "ASAP2_VERSION") && is(a, 1, "1") && is(a, 2, "71"));
    for (i = 0; i < a->n; ++i) {
        if (is(a, i, "/begin")) {
            assert_true(depth < 32 && i + 1 < a->n);
            stack[depth++] = a->tok[i + 1];
        } else if (is(a, i, "/end")) {
            assert_true(depth > 0 && i + 1 < a->n);
            if (strcmp(stack[depth - 1], a->tok[i + 1]) != 0) {
                print_error("/end %s closes /begin %s\n", a->tok[i + 1], stack[depth - 1]);
                fail();
            }
            --depth;
        }
    }
    assert_int_equal(depth, 0);
    assert_true(is(a, 3, "/begin") && is(a, 4, "PROJECT"));
}

typedef struct {
    const char *name[MAX_NAMES];
    int n;
} name_set;

static void collect(const a2l_file *a, const char *kind, name_set *s)
{
    int i;
    s->n = 0;
    for (i = 0; i + 2 < a->n; ++i) {
        if (is(a, i, "/begin") && is(a, i + 1, kind)) {
            assert_true(s->n < MAX_NAMES);
            s->name[s->n++] = a->tok[i + 2];
        }
    }
}

static int has(const name_set *s, const char *name)
{
    int i;
    for (i = 0; i < s->n; ++i) {
        if (strcmp(s->name[i], name) == 0) {
            return 1;
        }
    }
    return 0;
}

static void must_have(const name_set *s, const char *name, const char *what)
{
    if (strcmp(name, "NO_COMPU_METHOD") != 0 && !has(s, name)) {
        print_error("%s '%s' is referenced but not defined\n", what, name);
        fail();
    }
}

/* Every reference resolves; returns the number of MEASUREMENTs. */
static int check_references(const a2l_file *a)
{
    name_set cm, vtab, rl;
    int i, n_meas = 0;
    collect(a, "COMPU_METHOD", &cm);
    collect(a, "COMPU_VTAB", &vtab);
    collect(a, "RECORD_LAYOUT", &rl);
    for (i = 0; i + 9 < a->n; ++i) {
        if (!is(a, i, "/begin")) {
            continue;
        }
        if (is(a, i + 1, "MEASUREMENT")) {
            /* Name LongId Datatype Conversion Resolution Accuracy Lower Upper */
            must_have(&cm, a->tok[i + 5], "COMPU_METHOD");
            ++n_meas;
        } else if (is(a, i + 1, "CHARACTERISTIC")) {
            /* Name LongId Type Address Deposit MaxDiff Conversion Lower Upper */
            must_have(&rl, a->tok[i + 6], "RECORD_LAYOUT");
            must_have(&cm, a->tok[i + 8], "COMPU_METHOD");
        } else if (is(a, i + 1, "AXIS_DESCR")) {
            /* Attribute InputQuantity Conversion MaxAxisPoints Lower Upper */
            must_have(&cm, a->tok[i + 4], "COMPU_METHOD");
        }
    }
    for (i = 0; i + 1 < a->n; ++i) {
        if (is(a, i, "COMPU_TAB_REF")) {
            must_have(&vtab, a->tok[i + 1], "COMPU_VTAB");
        }
    }
    return n_meas;
}

/* The Q format an output of that name has (the generator's choice). */
static int q_of(const cd_gen *g, const char *name)
{
    static const struct {
        const char *prefix;
        size_t off;
    } map[] = {
        {"angle_rad.", offsetof(cd_gen, q_angle)},        {"speed_rad_per_s.", offsetof(cd_gen, q_speed)},
        {"torque_nm.", offsetof(cd_gen, q_torque)},       {"stress_pa.", offsetof(cd_gen, q_stress)},
        {"ring_angle_rad", offsetof(cd_gen, q_angle)},    {"ring_speed", offsetof(cd_gen, q_speed)},
        {"damper_rel_angle", offsetof(cd_gen, q_angle)},  {"damper_rel_speed", offsetof(cd_gen, q_speed)},
        {"damper_torque", offsetof(cd_gen, q_input)},     {"damper_power", offsetof(cd_gen, q_power)},
        {"damper_coef", offsetof(cd_gen, q_coef)},        {"oil_temp", offsetof(cd_gen, q_temp)},
        {"oil_eta", offsetof(cd_gen, q_eta)},             {"gap_radial", offsetof(cd_gen, q_gap)},
        {"sma_fraction", offsetof(cd_gen, q_load)},
    };
    size_t i;
    for (i = 0; i < sizeof map / sizeof map[0]; ++i) {
        if (strncmp(name, map[i].prefix, strlen(map[i].prefix)) == 0) {
            return *(const int *)(const void *)((const char *)g + map[i].off);
        }
    }
    return INT32_MIN; /* not a Q-format value (flags, phase) */
}

/* The conversion of every MEASUREMENT gives raw / 2^q on sample values. */
static int check_conversions(const a2l_file *a, const cd_gen *g)
{
    static const double raw[] = {1.0, -1.0, 12345.0, -987654.0, 2147483647.0, -2147483647.0};
    int i, j, k, checked = 0;
    for (i = 0; i + 5 < a->n; ++i) {
        int q;
        if (!(is(a, i, "/begin") && is(a, i + 1, "MEASUREMENT"))) {
            continue;
        }
        q = q_of(g, a->tok[i + 2]);
        if (q == INT32_MIN) {
            continue;
        }
        assert_string_equal(a->tok[i + 4], "SLONG");
        for (j = 0; j + 5 < a->n; ++j) {
            if (is(a, j, "/begin") && is(a, j + 1, "COMPU_METHOD") && is(a, j + 2, a->tok[i + 5])) {
                break;
            }
        }
        assert_true(j + 5 < a->n);
        assert_string_equal(a->tok[j + 4], "LINEAR");
        for (k = j; k + 2 < a->n && !is(a, k, "COEFFS_LINEAR"); ++k) {
        }
        assert_true(k + 2 < a->n);
        {
            double ca = strtod(a->tok[k + 1], NULL), cb = strtod(a->tok[k + 2], NULL);
            size_t s;
            for (s = 0; s < sizeof raw / sizeof raw[0]; ++s) {
                double want = ldexp(raw[s], -q), got = ca * raw[s] + cb;
                if (fabs(got - want) > 1e-15 * fabs(want)) {
                    print_error("%s: raw %.0f gives %.17g, Q%d gives %.17g\n", a->tok[i + 2], raw[s],
                                got, q, want);
                    fail();
                }
            }
        }
        ++checked;
    }
    return checked;
}

/* The C expression of the member a MEASUREMENT or CHARACTERISTIC names. */
static void member_of(const cd_gen *g, const char *name, char *out, size_t cap)
{
    const char *dot = strchr(name, '.');
    char id[2 * 64 + 2];
    int i;
    if (strncmp(name, "flag_", 5) == 0) {
        snprintf(out, cap, "flags");
        return;
    }
    if (dot == NULL) {
        snprintf(out, cap, "%s", name);
        return;
    }
    for (i = 0; i < g->ssm.n_dof; ++i) {
        sa_ident("", g->mass_name[i], id, sizeof id);
        if (strcmp(dot, id) == 0) {
            snprintf(out, cap, "%.*s[%d]", (int)(dot - name), name, i);
            return;
        }
    }
    for (i = 0; i < g->n_section; ++i) {
        sa_ident("", g->section_name[i], id, sizeof id);
        if (strcmp(dot, id) == 0) {
            snprintf(out, cap, "%.*s[%d]", (int)(dot - name), name, i);
            return;
        }
    }
    print_error("%s names no mass or section\n", name);
    fail();
}

/* Every SYMBOL_LINK offset against offsetof as arm-none-eabi-gcc lays the
 * structs out: a file of array sizes that are negative when wrong. */
static void check_offsets(const a2l_file *a, const cd_gen *g, const char *dir, const char *defs)
{
    char path[512], cmd[1400], member[160];
    FILE *f;
    int i, n = 0;
    snprintf(path, sizeof path, "%s/offsets.c", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "#include <stddef.h>\n#include \"crankdamp.h\"\n");
    for (i = 0; i + 2 < a->n; ++i) {
        int j;
        const char *type;
        if (!(is(a, i, "/begin") && (is(a, i + 1, "MEASUREMENT") || is(a, i + 1, "CHARACTERISTIC")))) {
            continue;
        }
        for (j = i; j + 2 < a->n && !is(a, j, "SYMBOL_LINK"); ++j) {
        }
        assert_true(j + 2 < a->n);
        if (strncmp(a->tok[j + 1], "cd_", 3) == 0) {
            type = "cd_tables";
        } else if (strcmp(a->tok[j + 2], "0") == 0 && is(a, i + 1, "CHARACTERISTIC")) {
            continue; /* an array of its own: offset 0 */
        } else {
            type = "cd_output";
        }
        member_of(g, a->tok[i + 2], member, sizeof member);
        fprintf(f, "typedef char check_%d[offsetof(%s, %s) == %s ? 1 : -1];\n", n++, type, member,
                a->tok[j + 2]);
    }
    fclose(f);
    assert_true(n > 4 * g->ssm.n_dof);
    snprintf(cmd, sizeof cmd,
             "arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -std=c99 -fsyntax-only -Icore %s %s 2> %s/offsets.log",
             defs, path, dir);
    if (system(cmd) != 0) {
        snprintf(cmd, sizeof cmd, "cat %s/offsets.log", dir);
        (void)system(cmd);
        fail_msg("offsets of the A2L differ from the Cortex-M layout (%s)", path);
    }
    printf("offsets: %d SYMBOL_LINK offsets agree with arm-none-eabi-gcc (%s)\n", n, defs);
}

static void run_case(int fixed, int sized)
{
    cd_gen *g = sc_reference_gen();
    gen_a2l_options opt;
    cd_err err;
    char dir[] = "/tmp/cd_test_a2l_XXXXXX", path[256], cmd[300], defs[160];
    a2l_file *a = calloc(1, sizeof *a);
    int n_meas, n_conv;
    assert_non_null(a);
    assert_non_null(mkdtemp(dir));
    gen_a2l_options_default(&opt);
    opt.fixed = fixed;
    if (sized) {
        opt.output_max_mass = g->ssm.n_dof;
        opt.output_max_section = g->n_section;
    }
    memset(&err, 0, sizeof err);
    assert_int_equal(gen_write_a2l(g, &opt, dir, "crankdamp test", &err), 0);
    snprintf(path, sizeof path, "%s/ruby70.a2l", dir);
    load(a, path);
    check_blocks(a);
    n_meas = check_references(a);
    /* every name an ASAP2 identifier (the reference's section names hold '-') */
    assert_true(sa_check_identifiers(a) > n_meas);
    n_conv = fixed ? check_conversions(a, g) : 0;
    snprintf(defs, sizeof defs, "-DCD_NUM=%s", fixed ? "CD_NUM_FIXED" : "CD_NUM_FLOAT");
    if (sized) {
        size_t l = strlen(defs);
        snprintf(defs + l, sizeof defs - l, " -DCD_OUTPUT_MAX_MASS=%d -DCD_OUTPUT_MAX_SECTION=%d",
                 g->ssm.n_dof, g->n_section);
    }
    printf("%s%s: %d tokens, %d MEASUREMENTs, %d conversions checked\n", fixed ? "fixed" : "float",
           sized ? " (sized)" : "", a->n, n_meas, n_conv);
    assert_int_equal(n_meas, 2 * g->ssm.n_dof + 2 * g->n_section + 11 + 8 + 1);
    if (fixed) {
        assert_int_equal(n_conv, 2 * g->ssm.n_dof + 2 * g->n_section + 11);
    }
    check_offsets(a, g, dir, defs);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
    free(a->text);
    free(a);
    free(g);
}

static void test_fixed(void **state)
{
    (void)state;
    run_case(1, 0);
}

static void test_float(void **state)
{
    (void)state;
    run_case(0, 0);
}

static void test_fixed_sized(void **state)
{
    (void)state;
    run_case(1, 1);
}

/* A cd_output too small for the engine is refused, nothing written. */
static void test_too_small(void **state)
{
    cd_gen *g = sc_reference_gen();
    gen_a2l_options opt;
    cd_err err;
    char dir[] = "/tmp/cd_test_a2l_XXXXXX", path[256];
    FILE *f;
    (void)state;
    assert_non_null(mkdtemp(dir));
    gen_a2l_options_default(&opt);
    opt.output_max_mass = g->ssm.n_dof - 1;
    memset(&err, 0, sizeof err);
    assert_int_not_equal(gen_write_a2l(g, &opt, dir, "crankdamp test", &err), 0);
    assert_non_null(strstr(err.msg, "cannot hold"));
    snprintf(path, sizeof path, "%s/ruby70.a2l", dir);
    f = fopen(path, "r");
    assert_null(f);
    assert_int_equal(rmdir(dir), 0);
    free(g);
}

/* Two masses whose names meet in one identifier ('-' is written "__"):
 * refused, naming both, and no file. */
static void test_names_collide(void **state)
{
    cd_gen *g = sc_reference_gen();
    gen_a2l_options opt;
    cd_err err;
    char dir[] = "/tmp/cd_test_a2l_XXXXXX", path[256];
    (void)state;
    assert_non_null(mkdtemp(dir));
    gen_a2l_options_default(&opt);
    strcpy(g->mass_name[0], "nose-a");
    strcpy(g->mass_name[3], "nose__a");
    memset(&err, 0, sizeof err);
    assert_int_not_equal(gen_write_a2l(g, &opt, dir, "crankdamp test", &err), 0);
    assert_non_null(strstr(err.msg, "'nose-a' and 'nose__a' have the same A2L identifier 'nose__a'"));
    assert_string_equal(err.field, "name");
    snprintf(path, sizeof path, "%s/ruby70.a2l", dir);
    assert_int_not_equal(access(path, F_OK), 0);
    assert_int_equal(rmdir(dir), 0);
    free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed),
        cmocka_unit_test(test_float),
        cmocka_unit_test(test_fixed_sized),
        cmocka_unit_test(test_too_small),
        cmocka_unit_test(test_names_collide),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
