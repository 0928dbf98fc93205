/* gen_emit.c - write the generated tables as C (see gen_tables.h).
 *
 * One text serves the three number types: each value is written as
 * CD_V(fixed, real), the integer already scaled to the array's Q format and
 * the real value in full (%.17g round-trips a double).  The fields, their
 * order and their formats come from the table format's list
 * (core/cd_schema.h, through gen_fields.c): nothing here names a field.  The output depends
 * on nothing but the description: no dates, no host names, no paths other
 * than the one given on the command line.
 */
#include "gen_tables.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvread.h"
#include "gen_memory.h"
#include "outfile.h"

typedef struct {
    FILE *f;
    const char *generator; /* program and version, named in the files */
    const cd_gen *g;
    cd_err *err;           /* the first value that did not fit its format */
    int failed;
    char up[64];           /* the name in capitals, for macros */
    unsigned long long header_hash; /* of the header, checked by the source */
    uint32_t crc[3][2];    /* crc_head, crc_data of the double, float, fixed tables */
} emitter;

const char *gen_comment_text(const char *in, char *out, size_t cap)
{
    size_t n = 0;
    const unsigned char *p;
    for (p = (const unsigned char *)in; *p != '\0'; ++p) {
        int bad = *p < 0x20u || *p > 0x7eu || *p == '\\' || (*p == '*' && p[1] == '/') ||
                  (*p == '/' && p[1] == '*') || (*p == '?' && p[1] == '?');
        if (n + (bad ? 4u : 1u) >= cap) {
            break;
        }
        if (bad) {
            (void)snprintf(out + n, cap - n, "\\x%02x", (unsigned)*p);
            n += 4u;
        } else {
            out[n++] = (char)*p;
        }
    }
    out[n] = '\0';
    return out;
}

const char *gen_a2l_text(const char *in, char *out, size_t cap)
{
    size_t n = 0;
    const unsigned char *p;
    for (p = (const unsigned char *)in; *p != '\0' && n + 1u < cap; ++p) {
        int bad = *p < 0x20u || *p > 0x7eu || *p == '"' || *p == '\\';
        out[n++] = bad ? '_' : (char)*p;
    }
    out[n] = '\0';
    return out;
}

/* CD_V(fixed, real) of entry i of a real field: the integer for the fixed
 * build (the one scaler, gen_fixed) and the value in full (%.17g
 * round-trips a double) for the others */
static void emit_value(emitter *em, int f, long i)
{
    int32_t fixed = 0;
    if (!em->failed && gen_fixed(em->g, f, i, &fixed, em->err) != 0) {
        em->failed = 1;
    }
    fprintf(em->f, "CD_V(%ld, %.17g)", (long)fixed, gen_field_real(em->g, f, i));
}

/* An array field as a static C array, `line` values to a line (all on one
 * when 0); an empty array gets one zero entry (C has no empty arrays). */
static void emit_array(emitter *em, int f)
{
    const cd_gen *g = em->g;
    const char *name = gen_fields[f].name, *st = g->name;
    const long n = gen_field_len(g, f);
    const int line = gen_field_line(g, f);
    const long cols = line > 0 ? line : (n > 0 ? n : 1);
    long i;
    switch (gen_fields[f].kind) {
    case GEN_K_NAMES:
        fprintf(em->f, "static const char *const %s_%s[%ld] = {\n", st, name, n > 0 ? n : 1);
        for (i = 0; i < n; ++i) {
            fprintf(em->f, "    \"%s\"%s\n", gen_field_text(g, f, i), i + 1 == n ? "" : ",");
        }
        fprintf(em->f, "%s};\n", n == 0 ? "    0\n" : "");
        break;
    case GEN_K_INDICES:
    case GEN_K_U32S:
        fprintf(em->f, "static const %s %s_%s[%ld] = {",
                gen_fields[f].kind == GEN_K_U32S ? "uint32_t" : "uint8_t", st, name, n > 0 ? n : 1);
        for (i = 0; i < n; ++i) {
            fprintf(em->f, "%s%lld%s", i == 0 ? "" : ", ", gen_field_int(g, f, i),
                    gen_fields[f].kind == GEN_K_U32S ? "u" : "");
        }
        fprintf(em->f, "%s};\n", n == 0 ? "0" : "");
        break;
    case GEN_K_REALS:
    case GEN_K_GROUPED:
        fprintf(em->f, "static const cd_real %s_%s[%ld] = {\n", st, name, n > 0 ? n : 1);
        if (n == 0) {
            fprintf(em->f, "    CD_V(0, 0.0)\n");
        }
        for (i = 0; i < n; ++i) {
            fprintf(em->f, "%s", i % cols == 0 ? "    " : " ");
            emit_value(em, f, i);
            fprintf(em->f, "%s", i + 1 == n ? "\n" : (i % cols + 1 == cols ? ",\n" : ","));
        }
        fprintf(em->f, "};\n");
        break;
    default: break;
    }
}

