/* ssm.c - see ssm.h for the method. */
#include "ssm.h"

#include "eigen.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* LAPACK (Debian liblapack): nonsymmetric eigenproblem and LU solve. */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a,
                   const int *lda, double *wr, double *wi, double *vl,
                   const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);
extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda,
                   int *ipiv, double *b, const int *ldb, int *info);

#define NZ CD_SSM_MAX_Z

typedef struct {
    double re, im;   /* eigenvalue (im > 0 for the pair's first) */
    int col;         /* first column in the eigenvector matrix */
    int size;        /* 1 or 2 */
} eig_block;

static int cmp_block(const void *pa, const void *pb)
{
    const eig_block *a = pa;
    const eig_block *b = pb;
    double ma = hypot(a->re, a->im);
    double mb = hypot(b->re, b->im);
    /* complex pairs first (the core runs them in one loop), then real */
    if (a->size != b->size) {
        return b->size - a->size;
    }
    if (ma < mb) {
        return -1;
    }
    if (ma > mb) {
        return 1;
    }
    return (a->col > b->col) - (a->col < b->col);
}

/* Input hold integral of a block: I = int_0^dt exp(M s) ds (2x2, row-major),
 * M = [re im; -im re] (size 2) or [re] (size 1). */
static void hold_integral(int size, double re, double im, double dt, double *out)
{
    if (size == 1) {
        double x = re * dt;
        /* (e^x - 1) / re, with the series near 0 to keep full precision */
        out[0] = fabs(x) < 1e-5 ? dt * (1.0 + x / 2.0 + x * x / 6.0)
                                : expm1(x) / re;
        return;
    }
    {
        /* M^-1 (exp(M dt) - I), M^-1 = [re -im; im re] / (re^2 + im^2) */
        double e = exp(re * dt);
        double p = e * cos(im * dt) - 1.0;
        double q = e * sin(im * dt);
        double d = re * re + im * im;
        /* exp(M dt) - I = [p q; -q p] */
        out[0] = (re * p + im * q) / d;
        out[1] = (re * q - im * p) / d;
        out[2] = (im * p - re * q) / d;
        out[3] = (im * q + re * p) / d;
    }
}

/* The working arrays of one ssm_build (column-major where LAPACK reads
 * them), n DOFs, nz = 2 n - 1 states. */
typedef struct {
    int n, nz, n_in;
    double *gam;          /* n x n modal damping Phi^T C Phi */
    double *az, *bz;      /* nz x nz state matrix, nz x n_in input */
    double *cthz, *comz;  /* n x nz: angles and speeds from the state */
    double *vr, *wr, *wi; /* right eigenvectors, eigenvalues */
    double *tm;           /* real block basis T, then its LU factors */
    double *caw, *csw;    /* n x nz: C_z T */
    double *bw, *bt;      /* T^-1 B_z (row-major), its column-major solve */
    double *work;
    int lwork;
    int *ipiv;
    eig_block *blocks;
    int n_blocks;
} ssm_work;

static void work_free(ssm_work *w)
{
    free(w->gam);
    free(w->az);
    free(w->bz);
    free(w->cthz);
    free(w->comz);
    free(w->vr);
    free(w->wr);
    free(w->wi);
    free(w->tm);
    free(w->caw);
    free(w->csw);
    free(w->bw);
    free(w->bt);
    free(w->work);
    free(w->ipiv);
    free(w->blocks);
}

static int work_alloc(ssm_work *w, int n, int n_in)
{
    const int nz = 2 * n - 1;
    memset(w, 0, sizeof *w);
    w->n = n;
    w->nz = nz;
    w->n_in = n_in;
    w->lwork = 8 * nz;
    w->gam = calloc((size_t)(n * n), sizeof *w->gam);
    w->az = calloc((size_t)(nz * nz), sizeof *w->az);
    w->bz = calloc((size_t)(nz * n_in), sizeof *w->bz);
    w->cthz = calloc((size_t)(n * nz), sizeof *w->cthz);
    w->comz = calloc((size_t)(n * nz), sizeof *w->comz);
    w->vr = calloc((size_t)(nz * nz), sizeof *w->vr);
    w->wr = calloc((size_t)nz, sizeof *w->wr);
    w->wi = calloc((size_t)nz, sizeof *w->wi);
    w->tm = calloc((size_t)(nz * nz), sizeof *w->tm);
    w->caw = calloc((size_t)(n * nz), sizeof *w->caw);
    w->csw = calloc((size_t)(n * nz), sizeof *w->csw);
    w->bw = calloc((size_t)(nz * n_in), sizeof *w->bw);
    w->bt = calloc((size_t)(nz * n_in), sizeof *w->bt);
    w->work = calloc((size_t)w->lwork, sizeof *w->work);
    w->ipiv = calloc((size_t)nz, sizeof *w->ipiv);
    w->blocks = calloc((size_t)nz, sizeof *w->blocks);
    return w->gam && w->az && w->bz && w->cthz && w->comz && w->vr && w->wr && w->wi &&
                   w->tm && w->caw && w->csw && w->bw && w->bt && w->work && w->ipiv &&
                   w->blocks
               ? 0
               : -1;
}

