/* test_gen_a2l_health.c - the health outputs (cd_output's group
 * CD_OUT_HEALTH) and the health table scalars in the ASAP2 file of
 * `crankdamp tables --a2l` (tools/gen/gen_a2l.c), read back by a reader
 * written here, as a calibration tool would use them:
 *  - present iff the tables have health (has_health: --health), every
 *    field of the group, per counted section by its name;
 *  - each MEASUREMENT's SYMBOL_LINK offset is where the compiler puts the
 *    member, offsetof(cd_output, field) + 4 j, in this build
 *    (tests/per_type/a2l_health.c) and in arm-none-eabi-gcc's Cortex-M
 *    layout (the table scalars too, and with cd_output sized to the
 *    engine); its data type is the build's (SLONG for the fixed build's
 *    int32 cd_real, FLOAT32_IEEE for float, ULONG for the section index);
 *  - the raw bytes at that offset of a core run 1.2 s at 1500 rpm, full
 *    load, one cylinder misfiring (the fatigue limit lowered to 40 MPa, so
 *    that cycles do damage), converted by the file's COMPU_METHOD, give
 *    the port's SI value of the same run within the format's resolution,
 *    and the double core's within the counters' own 1 % (fixed, float
 *    against double), inside the MEASUREMENT's limits; the section index
 *    named by the COMPU_VTAB is the port's section;
 *  - the table scalars' raw bytes converted give the generator's value.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support_core.h"

#include "crankdamp.h"
#include "gen_a2l.h"
#include "gen_memory.h"
#include "support_a2l.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- the build's side (tests/per_type/a2l_health.c) ---------------- */

typedef struct {
    long oil_life_used, oil_life_remaining_h, fatigue_damage, fatigue_damage_rate_per_h, fatigue_max_section, flags;
    long real_size;
    int real_is_signed_int;
    long output_size;
} a2l_layout;

#define A2L_DECL(sfx)                                                                                        \
    void a2l_health_layout_##sfx(a2l_layout *l);                                                             \
    long a2l_health_run_##sfx(const void *tables, const cd_host_input *in, double oil0_degc, long n_steps,   \
                              unsigned char *bytes, size_t cap);                                             \
    int a2l_health_table_raw_##sfx(const void *tables, const char *field, unsigned char raw[4]);
A2L_DECL(f32)
A2L_DECL(q31)

#define OUT_CAP 4096
#define RUN_RPM 1500.0
#define RUN_OIL_DEGC 150.0

static void write_and_load(const cd_gen *g, int fixed, int sized, char *dir, sa_file *a)
{
    gen_a2l_options opt;
    cd_err err;
    char path[256];
    gen_a2l_options_default(&opt);
    opt.fixed = fixed;
    if (sized) {
        opt.output_max_mass = g->ssm.n_dof;
        opt.output_max_section = g->n_section;
    }
    memset(&err, 0, sizeof err);
    assert_non_null(mkdtemp(dir));
    assert_int_equal(gen_write_a2l(g, &opt, dir, "crankdamp test", &err), 0);
    snprintf(path, sizeof path, "%s/%s.a2l", dir, g->name);
    sa_load(a, path);
}

static void remove_dir(const char *dir)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* ---- the tables and the runs ------------------------------------------ */

static const char *const table_scalars[4] = {"age_remaining_max_h", "fat_inv_limit", "fat_inv_ultimate",
                                             "sn_inv_knee"};

/* the reference with --health, its fatigue limit at 40 MPa */
static cd_gen *health_gen(void)
{
    cd_engine *e = sc_load_engine(SC_RUBY);
    cd_gen_options opt;
    cd_gen *g;
    e->material.fatigue_limit_pa = 40e6;
    gen_options_default(&opt);
    opt.health = 1;
    g = sc_build_gen_with(e, &opt);
    free(e);
    assert_true(g->has_ageing && g->has_fatigue && g->n_fat > 0);
    return g;
}

