/* sweep_peak.c - the peak of a steady response over the cycle: the series of
 * the half orders sampled by one inverse FFT (sweep_fft.c), its extremes
 * refined by Newton (see sweep.h; internal: sweep_shared.h) */
#include "sweep_shared.h"
#include "sweep_lanes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* cos and sin of th / 2: the nearest sample's from the table (f->hc,
 * f->hs), turned by the rest, |x| <= pi / NS, whose cos and sin are their
 * Taylor polynomials to x^8 and x^9 (the remainder below x^10 / 10!, under
 * 1e-22 for NS = 256): no call of the library's trigonometry. */
static void half_angle(const sweep_fft *f, double th, double *c, double *s)
{
    const double h = 4.0 * CD_PI / (double)NS, inv_h = (double)NS / (4.0 * CD_PI);
    /* the nearest sample m (any th: a refinement may start from a vertex
     * far from its sample), j its place on the cycle */
    double t = th * inv_h + 0.5, m = 0.0, x, x2, cx, sx;
    int j = 0;
    if (t > -1e9 && t < 1e9) {
        long mi = (long)t; /* truncation, then the floor */
        mi -= (double)mi > t;
        m = (double)mi;
        j = (int)(mi % NS);
    } else if (isfinite(t)) {
        m = floor(t);
        j = (int)fmod(m, (double)NS);
    } /* else NAN: m = 0, and NAN follows */
    j += j < 0 ? NS : 0;
    x = 0.5 * (th - m * h);
    x2 = x * x;
    /* the factorials' quotients as products (no division's latency) */
    cx = 1.0 - x2 * (1.0 / 56.0);
    cx = 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * cx));
    sx = 1.0 - x2 * (1.0 / 72.0);
    sx = x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * sx)));
    *c = f->hc[j] * cx - f->hs[j] * sx;
    *s = f->hs[j] * cx + f->hc[j] * sx;
}

/* v and its first four derivatives at th, the powers e^{i k th / 2} by
 * recurrence from one sine and cosine (half_angle; none per order): four
 * recurrences side by side, orders k..k+3 (in groups of lanes,
 * sweep_lanes.h), each by the step e^{2 i th}, so that no recurrence waits
 * on another's latency.  With t = z e^{i q th}: d0 = sum Im t,
 * d1 = sum q Re t, d2 = -sum q^2 Im t, d3 = -sum q^3 Re t,
 * d4 = sum q^4 Im t.  Each of the four places k mod 4 has its own sums,
 * added at the end as (0 + 1) + (2 + 3): the same in one, two or four
 * lanes (the AVX path, series_sums_avx, gives the same bits). */
static void series_at(const sweep_fft *f, const sweep_series *z, int n_orders, double th,
                      double d[5])
{
    /* the complex products in real arithmetic: finite operands, no
     * C99 Annex G recovery of infinities (and no call to __muldc3) */
    double p[4][2], v[5];
    int j;
    half_angle(f, th, &p[0][0], &p[0][1]);
    for (j = 1; j < 4; ++j) { /* e^{i (j + 1) th / 2} */
        p[j][0] = p[j - 1][0] * p[0][0] - p[j - 1][1] * p[0][1];
        p[j][1] = p[j - 1][1] * p[0][0] + p[j - 1][0] * p[0][1];
    }
    sweep_k_series_sums(f, z, n_orders, p, v);
    d[0] = v[0];
    d[1] = v[1];
    d[2] = -v[2];
    d[3] = -v[3];
    d[4] = v[4];
}

/* The stationary point s of the quartic Taylor polynomial
 * P(s) = d0 + d1 s + d2 s^2/2 + d3 s^3/6 + d4 s^4/24 near 0 (Newton from
 * the quadratic's, d2 < 0) and P there; 0 if P is not concave on the way. */
