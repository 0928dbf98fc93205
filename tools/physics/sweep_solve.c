/* sweep_solve.c - the shaft's solves of the sweep: the band pattern of
 * its dynamic stiffness and the banded elimination with partial pivoting
 * (see sweep.h; internal: sweep_shared.h) */
#include "sweep_shared.h"
#include "sweep_lanes.h"

#include <math.h>

/* A = K - w^2 J + i w C of the shaft on its band (the columns lo[i]..hi0[i]
 * of row i hold its entries, the rest of the band, room for the fill, is
 * zero). */
static void form_band(const sweep *s, double w, solve_scratch *a)
{
    const int n = s->shaft.n, bl = s->band_lo, bu = s->band_lo + s->band_up;
    int i, j;
    for (i = 0; i < n; ++i) {
        int j1 = i + bu < n ? i + bu : n - 1;
        double *rr = a->re + i * n, *ri = a->im + i * n;
        const double *kr = s->kp + i * n, *cr = s->cp + i * n;
        /* the band, entries and zeros alike (K and C are zero off the
         * shaft's pattern) */
        for (j = i - bl > 0 ? i - bl : 0; j <= j1; ++j) {
            rr[j] = kr[j];
            ri[j] = w * cr[j];
        }
        rr[i] -= w * w * s->jp[i];
        a->hi[i] = s->hi0[i];
    }
}

static void swap_d(double *x, double *y)
{
    double t = *x;
    *x = *y;
    *y = t;
}

/* Rows p and q of A and of the right-hand sides exchanged. */
static void swap_rows(solve_scratch *a, int n, int p, int q)
{
    int last = a->hi[p] > a->hi[q] ? a->hi[p] : a->hi[q], j;
    for (j = p; j <= last; ++j) {
        swap_d(&a->re[p * n + j], &a->re[q * n + j]);
        swap_d(&a->im[p * n + j], &a->im[q * n + j]);
    }
    j = a->hi[p];
    a->hi[p] = a->hi[q];
    a->hi[q] = j;
    swap_d(&a->b1r[p], &a->b1r[q]);
    swap_d(&a->b1i[p], &a->b1i[q]);
    swap_d(&a->b2r[p], &a->b2r[q]);
    swap_d(&a->b2i[p], &a->b2i[q]);
}

/* Solve A X = B for two right-hand sides (a->b1, a->b2, overwritten by X)
 * by Gaussian elimination with partial pivoting, A = K - w^2 J + i w C of
 * the shaft.  Only the entries a lumped shaft has are formed and touched:
 * a->hi[i] follows the fill-in (a chain is tridiagonal, a branch adds one
 * row and column), so the work is that of a banded solve, the arithmetic
 * that of the dense one (the skipped operations are on zeros).  Returns -1
 * when singular. */
