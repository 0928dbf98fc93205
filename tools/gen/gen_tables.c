/* gen_tables.c - see gen_tables.h */
#include "gen_tables.h"

#include "crankdamp.h" /* CD_TEMP_EXTRA_BITS */

#include "excitation.h"
#include "maxwell.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- numbers -> fixed-point formats --------------------------------- */

/* Largest number of fractional bits q in [lo, hi] with max_abs * 2^q <
 * 2^31 - 1 (so that every value of the array fits an int32, gen_fixed's
 * rule); hi for all zeros (or NaN). */
int gen_q_fit_in(double max_abs, int lo, int hi)
{
    double lq;
    int q;
    if (!(max_abs > 0.0)) {
        return hi;
    }
    /* clamped in double, then converted: no undefined cast for a huge or
     * tiny max_abs, and inf gives the coarsest format (gen_check refuses
     * non-finite entries by name) */
    lq = floor(log2(2147483647.0 / max_abs));
    lq = lq > (double)hi ? (double)hi : lq;
    lq = lq < (double)lo ? (double)lo : lq;
    q = (int)lq;
    /* floor(log2()) can land one too high when max_abs is a power of two;
     * at most one step is needed, the bound keeps any other case finite */
    while (q > lo && ldexp(max_abs, q) >= 2147483647.0) {
        --q;
    }
    return q;
}

/* gen_q_fit_in within the range of any format, [CD_Q_MIN, CD_Q_MAX]
 * (cd_schema.h); all zeros (or NaN): CD_Q_FRACTION, any format holds them. */
static int q_fit(double max_abs)
{
    if (!(max_abs > 0.0)) {
        return CD_Q_FRACTION;
    }
    return gen_q_fit_in(max_abs, CD_Q_MIN, CD_Q_MAX);
}

double gen_max_abs(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        m = fmax(m, fabs(v[i]));
    }
    return m;
}

/* A signal's format within the range its format field f allows (the
 * bounds cd_init checks, cd_schema.h): a signal that never gets large keeps
 * the finest format there, one that gets huge saturates at full scale
 * rather than leave the range. */
static int q_signal(const cd_gen *g, double max_abs_v, int f)
{
    long lo, hi;
    int q = q_fit(max_abs_v);
    gen_field_bounds(g, f, &lo, &hi);
    return q < lo ? (int)lo : (q > hi ? (int)hi : q);
}

/* max |v| over a rows x cols block of a row-major array of the given stride */
static double max_abs_2d(const double *v, int rows, int cols, int stride)
{
    double m = 0.0;
    int i;
    for (i = 0; i < rows; ++i) {
        m = fmax(m, gen_max_abs(v + i * stride, cols));
    }
    return m;
}

/* ---- build ----------------------------------------------------------- */

/* The C identifier stem of the tables from the description's file name:
 * the name without its last extension, lower case, every character that
 * cannot stand in an identifier as '_', and "e_" before a leading digit
 * ("2.0L.ini" -> e_2_0l).  A name that does not fit is an error, not cut:
 * two long names must not become the same tables. */
static int name_from_path(const char *path, char *out, size_t cap, cd_err *err)
{
    const char *base = strrchr(path, '/');
    const char *dot;
    size_t n = 0, len;
    base = base != NULL ? base + 1 : path;
    dot = strrchr(base, '.');
    len = dot != NULL && dot != base ? (size_t)(dot - base) : strlen(base);
    if (len == 0) {
        return cd_err_set(err, path, 0, "", "the file name gives no name for the tables");
    }
    if (base[0] >= '0' && base[0] <= '9') {
        out[n++] = 'e';
        out[n++] = '_';
    }
    if (n + len >= cap) {
        return cd_err_set(err, path, 0, "",
                          "the file name is too long for the tables' name (at most %d "
                          "characters)",
                          (int)(cap - 1u - n));
    }
    for (; len > 0; --len) {
        char ch = *base++;
        if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_') {
            out[n++] = ch;
        } else if (ch >= 'A' && ch <= 'Z') {
            out[n++] = (char)(ch - 'A' + 'a');
        } else {
            out[n++] = '_';
        }
    }
    out[n] = '\0';
    return 0;
}

