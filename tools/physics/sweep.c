/* sweep.c - the per-speed analysis: the shaft's solves (sweep_solve.c),
 * the ring's rank-one update, the thermal fixed point (see sweep.h; the
 * peaks over the cycle: sweep_peak.c, sweep_fft.c) */
#include "sweep_shared.h"

#include "maxwell.h"
#include "oil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- solves --------------------------------------------------------------- */

/* 1 / z by hand (the operands are finite and far from overflow: no
 * __divdc3 with its scaling and special cases) */
static double complex recip(double complex z)
{
    double re = creal(z), im = cimag(z), d = 1.0 / (re * re + im * im);
    return re * d - I * (im * d);
}

/* The CSV's coefficient of the first viscous link (0 without one). */
static double csv_link_c(const cd_engine *e)
{
    int i;
    for (i = 0; i < e->n_conn; ++i) {
        if (e->conn[i].kind == CD_CONN_VISCOUS) {
            return e->conn[i].damping_rel_nms_per_rad;
        }
    }
    return 0.0;
}

void sweep_crank_ends(const cd_engine *e, int *nose, int *flywheel)
{
    int i, c, last = e->n_mass - 1;
    *nose = 0;
    if (e->damper.present) {
        *nose = e->damper.housing;
    } else {
        /* the first mass held by an elastic connection (not a ring on its
         * viscous link alone) */
        for (i = e->n_mass - 1; i >= 0; --i) {
            for (c = 0; c < e->n_conn; ++c) {
                if (e->conn[c].kind != CD_CONN_VISCOUS && (e->conn[c].a == i || e->conn[c].b == i)) {
                    *nose = i;
                    break;
                }
            }
        }
    }
    *flywheel = -1;
    for (i = 0; i < e->n_mass; ++i) {
        if (strstr(e->mass[i].name, "flywheel") != NULL) {
            *flywheel = i;
            break;
        }
    }
    if (*flywheel < 0) {
        *flywheel = e->load_mass >= 0 ? e->load_mass : last;
    }
}

sweep *sweep_new(const cd_engine *e, const sweep_opts *o, cd_err *err)
{
    sweep *s = calloc(1, sizeof *s);
    double rms;
    int i;
    if (s == NULL) {
        cd_err_set(err, "", 0, "", "out of memory");
        return NULL;
    }
    s->r = calloc(1, sizeof *s->r);
    if (s->r == NULL) {
        free(s);
        cd_err_set(err, "", 0, "", "out of memory");
        return NULL;
    }
    s->e = e;
    s->o = *o;
    s->r->interp_load = 1; /* a new load per speed on a schedule: see response.h */
    if (e->n_cyl < 1 && o->torque_mass < 0) {
        cd_err_set(err, e->path, 0, "cylinders",
                   "a forced response needs an excitation: add [engine] cylinders "
                   "(with [pressure]) to the description, or give --torque MASS:AMP_NM");
        sweep_free(s);
        return NULL;
    }
    if (o->n_orders < 1 || o->n_orders > CD_RESP_MAX_ORDERS || 2 * o->n_orders >= NS) {
        cd_err_set(err, e->path, 0, "max_order", "sweep: %d half orders, at most %d",
                   o->n_orders, NS / 2 - 1);
        sweep_free(s);
        return NULL;
    }
    /* with a [damper] the shaft is the ring removed; without one the shaft
     * as described, its viscous link with the CSV's coefficient */
    if (model_build(e, e->damper.present ? CD_RING_NONE : CD_RING_FREE, csv_link_c(e), &s->shaft,
                    err) != 0) {
        sweep_free(s);
        return NULL;
    }
    s->h = -1;
    s->ring = -1;
    if (e->damper.present) {
        s->ring = e->damper.ring;
    }
    if (e->damper.present && !o->no_ring) {
        s->h = s->shaft.dof_of_mass[e->damper.housing];
        s->j_ring_kgm2 = e->mass[s->ring].inertia_kgm2;
        s->c_ring_abs_nms_per_rad = e->mass[s->ring].damping_abs_nms_per_rad;
        if (oil_law(&e->oil, &s->a_pas, &s->b_k, &rms, err) != 0) {
            sweep_free(s);
            return NULL;
        }
        s->shear_cold_m3 = oil_shear_geometry_m3(&e->damper, e->damper.sma.present
                                                                 ? e->damper.sma.gap_cold_m
                                                                 : e->damper.radial_gap_m);
    }
    sweep_shaft_pattern(s);
    s->jt_kgm2 = 0.0;
    for (i = 0; i < s->shaft.n; ++i) {
        s->jt_kgm2 += s->shaft.j_kgm2[i];
    }
    sweep_crank_ends(e, &s->nose, &s->fly);
    sweep_fft_init(&s->fft);
    s->speed_rpm = -1.0;
    s->p_speed_rpm = -1.0;
    return s;
}