int sweep_solve2(const sweep *s, double w, solve_scratch *a)
{
    const int n = s->shaft.n, bl = s->band_lo;
    double *re = a->re, *im = a->im;
    int p, i, j;
    form_band(s, w, a);
    for (p = 0; p < n; ++p) {
        int piv = p, last_row = p + bl < n ? p + bl : n - 1, hp;
        /* the 1-norm of the complex entry: as good a pivot measure, no hypot */
        double best = fabs(re[p * n + p]) + fabs(im[p * n + p]), dr, di, d;
        for (i = p + 1; i <= last_row; ++i) {
            double v = fabs(re[i * n + p]) + fabs(im[i * n + p]);
            if (v > best) {
                best = v;
                piv = i;
            }
        }
        if (!(best > 0.0)) {
            return -1;
        }
        if (piv != p) {
            swap_rows(a, n, p, piv);
        }
        /* the pivot kept as its reciprocal for the back substitution */
        dr = re[p * n + p];
        di = im[p * n + p];
        d = 1.0 / (dr * dr + di * di);
        dr = dr * d;
        di = -(di * d);
        re[p * n + p] = dr;
        im[p * n + p] = di;
        hp = a->hi[p];
        for (i = p + 1; i <= last_row; ++i) {
            double ur = re[i * n + p], ui = im[i * n + p], lr, li;
            if (ur == 0.0 && ui == 0.0) {
                continue;
            }
            lr = ur * dr - ui * di;
            li = ur * di + ui * dr;
            for (j = p + 1; j <= hp; ++j) {
                double xr = re[p * n + j], xi = im[p * n + j];
                re[i * n + j] -= lr * xr - li * xi;
                im[i * n + j] -= lr * xi + li * xr;
            }
            if (hp > a->hi[i]) {
                a->hi[i] = hp;
            }
            a->b1r[i] -= lr * a->b1r[p] - li * a->b1i[p];
            a->b1i[i] -= lr * a->b1i[p] + li * a->b1r[p];
            a->b2r[i] -= lr * a->b2r[p] - li * a->b2i[p];
            a->b2i[i] -= lr * a->b2i[p] + li * a->b2r[p];
        }
    }
    for (i = n - 1; i >= 0; --i) {
        double s1r = a->b1r[i], s1i = a->b1i[i], s2r = a->b2r[i], s2i = a->b2i[i];
        double pr = re[i * n + i], pi = im[i * n + i];
        for (j = i + 1; j <= a->hi[i]; ++j) {
            double xr = re[i * n + j], xi = im[i * n + j];
            s1r -= xr * a->b1r[j] - xi * a->b1i[j];
            s1i -= xr * a->b1i[j] + xi * a->b1r[j];
            s2r -= xr * a->b2r[j] - xi * a->b2i[j];
            s2i -= xr * a->b2i[j] + xi * a->b2r[j];
        }
        a->b1r[i] = s1r * pr - s1i * pi;
        a->b1i[i] = s1r * pi + s1i * pr;
        a->b2r[i] = s2r * pr - s2i * pi;
        a->b2i[i] = s2r * pi + s2i * pr;
    }
    return 0;
}

/* The DOFs in breadth-first order from a far end of the shaft, neighbours
 * of fewer connections first (reverse Cuthill-McKee without the reversal:
 * Cuthill and McKee, Proc. 24th ACM National Conference, 1969; George and
 * Liu, Computer Solution of Large Sparse Positive Definite Systems, 1981,
 * 4.3): a branch then sits next to its gear instead of after the main
 * chain, so the matrix is banded and so is the fill of the elimination. */
static int bfs_order(const sweep *s, int start, int *order)
{
    const cd_model *m = &s->shaft;
    const int n = m->n;
    int seen[CD_MAX_MASS], deg[CD_MAX_MASS], head = 0, tail = 0, i, j;
    for (i = 0; i < n; ++i) {
        seen[i] = 0;
        deg[i] = 0;
        for (j = 0; j < n; ++j) {
            deg[i] += j != i && m->k_nm_per_rad[i * n + j] != 0.0;
        }
    }
    for (;;) {
        if (head == tail) { /* a new component (or the first) */
            int r = start;
            for (i = 0; i < n && seen[r]; ++i) {
                r = i;
            }
            if (seen[r]) {
                break;
            }
            seen[r] = 1;
            order[tail++] = r;
        }
        i = order[head++];
        for (;;) { /* the unseen neighbours of i, fewest connections first */
            int best = -1;
            for (j = 0; j < n; ++j) {
                if (!seen[j] && j != i && (m->k_nm_per_rad[i * n + j] != 0.0 || m->c_nms_per_rad[i * n + j] != 0.0) &&
                    (best < 0 || deg[j] < deg[best])) {
                    best = j;
                }
            }
            if (best < 0) {
                break;
            }
            seen[best] = 1;
            order[tail++] = best;
        }
    }
    return order[n - 1];
}

/* The shaft's elimination tree (s->tree and the t_ fields, see
 * sweep_shared.h): leaves removed one by one, each a child of its one
 * neighbour left (none: a root); a loop leaves no leaf, and then, or with
 * K or C not symmetric, s->tree = 0. */
