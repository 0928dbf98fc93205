/* cd_outputs_impl.h - the output groups of cd_outputs: part of
 * crankdamp.c, included by it once (static functions only; the core stays
 * one translation unit).  It needs crankdamp.c's helpers (row_dot, dot,
 * CD_Q, ...) and the per-type arithmetic before it.
 *
 *  shaft_outputs    angles and speeds of the masses, the ring's angle;
 *  misfire_means    the section torques' means with misfiring cylinders;
 *  alt_abs, section_loop, section_outputs
 *                   section torques, stresses, the over-stress warning;
 *  damper_outputs   the damper's values of the step.
 */
#ifndef CD_OUTPUTS_IMPL_H
#define CD_OUTPUTS_IMPL_H

/* Angles (rows 0 .. n_mass - 1 of cas) and speeds (rows n_mass .. 2 n_mass
 * - 1) of the masses asked: the free state's part, the last film torque's
 * share (in the same accumulator) and the static correction of truncated
 * modes; the ring's angle with the angles. */
static void shaft_outputs(const cd_state *s, const cd_tables *t, int angles, int speeds, cd_output *out,
                          uint32_t *flags)
{
    const int nm = t->n_mass, nin = t->n_input, ih = t->n_cyl + 1;
    const cd_real *u = s->u;
    const cd_real uh = u[ih]; /* a local: the stores into out make no reload */
    cd_acc acc[CD_ROWS4(2 * CD_OUTPUT_MAX_MASS)];
    uint32_t f = 0u;
    int i;
    matvec4(t->cas, s->x, angles ? 0 : nm / 4, speeds ? 2 * nm : nm, t->n_state, acc);
    /* one accumulator: q_ca + q_state = q_ca_h + q_input (likewise cs);
     * the feedthrough, where there is one, added after (the same sums) */
    if (angles != 0) {
        const cd_real *ca_h = t->ca_h;
        cd_real *angle = out->angle_rad;
        for (i = 0; i < nm; ++i) {
            angle[i] = cd_acc_to(cd_mac(acc[i], ca_h[i], uh), CD_Q(t, q_ca) + CD_Q(t, q_state), CD_Q(t, q_angle), &f);
        }
        for (i = 0; t->has_feedthrough != 0u && i < nm; ++i) {
            angle[i] = cd_add(angle[i], cd_acc_to(dot(t->da + i * nin, u, nin), CD_Q(t, q_da) + CD_Q(t, q_input),
                                                  CD_Q(t, q_angle), &f), &f);
        }
        out->ring_angle_rad = cd_sub(angle[t->housing_mass], s->rel_angle, &f);
    }
    if (speeds != 0) {
        const cd_real *cs_h = t->cs_h;
        cd_real *speed = out->speed_rad_per_s;
        for (i = 0; i < nm; ++i) {
            speed[i] = cd_acc_to(cd_mac(acc[nm + i], cs_h[i], uh), CD_Q(t, q_cs) + CD_Q(t, q_state), CD_Q(t, q_speed),
                                 &f);
        }
        for (i = 0; t->has_feedthrough != 0u && i < nm; ++i) {
            speed[i] = cd_add(speed[i], cd_acc_to(dot(t->ds + i * nin, u, nin), CD_Q(t, q_ds) + CD_Q(t, q_input),
                                                  CD_Q(t, q_speed), &f), &f);
        }
    }
    *flags |= f;
}

/* The misfiring cylinders' share of every section's mean torque (the
 * over-stress criterion, section_outputs): sum over the misfiring c of
 * mean_gain[i][c] (m_misfired - m_fired), q_torque, into out->stress_pa[i],
 * which holds it until section i's stress is written there (cd_outputs
 * writes stress_pa in this group anyway: no stack for it).  One
 * multiply-add per section and misfiring cylinder. */
static void misfire_means(const cd_state *s, const cd_tables *t, uint32_t misfiring, cd_output *out,
                          uint32_t *held)
{
    const int nc = t->n_cyl;
    const cd_real miss = cd_sub(s->cyl_mean[0], s->cyl_mean[1], held);
    int i, c;
    for (i = 0; i < t->n_section; ++i) {
        out->stress_pa[i] = 0;
    }
    for (c = 0; c < nc; ++c) {
        if (((misfiring >> c) & 1u) != 0u) {
            for (i = 0; i < t->n_section; ++i) {
                out->stress_pa[i] = cd_add(out->stress_pa[i],
                                           cd_mul(t->mean_gain[i * nc + c], CD_Q(t, q_mean_gain), miss,
                                                  CD_Q(t, q_input), CD_Q(t, q_torque), held),
                                           held);
            }
        }
    }
}

/* |v| for the over-stress criterion: float and double the FPU's absolute
 * value (one instruction; cd_abs's differs only for -0 and a NaN, which
 * compare alike below), fixed cd_abs */