static int taylor_max(const double d[5], double *s_out, double *p_out)
{
    /* the Taylor coefficients, the divisions by constants as products
     * (a division costs the latency of several products) */
    const double h3 = 0.5 * d[3], t3 = d[3] * (1.0 / 6.0), h4 = 0.5 * d[4];
    const double t4 = d[4] * (1.0 / 6.0), q4 = d[4] * (1.0 / 24.0);
    double s = -d[1] / d[2];
    int it;
    for (it = 0; it < 3; ++it) {
        double p1 = d[1] + s * (d[2] + s * (h3 + s * t4));
        double p2 = d[2] + s * (d[3] + s * h4);
        double ds;
        if (!(p2 < 0.0)) {
            return 0;
        }
        ds = p1 / p2;
        s -= ds;
        /* converged (quadratically): the next step would be below
         * ds^2 |P'''/P''|, its effect on P at s (P'' ds^2 / 2 with it) far
         * below the rounding of P */
        if (fabs(ds) < 1e-9) {
            break;
        }
    }
    *s_out = s;
    *p_out = d[0] + s * (d[1] + s * (0.5 * d[2] + s * (t3 + s * q4)));
    return 1;
}

/* The largest value of sign * v near sample i (spacing h): safeguarded
 * Newton on v' = 0 from the parabola's vertex, kept within one sample, each
 * step to the stationary point of the series' quartic Taylor polynomial.
 * It stops once that polynomial's value there is exact to its remainder,
 * a5 s^5 / 120, below 1e-12 of the series' a0 (>= its amplitude): as a
 * rule on the first evaluation.  Then *th_ex is the extreme's angle and
 * *r_ex a radius about it inside which sign * v stays below the value
 * found: with v' = 0 there, v(th* + d) <= v* + v''(th*) d^2 / 2 + a3 |d|^3 / 6,
 * below v* for |d| < 3 |v''(th*)| / a3 (taken with a tenth to spare);
 * *r_ex = 0 when the search stopped otherwise. */
static double refine(const sweep_fft *f, const sweep_series *z, int n_orders, const double *x,
                     int n, int i, double sign, const sweep_norms *nm, double *th_ex,
                     double *r_ex)
{
    const double h = 4.0 * CD_PI / (double)n, tol = 120e-12 * nm->a0;
    /* x in the transform's order: place i holds sample m = pos[i] (and
     * sample m lies at place pos[m]) */
    const int m = f->pos[i];
    double ym = sign * x[f->pos[(m + n - 1) % n]], y0 = sign * x[i];
    double yp = sign * x[f->pos[(m + 1) % n]];
    double den = ym - 2.0 * y0 + yp, th0 = h * (double)m, th = th0, best = y0;
    int it, j;
    *th_ex = th0;
    *r_ex = 0.0;
    if (den < 0.0) {
        th = th0 + 0.5 * h * (ym - yp) / den;
    }
    for (it = 0; it < 12; ++it) {
        double d[5], step, pv, as;
        series_at(f, z, n_orders, th, d);
        for (j = 0; j < 5; ++j) {
            d[j] *= sign;
        }
        if (d[0] > best) {
            best = d[0];
        }
        if (!(d[2] < 0.0) || !taylor_max(d, &step, &pv)) {
            break; /* not concave here: keep the best value met */
        }
        if (fabs(th + step - th0) > h) {
            break;
        }
        as = fabs(step);
        if (nm->a5 * as * as * as * as * as <= tol) {
            best = fmax(best, pv);
            *th_ex = th + step;
            *r_ex = nm->a3 > 0.0 ? fmax(0.0, 2.7 * (-d[2] - nm->a3 * as) / nm->a3) : 0.0;
            break;
        }
        th += step;
    }
    return best;
}

#define BLOCK SWEEP_BLOCK

/* the distance of two angles on the 4 pi cycle */
static double circ_dist(double a, double b)
{
    double d = fmod(fabs(a - b), 4.0 * CD_PI);
    return fmin(d, 4.0 * CD_PI - d);
}

/* The most sign * v can reach within half a sample of place i: the
 * parabola P through the sample and its two neighbours at its highest
 * there, plus e3 = a3 h^3 / 16, the bound of the interpolation's remainder
 * |v - P| <= max|v'''| |d (d^2 - h^2)| / 6 for |d| <= h / 2 (d from the
 * sample; |v'''| <= a3). */