int sweep_interp_needed(const sweep *s, double from_rpm, double step_rpm, int n_pt)
{
    int p;
    if (s->e->n_cyl < 1) {
        return 0;
    }
    if (s->o.load < 0.0 || s->o.misfire > 0) {
        return 1;
    }
    for (p = 0; p < n_pt; ++p) {
        if (excitation_gas_load(s->e, from_rpm + (double)p * step_rpm, s->o.load) != s->o.load) {
            return 1;
        }
    }
    return 0;
}

int sweep_interp_part(sweep *s, int part, int n_parts, cd_err *err)
{
    if (s->e->n_cyl < 1) {
        return 0; /* no cylinders: no interpolant */
    }
    s->r->n_orders = s->o.n_orders;
    return response_interp_part(s->e, s->r, part, n_parts, err);
}

void sweep_interp_merge(sweep *dst, const sweep *src)
{
    if (dst->e->n_cyl < 1) {
        return;
    }
    dst->r->n_orders = dst->o.n_orders;
    response_interp_merge(dst->e, dst->r, src->r);
}

int sweep_load_interpolated(const sweep *s)
{
    return s->r->corner_state > 0;
}

void sweep_restart(sweep *s)
{
    s->have_warm = 0;
}

int sweep_adopt_gas(sweep *dst, const sweep *src)
{
    dst->r->n_orders = dst->o.n_orders;
    return response_adopt_gas(dst->r, dst->e, src->r, src->e);
}

void sweep_free(sweep *s)
{
    if (s != NULL) {
        free(s->r);
        free(s);
    }
}

/* The damper's link at a steady oil temperature: its coefficient c and the
 * oil's Maxwell relaxation time tau (0: Newtonian; maxwell.h), the link's
 * complex stiffness i w c / (1 + i w tau) at each order's w. */
typedef struct {
    double c, tau;
} sweep_link;

/* Link coefficient at a steady oil temperature (SMA on its heating branch:
 * the damper has warmed up to its steady state). */
static double link_c(const sweep *s, double temp_degc)
{
    const cd_damper *d = &s->e->damper;
    double sh = s->shear_cold_m3;
    if (d->sma.present) {
        double f = (temp_degc - d->sma.austenite_start_degc) /
                   (d->sma.austenite_finish_degc - d->sma.austenite_start_degc);
        f = fmin(fmax(f, 0.0), 1.0);
        sh = oil_shear_geometry_m3(d, d->sma.gap_cold_m + f * (d->sma.gap_hot_m - d->sma.gap_cold_m));
    }
    return oil_law_eta_pas(s->a_pas, s->b_k, temp_degc) * sh;
}

static sweep_link link_at(const sweep *s, double temp_degc)
{
    sweep_link l;
    l.c = link_c(s, temp_degc);
    l.tau = s->e->oil.shear_modulus_pa > 0.0 /* a Newtonian oil costs no second exp */
                ? maxwell_tau_s(&s->e->oil, oil_law_eta_pas(s->a_pas, s->b_k, temp_degc), temp_degc)
                : 0.0;
    return l;
}

/* The damper link's complex stiffness at w for the link lk: the one place
 * where the link enters the dynamic stiffness (a viscous film: i w c; a
 * Maxwell film: i w c / (1 + i w tau), maxwell.h).  Everything below takes a
 * general complex link l. */
static double complex link_stiffness(const sweep *s, double w, sweep_link lk)
{
    (void)s;
    return maxwell_link_stiffness(lk.c, lk.tau, w);
}

/* The ring's terms for link stiffness l at w: g = theta_r / theta_h and z,
 * the housing's added dynamic stiffness (the ring, -w^2 J_r + i w c_abs on
 * l alone: theta_r = l theta_h / (l + d_r), z = l d_r / (l + d_r)). */
static void ring_terms(const sweep *s, double w, double complex l, double complex *g,
                       double complex *z)
{
    double complex dr = -w * w * s->j_ring_kgm2 + I * w * s->c_ring_abs_nms_per_rad;
    double complex inv = recip(l + dr);
    *g = l * inv;
    *z = l * dr * inv;
}

