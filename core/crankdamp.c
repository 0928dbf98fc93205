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
 * one place per number type ("the model's arithmetic per number type",
 * cd_numtype_impl.h); the stages are one text for every type, written with
 * cd_arith.h.
 *
 * The file and its internal parts (static functions, each included once
 * where it stands in the order of definitions; one translation unit, so
 * the compiler inlines across them; not installed as public headers):
 *  crankdamp.c         the entry points (cd_init, cd_step, cd_outputs,
 *                      cd_step_outputs, cd_qformat_mismatch), the kernels,
 *                      read_inputs, advance_phase, modal_update;
 *  cd_numtype_impl.h   the arithmetic per number type;
 *  cd_health_impl.h    the health counters (cd_rainflow_impl.h);
 *  cd_check_impl.h     the tables' CRC (cd_table_crc) and check_tables;
 *  cd_excite_impl.h    the excitation;
 *  cd_damper_impl.h    film_coef, damper_solve, heat_balance, sma_update;
 *  cd_outputs_impl.h   shaft, section and damper outputs.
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

/* ---- the model's arithmetic per number type (cd_numtype_impl.h) ---- */

#include "cd_numtype_impl.h"

/* ---- health: the running counters (oil ageing) ---------------------- */

#include "cd_health_impl.h"

/* ---- init ---------------------------------------------------------- */

/* the tables' CRC-32 and checks (cd_check_impl.h) */
#include "cd_check_impl.h"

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

/* the excitation: boost, gas map, cylinder torques (cd_excite_impl.h) */
#include "cd_excite_impl.h"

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

/* the damper and its heat: film, torque, heat balance, SMA
 * (cd_damper_impl.h) */
#include "cd_damper_impl.h"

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

/* ---- the outputs (cd_outputs_impl.h) -------------------------------- */

#include "cd_outputs_impl.h"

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
