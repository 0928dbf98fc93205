/* gen_ext.c - the external torque's envelope (see gen_tables.h): the l1
 * norm of the discrete impulse response from the external torque to every
 * quantity the fixed build carries, the shaft coupled to the ring through
 * the film.
 *
 * For a linear, time-invariant discrete system y_k = sum_j h_{k-j} u_j the
 * largest |y| any input with |u| <= U can reach is U sum_k |h_k| (the l1
 * norm of h; the input sign(h_{K-k}) attains it: e.g. M. A. Dahleh and
 * I. J. Diaz-Bobillo, Control of Uncertain Systems: A Linear Programming
 * Approach, 1995, ch. 4).  The system here is the shaft's modal blocks as
 * the core holds them (the rigid-body block with its hold), the ring's
 * speed and the relative angle, the film c (v_h - w_r) closed around them
 * at a frozen coefficient (both ends of the table: the worst of the two),
 * discretised exactly with the input held over the step (the matrix
 * exponential of the augmented system), summed step by step until a bound
 * of the rest from the modes of the discrete system is below EXT_TAIL of
 * the sum, and that bound added: an upper bound of the norm, at most
 * EXT_TAIL above it.
 */
#include "gen_tables.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* LAPACK (Debian liblapack): eigenvectors, LU factors and solve. */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
                   double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
                   double *work, const int *lwork, int *info);
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
extern void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a,
                    const int *lda, const int *ipiv, double *b, const int *ldb, int *info);

#define EXT_NZ (CD_SSM_MAX_Z + 2)           /* modal states, ring speed, relative angle */
#define EXT_NA (EXT_NZ + 1)                 /* augmented with the held input */
#define EXT_ROWS (CD_SSM_MAX_Z + 3 * CD_MAX_MASS + CD_MAX_CONN + 8)
#define EXT_MAX_STEPS 2000000L              /* 100 s at 50 us: the sum's cap */
#define EXT_WINDOW 500L                     /* the tail's bound every so many steps */
#define EXT_TAIL 0.01                       /* a row stops when its tail's bound is below this of its sum */

/* the kinds of output rows, each a shared format of the core */
enum {
    K_STATE = GEN_EXT_STATE, K_ANGLE = GEN_EXT_ANGLE, K_SPEED = GEN_EXT_SPEED,
    K_TORQUE = GEN_EXT_TORQUE, K_STRESS = GEN_EXT_STRESS, K_INPUT = GEN_EXT_INPUT
};

typedef struct {
    int nz;                        /* states of the coupled model */
    double a[EXT_NZ * EXT_NZ];     /* continuous, row-major */
    double b[EXT_NZ];
    int rows;
    double c[EXT_ROWS * EXT_NZ];   /* outputs, row-major */
    double d[EXT_ROWS];
    int kind[EXT_ROWS], index[EXT_ROWS];
} ext_sys;

/* the working arrays of one envelope (allocated: they are large) */
typedef struct {
    ext_sys x;
    double l1[EXT_ROWS];
    double p[EXT_NA * EXT_NA], term[EXT_NA * EXT_NA], t2[EXT_NA * EXT_NA];
    double m[EXT_NA * EXT_NA], e[EXT_NA * EXT_NA];
    double phi[EXT_NZ * EXT_NZ], z[EXT_NZ], zn[EXT_NZ];
    /* the modes of phi (modal_setup) */
    double lu[EXT_NZ * EXT_NZ], vr[EXT_NZ * EXT_NZ], wr[EXT_NZ], wi[EXT_NZ], rho[EXT_NZ];
    double work[8 * EXT_NZ], cv[EXT_ROWS * EXT_NZ], wv[EXT_NZ];
    int pair[EXT_NZ], ipiv[EXT_NZ];
} ext_work;

/* exp(m) of an n x n row-major matrix by scaling and squaring with a
 * Taylor series (the norm scaled below 1/2, 20 terms: truncation below
 * 1e-20 of the norm); out and m may not alias. */
