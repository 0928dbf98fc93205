/* sweep.h - the steady forced response over speed, fast enough for 1 rpm
 * steps, with the damper's thermal-viscous fixed point.
 *
 * The shaft without the damper ring is solved once per speed and order,
 * (K - w^2 J + i w C) X = [U, e_h] (U the torque phasors, e_h the damper
 * housing's unit vector).  The ring, held by its link of complex stiffness
 * l only (the viscous film: l = i w c, sweep.c link_stiffness), has
 * theta_r = g theta_h with g = l / (l - w^2 J_r + i w c_abs), so it adds
 * the single diagonal term z = l (1 - g) at the housing: a rank-one
 * update, and by Sherman-Morrison
 *     theta_h = x_h / (1 + z y_h),   theta = x - z theta_h y,
 * so a new oil temperature (a new c) costs O(1) per order in the thermal
 * loop and O(n) per order once at the end.  The peak over the cycle of
 * every signal is sampled by a radix-4 FFT of the order spectrum (two
 * real signals per complex transform) and its extremes refined by Newton
 * on the series (no trigonometry per sample).
 */
#ifndef CD_SWEEP_H
#define CD_SWEEP_H

#include <complex.h>

#include "model.h"
#include "response.h"

#define SWEEP_N_SYNTH 256 /* coarse samples over the 720-deg cycle: 4^4 > 2 x the half orders */
#define SWEEP_MAX_ITER 40 /* thermal fixed point */
#define SWEEP_PAD 4       /* zeros after a series' last order: its loops run in fours */

/* The peak (half of max - min over the cycle) of the real signals
 * v(th) = sum_k Im(z[k] e^{i (k+1)/2 th}), k = 0..n_orders-1: the series
 * sampled exactly at SWEEP_N_SYNTH points over 0..4 pi by one inverse FFT
 * (za and zb, zb may be NULL, in one complex transform), then every sample
 * that may lie next to the extreme refined by safeguarded Newton on v' = 0
 * with the powers e^{i k th / 2} by recurrence (a few points per signal,
 * no trigonometry per sample).  2 n_orders < SWEEP_N_SYNTH. */
typedef struct {
    double tw_re[SWEEP_N_SYNTH], tw_im[SWEEP_N_SYNTH]; /* stage twiddles, see sweep_fft.c */
    int pos[SWEEP_N_SYNTH]; /* the transform leaves sample pos[p] at place p */
    double hc[SWEEP_N_SYNTH], hs[SWEEP_N_SYNTH]; /* cos, sin of half sample n's angle, 2 pi n / N */
    /* q, q^2, q^3 of the half order q = (k + 1) / 2 at k (0 past the last) */
    double q1[CD_RESP_MAX_ORDERS + SWEEP_PAD], q2[CD_RESP_MAX_ORDERS + SWEEP_PAD];
    double q3[CD_RESP_MAX_ORDERS + SWEEP_PAD];
    int avx; /* non-zero: the hottest loops in AVX's four lanes (sweep_lanes.h), the same
              * results; sweep_fft_init sets it where the processor has AVX */
} sweep_fft;
void sweep_fft_init(sweep_fft *f);
void sweep_peak2(const sweep_fft *f, const double complex *za, const double complex *zb,
                 int n_orders, double *amp_a, double *amp_b);
/* The samples the peak is taken from (for the tests): v[i] at th = 4 pi i / N. */
void sweep_samples(const sweep_fft *f, const double complex *z, int n_orders, double *v);

/* Options of one sweep. */
typedef struct {
    double load;        /* < 0: the description's schedule */
    int misfire;        /* cylinder 1..n_cyl that does not fire, 0 none */
    int torque_mass;    /* mass index of the --torque excitation, -1 none */
    double torque_amp_nm; /* that torque: amp sin(q th) at every order q (phase 0) */
    double air_degc, engine_degc; /* room air (the damper's: + [damper] air_heating), crank nose */
    int n_orders;       /* half orders 1..n_orders */
    int no_ring;        /* solve with the ring removed only */
} sweep_opts;

