/* crankdamp.c - init, step and outputs of the real-time model (see
 * crankdamp.h).
 *
 * One step (cd_step, the state alone), in the order the physics flows;
 * each stage is one static function below (the compiler inlines them into
 * cd_step):
 *  read_inputs    clamp the inputs (NaN, negative, absurd) and flag what
 *                 was clamped;
 *  advance_phase  the crank angle: a uint32 phase, 2^32 = 720 deg, that
 *                 wraps with defined unsigned arithmetic (no trigonometry);
 *  excitation     the torques at the middle of the step (so that the held
 *                 input is centred on the step): gas torque from the map
 *                 over crank angle (linear) and, exactly, in the manifold
 *                 fraction g = load x boost(speed) (the boost law, linear
 *                 over speed) and the heat fraction h = load, with their
 *                 cross term for a measured trace; reciprocating
 *                 inertia = shape(angle) x rpm^2; the friction at the
 *                 throws over load; the mean gas torque taken out at the
 *                 load mass; a cylinder whose bit in the fire mask is
 *                 clear runs motored (h = 0) at the manifold pressures of
 *                 this speed and load (a misfiring cylinder of a
 *                 turbocharged engine still breathes the boosted charge:
 *                 Heywood, Internal Combustion Engine Fundamentals 1988,
 *                 sec. 13.2, the motored cycle); the caller's external
 *                 torque acts at the tables' ext_mass;
 *  modal_update   the shaft's modal states without this step's damper
 *                 torque ("free" state), and the housing's speed in it
 *                 (the one output row the damper needs);
 *  film_coef      viscosity and gap: eta from the table at the oil
 *                 temperature reached so far, the shear geometry S and the
 *                 radial gap at the SMA fraction, c = eta S;
 *  damper_solve   the damper torque T over the step, solved implicitly:
 *                 with G the drop of the housing-minus-ring speed per N m
 *                 over one step and a = c G, the relative speed y relaxes
 *                 during the step as y' = -(a / dt) y + (free drift);
 *                 integrating that exactly with the (1,2) Pade approximant
 *                 of exp(-a) gives
 *                     T = c (y0/2 + yf/2 + a yf / 6) / (1 + 2a/3 + a^2/6),
 *                 yf the free relative speed at the end of the step.  It is
 *                 the trapezoidal rule for small a (second order) and locks
 *                 the ring to its housing as a -> infinity (T -> yf / G;
 *                 L-stable: numerator of lower degree than the denominator,
 *                 Hairer and Wanner, Solving Ordinary Differential
 *                 Equations II, 2nd ed., 1996, sec. IV.3), so every
 *                 viscosity from 0 to viscous locking is stable; then -T on
 *                 the housing (next step, through the state) and +T on the
 *                 ring.  A Maxwell film (a viscoelastic oil, the tables'
 *                 has_maxwell: a spring k_s = G S in series with the
 *                 dashpot c, tau = c / k_s) adds the film torque as a
 *                 state: with th = G T, b = step / tau and p = a b,
 *                     y' = -(th / dt) + drift,  th' = (p y - b th) / dt,
 *                 and the same (1,2) Pade approximant of the exponential
 *                 of that 2x2 system (so still L-stable, and the Newtonian
 *                 formula above as tau -> 0) gives the mean and the end
 *                 film torque from y0, yf and the last end torque, in
 *                 k = tau / (tau + step) (tabulated over temperature by
 *                 the generator) and A = a (1 - k) (maxwell_torque);
 *  heat_balance   m c dT/dt = P - hA(rpm) (T - T_air) - G_e (T - T_engine),
 *                 explicit in T (its time constant is minutes, the step
 *                 tables->step_s: 50 us for the reference engine), with a
 *                 compensated sum so that the tiny increments are not lost;
 *  sma_update     the SMA phase fraction with its hysteresis at the new
 *                 temperature (the gap of the next step).
 * The state keeps the step's inputs, flags and damper values.  The outputs
 * (cd_outputs, when they are read) are computed from it alone, per group:
 *  shaft_outputs  angles and speeds of every mass (the free state's rows,
 *                 the film torque's share, the feed-through of truncated
 *                 modes), the ring's angle;
 *  section_outputs section torques k (th_a - th_b), stresses, the
 *                 over-stress warning;
 *  damper_outputs the damper's values of the step.
 *
 * The arithmetic that differs between the fixed and the float builds is in
 * one place per number type ("the model's arithmetic per number type"
 * below); the stages are one text for every type, written with cd_arith.h.
 */
#include "crankdamp.h"
#include "cd_schema_check.h"
#include "cd_schema_crc.h"

#include <stddef.h> /* NULL (freestanding) */

/* The fixed-point formats: read from the tables, or, for a firmware built
 * for one engine, compile-time constants from its generated header
 * (-DCD_CONST_Q=CD_RUBY70_ -DCD_CONST_Q_HEADER='"cd_ruby70.h"'), which
 * turns every run-time shift of the step into a fixed one; cd_init then
 * checks that the tables have those formats. */
#if defined(CD_CONST_Q)
#include CD_CONST_Q_HEADER
#define CD_QCAT_(a, b) a##b
#define CD_QCAT(a, b) CD_QCAT_(a, b)
#define CD_Q(t, f) CD_QCAT(CD_CONST_Q, f)
#else
#define CD_Q(t, f) ((t)->f)
#endif

#define CD_ANGLE_BITS 9            /* the tables' points per cycle, 2^9 */
#define CD_ANGLE_SHIFT (32 - CD_ANGLE_BITS)
#define CD_ANGLE_MASK ((1u << CD_ANGLE_SHIFT) - 1u)
#define CD_ANGLE_ONE (1 << CD_ANGLE_SHIFT)
#define CD_ANGLE_POINTS ((uint32_t)1 << CD_ANGLE_BITS) /* (MISRA 12.2: 1u is 8 bits wide) */

/* fixed-point formats of intermediate values (fractional bits) */
#define CD_Q_W 23                  /* angle interpolation weights */
#define CD_Q_A 20                  /* a = c G, up to 2^11 */

/* ---- small helpers, one text for every number type ----------------- */

