/* sweep_solve.c - the shaft's solves of the sweep: the band pattern of
 * its dynamic stiffness and the banded elimination with partial pivoting,
 * the elimination along its tree (sweep_solve_tree.h) and the solves of
 * every order at one speed (see sweep.h; internal: sweep_shared.h) */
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

/* the elimination along the tree in SWEEP_LANES lanes, and in AVX's four
 * where the compiler can target it (the same arithmetic lane by lane) */
#define TREE_LANE sweep_lane
#define TREE_W SWEEP_LANES
#define TREE_FN(name) name##_base
#define TREE_ATTR
#include "sweep_solve_tree.h"
#if SWEEP_AVX
#define TREE_LANE sweep_lane4
#define TREE_W 4
#define TREE_FN(name) name##_avx
#define TREE_ATTR SWEEP_AVX_ATTR
#include "sweep_solve_tree.h"
#endif

int sweep_tree_lanes(const sweep *s)
{
#if SWEEP_AVX
    return s->fft.avx ? 4 : SWEEP_LANES;
#else
    (void)s;
    return SWEEP_LANES;
#endif
}

int sweep_solve_tree(const sweep *s, const double *w, const double complex *const *u, int tq,
                     double amp_nm, double complex *const *x, double complex *const *y)
{
#if SWEEP_AVX
    if (s->fft.avx) {
        return tree_avx(s, w, u, tq, amp_nm, x, y);
    }
#endif
    return tree_base(s, w, u, tq, amp_nm, x, y);
}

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

/* ---- the solves of one speed (sweep.c's) --------------------------------- */

double sweep_load_at(const sweep *s, double rpm)
{
    return s->o.load >= 0.0 ? s->o.load : engine_schedule_load(s->e, rpm);
}

/* x = A^-1 U and y = A^-1 e_h of order k at w by the banded elimination
 * with pivoting (the DOFs permuted). */
static int solve_pivoted(sweep *s, int k, double w, int tq, cd_err *err)
{
    const int n = s->shaft.n;
    solve_scratch *a = &s->scratch;
    double complex *x = s->x[k], *y = s->y[k];
    int i;
    for (i = 0; i < n; ++i) {
        double complex u = s->r->torque_in[k][s->perm[i]];
        a->b1r[i] = creal(u);
        a->b1i[i] = cimag(u);
        a->b2r[i] = s->perm[i] == s->h ? 1.0 : 0.0;
        a->b2i[i] = 0.0;
    }
    if (tq >= 0) {
        a->b1r[s->iperm[tq]] += s->o.torque_amp_nm;
    }
    if (sweep_solve2(s, w, a) != 0) {
        return cd_err_set(err, s->e->path, 0, "", "sweep: dynamic stiffness singular at %g rpm, order %g",
                          s->r->speed_rpm, 0.5 * (double)(k + 1));
    }
    for (i = 0; i < n; ++i) {
        x[s->perm[i]] = a->b1r[i] + I * a->b1i[i];
        y[s->perm[i]] = a->b2r[i] + I * a->b2i[i];
    }
    return 0;
}

/* x = A^-1 U and y = A^-1 e_h for every order at rpm: two orders at a time
 * along the shaft's tree (sweep_solve_tree), an order it flags (and every
 * order of a shaft that is not a tree) by the pivoting elimination. */
int sweep_solve_speed(sweep *s, double rpm, cd_err *err)
{
    const cd_engine *e = s->e;
    const cd_model *m = &s->shaft;
    double omega = rpm * 2.0 * CD_PI / 60.0, load = sweep_load_at(s, rpm);
    int c, k, tq = s->o.torque_mass >= 0 ? m->dof_of_mass[s->o.torque_mass] : -1;
    const int nl = sweep_tree_lanes(s);
    cd_response *r = s->r;

    r->speed_rpm = rpm;
    r->n_orders = s->o.n_orders;
    for (c = 0; c < e->n_cyl; ++c) {
        r->cyl_load[c] = load;
        r->cyl_misfire[c] = (unsigned char)(c + 1 == s->o.misfire);
    }
    if (response_torques(e, m, r, err) != 0) {
        return -1;
    }
    for (k = 0; k < r->n_orders; k += nl) {
        double complex dx[CD_MAX_MASS], dy[CD_MAX_MASS];
        const double complex *u[SWEEP_TREE_MAX_LANES];
        double complex *x[SWEEP_TREE_MAX_LANES], *y[SWEEP_TREE_MAX_LANES];
        double w[SWEEP_TREE_MAX_LANES];
        int bad = (1 << nl) - 1, l;
        for (l = 0; l < nl; ++l) {
            /* past the last order: the last again, its results dropped */
            const int kl = k + l < r->n_orders ? k + l : r->n_orders - 1;
            w[l] = 0.5 * (double)(kl + 1) * omega;
            u[l] = r->torque_in[kl];
            x[l] = k + l < r->n_orders ? s->x[kl] : dx;
            y[l] = k + l < r->n_orders ? s->y[kl] : dy;
        }
        if (s->tree) {
            bad = sweep_solve_tree(s, w, u, tq, s->o.torque_amp_nm, x, y);
        }
        for (l = 0; l < nl && k + l < r->n_orders; ++l) {
            if ((bad & (1 << l)) && solve_pivoted(s, k + l, w[l], tq, err) != 0) {
                return -1;
            }
        }
    }
    s->speed_rpm = rpm;
    return 0;
}
