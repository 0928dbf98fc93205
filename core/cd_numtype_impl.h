/* cd_numtype_impl.h - the model's arithmetic per number type: part of
 * crankdamp.c, included by it once (static functions only; the core stays
 * one translation unit, so the compiler sees and inlines it as before).
 * It needs what crankdamp.c defines before it: CD_Q(t, f), the angle
 * format (CD_ANGLE_*), CD_Q_W, CD_Q_A, the weights type, max_r, min_r.
 *
 * One block per number type (fixed; double and float) with the same
 * functions, each used by the stages of crankdamp.c and the other parts:
 *  angle_weights, table_pos   interpolation weights and positions;
 *  recip50, phase_per_step    the crank phase's increment per step;
 *  oil_temp_of, oil_temp_set, oil_temp_add
 *                             the oil temperature's storage and its
 *                             compensated integration;
 *  film_torque, mx_ratio, maxwell_torque
 *                             the damper's relaxation solve (Newtonian
 *                             and Maxwell film);
 *  sma_targets, sma_cool_fraction
 *                             the SMA's branch fractions;
 *  init_inverses              the inverses cd_init prepares for them.
 */
#ifndef CD_NUMTYPE_IMPL_H
#define CD_NUMTYPE_IMPL_H

/* ---- the model's arithmetic per number type ------------------------
 * Everything that the fixed and the float builds compute differently, one
 * block per type with the same functions: interpolation positions, the
 * phase increment, the oil temperature (its storage and integration), the
 * damper's relaxation solve, the SMA's branch fractions, and the inverses
 * cd_init prepares for them. */

#if CD_NUM == CD_NUM_FIXED

#define CD_ONE(q) ((cd_real)((int32_t)1 << (q)))
#define CD_HALF_OF(v) ((cd_real)((v) / 2))
/* the damper's relaxation per step a = c G is held at 2^10 in Q(CD_Q_A),
 * so that a^2 and a 2^30 fit 64 bits (see film_torque) */
#define CD_A_MAX_Q ((cd_real)((int32_t)1 << (10 + CD_Q_A)))

static weights angle_weights(uint32_t frac)
{
    weights w;
    w.w1 = (cd_real)frac; /* CD_ANGLE_SHIFT == CD_Q_W */
    w.w0 = (cd_real)(CD_ANGLE_ONE - (int32_t)frac);
    return w;
}

/* Position in a uniform table: index i in [0, n-2] and weights, from a
 * value v (format q_v) times an inverse spacing k (format q_k) measured
 * from the first point.  v must be clamped into the table's range. */
static void table_pos(cd_real v_from_first, int q_v, cd_real inv_step, int q_k, int n,
                      int *index, weights *w)
{
    /* position in Q(CD_Q_W): v k 2^(CD_Q_W - q_v - q_k) */
    uint32_t flags = 0u;
    cd_real pos = cd_mul(v_from_first, q_v, inv_step, q_k, CD_Q_W, &flags);
    int32_t i;
    if (pos < 0) {
        pos = 0;
    }
    i = pos >> CD_Q_W; /* pos >= 0: a defined shift */
    if (i > n - 2) {
        i = n - 2;
        pos = (cd_real)((n - 1) << CD_Q_W);
    }
    *index = (int)i;
    w->w1 = pos - (cd_real)(i << CD_Q_W);
    w->w0 = CD_ONE(CD_Q_W) - w->w1;
    (void)flags;
}

/* floor-ish 2^50 / d for 2^20 <= d < 2^50 without a division, in the same
 * instructions for every d (a software 64-bit division, as a Cortex-M3
 * needs, takes a data-dependent time): normalise d by its leading zeros,
 * take its top 32 bits m (m / 2^32 in [0.5, 1)), Newton-Raphson for 1/m
 * from the linear estimate 48/17 - 32/17 m (error 1/17, squared by each of
 * the three steps: below 2^-30), shift back.  Relative error ~2^-30. */
static int64_t recip50(uint64_t d)
{
    const int z = __builtin_clzll(d); /* 14 .. 43 for the d above */
    const uint32_t m = (uint32_t)((d << z) >> 32);
    uint64_t x = 3031741621u - ((2021161081u * (uint64_t)m) >> 32); /* Q30 */
    int k;
    for (k = 0; k < 3; ++k) {
        uint64_t e = ((uint64_t)m * x) >> 32; /* m x in Q30, ~1 */
        x = (x * (((uint64_t)1 << 31) - e)) >> 30;
    }
    return (int64_t)(x >> (44 - z));
}