static inline cd_real alt_abs(cd_real v, uint32_t *held)
{
#if CD_NUM == CD_NUM_FLOAT
    (void)held;
    return __builtin_fabsf(v);
#elif CD_NUM == CD_NUM_DOUBLE
    (void)held;
    return __builtin_fabs(v);
#else
    return cd_abs(v, held);
#endif
}

/* Section torques k (th_a - th_b) and stresses from the angles in out, and
 * the over-stress warning: the alternating nominal stress |T - T_mean|
 * 16 / (pi d^3) of any section above stress_limit_pa (the alternating
 * allowable).  T_mean is the section's static torque under the cylinders'
 * cycle means of the last step (cd_schema.h): mean_gain_sum x the firing
 * mean, plus the misfiring cylinders' share.  misfire (a constant at each
 * call, so that each case costs only its own instructions): 0 none; 1 one
 * cylinder, its share mean_gain[i][c] (m_misfired - m_fired) here, gain
 * pointing at mean_gain[0][c]; 2 several, their shares from misfire_means
 * in out->stress_pa.  The criterion's values are not outputs: a
 * saturation in them (only far above the limit, which the stresses'
 * format holds) leaves the comparison right and is not flagged. */
static inline void section_loop(const cd_state *s, const cd_tables *t, cd_output *out, int misfire,
                                const cd_real *gain, uint32_t *flags)
{
    const cd_real fired = s->cyl_mean[1];
    const int nc = t->n_cyl;
    uint32_t held = 0u;
    uint32_t f = 0u;
    cd_real alt_max = 0;
    cd_real miss = fired;
    int i;
    if (misfire == 1) {
        miss = cd_sub(s->cyl_mean[0], fired, &held);
    }
    for (i = 0; i < t->n_section; ++i) {
        cd_real twist = cd_sub(out->angle_rad[t->section_mass_a[i]], out->angle_rad[t->section_mass_b[i]], &f);
        cd_real torque = cd_mul(t->section_k[i], CD_Q(t, q_k), twist, CD_Q(t, q_angle), CD_Q(t, q_torque), &f);
        cd_real mean = cd_acc_to(prod_acc(t->mean_gain_sum[i], fired),
                                 CD_Q(t, q_mean_gain) + CD_Q(t, q_input), CD_Q(t, q_torque), &held);
        cd_real alt;
        if (misfire == 1) {
            /* (misfire_means's sum of one term: 0 + x = x) */
            mean = cd_add(mean, cd_mul(gain[i * nc], CD_Q(t, q_mean_gain), miss, CD_Q(t, q_input), CD_Q(t, q_torque),
                                       &held), &held);
        } else if (misfire == 2) {
            mean = cd_add(mean, out->stress_pa[i], &held);
        } else {
            /* every cylinder fires: the firing mean's share alone */
        }
        alt = cd_mul(alt_abs(cd_sub(torque, mean, &held), &held), CD_Q(t, q_torque), t->nominal_stress_per_torque[i],
                     CD_Q(t, q_stress_per_torque), CD_Q(t, q_stress), &held);
        out->torque_nm[i] = torque;
        out->stress_pa[i] = cd_mul(torque, CD_Q(t, q_torque), t->stress_per_torque[i], CD_Q(t, q_stress_per_torque),
                                   CD_Q(t, q_stress), &f);
        alt_max = max_r(alt_max, alt);
    }
    (void)held;
    /* a select, not a branch: the same instructions either way */
    *flags |= f | (alt_max > t->stress_limit_pa ? CD_FLAG_OVER_STRESS : 0u);
}

static void section_outputs(const cd_state *s, const cd_tables *t, cd_output *out, uint32_t *flags)
{
    const uint32_t misfiring = ~s->mean_fire_mask & ((1u << t->n_cyl) - 1u); /* n_cyl <= 16 */
    if (misfiring == 0u) {
        section_loop(s, t, out, 0, t->mean_gain, flags);
    } else if ((misfiring & (misfiring - 1u)) == 0u) { /* one cylinder */
        uint32_t m = misfiring;
        int c = 0;
        while (m != 1u) {
            m >>= 1;
            ++c;
        }
        section_loop(s, t, out, 1, &t->mean_gain[c], flags);
    } else {
        uint32_t held = 0u;
        misfire_means(s, t, misfiring, out, &held);
        section_loop(s, t, out, 2, t->mean_gain, flags);
    }
}

/* The damper's values of the last step, as the state keeps them. */
static void damper_outputs(const cd_state *s, cd_output *out)
{
    out->ring_speed_rad_per_s = s->ring_speed;
    out->damper_rel_angle_rad = s->rel_angle;
    out->damper_rel_speed_rad_per_s = s->rel_speed;
    out->damper_torque_nm = s->torque;
    out->damper_power_w = s->power;
    out->damper_coef_nms_per_rad = s->coef;
    out->oil_temp_degc = oil_temp_of(s);
    out->oil_eta_pas = s->eta;
    out->gap_radial_m = s->gap;
    out->sma_fraction = s->sma_fraction;
}

#endif