/* the generator's value and format of a table scalar */
static double table_value(const cd_gen *g, const char *name, int *q)
{
    if (strcmp(name, "age_remaining_max_h") == 0) {
        *q = g->q_age_hours;
        return g->age_remaining_max_h;
    }
    if (strcmp(name, "fat_inv_limit") == 0) {
        *q = g->q_fat_inv;
        return g->fat_inv_limit;
    }
    if (strcmp(name, "fat_inv_ultimate") == 0) {
        *q = g->q_fat_inv_u;
        return g->fat_inv_ultimate;
    }
    *q = g->q_sn;
    return g->sn_inv_knee;
}

/* One health output: its A2L name, where the build has it, its format,
 * the port's SI value and the double core's, the tolerance against that. */
typedef struct {
    char name[96];
    char member[64];  /* the C member, for the Cortex-M check */
    long offset;
    int q;
    double si, dbl, tol_dbl;
} field;

typedef struct {
    const cd_gen *g;
    int fixed;
    a2l_layout lay;
    unsigned char raw[OUT_CAP];
    cd_host_output si, dbl;
    field f[2 + 2 * CD_TABLE_MAX_FATIGUE];
    int n;
    const void *tables;
    gen_memory *mem;
} run;

static void add(run *r, const char *name, const char *member, long off, int q, double si, double dbl, double tol)
{
    field *f = &r->f[r->n++];
    snprintf(f->name, sizeof f->name, "%s", name);
    snprintf(f->member, sizeof f->member, "%s", member);
    f->offset = off;
    f->q = q;
    f->si = si;
    f->dbl = dbl;
    f->tol_dbl = tol;
}

/* d ln(rate) / dT of the ageing table at t (the steepest of the two
 * intervals about it), 1/K */
static double log_rate_slope(const cd_gen *g, double t_degc)
{
    int i = (int)floor((t_degc - g->age_t0_degc) / g->age_step_degc), k;
    double s = 0.0;
    for (k = i - 1; k <= i + 1; ++k) {
        if (k >= 0 && k + 1 < g->n_age) {
            s = fmax(s, log(g->age_per_step[k + 1] / g->age_per_step[k]) / g->age_step_degc);
        }
    }
    assert_true(s > 0.0);
    return s;
}

/* half an LSB of Q(q_age) relative to the ageing table's smaller entry
 * about t */
static double age_entry_rel(const cd_gen *g, double t_degc)
{
    int i = (int)floor((t_degc - g->age_t0_degc) / g->age_step_degc);
    i = i < 0 ? 0 : (i + 1 >= g->n_age ? g->n_age - 2 : i);
    return ldexp(0.5, -g->q_age) / fmin(g->age_per_step[i], g->age_per_step[i + 1]);
}

/* the fields of the group with their values: the build's run (raw bytes
 * and the port's SI) and the double core's */