/* The results at one speed; [0] with the ring on its link, [1] with it
 * removed (only [0] without a [damper]). */
typedef struct {
    double speed_rpm, load;
    double angle_amp_rad[2][CD_MAX_MASS];    /* about the uniform rotation; NAN: mass absent */
    double twist_amp_rad[2][CD_MAX_MASS];    /* about the J-weighted mean of the shaft (ring excluded) */
    double torque_amp_nm[2][CD_MAX_CONN];    /* sections (non-viscous connections) */
    double stress_amp_pa[2][CD_MAX_CONN];    /* NAN: no diameter */
    double crank_twist_amp_rad[2];           /* nose minus flywheel, see sweep_crank_ends */
    double max_stress_pa[2];
    double housing_order_amp_rad[CD_RESP_MAX_ORDERS]; /* |theta| of the nose per order, case [0] */
    double order_amp_rad[2][CD_RESP_MAX_ORDERS];    /* the same per case */
    double order_stress_pa[2][CD_RESP_MAX_ORDERS];  /* largest section stress of each order alone */
    double power_w, oil_temp_degc, link_c_nms_per_rad;
    int thermal_iter;
    int temp_clamped;                        /* the balance has no root below CD_VISC_T_MAX_DEGC */
    double link_tau_s;                       /* the oil's Maxwell relaxation there (0: Newtonian) */
} sweep_result;

typedef struct sweep_s sweep;

/* Set up a sweep of e (engine kept by pointer).  calloc'd; NULL and err
 * set on bad input.  e needs cylinders or o->torque_mass >= 0. */
sweep *sweep_new(const cd_engine *e, const sweep_opts *o, cd_err *err);
void sweep_free(sweep *s);
/* Forget the last speed's oil temperature (the next fixed point starts
 * from the no-dissipation temperature): results then do not depend on the
 * speeds solved before. */
void sweep_restart(sweep *s);
/* The gas orders' interpolant (response.h: interp_load) built in parts by
 * sweeps on separate threads, then merged into each: sweep_interp_part
 * computes its share (part of n_parts) of the pressure cycles,
 * sweep_interp_merge copies src's into dst (the same interpolant as one
 * sweep builds alone when it first needs it).  Nothing without cylinders.
 * sweep_interp_needed: non-zero if the n_pt speeds from_rpm + p step_rpm
 * need it (a load schedule, a misfire, or a speed below full boost); at a
 * constant load at full boost a sweep computes its load's cycle alone. */
int sweep_interp_needed(const sweep *s, double from_rpm, double step_rpm, int n_pt);
int sweep_interp_part(sweep *s, int part, int n_parts, cd_err *err);
void sweep_interp_merge(sweep *dst, const sweep *src);
/* Non-zero once the gas orders come from the interpolant
 * (response.h: interp_load), which passed its check. */
int sweep_load_interpolated(const sweep *s);
/* dst takes the gas orders src has computed so far, when their engines
 * have the same excitation (response_adopt_gas): a sweep of a description
 * that differs from another only in its shaft, damper or heat path (a
 * calibration's evaluations) then computes no pressure cycle.  Returns 1
 * if taken, else 0. */
int sweep_adopt_gas(sweep *dst, const sweep *src);
/* One speed. */
int sweep_point(sweep *s, double speed_rpm, sweep_result *res, cd_err *err);

/* The masses of the crank twist: the nose (the damper housing, else mass 0)
 * and the flywheel (the mass named "flywheel", else the load mass, else the
 * last mass of the first chain). */
void sweep_crank_ends(const cd_engine *e, int *nose, int *flywheel);

/* For the tests: the per-order solution with the ring at link coefficient
 * c (rad phasors at the model_build(CD_RING_FREE) DOF numbering of the
 * full model m_full), at the last speed given to sweep_point; a Maxwell
 * oil relaxes as at the last steady temperature sweep_point found. */
int sweep_theta_at(sweep *s, double speed_rpm, double link_c_nms_per_rad,
                   const cd_model *m_full, double complex theta[][CD_MAX_MASS], cd_err *err);

#endif