/* the crank phase advance of one step at speed_rpm (2^32 = 720 deg) */
static uint32_t phase_per_step(const cd_tables *t, cd_real speed_rpm, uint32_t *flags)
{
    return (uint32_t)cd_mul(speed_rpm, CD_Q(t, q_rpm), t->rpm_to_phase, CD_Q(t, q_rpm_to_phase), 0, flags);
}

/* The oil temperature (q_temp) and its storage with CD_TEMP_EXTRA_BITS
 * more fractional bits. */
static cd_real oil_temp_of(const cd_state *s)
{
    return (cd_real)cd_shr_round(s->oil_temp, CD_TEMP_EXTRA_BITS);
}
static void oil_temp_set(cd_state *s, cd_real temp_degc)
{
    s->oil_temp = (cd_acc)((uint64_t)(int64_t)temp_degc << CD_TEMP_EXTRA_BITS);
}

/* T += heat step / (m c), held in the table's range: the exact 64-bit
 * product, one rounding into Q(q_temp + extra).  Returns the new T.  The
 * flag and the state's update are selects; only the clamp itself takes a
 * path of its own, when the oil leaves the table's range. */
static cd_real oil_temp_add(cd_state *s, const cd_tables *t, cd_real heat_w, uint32_t *flags)
{
    const int64_t d = cd_shr_round((uint64_t)((int64_t)heat_w * (int64_t)t->step_heat_k_per_w),
                                   CD_Q(t, q_power) + CD_Q(t, q_heat) - CD_Q(t, q_temp) - CD_TEMP_EXTRA_BITS);
    cd_real raw, temp;
    s->oil_temp += (uint64_t)d;
    raw = oil_temp_of(s);
    temp = raw > t->temp_max_degc ? t->temp_max_degc : (raw < t->temp_min_degc ? t->temp_min_degc : raw);
    *flags |= temp != raw ? CD_FLAG_OIL_CLAMPED : 0u;
    s->oil_temp = temp != raw ? (cd_acc)((uint64_t)(int64_t)temp << CD_TEMP_EXTRA_BITS) : s->oil_temp;
    return temp;
}

/* The film torque of the step (the Pade solve at the top of this file).
 * a = c G is held at CD_A_MAX_Q: beyond it the ring is locked to its
 * housing to within 6 / 2^10 of the relative speed, and holding a is no
 * saturation.  With one reciprocal rd = 2^50 / den (Q30, den >= 2^Q_A),
 * r1 = a / den = a rd and r2 = (a^2 / 6) / den = 1 - (1 + 2a/3) rd, both in
 * [0, 1]:  G T = r1 (y0 + yf) / 2 + r2 yf.  Every value is non-negative,
 * so the shifts are defined. */
static cd_real film_torque(const cd_state *s, const cd_tables *t, cd_real coef, cd_real y0,
                           cd_real yf, uint32_t *flags)
{
    uint32_t held = 0u;
    int64_t a64, d64, r1, r2, rd;
    cd_acc tg;
    cd_real a;
    (void)t; /* with CD_CONST_Q the formats are constants */
    a = cd_acc_to(cd_mac(cd_acc_zero(), coef, s->damper_g), CD_Q(t, q_coef) + CD_Q(t, q_gain), CD_Q_A, &held);
    a = a > CD_A_MAX_Q ? CD_A_MAX_Q : (a < 0 ? 0 : a);
    a64 = (int64_t)a;
    d64 = ((int64_t)1 << CD_Q_A) + (2 * a64) / 3 + cd_shr_round((uint64_t)(a64 * a64), CD_Q_A) / 6;
    rd = recip50((uint64_t)d64);
    r1 = (a64 * rd) >> CD_Q_A;
    r2 = ((int64_t)1 << 30) - (((((int64_t)1 << CD_Q_A) + (2 * a64) / 3) * rd) >> CD_Q_A);
    tg = cd_mac(cd_mac(cd_acc_zero(), (cd_real)r1, CD_HALF_OF(y0)), (cd_real)r1, CD_HALF_OF(yf));
    tg = cd_mac(tg, (cd_real)r2, yf);
    return cd_mul(cd_acc_to(tg, 30 + CD_Q(t, q_speed), CD_Q(t, q_speed), flags), CD_Q(t, q_speed),
                  s->damper_inv_g, s->q_inv_g, CD_Q(t, q_input), flags);
}