static cd_real clamp_flag(cd_real v, cd_real lo, cd_real hi, uint32_t flag,
                          uint32_t *flags)
{
    /* written so that a NaN fails both tests and ends at lo */
    if (!(v >= lo)) {
        *flags |= flag;
        return lo;
    }
    if (!(v <= hi)) {
        *flags |= flag;
        return hi;
    }
    return v;
}

/* a b as the first term of a sum: the fixed build's exact product in the
 * accumulator (cd_mac onto zero); float and double the rounded product,
 * which is cd_mac onto +0 but for the sign of an exact zero, and one
 * instruction less (no accumulator to clear).  Every sum of the grouped
 * matrices starts so, in the C loops and in the port's kernels alike. */
static inline cd_acc prod_acc(cd_real a, cd_real b)
{
#if CD_NUM == CD_NUM_FIXED
    return cd_mac(cd_acc_zero(), a, b);
#else
    return a * b;
#endif
}

/* sum_c m(r, c) v[c] for one row r of a grouped matrix */
static cd_acc row_dot(const cd_real *restrict m, int r, const cd_real *restrict v, int cols)
{
    const cd_real *p = m + CD_GROUP4(r, 0, cols);
    cd_acc acc = (cols > 0) ? prod_acc(p[0], v[0]) : cd_acc_zero();
    int c;
    for (c = 1; c < cols; ++c) {
        acc = cd_mac(acc, p[4 * c], v[c]);
    }
    return acc;
}

/* y[r] = sum_c m(r, c) v[c] for the rows 4 group0 .. rows - 1 of a matrix
 * in the grouped layout of cd_tables.h (rows: any number): the one inner
 * loop of the step and of the outputs, where nearly every multiply-add of
 * the model is spent.  Four rows at a time
 * read each v[c] once; two columns of a group are eight consecutive
 * coefficients, read as one object (a block load where the target has
 * one).  Each row is still summed in column order, so the rounding is that
 * of a plain dot product, on every target and the host. */
typedef struct {
    cd_real k[8];
} cd_oct;

#if defined(CD_MATVEC4_GROUPS)
/* -DCD_MATVEC4_GROUPS=name: a port's kernel for the full groups of four
 * rows (port/cortex-m/cd_matvec4_m4f.S, cd_matvec4_m3.S), bit-identical to
 * the C loop below (for float: with fused multiply-adds) */
#if CD_NUM == CD_NUM_DOUBLE || (CD_NUM == CD_NUM_FLOAT && !defined(CD_FMA))
#error "CD_MATVEC4_GROUPS: a float kernel needs CD_FMA; there is none for double"
#endif
void CD_MATVEC4_GROUPS(const cd_real *m, const cd_real *v, int groups, int cols, cd_acc *y);
#endif
#if defined(CD_MATVEC_ROW)
/* -DCD_MATVEC_ROW=name (with CD_MATVEC4_GROUPS, float): the port's kernel
 * for one row of a grouped matrix (m: its first coefficient, a stride of
 * four), each as a row of the group kernel; matvec4 runs a last group of
 * a single row with it (port/cortex-m/cd_matvec4_m4f.S) */
#if CD_NUM != CD_NUM_FLOAT || !defined(CD_FMA) || !defined(CD_MATVEC4_GROUPS)
#error "CD_MATVEC_ROW: a float kernel beside CD_MATVEC4_GROUPS, with CD_FMA"
#endif
cd_acc CD_MATVEC_ROW(const cd_real *m, const cd_real *v, int cols);
#endif
#if defined(CD_BLOCKS2)
/* -DCD_BLOCKS2=name: the port's kernel for the modal update of the first
 * `groups` groups of four rows that hold two 2x2 blocks each (the loops of
 * modal_update below, in the same order): the inputs' sums and the
 * rotations into the new states x, and the housing's output row (hrow, a
 * stride of four) over them into *wh.  Float with fused multiply-adds:
 * port/cortex-m/cd_matvec4_m4f.S; fixed (port/cortex-m/cd_matvec4_m3.S)
 * with the states' rounding shift (1 .. 31), returning non-zero when a
 * state saturated. */
#if CD_NUM == CD_NUM_FLOAT && defined(CD_FMA)
void CD_BLOCKS2(const cd_real *bd, const cd_real *u, int cols, int groups, const cd_real *pq, cd_real *x,
                const cd_real *hrow, cd_acc *wh);
#elif CD_NUM == CD_NUM_FIXED
uint32_t CD_BLOCKS2(const cd_real *bd, const cd_real *u, int cols, int groups, const cd_real *pq, cd_real *x,
                    const cd_real *hrow, cd_acc *wh, int shift);
#else
#error "CD_BLOCKS2: a float kernel needs CD_FMA; there is none for double"
#endif
#endif

#if defined(CD_MATVEC_ROW) && defined(__GNUC__)
/* (inlined at each caller, as gcc does without the row kernel's branch:
 * out of line, the step costs 12 instructions more) */
