/* cd_health_impl.h - the core's health counters: part of crankdamp.c,
 * included by it once (static functions only; the core stays one
 * translation unit).  See crankdamp.h ("Health") for what they count.
 *
 *  health_init     every counter at zero;
 *  health_step     each step, when the tables have them: the oil's
 *                  consumed life, the life fraction this step consumes at
 *                  the oil temperature (a table over temperature from the
 *                  generator, tools/gen/gen_health.c: an Arrhenius rate, no
 *                  exponential here) added without losing it;
 *                  and the nominal shear stress of every counted section
 *                  into its streaming rainflow counter and Miner sum
 *                  (cd_rainflow_impl.h);
 *  health_outputs  the group CD_OUT_HEALTH of cd_outputs: the consumed
 *                  fraction and the hours left at this step's rate, the
 *                  damage per section, its rate over the last second and
 *                  the section with the most.
 *
 * The sums.  Double and float: Kahan's compensated sum, as the oil
 * temperature's (a step's share of the life, ~1e-12, is far below a
 * float's resolution of a fraction near 1).  Fixed: the interpolated table
 * value is summed as it comes out of the interpolation, unrounded, in
 * Q(q_age + 23) (q_age + 23 <= 95) into a 96-bit counter (age_hi:age_lo):
 * exact, it cannot lose any part of a step's increment, and it holds at
 * least 2 lives (2^(96 - q_age - 23)); the consumed fraction is a right
 * shift of it (rounded down, held at the Q30 fraction's full scale, 2).
 */
#ifndef CD_HEALTH_IMPL_H
#define CD_HEALTH_IMPL_H

#if CD_NUM == CD_NUM_FIXED

static void age_add(cd_state *s, cd_acc inc)
{
    s->age_lo += inc;
    s->age_hi += s->age_lo < inc ? 1u : 0u; /* the carry */
    s->age_step = inc;
}

/* the consumed life fraction, Q30: the 96-bit counter shifted right by
 * q_age + 23 - 30 (1 .. 65 by the format's bounds) */
static cd_real age_used(const cd_state *s, const cd_tables *t)
{
    const int sh = CD_Q(t, q_age) + CD_Q_W - 30;
    uint64_t v;
    uint32_t over;
    (void)t;
    /* (the shift counts masked: with CD_CONST_Q they are constants, and
     * the branch not taken must not hold an undefined one) */
    if (sh >= 64) {
        v = (uint64_t)(s->age_hi >> ((sh - 64) & 31));
        over = 0u;
    } else {
        v = (s->age_lo >> (sh & 63)) | ((uint64_t)s->age_hi << ((64 - sh) & 63));
        /* the high word's bits at 2^32 of the result and above */
        over = sh > 32 ? s->age_hi >> ((sh - 32) & 31) : s->age_hi;
    }
    return over != 0u || v > (uint64_t)INT32_MAX ? INT32_MAX : (cd_real)v;
}

/* Hours left at the last step's rate b (Q(q_age + 23) per step):
 * (1 - used) step_h / b, with 1 / b from recip50 of b's top 21 bits
 * (r = 2^(93 - z) / b, z the zero bits above the highest set bit of b),
 * held at age_remaining_max_h.
 * With p = ((1 - used) r >> 29) step_h the hours are p 2^(qa - qs + z -
 * 94) (qa = q_age + 23, qs = q_age_step_h), so the output (q_age_hours)
 * is p shifted right by 94 - qa + qs - z - q_age_hours. */
static cd_real age_remaining(const cd_state *s, const cd_tables *t, cd_real used)
{
    const int64_t left = ((int64_t)1 << 30) - (int64_t)used;
    const uint64_t b = s->age_step;
    const cd_real cap = t->age_remaining_max_h;
    uint64_t p, v;
    int z, sh;
    if (left <= 0) {
        return 0;
    }
    if (b == 0u) {
        return cap;
    }
    z = __builtin_clzll(b);
    p = (((uint64_t)left * (uint64_t)recip50((b << z) >> 43)) >> 29) * (uint64_t)(uint32_t)t->age_step_h;
    sh = 94 - (CD_Q(t, q_age) + CD_Q_W) + CD_Q(t, q_age_step_h) - z - CD_Q(t, q_age_hours);
    if (sh <= 0) {
        return cap; /* beyond 2^63 in the output's format */
    }
    v = sh >= 64 ? 0u : p >> (sh & 63);
    return v > (uint64_t)(uint32_t)cap ? cap : (cd_real)v;
}

static void age_reset(cd_state *s)
{
    s->age_lo = 0u;
    s->age_hi = 0u;
    s->age_step = 0u;
}

#else /* double and float */

/* Kahan's compensated sum (W. Kahan, Comm. ACM 8(1), 1965, p. 40) */
static void age_add(cd_state *s, cd_acc inc)
{
    const cd_real d = inc - s->age_comp;
    const cd_real sum = s->age + d;
    s->age_comp = (sum - s->age) - d;
    s->age = sum;
    s->age_step = inc;
}

static cd_real age_used(const cd_state *s, const cd_tables *t)
{
    (void)t;
    return s->age;
}

