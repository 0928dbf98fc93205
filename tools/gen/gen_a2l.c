/* gen_a2l.c - the ASAP2 description of a firmware built on these tables.
 *
 * Written to ASAM MCD-2 MC version 1.7 (ASAP2_VERSION 1 71), using only
 * these keywords of it: PROJECT, HEADER, VERSION, PROJECT_NO, MODULE,
 * MOD_COMMON (BYTE_ORDER, ALIGNMENT_*), COMPU_METHOD (LINEAR with
 * COEFFS_LINEAR; phys = a raw + b), COMPU_VTAB, RECORD_LAYOUT
 * (FNC_VALUES), MEASUREMENT (ECU_ADDRESS, SYMBOL_LINK, BIT_MASK,
 * PHYS_UNIT), CHARACTERISTIC (VALUE, CURVE, MAP), AXIS_DESCR (FIX_AXIS with
 * FIX_AXIS_PAR_DIST), and the predefined NO_COMPU_METHOD and
 * NO_INPUT_QUANTITY.
 *
 * Addresses are left 0 and every object carries a SYMBOL_LINK (symbol and
 * offset), so that a tool reading the firmware's linker map or ELF fills in
 * ECU_ADDRESS: the outputs are members of the firmware's cd_output instance
 * (its name is an option), the limits members of cd_<engine>_tables, the
 * curve and the map the generated arrays <engine>_eta and
 * <engine>_gas_torque (tables/cd_<engine>.c).  Offsets are those of a
 * 32-bit Cortex-M build (ILP32, natural alignment): cd_output holds only
 * 4-byte members, and the offsets of cd_tables follow from the schema
 * (core/cd_schema.h) field by field.
 *
 * Fixed-point build: every value is an SLONG with raw = phys 2^q, so its
 * conversion is LINEAR with a = 2^-q, b = 0, one COMPU_METHOD per format
 * and unit.  Float build: FLOAT32_IEEE and NO_COMPU_METHOD.  Limits: the
 * generator's steady worst case times its head-room (the range it sized
 * the formats for), within what the format can hold.
 *
 * Tables with the health counters (has_health: has_ageing or
 * has_fatigue, `crankdamp tables --health`) add the group CD_OUT_HEALTH
 * of cd_output (the oil's life used and hours left, per counted section
 * the damage and its rate, the most damaged section through a COMPU_VTAB
 * of the sections, the rainflow overflow bit) and the health scalars of
 * cd_tables as VALUEs; without, the file is what it was before them.
 */
#include "gen_a2l.h"

#include "crankdamp.h"

#include "outfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void gen_a2l_options_default(gen_a2l_options *opt)
{
    opt->fixed = 1;
    opt->output_symbol = "crankdamp_out";
    opt->output_max_mass = CD_TABLE_MAX_MASS;
    opt->output_max_section = CD_TABLE_MAX_SECTION;
}

/* ---- the 32-bit layout of cd_tables, from the schema ----------------- */

/* size (and alignment) of each kind's member in an ILP32 build whose
 * cd_real is 4 bytes (float or int32) */
#define A2L_SZ_VERSION 4
#define A2L_SZ_U32 4
#define A2L_SZ_CRC 4
#define A2L_SZ_DIM 2
#define A2L_SZ_FLAG 2
#define A2L_SZ_NAMES 4
#define A2L_SZ_INDICES 4
#define A2L_SZ_INDEX 1
#define A2L_SZ_REAL 4
#define A2L_SZ_REALS 4
#define A2L_SZ_GROUPED 4
#define A2L_SZ_U32S 4
#define A2L_SZ_FORMAT 1

