/* cd_damper_impl.h - the damper and its heat, stages of cd_step: part
 * of crankdamp.c, included by it once (static functions only; the core
 * stays one translation unit, so cd_step inlines them as before).  It
 * needs crankdamp.c's helpers and the per-type arithmetic
 * (cd_numtype_impl.h) before it.
 *
 *  film_coef        viscosity and gap at the oil temperature, c = eta S;
 *  maxwell_keep_at  the Maxwell film's factor at the oil temperature;
 *  damper_solve     the damper torque over the step, solved implicitly;
 *  heat_balance     the oil temperature's heat balance;
 *  sma_update       the SMA fraction with its hysteresis.
 */
#ifndef CD_DAMPER_IMPL_H
#define CD_DAMPER_IMPL_H

/* Viscosity and gap: eta at the oil temperature reached so far, the shear
 * geometry and the radial gap at the SMA fraction; returns c = eta S. */
static cd_real film_coef(cd_state *s, const cd_tables *t, cd_real temp, uint32_t *flags)
{
    cd_real eta, shear;
    int it;
    weights tw;
    table_pos(cd_sub(temp, t->visc_t0_degc, flags), CD_Q(t, q_temp), t->visc_inv_step_per_degc,
              CD_Q(t, q_visc_step), t->n_visc, &it, &tw);
    eta = cd_acc_to(blend(t->eta[it], t->eta[it + 1], tw), CD_Q(t, q_eta) + CD_Q_W, CD_Q(t, q_eta), flags);
    if (t->n_sma > 1) {
        int is;
        weights sw;
        table_pos(s->sma_fraction, 30, (cd_real)(t->n_sma - 1), 0, t->n_sma, &is, &sw);
        shear = cd_acc_to(blend(t->shear_radial_m3[is], t->shear_radial_m3[is + 1], sw),
                          CD_Q(t, q_shear) + CD_Q_W, CD_Q(t, q_shear), flags);
        s->gap = cd_acc_to(blend(t->gap_radial_m[is], t->gap_radial_m[is + 1], sw),
                                      CD_Q(t, q_gap) + CD_Q_W, CD_Q(t, q_gap), flags);
    } else {
        shear = t->shear_radial_m3[0];
        s->gap = t->gap_radial_m[0];
    }
    shear = cd_add(shear, t->shear_axial_m3, flags);
    s->eta = eta;
    return t->has_damper ? cd_mul(eta, CD_Q(t, q_eta), shear, CD_Q(t, q_shear), CD_Q(t, q_coef), flags) : 0;
}

/* The Maxwell film's share of a step its spring keeps, tau / (tau + step),
 * at the oil temperature of the step's start (the viscosity's). */
static void maxwell_keep_at(cd_state *s, const cd_tables *t, uint32_t *flags)
{
    int it;
    weights tw;
    table_pos(cd_sub(oil_temp_of(s), t->visc_t0_degc, flags), CD_Q(t, q_temp), t->visc_inv_step_per_degc,
              CD_Q(t, q_visc_step), t->n_visc, &it, &tw);
    s->maxwell_keep = cd_acc_to(blend(t->maxwell_keep[it], t->maxwell_keep[it + 1], tw),
                                CD_Q(t, q_load) + CD_Q_W, CD_Q(t, q_load), flags);
}

/* The damper torque over the step (film_torque) and its application: -T
 * on the housing (the state's u, applied next step), +T on the ring.  The
 * housing's free speed is its output row (wh_acc: the same sum, in the
 * same order, as that row of cd_outputs). */
static void damper_solve(cd_state *s, const cd_tables *t, cd_real coef, cd_acc wh_acc, uint32_t *flags)
{
    const int h = t->housing_mass, nin = t->n_input;
    const int ih = t->n_cyl + 1; /* housing input */
    cd_real *u = s->u;
    cd_real wh, yf, y0, torque, y1, dwr, yavg;
    u[ih] = 0; /* the free state: no film torque */
    wh = cd_acc_to(wh_acc, CD_Q(t, q_cs) + CD_Q(t, q_state), CD_Q(t, q_speed), flags);
    if (t->has_feedthrough != 0u) {
        wh = cd_add(wh, cd_acc_to(dot(t->ds + h * nin, u, nin), CD_Q(t, q_ds) + CD_Q(t, q_input),
                                  CD_Q(t, q_speed), flags), flags);
    }
    yf = cd_sub(wh, s->ring_speed, flags);
    y0 = s->rel_speed;
    if (t->has_maxwell != 0u) { /* the one test a Newtonian film pays for */
        maxwell_keep_at(s, t, flags);
        torque = maxwell_torque(s, t, coef, y0, yf, flags);
    } else {
        torque = film_torque(s, t, coef, y0, yf, flags);
    }
    y1 = cd_sub(yf, cd_mul(s->damper_g, CD_Q(t, q_gain), torque, CD_Q(t, q_input), CD_Q(t, q_speed), flags),
                flags);
    dwr = cd_mul(torque, CD_Q(t, q_input), t->ring_step_per_inertia, CD_Q(t, q_ring), CD_Q(t, q_speed), flags);
    s->ring_speed = cd_add(s->ring_speed, dwr, flags);
    u[ih] = cd_sub(0, torque, flags); /* into the state next step */
    yavg = CD_HALF_OF(cd_add(y0, y1, flags));
    s->rel_angle = cd_add(s->rel_angle, cd_mul(t->step_s, CD_Q(t, q_time), yavg, CD_Q(t, q_speed),
                                               CD_Q(t, q_angle), flags), flags);
    s->rel_speed = y1;
    s->power = cd_mul(torque, CD_Q(t, q_input), yavg, CD_Q(t, q_speed), CD_Q(t, q_power), flags);
    s->torque = torque;
    s->coef = coef;
}

/* Heat balance of the damper from the oil temperature temp of the step's
 * start: the film's power in, convection to the air and conduction to the
 * engine out; returns the new temperature. */
static cd_real heat_balance(cd_state *s, const cd_tables *t, const clamped_inputs *c, cd_real temp,
                            uint32_t *flags)
{
    int ic;
    weights cw;
    cd_real conv, heat;
    table_pos(c->speed_rpm, CD_Q(t, q_rpm), t->conv_inv_step_per_rpm, CD_Q(t, q_conv_step), t->n_conv, &ic, &cw);
    conv = cd_acc_to(blend(t->conv_w_per_k[ic], t->conv_w_per_k[ic + 1], cw), CD_Q(t, q_conv) + CD_Q_W,
                     CD_Q(t, q_conv), flags);
    heat = cd_sub(s->power,
                  cd_mul(conv, CD_Q(t, q_conv), cd_sub(temp, c->air_temp_degc, flags), CD_Q(t, q_temp),
                         CD_Q(t, q_power), flags), flags);
    heat = cd_sub(heat, cd_mul(t->engine_conductance_w_per_k, CD_Q(t, q_conv),
                               cd_sub(temp, c->engine_temp_degc, flags), CD_Q(t, q_temp), CD_Q(t, q_power),
                               flags), flags);
    return oil_temp_add(s, t, heat, flags);
}

/* SMA: heating follows As..Af, cooling Ms..Mf; between the branches the
 * fraction stays (hysteresis). */
static void sma_update(cd_state *s, const cd_tables *t, cd_real temp)
{
    if (t->n_sma > 1) {
        cd_real heat_target, cool_target;
        sma_targets(s, t, temp, &heat_target, &cool_target);
        s->sma_fraction = min_r(max_r(s->sma_fraction, heat_target), cool_target);
    }
}

#endif
