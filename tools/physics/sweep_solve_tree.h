/* sweep_solve_tree.h - internal to tools/physics/sweep_solve.c, included
 * once per lane type: the elimination along the shaft's tree
 * (sweep_solve_tree, sweep_shared.h) with TREE_LANE (TREE_W doubles,
 * sweep_lanes.h), one order per lane, the function TREE_FN(tree) compiled
 * with TREE_ATTR.  Each lane's arithmetic is the same whatever the lanes.
 *
 * Forward, each place's pivot d (its children's updates in) is kept as its
 * reciprocal r, the multiplier l = a_pj r taken into the parent's diagonal
 * and right-hand sides; back, x_j = r b_j - l x_p.  Without pivoting the
 * backward error is that of the factors, |L| |U| <= (1 + LMAX) |A|
 * entrywise when every multiplier is at most LMAX (Higham, Accuracy and
 * Stability of Numerical Algorithms, 2nd ed., 9.3), so an order whose
 * elimination needs a larger one is flagged for the pivoting solve. */
TREE_ATTR static int TREE_FN(tree)(const sweep *s, const double *wl, const double complex *const *u,
                                   int tq, double amp_nm, double complex *const *x,
                                   double complex *const *y)
{
    const int n = s->shaft.n;
    TREE_LANE dr[CD_MAX_MASS], di[CD_MAX_MASS], b1r[CD_MAX_MASS], b1i[CD_MAX_MASS];
    TREE_LANE b2r[CD_MAX_MASS], b2i[CD_MAX_MASS], rr[CD_MAX_MASS], ri[CD_MAX_MASS];
    TREE_LANE lr[CD_MAX_MASS], li[CD_MAX_MASS], m2[CD_MAX_MASS], w, w2, zero;
    int j, l, bad = 0;
    LANE_LOAD(w, wl);
    w2 = w * w;
    zero = w - w;
    for (j = 0; j < n; ++j) {
        const int d = s->t_dof[j];
        double ur[TREE_W], ui[TREE_W];
        for (l = 0; l < TREE_W; ++l) {
            ur[l] = creal(u[l][d]) + (d == tq ? amp_nm : 0.0);
            ui[l] = cimag(u[l][d]);
        }
        dr[j] = s->t_kd[j] - w2 * s->t_jd[j];
        di[j] = w * s->t_cd[j];
        LANE_LOAD(b1r[j], ur);
        LANE_LOAD(b1i[j], ui);
        b2r[j] = zero + (d == s->h ? 1.0 : 0.0);
        b2i[j] = zero;
    }
    for (j = 0; j < n; ++j) {
        const int p = s->t_par[j];
        TREE_LANE inv = 1.0 / (dr[j] * dr[j] + di[j] * di[j]), ar, ai;
        rr[j] = dr[j] * inv;
        ri[j] = -(di[j] * inv);
        if (p < 0) {
            /* a root: only a pivot that is not finite flagged (0 x it) */
            m2[j] = (rr[j] * rr[j] + ri[j] * ri[j]) * 0.0;
            lr[j] = li[j] = zero;
            continue;
        }
        ar = zero + s->t_ko[j];
        ai = w * s->t_co[j];
        lr[j] = ar * rr[j] - ai * ri[j];
        li[j] = ar * ri[j] + ai * rr[j];
        m2[j] = lr[j] * lr[j] + li[j] * li[j];
        dr[p] = dr[p] - (lr[j] * ar - li[j] * ai);
        di[p] = di[p] - (lr[j] * ai + li[j] * ar);
        b1r[p] = b1r[p] - (lr[j] * b1r[j] - li[j] * b1i[j]);
        b1i[p] = b1i[p] - (lr[j] * b1i[j] + li[j] * b1r[j]);
        b2r[p] = b2r[p] - (lr[j] * b2r[j] - li[j] * b2i[j]);
        b2i[p] = b2i[p] - (lr[j] * b2i[j] + li[j] * b2r[j]);
    }
    for (j = n - 1; j >= 0; --j) {
        const int p = s->t_par[j], d = s->t_dof[j];
        TREE_LANE xr = rr[j] * b1r[j] - ri[j] * b1i[j], xi = rr[j] * b1i[j] + ri[j] * b1r[j];
        TREE_LANE yr = rr[j] * b2r[j] - ri[j] * b2i[j], yi = rr[j] * b2i[j] + ri[j] * b2r[j];
        double a[TREE_W], b[TREE_W], c[TREE_W], e[TREE_W], f[TREE_W];
        if (p >= 0) {
            xr = xr - (lr[j] * b1r[p] - li[j] * b1i[p]);
            xi = xi - (lr[j] * b1i[p] + li[j] * b1r[p]);
            yr = yr - (lr[j] * b2r[p] - li[j] * b2i[p]);
            yi = yi - (lr[j] * b2i[p] + li[j] * b2r[p]);
        }
        /* the solution replaces the right-hand side, for the children */
        b1r[j] = xr;
        b1i[j] = xi;
        b2r[j] = yr;
        b2i[j] = yi;
        LANE_STORE(a, xr);
        LANE_STORE(b, xi);
        LANE_STORE(c, yr);
        LANE_STORE(e, yi);
        LANE_STORE(f, m2[j]);
        for (l = 0; l < TREE_W; ++l) {
            x[l][d] = sweep_cplx(a[l], b[l]);
            y[l][d] = sweep_cplx(c[l], e[l]);
            /* |l|^2 above LMAX^2, or NAN */
            bad |= !(f[l] <= SWEEP_TREE_LMAX * SWEEP_TREE_LMAX) ? 1 << l : 0;
        }
    }
    return bad;
}
#undef TREE_LANE
#undef TREE_W
#undef TREE_FN
#undef TREE_ATTR