#define CD_MATVEC4_ATTR __attribute__((always_inline)) inline
#else
#define CD_MATVEC4_ATTR
#endif
static CD_MATVEC4_ATTR void matvec4(const cd_real *restrict m, const cd_real *restrict v, int group0, int rows,
                                    int cols, cd_acc *restrict y)
{
    const cd_real *m0 = m;
    int r = 4 * group0, c;
    m += 4 * group0 * cols;
#if defined(CD_MATVEC4_GROUPS)
    /* the kernel runs the padding rows of a last partial group too (zeros,
     * results unused): cheaper than those rows one by one */
    c = CD_ROWS4(rows - r) / 4;
#if defined(CD_MATVEC_ROW)
    /* a last group of one row: that row alone (the port's row kernel; it
     * is the first row of group c - 1 from m) */
    if (((rows - r) & 3) == 1) {
        --c;
        y[rows - 1] = CD_MATVEC_ROW(&m[4 * c * cols], v, cols);
    }
#endif
    if (c > 0) {
        CD_MATVEC4_GROUPS(m, v, c, cols, y + r);
    }
    r = rows;
#else
    for (; r + 4 <= rows; r += 4) {
        cd_acc a0 = cd_acc_zero(), a1 = cd_acc_zero(), a2 = cd_acc_zero(), a3 = cd_acc_zero();
        c = 0;
        if (cols > 0) { /* the first column: products (prod_acc) */
            const cd_real v0 = v[0];
            a0 = prod_acc(m[0], v0);
            a1 = prod_acc(m[1], v0);
            a2 = prod_acc(m[2], v0);
            a3 = prod_acc(m[3], v0);
            c = 1;
        }
        for (; c + 2 <= cols; c += 2) {
            const cd_oct o = *(const cd_oct *)(const void *)&m[4 * c];
            const cd_real v0 = v[c], v1 = v[c + 1];
            a0 = cd_mac(a0, o.k[0], v0);
            a1 = cd_mac(a1, o.k[1], v0);
            a2 = cd_mac(a2, o.k[2], v0);
            a3 = cd_mac(a3, o.k[3], v0);
            a0 = cd_mac(a0, o.k[4], v1);
            a1 = cd_mac(a1, o.k[5], v1);
            a2 = cd_mac(a2, o.k[6], v1);
            a3 = cd_mac(a3, o.k[7], v1);
        }
        if (c < cols) { /* an odd last column */
            const cd_real vc = v[c];
            a0 = cd_mac(a0, m[4 * c], vc);
            a1 = cd_mac(a1, m[(4 * c) + 1], vc);
            a2 = cd_mac(a2, m[(4 * c) + 2], vc);
            a3 = cd_mac(a3, m[(4 * c) + 3], vc);
        }
        m += 4 * cols;
        y[r] = a0;
        y[r + 1] = a1;
        y[r + 2] = a2;
        y[r + 3] = a3;
    }
#endif
    for (; r < rows; ++r) { /* a last, partial group: its rows one by one */
        y[r] = row_dot(m0, r, v, cols);
    }
}

/* sum of a[j] b[j], j < n (row-major matrices: da, ds) */
static cd_acc dot(const cd_real *restrict a, const cd_real *restrict b, int n)
{
    cd_acc acc = cd_acc_zero();
    int j;
    for (j = 0; j < n; ++j) {
        acc = cd_mac(acc, a[j], b[j]);
    }
    return acc;
}

static cd_real max_r(cd_real a, cd_real b) { return a > b ? a : b; }
static cd_real min_r(cd_real a, cd_real b) { return a < b ? a : b; }

/* Weights of linear interpolation (fixed: Q(CD_Q_W)). */
typedef struct {
    cd_real w0, w1;
} weights;

/* a w0 + b w1 in the accumulator (format q_ab + q_w) */
static cd_acc blend(cd_real a, cd_real b, weights w)
{
    return cd_mac(cd_mac(cd_acc_zero(), a, w.w0), b, w.w1);
}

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

/* ---- health: the running counters (oil ageing) ---------------------- */

#include "cd_health_impl.h"

/* ---- init ---------------------------------------------------------- */

/* ---- the tables' CRC-32 (cd_schema_crc.h) --------------------------- */

/* CRC-32/ISO-HDLC, reflected polynomial 0xEDB88320, a byte at a time:
 * entry k is the CRC register after shifting the byte k through it (the
 * table the sample code of RFC 1952, section 8, computes) */