/* Step 2 and the state model: Gamma = Phi^T C Phi (full, not only its
 * diagonal); z = [eta_1 .. eta_{n-1}, v_0 .. v_{n-1}], v = eta', with the
 * rigid-body angle eta_0 dropped; az column-major: az[row + col * nz]. */
static void state_model(const cd_model *m, const cd_ssm *s, const int *input_dof,
                        ssm_work *w)
{
    const int n = w->n, nz = w->nz, n_in = w->n_in;
    int i, j, l, r, row;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            double acc = 0.0;
            for (l = 0; l < n; ++l) {
                for (r = 0; r < n; ++r) {
                    acc += s->phi[l * n + i] * m->c_nms_per_rad[l * n + r] *
                           s->phi[r * n + j];
                }
            }
            w->gam[i * n + j] = acc;
        }
    }
    for (j = 1; j < n; ++j) {
        w->az[(j - 1) + (n - 1 + j) * nz] = 1.0;
    }
    for (j = 0; j < n; ++j) {
        row = n - 1 + j;
        if (j >= 1) {
            w->az[row + (j - 1) * nz] = -s->w2[j];
        }
        for (l = 0; l < n; ++l) {
            w->az[row + (n - 1 + l) * nz] = -w->gam[j * n + l];
        }
        for (i = 0; i < n_in; ++i) {
            w->bz[row * n_in + i] = s->phi[input_dof[i] * n + j];
        }
    }
    for (i = 0; i < n; ++i) {
        for (j = 1; j < n; ++j) {
            w->cthz[i * nz + (j - 1)] = s->phi[i * n + j];
        }
        for (j = 0; j < n; ++j) {
            w->comz[i * nz + (n - 1 + j)] = s->phi[i * n + j];
        }
    }
}

/* Step 4: eigenvalues of the state model as real blocks, pairs first, each
 * group ascending in |lambda|; the real basis T in that order, a block's
 * vectors normalised to unit 2-norm over the pair (the generator
 * rescales). */
static int eigen_blocks(ssm_work *w, cd_err *err)
{
    const int nz = w->nz;
    int i, j, r, b, info, col = 0;
    dgeev_("N", "V", &nz, w->az, &nz, w->wr, w->wi, NULL, &nz, w->vr, &nz, w->work,
           &w->lwork, &info);
    if (info != 0) {
        return cd_err_set(err, "", 0, "", "state-space model: dgeev failed (info %d)", info);
    }
    for (j = 0; j < nz; ++j) {
        eig_block *bl = &w->blocks[w->n_blocks];
        if (w->wi[j] == 0.0) {
            bl->re = w->wr[j];
            bl->im = 0.0;
            bl->col = j;
            bl->size = 1;
            ++w->n_blocks;
        } else if (w->wi[j] > 0.0 && j + 1 < nz) {
            bl->re = w->wr[j];
            bl->im = w->wi[j];
            bl->col = j;
            bl->size = 2;
            ++w->n_blocks;
            ++j; /* the conjugate follows */
        } else {
            return cd_err_set(err, "", 0, "", "state-space model: unpaired complex eigenvalue");
        }
    }
    qsort(w->blocks, (size_t)w->n_blocks, sizeof *w->blocks, cmp_block);
    for (b = 0; b < w->n_blocks; ++b) {
        const eig_block *bl = &w->blocks[b];
        double norm = 0.0;
        for (r = 0; r < bl->size; ++r) {
            for (i = 0; i < nz; ++i) {
                double v = w->vr[i + (bl->col + r) * nz];
                norm += v * v;
            }
        }
        norm = sqrt(norm);
        for (r = 0; r < bl->size; ++r) {
            for (i = 0; i < nz; ++i) {
                w->tm[i + (col + r) * nz] = w->vr[i + (bl->col + r) * nz] / norm;
            }
        }
        col += bl->size;
    }
    return 0;
}

