/* ssm.h - the shaft as a real modal state-space model, discretised exactly.
 *
 * From J th'' + C th' + K th = B u (cd_model, ring excluded or locked):
 *  1. undamped modes K phi = w^2 J phi (eigen.h); th = Phi eta;
 *  2. eta'' + Gamma eta' + W^2 eta = Phi^T B u with the full modal damping
 *     Gamma = Phi^T C Phi (no proportional-damping assumption);
 *  3. the rigid-body angle eta_0 is dropped: it is the J-weighted mean
 *     rotation angle, which the core does not model (the ECU measures the
 *     mean rotation).  Angles are therefore relative to the J-weighted
 *     mean: th_i - sum_j J_j th_j / sum_j J_j.  The rigid-body *speed*
 *     eta_0' stays (absolute damping acts on it);
 *  4. the 2n-1 state model is eigen-decomposed (LAPACK dgeev) and written
 *     in real blocks: a complex pair sigma +- i omega with eigenvector
 *     a + i b gives, in the basis [a b], the block [sigma omega; -omega
 *     sigma]; a real eigenvalue a 1x1 block;
 *  5. each block is discretised exactly with the input held over the step
 *     (zero-order hold): p + i q = exp((sigma + i omega) dt), and the hold
 *     integral M^-1 (exp(M dt) - I) for the input;
 *  6. blocks whose undamped frequency |lambda| / 2 pi exceeds keep_hz are
 *     truncated; their static response (-C M^-1 B of each truncated block)
 *     is kept as a direct feed-through on the angles and speeds (residual
 *     flexibility), so that the static response stays exact.
 *
 * Every step of this is exact for the linear system; the only
 * approximation is the truncation in 6, which the generator reports.
 */
#ifndef CD_SSM_H
#define CD_SSM_H

#include "model.h"

#define CD_SSM_MAX_Z (2 * CD_MAX_MASS - 1)
#define CD_SSM_MAX_IN CD_MAX_MASS

typedef struct {
    int n_dof;                  /* physical DOFs */
    int n_in;                   /* inputs (torques at DOFs) */
    int input_dof[CD_SSM_MAX_IN];
    double step_s;
    double keep_hz;

    /* undamped modes, for reference */
    double w2[CD_MAX_MASS];
    double phi[CD_MAX_MASS * CD_MAX_MASS];

    /* retained blocks: the 2x2 (complex pairs) first, then the 1x1 (real
     * eigenvalues), each group ascending in |lambda| */
    int n_state;
    int n_block;
    int block_size[CD_SSM_MAX_Z];
    double block_re[CD_SSM_MAX_Z];   /* sigma (1/s) */
    double block_im[CD_SSM_MAX_Z];   /* omega (rad/s), 0 for 1x1 */
    double block_pq[CD_SSM_MAX_Z * 2];
    double bd[CD_SSM_MAX_Z * CD_SSM_MAX_IN];      /* n_state x n_in */
    double ca[CD_MAX_MASS * CD_SSM_MAX_Z];        /* n_dof x n_state */
    double da[CD_MAX_MASS * CD_SSM_MAX_IN];       /* n_dof x n_in */
    double cs[CD_MAX_MASS * CD_SSM_MAX_Z];        /* n_dof x n_state */
    double ds[CD_MAX_MASS * CD_SSM_MAX_IN];       /* n_dof x n_in */
    /* continuous-time blocks: B of each retained state (before the hold) */
    double bc[CD_SSM_MAX_Z * CD_SSM_MAX_IN];

    int n_truncated;                 /* blocks dropped */
    double truncated_min_hz;         /* lowest frequency dropped, 0 none */
} cd_ssm;

/* Build from a model (J, K, C), the DOFs that receive input torques, the
 * step and the truncation frequency (keep_hz <= 0 keeps every block).
 * The model must be connected and free (exactly one rigid-body mode).
 * s must be zeroed (calloc: it is large). */
int ssm_build(const cd_model *m, int n_in, const int *input_dof, double step_s,
              double keep_hz, cd_ssm *s, cd_err *err);

/* The modal hold (before ssm_scale_blocks): the rigid-body block (the
 * slowest real one) relaxes at least at rate_per_s (1/s): its eigenvalue
 * min(sigma, -rate), its pole and hold integral recomputed; bc, ca, cs
 * unchanged.  The rigid-body speed is the shaft's mean speed less the
 * speed the ECU measures; the hold makes a deviation slower than the
 * corner rate / 2 pi part of the measured speed (tools/FORMAT.md, the
 * external torque).  Returns 1 when it changed the block, else 0. */
int ssm_hold_rigid(cd_ssm *s, double rate_per_s);

/* Scale the basis of each block by a positive factor (state -> factor *
 * state): keeps the block form, rescales bd, bc, ca, cs.  Used to give
 * every state a similar range for one fixed-point format. */
void ssm_scale_blocks(cd_ssm *s, const double *factor_per_block);

/* The discrete model is x <- A x + Bd u (A the blocks' p, q), angles
 * ca x + da u and speeds cs x + ds u; the core runs it (core/crankdamp.c),
 * tests/test_ssm.c steps it in double against the exact reference. */

#endif
