/* cd_excite_impl.h - the excitation stage of cd_step: part of
 * crankdamp.c, included by it once (static functions only; the core stays
 * one translation unit, so cd_step inlines them as before).  It needs
 * crankdamp.c's helpers before it (CD_Q, blend, angle_weights, the
 * clamped_inputs type).
 *
 *  boost_fraction     the full-load manifold fraction over speed;
 *  gas_point, gas_means
 *                     the gas map at a point and its means over the cycle;
 *  blend_product, cylinder_torques, cylinders_plain, cylinders_cross
 *                     the torques of the cylinders at the step's middle
 *                     (gas, reciprocating inertia, friction);
 *  excitation         the stage: the modal inputs u of the step.
 */
#ifndef CD_EXCITE_IMPL_H
#define CD_EXCITE_IMPL_H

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

#endif
