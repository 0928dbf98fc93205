/* sweep_shared.h - internal to tools/physics/sweep*.c: the sweep's state and
 * what the per-speed analysis (sweep.c) and the synthesis of the peaks over
 * the cycle (sweep_peak.c, sweep_fft.c) and the solves (sweep_solve.c)
 * share.  The interface is sweep.h. */
#ifndef CD_SWEEP_SHARED_H
#define CD_SWEEP_SHARED_H

#include "sweep.h"

#include <string.h>

#define NS SWEEP_N_SYNTH

/* re + i im, stored as the two doubles a complex is (C99 6.2.5): no
 * complex product by I, which rounds its zero parts through the infinities'
 * recovery of Annex G */
static inline double complex sweep_cplx(double re, double im)
{
    double complex z;
    double p[2];
    p[0] = re;
    p[1] = im;
    memcpy(&z, p, sizeof z);
    return z;
}

/* A series of half orders in real and imaginary parts (so that the loops
 * over the orders run two orders to a pair of lanes: the compilers' SLP
 * vector code), with SWEEP_PAD zeros after its last order (its loops then
 * end on whole groups of four). */
typedef struct {
    double re[CD_RESP_MAX_ORDERS + SWEEP_PAD], im[CD_RESP_MAX_ORDERS + SWEEP_PAD];
} sweep_series;

/* z from n phasors (and the zeros after them) */
void sweep_series_set(sweep_series *z, const double complex *c, int n);
/* the zeros after the n orders of z */
void sweep_series_pad(sweep_series *z, int n);

/* The elimination's scratch: A and the two right-hand sides in real and
 * imaginary parts (the complex arithmetic written out: the operands are
 * finite, so no C99 Annex G recovery of infinities, no __muldc3). */
typedef struct {
    double re[CD_MAX_MASS * CD_MAX_MASS], im[CD_MAX_MASS * CD_MAX_MASS];
    double b1r[CD_MAX_MASS], b1i[CD_MAX_MASS], b2r[CD_MAX_MASS], b2i[CD_MAX_MASS];
    int hi[CD_MAX_MASS]; /* the last column row i can hold (its fill) */
} solve_scratch;

struct sweep_s {
    const cd_engine *e;
    sweep_opts o;
    cd_model shaft;          /* the ring removed (CD_RING_NONE) */
    int h;                   /* housing DOF in shaft, -1 without a damper */
    /* the shaft's matrices with its DOFs in the order perm (sweep.c: banded) */
    int perm[CD_MAX_MASS], iperm[CD_MAX_MASS];
    double kp[CD_MAX_MASS * CD_MAX_MASS], cp[CD_MAX_MASS * CD_MAX_MASS], jp[CD_MAX_MASS];
    int lo[CD_MAX_MASS], hi0[CD_MAX_MASS]; /* first and last column of row i's entries */
    int band_lo, band_up;                  /* the widest reach below and above the diagonal */
    /* the shaft as a tree (sweep_solve.c: sweep_solve_tree): its DOFs in
     * an elimination order, leaves first, each with its parent (-1: a
     * root), the diagonal of K, C, J and the entries of K and C to the
     * parent; tree = 0 when the shaft's graph has a loop or K, C are not
     * symmetric (then only the banded elimination) */
    int tree;
    int t_dof[CD_MAX_MASS], t_par[CD_MAX_MASS]; /* t_par: a place in t_dof */
    double t_kd[CD_MAX_MASS], t_cd[CD_MAX_MASS], t_jd[CD_MAX_MASS];
    double t_ko[CD_MAX_MASS], t_co[CD_MAX_MASS];
    int ring;                /* ring mass, -1 without a damper */
    double j_ring_kgm2, c_ring_abs_nms_per_rad;
    double a_pas, b_k, shear_cold_m3;
    int nose, fly;
    double jt_kgm2;          /* sum of the shaft's J (the mean angle's weight) */
    cd_response *r;
    sweep_fft fft;
    double speed_rpm;        /* of x, y */
    double complex x[CD_RESP_MAX_ORDERS][CD_MAX_MASS]; /* A^-1 U */
    double complex y[CD_RESP_MAX_ORDERS][CD_MAX_MASS]; /* A^-1 e_h */
    /* scratch of one speed (sweep_point, sweep_peaks): the samples and the
     * series of every mass angle and the mean */
    double v[CD_MAX_MASS + 1][NS];
    sweep_series sig[CD_MAX_MASS + 1]; /* the angles' series, the mean's last */
    sweep_series tw;                     /* one twist's */
    solve_scratch scratch;   /* of solve2 (sweep.c) */
    double warm_temp_degc;
    int have_warm;
    /* the film's power P(c) = c sum_k pn[k] / (pa[k] + c (pb[k] + c pc[k]))
     * of a Newtonian link at the speed of x, y (sweep.c: power_form) */
    double pn[CD_RESP_MAX_ORDERS], pa[CD_RESP_MAX_ORDERS], pb[CD_RESP_MAX_ORDERS];
    double pc[CD_RESP_MAX_ORDERS];
    double p_speed_rpm;      /* of pn..pc; -1: none */
};