/* A viscous ring link without [damper]: the core's film with a constant
 * coefficient, c = eta S with S = 1 m3 and eta = c at every temperature; no
 * heat (no heat capacity is known), no SMA. */
static void link_only_tables(const cd_engine *e, cd_gen *g, double *c_lo, double *c_hi)
{
    int i;
    for (i = 0; i < CD_VISC_N_T; ++i) {
        g->eta[i] = g->link_c_nms_per_rad;
    }
    g->ring_inertia_kgm2 = e->mass[g->ring_mass].inertia_kgm2;
    g->ring_step_per_inertia = g->ssm.step_s / g->ring_inertia_kgm2;
    g->shear_axial_m3 = 1.0;
    g->shear_radial_m3[0] = 0.0;
    g->gap_radial_m[0] = 0.0;
    g->step_heat_k_per_w = 0.0;
    *c_lo = *c_hi = g->link_c_nms_per_rad;
}

/* The film's shear geometry: the axial part and the radial part per SMA
 * gap (one gap without an SMA). */
static void film_geometry(const cd_damper *d, cd_gen *g)
{
    /* S(h) = R / h + Ax (oil.h): split it with two gaps, so that the formula
     * lives in one place only: R / h = 2 (S(h) - S(2h)). */
    double h0 = d->sma.present ? d->sma.gap_cold_m : d->radial_gap_m;
    double rad0 = 2.0 * (oil_shear_geometry_m3(d, h0) - oil_shear_geometry_m3(d, 2.0 * h0));
    int i;
    g->shear_axial_m3 = oil_shear_geometry_m3(d, h0) - rad0;
    if (d->sma.present) {
        g->n_sma = CD_GEN_N_SMA;
        for (i = 0; i < CD_GEN_N_SMA; ++i) {
            double xi = (double)i / (double)(CD_GEN_N_SMA - 1);
            double h = d->sma.gap_cold_m + xi * (d->sma.gap_hot_m - d->sma.gap_cold_m);
            g->shear_radial_m3[i] = rad0 * h0 / h;
            g->gap_radial_m[i] = h;
        }
    } else {
        g->shear_radial_m3[0] = rad0;
        g->gap_radial_m[0] = h0;
    }
}

/* The link coefficient's range over the tables: coldest oil in the
 * narrowest gap, hottest in the widest. */
static void link_c_range(const cd_gen *g, double *c_lo, double *c_hi)
{
    double s_min = g->shear_axial_m3 + g->shear_radial_m3[g->n_sma - 1];
    double s_max = g->shear_axial_m3 + g->shear_radial_m3[0];
    if (s_min > s_max) {
        double t = s_min;
        s_min = s_max;
        s_max = t;
    }
    *c_hi = g->eta[0] * s_max;                 /* coldest oil, narrowest gap */
    *c_lo = g->eta[CD_VISC_N_T - 1] * s_min;   /* hottest oil, widest gap */
}