static void expm(ext_work *w, int n, const double *m, double *out)
{
    double *p = w->p, *term = w->term, *t2 = w->t2;
    double norm = 0.0, sc;
    int i, j, l, k, sq = 0;
    for (i = 0; i < n; ++i) {
        double r = 0.0;
        for (j = 0; j < n; ++j) {
            r += fabs(m[i * n + j]);
        }
        norm = fmax(norm, r);
    }
    while (norm > 0.5 && sq < 60) {
        norm *= 0.5;
        ++sq;
    }
    sc = ldexp(1.0, -sq);
    for (i = 0; i < n * n; ++i) {
        p[i] = m[i] * sc;
        term[i] = (i / n == i % n) ? 1.0 : 0.0;
        out[i] = term[i];
    }
    for (k = 1; k <= 20; ++k) {
        for (i = 0; i < n; ++i) {
            for (j = 0; j < n; ++j) {
                double acc = 0.0;
                for (l = 0; l < n; ++l) {
                    acc += term[i * n + l] * p[l * n + j];
                }
                t2[i * n + j] = acc / (double)k;
            }
        }
        for (i = 0; i < n * n; ++i) {
            term[i] = t2[i];
            out[i] += term[i];
        }
    }
    for (; sq > 0; --sq) {
        for (i = 0; i < n; ++i) {
            for (j = 0; j < n; ++j) {
                double acc = 0.0;
                for (l = 0; l < n; ++l) {
                    acc += out[i * n + l] * out[l * n + j];
                }
                t2[i * n + j] = acc;
            }
        }
        memcpy(out, t2, (size_t)(n * n) * sizeof *out);
    }
}

/* An output row: coefficients over the states and the feed-through. */
static double *add_row(ext_sys *x, int kind, int index, double d)
{
    double *r = x->c + x->rows * EXT_NZ;
    memset(r, 0, EXT_NZ * sizeof *r);
    x->d[x->rows] = d;
    x->kind[x->rows] = kind;
    x->index[x->rows] = index;
    ++x->rows;
    return r;
}

/* The ring's rows of x (ns shaft states, then the ring's speed and the
 * relative angle; h the housing's mass, tf the film torque's row and dfe
 * its feed-through at the film coefficient c). */
static void ring_rows(ext_sys *x, int ns, int h, double c, const double *tf, double dfe)
{
    const double *rah = x->c + (ns + 2 * h) * EXT_NZ; /* the housing's angle */
    double *rr = add_row(x, K_SPEED, -1, 0.0);         /* ring speed */
    double *rv = add_row(x, K_SPEED, -2, dfe / c);     /* relative speed */
    double *rf = add_row(x, K_INPUT, -1, dfe);         /* film torque */
    double *rl = add_row(x, K_ANGLE, -2, 0.0);         /* relative angle */
    double *rg = add_row(x, K_ANGLE, -1, x->d[ns + 2 * h]); /* ring angle */
    int j;
    rr[ns] = 1.0;
    rl[ns + 1] = 1.0;
    for (j = 0; j < x->nz; ++j) {
        rv[j] = tf[j] / c;
        rf[j] = tf[j];
        rg[j] = rah[j] - (j == ns + 1 ? 1.0 : 0.0);
    }
}