/* The load at rpm (the option's, else the schedule's), and x = A^-1 U,
 * y = A^-1 e_h for every order at rpm (sweep_solve.c). */
double sweep_load_at(const sweep *s, double rpm);
int sweep_solve_speed(sweep *s, double rpm, cd_err *err);

/* The DOFs of s->shaft ordered for a narrow band (s->perm, s->iperm), the
 * permuted matrices and each row's first and last entry, the band's
 * reach (sweep_solve.c). */
void sweep_shaft_pattern(sweep *s);
/* Solve A X = B, A = K - w^2 J + i w C of the shaft (permuted), for the two
 * right-hand sides in a (overwritten by X): -1 when singular
 * (sweep_solve.c). */
int sweep_solve2(const sweep *s, double w, solve_scratch *a);
/* The orders at w[0..nl) (nl = sweep_tree_lanes(s): as many as the lanes
 * of one register, 4 with AVX, else 2 or 1), one per lane, for both
 * right-hand sides, U (the torque phasors u[l] at the shaft's DOFs, and
 * amp_nm at DOF tq, -1 none) and e_h, by the elimination along the tree
 * without pivoting, into x[l], y[l] (the shaft's DOFs).  Returns a bit per
 * lane (1 << l) whose elimination met a multiplier above SWEEP_TREE_LMAX
 * (or not finite): that order is to be solved again with pivoting
 * (sweep_solve2); its results here are not to be used. */
#define SWEEP_TREE_LMAX 1e3
#define SWEEP_TREE_MAX_LANES 4
int sweep_tree_lanes(const sweep *s);
int sweep_solve_tree(const sweep *s, const double *w, const double complex *const *u, int tq,
                     double amp_nm, double complex *const *x, double complex *const *y);

/* The real signals of the series za and zb (NULL: 0) sampled at the
 * SWEEP_N_SYNTH angles 4 pi n / N by one inverse FFT, into re and im in
 * the transform's order (place p holds sample f->pos[p]); sweep_fft.c. */
void sweep_synth2(const sweep_fft *f, const sweep_series *za, const sweep_series *zb,
                  int n_orders, double *re, double *im);

/* The loops over every order or sample of the peaks' search, the same bits
 * in every lane width (sweep_kernels.c): */
#define SWEEP_BLOCK 16 /* samples per block of the scan */
/* the sums of |z|, q^2 |z|, q^3 |z|, q^5 |z| (|z| as |Re| + |Im|) over the
 * orders of z: bounds of the series' |v| and derivatives */
typedef struct {
    double a0, a2, a3, a5;
} sweep_norms;
sweep_norms sweep_k_norms(const sweep_fft *f, const sweep_series *z, int n_orders);
/* the five sums of sweep_peak.c's series_at, at the powers
 * p[j] = e^{i (j + 1) th / 2}: each summed apart over the orders of each
 * place k mod 4, then (0 + 1) + (2 + 3) */
void sweep_k_series_sums(const sweep_fft *f, const sweep_series *z, int n_orders, double p[4][2],
                         double out[5]);
/* the largest and smallest sample of each block of SWEEP_BLOCK, and the
 * first places of the largest and of the smallest sample */
void sweep_k_extremes(const sweep_fft *f, const double *x, double *bmax, double *bmin, int *imax,
                      int *imin);
/* out = a - b, NS samples; and n values (n a multiple of 4) */
void sweep_k_diff(const sweep_fft *f, const double *a, const double *b, double *out);
void sweep_k_sub(const sweep_fft *f, const double *a, const double *b, double *out, int n);
/* bit i: sign * xb[i] > thr, i < SWEEP_BLOCK (NS / SWEEP_BLOCK = SWEEP_BLOCK:
 * the samples of a block, or the blocks' extremes) */
unsigned sweep_k_above(const sweep_fft *f, const double *xb, double sign, double thr);

/* The damper film's dissipation (W) at link coefficient c (a Newtonian
 * film) at the speed last solved: by the rational form in c (sweep.c:
 * power_form), or with direct non-zero by the ring's update order by order
 * (the thermal loop's with a Maxwell oil). */
double sweep_film_power(sweep *s, double c_nms_per_rad, int direct);

/* The peaks of one case (cs: 0 the first, 1 the case without the ring) from
 * the series of its masses with a phasor, s->sig[0..nl) (slot[mass]: the
 * place of its series, -1 none; list[j]: the mass of place j) into res:
 * angles, twists, section torques and stresses, the crank twist, the
 * nose's and the stresses' orders. */
void sweep_peaks(sweep *s, const int *slot, const int *list, int nl, int cs, sweep_result *res);

#endif