/* The model in the block basis: output maps C_w = C_z T (before T is
 * factored), input B_w = T^-1 B_z (solve T X = B_z). */
static int block_basis(ssm_work *w, cd_err *err)
{
    const int n = w->n, nz = w->nz;
    int n_in = w->n_in;
    int i, j, l, info;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < nz; ++j) {
            double a = 0.0, v = 0.0;
            for (l = 0; l < nz; ++l) {
                a += w->cthz[i * nz + l] * w->tm[l + j * nz];
                v += w->comz[i * nz + l] * w->tm[l + j * nz];
            }
            w->caw[i * nz + j] = a;
            w->csw[i * nz + j] = v;
        }
    }
    for (i = 0; i < nz; ++i) {
        for (j = 0; j < n_in; ++j) {
            w->bt[i + j * nz] = w->bz[i * n_in + j];
        }
    }
    dgesv_(&nz, &n_in, w->tm, &nz, w->ipiv, w->bt, &nz, &info);
    if (info != 0) {
        return cd_err_set(err, "", 0, "",
                          "state-space model: eigenvector basis is singular (defective system)");
    }
    for (i = 0; i < nz; ++i) {
        for (j = 0; j < n_in; ++j) {
            w->bw[i * n_in + j] = w->bt[i + j * nz];
        }
    }
    return 0;
}

/* Step 6 for one block (columns col.. of the block basis): its static
 * response -C M^-1 B joins the direct feed-through. */
static void truncate_block(const ssm_work *w, const eig_block *bl, int col, cd_ssm *s)
{
    const int n = w->n, nz = w->nz, n_in = w->n_in, sz = bl->size;
    double re = bl->re, im = bl->im;
    double f_hz = hypot(re, im) / (2.0 * CD_PI);
    double minv[4];
    double d = re * re + im * im;
    int i, j, r1, r2;
    if (sz == 1) {
        minv[0] = 1.0 / re;
    } else {
        minv[0] = re / d;
        minv[1] = -im / d;
        minv[2] = im / d;
        minv[3] = re / d;
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n_in; ++j) {
            double acc = 0.0, acv = 0.0;
            for (r1 = 0; r1 < sz; ++r1) {
                for (r2 = 0; r2 < sz; ++r2) {
                    double g = minv[r1 * sz + r2] * w->bw[(col + r2) * n_in + j];
                    acc += w->caw[i * nz + col + r1] * g;
                    acv += w->csw[i * nz + col + r1] * g;
                }
            }
            s->da[i * n_in + j] -= acc;
            s->ds[i * n_in + j] -= acv;
        }
    }
    if (s->n_truncated == 0 || f_hz < s->truncated_min_hz) {
        s->truncated_min_hz = f_hz;
    }
    ++s->n_truncated;
}

/* Step 5 for one block (columns col.. of the block basis), retained as
 * states keep_col..: exact discretisation with the input held. */
static void keep_block(const ssm_work *w, const eig_block *bl, int col, int keep_col,
                       cd_ssm *s)
{
    const int n = w->n, nz = w->nz, n_in = w->n_in, sz = bl->size;
    double re = bl->re, im = bl->im, step_s = s->step_s;
    double hold[4];
    int bi = s->n_block;
    double e = exp(re * step_s);
    int i, j, r, r2;
    s->block_size[bi] = sz;
    s->block_re[bi] = re;
    s->block_im[bi] = im;
    s->block_pq[2 * bi] = e * cos(im * step_s);
    s->block_pq[2 * bi + 1] = sz == 2 ? e * sin(im * step_s) : 0.0;
    hold_integral(sz, re, im, step_s, hold);
    for (r = 0; r < sz; ++r) {
        int srow = keep_col + r;
        for (j = 0; j < n_in; ++j) {
            double acc = 0.0;
            for (r2 = 0; r2 < sz; ++r2) {
                acc += hold[r * sz + r2] * w->bw[(col + r2) * n_in + j];
            }
            s->bd[srow * n_in + j] = acc;
            s->bc[srow * n_in + j] = w->bw[(col + r) * n_in + j];
        }
        for (i = 0; i < n; ++i) {
            s->ca[i * CD_SSM_MAX_Z + srow] = w->caw[i * nz + col + r];
            s->cs[i * CD_SSM_MAX_Z + srow] = w->csw[i * nz + col + r];
        }
    }
    ++s->n_block;
}