static uint32_t crc_u8(uint32_t c, uint8_t b)
{
    static const uint32_t crc_byte[256] = {
        0x00000000u, 0x77073096u, 0xEE0E612Cu, 0x990951BAu, 0x076DC419u, 0x706AF48Fu, 0xE963A535u, 0x9E6495A3u,
        0x0EDB8832u, 0x79DCB8A4u, 0xE0D5E91Eu, 0x97D2D988u, 0x09B64C2Bu, 0x7EB17CBDu, 0xE7B82D07u, 0x90BF1D91u,
        0x1DB71064u, 0x6AB020F2u, 0xF3B97148u, 0x84BE41DEu, 0x1ADAD47Du, 0x6DDDE4EBu, 0xF4D4B551u, 0x83D385C7u,
        0x136C9856u, 0x646BA8C0u, 0xFD62F97Au, 0x8A65C9ECu, 0x14015C4Fu, 0x63066CD9u, 0xFA0F3D63u, 0x8D080DF5u,
        0x3B6E20C8u, 0x4C69105Eu, 0xD56041E4u, 0xA2677172u, 0x3C03E4D1u, 0x4B04D447u, 0xD20D85FDu, 0xA50AB56Bu,
        0x35B5A8FAu, 0x42B2986Cu, 0xDBBBC9D6u, 0xACBCF940u, 0x32D86CE3u, 0x45DF5C75u, 0xDCD60DCFu, 0xABD13D59u,
        0x26D930ACu, 0x51DE003Au, 0xC8D75180u, 0xBFD06116u, 0x21B4F4B5u, 0x56B3C423u, 0xCFBA9599u, 0xB8BDA50Fu,
        0x2802B89Eu, 0x5F058808u, 0xC60CD9B2u, 0xB10BE924u, 0x2F6F7C87u, 0x58684C11u, 0xC1611DABu, 0xB6662D3Du,
        0x76DC4190u, 0x01DB7106u, 0x98D220BCu, 0xEFD5102Au, 0x71B18589u, 0x06B6B51Fu, 0x9FBFE4A5u, 0xE8B8D433u,
        0x7807C9A2u, 0x0F00F934u, 0x9609A88Eu, 0xE10E9818u, 0x7F6A0DBBu, 0x086D3D2Du, 0x91646C97u, 0xE6635C01u,
        0x6B6B51F4u, 0x1C6C6162u, 0x856530D8u, 0xF262004Eu, 0x6C0695EDu, 0x1B01A57Bu, 0x8208F4C1u, 0xF50FC457u,
        0x65B0D9C6u, 0x12B7E950u, 0x8BBEB8EAu, 0xFCB9887Cu, 0x62DD1DDFu, 0x15DA2D49u, 0x8CD37CF3u, 0xFBD44C65u,
        0x4DB26158u, 0x3AB551CEu, 0xA3BC0074u, 0xD4BB30E2u, 0x4ADFA541u, 0x3DD895D7u, 0xA4D1C46Du, 0xD3D6F4FBu,
        0x4369E96Au, 0x346ED9FCu, 0xAD678846u, 0xDA60B8D0u, 0x44042D73u, 0x33031DE5u, 0xAA0A4C5Fu, 0xDD0D7CC9u,
        0x5005713Cu, 0x270241AAu, 0xBE0B1010u, 0xC90C2086u, 0x5768B525u, 0x206F85B3u, 0xB966D409u, 0xCE61E49Fu,
        0x5EDEF90Eu, 0x29D9C998u, 0xB0D09822u, 0xC7D7A8B4u, 0x59B33D17u, 0x2EB40D81u, 0xB7BD5C3Bu, 0xC0BA6CADu,
        0xEDB88320u, 0x9ABFB3B6u, 0x03B6E20Cu, 0x74B1D29Au, 0xEAD54739u, 0x9DD277AFu, 0x04DB2615u, 0x73DC1683u,
        0xE3630B12u, 0x94643B84u, 0x0D6D6A3Eu, 0x7A6A5AA8u, 0xE40ECF0Bu, 0x9309FF9Du, 0x0A00AE27u, 0x7D079EB1u,
        0xF00F9344u, 0x8708A3D2u, 0x1E01F268u, 0x6906C2FEu, 0xF762575Du, 0x806567CBu, 0x196C3671u, 0x6E6B06E7u,
        0xFED41B76u, 0x89D32BE0u, 0x10DA7A5Au, 0x67DD4ACCu, 0xF9B9DF6Fu, 0x8EBEEFF9u, 0x17B7BE43u, 0x60B08ED5u,
        0xD6D6A3E8u, 0xA1D1937Eu, 0x38D8C2C4u, 0x4FDFF252u, 0xD1BB67F1u, 0xA6BC5767u, 0x3FB506DDu, 0x48B2364Bu,
        0xD80D2BDAu, 0xAF0A1B4Cu, 0x36034AF6u, 0x41047A60u, 0xDF60EFC3u, 0xA867DF55u, 0x316E8EEFu, 0x4669BE79u,
        0xCB61B38Cu, 0xBC66831Au, 0x256FD2A0u, 0x5268E236u, 0xCC0C7795u, 0xBB0B4703u, 0x220216B9u, 0x5505262Fu,
        0xC5BA3BBEu, 0xB2BD0B28u, 0x2BB45A92u, 0x5CB36A04u, 0xC2D7FFA7u, 0xB5D0CF31u, 0x2CD99E8Bu, 0x5BDEAE1Du,
        0x9B64C2B0u, 0xEC63F226u, 0x756AA39Cu, 0x026D930Au, 0x9C0906A9u, 0xEB0E363Fu, 0x72076785u, 0x05005713u,
        0x95BF4A82u, 0xE2B87A14u, 0x7BB12BAEu, 0x0CB61B38u, 0x92D28E9Bu, 0xE5D5BE0Du, 0x7CDCEFB7u, 0x0BDBDF21u,
        0x86D3D2D4u, 0xF1D4E242u, 0x68DDB3F8u, 0x1FDA836Eu, 0x81BE16CDu, 0xF6B9265Bu, 0x6FB077E1u, 0x18B74777u,
        0x88085AE6u, 0xFF0F6A70u, 0x66063BCAu, 0x11010B5Cu, 0x8F659EFFu, 0xF862AE69u, 0x616BFFD3u, 0x166CCF45u,
        0xA00AE278u, 0xD70DD2EEu, 0x4E048354u, 0x3903B3C2u, 0xA7672661u, 0xD06016F7u, 0x4969474Du, 0x3E6E77DBu,
        0xAED16A4Au, 0xD9D65ADCu, 0x40DF0B66u, 0x37D83BF0u, 0xA9BCAE53u, 0xDEBB9EC5u, 0x47B2CF7Fu, 0x30B5FFE9u,
        0xBDBDF21Cu, 0xCABAC28Au, 0x53B39330u, 0x24B4A3A6u, 0xBAD03605u, 0xCDD70693u, 0x54DE5729u, 0x23D967BFu,
        0xB3667A2Eu, 0xC4614AB8u, 0x5D681B02u, 0x2A6F2B94u, 0xB40BBE37u, 0xC30C8EA1u, 0x5A05DF1Bu, 0x2D02EF8Du,
    };
    return (c >> 8) ^ crc_byte[(c ^ b) & 0xFFu];
}

static uint32_t crc_u16(uint32_t c, uint16_t v)
{
    return crc_u8(crc_u8(c, (uint8_t)(v & 0xFFu)), (uint8_t)(v >> 8));
}

static uint32_t crc_u32(uint32_t c, uint32_t v)
{
    return crc_u16(crc_u16(c, (uint16_t)(v & 0xFFFFu)), (uint16_t)(v >> 16));
}

/* a real's bit pattern, least significant byte first (a zero as +0: the
 * generated source's -0 is the integer 0, a +0.0) */
static uint32_t crc_real(uint32_t c, cd_real v)
{
#if CD_NUM == CD_NUM_FIXED
    return crc_u32(c, (uint32_t)v);
#elif CD_NUM == CD_NUM_FLOAT
    union {
        float f;
        uint32_t u;
    } b;
    b.f = (v == 0.0f) ? 0.0f : v;
    return crc_u32(c, b.u);
#else
    union {
        double f;
        uint64_t u;
    } b;
    b.f = (v == 0.0) ? 0.0 : v;
    return crc_u32(crc_u32(c, (uint32_t)(b.u & 0xFFFFFFFFu)), (uint32_t)(b.u >> 32));
#endif
}

/* a name's characters (at most CD_TABLE_NAME_MAX) and its terminating 0
 * (a NULL name: the 0 alone) */
static uint32_t crc_name(uint32_t c0, const char *name)
{
    uint32_t c = c0;
    int i;
    for (i = 0; (name != NULL) && (i < CD_TABLE_NAME_MAX) && (name[i] != '\0'); ++i) {
        c = crc_u8(c, (uint8_t)name[i]);
    }
    return crc_u8(c, 0u);
}

uint32_t cd_table_crc(const cd_tables *t, unsigned part)
{
    uint32_t crc = 0xFFFFFFFFu;
#define T(f) (t->f)
    if (part == CD_CRC_HEAD) {
        CD_TABLE_CRC_HEAD(crc)
    } else {
        CD_TABLE_CRC_DATA(crc)
    }
#undef T
    return crc ^ 0xFFFFFFFFu;
}