static int damper_tables(const cd_engine *e, cd_gen *g, double *c_lo, double *c_hi,
                         cd_err *err)
{
    const cd_damper *d = &e->damper;
    double a_pas, b_k, rms;
    int i;
    g->n_visc = CD_VISC_N_T;
    g->visc_t0_degc = CD_VISC_T_MIN_DEGC;
    g->visc_step_degc = CD_VISC_T_STEP_DEGC;
    g->n_sma = 1;
    g->has_maxwell = 0;
    g->worst_tau_s[0] = g->worst_tau_s[1] = 0.0;
    g->conv_rpm0 = 0.0;
    g->conv_step_rpm = CD_GEN_OVERSPEED * (e->speed_max_rpm > 0.0 ? e->speed_max_rpm : 1.0) /
                       (double)(CD_GEN_N_CONV - 1);
    if (!g->has_damper) {
        /* no ring: the damper signals stay zero; keep the tables well formed */
        for (i = 0; i < CD_VISC_N_T; ++i) {
            g->eta[i] = 0.0;
        }
        *c_lo = *c_hi = 0.0;
        return 0;
    }
    if (!g->oil_damper) {
        link_only_tables(e, g, c_lo, c_hi);
        return 0;
    }
    if (oil_law(&e->oil, &a_pas, &b_k, &rms, err) != 0) {
        return -1;
    }
    oil_visc_table_fill(a_pas, b_k, g->eta);
    g->visc_interp_err_rel = oil_visc_table_max_interp_err(g->eta, a_pas, b_k, NULL);
    g->has_maxwell = e->oil.shear_modulus_pa > 0.0;
    for (i = 0; g->has_maxwell && i < CD_VISC_N_T; ++i) {
        /* the share of a step the film's spring keeps (core/cd_numtype_impl.h,
         * maxwell_torque): tau / (tau + step), tau = eta / G at the node */
        double tau = maxwell_tau_s(&e->oil, g->eta[i], oil_visc_table_temp_degc(i));
        g->maxwell_keep[i] = tau / (tau + g->ssm.step_s);
        g->worst_tau_s[0] = i == CD_VISC_N_T - 1 ? tau : g->worst_tau_s[0]; /* with c_lo */
        g->worst_tau_s[1] = i == 0 ? tau : g->worst_tau_s[1];               /* with c_hi */
    }
    g->ring_inertia_kgm2 = e->mass[d->ring].inertia_kgm2;
    g->ring_step_per_inertia = g->ssm.step_s / g->ring_inertia_kgm2;
    film_geometry(d, g);
    g->step_heat_k_per_w = g->ssm.step_s / d->heat_capacity_j_per_k;
    for (i = 0; i < CD_GEN_N_CONV; ++i) {
        g->conv_w_per_k[i] = oil_convection_w_per_k(d, g->conv_step_rpm * (double)i);
    }
    g->engine_conductance_w_per_k = d->engine_conductance_w_per_k;
    if (d->sma.present) {
        g->sma_as = d->sma.austenite_start_degc;
        g->sma_af = d->sma.austenite_finish_degc;
        g->sma_ms = d->sma.martensite_start_degc;
        g->sma_mf = d->sma.martensite_finish_degc;
    }
    link_c_range(g, c_lo, c_hi);
    return 0;
}

void gen_options_default(cd_gen_options *opt)
{
    opt->keep_hz = -1.0;
    opt->ext_mass = NULL;
    opt->ext_amp_nm = 0.0;
    opt->ext_freq_hz = 0.0;
    opt->shaker_only = 0;
    opt->health = 0;
}

/* The shaft the core models (the ring removed: it has its own equation),
 * the names of its masses and the mass of each input. */