static void run_core(run *r, const cd_gen *g, int fixed)
{
    const long n_steps = g->fat_rate_steps + g->n_fat + 4000L;
    const double lsb_d = fixed ? ldexp(2.0, -g->q_damage) : 0.0;
    cd_host_input in;
    cd_host_model *m;
    cd_err err;
    char name[96], member[64];
    int rc, j;
    memset(r, 0, sizeof *r);
    r->g = g;
    r->fixed = fixed;
    (fixed ? a2l_health_layout_q31 : a2l_health_layout_f32)(&r->lay);
    r->mem = gen_memory_create(g, fixed ? CD_NUM_FIXED : CD_NUM_FLOAT, &err);
    assert_non_null(r->mem);
    r->tables = gen_memory_tables(r->mem);
    sc_input(g, RUN_RPM, 1.0, &in);
    in.fire_mask &= ~1u;
    assert_true((fixed ? a2l_health_run_q31 : a2l_health_run_f32)(r->tables, &in, RUN_OIL_DEGC, n_steps, r->raw,
                                                                   sizeof r->raw) == r->lay.output_size);
    m = cd_host_create(r->tables, fixed ? CD_HOST_Q31 : CD_HOST_F32, RUN_OIL_DEGC, &rc);
    assert_non_null(m);
    cd_host_run(m, &in, n_steps, &r->si);
    cd_host_destroy(m);
    m = sc_create(g, CD_HOST_F64, RUN_OIL_DEGC);
    cd_host_run(m, &in, n_steps, &r->dbl);
    cd_host_destroy(m);
    add(r, "oil_life_used", "oil_life_used", r->lay.oil_life_used, g->q_load, r->si.oil_life_used,
        r->dbl.oil_life_used, 1e-4 * r->dbl.oil_life_used + (fixed ? ldexp(2.0, -g->q_load) : 0.0));
    /* the hours left follow the present rate, at the build's own oil
     * temperature (the rate's slope d ln r / dT times the temperatures'
     * difference) from the build's table (fixed: its entries rounded to
     * Q(q_age), half an LSB of the smaller of the two about it), besides
     * the counters' 1e-4 */
    add(r, "oil_life_remaining_h", "oil_life_remaining_h", r->lay.oil_life_remaining_h, g->q_age_hours,
        r->si.oil_life_remaining_h, r->dbl.oil_life_remaining_h,
        (1e-4 + 1.5 * log_rate_slope(g, r->dbl.oil_temp_degc) * fabs(r->si.oil_temp_degc - r->dbl.oil_temp_degc) +
         (fixed ? age_entry_rel(g, r->dbl.oil_temp_degc) : 0.0)) *
                r->dbl.oil_life_remaining_h +
            (fixed ? ldexp(2.0, -g->q_age_hours) : 0.0));
    print_message("oil %.6f degC (double %.6f), %.9g of its life used, %.6g h left\n", r->si.oil_temp_degc,
                  r->dbl.oil_temp_degc, r->si.oil_life_used, r->si.oil_life_remaining_h);
    for (j = 0; j < g->n_fat; ++j) {
        const char *sec = g->section_name[g->fat_section[j]];
        const double tol = 1e-2 * r->dbl.fatigue_damage[j] + lsb_d;
        sa_ident("fatigue_damage", sec, name, sizeof name);
        snprintf(member, sizeof member, "fatigue_damage[%d]", j);
        add(r, name, member, r->lay.fatigue_damage + 4L * j, g->q_damage, r->si.fatigue_damage[j],
            r->dbl.fatigue_damage[j], tol);
        /* the rate: (damage - damage a window ago) / window, both ends
         * within the damage's tolerance */
        sa_ident("fatigue_damage_rate_per_h", sec, name, sizeof name);
        snprintf(member, sizeof member, "fatigue_damage_rate_per_h[%d]", j);
        add(r, name, member, r->lay.fatigue_damage_rate_per_h + 4L * j, g->q_damage_rate,
            r->si.fatigue_damage_rate_per_h[j], r->dbl.fatigue_damage_rate_per_h[j],
            2.0 * tol * g->fat_rate_per_h + (fixed ? ldexp(2.0, -g->q_damage_rate) : 0.0));
    }
}

/* ---- the checks --------------------------------------------------------- */

/* the build's data type of a cd_real, from the build's own cd_real */
static const char *real_type(const run *r)
{
    assert_int_equal(r->lay.real_size, 4);
    return r->lay.real_is_signed_int ? "SLONG" : "FLOAT32_IEEE";
}