/* Dissipation in the film with the link lk (W), on x, y: per order
 * w Im(l) |theta_h - theta_r|^2 / 2 (the work of the link's torque
 * l (theta_h - theta_r) over a cycle; c w^2 |d|^2 / 2 for l = i w c, and
 * c_eff w^2 |d|^2 / 2 for a Maxwell film). */
static double film_power_w(const sweep *s, sweep_link lk)
{
    double omega = s->speed_rpm * 2.0 * CD_PI / 60.0, p = 0.0;
    int k;
    for (k = 0; k < s->o.n_orders; ++k) {
        double w = 0.5 * (double)(k + 1) * omega;
        double complex g, z, th, d, l = link_stiffness(s, w, lk);
        ring_terms(s, w, l, &g, &z);
        th = s->x[k][s->h] * recip(1.0 + z * s->y[k][s->h]);
        d = th * (1.0 - g);
        p += 0.5 * w * cimag(l) * creal(d * conj(d));
    }
    return p;
}

/* The film's power as a rational function of c for a Newtonian link
 * l = i w c: with d_r = -w^2 J_r + i w c_abs the ring's own stiffness, the
 * film's twist theta_h - theta_r = x_h d_r / D with
 * D = d_r + l (1 + d_r y_h) (sweep.h's rank-one update written out), so
 * per order w c w |x_h d_r|^2 / (2 |D|^2) with
 * |D|^2 = |d_r|^2 + c 2 Re(d_r conj(b)) + c^2 |b|^2, b = i w (1 + d_r y_h):
 * the coefficients once per speed, then an evaluation costs one division
 * per order. */
static void power_form(sweep *s)
{
    double omega = s->speed_rpm * 2.0 * CD_PI / 60.0;
    int k;
    for (k = 0; k < s->o.n_orders; ++k) {
        double w = 0.5 * (double)(k + 1) * omega;
        double drr = -w * w * s->j_ring_kgm2, dri = w * s->c_ring_abs_nms_per_rad;
        double xr = creal(s->x[k][s->h]), xi = cimag(s->x[k][s->h]);
        double yr = creal(s->y[k][s->h]), yi = cimag(s->y[k][s->h]);
        /* b = i w (1 + d_r y_h) */
        double er = 1.0 + (drr * yr - dri * yi), ei = drr * yi + dri * yr;
        double br = -w * ei, bi = w * er, ad = drr * drr + dri * dri;
        s->pn[k] = 0.5 * w * w * (xr * xr + xi * xi) * ad;
        s->pa[k] = ad;
        s->pb[k] = 2.0 * (drr * br + dri * bi);
        s->pc[k] = br * br + bi * bi;
    }
    s->p_speed_rpm = s->speed_rpm;
}

double sweep_film_power(sweep *s, double c_nms_per_rad, int direct)
{
    double p = 0.0;
    int k;
    if (direct) {
        sweep_link lk;
        lk.c = c_nms_per_rad;
        lk.tau = 0.0;
        return film_power_w(s, lk);
    }
    if (s->p_speed_rpm != s->speed_rpm) {
        power_form(s);
    }
    for (k = 0; k < s->o.n_orders; ++k) {
        p += s->pn[k] / (s->pa[k] + c_nms_per_rad * (s->pb[k] + c_nms_per_rad * s->pc[k]));
    }
    return c_nms_per_rad * p;
}

/* The film's power at a steady oil temperature: a Newtonian film's by the
 * rational form, a Maxwell film's order by order. */
static double power_at(sweep *s, double temp_degc)
{
    return s->e->oil.shear_modulus_pa > 0.0 ? film_power_w(s, link_at(s, temp_degc))
                                            : sweep_film_power(s, link_c(s, temp_degc), 0);
}

/* theta at every engine mass (NAN phasor for absent ones) per order; the
 * ring's update x - (z theta_h) y in real arithmetic (finite operands: no
 * C99 Annex G recovery, no __muldc3). */
static void thetas(const sweep *s, int with_ring, sweep_link lk, double complex th[][CD_MAX_MASS])
{
    const cd_engine *e = s->e;
    double omega = s->speed_rpm * 2.0 * CD_PI / 60.0;
    int k, i;
    for (k = 0; k < s->o.n_orders; ++k) {
        const double complex *x = s->x[k], *y = s->y[k];
        double complex *t = th[k];
        double w = 0.5 * (double)(k + 1) * omega, ur = 0.0, ui = 0.0;
        double complex g = 0.0, z = 0.0, thh = 0.0;
        if (with_ring) {
            double complex u;
            ring_terms(s, w, link_stiffness(s, w, lk), &g, &z);
            thh = x[s->h] * recip(1.0 + z * y[s->h]);
            u = z * thh;
            ur = creal(u);
            ui = cimag(u);
        }
        for (i = 0; i < e->n_mass; ++i) {
            int d = s->shaft.dof_of_mass[i];
            if (i == s->ring) {
                t[i] = with_ring ? g * thh : NAN;
            } else if (d < 0) {
                t[i] = NAN;
            } else {
                double xr = creal(x[d]), xi = cimag(x[d]), yr = creal(y[d]), yi = cimag(y[d]);
                t[i] = sweep_cplx(xr - (ur * yr - ui * yi), xi - (ur * yi + ui * yr));
            }
        }
    }
}