static int build_shaft(const cd_engine *e, const cd_gen_options *opt, cd_gen *g, int *input_dof,
                       cd_err *err)
{
    int c, i, n_ring;
    if (name_from_path(e->path, g->name, sizeof g->name, err) != 0) {
        return -1;
    }
    snprintf(g->source, sizeof g->source, "%s", e->path);
    g->hash = e->hash;
    /* the core's format has at least one cylinder: a description without
     * any (a bare CSV) gets one that carries no torque */
    g->null_cylinder = e->n_cyl < 1;
    g->n_cyl = g->null_cylinder ? 1 : e->n_cyl;
    g->n_input = g->n_cyl + CD_TABLE_EXTRA_INPUTS;
    if (g->n_input > CD_TABLE_MAX_INPUT || e->n_cyl > CD_TABLE_MAX_CYL) {
        return cd_err_set(err, e->path, 0, "cylinders", "too many cylinders for the core");
    }
    n_ring = model_ring(e, &g->ring_mass, &g->housing_mass, &g->link_c_nms_per_rad, err);
    if (n_ring < 0) {
        return -1;
    }
    if (n_ring > 1) {
        const cd_mass *ms = &e->mass[g->ring_mass];
        return cd_err_set(err, ms->src.file, ms->src.line, "damping_next_nms_per_rad",
                          "%d masses are held by a viscous link only ('%s' first); the core "
                          "models one damper ring: tie the others elastically or merge them",
                          n_ring, ms->name);
    }
    g->has_damper = n_ring == 1;
    g->oil_damper = e->damper.present;
    if (g->has_damper && !g->oil_damper &&
        e->mass[g->ring_mass].damping_abs_nms_per_rad != 0.0) {
        const cd_mass *ms = &e->mass[g->ring_mass];
        return cd_err_set(err, ms->src.file, ms->src.line, "damping_abs_nms_per_rad",
                          "mass '%s' is a ring held by its viscous link only; the core's ring "
                          "has no damping to ground: give 0 (or put it on the housing '%s')",
                          ms->name, e->mass[g->housing_mass].name);
    }
    if (model_build(e, CD_RING_NONE, 0.0, &g->model, err) != 0) {
        return -1;
    }
    if (g->model.n > CD_TABLE_MAX_MASS) {
        return cd_err_set(err, e->path, 0, "mass_elastic_csv", "too many masses for the core (%d > %d)",
                          g->model.n, CD_TABLE_MAX_MASS);
    }
    for (i = 0; i < g->model.n; ++i) {
        snprintf(g->mass_name[i], CD_NAME_LEN, "%s", e->mass[g->model.mass_of_dof[i]].name);
    }
    input_dof[0] = 0; /* the null cylinder's (no torque) */
    for (c = 0; c < e->n_cyl; ++c) {
        input_dof[c] = g->model.dof_of_mass[e->cyl_mass[c]];
    }
    g->load_dof = e->load_mass >= 0 ? g->model.dof_of_mass[e->load_mass] : 0;
    g->housing_dof = g->has_damper ? g->model.dof_of_mass[g->housing_mass] : 0;
    g->ext_dof = g->load_dof;
    if (opt->ext_mass != NULL) {
        int mi = engine_find_mass(e, opt->ext_mass);
        if (mi < 0 || g->model.dof_of_mass[mi] < 0) {
            return cd_err_set(err, e->path, 0, "ext_mass",
                              "'%s' is not a mass of the shaft model (the ring is not one)",
                              opt->ext_mass);
        }
        g->ext_dof = g->model.dof_of_mass[mi];
    }
    /* the inputs after the cylinders, in the order of cd_tables.h */
    input_dof[g->n_cyl] = g->load_dof;
    input_dof[g->n_cyl + 1] = g->housing_dof;
    input_dof[g->n_cyl + 2] = g->ext_dof;
    return 0;
}

/* The real modal form of the shaft, its modes kept to twice the
 * excitation band unless the options say otherwise. */
static int build_modes(const cd_engine *e, const cd_gen_options *opt, cd_gen *g,
                       const int *input_dof, cd_err *err)
{
    g->max_excitation_hz = e->n_cyl > 0 ? e->max_order * CD_GEN_OVERSPEED * e->speed_max_rpm / 60.0
                                        : 0.0;
    if (opt->ext_amp_nm > 0.0) {
        /* a shaker's frequency is part of the band (all the band of a
         * description without cylinders) */
        g->max_excitation_hz = fmax(g->max_excitation_hz, opt->ext_freq_hz);
    }
    /* a description without cylinders has no engine band to truncate to:
     * every mode is kept (exact) unless the options say otherwise */
    g->keep_hz = opt->keep_hz >= 0.0 ? opt->keep_hz : (e->n_cyl > 0 ? 2.0 * g->max_excitation_hz : 0.0);
    if (ssm_build(&g->model, g->n_input, input_dof, e->step_s, g->keep_hz, &g->ssm, err) != 0) {
        return -1;
    }
    if (opt->keep_hz < 0.0 && g->ssm.n_truncated > 0) {
        /* Truncation pays only if the static correction (angle and speed of
         * every mass from every input: 2 n_mass n_in multiply-adds a step)
         * costs less than the states it saves (each: its inputs, its
         * angle and speed rows and its block).  Otherwise keep every mode:
         * cheaper, and exact. */
        int dropped = 2 * g->model.n - 1 - g->ssm.n_state;
        int cost_d = 2 * g->model.n * g->n_input;
        int cost_states = dropped * (g->n_input + 2 * g->model.n + 2);
        if (cost_d >= cost_states) {
            g->keep_hz = 0.0;
            memset(&g->ssm, 0, sizeof g->ssm);
            if (ssm_build(&g->model, g->n_input, input_dof, e->step_s, 0.0, &g->ssm, err) != 0) {
                return -1;
            }
        }
    }
    if (g->ssm.n_state > CD_TABLE_MAX_STATE) {
        return cd_err_set(err, e->path, 0, "", "too many retained states for the core");
    }
    gen_hold_rigid(e, opt, g);
    return 0;
}