#if CD_NUM != CD_NUM_FIXED
/* not NaN and not infinite, without libm */
static int cd_finite(cd_real v)
{
    return (v == v) && ((v - v) == (cd_real)0);
}
#endif

/* Every bound and rule of the table format (cd_schema.h, through
 * cd_schema_check.h), in this order: the version (CD_ERR_VERSION), the
 * dimensions (CD_ERR_DIMENSION), then the flags and indices, the block
 * structure, the rules between fields and, in the fixed build, the formats
 * (CD_ERR_TABLE).  The dimensions come first because every length and
 * index bound is written in them. */
static int check_tables(const cd_tables *t)
{
    int b, n = 0;
#if CD_ANGLE_BITS != CD_TABLE_ANGLE_BITS
#error "the core's CD_ANGLE_BITS is not the table format's CD_TABLE_ANGLE_BITS"
#endif
/* the schema's expressions on these tables */
#define T(f) (t->f)
#define R(f) (t->f)
#define Q(f) CD_Q(t, f)
    if (t->version != CD_TABLE_VERSION) {
        return CD_ERR_VERSION;
    }
    if (cd_qformat_mismatch(t) != NULL) {
        return CD_ERR_QFORMAT; /* a core pinned to another engine's formats */
    }
    CD_CHECK_DIMENSIONS(CD_ERR_DIMENSION)
    /* the scalars (the lengths among them) against the generator's CRC,
     * then the arrays at those lengths */
    if (cd_table_crc(t, CD_CRC_HEAD) != t->crc_head) {
        return CD_ERR_CRC;
    }
    CD_CHECK_FLAGS(CD_ERR_TABLE)
    if (cd_table_crc(t, CD_CRC_DATA) != t->crc_data) {
        return CD_ERR_CRC;
    }
#if CD_NUM != CD_NUM_FIXED
    CD_CHECK_FINITE(CD_ERR_TABLE)
#endif
    CD_CHECK_INDICES(CD_ERR_TABLE)
    /* the 2x2 blocks come first, and the blocks hold every state */
    for (b = 0; b < t->n_block; ++b) {
        if (b > 0 && t->block_size[b] > t->block_size[b - 1]) {
            return CD_ERR_TABLE;
        }
        n += t->block_size[b];
    }
    if (n != t->n_state) {
        return CD_ERR_TABLE;
    }
    CD_CHECK_RULES_TABLE(CD_ERR_TABLE)
#if CD_NUM == CD_NUM_FIXED
    /* every format must leave the shifts of the step defined */
    CD_CHECK_FORMATS(CD_ERR_TABLE)
    CD_CHECK_RULES_FIXED(CD_ERR_TABLE)
#endif
#undef T
#undef R
#undef Q
    return CD_OK;
}

/* The SMA starts in equilibrium at temp on the cooling branch of its loop
 * (martensite below Mf, austenite above Ms). */
static cd_real sma_start_fraction(const cd_tables *t, cd_real temp)
{
    if (t->n_sma > 1) {
        if (temp >= t->sma_ms_degc) {
            return CD_ONE(30);
        }
        if (temp > t->sma_mf_degc) {
            return sma_cool_fraction(t, temp);
        }
    }
    return 0;
}

const char *cd_qformat_mismatch(const cd_tables *t)
{
    if (t == NULL) {
        return NULL;
    }
#if defined(CD_CONST_Q)
#define CD_Q_CHECK(f) \
    if (t->f != CD_Q(t, f)) { \
        return #f; \
    }
    CD_Q_FIELDS(CD_Q_CHECK)
#undef CD_Q_CHECK
#endif
    return NULL;
}

enum cd_error cd_init(cd_state *s, const cd_tables *t, cd_real oil_temp_degc)
{
    uint32_t flags = 0u;
    int rc, i;
    if ((s == NULL) || (t == NULL)) {
        return CD_ERR_NULL;
    }
    rc = check_tables(t);
    if (rc != CD_OK) {
        return (enum cd_error)rc;
    }
    if (t->n_mass > CD_OUTPUT_MAX_MASS || t->n_section > CD_OUTPUT_MAX_SECTION) {
        return CD_ERR_DIMENSION; /* cd_output of this build is too small for them */
    }
    /* the start temperature inside the tables' range (a NaN, and the fixed
     * build's CD_FIXED_NAN below every range, fail the test) */
    if (!(oil_temp_degc >= t->temp_min_degc && oil_temp_degc <= t->temp_max_degc)) {
        return CD_ERR_INPUT;
    }
    s->t = t;
    for (s->n_block2 = 0; s->n_block2 < t->n_block && t->block_size[s->n_block2] == 2;) {
        ++s->n_block2;
    }
    for (i = 0; i < CD_TABLE_MAX_STATE; ++i) {
        s->x[i] = 0;
    }
    for (i = 0; i < CD_TABLE_MAX_INPUT; ++i) {
        s->u[i] = 0;
    }
    s->phase = 0u;
    s->flags = 0u;
    s->cyl_mean[0] = 0;
    s->cyl_mean[1] = 0;
    s->mean_fire_mask = ~0u;
    s->torque = 0;
    s->power = 0;
    s->coef = 0;
    s->eta = 0;
    s->gap = 0;
    s->ring_speed = 0;
    s->rel_speed = 0;
    s->rel_angle = 0;
    s->film_end = 0;
    s->maxwell_keep = 0;
    oil_temp_set(s, oil_temp_degc);
    s->sma_fraction = sma_start_fraction(t, oil_temp_degc);
    /* G: the housing-minus-ring speed drops by G per N m of film torque
     * over one step (housing through the shaft, ring through its inertia) */
    s->damper_g = cd_add(t->housing_speed_gain,
                         cd_conv(t->ring_step_per_inertia, CD_Q(t, q_ring), CD_Q(t, q_gain), &flags), &flags);
    if (t->has_damper && !(s->damper_g > 0)) {
        return CD_ERR_TABLE; /* a torque must slow the housing against the ring */
    }
    init_inverses(s, t);
    health_init(s);
    return flags & CD_FLAG_SATURATED ? CD_ERR_TABLE : CD_OK;
}

/* ---- the stages of a step ------------------------------------------ */

/* the inputs held in the tables' ranges */
typedef struct {
    cd_real speed_rpm, load, air_temp_degc, engine_temp_degc, ext_torque_nm;
} clamped_inputs;