/* Every real health output: offset, data type, conversion, limits. */
static void check_outputs(const sa_file *a, const run *r)
{
    double worst = 0.0;
    const char *worst_name = "";
    int i;
    for (i = 0; i < r->n; ++i) {
        const field *f = &r->f[i];
        sa_meas m;
        double phys, res;
        if (sa_get_meas(a, f->name, &m) != 0) {
            fail_msg("no MEASUREMENT %s", f->name);
        }
        assert_string_equal(m.symbol, "crankdamp_out");
        if (m.offset != f->offset) {
            fail_msg("%s: SYMBOL_LINK offset %ld, the build's offsetof %ld", f->name, m.offset, f->offset);
        }
        if (strcmp(m.type, real_type(r)) != 0) {
            fail_msg("%s: data type %s, the build's cd_real is %s", f->name, m.type, real_type(r));
        }
        phys = sa_phys_of(a, m.type, m.conv, r->raw + m.offset);
        /* the port converts the same raw value: within half the format's
         * resolution (fixed), the same float (float) */
        res = r->fixed ? ldexp(0.5, -f->q) : 0.0;
        if (!(fabs(phys - f->si) <= res)) {
            fail_msg("%s: the A2L gives %.12g from the raw bytes, the port %.12g (resolution %.3g)", f->name, phys,
                     f->si, res);
        }
        if (!(fabs(phys - f->dbl) <= f->tol_dbl)) {
            fail_msg("%s: the A2L gives %.12g, the double core %.12g (tolerance %.3g)", f->name, phys, f->dbl,
                     f->tol_dbl);
        }
        if (!(phys >= m.lo && phys <= m.hi)) {
            fail_msg("%s: %.9g outside the limits %.9g .. %.9g", f->name, phys, m.lo, m.hi);
        }
        if (f->dbl > 0.0 && fabs(phys - f->dbl) / f->dbl > worst) {
            worst = fabs(phys - f->dbl) / f->dbl;
            worst_name = f->name;
        }
    }
    print_message("%s: the A2L's values against the double core: at most %.2e relative (%s)\n",
                  r->fixed ? "fixed" : "float", worst, worst_name);
}

/* the most damaged section (an index named by a COMPU_VTAB) and the
 * overflow flag */
static void check_index_and_flag(const sa_file *a, const run *r)
{
    const cd_gen *g = r->g;
    sa_meas m;
    uint32_t v;
    const char *name;
    int b, k, i;
    assert_int_equal(sa_get_meas(a, "fatigue_max_section", &m), 0);
    assert_string_equal(m.type, "ULONG");
    assert_int_equal(m.offset, r->lay.fatigue_max_section);
    assert_true(m.lo == 0.0 && m.hi == (double)(g->n_section - 1));
    for (i = 0; i < g->n_section; ++i) {
        name = sa_verbal(a, m.conv, (unsigned)i);
        if (name == NULL || strcmp(name, g->section_name[i]) != 0) {
            fail_msg("%s: section %d is '%s', named '%s'", m.conv, i, g->section_name[i], name ? name : "(none)");
        }
    }
    memcpy(&v, r->raw + m.offset, 4);
    assert_int_equal(v, (uint32_t)r->si.fatigue_max_section);
    name = sa_verbal(a, m.conv, v);
    assert_non_null(name);
    assert_string_equal(name, g->section_name[r->si.fatigue_max_section]);
    print_message("most damaged: %s (raw %u)\n", name, (unsigned)v);
    assert_int_equal(sa_get_meas(a, "flag_rf_overflow", &m), 0);
    assert_int_equal(m.offset, r->lay.flags);
    b = sa_find_block(a, "MEASUREMENT", "flag_rf_overflow");
    k = sa_in_block(a, b, "BIT_MASK");
    assert_true(k > 0);
    assert_int_equal(strtoul(a->tok[k], NULL, 16), CD_FLAG_RF_OVERFLOW);
}

/* the table scalars: data type through the record layout, the raw bytes
 * of the build's tables converted against the generator's value */