static void tree_order(sweep *s)
{
    const cd_model *m = &s->shaft;
    const int n = m->n;
    int deg[CD_MAX_MASS], gone[CD_MAX_MASS], place[CD_MAX_MASS], nt, i, j;
#define LINKED(a, b) (m->k_nm_per_rad[(a) * n + (b)] != 0.0 || m->c_nms_per_rad[(a) * n + (b)] != 0.0)
    s->tree = 0;
    for (i = 0; i < n; ++i) {
        deg[i] = 0;
        gone[i] = 0;
        for (j = 0; j < n; ++j) {
            if (m->k_nm_per_rad[i * n + j] != m->k_nm_per_rad[j * n + i] ||
                m->c_nms_per_rad[i * n + j] != m->c_nms_per_rad[j * n + i]) {
                return;
            }
            deg[i] += j != i && LINKED(i, j);
        }
    }
    for (nt = 0; nt < n; ++nt) {
        int leaf = -1;
        for (i = 0; i < n && leaf < 0; ++i) {
            leaf = !gone[i] && deg[i] <= 1 ? i : -1;
        }
        if (leaf < 0) {
            return; /* a loop */
        }
        gone[leaf] = 1;
        place[leaf] = nt;
        s->t_dof[nt] = leaf;
        s->t_par[nt] = -1;
        for (j = 0; j < n; ++j) {
            if (!gone[j] && LINKED(leaf, j)) {
                s->t_par[nt] = j; /* a DOF for now, its place below */
                --deg[j];
            }
        }
    }
#undef LINKED
    for (nt = 0; nt < n; ++nt) {
        const int d = s->t_dof[nt], p = s->t_par[nt];
        s->t_kd[nt] = m->k_nm_per_rad[d * n + d];
        s->t_cd[nt] = m->c_nms_per_rad[d * n + d];
        s->t_jd[nt] = m->j_kgm2[d];
        s->t_ko[nt] = p >= 0 ? m->k_nm_per_rad[d * n + p] : 0.0;
        s->t_co[nt] = p >= 0 ? m->c_nms_per_rad[d * n + p] : 0.0;
    }
    for (nt = 0; nt < n; ++nt) {
        s->t_par[nt] = s->t_par[nt] >= 0 ? place[s->t_par[nt]] : -1;
    }
    s->tree = 1;
}

/* A lane pair from two doubles */
static sweep_lane lane2(double a, double b)
{
    sweep_lane v;
    double t[SWEEP_LANES];
    t[0] = a;
#if SWEEP_LANES == 2
    t[1] = b;
#else
    (void)b;
#endif
    LANE_LOAD(v, t);
    return v;
}

#if SWEEP_LANES == 2
/* Along the tree, both orders in the lanes of each value: forward, each
 * place's pivot d (its children's updates in) kept as its reciprocal r,
 * the multiplier l = a_pj r into the parent's diagonal and right-hand
 * sides; back, x_j = r b_j - l x_p.  Without pivoting: the backward error
 * is that of the factors, |L| |U| <= (1 + LMAX) |A| entrywise when every
 * multiplier is at most LMAX (Higham, Accuracy and Stability of Numerical
 * Algorithms, 2nd ed., 9.3), so an order whose elimination needs a larger
 * one is flagged for the pivoting solve. */