/* v is a NaN (fixed: the port's CD_FIXED_NAN) */
static int not_a_number(cd_real v)
{
#if CD_NUM == CD_NUM_FIXED
    return v == CD_FIXED_NAN;
#else
    return v != v;
#endif
}

/* The external torque held in [-hi, hi] (clamp_flag's two tests), a NaN
 * (fixed: CD_FIXED_NAN, below every range) no torque at all: 0 N m, since
 * clamping it to an end would drive the shaft at full scale.  The NaN is
 * told apart on the clamp's own path only. */
static cd_real clamp_torque(cd_real v, cd_real lo, cd_real hi, uint32_t *flags)
{
    if (!(v >= lo)) {
        *flags |= CD_FLAG_TORQUE_CLAMPED;
        return not_a_number(v) ? 0 : lo;
    }
    if (!(v <= hi)) {
        *flags |= CD_FLAG_TORQUE_CLAMPED;
        return hi;
    }
    return v;
}

static clamped_inputs read_inputs(const cd_tables *t, const cd_input *in, uint32_t *flags)
{
    clamped_inputs c;
    c.ext_torque_nm = clamp_torque(in->ext_torque_nm, cd_sub(0, t->ext_torque_max_nm, flags), t->ext_torque_max_nm,
                                   flags);
    c.speed_rpm = clamp_flag(in->speed_rpm, t->speed_min_rpm, t->speed_max_rpm, CD_FLAG_SPEED_CLAMPED, flags);
    c.load = clamp_flag(in->load, 0, CD_ONE(30), CD_FLAG_LOAD_CLAMPED, flags);
    c.air_temp_degc = clamp_flag(in->air_temp_degc, t->temp_min_degc, t->temp_max_degc, CD_FLAG_TEMP_CLAMPED,
                                 flags);
    c.engine_temp_degc = clamp_flag(in->engine_temp_degc, t->temp_min_degc, t->temp_max_degc,
                                    CD_FLAG_TEMP_CLAMPED, flags);
    return c;
}

/* The crank angle, resynchronised when the ECU has a reference: s->phase
 * moves to the end of the step; returns the phase at mid-step. */
static uint32_t advance_phase(cd_state *s, const cd_tables *t, const cd_input *in, cd_real speed_rpm,
                              uint32_t *flags)
{
    const uint32_t start = in->angle_valid ? in->crank_phase : s->phase;
    const uint32_t dphase = phase_per_step(t, speed_rpm, flags);
    s->phase = start + dphase;
    return start + dphase / 2u;
}

/* The full-load manifold fraction at speed_rpm (Q30): the boost law,
 * linear between its points, constant beyond them (one point: constant). */
static cd_real boost_fraction(const cd_tables *t, cd_real speed_rpm, uint32_t *flags)
{
    int i = 0;
    cd_real d, f;
    while (i + 1 < t->n_boost && speed_rpm >= t->boost_rpm[i + 1]) {
        ++i;
    }
    d = max_r(cd_sub(speed_rpm, t->boost_rpm[i], flags), 0);
    f = cd_add(t->boost_fraction[i],
               cd_mul(t->boost_slope_per_rpm[i], CD_Q(t, q_boost_slope), d, CD_Q(t, q_rpm), CD_Q(t, q_load), flags),
               flags);
    return min_r(max_r(f, 0), CD_ONE(30));
}

/* The gas map at point k, row0 + g row1 + h row2 (+ g h row3), the
 * fractions in Q30, in q_gas - CD_GAS_DROP: the high word of the sum
 * (fixed: no saturation, a few instructions). */
#define CD_GAS_DROP 2
static inline cd_real gas_point(const cd_tables *t, uint32_t k, cd_real g, cd_real h, cd_real gh, int cross,
                                uint32_t *flags)
{
    const cd_real *r = t->gas_torque + k;
    const uint32_t n = CD_ANGLE_POINTS;
    cd_acc acc = cd_mac(cd_mac(cd_acc_of(r[0], 30), r[n], g), r[2u * n], h);
    if (cross != 0) {
        acc = cd_mac(acc, r[3u * n], gh);
    }
    return cd_acc_to(acc, CD_Q(t, q_gas) + 30, CD_Q(t, q_gas) - CD_GAS_DROP, flags);
}

/* The cycle means of the map less the friction (q_input): fired at heat
 * h, and motored; minus the friction as minus_friction, its sum in q_gas
 * + 30. */
static void gas_means(const cd_tables *t, cd_real g, cd_real h, cd_real gh, cd_acc minus_friction, cd_real *motored,
                      cd_real *fired, uint32_t *flags)
{
    const cd_real *m = t->gas_mean;
    const cd_acc acc = cd_mac(cd_mac(minus_friction, m[0], CD_ONE(30)), m[1], g);
    cd_acc acc_h = cd_mac(acc, m[2], h);
    if (t->n_gas > 3) {
        acc_h = cd_mac(acc_h, m[3], gh);
    }
    *motored = cd_acc_to(acc, CD_Q(t, q_gas) + 30, CD_Q(t, q_input), flags);
    *fired = cd_acc_to(acc_h, CD_Q(t, q_gas) + 30, CD_Q(t, q_input), flags);
}

/* The operating point of the gas map: the manifold fraction g, per kind
 * of cylinder (kind[0] misfiring, kind[1] firing) the heat h, g h and the
 * cycle mean less the friction (q_input), and minus the friction as the
 * angle blend's sum starts (q_gas - CD_GAS_DROP + CD_Q_W).  A kind is
 * four words (spare: unused), so that the cylinder loop finds it with one
 * shifted add (M3 fixed: 11 instructions a step fewer than with three). */
typedef struct {
    cd_real h, gh, mean, spare;
} gas_kind;
typedef struct {
    cd_real g;
    gas_kind kind[2];
    cd_acc friction_acc;
} gas_op;

/* blend's a w0 + b w1 with the first term a product (prod_acc): the same
 * value but for the sign of an exact zero, one instruction less in the
 * float build */
static inline cd_acc blend_product(cd_real a, cd_real b, weights w)
{
    return cd_mac(prod_acc(a, w.w0), b, w.w1);
}