/* The coupled model at the film coefficient c (0: no ring). */
static void coupled_model(const cd_gen *g, double c, ext_sys *x)
{
    const cd_ssm *s = &g->ssm;
    const int ns = s->n_state, nin = s->n_in, ie = g->n_cyl + 2, ih = g->n_cyl + 1;
    const int h = g->housing_dof, ring = g->has_damper && c > 0.0;
    /* the film T = (c / e) (cs_h x - w_r + ds_he u), e = 1 + c ds_hh */
    const double e = ring ? 1.0 + c * s->ds[h * nin + ih] : 1.0;
    const double kf = ring ? c / e : 0.0, dfe = kf * s->ds[h * nin + ie];
    double tf[EXT_NZ] = {0}; /* the film torque's row */
    int b, r, i, j, row;
    memset(x, 0, sizeof *x);
    x->nz = ns + (ring ? 2 : 0);
    for (b = 0, row = 0; b < s->n_block; ++b) {
        x->a[row * EXT_NZ + row] = s->block_re[b];
        if (s->block_size[b] == 2) {
            x->a[row * EXT_NZ + row + 1] = s->block_im[b];
            x->a[(row + 1) * EXT_NZ + row] = -s->block_im[b];
            x->a[(row + 1) * EXT_NZ + row + 1] = s->block_re[b];
        }
        row += s->block_size[b];
    }
    if (ring) {
        for (j = 0; j < ns; ++j) {
            tf[j] = kf * s->cs[h * CD_SSM_MAX_Z + j];
        }
        tf[ns] = -kf;
    }
    for (r = 0; r < ns; ++r) {
        for (j = 0; j < x->nz; ++j) {
            x->a[r * EXT_NZ + j] -= s->bc[r * nin + ih] * tf[j];
        }
        x->b[r] = s->bc[r * nin + ie] - s->bc[r * nin + ih] * dfe;
    }
    if (ring) {
        for (j = 0; j < x->nz; ++j) {
            x->a[ns * EXT_NZ + j] = tf[j] / g->ring_inertia_kgm2; /* ring speed */
            x->a[(ns + 1) * EXT_NZ + j] = tf[j] / c;                /* relative angle */
        }
        x->b[ns] = dfe / g->ring_inertia_kgm2;
        x->b[ns + 1] = dfe / c;
    }
    for (r = 0; r < ns; ++r) {
        add_row(x, K_STATE, r, 0.0)[r] = 1.0;
    }
    for (i = 0; i < g->model.n; ++i) {
        double *ra = add_row(x, K_ANGLE, i, s->da[i * nin + ie] - s->da[i * nin + ih] * dfe);
        double *rs;
        for (j = 0; j < x->nz; ++j) {
            ra[j] = (j < ns ? s->ca[i * CD_SSM_MAX_Z + j] : 0.0) - s->da[i * nin + ih] * tf[j];
        }
        rs = add_row(x, K_SPEED, i, s->ds[i * nin + ie] - s->ds[i * nin + ih] * dfe);
        for (j = 0; j < x->nz; ++j) {
            rs[j] = (j < ns ? s->cs[i * CD_SSM_MAX_Z + j] : 0.0) - s->ds[i * nin + ih] * tf[j];
        }
    }
    for (i = 0; i < g->n_section; ++i) {
        const double *ra = x->c + (ns + 2 * g->section_a[i]) * EXT_NZ;
        const double *rb = x->c + (ns + 2 * g->section_b[i]) * EXT_NZ;
        const double da = x->d[ns + 2 * g->section_a[i]] - x->d[ns + 2 * g->section_b[i]];
        double *rt = add_row(x, K_TORQUE, i, g->section_k[i] * da);
        double *rp = add_row(x, K_STRESS, i, g->section_k[i] * g->stress_per_torque[i] * da);
        for (j = 0; j < x->nz; ++j) {
            rt[j] = g->section_k[i] * (ra[j] - rb[j]);
            rp[j] = rt[j] * g->stress_per_torque[i];
        }
    }
    if (ring) {
        ring_rows(x, ns, h, c, tf, dfe);
    }
}

/* The held-input discretisation of x: phi (nz x nz, row-major) and gam. */
static void discretise(ext_work *w, double dt, double *phi, double *gam)
{
    const ext_sys *x = &w->x;
    double *m = w->m, *e = w->e;
    const int n = x->nz, na = x->nz + 1;
    int i, j;
    memset(m, 0, sizeof w->m);
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            m[i * na + j] = x->a[i * EXT_NZ + j] * dt;
        }
        m[i * na + n] = x->b[i] * dt;
    }
    expm(w, na, m, e);
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            phi[i * n + j] = e[i * na + j];
        }
        gam[i] = e[i * na + n];
    }
}

/* The tail's bound from the modes of phi: phi = V L V^-1 with L in real
 * blocks (dgeev: a real eigenvalue, or a pair alpha +- i beta as the
 * scaled rotation [alpha beta; -beta alpha] of norm rho).  From the state
 * z every later output of row i is sum over the blocks of (C V)_i,b L_b^j
 * (V^-1 z)_b, so sum_j |y_i| <= sum_b |(C V)_i,b| |(V^-1 z)_b| / (1 - rho_b)
 * (Cauchy-Schwarz per block): a bound, tight for a real mode, within pi/2
 * for a lightly damped pair.  Returns 0 when the modes are known. */
static int modal_setup(ext_work *w)
{
    const ext_sys *x = &w->x;
    const int n = x->nz;
    int lwork = 8 * EXT_NZ, info, i, j, l;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            w->lu[i + j * n] = w->phi[i * n + j];
        }
    }
    dgeev_("N", "V", &n, w->lu, &n, w->wr, w->wi, NULL, &n, w->vr, &n, w->work, &lwork, &info);
    if (info != 0) {
        return -1;
    }
    for (j = 0; j < n; ++j) {
        w->rho[j] = hypot(w->wr[j], w->wi[j]);
        w->pair[j] = w->wi[j] > 0.0 && j + 1 < n ? 1 : (w->wi[j] < 0.0 ? -1 : 0);
    }
    for (i = 0; i < x->rows; ++i) {
        for (j = 0; j < n; ++j) {
            double acc = 0.0;
            for (l = 0; l < n; ++l) {
                acc += x->c[i * EXT_NZ + l] * w->vr[l + j * n];
            }
            w->cv[i * EXT_NZ + j] = acc;
        }
    }
    memcpy(w->lu, w->vr, (size_t)(n * n) * sizeof *w->lu);
    dgetrf_(&n, &n, w->lu, &n, w->ipiv, &info);
    return info == 0 ? 0 : -1;
}