/* Steps 1 and 3: the undamped modes of a free, connected shaft. */
static int ssm_modes(const cd_model *m, int n_in, const int *input_dof, double step_s,
                     double keep_hz, cd_ssm *s, cd_err *err)
{
    const int n = m->n;
    int i;
    if (n < 2 || n > CD_MAX_MASS || n_in < 1 || n_in > CD_SSM_MAX_IN ||
        !(step_s > 0.0)) {
        return cd_err_set(err, "", 0, "", "state-space model: bad dimensions or step");
    }
    memset(s, 0, sizeof *s);
    s->n_dof = n;
    s->n_in = n_in;
    s->step_s = step_s;
    s->keep_hz = keep_hz;
    for (i = 0; i < n_in; ++i) {
        if (input_dof[i] < 0 || input_dof[i] >= n) {
            return cd_err_set(err, "", 0, "", "state-space model: input DOF out of range");
        }
        s->input_dof[i] = input_dof[i];
    }
    if (eigen_solve(n, m->k_nm_per_rad, m->j_kgm2, s->w2, s->phi) != 0) {
        return cd_err_set(err, "", 0, "", "state-space model: eigen solver failed");
    }
    if (s->w2[0] != 0.0 || s->w2[1] == 0.0) {
        return cd_err_set(err, "", 0, "",
                          "state-space model: the shaft must be free and connected "
                          "(exactly one rigid-body mode)");
    }
    return 0;
}

int ssm_build(const cd_model *m, int n_in, const int *input_dof, double step_s,
              double keep_hz, cd_ssm *s, cd_err *err)
{
    ssm_work w;
    int b, col = 0, keep_col = 0, rc = -1;

    if (ssm_modes(m, n_in, input_dof, step_s, keep_hz, s, err) != 0) {
        return -1;
    }
    if (work_alloc(&w, m->n, n_in) != 0) {
        cd_err_set(err, "", 0, "", "out of memory");
        goto done;
    }
    state_model(m, s, input_dof, &w);
    if (eigen_blocks(&w, err) != 0 || block_basis(&w, err) != 0) {
        goto done;
    }
    /* keep and discretise, or fold into the static correction */
    for (b = 0; b < w.n_blocks; ++b) {
        const eig_block *bl = &w.blocks[b];
        double f_hz = hypot(bl->re, bl->im) / (2.0 * CD_PI);
        if (keep_hz > 0.0 && f_hz > keep_hz) {
            truncate_block(&w, bl, col, s);
        } else {
            keep_block(&w, bl, col, keep_col, s);
            keep_col += bl->size;
        }
        col += bl->size;
    }
    s->n_state = keep_col;
    rc = 0;
done:
    work_free(&w);
    return rc;
}

int ssm_hold_rigid(cd_ssm *s, double rate_per_s)
{
    int b, r = 0, row = -1, bi = -1, j;
    double hold[4];
    for (b = 0; b < s->n_block; ++b) {
        /* the slowest real block: the rigid-body speed (exactly 0 without
         * absolute damping, -sum c_abs / sum J with it) */
        if (s->block_size[b] == 1 && (bi < 0 || fabs(s->block_re[b]) < fabs(s->block_re[bi]))) {
            bi = b;
            row = r;
        }
        r += s->block_size[b];
    }
    if (bi < 0 || !(rate_per_s > 0.0) || s->block_re[bi] <= -rate_per_s) {
        return 0; /* no rigid block, no hold, or damped faster already */
    }
    s->block_re[bi] = -rate_per_s;
    s->block_pq[2 * bi] = exp(-rate_per_s * s->step_s);
    hold_integral(1, -rate_per_s, 0.0, s->step_s, hold);
    for (j = 0; j < s->n_in; ++j) {
        s->bd[row * s->n_in + j] = hold[0] * s->bc[row * s->n_in + j];
    }
    return 1;
}

void ssm_scale_blocks(cd_ssm *s, const double *factor_per_block)
{
    int b, r, i, j, row = 0;
    for (b = 0; b < s->n_block; ++b) {
        double f = factor_per_block[b];
        for (r = 0; r < s->block_size[b]; ++r, ++row) {
            for (j = 0; j < s->n_in; ++j) {
                s->bd[row * s->n_in + j] *= f;
                s->bc[row * s->n_in + j] *= f;
            }
            for (i = 0; i < s->n_dof; ++i) {
                s->ca[i * CD_SSM_MAX_Z + row] /= f;
                s->cs[i * CD_SSM_MAX_Z + row] /= f;
            }
        }
    }
}