/* Every cylinder's gas and reciprocating torque less the friction into u;
 * returns the sum of their means.  cross (the map's cross row) is a
 * constant at each of its two callers (cylinders_plain, _cross), into
 * which it is always inlined: gcc would otherwise keep one copy that
 * tests cross per point.  The operating point and the tables are read
 * into locals and the flags gathered in one, so that the stores into u
 * make the loop reload none of them. */
#if defined(__GNUC__) && CD_NUM == CD_NUM_FIXED
#define CD_INLINE_ALWAYS __attribute__((always_inline))
#define CD_CYL_CASE __attribute__((noinline))
#elif defined(__GNUC__)
#define CD_INLINE_ALWAYS __attribute__((always_inline))
#define CD_CYL_CASE __attribute__((always_inline)) inline
#else
#define CD_INLINE_ALWAYS
#define CD_CYL_CASE inline
#endif
CD_INLINE_ALWAYS static inline cd_real cylinder_torques(const cd_tables *t, uint32_t fire_mask, const gas_op *op,
                                                        uint32_t mid, cd_real rpm2, int cross, cd_real *u,
                                                        uint32_t *fx)
{
    const cd_real *shape_tab = t->inertia_shape;
    const uint32_t *phase = t->cyl_phase;
    const cd_real g = op->g;
    const cd_acc friction = op->friction_acc;
    const int n = t->n_cyl;
    cd_real mean_sum = 0;
    uint32_t f = 0u;
    int cyl;
    for (cyl = 0; cyl < n; ++cyl) {
        const uint32_t th = mid - phase[cyl];
        const uint32_t k = th >> CD_ANGLE_SHIFT;
        const uint32_t k1 = (k + 1u) & (CD_ANGLE_POINTS - 1u);
        const weights aw = angle_weights(th & CD_ANGLE_MASK);
        const gas_kind *kind = &op->kind[(fire_mask >> cyl) & 1u];
        const cd_real h = kind->h;
        const cd_real gh = kind->gh;
        const cd_real gas0 = gas_point(t, k, g, h, gh, cross, &f);
        const cd_real gas1 = gas_point(t, k1, g, h, gh, cross, &f);
        const cd_real gas = cd_acc_to(cd_mac(cd_mac(friction, gas0, aw.w0), gas1, aw.w1),
                                      CD_Q(t, q_gas) - CD_GAS_DROP + CD_Q_W, CD_Q(t, q_input), &f);
        const cd_real shape = cd_acc_to(blend_product(shape_tab[k], shape_tab[k1], aw),
                                        CD_Q(t, q_inertia_shape) + CD_Q_W, CD_Q(t, q_inertia_shape), &f);
        const cd_real inertia = cd_mul(shape, CD_Q(t, q_inertia_shape), rpm2, CD_Q(t, q_rpm2), CD_Q(t, q_input), &f);
        u[cyl] = cd_add(gas, inertia, &f);
        mean_sum = cd_add(mean_sum, kind->mean, &f);
    }
    *fx |= f;
    return mean_sum;
}

/* the two cases of the map (CD_CYL_CASE: inlined into the step in the
 * float builds; out of line in the fixed one, whose step has no registers
 * to spare: 52 instructions a step more inlined, make target-report) */
static CD_CYL_CASE cd_real cylinders_plain(const cd_tables *t, uint32_t fire_mask, const gas_op *op, uint32_t mid,
                                           cd_real rpm2, cd_real *u, uint32_t *fx)
{
    return cylinder_torques(t, fire_mask, op, mid, rpm2, 0, u, fx);
}
static CD_CYL_CASE cd_real cylinders_cross(const cd_tables *t, uint32_t fire_mask, const gas_op *op, uint32_t mid,
                                           cd_real rpm2, cd_real *u, uint32_t *fx)
{
    return cylinder_torques(t, fire_mask, op, mid, rpm2, 1, u, fx);
}

/* The input torques u of the step at the mid-step phase: every cylinder's
 * gas and reciprocating torque less the friction, the mean gas torque at
 * the load mass, the external torque; u (the state's) keeps the last film
 * torque at the housing. */
static void excitation(const cd_tables *t, const cd_input *in, const clamped_inputs *c, uint32_t mid,
                       cd_real *u, cd_real *cyl_mean, uint32_t *flags)
{
    const int ih = t->n_cyl + 1; /* housing input */
    const cd_real rpm2 = cd_mul(c->speed_rpm, CD_Q(t, q_rpm), c->speed_rpm, CD_Q(t, q_rpm), CD_Q(t, q_rpm2), flags);
    cd_real mean_sum, minus_friction;
    gas_op op;
    uint32_t fx = 0u; /* flags of the engine torque: they count only when it is applied */
    weights lw;
    int il, cyl;
    /* the operating point in the map's fractions: manifold g = L boost(n),
     * heat h = L (0 for a misfire: motored at this speed's and load's
     * manifold pressures, Heywood 1988 sec. 13.2), and g h */
    op.g = cd_mul(c->load, CD_Q(t, q_load), boost_fraction(t, c->speed_rpm, &fx), CD_Q(t, q_load), CD_Q(t, q_load),
                  &fx);
    op.kind[0].h = 0;
    op.kind[0].gh = 0;
    op.kind[1].h = c->load;
    op.kind[1].gh = cd_mul(op.g, CD_Q(t, q_load), c->load, CD_Q(t, q_load), CD_Q(t, q_load), &fx);
    /* minus the friction at this load (q_gas - CD_GAS_DROP) */
    table_pos(c->load, 30, (cd_real)(t->n_load - 1), 0, t->n_load, &il, &lw);
    lw.w0 = -lw.w0;
    lw.w1 = -lw.w1;
    minus_friction = cd_acc_to(blend(t->friction_nm[il], t->friction_nm[il + 1], lw), CD_Q(t, q_gas) + CD_Q_W,
                               CD_Q(t, q_gas) - CD_GAS_DROP, &fx);
    op.friction_acc = cd_acc_of(minus_friction, CD_Q_W);
    gas_means(t, op.g, op.kind[1].h, op.kind[1].gh, cd_acc_of(minus_friction, 30 + CD_GAS_DROP), &op.kind[0].mean,
              &op.kind[1].mean, &fx);
    mean_sum = t->n_gas > 3 ? cylinders_cross(t, in->fire_mask, &op, mid, rpm2, u, &fx)
                            : cylinders_plain(t, in->fire_mask, &op, mid, rpm2, u, &fx);
    cyl_mean[0] = op.kind[0].mean; /* for the over-stress criterion (section_outputs) */
    cyl_mean[1] = op.kind[1].mean;
    if (in->engine_torque_off != 0u) { /* no cylinder torque: nothing of it counts */
        for (cyl = 0; cyl < t->n_cyl; ++cyl) {
            u[cyl] = 0;
        }
        mean_sum = 0;
        cyl_mean[0] = 0;
        cyl_mean[1] = 0;
        fx = 0u;
    }
    *flags |= fx;
    u[t->n_cyl] = cd_sub(0, mean_sum, flags);
    /* u[ih]: the last step's film torque, through A Bd_h */
    u[ih + 1] = c->ext_torque_nm; /* clamped by read_inputs */
}