/* The Maxwell film's torque of the step (the solve at the top of this
 * file): with k = tau / (tau + step) held in [0, 1], u = 1 - k and
 * A = a u (a held as in film_torque), in Q20, the six coefficients of
 * G Tmean and G Tend over y_f, y_0 and G T_0 share the denominator
 * den = 6 k^2 + 4 k u + u^2 + 2A/3 + A^2/6 in [1, 2^38); with one
 * reciprocal rd = 2^50 / den each ratio is formed in Q28 (every ratio lies
 * within +-3).  Signed values are shifted by cd_shr_round. */
static int32_t mx_ratio(int64_t num, int64_t rd)
{
    return (int32_t)cd_shr_round((uint64_t)(num * rd), 22); /* (num / den) 2^50 -> Q28 */
}
static cd_real maxwell_torque(cd_state *s, const cd_tables *t, cd_real coef, cd_real y0, cd_real yf,
                              uint32_t *flags)
{
    uint32_t held = 0u;
    const int qs = CD_Q(t, q_speed);
    int64_t k, u, aa, kk, ku, uu, ak, au, a2, ak3, den, rd;
    cd_real a, th0, thm, th1;
    cd_acc acc;
    (void)t;
    a = cd_acc_to(cd_mac(cd_acc_zero(), coef, s->damper_g), CD_Q(t, q_coef) + CD_Q(t, q_gain), CD_Q_A, &held);
    a = a > CD_A_MAX_Q ? CD_A_MAX_Q : (a < 0 ? 0 : a);
    k = s->maxwell_keep < 0 ? 0 : (s->maxwell_keep > (1 << 30) ? (1 << 30) : s->maxwell_keep);
    k = (k + (1 << 9)) >> 10; /* Q30 -> Q20, non-negative */
    u = ((int64_t)1 << CD_Q_A) - k;
    aa = ((int64_t)a * u) >> CD_Q_A;
    kk = (k * k) >> CD_Q_A;
    ku = (k * u) >> CD_Q_A;
    uu = (u * u) >> CD_Q_A;
    ak = (aa * k) >> CD_Q_A;
    au = (aa * u) >> CD_Q_A;
    a2 = ((aa * aa) >> CD_Q_A) / 6; /* A^2 / 6 */
    ak3 = ak / 3;                   /* A k / 3 (non-negative: / is exact floor) */
    den = 6 * kk + 4 * ku + uu + (2 * aa) / 3 + a2;
    den = den < ((int64_t)1 << CD_Q_A) ? ((int64_t)1 << CD_Q_A) : den;
    rd = recip50((uint64_t)den);
    th0 = cd_mul(s->damper_g, CD_Q(t, q_gain), s->film_end, CD_Q(t, q_input), qs, flags);
    acc = cd_mac(cd_acc_zero(), (cd_real)mx_ratio(ak + (au >> 1) + a2, rd), yf);
    acc = cd_mac(acc, (cd_real)mx_ratio(2 * ak + (au >> 1), rd), y0);
    acc = cd_mac(acc, (cd_real)mx_ratio(6 * kk + ku - ak3, rd), th0);
    thm = cd_acc_to(acc, 28 + qs, qs, flags);
    acc = cd_mac(cd_acc_zero(), (cd_real)mx_ratio(3 * ak + au + a2, rd), yf);
    acc = cd_mac(acc, (cd_real)mx_ratio(3 * ak - 3 * a2, rd), y0);
    acc = cd_mac(acc, (cd_real)mx_ratio(6 * kk - 2 * ku - 7 * ak3, rd), th0);
    th1 = cd_acc_to(acc, 28 + qs, qs, flags);
    s->film_end = cd_mul(th1, qs, s->damper_inv_g, s->q_inv_g, CD_Q(t, q_input), flags);
    return cd_mul(thm, qs, s->damper_inv_g, s->q_inv_g, CD_Q(t, q_input), flags);
}

/* The fractions of the SMA's heating branch (T - As) / (Af - As) and its
 * cooling branch (T - Mf) / (Ms - Mf), each held in [0, 1] (Q30), with the
 * inverse widths of cd_init (Q(46 - q_temp)); products, not shifts: the
 * differences may be negative. */
static void sma_targets(const cd_state *s, const cd_tables *t, cd_real temp, cd_real *heat_target,
                        cd_real *cool_target)
{
    int64_t th = cd_shr_round((uint64_t)(((int64_t)temp - (int64_t)t->sma_as_degc) * (int64_t)s->sma_inv_heat),
                              16);
    int64_t tc = cd_shr_round((uint64_t)(((int64_t)temp - (int64_t)t->sma_mf_degc) * (int64_t)s->sma_inv_cool),
                              16);
    *heat_target = (cd_real)(th < 0 ? 0 : (th > (1 << 30) ? (1 << 30) : th));
    *cool_target = (cd_real)(tc < 0 ? 0 : (tc > (1 << 30) ? (1 << 30) : tc));
}