/* The CRC fields of the tables in each number type (double, float,
 * fixed): the core's own cd_table_crc over the tables in memory, which
 * hold exactly the values the emitted source gives each build. */
static int table_crcs(const cd_gen *g, uint32_t (*crc)[2], cd_err *err)
{
    static const int num[3] = {CD_NUM_DOUBLE, CD_NUM_FLOAT, CD_NUM_FIXED};
    int k;
    for (k = 0; k < 3; ++k) {
        gen_memory *m = gen_memory_create(g, num[k], err);
        if (m == NULL) {
            return -1;
        }
        crc[k][0] = gen_memory_crc(m, CD_CRC_HEAD);
        crc[k][1] = gen_memory_crc(m, CD_CRC_DATA);
        gen_memory_destroy(m);
    }
    return 0;
}

/* A field's line in the initializer of the struct. */
static void emit_member(emitter *em, int f)
{
    const cd_gen *g = em->g;
    const char *name = gen_fields[f].name;
    fprintf(em->f, "    .%s = ", name);
    switch (gen_fields[f].kind) {
    case GEN_K_VERSION: fprintf(em->f, "CD_TABLE_VERSION"); break;
    case GEN_K_U32: fprintf(em->f, "0x%08llxu", (unsigned long long)gen_field_int(g, f, 0)); break;
    case GEN_K_CRC: {
        const int part = f == GEN_F_crc_head ? 0 : 1;
        fprintf(em->f, "CD_CRC_V(0x%08lxu, 0x%08lxu, 0x%08lxu)", (unsigned long)em->crc[2][part],
                (unsigned long)em->crc[1][part], (unsigned long)em->crc[0][part]);
        break;
    }
    case GEN_K_REAL: emit_value(em, f, 0); break;
    case GEN_K_NAMES:
    case GEN_K_INDICES:
    case GEN_K_REALS:
    case GEN_K_GROUPED:
    case GEN_K_U32S: fprintf(em->f, "%s_%s", g->name, name); break;
    case GEN_K_DIM:
    case GEN_K_FLAG:
    case GEN_K_INDEX:
    case GEN_K_FORMAT: fprintf(em->f, "%lld", gen_field_int(g, f, 0)); break;
    }
    fprintf(em->f, ",\n");
}

static int is_array(gen_kind k)
{
    return k == GEN_K_NAMES || k == GEN_K_INDICES || k == GEN_K_REALS || k == GEN_K_GROUPED ||
           k == GEN_K_U32S;
}