int sweep_solve_tree2(const sweep *s, double w0, double w1, const double complex *u0,
                      const double complex *u1, int tq, double amp_nm, double complex *x0,
                      double complex *y0, double complex *x1, double complex *y1)
{
    const int n = s->shaft.n;
    sweep_lane dr[CD_MAX_MASS], di[CD_MAX_MASS], b1r[CD_MAX_MASS], b1i[CD_MAX_MASS];
    sweep_lane b2r[CD_MAX_MASS], b2i[CD_MAX_MASS], rr[CD_MAX_MASS], ri[CD_MAX_MASS];
    sweep_lane lr[CD_MAX_MASS], li[CD_MAX_MASS], m2[CD_MAX_MASS];
    sweep_lane w = lane2(w0, w1), w2 = w * w, zero = w - w;
    int j, bad = 0;
    for (j = 0; j < n; ++j) {
        const int d = s->t_dof[j];
        double ur0 = creal(u0[d]), ui0 = cimag(u0[d]), ur1 = creal(u1[d]), ui1 = cimag(u1[d]);
        if (d == tq) {
            ur0 += amp_nm;
            ur1 += amp_nm;
        }
        dr[j] = s->t_kd[j] - w2 * s->t_jd[j];
        di[j] = w * s->t_cd[j];
        b1r[j] = lane2(ur0, ur1);
        b1i[j] = lane2(ui0, ui1);
        b2r[j] = zero + (d == s->h ? 1.0 : 0.0);
        b2i[j] = zero;
    }
    for (j = 0; j < n; ++j) {
        const int p = s->t_par[j];
        sweep_lane inv = 1.0 / (dr[j] * dr[j] + di[j] * di[j]), ar, ai;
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
        sweep_lane xr = rr[j] * b1r[j] - ri[j] * b1i[j], xi = rr[j] * b1i[j] + ri[j] * b1r[j];
        sweep_lane yr = rr[j] * b2r[j] - ri[j] * b2i[j], yi = rr[j] * b2i[j] + ri[j] * b2r[j];
        double a[2], b[2], c[2], e[2], f[2];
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
        x0[d] = sweep_cplx(a[0], b[0]);
        y0[d] = sweep_cplx(c[0], e[0]);
        x1[d] = sweep_cplx(a[1], b[1]);
        y1[d] = sweep_cplx(c[1], e[1]);
        /* |l|^2 above LMAX^2, or NAN */
        bad |= !(f[0] <= SWEEP_TREE_LMAX * SWEEP_TREE_LMAX) ? 1 : 0;
        bad |= !(f[1] <= SWEEP_TREE_LMAX * SWEEP_TREE_LMAX) ? 2 : 0;
    }
    return bad;
}
#else
/* Without the vector extension: every order by the pivoting solve. */
int sweep_solve_tree2(const sweep *s, double w0, double w1, const double complex *u0,
                      const double complex *u1, int tq, double amp_nm, double complex *x0,
                      double complex *y0, double complex *x1, double complex *y1)
{
    (void)s; (void)w0; (void)w1; (void)u0; (void)u1; (void)tq; (void)amp_nm;
    (void)x0; (void)y0; (void)x1; (void)y1;
    return 3;
}
#endif

/* The permuted matrices and the columns of each row's entries. */
void sweep_shaft_pattern(sweep *s)
{
    const cd_model *m = &s->shaft;
    const int n = m->n;
    int i, j;
    /* a far end: the last DOF reached from DOF 0, then the order from it */
    bfs_order(s, bfs_order(s, 0, s->perm), s->perm);
    for (i = 0; i < n; ++i) {
        s->iperm[s->perm[i]] = i;
    }
    for (i = 0; i < n; ++i) {
        s->jp[i] = m->j_kgm2[s->perm[i]];
        s->lo[i] = i;
        s->hi0[i] = i;
        for (j = 0; j < n; ++j) {
            s->kp[i * n + j] = m->k_nm_per_rad[s->perm[i] * n + s->perm[j]];
            s->cp[i * n + j] = m->c_nms_per_rad[s->perm[i] * n + s->perm[j]];
            if (s->kp[i * n + j] != 0.0 || s->cp[i * n + j] != 0.0) {
                s->lo[i] = j < s->lo[i] ? j : s->lo[i];
                s->hi0[i] = j > s->hi0[i] ? j : s->hi0[i];
            }
        }
    }
    s->band_lo = 0;
    s->band_up = 0;
    for (i = 0; i < n; ++i) {
        s->band_lo = i - s->lo[i] > s->band_lo ? i - s->lo[i] : s->band_lo;
        s->band_up = s->hi0[i] - i > s->band_up ? s->hi0[i] - i : s->band_up;
    }
    tree_order(s);
}