/* The cooling branch's fraction at a start temperature Mf < T < Ms. */
static cd_real sma_cool_fraction(const cd_tables *t, cd_real temp)
{
    return (cd_real)((int64_t)(temp - t->sma_mf_degc) * ((int64_t)1 << 30) /
                     (int64_t)(t->sma_ms_degc - t->sma_mf_degc));
}

/* The inverses the step multiplies by: 2^46 / width of each SMA branch, so
 * that (T - As) inv >> 16 is the fraction in Q30; 1 / G in the largest
 * format that fits: 2^(q_gain + q) / G < 2^31. */
static void init_inverses(cd_state *s, const cd_tables *t)
{
    s->sma_inv_heat = 0;
    s->sma_inv_cool = 0;
    if (t->n_sma > 1) {
        s->sma_inv_heat = (int32_t)(((int64_t)1 << 46) / (int64_t)(t->sma_af_degc - t->sma_as_degc));
        s->sma_inv_cool = (int32_t)(((int64_t)1 << 46) / (int64_t)(t->sma_ms_degc - t->sma_mf_degc));
    }
    s->damper_inv_g = 0;
    s->q_inv_g = 0;
    if (t->has_damper != 0u) {
        int q = 62 - CD_Q(t, q_gain);
        while (q > -CD_Q(t, q_gain) && (((int64_t)1 << (CD_Q(t, q_gain) + q)) / (int64_t)s->damper_g) > INT32_MAX) {
            --q;
        }
        s->q_inv_g = (int8_t)q;
        s->damper_inv_g = (cd_real)(((int64_t)1 << (CD_Q(t, q_gain) + q)) / (int64_t)s->damper_g);
    }
}

#else /* double and float */

#define CD_ONE(q) ((cd_real)1)
#define CD_HALF_OF(v) ((v) * (cd_real)0.5)
/* the damper's relaxation per step a = c G is held at this value: the ring
 * is then locked to its housing to within 6 / CD_A_MAX of the relative
 * speed */
#define CD_A_MAX 1e6

static weights angle_weights(uint32_t frac)
{
    weights w;
    w.w1 = (cd_real)frac * (cd_real)(1.0 / (double)CD_ANGLE_ONE);
    w.w0 = (cd_real)1 - w.w1;
    return w;
}

/* Position in a uniform table: index i in [0, n-2] and weights, from a
 * value v times an inverse spacing k measured from the first point (a NaN
 * ends at the first point). */
static void table_pos(cd_real v_from_first, int q_v, cd_real inv_step, int q_k, int n,
                      int *index, weights *w)
{
    cd_real pos = v_from_first * inv_step;
    int i;
    (void)q_v;
    (void)q_k;
    if (!(pos >= (cd_real)0)) {
        pos = (cd_real)0;
    }
    if (pos > (cd_real)(n - 1)) {
        pos = (cd_real)(n - 1);
    }
    i = (int)pos;
    if (i > n - 2) {
        i = n - 2;
    }
    *index = i;
    w->w1 = pos - (cd_real)i;
    w->w0 = (cd_real)1 - w->w1;
}

/* the crank phase advance of one step at speed_rpm (2^32 = 720 deg) */
static uint32_t phase_per_step(const cd_tables *t, cd_real speed_rpm, uint32_t *flags)
{
    (void)flags;
    return (uint32_t)(speed_rpm * t->rpm_to_phase + (cd_real)0.5);
}

static cd_real oil_temp_of(const cd_state *s) { return s->oil_temp; }
static void oil_temp_set(cd_state *s, cd_real temp_degc)
{
    s->oil_temp = temp_degc;
    s->oil_temp_comp = 0;
}

/* T += heat step / (m c) without losing the tiny increment: Kahan's
 * compensated sum (W. Kahan, "Further remarks on reducing truncation
 * errors", Comm. ACM 8(1), 1965, p. 40); held in the table's range (a NaN
 * ends at its lower end), as selects like the fixed build's.  Returns the
 * new T. */
static cd_real oil_temp_add(cd_state *s, const cd_tables *t, cd_real heat_w, uint32_t *flags)
{
    const cd_real d = heat_w * t->step_heat_k_per_w - s->oil_temp_comp;
    const cd_real sum = s->oil_temp + d;
    int out;
    s->oil_temp_comp = (sum - s->oil_temp) - d;
    out = !(sum <= t->temp_max_degc) | !(sum >= t->temp_min_degc);
    s->oil_temp = out ? (sum > t->temp_min_degc ? t->temp_max_degc : t->temp_min_degc) : sum;
    s->oil_temp_comp = out ? 0 : s->oil_temp_comp;
    *flags |= out ? CD_FLAG_OIL_CLAMPED : 0u;
    return s->oil_temp;
}