/* The elastic sections: shaft and branches (the viscous link is the damper). */
static int build_sections(const cd_engine *e, cd_gen *g, cd_err *err)
{
    int i;
    g->n_section = 0;
    for (i = 0; i < e->n_conn; ++i) {
        const cd_conn *cn = &e->conn[i];
        int s = g->n_section;
        if (cn->kind == CD_CONN_VISCOUS) {
            continue;
        }
        if (s >= CD_TABLE_MAX_SECTION) {
            return cd_err_set(err, cn->src.file, cn->src.line, "", "too many sections for the core");
        }
        snprintf(g->section_name[s], CD_NAME_LEN, "%s", cn->name);
        g->section_a[s] = g->model.dof_of_mass[cn->a];
        g->section_b[s] = g->model.dof_of_mass[cn->b];
        g->section_k[s] = cn->stiffness_nm_per_rad;
        /* nominal shear stress of a solid round shaft, tau = 16 T / (pi d^3)
         * (Roark's Formulas for Stress and Strain, torsion of a circular
         * section), times the stress concentration factor */
        g->stress_per_torque[s] =
            cn->diameter_m > 0.0
                ? cn->stress_factor * 16.0 / (CD_PI * cn->diameter_m * cn->diameter_m * cn->diameter_m)
                : 0.0;
        ++g->n_section;
    }
    return 0;
}

/* Give every block the same range: its worst case becomes 1, or, when
 * the external torque's full range t_nm on top of it needs more, that sum
 * becomes CD_GEN_MARGIN (the state format carries 2 CD_GEN_MARGIN). */
static void scale_blocks(cd_gen *g, double t_nm)
{
    double scale[CD_SSM_MAX_Z];
    int b, row;
    for (b = 0, row = 0; b < g->ssm.n_block; ++b) {
        double w = g->worst_state[row];
        double x = g->ext_l1_state[row];
        if (g->ssm.block_size[b] == 2) {
            w = fmax(w, g->worst_state[row + 1]);
            x = fmax(x, g->ext_l1_state[row + 1]);
        }
        w = fmax(w, (w + x * t_nm) / CD_GEN_MARGIN);
        scale[b] = w > 0.0 ? 1.0 / w : 1.0;
        g->block_scale[b] = scale[b];
        row += g->ssm.block_size[b];
    }
    ssm_scale_blocks(&g->ssm, scale);
}

/* The film torque's path: the housing's speed one step after a unit torque
 * on it, and, since the core applies the film torque one step late
 * (cd_tables.h), the bd column of the housing as the block rotation of its
 * input column and the outputs' share Ca Bd_h, Cs Bd_h. */