/* The series of every mass with a phasor (thetas' values, the same bits)
 * straight into s->sig[0..*nl) in the order of the masses: slot[mass] its
 * place (-1: none), list[] the masses. */
static void case_series(sweep *s, int with_ring, sweep_link lk, int *slot, int *list, int *nl_out)
{
    const cd_engine *e = s->e;
    const int K = s->o.n_orders;
    double omega = s->speed_rpm * 2.0 * CD_PI / 60.0;
    double ur[CD_RESP_MAX_ORDERS], ui[CD_RESP_MAX_ORDERS];
    double complex ring[CD_RESP_MAX_ORDERS];
    int k, i, nl = 0;
    for (k = 0; with_ring && k < K; ++k) {
        double w = 0.5 * (double)(k + 1) * omega;
        double complex g, z, thh, u;
        ring_terms(s, w, link_stiffness(s, w, lk), &g, &z);
        thh = s->x[k][s->h] * recip(1.0 + z * s->y[k][s->h]);
        u = z * thh;
        ur[k] = creal(u);
        ui[k] = cimag(u);
        ring[k] = g * thh;
    }
    for (i = 0; i < e->n_mass; ++i) {
        const int d = s->shaft.dof_of_mass[i];
        sweep_series *z = &s->sig[nl];
        slot[i] = -1;
        if (i == s->ring ? !with_ring : d < 0) {
            continue;
        }
        if (i == s->ring) {
            for (k = 0; k < K; ++k) {
                z->re[k] = creal(ring[k]);
                z->im[k] = cimag(ring[k]);
            }
        } else if (with_ring) {
            for (k = 0; k < K; ++k) {
                double xr = creal(s->x[k][d]), xi = cimag(s->x[k][d]);
                double yr = creal(s->y[k][d]), yi = cimag(s->y[k][d]);
                z->re[k] = xr - (ur[k] * yr - ui[k] * yi);
                z->im[k] = xi - (ur[k] * yi + ui[k] * yr);
            }
        } else {
            for (k = 0; k < K; ++k) {
                z->re[k] = creal(s->x[k][d]);
                z->im[k] = cimag(s->x[k][d]);
            }
        }
        sweep_series_pad(z, K);
        slot[i] = nl;
        list[nl++] = i;
    }
    *nl_out = nl;
}

/* |theta| of mass i per order into amp, from its series (cabs, as of the
 * phasor) */
static void order_amps(const sweep *s, const int *slot, int i, double *amp)
{
    const sweep_series *z = &s->sig[slot[i]];
    int k;
    for (k = 0; k < s->o.n_orders; ++k) {
        amp[k] = cabs(sweep_cplx(z->re[k], z->im[k]));
    }
}

int sweep_theta_at(sweep *s, double speed_rpm, double link_c_nms_per_rad,
                   const cd_model *m_full, double complex theta[][CD_MAX_MASS], cd_err *err)
{
    double complex (*th)[CD_MAX_MASS] = malloc(CD_RESP_MAX_ORDERS * sizeof *th);
    sweep_link lk;
    int k, d;
    if (th == NULL) {
        return cd_err_set(err, "", 0, "", "out of memory");
    }
    if (sweep_solve_speed(s, speed_rpm, err) != 0) {
        free(th);
        return -1;
    }
    /* the oil's relaxation at the last steady temperature (sweep.h) */
    lk.c = link_c_nms_per_rad;
    lk.tau = s->have_warm ? link_at(s, s->warm_temp_degc).tau : 0.0;
    thetas(s, s->h >= 0, lk, th);
    for (k = 0; k < s->o.n_orders; ++k) {
        for (d = 0; d < m_full->n; ++d) {
            theta[k][d] = th[k][m_full->mass_of_dof[d]];
        }
    }
    free(th);
    return 0;
}

/* The air around the damper at the speed just solved: the room air
 * (sweep_opts air_degc) warmed by the engine's brake power there,
 * mechanical_efficiency x the cylinders' mean gas torque x omega. */
