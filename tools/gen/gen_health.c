/* gen_health.c - the tables of the core's health counters (see
 * gen_tables.h, gen_health_tables).
 *
 * Fatigue.  Every section with a stress factor is counted: its nominal
 * shear stress folded into one row over the free modal state (the
 * section's stress factor x stiffness x the difference of its masses'
 * angle rows), the film torque's share and, with truncated modes, the
 * feed-through; the material's S-N curve (Basquin with the fatigue limit
 * at the knee, an integer exponent: the core evaluates it by repeated
 * squaring), its mean-stress correction and the window of the damage rate
 * (1 s).  See tools/physics/fatigue.h for the formulas.
 *
 * Oil ageing.  The silicone fluid's thermo-oxidative ageing is taken as
 * one thermally activated process: its rate is Arrhenius in the absolute
 * temperature T,
 *     r(T) = exp(-(Ea / R) (1 / T - 1 / T_ref)),
 * r(T_ref) = 1, so that the oil's life at T is life_ref / r(T) and an hour
 * at T consumes r(T) hours of the life at T_ref ("equivalent hours": the
 * Arrhenius relation between time to end point and temperature of thermal
 * endurance testing, IEC 60216-1, Electrical insulating materials -
 * Thermal endurance properties - Part 1: Ageing procedures and evaluation
 * of test results).  The description gives Ea, T_ref and the life there
 * ([oil] ageing_*, tools/FORMAT.md); for PDMS in air, T. H. Thomas and
 * T. C. Kendrick, "Thermal analysis of polydimethylsiloxanes. I. Thermal
 * degradation in controlled atmospheres", J. Polym. Sci. A-2 7 (1969)
 * 537-549, measured an apparent activation energy of thermo-oxidation of
 * 30 +- 2 kcal/mol (126 kJ/mol).
 *
 * The core integrates the consumed life fraction every step from a table
 * of the fraction one step consumes, r(T) step / life_ref, over the
 * tables' temperature range (1 K apart: linear interpolation of the
 * exponential is then within (d ln r/dT)^2 / 8 K^2 of it, 0.2 % at 80 degC
 * for 126 kJ/mol); no exponential is evaluated in the core.
 */
#include "gen_tables.h"

#include <math.h>

#define CD_KELVIN 273.15
#define CD_GEN_AGE_STEP_DEGC 1.0
/* the remaining life is held at this many reference lives (a cold oil's
 * remaining life is practically unbounded) */
#define CD_GEN_AGE_REMAINING_LIVES 64.0

/* the ageing rate relative to the reference temperature */
static double age_rate(const cd_oil *o, double temp_degc)
{
    const double b = o->ageing_activation_j_per_mol / CD_GAS_CONSTANT_J_PER_MOLK;
    return exp(-b * (1.0 / (temp_degc + CD_KELVIN) - 1.0 / (o->ageing_ref_degc + CD_KELVIN)));
}

static void neutral_tables(cd_gen *g)
{
    g->has_ageing = 0;
    g->n_age = 2;
    g->age_t0_degc = g->temp_min_degc;
    g->age_step_degc = g->temp_max_degc - g->temp_min_degc;
    g->age_per_step[0] = g->age_per_step[1] = 0.0;
    g->age_remaining_max_h = 0.0;
    g->age_interp_err_rel = 0.0;
}

/* ---- fatigue ---------------------------------------------------------- */

/* q_a + q_x = q_b + q_u: the finer common sum format both fit */
static void common_sum(int *q_a, int q_x, int *q_b, int q_u)
{
    int sum = *q_a + q_x < *q_b + q_u ? *q_a + q_x : *q_b + q_u;
    *q_a = sum - q_x;
    *q_b = sum - q_u;
}

/* The nominal shear stress of section sec as rows over the model: spt k
 * (angle_a - angle_b), the angles Ca x + ca_h u_h + Da u. */