static void check_table_scalars(const sa_file *a, const run *r)
{
    int i;
    for (i = 0; i < 4; ++i) {
        const int b = sa_find_block(a, "CHARACTERISTIC", table_scalars[i]);
        unsigned char raw[4];
        const char *type;
        int q, rl, s;
        const double want = table_value(r->g, table_scalars[i], &q);
        double got, tol;
        if (b < 0) {
            fail_msg("no CHARACTERISTIC %s", table_scalars[i]);
        }
        assert_true(sa_is(a, b + 4, "VALUE"));
        rl = sa_find_block(a, "RECORD_LAYOUT", a->tok[b + 6]);
        assert_true(rl >= 0);
        s = sa_in_block(a, rl, "FNC_VALUES");
        assert_true(s > 0);
        type = a->tok[s + 1];
        assert_string_equal(type, real_type(r));
        s = sa_in_block(a, b, "SYMBOL_LINK");
        assert_true(s > 0);
        assert_string_equal(a->tok[s], "cd_ruby70_tables");
        assert_int_equal((r->fixed ? a2l_health_table_raw_q31 : a2l_health_table_raw_f32)(r->tables,
                                                                                           table_scalars[i], raw),
                         0);
        got = sa_phys_of(a, type, a->tok[b + 8], raw);
        tol = r->fixed ? ldexp(0.5, -q) : ldexp(fabs(want), -24);
        if (!(fabs(got - want) <= tol)) {
            fail_msg("%s: the A2L gives %.12g from the tables' bytes, the generator %.12g", table_scalars[i], got,
                     want);
        }
        assert_true(got >= strtod(a->tok[b + 9], NULL) && got <= strtod(a->tok[b + 10], NULL));
    }
}

/* The same offsets as arm-none-eabi-gcc lays out cd_output and cd_tables
 * (defs: the number type and cd_output's sizes): an array size that is
 * negative when an offset is wrong. */
static void check_cortex_m(const sa_file *a, const run *r, const char *dir, const char *defs)
{
    char path[512], cmd[1400];
    FILE *f;
    sa_meas m;
    int i, s;
    snprintf(path, sizeof path, "%s/health_offsets.c", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "#include <stddef.h>\n#include \"crankdamp.h\"\n");
    for (i = 0; i < r->n; ++i) {
        assert_int_equal(sa_get_meas(a, r->f[i].name, &m), 0);
        fprintf(f, "typedef char out_%d[offsetof(cd_output, %s) == %ld ? 1 : -1];\n", i, r->f[i].member, m.offset);
    }
    assert_int_equal(sa_get_meas(a, "fatigue_max_section", &m), 0);
    fprintf(f, "typedef char out_max[offsetof(cd_output, fatigue_max_section) == %ld ? 1 : -1];\n", m.offset);
    assert_int_equal(sa_get_meas(a, "flag_rf_overflow", &m), 0);
    fprintf(f, "typedef char out_flags[offsetof(cd_output, flags) == %ld ? 1 : -1];\n", m.offset);
    for (i = 0; i < 4; ++i) {
        s = sa_in_block(a, sa_find_block(a, "CHARACTERISTIC", table_scalars[i]), "SYMBOL_LINK");
        assert_true(s > 0);
        fprintf(f, "typedef char tab_%d[offsetof(cd_tables, %s) == %s ? 1 : -1];\n", i, table_scalars[i],
                a->tok[s + 1]);
    }
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -std=c99 -fsyntax-only -Icore %s %s 2> %s/offsets.log", defs,
             path, dir);
    if (system(cmd) != 0) {
        snprintf(cmd, sizeof cmd, "cat %s/offsets.log", dir);
        (void)system(cmd);
        fail_msg("health offsets of the A2L differ from the Cortex-M layout (%s, %s)", path, defs);
    }
}

/* the number of health MEASUREMENTs (and of any, CHARACTERISTICs too) */
static int health_measurements(const sa_file *a)
{
    return sa_count_blocks(a, "MEASUREMENT", "oil_life_") + sa_count_blocks(a, "MEASUREMENT", "fatigue_") +
           sa_count_blocks(a, "MEASUREMENT", "flag_rf_overflow");
}

static int health_characteristics(const sa_file *a)
{
    int i, n = 0;
    for (i = 0; i < 4; ++i) {
        n += sa_find_block(a, "CHARACTERISTIC", table_scalars[i]) >= 0;
    }
    return n;
}