/* The film torque of the step (the Pade solve at the top of this file),
 * a = c G held at CD_A_MAX: with r1 = a / den and r2 = (a^2 / 6) / den,
 * G T = r1 (y0 + yf) / 2 + r2 yf. */
static cd_real film_torque(const cd_state *s, const cd_tables *t, cd_real coef, cd_real y0,
                           cd_real yf, uint32_t *flags)
{
    cd_real a = coef * s->damper_g, den, inv_den, num;
    (void)t;
    (void)flags;
    a = a > (cd_real)CD_A_MAX ? (cd_real)CD_A_MAX : a;
    den = (cd_real)1 + a * (cd_real)(2.0 / 3.0) + a * a * (cd_real)(1.0 / 6.0);
    inv_den = (cd_real)1 / den;
    num = (a * inv_den) * (y0 + yf) * (cd_real)0.5 + (a * a * (cd_real)(1.0 / 6.0) * inv_den) * yf;
    return num * s->damper_inv_g;
}

/* The Maxwell film's torque of the step (the solve at the top of this
 * file): k = tau / (tau + step) held in [0, 1], u = 1 - k, A = a u; the
 * coefficients of G Tmean and G Tend over y_f, y_0 and G T_0 share the
 * denominator 6 k^2 + 4 k u + u^2 + 2A/3 + A^2/6 (>= 1). */
static cd_real maxwell_torque(cd_state *s, const cd_tables *t, cd_real coef, cd_real y0, cd_real yf,
                              uint32_t *flags)
{
    const cd_real k = min_r(max_r(s->maxwell_keep, (cd_real)0), (cd_real)1), u = (cd_real)1 - k;
    cd_real a = min_r(coef * s->damper_g, (cd_real)CD_A_MAX), aa, kk, ku, ak, au, a2, inv, th0, thm, th1;
    (void)t;
    (void)flags;
    aa = a * u;
    kk = k * k;
    ku = k * u;
    ak = aa * k;
    au = aa * u;
    a2 = aa * aa;
    inv = (cd_real)1 / ((cd_real)6 * kk + (cd_real)4 * ku + u * u + aa * (cd_real)(2.0 / 3.0) +
                        a2 * (cd_real)(1.0 / 6.0));
    th0 = s->film_end * s->damper_g;
    thm = ((ak + au * (cd_real)0.5 + a2 * (cd_real)(1.0 / 6.0)) * yf + ((cd_real)2 * ak + au * (cd_real)0.5) * y0 +
           ((cd_real)6 * kk + ku - ak * (cd_real)(1.0 / 3.0)) * th0) * inv;
    th1 = (((cd_real)3 * ak + au + a2 * (cd_real)(1.0 / 6.0)) * yf + ((cd_real)3 * ak - a2 * (cd_real)0.5) * y0 +
           ((cd_real)6 * kk - (cd_real)2 * ku - ak * (cd_real)(7.0 / 3.0)) * th0) * inv;
    s->film_end = th1 * s->damper_inv_g;
    return thm * s->damper_inv_g;
}

/* The fractions of the SMA's heating branch (T - As) / (Af - As) and its
 * cooling branch (T - Mf) / (Ms - Mf), each held in [0, 1]. */
static void sma_targets(const cd_state *s, const cd_tables *t, cd_real temp, cd_real *heat_target,
                        cd_real *cool_target)
{
    cd_real th = (temp - t->sma_as_degc) / (t->sma_af_degc - t->sma_as_degc);
    cd_real tc = (temp - t->sma_mf_degc) / (t->sma_ms_degc - t->sma_mf_degc);
    (void)s;
    *heat_target = min_r(max_r(th, (cd_real)0), (cd_real)1);
    *cool_target = min_r(max_r(tc, (cd_real)0), (cd_real)1);
}

/* The cooling branch's fraction at a start temperature Mf < T < Ms. */
static cd_real sma_cool_fraction(const cd_tables *t, cd_real temp)
{
    return (temp - t->sma_mf_degc) / (t->sma_ms_degc - t->sma_mf_degc);
}

/* The inverse the step multiplies by: 1 / G. */
static void init_inverses(cd_state *s, const cd_tables *t)
{
    s->damper_inv_g = t->has_damper ? (cd_real)1 / s->damper_g : 0;
    s->q_inv_g = 0;
}

#endif

#endif