static void fold_section(cd_gen *g, int r, int sec)
{
    const cd_ssm *s = &g->ssm;
    const int a = g->section_a[sec], b = g->section_b[sec];
    const double f = g->stress_per_torque[sec] * g->section_k[sec];
    int c;
    g->fat_section[r] = sec;
    for (c = 0; c < s->n_state; ++c) {
        g->fat_rows[r * s->n_state + c] = f * (s->ca[a * CD_SSM_MAX_Z + c] - s->ca[b * CD_SSM_MAX_Z + c]);
    }
    g->fat_h[r] = f * (g->ca_h[a] - g->ca_h[b]);
    for (c = 0; s->n_truncated > 0 && c < s->n_in; ++c) {
        g->fat_d[r * s->n_in + c] = f * (s->da[a * s->n_in + c] - s->da[b * s->n_in + c]);
    }
}

static int fatigue_tables(const cd_engine *e, cd_gen *g, cd_err *err)
{
    const cd_material *m = &e->material;
    const cd_ssm *s = &g->ssm;
    const double k = m->sn_exponent;
    int i;
    if (k != floor(k) || k < 1.0 || k > CD_SN_EXPONENT_MAX) {
        return cd_err_set(err, m->src.file, m->src.line, "sn_exponent",
                          "%g: the core's streaming damage (--health) needs a whole S-N exponent of 1 .. %d "
                          "(it evaluates the S-N curve as an integer power)",
                          k, CD_SN_EXPONENT_MAX);
    }
    g->n_fat = 0;
    for (i = 0; i < g->n_section; ++i) {
        if (g->stress_per_torque[i] > 0.0) {
            if (g->n_fat == CD_TABLE_MAX_FATIGUE) {
                return cd_err_set(err, e->path, 0, "stress",
                                  "more than %d sections with a stress factor: the core counts damage in at "
                                  "most %d (CD_TABLE_MAX_FATIGUE)",
                                  CD_TABLE_MAX_FATIGUE, CD_TABLE_MAX_FATIGUE);
            }
            fold_section(g, g->n_fat++, i);
        }
    }
    g->has_fatigue = g->n_fat > 0;
    g->rf_stack = CD_RF_MAX_STACK;
    g->fat_correction = m->mean_stress == CD_MEAN_NONE ? 0 : (m->mean_stress == CD_MEAN_GERBER ? 2 : 1);
    g->fat_inv_limit = 1.0 / m->fatigue_limit_pa;
    g->fat_inv_ultimate = 1.0 / m->ultimate_shear_pa;
    g->sn_exponent = (int)k;
    g->sn_exponent_low = m->sn_haibach ? 2 * (int)k - 1 : 0;
    g->sn_inv_knee = 1.0 / m->sn_knee_cycles;
    g->fat_rate_steps = (int)floor(1.0 / s->step_s + 0.5); /* one second */
    if (g->fat_rate_steps < 1 || g->fat_rate_steps > 65535) {
        return cd_err_set(err, e->path, 0, "step_s",
                          "the damage rate's window of 1 s is %d steps: 1 .. 65535 are possible",
                          g->fat_rate_steps);
    }
    g->fat_rate_per_h = 3600.0 / (g->fat_rate_steps * s->step_s);
    return 0;
}

static void neutral_fatigue(cd_gen *g)
{
    g->has_fatigue = 0;
    g->n_fat = 0;
    g->rf_stack = CD_RF_MAX_STACK;
    g->fat_correction = 0;
    g->fat_inv_limit = g->fat_inv_ultimate = g->sn_inv_knee = 0.0;
    g->sn_exponent = 1;
    g->sn_exponent_low = 0;
    g->fat_rate_steps = 1;
    g->fat_rate_per_h = 0.0;
}

/* the formats of the fatigue rows (their sum with the film's share in one
 * accumulator, as the outputs' rows) and constants */