/* Free modal state x <- A x + Bd u: block rotations plus the held inputs,
 * the housing's being the last step's film torque (cd_tables.h); this
 * step's is not known yet.  Returns the sum of the housing's speed row
 * over the free state (the film torque's input). */
static cd_acc modal_update(cd_state *s, const cd_tables *t, uint32_t *flags)
{
    const int ns = t->n_state;
    const cd_real *hrow = t->cas + CD_GROUP4(t->n_mass + t->housing_mass, 0, ns);
    cd_acc acc_x[CD_ROWS4(CD_TABLE_MAX_STATE)];
    cd_acc wh = cd_acc_zero();
    int b = 0, row = 0, c = 0;
#if defined(CD_BLOCKS2)
    /* the kernel: the groups of four rows that are two 2x2 blocks */
    int groups = s->n_block2 / 2;
#if CD_NUM == CD_NUM_FIXED
    /* (its rounding is cd_acc_to's for a right shift of 1 .. 31) */
    groups = CD_Q(t, q_pq) >= 1 && CD_Q(t, q_pq) <= 31 ? groups : 0;
    *flags |= CD_BLOCKS2(t->bd, s->u, t->n_input, groups, t->block_pq, s->x, hrow, &wh, CD_Q(t, q_pq))
                  ? CD_FLAG_SATURATED
                  : 0u;
#else
    CD_BLOCKS2(t->bd, s->u, t->n_input, groups, t->block_pq, s->x, hrow, &wh);
#endif
    row = 4 * groups;
    c = row; /* the housing row's sum so far */
    b = 2 * groups;
#endif
    matvec4(t->bd, s->u, row / 4, ns, t->n_input, acc_x);
    /* the inputs' sum and the rotation in one accumulator (fixed: one
     * format, q_pq + q_state = q_bd + q_input), one rounding per state */
    for (; b < s->n_block2; ++b, row += 2) { /* complex pairs */
        cd_real p = t->block_pq[2 * b], q = t->block_pq[2 * b + 1];
        cd_real x1 = s->x[row], x2 = s->x[row + 1];
        s->x[row] = cd_acc_to(cd_mac(cd_mac(acc_x[row], p, x1), q, x2), CD_Q(t, q_pq) + CD_Q(t, q_state),
                              CD_Q(t, q_state), flags);
        s->x[row + 1] = cd_acc_to(cd_mac(cd_mac(acc_x[row + 1], p, x2), -q, x1),
                                  CD_Q(t, q_pq) + CD_Q(t, q_state), CD_Q(t, q_state), flags);
    }
    for (; b < t->n_block; ++b, ++row) { /* real eigenvalues */
        s->x[row] = cd_acc_to(cd_mac(acc_x[row], t->block_pq[2 * b], s->x[row]),
                              CD_Q(t, q_pq) + CD_Q(t, q_state), CD_Q(t, q_state), flags);
    }
    /* the housing's free speed: its output row over the new states, in
     * column order (the row_dot of cd_outputs) */
    for (; c < ns; ++c) {
        wh = cd_mac(wh, hrow[4 * c], s->x[c]);
    }
    return wh;
}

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

uint32_t cd_step(cd_state *s, const cd_input *in)
{
    const cd_tables *t = s->t;
    uint32_t flags = 0u, mid;
    cd_real coef, temp;
    cd_acc wh;
    const clamped_inputs c = read_inputs(t, in, &flags);

    mid = advance_phase(s, t, in, c.speed_rpm, &flags);
    excitation(t, in, &c, mid, s->u, s->cyl_mean, &flags);
    s->mean_fire_mask = in->fire_mask;
    wh = modal_update(s, t, &flags);
    temp = oil_temp_of(s);
    coef = film_coef(s, t, temp, &flags);
    damper_solve(s, t, coef, wh, &flags);
    temp = heat_balance(s, t, &c, temp, &flags);
    sma_update(s, t, temp);
    if (t->has_health != 0u) {
        flags |= health_step(s, t, temp);
    }
    /* the warning as a select, not a branch (conditional instructions on
     * Thumb-2) */
    flags |= temp > t->oil_limit_degc ? CD_FLAG_OVER_TEMP : 0u;
    s->flags = flags;
    return flags;
}

/* ---- the outputs ----------------------------------------------------- */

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

void cd_outputs(const cd_state *s, uint32_t groups, cd_output *out)
{
    const cd_tables *t = s->t;
    uint32_t flags = s->flags;
    const int angles = (groups & (CD_OUT_ANGLE | CD_OUT_SECTION)) != 0u;
    const int speeds = (groups & CD_OUT_SPEED) != 0u;
    if (angles || speeds) {
        shaft_outputs(s, t, angles, speeds, out, &flags);
    }
    if ((groups & CD_OUT_SECTION) != 0u) {
        section_outputs(s, t, out, &flags);
    }
    if ((groups & CD_OUT_DAMPER) != 0u) {
        damper_outputs(s, out);
    }
    if ((groups & CD_OUT_HEALTH) != 0u) {
        health_outputs(s, t, out);
    }
    out->crank_phase = s->phase;
    out->flags = flags;
}

void cd_step_outputs(cd_state *s, const cd_input *in, cd_output *out)
{
    (void)cd_step(s, in);
    cd_outputs(s, CD_OUT_ALL, out);
}