static double local_bound(const sweep_fft *f, const double *x, int i, double sign, double e3)
{
    const int m = f->pos[i];
    double ym = sign * x[f->pos[(m + NS - 1) % NS]], y0 = sign * x[i];
    double yp = sign * x[f->pos[(m + 1) % NS]];
    /* P = y0 + b u + c u^2 in u = d / h */
    double b = 0.5 * (yp - ym), c = 0.5 * (yp + ym) - y0;
    if (c < 0.0 && fabs(b) <= -c) { /* the vertex within half a sample */
        return y0 - b * b / (4.0 * c) + e3;
    }
    return y0 + 0.5 * fabs(b) + 0.25 * c + e3;
}

/* sign * the extreme of the series (sign 1 its largest value, -1 its
 * smallest) from its samples x: the extreme sample iext refined first (the
 * blocks' extremes bext), then every other sample refined that may still
 * lie next to a higher value: its sample within the sampling bound of the
 * value found (the true extreme is within h/2 of a sample, where the
 * series can exceed it by at most max|v''| h^2 / 8 <= a2 h^2 / 8), its
 * local bound (local_bound) above it, and its half-sample neighbourhood
 * not where the one found is known to be the highest. */
static double search(const sweep_fft *f, const sweep_series *z, int n_orders, const double *x,
                     const double *bext, int iext, double sign, const sweep_norms *nm)
{
    const double h = 4.0 * CD_PI / (double)NS, bound = nm->a2 * h * h / 8.0;
    const double e3 = nm->a3 * h * h * h / 16.0;
    double th_b, r_b, best = refine(f, z, n_orders, x, NS, iext, sign, nm, &th_b, &r_b);
    double thr = fmax(sign * x[iext], best) - bound;
    int b, i;
    /* the blocks above the threshold as it stands here (it only rises) */
    unsigned mb = sweep_k_above(f, bext, sign, thr);
    for (; mb != 0u; mb &= mb - 1u) {
        unsigned m;
        b = 0;
        while (!(mb & (1u << b))) {
            ++b;
        }
        if (!(sign * bext[b] > thr)) {
            continue;
        }
        /* the samples above the threshold (as it stands here), by a mask */
        m = sweep_k_above(f, x + b * BLOCK, sign, thr);
        for (; m != 0u; m &= m - 1u) {
            double th_c, r_c, v;
            int j = 0;
            while (!(m & (1u << j))) {
                ++j;
            }
            i = b * BLOCK + j;
            if (i == iext || !(sign * x[i] > thr) ||
                circ_dist(h * (double)f->pos[i], th_b) + 0.5 * h < r_b ||
                !(local_bound(f, x, i, sign, e3) > best)) {
                continue;
            }
            v = refine(f, z, n_orders, x, NS, i, sign, nm, &th_c, &r_c);
            if (v > best) {
                best = v;
                th_b = th_c;
                r_b = r_c;
                thr = fmax(thr, best - bound);
            }
        }
    }
    return best;
}

/* max - min of the series from its NS coarse samples x (in the
 * transform's order): the extremes of each block of samples first, so that
 * the search for other candidates looks only into the blocks that reach
 * the bound. */
static double peak_refined(const sweep_fft *f, const sweep_series *z, int n_orders,
                           const double *x)
{
    const sweep_norms nm = sweep_k_norms(f, z, n_orders);
    double bmax[NS / BLOCK], bmin[NS / BLOCK];
    int imax, imin;
    sweep_k_extremes(f, x, bmax, bmin, &imax, &imin);
    return 0.5 * (search(f, z, n_orders, x, bmax, imax, 1.0, &nm) +
                  search(f, z, n_orders, x, bmin, imin, -1.0, &nm));
}

void sweep_peak2(const sweep_fft *f, const double complex *za, const double complex *zb,
                 int n_orders, double *amp_a, double *amp_b)
{
    double re[NS], im[NS];
    sweep_series sa, sb;
    sweep_series_set(&sa, za, n_orders);
    if (zb != NULL) {
        sweep_series_set(&sb, zb, n_orders);
    }
    sweep_synth2(f, &sa, zb != NULL ? &sb : NULL, n_orders, re, im);
    *amp_a = peak_refined(f, &sa, n_orders, re);
    if (zb != NULL && amp_b != NULL) {
        *amp_b = peak_refined(f, &sb, n_orders, im);
    }
}