/* tables with health: every entry, right */
static void health_case(int fixed, int sized)
{
    cd_gen *g = health_gen();
    run *r = malloc(sizeof *r);
    sa_file *a = calloc(1, sizeof *a);
    char dir[] = "/tmp/cd_test_a2l_health_XXXXXX", defs[200];
    int j, damaged = 0;
    assert_non_null(r);
    assert_non_null(a);
    write_and_load(g, fixed, sized, dir, a);
    sa_check_nesting(a);
    (void)sa_check_identifiers(a);
    run_core(r, g, fixed);
    assert_int_equal(health_measurements(a), 2 + 2 * g->n_fat + 1 + 1);
    assert_int_equal(sa_count_blocks(a, "MEASUREMENT", "fatigue_damage."), g->n_fat);
    assert_int_equal(sa_count_blocks(a, "MEASUREMENT", "fatigue_damage_rate_per_h."), g->n_fat);
    assert_int_equal(health_characteristics(a), 4);
    /* the run counts something: the comparisons are not of zeros */
    assert_true(r->dbl.oil_life_used > 0.0 && r->dbl.oil_life_remaining_h > 0.0);
    for (j = 0; j < g->n_fat; ++j) {
        damaged += r->dbl.fatigue_damage[j] > 0.0 && r->dbl.fatigue_damage_rate_per_h[j] > 0.0;
    }
    assert_true(damaged > 0);
    snprintf(defs, sizeof defs, "-DCD_NUM=%s", fixed ? "CD_NUM_FIXED" : "CD_NUM_FLOAT");
    if (sized) {
        size_t l = strlen(defs);
        snprintf(defs + l, sizeof defs - l, " -DCD_OUTPUT_MAX_MASS=%d -DCD_OUTPUT_MAX_SECTION=%d", g->ssm.n_dof,
                 g->n_section);
        /* the build here has the default sizes: its offsets are not the
         * sized ones, the compiler for the sized layout checks them */
    } else {
        check_outputs(a, r);
        check_index_and_flag(a, r);
        check_table_scalars(a, r);
    }
    check_cortex_m(a, r, dir, defs);
    print_message("%s%s: %d health MEASUREMENTs (%d sections counted, %d damaged), 4 CHARACTERISTICs\n",
                  fixed ? "fixed" : "float", sized ? " (sized)" : "", health_measurements(a), g->n_fat, damaged);
    remove_dir(dir);
    gen_memory_destroy(r->mem);
    free(a->text);
    free(a);
    free(r);
    free(g);
}

/* tables without health: none of the entries */
static void no_health_case(int fixed)
{
    cd_gen *g = sc_reference_gen();
    sa_file *a = calloc(1, sizeof *a);
    char dir[] = "/tmp/cd_test_a2l_health_XXXXXX";
    assert_non_null(a);
    assert_false(g->has_ageing || g->has_fatigue);
    write_and_load(g, fixed, 0, dir, a);
    sa_check_nesting(a);
    (void)sa_check_identifiers(a);
    assert_true(sa_count_blocks(a, "MEASUREMENT", "") > 0);
    assert_int_equal(health_measurements(a), 0);
    assert_int_equal(health_characteristics(a), 0);
    assert_true(sa_find_block(a, "COMPU_METHOD", "CM_section") < 0);
    remove_dir(dir);
    free(a->text);
    free(a);
    free(g);
}

static void test_fixed(void **state)
{
    (void)state;
    health_case(1, 0);
}

static void test_float(void **state)
{
    (void)state;
    health_case(0, 0);
}

static void test_fixed_sized(void **state)
{
    (void)state;
    health_case(1, 1);
}

static void test_without_health(void **state)
{
    (void)state;
    no_health_case(1);
    no_health_case(0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed),
        cmocka_unit_test(test_float),
        cmocka_unit_test(test_fixed_sized),
        cmocka_unit_test(test_without_health),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