static void emit_source(emitter *em)
{
    FILE *f = em->f;
    const cd_gen *g = em->g;
    const cd_ssm *s = &g->ssm;
    const char *st = g->name;
    char src[GEN_TEXT_LEN];
    int k;

    fprintf(f,
            "/* cd_%s.c - GENERATED by %s (`crankdamp tables`); do not edit.\n"
            " * From: %s (FNV-1a 64 of its files: 0x%016llx)\n"
            " * Table format %d; the fixed-point values use the Q formats in the struct.\n",
            st, em->generator, gen_comment_text(g->source, src, sizeof src), g->hash,
            CD_TABLE_VERSION);
    if (s->n_truncated > 0) {
        fprintf(f,
                " * Shaft: %d masses (ring excluded), %d modal states kept (modes up to %.1f Hz),\n"
                " * %d truncated (static correction), step %.9g s.\n",
                s->n_dof, s->n_state, g->keep_hz, s->n_truncated, s->step_s);
    } else {
        fprintf(f, " * Shaft: %d masses (ring excluded), %d modal states: every mode kept,\n"
                   " * none truncated, step %.9g s.\n",
                s->n_dof, s->n_state, s->step_s);
    }
    fprintf(f,
            " */\n"
            "#include \"cd_%s.h\"\n\n"
            "#if !defined(CD_%s_HEADER_HASH) || CD_%s_HEADER_HASH != 0x%016llxULL\n"
            "#error \"cd_%s.h is not the header generated with cd_%s.c: regenerate both with crankdamp tables\"\n"
            "#endif\n"
            "#if CD_TABLE_VERSION != %d\n"
            "#error \"cd_%s.c was generated for table format %d: regenerate it with crankdamp tables\"\n"
            "#endif\n\n"
            "#if CD_NUM == CD_NUM_FIXED\n"
            "#define CD_V(fixed, real) (fixed)\n"
            "#define CD_CRC_V(fixed, single, dbl) (fixed)\n"
            "#elif CD_NUM == CD_NUM_FLOAT\n"
            "#define CD_V(fixed, real) CD_R(real)\n"
            "#define CD_CRC_V(fixed, single, dbl) (single)\n"
            "#else\n"
            "#define CD_V(fixed, real) CD_R(real)\n"
            "#define CD_CRC_V(fixed, single, dbl) (dbl)\n"
            "#endif\n\n",
            st, em->up, em->up, em->header_hash, st, st, CD_TABLE_VERSION, st, CD_TABLE_VERSION);
    for (k = 0; k < GEN_N_FIELDS; ++k) {
        if (is_array(gen_fields[k].kind)) {
            emit_array(em, k);
        }
    }
    fprintf(f, "\nconst cd_tables cd_%s_tables = {\n", st);
    for (k = 0; k < GEN_N_FIELDS; ++k) {
        emit_member(em, k);
    }
    fprintf(f, "};\n");
}

static void emit_header(FILE *f, const cd_gen *g, const char *generator, const char *up)
{
    char src[GEN_TEXT_LEN];
    int k;
    fprintf(f,
            "/* cd_%s.h - GENERATED by %s (`crankdamp tables`); do not edit.\n"
            " * From: %s (FNV-1a 64 of its files: 0x%016llx)\n"
            " */\n"
            "#ifndef CD_%s_H\n#define CD_%s_H\n\n"
            "#include \"cd_tables.h\"\n\n"
            "#define CD_%s_N_MASS %d\n#define CD_%s_N_STATE %d\n#define CD_%s_N_SECTION %d\n"
            "#define CD_%s_N_CYL %d\n\n"
            "extern const cd_tables cd_%s_tables;\n\n",
            g->name, generator, gen_comment_text(g->source, src, sizeof src), g->hash, up, up, up,
            g->ssm.n_dof, up, g->ssm.n_state, up, g->n_section, up, g->n_cyl, g->name);
    fprintf(f, "/* the fixed-point formats, for a core built with -DCD_CONST_Q=CD_%s_ */\n", up);
    for (k = 0; k < GEN_N_FIELDS; ++k) {
        if (gen_fields[k].kind == GEN_K_FORMAT) {
            fprintf(f, "#define CD_%s_%s %lld\n", up, gen_fields[k].name, gen_field_int(g, k, 0));
        }
    }
}

/* The header: its text in memory first, for the hash the source checks
 * (FNV-1a 64 of everything above the hash's own lines). */