/* The series of the J-weighted mean angle of the shaft into s->sig[nl]
 * (after the masses' s->sig[0..nl), slot[mass] the place of each, list[]
 * the masses), and all synthesised (two to a transform) into v[mass] and
 * the mean into v[n_mass]. */
static void synth_angles(sweep *s, double (*v)[NS], const int *slot, const int *list, int nl,
                         int cs, sweep_result *res)
{
    const cd_engine *e = s->e;
    const int K = s->o.n_orders;
    sweep_series *sig = s->sig, *zm;
    double *out[CD_MAX_MASS + 2];
    int i, k, j, d;
    for (i = 0; i < e->n_mass; ++i) {
        res->angle_amp_rad[cs][i] = NAN;
        res->twist_amp_rad[cs][i] = NAN;
    }
    for (j = 0; j < nl; ++j) {
        out[j] = v[list[j]];
    }
    /* the mean: each order's sum over the DOFs in their order (as the sum
     * of J th per order, the same bits), mass by mass over the orders */
    zm = &sig[nl];
    for (k = 0; k < K; ++k) {
        zm->re[k] = 0.0;
        zm->im[k] = 0.0;
    }
    for (d = 0; d < s->shaft.n; ++d) {
        const double jd = s->shaft.j_kgm2[d];
        const sweep_series *z = &sig[slot[s->shaft.mass_of_dof[d]]];
        for (k = 0; k < K; ++k) {
            zm->re[k] += jd * z->re[k];
            zm->im[k] += jd * z->im[k];
        }
    }
    for (k = 0; k < K; ++k) {
        zm->re[k] /= s->jt_kgm2;
        zm->im[k] /= s->jt_kgm2;
    }
    sweep_series_pad(zm, K);
    out[nl] = v[e->n_mass];
    for (j = 0; j <= nl; j += 2) {
        double im[NS];
        sweep_synth2(&s->fft, &sig[j], j + 1 <= nl ? &sig[j + 1] : NULL, K, out[j],
                     j + 1 <= nl ? out[j + 1] : im);
    }
}

/* the values of a series and its zeros after the last order, in fours */
static int series_len4(int n_orders)
{
    return (n_orders + SWEEP_PAD + 3) / 4 * 4;
}

/* The angle's and the twist's (the angle less the mean angle) peak of every
 * listed mass. */
static void angle_peaks(sweep *s, double (*v)[NS], const int *list, int nl, int cs,
                        sweep_result *res)
{
    const int K = s->o.n_orders, n4 = series_len4(K);
    const double *mean = v[s->e->n_mass];
    const sweep_series *zm = &s->sig[nl];
    double tmp[NS];
    int j;
    for (j = 0; j < nl; ++j) {
        const double *x = v[list[j]];
        const sweep_series *za = &s->sig[j];
        res->angle_amp_rad[cs][list[j]] = peak_refined(&s->fft, za, K, x);
        sweep_k_sub(&s->fft, za->re, zm->re, s->tw.re, n4);
        sweep_k_sub(&s->fft, za->im, zm->im, s->tw.im, n4);
        sweep_k_diff(&s->fft, x, mean, tmp);
        res->twist_amp_rad[cs][list[j]] = peak_refined(&s->fft, &s->tw, K, tmp);
    }
}

/* The peak of the twist a - b of the masses a, b (their series at slot[a],
 * slot[b]): samples and phasors, the twist's series left in s->tw. */
static double twist_peak(sweep *s, double (*v)[NS], const int *slot, int a, int b)
{
    const int K = s->o.n_orders, n4 = series_len4(K);
    const sweep_series *za = &s->sig[slot[a]], *zb = &s->sig[slot[b]];
    double tmp[NS];
    sweep_k_diff(&s->fft, v[a], v[b], tmp);
    sweep_k_sub(&s->fft, za->re, zb->re, s->tw.re, n4);
    sweep_k_sub(&s->fft, za->im, zb->im, s->tw.im, n4);
    return peak_refined(&s->fft, &s->tw, K, tmp);
}