static double local_air_degc(const sweep *s)
{
    double omega = s->speed_rpm * 2.0 * CD_PI / 60.0;
    return oil_local_air_degc(&s->e->damper, s->o.air_degc,
                              s->e->mech_efficiency * s->r->mean_gas_torque_nm * omega);
}

/* The thermal-viscous fixed point: f(T) = (hA + G) T - hA T_air - G T_eng
 * - P(c(T)) = 0 by the secant method, safeguarded by the bracket
 * [T_0, T_max] (f(T_0) = -P <= 0 at the no-dissipation temperature T_0),
 * started from the last speed's root. */
static void thermal(sweep *s, sweep_result *res)
{
    const cd_engine *e = s->e;
    double ha = oil_convection_w_per_k(&e->damper, s->speed_rpm);
    double ge = e->damper.engine_conductance_w_per_k, g = ha + ge;
    double t0 = (ha * local_air_degc(s) + ge * s->o.engine_degc) / g;
    double lo = t0, hi = CD_VISC_T_MAX_DEGC, x0, x1, f0, f1, p = 0.0;
    int it = 0;

    res->temp_clamped = 0;
#define F(t, pw) ((pw) = power_at(s, t), ++it, g * (t) - g * t0 - (pw))
    x0 = s->have_warm && s->warm_temp_degc > lo && s->warm_temp_degc < hi ? s->warm_temp_degc : t0;
    f0 = F(x0, p);
    if (f0 <= 0.0) {
        lo = x0;
    } else {
        hi = x0;
    }
    /* the fixed-point step T = T_0 + P / (hA + G) as the second point */
    x1 = t0 + p / g;
    if (!(x1 > lo && x1 < hi)) {
        x1 = 0.5 * (lo + hi);
    }
    if (x1 == x0) {
        x1 = x0 + 1e-3;
    }
    for (;;) {
        double x2;
        f1 = F(x1, p);
        if (f1 <= 0.0) {
            lo = fmax(lo, x1);
        } else {
            hi = fmin(hi, x1);
        }
        if (fabs(x1 - x0) < 1e-7 || fabs(f1) < 1e-9 * g || it >= SWEEP_MAX_ITER) {
            break;
        }
        x2 = f1 != f0 ? x1 - f1 * (x1 - x0) / (f1 - f0) : 0.5 * (lo + hi);
        if (!(x2 > lo && x2 < hi)) {
            x2 = 0.5 * (lo + hi); /* bisection when the secant leaves the bracket */
        }
        x0 = x1;
        f0 = f1;
        x1 = x2;
        if (hi - lo < 1e-7) {
            break;
        }
    }
    if (x1 >= CD_VISC_T_MAX_DEGC - 1e-6 && f1 < 0.0) {
        res->temp_clamped = 1;
    }
#undef F
    res->oil_temp_degc = x1;
    res->link_c_nms_per_rad = link_c(s, x1);
    res->link_tau_s = link_at(s, x1).tau;
    res->power_w = p;
    res->thermal_iter = it;
    s->warm_temp_degc = x1;
    s->have_warm = 1;
}


int sweep_point(sweep *s, double speed_rpm, sweep_result *res, cd_err *err)
{
    const sweep_link none = {0.0, 0.0};
    sweep_link lk;
    int slot[CD_MAX_MASS], list[CD_MAX_MASS], nl;
    if (sweep_solve_speed(s, speed_rpm, err) != 0) {
        return -1;
    }
    res->speed_rpm = speed_rpm;
    res->load = s->e->n_cyl > 0 ? sweep_load_at(s, speed_rpm) : 0.0;
    res->power_w = 0.0;
    res->oil_temp_degc = NAN;
    res->link_c_nms_per_rad = 0.0;
    res->link_tau_s = 0.0;
    res->thermal_iter = 0;
    res->temp_clamped = 0;
    if (s->h >= 0) {
        thermal(s, res);
        lk.c = res->link_c_nms_per_rad;
        lk.tau = res->link_tau_s;
        case_series(s, 1, lk, slot, list, &nl);
        order_amps(s, slot, s->e->damper.housing, res->housing_order_amp_rad);
        sweep_peaks(s, slot, list, nl, 0, res);
        case_series(s, 0, none, slot, list, &nl);
        sweep_peaks(s, slot, list, nl, 1, res);
    } else {
        case_series(s, 0, none, slot, list, &nl);
        order_amps(s, slot, s->nose, res->housing_order_amp_rad);
        sweep_peaks(s, slot, list, nl, 0, res);
    }
    return 0;
}