static int write_header(emitter *em, cd_outfile *o)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    if (mem == NULL) {
        return cd_err_set(em->err, o->dst, 0, "", "out of memory");
    }
    emit_header(mem, em->g, em->generator, em->up);
    if (fclose(mem) != 0) {
        free(buf);
        return cd_err_set(em->err, o->dst, 0, "", "out of memory");
    }
    em->header_hash = csv_fnv1a64(CSV_FNV_OFFSET, buf, len);
    (void)fwrite(buf, 1, len, o->f);
    fprintf(o->f,
            "\n/* FNV-1a 64 of this header above this comment: cd_%s.c refuses another */\n"
            "#define CD_%s_HEADER_HASH 0x%016llxULL\n\n#endif\n",
            em->g->name, em->up, em->header_hash);
    free(buf);
    return 0;
}

/* Both files to temporaries in dir, synced, then renamed: the source
 * first, the header last.  A reader between the two renames sees a new
 * source with the old header, which the source's hash check refuses at
 * compile time; a failure before the renames leaves both old files. */
int gen_write(const cd_gen *g, const char *dir, const char *generator, cd_err *err)
{
    char dst_c[CD_OUT_PATH_LEN], dst_h[CD_OUT_PATH_LEN];
    cd_outfile oc, oh;
    emitter em;
    size_t i;
    int n1, n2;
    if (gen_check(g, err) != 0) {
        return -1;
    }
    memset(&em, 0, sizeof em);
    if (table_crcs(g, em.crc, err) != 0) {
        return -1;
    }
    em.generator = generator;
    em.g = g;
    em.err = err;
    for (i = 0; g->name[i] != '\0' && i + 1 < sizeof em.up; ++i) {
        char ch = g->name[i];
        em.up[i] = (ch >= 'a' && ch <= 'z') ? (char)(ch - 'a' + 'A') : ch;
    }
    n1 = snprintf(dst_c, sizeof dst_c, "%s/cd_%s.c", dir, g->name);
    n2 = snprintf(dst_h, sizeof dst_h, "%s/cd_%s.h", dir, g->name);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof dst_c || (size_t)n2 >= sizeof dst_h) {
        return cd_err_set(err, dir, 0, "", "output path too long");
    }
    if (cd_out_open(&oh, dst_h, err) != 0) {
        return -1;
    }
    if (cd_out_open(&oc, dst_c, err) != 0) {
        cd_out_abort(&oh);
        return -1;
    }
    if (write_header(&em, &oh) != 0) {
        cd_out_abort(&oh);
        cd_out_abort(&oc);
        return -1;
    }
    em.f = oc.f;
    emit_source(&em);
    if (em.failed) {
        cd_out_abort(&oh);
        cd_out_abort(&oc);
        return -1; /* err names the field (gen_fixed) */
    }
    return cd_out_commit_pair(&oc, &oh, err);
}

long gen_table_bytes(const cd_gen *g, int real_bytes)
{
    long n = 0;
    int f;
    for (f = 0; f < GEN_N_FIELDS; ++f) {
        switch (gen_fields[f].kind) {
        case GEN_K_REALS:
        case GEN_K_GROUPED: n += (long)real_bytes * gen_field_len(g, f); break;
        case GEN_K_U32S: n += 4L * gen_field_len(g, f); break;
        case GEN_K_INDICES: n += gen_field_len(g, f); break;
        default: break; /* scalars are in the struct; names are not counted */
        }
    }
    return n;
}