/* hours left at the last step's rate, held at age_remaining_max_h */
static cd_real age_remaining(const cd_state *s, const cd_tables *t, cd_real used)
{
    const cd_real left = (cd_real)1 - used;
    cd_real h;
    if (!(left > 0)) {
        return 0;
    }
    if (!(s->age_step > 0)) {
        return t->age_remaining_max_h;
    }
    h = left * t->age_step_h / s->age_step;
    return h < t->age_remaining_max_h ? h : t->age_remaining_max_h;
}

static void age_reset(cd_state *s)
{
    s->age = 0;
    s->age_comp = 0;
    s->age_step = 0;
}

#endif

#include "cd_rainflow_impl.h"

static void health_init(cd_state *s)
{
    int j;
    age_reset(s);
    for (j = 0; j < CD_TABLE_MAX_FATIGUE; ++j) {
        rf_init(&s->rf[j]);
    }
    s->rf_tick = 0u;
}

/* The nominal shear stress of every counted section at the end of the
 * step (its row over the free state, the film torque's share in the same
 * accumulator, the feed-through of truncated modes: what cd_outputs shows,
 * in one rounding) into its rainflow counter; then the damage rate of
 * one section, the j-th of a window's first n_fat steps (so every
 * section's window is fat_rate_steps long and a step updates one at
 * most). */
static void fatigue_step(cd_state *s, const cd_tables *t, uint32_t *flags)
{
    const int nf = t->n_fat, ih = t->n_cyl + 1, nin = t->n_input;
    const cd_real uh = s->u[ih];
    cd_acc acc[CD_ROWS4(CD_TABLE_MAX_FATIGUE)];
    cd_real stress[CD_TABLE_MAX_FATIGUE];
    int j;
    matvec4(t->fat_rows, s->x, 0, nf, t->n_state, acc);
    /* the stresses first, the feed-through (where there is one) added
     * after (the same sums): no test and no reload in the loops */
    for (j = 0; j < nf; ++j) {
        stress[j] = cd_acc_to(cd_mac(acc[j], t->fat_h[j], uh), CD_Q(t, q_fat) + CD_Q(t, q_state), CD_Q(t, q_stress),
                              flags);
    }
    for (j = 0; (t->has_feedthrough != 0u) && (j < nf); ++j) {
        stress[j] = cd_add(stress[j], cd_acc_to(dot(&t->fat_d[j * nin], s->u, nin), CD_Q(t, q_fat_d) + CD_Q(t, q_input),
                                                CD_Q(t, q_stress), flags), flags);
    }
    for (j = 0; j < nf; ++j) {
        rf_sample(&s->rf[j], t, stress[j], flags);
    }
    if (s->rf_tick < (uint32_t)nf) {
        rf_rate_update(&s->rf[s->rf_tick], t);
    }
    s->rf_tick = s->rf_tick + 1u >= (uint32_t)t->fat_rate_steps ? 0u : s->rf_tick + 1u;
}

/* One step of the counters at the oil temperature temp the step ended
 * with (cd_step calls it when the tables' has_health is set: without
 * health, the step's cost is that one test); returns the flags raised. */
/* (out of line in the float builds, inlined in the fixed one: so the
 * step without health costs the least, measured with make target-report:
 * M4F float 3 instructions over the step before health, M3 fixed none) */
#if CD_NUM == CD_NUM_FIXED
#define CD_HEALTH_STEP_ATTR
#else
#define CD_HEALTH_STEP_ATTR __attribute__((noinline))
#endif
CD_HEALTH_STEP_ATTR static uint32_t health_step(cd_state *s, const cd_tables *t, cd_real temp)
{
    uint32_t fl = 0u;
    uint32_t *flags = &fl;
    if (t->has_ageing) {
        int i;
        weights w;
        table_pos(cd_sub(temp, t->age_t0_degc, flags), CD_Q(t, q_temp), t->age_inv_step_per_degc,
                  CD_Q(t, q_age_step), t->n_age, &i, &w);
        age_add(s, blend(t->age_per_step[i], t->age_per_step[i + 1], w));
    }
    if (t->has_fatigue) {
        fatigue_step(s, t, flags);
    }
    return fl;
}

/* the damage and its rate per counted section, the section with the most
 * damage (the first of equals; 0 without fatigue counting) */
static void fatigue_outputs(const cd_state *s, const cd_tables *t, cd_output *out)
{
    int j, best = 0;
    for (j = 0; j < t->n_fat; ++j) {
        out->fatigue_damage[j] = rf_damage_out(&s->rf[j], t);
        out->fatigue_damage_rate_per_h[j] = s->rf[j].rate;
        best = out->fatigue_damage[j] > out->fatigue_damage[best] ? j : best;
    }
    out->fatigue_max_section = t->n_fat > 0 ? (uint32_t)t->fat_section[best] : 0u;
}

/* CD_OUT_HEALTH: zeros (and the remaining life's cap, 0) without ageing */
static void health_outputs(const cd_state *s, const cd_tables *t, cd_output *out)
{
    cd_real used = 0, left = 0;
    if (!t->has_health) {
        out->oil_life_used = 0;
        out->oil_life_remaining_h = 0;
        out->fatigue_max_section = 0u;
        return;
    }
    if (t->has_ageing) {
        used = age_used(s, t);
        left = age_remaining(s, t, used);
    }
    out->oil_life_used = used;
    out->oil_life_remaining_h = left;
    fatigue_outputs(s, t, out);
}

#endif