/* The torque of every elastic section between present masses and, where
 * it has a diameter, its nominal stress per order (the largest over the
 * sections kept per order, from the twist's phasors), the crank twist
 * (nose - flywheel) and the nose's amplitude per order. */
static void section_peaks(sweep *s, double (*v)[NS], const int *slot, int cs, sweep_result *res)
{
    const cd_engine *e = s->e;
    const int K = s->o.n_orders;
    const sweep_series *sn = &s->sig[slot[s->nose]];
    int k, j;
    for (k = 0; k < K; ++k) {
        res->order_stress_pa[cs][k] = 0.0;
    }
    for (j = 0; j < e->n_conn; ++j) {
        const cd_conn *c = &e->conn[j];
        res->torque_amp_nm[cs][j] = NAN;
        if (c->kind == CD_CONN_VISCOUS || slot[c->a] < 0 || slot[c->b] < 0) {
            continue;
        }
        res->torque_amp_nm[cs][j] = c->stiffness_nm_per_rad * twist_peak(s, v, slot, c->a, c->b);
        if (c->diameter_m > 0.0) {
            /* nominal shear stress of a solid round section, tau = 16 T / (pi d^3) */
            const double f = c->stress_factor * 16.0 /
                             (CD_PI * c->diameter_m * c->diameter_m * c->diameter_m);
            for (k = 0; k < K; ++k) {
                /* |z| without hypot's care for overflow (amplitudes are far
                 * from it); finite values: the larger, as fmax, without its call */
                double t = f * c->stiffness_nm_per_rad *
                           sqrt(s->tw.re[k] * s->tw.re[k] + s->tw.im[k] * s->tw.im[k]);
                double *o = &res->order_stress_pa[cs][k];
                *o = t > *o ? t : *o;
            }
        }
    }
    res->crank_twist_amp_rad[cs] = twist_peak(s, v, slot, s->nose, s->fly);
    for (k = 0; k < K; ++k) {
        res->order_amp_rad[cs][k] = sqrt(sn->re[k] * sn->re[k] + sn->im[k] * sn->im[k]);
    }
}

/* The nominal stresses from the section torques and their largest. */
static void stress_peaks(const sweep *s, int cs, sweep_result *res)
{
    const cd_engine *e = s->e;
    int j;
    res->max_stress_pa[cs] = 0.0;
    for (j = 0; j < e->n_conn; ++j) {
        const cd_conn *c = &e->conn[j];
        double f;
        res->stress_amp_pa[cs][j] = NAN;
        if (isnan(res->torque_amp_nm[cs][j]) || !(c->diameter_m > 0.0)) {
            continue;
        }
        f = c->stress_factor * 16.0 / (CD_PI * c->diameter_m * c->diameter_m * c->diameter_m);
        res->stress_amp_pa[cs][j] = res->torque_amp_nm[cs][j] * f;
        res->max_stress_pa[cs] = fmax(res->max_stress_pa[cs], res->stress_amp_pa[cs][j]);
    }
}

/* The peaks of one case's signals from the masses' series (s->sig[0..nl),
 * slot and list as synth_angles'): the angle
 * of every mass and the mean angle are synthesised (two per transform);
 * the twists, the section torques and the crank twist are linear in them,
 * so they are formed sample by sample from those (exactly the synthesis of
 * their own spectra, without their own transforms), their series order by
 * order from the masses'. */
void sweep_peaks(sweep *s, const int *slot, const int *list, int nl, int cs, sweep_result *res)
{
    double (*v)[NS] = s->v; /* the sweep's own scratch: no allocation per speed */
    synth_angles(s, v, slot, list, nl, cs, res);
    angle_peaks(s, v, list, nl, cs, res);
    section_peaks(s, v, slot, cs, res);
    stress_peaks(s, cs, res);
}