/* V^-1 z into w->wv. */
static void modal_coords(ext_work *w, const double *z)
{
    const int n = w->x.nz, one = 1;
    int info;
    memcpy(w->wv, z, (size_t)n * sizeof *z);
    dgetrs_("N", &n, &one, w->lu, &n, w->ipiv, w->wv, &n, &info);
}

/* The bound of sum_j |y_i| from the state whose modal coordinates are in
 * w->wv (INFINITY: a mode without decay that the row sees beyond the
 * rounding of its sum so far, sum). */
static double tail_bound(const ext_work *w, int i, double sum)
{
    const int n = w->x.nz;
    double t = 0.0, still = 0.0;
    int j;
    for (j = 0; j < n; ++j) {
        double cv, wv, term;
        if (w->pair[j] < 0) {
            continue; /* the pair's second column: with its first */
        }
        cv = w->pair[j] ? hypot(w->cv[i * EXT_NZ + j], w->cv[i * EXT_NZ + j + 1]) : fabs(w->cv[i * EXT_NZ + j]);
        wv = w->pair[j] ? hypot(w->wv[j], w->wv[j + 1]) : fabs(w->wv[j]);
        term = cv * wv;
        if (w->rho[j] < 1.0) {
            t += term / (1.0 - w->rho[j]);
        } else {
            still += term;
        }
    }
    /* a mode without decay at the rounding level of the row's sum so far
     * is one the input does not excite: the integrator of the damper's
     * relative angle (its share is the integral of the film torque, the
     * ring's final momentum, 0); even summed over EXT_MAX_STEPS it stays
     * below 1e-6 of the sum */
    return still > 1e-12 * sum ? INFINITY : t;
}

/* sum_k |h_k| of every output row of x into l1 (k = 0: the step of the
 * impulse, outputs at its end as the core reads them): summed exactly
 * until the modal bound of the rest (tail_bound) is below EXT_TAIL of the
 * sum, which it then adds, so that l1 is an upper bound at most EXT_TAIL
 * above the norm.  Returns 0, or -1 for a row that sees a mode without
 * decay (the l1 norm is infinite) or no bound within EXT_MAX_STEPS. */
static int impulse_l1(ext_work *w, double dt)
{
    const ext_sys *x = &w->x;
    double *phi = w->phi, *z = w->z, *zn = w->zn, *l1 = w->l1;
    const int n = x->nz;
    int active[EXT_ROWS], n_active = x->rows;
    long k;
    int i, j;
    discretise(w, dt, phi, z);
    if (modal_setup(w) != 0) {
        return -1;
    }
    for (i = 0; i < x->rows; ++i) {
        l1[i] = 0.0;
        active[i] = 1;
    }
    for (k = 0; k < EXT_MAX_STEPS && n_active > 0; ++k) {
        for (i = 0; i < x->rows; ++i) {
            double y = k == 0 ? x->d[i] : 0.0;
            const double *cr = x->c + i * EXT_NZ;
            if (!active[i]) {
                continue;
            }
            if (x->kind[i] == K_STATE) {
                y = z[x->index[i]];
            } else {
                for (j = 0; j < n; ++j) {
                    y += cr[j] * z[j];
                }
            }
            l1[i] += fabs(y);
        }
        for (i = 0; i < n; ++i) {
            double acc = 0.0;
            for (j = 0; j < n; ++j) {
                acc += phi[i * n + j] * z[j];
            }
            zn[i] = acc;
        }
        memcpy(z, zn, (size_t)n * sizeof *z);
        if ((k + 1) % EXT_WINDOW == 0) {
            modal_coords(w, z);
            for (i = 0; i < x->rows; ++i) {
                double t = active[i] ? tail_bound(w, i, l1[i]) : 0.0;
                if (isinf(t)) {
                    return -1;
                }
                if (active[i] && t <= EXT_TAIL * l1[i]) {
                    l1[i] += t;
                    active[i] = 0;
                    --n_active;
                }
            }
        }
    }
    return n_active == 0 ? 0 : -1;
}