static void housing_film(cd_gen *g)
{
    const int ih = g->n_cyl + 1, nin = g->n_input;
    const cd_ssm *s = &g->ssm;
    int b, r, i, j;
    g->housing_speed_gain = s->ds[g->housing_dof * nin + ih];
    for (j = 0; j < s->n_state; ++j) {
        g->housing_speed_gain += s->cs[g->housing_dof * CD_SSM_MAX_Z + j] * s->bd[j * nin + ih];
    }
    memcpy(g->bd_tab, s->bd, sizeof g->bd_tab);
    for (b = 0, r = 0; b < s->n_block; ++b) {
        double p = s->block_pq[2 * b], q = s->block_pq[2 * b + 1];
        double b1 = s->bd[r * nin + ih];
        if (s->block_size[b] == 2) {
            double b2 = s->bd[(r + 1) * nin + ih];
            g->bd_tab[r * nin + ih] = p * b1 + q * b2;
            g->bd_tab[(r + 1) * nin + ih] = -q * b1 + p * b2;
        } else {
            g->bd_tab[r * nin + ih] = p * b1;
        }
        r += s->block_size[b];
    }
    for (i = 0; i < g->model.n; ++i) {
        g->ca_h[i] = 0.0;
        g->cs_h[i] = 0.0;
        for (j = 0; j < s->n_state; ++j) {
            g->ca_h[i] += s->ca[i * CD_SSM_MAX_Z + j] * s->bd[j * nin + ih];
            g->cs_h[i] += s->cs[i * CD_SSM_MAX_Z + j] * s->bd[j * nin + ih];
        }
    }
}

/* Formats that let the fixed core sum products of different kinds in one
 * accumulator (one rounding, one conversion): the block rotation p x and
 * the inputs Bd u, and each output row Ca x with its film-torque share
 * ca_h u_h.  Each pair gets the finer common sum format both fit:
 * q_pq + q_state = q_bd + q_input, q_ca + q_state = q_ca_h + q_input
 * (likewise cs): the rules of cd_schema.h. */
static void common_sum(int *q_a, int q_x, int *q_b, int q_u)
{
    int sum = *q_a + q_x < *q_b + q_u ? *q_a + q_x : *q_b + q_u;
    *q_a = sum - q_x;
    *q_b = sum - q_u;
}

/* The formats of the shaft's arrays and signals: constants fill their
 * int32; signals keep CD_GEN_MARGIN head-room over the worst case, and
 * carry the external torque's accepted range on top of it (gen_ext_need). */
static void shaft_formats(cd_gen *g)
{
    const cd_ssm *s = &g->ssm;
    g->q_time = q_fit(s->step_s);
    g->q_pq = q_fit(gen_max_abs(s->block_pq, 2 * s->n_block));
    g->q_bd = q_fit(gen_max_abs(g->bd_tab, s->n_state * s->n_in));
    g->q_ca_h = q_fit(gen_max_abs(g->ca_h, s->n_dof));
    g->q_cs_h = q_fit(gen_max_abs(g->cs_h, s->n_dof));
    g->q_state = q_fit(CD_GEN_MARGIN);
    /* head-room over the steady worst case, and at least every cylinder
     * input's instantaneous bound (a measured trace's peak can exceed the
     * margin over its largest order), the external torque's range and the
     * film torque it drives on top of the engine's */
    g->q_input = q_signal(g, fmax(fmax(CD_GEN_MARGIN * g->worst_input_nm, g->cyl_input_peak_nm),
                                  gen_ext_need(g, g->worst_input_nm, GEN_EXT_INPUT)),
                          GEN_F_q_input);
    g->q_ca = q_fit(max_abs_2d(s->ca, s->n_dof, s->n_state, CD_SSM_MAX_Z));
    g->q_cs = q_fit(max_abs_2d(s->cs, s->n_dof, s->n_state, CD_SSM_MAX_Z));
    common_sum(&g->q_pq, g->q_state, &g->q_bd, g->q_input);
    common_sum(&g->q_ca, g->q_state, &g->q_ca_h, g->q_input);
    common_sum(&g->q_cs, g->q_state, &g->q_cs_h, g->q_input);
    g->q_da = q_fit(gen_max_abs(s->da, s->n_dof * s->n_in));
    g->q_ds = q_fit(gen_max_abs(s->ds, s->n_dof * s->n_in));
    g->q_angle = q_fit(fmax(CD_GEN_MARGIN * g->worst_angle_rad, gen_ext_need(g, g->worst_angle_rad, GEN_EXT_ANGLE)));
    g->q_speed = q_signal(g, fmax(CD_GEN_MARGIN * g->worst_speed_rad_per_s,
                                  gen_ext_need(g, g->worst_speed_rad_per_s, GEN_EXT_SPEED)),
                          GEN_F_q_speed);
    g->q_k = q_fit(gen_max_abs(g->section_k, g->n_section));
    g->q_torque = q_fit(fmax(CD_GEN_MARGIN * g->worst_torque_nm, gen_ext_need(g, g->worst_torque_nm, GEN_EXT_TORQUE)));
    g->q_stress_per_torque = q_fit(gen_max_abs(g->stress_per_torque, g->n_section)); /* >= the nominal */
    g->q_mean_gain = q_fit(fmax(gen_max_abs(&g->mean_gain[0][0], CD_MAX_CONN * CD_MAX_CYL),
                                gen_max_abs(g->mean_gain_sum, g->n_section)));
    /* the over-stress limit is held in the stresses' format: it must fit
     * as well as the stresses (a shaft without stress data has none) */
    g->q_stress = q_fit(fmax(fmax(CD_GEN_MARGIN * g->worst_stress_pa, g->stress_limit_pa),
                             gen_ext_need(g, g->worst_stress_pa, GEN_EXT_STRESS)));
    /* the core adds the ring's step / J to it in this format */
    g->q_gain = q_fit(fabs(g->housing_speed_gain) + fabs(g->ring_step_per_inertia));
}