void gen_summary(const cd_gen *g, FILE *out)
{
    const cd_ssm *s = &g->ssm;
    int b;
    fprintf(out, "tables %s from %s (hash 0x%016llx)\n", g->name, g->source, g->hash);
    fprintf(out, "  shaft masses (ring excluded) %d, inputs %d, sections %d, cylinders %d\n",
            s->n_dof, s->n_in, g->n_section, g->n_cyl);
    fprintf(out, "  step %.6g s (%.0f Hz); excitation up to %.1f Hz; ", s->step_s, 1.0 / s->step_s,
            g->max_excitation_hz);
    if (s->n_truncated > 0) {
        fprintf(out, "modes kept up to %.1f Hz\n", g->keep_hz);
    } else {
        fprintf(out, "every mode kept\n");
    }
    fprintf(out, "  modal states %d in %d blocks; %d blocks truncated (lowest %.1f Hz)\n",
            s->n_state, s->n_block, s->n_truncated, s->truncated_min_hz);
    fprintf(out, "  block frequencies (Hz) / damping ratio:");
    for (b = 0; b < s->n_block; ++b) {
        double wn = hypot(s->block_re[b], s->block_im[b]);
        fprintf(out, " %.2f/%.4f", wn / (2.0 * CD_PI), wn > 0.0 ? -s->block_re[b] / wn : 0.0);
    }
    fprintf(out, "\n");
    fprintf(out, "  gas torque map %d x %d (rows in manifold and heat fraction), interpolation error "
                 "%.3g %% of peak; boost law %d points\n",
            g->n_gas, CD_GEN_ANGLE_N, 100.0 * g->gas_interp_err_rel, g->n_boost);
    if (g->has_damper) {
        fprintf(out, "  viscosity table %d points, interpolation error %.3g %%; SMA points %d\n",
                g->n_visc, 100.0 * g->visc_interp_err_rel, g->n_sma);
    }
    if (g->has_ageing) {
        fprintf(out, "  health: oil ageing table %d points (%.3g K apart), interpolation error %.3g %% "
                     "(worst, at the cold end)\n",
                g->n_age, g->age_step_degc, 100.0 * g->age_interp_err_rel);
    }
    fprintf(out, "  worst case (steady, before x%.0f head-room): input %.4g N m, angle %.4g rad, "
                 "speed %.4g rad/s, torque %.4g N m, stress %.4g MPa, damper %.4g W\n",
            CD_GEN_MARGIN, g->worst_input_nm, g->worst_angle_rad, g->worst_speed_rad_per_s,
            g->worst_torque_nm, g->worst_stress_pa / 1e6, g->worst_power_w);
    if (!g->ext_l1_finite) {
        fprintf(out, "  external torque: accepted +-%.4g N m; a mode without damping: no range is carried "
                     "for every waveform (a saturation is flagged)\n",
                g->ext_torque_max_nm);
    } else {
        fprintf(out, "  external torque: accepted +-%.4g N m (the formats carry +-%.4g for any waveform); "
                     "per N m, l1 gains: angle %.4g rad, speed %.4g rad/s, torque %.4g N m, stress "
                     "%.4g MPa, film %.4g N m; rigid-body hold %.3g 1/s%s\n",
                g->ext_torque_max_nm, g->ext_capacity_nm, g->ext_l1[GEN_EXT_ANGLE],
                g->ext_l1[GEN_EXT_SPEED], g->ext_l1[GEN_EXT_TORQUE], g->ext_l1[GEN_EXT_STRESS] / 1e6,
                g->ext_l1[GEN_EXT_INPUT], g->hold_rate_per_s,
                g->hold_applied ? "" : " (the absolute damping is faster: not applied)");
    }
    fprintf(out, "  Q formats: state %d, input %d, angle %d, speed %d, torque %d, stress %d, "
                 "pq %d, bd %d, gas %d, eta %d, temp %d\n",
            g->q_state, g->q_input, g->q_angle, g->q_speed, g->q_torque, g->q_stress, g->q_pq,
            g->q_bd, g->q_gas, g->q_eta, g->q_temp);
    fprintf(out, "  table arrays %ld bytes (float or fixed build), %ld (double build), "
                 "plus the %d-byte cd_tables struct of this host\n",
            gen_table_bytes(g, 4), gen_table_bytes(g, 8), (int)sizeof(cd_tables));
}