#define A2L_LAYOUT_ROW(C, kind, name, ...)                                      \
    off = (off + A2L_SZ_##kind - 1) / A2L_SZ_##kind * A2L_SZ_##kind;            \
    if (strcmp(field, #name) == 0) {                                            \
        return off;                                                             \
    }                                                                           \
    off += A2L_SZ_##kind;

long gen_a2l_table_offset(const char *field)
{
    long off = 0;
    CD_TABLE_FIELDS(A2L_LAYOUT_ROW, ~)
    return -1;
}
#undef A2L_LAYOUT_ROW

/* ---- writing ---------------------------------------------------------- */

typedef struct {
    FILE *f;
    const cd_gen *g;
    const gen_a2l_options *opt;
} a2l;

/* The tables' has_health (gen_fields.c): the health entries appear with it. */
static int health_of(const cd_gen *g)
{
    return g->has_ageing || g->has_fatigue;
}

/* A name for a format in a COMPU_METHOD's identifier (q may be negative). */
static void q_tag(int q, char *out, size_t cap)
{
    snprintf(out, cap, q < 0 ? "Qm%d" : "Q%d", q < 0 ? -q : q);
}

/* An identifier-safe form of a unit ("N m/rad" -> "N_m_per_rad"). */
static void unit_tag(const char *unit, char *out, size_t cap)
{
    size_t n = 0;
    for (; *unit != '\0' && n + 5 < cap; ++unit) {
        char c = *unit;
        if (c == '/') {
            memcpy(out + n, "_per_", 5);
            n += 5;
        } else if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) {
            out[n++] = c;
        } else if (n > 0 && out[n - 1] != '_') {
            out[n++] = '_';
        }
    }
    out[n] = '\0';
}

/* The ASAP2 identifier of a mass or section name (ASAM MCD-2 MC: letters,
 * digits, '_', '.' between the parts): a name may hold '-' (a mass name,
 * and the '-' that joins a section's two masses), which becomes "__"
 * (gen_write_a2l refuses two names that meet in one identifier). */
static void a2l_ident(const char *prefix, const char *name, char *out, size_t cap)
{
    size_t n = (size_t)snprintf(out, cap, "%s%s", prefix, prefix[0] != '\0' ? "." : "");
    for (; *name != '\0' && n + 2 < cap; ++name) {
        if (*name == '-') {
            out[n++] = '_';
            out[n++] = '_';
        } else {
            out[n++] = *name;
        }
    }
    out[n] = '\0';
}

/* Two masses or two sections whose identifiers are the same: -1 and err. */
static int a2l_names_unique(const cd_gen *g, cd_err *err)
{
    char a[2 * CD_NAME_LEN + 2], b[2 * CD_NAME_LEN + 2];
    int kind, i, j;
    for (kind = 0; kind < 2; ++kind) {
        const int n = kind == 0 ? g->ssm.n_dof : g->n_section;
        for (i = 0; i < n; ++i) {
            a2l_ident("", kind == 0 ? g->mass_name[i] : g->section_name[i], a, sizeof a);
            for (j = i + 1; j < n; ++j) {
                a2l_ident("", kind == 0 ? g->mass_name[j] : g->section_name[j], b, sizeof b);
                if (strcmp(a, b) == 0) {
                    return cd_err_set(err, g->source, 0, "name",
                                      "%s '%s' and '%s' have the same A2L identifier '%s' ('-' is written "
                                      "\"__\"); rename one",
                                      kind == 0 ? "masses" : "sections",
                                      kind == 0 ? g->mass_name[i] : g->section_name[i],
                                      kind == 0 ? g->mass_name[j] : g->section_name[j], a);
                }
            }
        }
    }
    return 0;
}

/* The conversion's name for values of format q in unit: CM_<unit>_Q<q>. */
static void cm_name(int q, const char *unit, char *out, size_t cap)
{
    char qt[16], ut[64];
    q_tag(q, qt, sizeof qt);
    unit_tag(unit, ut, sizeof ut);
    snprintf(out, cap, "CM_%s_%s", ut[0] != '\0' ? ut : "1", qt);
}

#define A2L_MAX_CONV 24

/* The conversions every object below uses (fixed build), each once. */
typedef struct {
    int q;
    const char *unit;
} conv;

static int conv_list(const cd_gen *g, conv *c)
{
    int n = 0;
    c[n].q = g->q_angle, c[n++].unit = "rad";
    c[n].q = g->q_speed, c[n++].unit = "rad/s";
    c[n].q = g->q_torque, c[n++].unit = "N m";
    c[n].q = g->q_stress, c[n++].unit = "Pa";
    c[n].q = g->q_input, c[n++].unit = "N m";
    c[n].q = g->q_power, c[n++].unit = "W";
    c[n].q = g->q_coef, c[n++].unit = "N m s/rad";
    c[n].q = g->q_temp, c[n++].unit = "degC";
    c[n].q = g->q_eta, c[n++].unit = "Pa s";
    c[n].q = g->q_gap, c[n++].unit = "m";
    c[n].q = g->q_load, c[n++].unit = "1";
    c[n].q = g->q_gas, c[n++].unit = "N m";
    if (health_of(g)) {
        c[n].q = g->q_damage, c[n++].unit = "1";
        c[n].q = g->q_damage_rate, c[n++].unit = "1/h";
        c[n].q = g->q_age_hours, c[n++].unit = "h";
        c[n].q = g->q_fat_inv, c[n++].unit = "1/Pa";
        c[n].q = g->q_fat_inv_u, c[n++].unit = "1/Pa";
        c[n].q = g->q_sn, c[n++].unit = "1";
    }
    return n;
}

static void write_compu_methods(a2l *w)
{
    conv c[A2L_MAX_CONV];
    char name[96], seen[A2L_MAX_CONV][96];
    int n = conv_list(w->g, c), i, j, n_seen = 0;
    for (i = 0; i < n; ++i) {
        int dup = 0;
        cm_name(c[i].q, c[i].unit, name, sizeof name);
        for (j = 0; j < n_seen; ++j) {
            dup |= strcmp(seen[j], name) == 0;
        }
        if (dup) {
            continue;
        }
        strcpy(seen[n_seen++], name);
        fprintf(w->f,
                "    /begin COMPU_METHOD %s \"fixed point Q%d: phys = raw / 2^%d\"\n"
                "      LINEAR \"%%12.6\" \"%s\"\n"
                "      COEFFS_LINEAR %.17g 0\n"
                "    /end COMPU_METHOD\n",
                name, c[i].q, c[i].q, c[i].unit, ldexp(1.0, -c[i].q));
    }
}

/* fatigue_max_section: the tables' section index, named (health only) */
static void write_section_conversion(a2l *w)
{
    int i;
    fprintf(w->f,
            "    /begin COMPU_METHOD CM_section \"a section of the shaft by its index\"\n"
            "      TAB_VERB \"%%2.0\" \"\"\n"
            "      COMPU_TAB_REF CV_section\n"
            "    /end COMPU_METHOD\n"
            "    /begin COMPU_VTAB CV_section \"the shaft's sections\" TAB_VERB %d\n",
            w->g->n_section);
    for (i = 0; i < w->g->n_section; ++i) {
        fprintf(w->f, "      %d \"%s\"\n", i, w->g->section_name[i]);
    }
    fprintf(w->f, "    /end COMPU_VTAB\n");
}

/* The status flags (CD_FLAG_* of crankdamp.h) as bits of cd_output.flags. */
static void write_flag_conversion(a2l *w)
{
    fprintf(w->f, "    /begin COMPU_METHOD CM_flag \"a status flag of cd_output\"\n"
                  "      TAB_VERB \"%%1.0\" \"\"\n"
                  "      COMPU_TAB_REF CV_flag\n"
                  "    /end COMPU_METHOD\n"
                  "    /begin COMPU_VTAB CV_flag \"a status flag of cd_output\" TAB_VERB 2\n"
                  "      0 \"clear\" 1 \"set\"\n"
                  "    /end COMPU_VTAB\n");
}

static void write_flags(a2l *w, long offset)
{
    static const struct {
        const char *name, *about;
        unsigned mask;
    } flags[] = {
        {"flag_saturated", "a fixed-point result saturated", CD_FLAG_SATURATED},
        {"flag_speed_clamped", "speed input NaN or outside its range", CD_FLAG_SPEED_CLAMPED},
        {"flag_load_clamped", "load input NaN or outside 0..1", CD_FLAG_LOAD_CLAMPED},
        {"flag_temp_clamped", "air or engine temperature off the table", CD_FLAG_TEMP_CLAMPED},
        {"flag_oil_clamped", "oil temperature left the table range", CD_FLAG_OIL_CLAMPED},
        {"flag_over_temp", "oil above its limit", CD_FLAG_OVER_TEMP},
        {"flag_over_stress", "a section above the stress limit", CD_FLAG_OVER_STRESS},
        {"flag_torque_clamped", "external torque NaN or beyond its range", CD_FLAG_TORQUE_CLAMPED},
        /* the health counters' own (last: only with them) */
        {"flag_rf_overflow", "a rainflow residue was full: its oldest range closed as a half cycle",
         CD_FLAG_RF_OVERFLOW},
    };
    const size_t n = sizeof flags / sizeof flags[0] - (health_of(w->g) ? 0u : 1u);
    size_t i;
    for (i = 0; i < n; ++i) {
        fprintf(w->f,
                "    /begin MEASUREMENT %s \"%s (cd_output.flags)\"\n"
                "      ULONG CM_flag 0 0 0 1\n"
                "      BIT_MASK 0x%X\n"
                "      ECU_ADDRESS 0x0\n"
                "      SYMBOL_LINK \"%s\" %ld\n"
                "    /end MEASUREMENT\n",
                flags[i].name, flags[i].about, flags[i].mask, w->opt->output_symbol, offset);
    }
}

/* The conversion and data type of a value of format q in unit. */
static void conv_of(const a2l *w, int q, const char *unit, char *cm, size_t cap,
                    const char **type)
{
    if (w->opt->fixed) {
        cm_name(q, unit, cm, cap);
        *type = "SLONG";
    } else {
        snprintf(cm, cap, "NO_COMPU_METHOD");
        *type = "FLOAT32_IEEE";
    }
}

/* +-limit, no wider than format q holds (fixed) */
static double limit_of(const a2l *w, double worst, int q)
{
    double lim = worst * CD_GEN_MARGIN, hold = ldexp(2147483647.0, -q);
    if (!(lim > 0.0)) {
        lim = hold;
    }
    return w->opt->fixed && lim > hold ? hold : lim;
}

static void measurement(a2l *w, const char *name, const char *about, int q, const char *unit,
                        double lo, double hi, long offset)
{
    char cm[96];
    const char *type;
    conv_of(w, q, unit, cm, sizeof cm, &type);
    fprintf(w->f,
            "    /begin MEASUREMENT %s \"%s\"\n"
            "      %s %s 0 0 %.9g %.9g\n"
            "      ECU_ADDRESS 0x0\n"
            "      SYMBOL_LINK \"%s\" %ld\n"
            "      PHYS_UNIT \"%s\"\n"
            "    /end MEASUREMENT\n",
            name, about, type, cm, lo, hi, w->opt->output_symbol, offset, unit);
}

/* The full scale of format q: what a fixed output saturates at. */
static double full_scale(int q)
{
    return ldexp(2147483647.0, -q);
}

/* The group CD_OUT_HEALTH of cd_output from off (after flags): the oil's
 * consumed life and hours left, per counted section j (its section
 * fat_section[j], by name) the damage and its rate, the most damaged
 * section (the tables' index, named by CV_section).  Limits: the fixed
 * formats' full scale, where the fixed build saturates (2 lives used,
 * 4 lives of damage, 128 lives an hour with the generator's formats), in
 * both builds; the hours up to the core's cap, age_remaining_max_h. */
static void write_health_measurements(a2l *w, long off)
{
    const cd_gen *g = w->g;
    const long o_damage = off + 8, o_rate = o_damage + 4L * CD_TABLE_MAX_FATIGUE;
    char name[128], about[160];
    int j;
    measurement(w, "oil_life_used", "consumed fraction of the oil's life (1: at its end point)", g->q_load, "1",
                0.0, full_scale(g->q_load), off);
    measurement(w, "oil_life_remaining_h", "hours of oil life left at the present temperature", g->q_age_hours,
                "h", 0.0, fmin(g->age_remaining_max_h, full_scale(g->q_age_hours)), off + 4);
    for (j = 0; j < g->n_fat; ++j) {
        const char *sec = g->section_name[g->fat_section[j]];
        a2l_ident("fatigue_damage", sec, name, sizeof name);
        snprintf(about, sizeof about, "Miner damage of section %s, closed cycles", sec);
        measurement(w, name, about, g->q_damage, "1", 0.0, full_scale(g->q_damage), o_damage + 4L * j);
        a2l_ident("fatigue_damage_rate_per_h", sec, name, sizeof name);
        snprintf(about, sizeof about, "damage rate of section %s over the last window", sec);
        measurement(w, name, about, g->q_damage_rate, "1/h", 0.0, full_scale(g->q_damage_rate),
                    o_rate + 4L * j);
    }
    fprintf(w->f,
            "    /begin MEASUREMENT fatigue_max_section \"the section with the most damage\"\n"
            "      ULONG CM_section 0 0 0 %d\n"
            "      ECU_ADDRESS 0x0\n"
            "      SYMBOL_LINK \"%s\" %ld\n"
            "    /end MEASUREMENT\n",
            g->n_section - 1, w->opt->output_symbol, o_rate + 4L * CD_TABLE_MAX_FATIGUE);
}

/* cd_output, member by member (core/crankdamp.h), at 4 bytes each */
static void write_measurements(a2l *w)
{
    const cd_gen *g = w->g;
    const int mm = w->opt->output_max_mass, ms = w->opt->output_max_section;
    const double a = limit_of(w, g->worst_angle_rad, g->q_angle);
    const double s = limit_of(w, g->worst_speed_rad_per_s, g->q_speed);
    const double t = limit_of(w, g->worst_torque_nm, g->q_torque);
    const double p = limit_of(w, fmax(g->worst_stress_pa, g->stress_limit_pa), g->q_stress);
    long off;
    int i;
    char name[128], about[160];
    for (i = 0; i < g->ssm.n_dof; ++i) {
        a2l_ident("angle_rad", g->mass_name[i], name, sizeof name);
        snprintf(about, sizeof about, "angle of %s about the mean rotation", g->mass_name[i]);
        measurement(w, name, about, g->q_angle, "rad", -a, a, 4L * i);
        a2l_ident("speed_rad_per_s", g->mass_name[i], name, sizeof name);
        snprintf(about, sizeof about, "speed of %s about the mean rotation", g->mass_name[i]);
        measurement(w, name, about, g->q_speed, "rad/s", -s, s, 4L * (mm + i));
    }
    for (i = 0; i < g->n_section; ++i) {
        a2l_ident("torque_nm", g->section_name[i], name, sizeof name);
        snprintf(about, sizeof about, "torque of section %s", g->section_name[i]);
        measurement(w, name, about, g->q_torque, "N m", -t, t, 4L * (2 * mm + i));
        a2l_ident("stress_pa", g->section_name[i], name, sizeof name);
        snprintf(about, sizeof about, "nominal shear stress of section %s (x its factor)",
                 g->section_name[i]);
        measurement(w, name, about, g->q_stress, "Pa", -p, p, 4L * (2 * mm + ms + i));
    }
    off = 4L * (2 * mm + 2 * ms);
    measurement(w, "ring_angle_rad", "damper ring about the mean rotation", g->q_angle, "rad", -a, a, off);
    measurement(w, "ring_speed_rad_per_s", "damper ring speed about the mean rotation", g->q_speed,
                "rad/s", -s, s, off + 4);
    measurement(w, "damper_rel_angle_rad", "housing minus ring", g->q_angle, "rad", -a, a, off + 8);
    measurement(w, "damper_rel_speed_rad_per_s", "housing minus ring", g->q_speed, "rad/s", -s, s,
                off + 12);
    measurement(w, "damper_torque_nm", "oil film torque on the ring", g->q_input, "N m",
                -limit_of(w, g->worst_input_nm, g->q_input), limit_of(w, g->worst_input_nm, g->q_input),
                off + 16);
    measurement(w, "damper_power_w", "power dissipated in the film", g->q_power, "W", 0.0,
                limit_of(w, g->worst_power_w, g->q_power), off + 20);
    measurement(w, "damper_coef_nms_per_rad", "c = eta S this step", g->q_coef, "N m s/rad", 0.0,
                limit_of(w, g->worst_coef, g->q_coef), off + 24);
    measurement(w, "oil_temp_degc", "damper oil temperature", g->q_temp, "degC", g->temp_min_degc,
                g->temp_max_degc, off + 28);
    measurement(w, "oil_eta_pas", "dynamic viscosity of the oil", g->q_eta, "Pa s", 0.0,
                limit_of(w, g->eta[0] / CD_GEN_MARGIN, g->q_eta), off + 32);
    measurement(w, "gap_radial_m", "radial film gap (SMA)", g->q_gap, "m", 0.0,
                limit_of(w, g->gap_radial_m[g->n_sma > 0 ? g->n_sma - 1 : 0], g->q_gap), off + 36);
    measurement(w, "sma_fraction", "austenite fraction of the SMA springs", g->q_load, "1", 0.0, 1.0,
                off + 40);
    write_flags(w, off + 48);
    fprintf(w->f,
            "    /begin MEASUREMENT crank_phase \"crank angle now, 2^32 = 720 deg\"\n"
            "      ULONG NO_COMPU_METHOD 0 0 0 4294967295\n"
            "      ECU_ADDRESS 0x0\n"
            "      SYMBOL_LINK \"%s\" %ld\n"
            "    /end MEASUREMENT\n",
            w->opt->output_symbol, off + 44);
    if (health_of(g)) {
        write_health_measurements(w, off + 52);
    }
}

/* ---- calibratable tables ---------------------------------------------- */

static void write_record_layouts(a2l *w)
{
    const char *t = w->opt->fixed ? "SLONG" : "FLOAT32_IEEE";
    fprintf(w->f,
            "    /begin RECORD_LAYOUT RL_VALUE \"one value\"\n"
            "      FNC_VALUES 1 %s ROW_DIR DIRECT\n"
            "    /end RECORD_LAYOUT\n"
            "    /begin RECORD_LAYOUT RL_TABLE \"values only, the x axis varying fastest\"\n"
            "      FNC_VALUES 1 %s ROW_DIR DIRECT\n"
            "    /end RECORD_LAYOUT\n",
            t, t);
}

static void characteristic_value(a2l *w, const char *name, const char *about, int q,
                                 const char *unit, double lo, double hi)
{
    char cm[96], sym[96];
    const char *type;
    conv_of(w, q, unit, cm, sizeof cm, &type);
    snprintf(sym, sizeof sym, "cd_%s_tables", w->g->name);
    fprintf(w->f,
            "    /begin CHARACTERISTIC %s \"%s\"\n"
            "      VALUE 0x0 RL_VALUE 0 %s %.9g %.9g\n"
            "      SYMBOL_LINK \"%s\" %ld\n"
            "      PHYS_UNIT \"%s\"\n"
            "    /end CHARACTERISTIC\n",
            name, about, cm, lo, hi, sym, gen_a2l_table_offset(name), unit);
}

static void write_characteristics(a2l *w)
{
    const cd_gen *g = w->g;
    char cm[96], sym[96];
    const char *type;
    double eta_max = 0.0, gas_max = 0.0;
    int i, j;
    for (i = 0; i < g->n_visc; ++i) {
        eta_max = fmax(eta_max, g->eta[i]);
    }
    for (i = 0; i < g->n_gas; ++i) {
        for (j = 0; j < CD_GEN_ANGLE_N; ++j) {
            gas_max = fmax(gas_max, fabs(g->gas_torque[i][j]));
        }
    }
    characteristic_value(w, "stress_limit_pa", "over-stress flag threshold", g->q_stress, "Pa", 0.0,
                         limit_of(w, g->stress_limit_pa, g->q_stress));
    characteristic_value(w, "oil_limit_degc", "over-temperature flag threshold", g->q_temp, "degC",
                         g->temp_min_degc, g->temp_max_degc);
    if (g->has_ageing) {
        characteristic_value(w, "age_remaining_max_h", "oil hours left held at this", g->q_age_hours, "h", 0.0,
                             full_scale(g->q_age_hours));
    }
    if (g->has_fatigue) {
        characteristic_value(w, "fat_inv_limit", "1 / the fatigue limit (the S-N knee's stress)", g->q_fat_inv,
                             "1/Pa", 0.0, limit_of(w, g->fat_inv_limit, g->q_fat_inv));
        characteristic_value(w, "fat_inv_ultimate", "1 / the ultimate shear strength (mean-stress correction)",
                             g->q_fat_inv_u, "1/Pa", 0.0, limit_of(w, g->fat_inv_ultimate, g->q_fat_inv_u));
        characteristic_value(w, "sn_inv_knee", "1 / the S-N knee's cycles", g->q_sn, "1", 0.0,
                             limit_of(w, g->sn_inv_knee, g->q_sn));
    }
    conv_of(w, g->q_eta, "Pa s", cm, sizeof cm, &type);
    snprintf(sym, sizeof sym, "%s_eta", g->name);
    fprintf(w->f,
            "    /begin CHARACTERISTIC eta \"oil dynamic viscosity over temperature\"\n"
            "      CURVE 0x0 RL_TABLE 0 %s 0 %.9g\n"
            "      /begin AXIS_DESCR FIX_AXIS NO_INPUT_QUANTITY NO_COMPU_METHOD %d %.9g %.9g\n"
            "        FIX_AXIS_PAR_DIST %.9g %.9g %d\n"
            "        PHYS_UNIT \"degC\"\n"
            "      /end AXIS_DESCR\n"
            "      SYMBOL_LINK \"%s\" 0\n"
            "      PHYS_UNIT \"Pa s\"\n"
            "    /end CHARACTERISTIC\n",
            cm, limit_of(w, eta_max / CD_GEN_MARGIN, g->q_eta), g->n_visc, g->visc_t0_degc,
            g->visc_t0_degc + g->visc_step_degc * (g->n_visc - 1), g->visc_t0_degc, g->visc_step_degc,
            g->n_visc, sym);
    conv_of(w, g->q_gas, "N m", cm, sizeof cm, &type);
    snprintf(sym, sizeof sym, "%s_gas_torque", g->name);
    fprintf(w->f,
            "    /begin CHARACTERISTIC gas_torque \"gas torque of one cylinder over its cycle: rows constant, "
            "per manifold fraction, per heat fraction (, their product)\"\n"
            "      MAP 0x0 RL_TABLE 0 %s %.9g %.9g\n"
            "      /begin AXIS_DESCR FIX_AXIS NO_INPUT_QUANTITY NO_COMPU_METHOD %d 0 %.9g\n"
            "        FIX_AXIS_PAR_DIST 0 %.9g %d\n"
            "        PHYS_UNIT \"deg\"\n"
            "      /end AXIS_DESCR\n"
            "      /begin AXIS_DESCR FIX_AXIS NO_INPUT_QUANTITY NO_COMPU_METHOD %d 0 %d\n"
            "        FIX_AXIS_PAR_DIST 0 1 %d\n"
            "        PHYS_UNIT \"1\"\n"
            "      /end AXIS_DESCR\n"
            "      SYMBOL_LINK \"%s\" 0\n"
            "      PHYS_UNIT \"N m\"\n"
            "    /end CHARACTERISTIC\n",
            cm, -limit_of(w, gas_max / CD_GEN_MARGIN, g->q_gas), limit_of(w, gas_max / CD_GEN_MARGIN, g->q_gas),
            CD_GEN_ANGLE_N, 720.0 * (CD_GEN_ANGLE_N - 1) / CD_GEN_ANGLE_N, 720.0 / CD_GEN_ANGLE_N,
            CD_GEN_ANGLE_N, g->n_gas, g->n_gas - 1, g->n_gas, sym);
}

static void write_all(a2l *w, const char *generator)
{
    const cd_gen *g = w->g;
    char src[GEN_TEXT_LEN];
    fprintf(w->f,
            "/* %s.a2l - GENERATED by %s (`crankdamp tables --a2l`); do not edit.\n"
            " * From: %s (FNV-1a 64 of its files: 0x%016llx), table format %d.\n"
            " * The %s build of the core; addresses by SYMBOL_LINK (fill ECU_ADDRESS\n"
            " * from the linker map); cd_output instance: %s. */\n"
            "ASAP2_VERSION 1 71\n"
            "/begin PROJECT crankdamp_%s \"crankdamp model of %s\"\n"
            "  /begin HEADER \"generated by %s\"\n"
            "    VERSION \"%016llx\"\n"
            "    PROJECT_NO CD%d\n"
            "  /end HEADER\n"
            "  /begin MODULE %s \"crankdamp core, %s build\"\n"
            "    /begin MOD_COMMON \"Cortex-M, little endian\"\n"
            "      BYTE_ORDER MSB_LAST\n"
            "      ALIGNMENT_BYTE 1\n"
            "      ALIGNMENT_WORD 2\n"
            "      ALIGNMENT_LONG 4\n"
            "      ALIGNMENT_FLOAT32_IEEE 4\n"
            "    /end MOD_COMMON\n",
            g->name, generator, gen_comment_text(g->source, src, sizeof src), g->hash,
            CD_TABLE_VERSION, w->opt->fixed ? "fixed-point" : "float",
            w->opt->output_symbol, g->name, g->name, generator, g->hash, CD_TABLE_VERSION, g->name,
            w->opt->fixed ? "fixed-point" : "float");
    if (w->opt->fixed) {
        write_compu_methods(w);
    }
    write_flag_conversion(w);
    if (health_of(w->g)) {
        write_section_conversion(w);
    }
    write_record_layouts(w);
    write_measurements(w);
    write_characteristics(w);
    fprintf(w->f, "  /end MODULE\n/end PROJECT\n");
}

int gen_write_a2l(const cd_gen *g, const gen_a2l_options *opt, const char *dir,
                  const char *generator, cd_err *err)
{
    char dst[CD_OUT_PATH_LEN];
    cd_outfile o;
    a2l w;
    int n = snprintf(dst, sizeof dst, "%s/%s.a2l", dir, g->name);
    if (n < 0 || (size_t)n >= sizeof dst) {
        return cd_err_set(err, dir, 0, "", "path too long for the A2L file");
    }
    if (opt->output_max_mass < g->ssm.n_dof || opt->output_max_section < g->n_section) {
        return cd_err_set(err, g->source, 0, "", "cd_output sized for %d masses and %d sections "
                          "cannot hold the engine's %d and %d", opt->output_max_mass,
                          opt->output_max_section, g->ssm.n_dof, g->n_section);
    }
    if (a2l_names_unique(g, err) != 0 || cd_out_open(&o, dst, err) != 0) {
        return -1;
    }
    w.g = g;
    w.opt = opt;
    w.f = o.f;
    write_all(&w, generator);
    return cd_out_commit(&o, err);
}