/* The formats of the excitation, oil and heat tables and their signals. */
static void table_formats(cd_gen *g)
{
    /* the core forms row 0 minus the friction in this format */
    g->q_gas = q_fit(gen_max_abs(&g->gas_torque[0][0], CD_GEN_GAS_ROWS * CD_GEN_ANGLE_N) +
                     gen_max_abs(g->friction_nm, CD_GEN_N_LOAD));
    g->q_boost_slope = q_fit(gen_max_abs(g->boost_slope_per_rpm, g->n_boost));
    g->q_inertia_shape = q_fit(gen_max_abs(g->inertia_shape, CD_GEN_ANGLE_N));
    g->q_rpm_to_phase = q_fit(g->rpm_to_phase);
    g->q_rpm = q_fit(g->speed_max_rpm);
    g->q_ring = q_fit(g->ring_step_per_inertia);
    g->q_visc_step = q_fit(1.0 / g->visc_step_degc);
    g->q_conv_step = q_fit(1.0 / g->conv_step_rpm);
    g->q_gap = q_fit(gen_max_abs(g->gap_radial_m, g->n_sma));
    g->q_rpm2 = q_fit(g->speed_max_rpm * g->speed_max_rpm);
    g->q_load = CD_Q_FRACTION;
    g->q_eta = q_fit(gen_max_abs(g->eta, g->n_visc));
    /* the core adds the two parts in this format */
    g->q_shear = q_fit(g->shear_axial_m3 + gen_max_abs(g->shear_radial_m3, g->n_sma));
    g->q_coef = q_signal(g, CD_GEN_MARGIN * g->worst_coef, GEN_F_q_coef);
    g->q_temp = q_fit(256.0); /* any temperature below 512 degC in magnitude */
    g->q_heat = q_fit(g->step_heat_k_per_w);
    g->q_conv = q_fit(fmax(gen_max_abs(g->conv_w_per_k, CD_GEN_N_CONV), g->engine_conductance_w_per_k));
    /* the heat balance sums the film's power and the two heat paths in
     * this format (core: heat_balance): at most the film's worst power plus
     * (hA + G) times the widest difference the temperature clamps allow,
     * the oil at temp_max and the air and the nose at temp_min (a locked or
     * a free ring cooling has no film power at all) */
    {
        /* with the external torque's film power on top of the engine's,
         * (sqrt(P) + sqrt(c) l1_y T)^2; no coarser than the heat balance's
         * shift allows (cd_schema.h, heat_shift_min), which the steady
         * sizing always meets: beyond, the accepted range narrows */
        double film_w = sqrt(g->worst_power_w) + g->ext_l1_power * g->ext_torque_max_nm;
        int q_min = 1 + g->q_temp + CD_TEMP_EXTRA_BITS - g->q_heat;
        double steady_w = CD_GEN_MARGIN * (g->worst_power_w + gen_heat_paths_w(g));
        g->q_power = q_signal(g, fmax(steady_w, fmin(film_w * film_w + gen_heat_paths_w(g),
                                                     ldexp(steady_w, CD_GEN_EXT_BITS))),
                              GEN_F_q_power);
        g->q_power = g->q_power < q_min ? q_min : g->q_power;
    }
}