static void fatigue_formats(cd_gen *g)
{
    const cd_ssm *s = &g->ssm;
    g->q_fat = gen_q_fit_in(gen_max_abs(g->fat_rows, g->n_fat * s->n_state), CD_Q_MIN, CD_Q_MAX);
    g->q_fat_h = gen_q_fit_in(gen_max_abs(g->fat_h, g->n_fat), CD_Q_MIN, CD_Q_MAX);
    common_sum(&g->q_fat, g->q_state, &g->q_fat_h, g->q_input);
    g->q_fat_d = gen_q_fit_in(gen_max_abs(g->fat_d, g->n_fat * s->n_in), CD_Q_MIN, CD_Q_MAX);
    g->q_fat_inv = gen_q_fit_in(g->fat_inv_limit, CD_Q_MIN, CD_Q_MAX);
    g->q_fat_inv_u = gen_q_fit_in(g->fat_inv_ultimate, CD_Q_MIN, CD_Q_MAX);
    g->q_sn = gen_q_fit_in(g->sn_inv_knee, CD_Q_MIN, CD_Q_MAX);
    g->q_fat_rate = gen_q_fit_in(g->fat_rate_per_h, CD_Q_MIN, CD_Q_MAX);
    g->q_damage = 29;      /* 0 .. 4 lives */
    g->q_damage_rate = 24; /* 0 .. 128 lives per hour */
}

int gen_health_tables(const cd_engine *e, const cd_gen_options *opt, cd_gen *g, cd_err *err)
{
    const cd_oil *o = &e->oil;
    const double life_per_step = g->ssm.step_s / 3600.0 / o->ageing_life_h;
    double peak = 0.0;
    int i;
    g->age_step_h = g->ssm.step_s / 3600.0;
    if (!opt->health || !g->oil_damper) {
        neutral_tables(g);
    } else if (!o->has_ageing) {
        return cd_err_set(err, o->src.file, o->src.line, "ageing_life_h",
                          "the health counters (--health) need the oil's ageing law: "
                          "ageing_activation_j_per_mol, ageing_life_h and ageing_ref_degc");
    } else {
        g->has_ageing = 1;
        g->n_age = (int)floor((g->temp_max_degc - g->temp_min_degc) / CD_GEN_AGE_STEP_DEGC + 0.5) + 1;
        g->n_age = g->n_age > CD_TABLE_MAX_POINTS ? CD_TABLE_MAX_POINTS : g->n_age;
        g->age_t0_degc = g->temp_min_degc;
        g->age_step_degc = (g->temp_max_degc - g->temp_min_degc) / (double)(g->n_age - 1);
        g->age_interp_err_rel = 0.0;
        for (i = 0; i < g->n_age; ++i) {
            const double t = g->age_t0_degc + i * g->age_step_degc;
            g->age_per_step[i] = life_per_step * age_rate(o, t);
            peak = fmax(peak, g->age_per_step[i]);
            if (i > 0) {
                const double mid = life_per_step * age_rate(o, t - 0.5 * g->age_step_degc);
                const double lin = 0.5 * (g->age_per_step[i] + g->age_per_step[i - 1]);
                g->age_interp_err_rel = fmax(g->age_interp_err_rel, fabs(lin - mid) / mid);
            }
        }
        g->age_remaining_max_h = CD_GEN_AGE_REMAINING_LIVES * o->ageing_life_h;
        if (ldexp(peak, CD_Q_AGE_MIN) >= 2147483647.0) {
            return cd_err_set(err, o->src.file, o->src.line, "ageing_life_h",
                              "the oil ages by %g of its life in one step at %g degC: too fast for "
                              "the core's counter",
                              peak, g->temp_max_degc);
        }
    }
    if (!opt->health) {
        neutral_fatigue(g);
    } else if (fatigue_tables(e, g, err) != 0) {
        return -1;
    }
    fatigue_formats(g);
    g->q_age = gen_q_fit_in(peak, CD_Q_AGE_MIN, CD_Q_AGE_MAX);
    g->q_age_step = gen_q_fit_in(1.0 / g->age_step_degc, CD_Q_MIN, CD_Q_MAX);
    g->q_age_step_h = gen_q_fit_in(g->age_step_h, CD_Q_MIN, CD_Q_MAX);
    g->q_age_hours = gen_q_fit_in(g->age_remaining_max_h, 0, CD_Q_SIGNAL_MAX);
    return 0;
}