int gen_ext_envelope(cd_gen *g, const double *link_c, int n_c, cd_err *err)
{
    ext_work *w = calloc(1, sizeof *w);
    int ic, i;
    if (w == NULL) {
        return cd_err_set(err, "", 0, "", "out of memory");
    }
    memset(g->ext_l1_state, 0, sizeof g->ext_l1_state);
    memset(g->ext_l1, 0, sizeof g->ext_l1);
    g->ext_l1_power = 0.0;
    g->ext_l1_finite = 1;
    for (ic = 0; ic < n_c; ++ic) {
        double c = g->has_damper ? link_c[ic] : 0.0, rel = 0.0;
        coupled_model(g, c, &w->x);
        if (impulse_l1(w, g->ssm.step_s) != 0) {
            /* no bound: the formats keep the steady sizing */
            g->ext_l1_finite = 0;
            memset(g->ext_l1_state, 0, sizeof g->ext_l1_state);
            memset(g->ext_l1, 0, sizeof g->ext_l1);
            g->ext_l1_power = 0.0;
            break;
        }
        for (i = 0; i < w->x.rows; ++i) {
            const int kd = w->x.kind[i], ix = w->x.index[i];
            if (kd == K_STATE) {
                g->ext_l1_state[ix] = fmax(g->ext_l1_state[ix], w->l1[i]);
            } else {
                g->ext_l1[kd] = fmax(g->ext_l1[kd], w->l1[i]);
            }
            rel = kd == K_SPEED && ix == -2 ? w->l1[i] : rel;
        }
        /* the film's power c y^2 from the ext torque alone: (sqrt(c) l1_y)^2 */
        g->ext_l1_power = fmax(g->ext_l1_power, sqrt(c) * rel);
    }
    free(w);
    return 0;
}

void gen_hold_rigid(const cd_engine *e, const cd_gen_options *opt, cd_gen *g)
{
    double f_low_hz = sqrt(g->ssm.w2[1]) / (2.0 * CD_PI); /* the first elastic mode */
    if (e->n_cyl > 0) {
        f_low_hz = fmin(f_low_hz, 0.5 * e->speed_min_rpm / 60.0); /* order 0.5 */
    }
    if (opt->ext_amp_nm > 0.0 && opt->ext_freq_hz > 0.0) {
        f_low_hz = fmin(f_low_hz, opt->ext_freq_hz); /* a shaker */
    }
    g->hold_rate_per_s = 2.0 * CD_PI * f_low_hz / CD_GEN_HOLD_RATIO;
    g->hold_applied = ssm_hold_rigid(&g->ssm, g->hold_rate_per_s);
}

double gen_ext_capacity(const cd_gen *g, double heat_paths_w)
{
    const double fs = 2147483647.0;
    const double full[GEN_EXT_N] = {0.0, ldexp(fs, -g->q_angle), ldexp(fs, -g->q_speed),
                                    ldexp(fs, -g->q_torque), ldexp(fs, -g->q_stress),
                                    ldexp(fs, -g->q_input)};
    const double worst[GEN_EXT_N] = {0.0, g->worst_angle_rad, g->worst_speed_rad_per_s,
                                     g->worst_torque_nm, g->worst_stress_pa, g->worst_input_nm};
    /* the heat balance's sum holds the film's power and both heat paths */
    const double film_w = ldexp(fs, -g->q_power) - heat_paths_w;
    double cap = full[GEN_EXT_INPUT]; /* the torque itself is held in q_input */
    int k;
    for (k = GEN_EXT_ANGLE; k < GEN_EXT_N; ++k) {
        if (g->ext_l1[k] > 0.0) {
            cap = fmin(cap, fmax(full[k] - worst[k], 0.0) / g->ext_l1[k]);
        }
    }
    if (g->ext_l1_power > 0.0) {
        cap = fmin(cap, fmax(sqrt(fmax(film_w, 0.0)) - sqrt(g->worst_power_w), 0.0) / g->ext_l1_power);
    }
    return cap;
}

double gen_heat_paths_w(const cd_gen *g)
{
    double ha = 0.0;
    int i;
    for (i = 0; i < CD_GEN_N_CONV; ++i) {
        ha = fmax(ha, fabs(g->conv_w_per_k[i]));
    }
    return (ha + g->engine_conductance_w_per_k) * (g->temp_max_degc - g->temp_min_degc);
}

double gen_ext_need(const cd_gen *g, double worst, int k)
{
    return fmin(worst + g->ext_l1[k] * g->ext_torque_max_nm,
                fmax(ldexp(CD_GEN_MARGIN * worst, CD_GEN_EXT_BITS), worst + g->ext_l1[k] * g->ext_shaker_nm));
}