int gen_build(const cd_engine *e, const cd_gen_options *opt, cd_gen *g, cd_err *err)
{
    int input_dof[CD_SSM_MAX_IN];
    double link_c[2];

    if (build_shaft(e, opt, g, input_dof, err) != 0 || build_modes(e, opt, g, input_dof, err) != 0 ||
        build_sections(e, g, err) != 0 || gen_stress_tables(e, g, err) != 0) {
        return -1;
    }
    if (gen_excitation_tables(e, g, err) != 0 ||
        damper_tables(e, g, &link_c[0], &link_c[1], err) != 0) {
        return -1;
    }
    /* the film's coefficient at both ends of the viscosity table */
    g->worst_coef = link_c[1];
    if (gen_worst_case(e, opt, g, link_c, g->has_damper ? 2 : 1, err) != 0 ||
        gen_ext_envelope(g, link_c, g->has_damper ? 2 : 1, err) != 0) {
        return -1;
    }
    /* the external torque's accepted range: the input format's head-room
     * over the steady worst case (a load fluctuation or a shaker up to
     * CD_GEN_MARGIN times the largest cylinder torque, 4.5 x the rated
     * torque of the reference), carried by every format below */
    g->ext_torque_max_nm = CD_GEN_MARGIN * g->worst_input_nm;
    g->ext_shaker_nm = opt->ext_amp_nm;
    scale_blocks(g, g->ext_torque_max_nm);
    housing_film(g);

    /* the description's operating range (without cylinders the speed only
     * turns the crank angle: any range from 0); the core clamps and flags a
     * speed below the minimum as one above the overspeed limit */
    g->speed_min_rpm = e->n_cyl > 0 ? e->speed_min_rpm : 0.0;
    g->speed_max_rpm = e->speed_max_rpm > 0.0 ? CD_GEN_OVERSPEED * e->speed_max_rpm : 1.0;
    g->temp_min_degc = CD_VISC_T_MIN_DEGC;
    g->temp_max_degc = CD_VISC_T_MAX_DEGC;
    g->oil_limit_degc = g->oil_damper ? e->oil.max_temp_degc : CD_VISC_T_MAX_DEGC;
    g->stress_limit_pa = e->material.allowable_stress_pa;
    shaft_formats(g);
    table_formats(g);
    /* what the formats carry (less than asked where a format hit the
     * bounds of its field): the accepted range narrows to it, so that no
     * torque inside it saturates; without a finite l1 norm (a mode with
     * no damping) no range is carried for every waveform, and the range
     * stays (the saturation flag tells) */
    g->ext_capacity_nm = g->ext_l1_finite ? gen_ext_capacity(g, gen_heat_paths_w(g)) : 0.0;
    if (g->ext_l1_finite && g->ext_capacity_nm < g->ext_torque_max_nm) {
        /* never below a shaker's amplitude: its sine is in the worst case */
        g->ext_torque_max_nm = fmax(g->ext_capacity_nm, g->ext_shaker_nm);
    }
    if (gen_health_tables(e, opt, g, err) != 0) {
        return -1;
    }
    /* what cd_init would refuse is refused here, naming the field */
    return gen_check(g, err);
}
