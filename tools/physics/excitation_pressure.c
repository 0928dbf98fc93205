/* excitation_pressure.c - the cylinder pressure over the 720 deg cycle
 * (see excitation.h): Wiebe heat release or a measured trace, the closed
 * cycle by the single-zone first law, gas exchange, and the indicated work.
 *
 * Sources of the formulas (all written out here from the textbook forms):
 *  [H]  J. B. Heywood, Internal Combustion Engine Fundamentals, McGraw-Hill
 *       1988: single-zone first-law heat release (sec. 9.2.2, eq. 9.25),
 *       Wiebe function (eq. 9.28), ideal constant-volume (Otto) cycle
 *       efficiency 1 - r_c^(1-gamma) (eq. 5.31).
 *
 * Conventions as in excitation_geometry.c: theta is the crank angle of the
 * cylinder's own cycle, 0 = firing TDC, 0..720 deg.
 */
#include "excitation.h"

#include <math.h>
#include <stdlib.h>

#include "excitation_shared.h"

/* ---------------------------------------------------------------------- */
/* Heat release and trace                                                  */
/* ---------------------------------------------------------------------- */

/* [H] eq. 9.28 differentiated: d x_b / d theta per radian,
 * f a (m+1) / dth y^m exp(-a y^(m+1)) for each Wiebe function. */
double excitation_wiebe_rate_per_rad(const cd_pressure *pr, double theta_deg)
{
    double rate = 0.0;
    int j;
    for (j = 0; j < pr->n_wiebe && j < 2; ++j) {
        double dur = pr->wiebe_duration_deg[j];
        double y = (theta_deg - pr->wiebe_start_deg[j]) / dur;
        if (y >= 0.0) {
            double m = pr->wiebe_shape_m[j];
            double a = pr->wiebe_efficiency_a[j];
            double ym = (m == 0.0) ? 1.0 : pow(y, m);
            rate += pr->wiebe_fraction[j] * a * (m + 1.0) / (dur * DEG) * ym *
                    exp(-a * ym * y);
        }
    }
    return rate;
}

double excitation_trace_pa(const cd_pressure *pr, double angle_deg)
{
    int n = pr->n_trace;
    int lo = 0, hi, i0, i1;
    double a = exc_wrap720_deg(angle_deg), a0, a1, t;
    if (n <= 1) {
        return n == 1 ? pr->trace_pressure_pa[0] : 0.0;
    }
    /* bracket: last sample with angle <= a (binary search); before the first
     * sample the bracket is the wrap from the last one */
    if (a < pr->trace_angle_deg[0]) {
        i0 = n - 1;
        i1 = 0;
        a0 = pr->trace_angle_deg[n - 1] - 720.0;
        a1 = pr->trace_angle_deg[0];
    } else {
        hi = n - 1;
        while (lo < hi) {
            int mid = lo + (hi - lo + 1) / 2;
            if (pr->trace_angle_deg[mid] <= a) {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        i0 = lo;
        a0 = pr->trace_angle_deg[i0];
        if (a == a0) {
            return pr->trace_pressure_pa[i0]; /* exact at its own samples */
        }
        if (i0 == n - 1) {
            i1 = 0;
            a1 = pr->trace_angle_deg[0] + 720.0;
        } else {
            i1 = i0 + 1;
            a1 = pr->trace_angle_deg[i1];
        }
    }
    t = (a - a0) / (a1 - a0);
    return pr->trace_pressure_pa[i0] +
           t * (pr->trace_pressure_pa[i1] - pr->trace_pressure_pa[i0]);
}

/* ---------------------------------------------------------------------- */
/* Validation                                                              */
/* ---------------------------------------------------------------------- */

static int check_geometry(const cd_engine *e, cd_err *err)
{
    const char *f = e->path;
    if (!(e->bore_m > 0.0) || !isfinite(e->bore_m)) {
        return cd_err_set(err, f, 0, "bore_m", "must be > 0 for the excitation");
    }
    if (!(e->crank_radius_m > 0.0) || !isfinite(e->crank_radius_m)) {
        return cd_err_set(err, f, 0, "crank_radius_m", "must be > 0 for the excitation");
    }
    if (!(e->conrod_m > e->crank_radius_m) || !isfinite(e->conrod_m)) {
        return cd_err_set(err, f, 0, "conrod_m",
                          "must exceed the crank radius (lambda = r / l < 1)");
    }
    if (!(e->reciprocating_mass_kg >= 0.0) || !isfinite(e->reciprocating_mass_kg)) {
        return cd_err_set(err, f, 0, "reciprocating_mass_kg", "must be >= 0");
    }
    return 0;
}

int exc_check_pressure(const cd_engine *e, cd_err *err)
{
    const cd_pressure *pr = &e->pressure;
    const char *f = pr->src.file[0] != '\0' ? pr->src.file : e->path;
    int line = pr->src.line;
    int j;
    if (check_geometry(e, err) != 0) {
        return -1;
    }
    if (!(pr->compression_ratio > 1.0) || !isfinite(pr->compression_ratio)) {
        return cd_err_set(err, f, line, "compression_ratio", "must be > 1");
    }
    if (!(pr->polytropic_exponent > 1.0 && pr->polytropic_exponent < 1.67)) {
        return cd_err_set(err, f, line, "polytropic_exponent", "must be in (1, 1.67)");
    }
    if (!(pr->intake_pressure_pa > 0.0) || !isfinite(pr->intake_pressure_pa)) {
        return cd_err_set(err, f, line, "intake_pressure_pa", "must be > 0");
    }
    if (!(pr->exhaust_pressure_pa > 0.0) || !isfinite(pr->exhaust_pressure_pa)) {
        return cd_err_set(err, f, line, "exhaust_pressure_pa", "must be > 0");
    }
    if (pr->model == CD_PRESSURE_WIEBE) {
        double sum = 0.0;
        if (pr->n_wiebe < 1 || pr->n_wiebe > 2) {
            return cd_err_set(err, f, line, "wiebe_start_deg", "1 or 2 Wiebe functions needed");
        }
        for (j = 0; j < pr->n_wiebe; ++j) {
            if (!isfinite(pr->wiebe_start_deg[j]) || pr->wiebe_start_deg[j] <= -180.0 ||
                pr->wiebe_start_deg[j] >= 180.0) {
                return cd_err_set(err, f, line, "wiebe_start_deg",
                                  "must lie in the closed cycle (-180, 180) deg");
            }
            if (!(pr->wiebe_duration_deg[j] > 0.0) || !isfinite(pr->wiebe_duration_deg[j])) {
                return cd_err_set(err, f, line, "wiebe_duration_deg", "must be > 0");
            }
            if (!(pr->wiebe_shape_m[j] >= 0.0) || !isfinite(pr->wiebe_shape_m[j])) {
                return cd_err_set(err, f, line, "wiebe_shape_m", "must be >= 0");
            }
            if (!(pr->wiebe_efficiency_a[j] > 0.0) || !isfinite(pr->wiebe_efficiency_a[j])) {
                return cd_err_set(err, f, line, "wiebe_efficiency_a", "must be > 0");
            }
            if (!(pr->wiebe_fraction[j] > 0.0) || !isfinite(pr->wiebe_fraction[j])) {
                return cd_err_set(err, f, line, "wiebe_fraction", "must be > 0");
            }
            sum += pr->wiebe_fraction[j];
        }
        if (fabs(sum - 1.0) > 1e-6) {
            return cd_err_set(err, f, line, "wiebe_fraction", "must sum to 1 (sum %g)", sum);
        }
        if (!(pr->heat_per_cycle_j >= 0.0) || !isfinite(pr->heat_per_cycle_j)) {
            return cd_err_set(err, f, line, "heat_per_cycle_j", "must be >= 0");
        }
    } else if (pr->model == CD_PRESSURE_TRACE) {
        const char *tf = pr->trace_path[0] != '\0' ? pr->trace_path : f;
        if (pr->n_trace < 2 || pr->n_trace > CD_MAX_TRACE) {
            return cd_err_set(err, tf, 0, "pressure_pa", "trace needs 2..%d samples",
                              CD_MAX_TRACE);
        }
        for (j = 0; j < pr->n_trace; ++j) {
            double a = pr->trace_angle_deg[j];
            if (!(a >= 0.0 && a < 720.0) || (j > 0 && !(a > pr->trace_angle_deg[j - 1]))) {
                return cd_err_set(err, tf, 0, "crank_angle_deg",
                                  "sample %d: angles must ascend within [0, 720)", j + 1);
            }
            if (!(pr->trace_pressure_pa[j] > 0.0) || !isfinite(pr->trace_pressure_pa[j])) {
                return cd_err_set(err, tf, 0, "pressure_pa", "sample %d: must be > 0", j + 1);
            }
        }
    } else {
        return cd_err_set(err, f, line, "model", "unknown pressure model");
    }
    return 0;
}

int exc_check_load(const cd_engine *e, const char *what, double load, cd_err *err)
{
    if (!(load >= 0.0 && load <= 1.0)) {
        return cd_err_set(err, e->path, 0, what, "load %g outside 0..1", load);
    }
    return 0;
}

/* ---------------------------------------------------------------------- */
/* Closed cycle: single-zone first law                                     */
/* ---------------------------------------------------------------------- */

/* Everything the closed-cycle right-hand side needs. */
typedef struct {
    const cd_pressure *pr;
    double r, lam, area, v_c, n, q_j; /* q_j = heat released, 0 = motored */
} cycle;

/* [H] eq. 9.25 solved for dp: with the polytropic exponent n standing for
 * the ratio of specific heats (wall heat loss lumped into n),
 * dp/dth = ((n - 1) / V) dQ/dth - n (p / V) dV/dth.  Without heat it is
 * p V^n = const exactly.  The equation is linear in p: dp/dth = a - b p
 * with a = (n - 1) dQ/dth / V and b = n (dV/dth) / V depending on the
 * angle alone, so one evaluation of the geometry and the heat release
 * serves every stage of RK4 at that angle. */
typedef struct {
    double th_rad, a, b;
} node;

static node cycle_node(const cycle *cy, double th_rad)
{
    node q;
    double s = sin(th_rad), c = cos(th_rad);
    double root = sqrt(1.0 - cy->lam * cy->lam * s * s);
    /* excitation_piston_x_m and excitation_dx_dtheta_m with one sin and
     * cos (sin 2th / 2 = sin th cos th) */
    double x = cy->r * (1.0 - c) + cy->r * cy->lam * s * s / (1.0 + root);
    double dx = cy->r * (s + cy->lam * s * c / root);
    double v = cy->v_c + cy->area * x;
    double dq = 0.0;
    if (cy->q_j > 0.0) {
        dq = cy->q_j * excitation_wiebe_rate_per_rad(cy->pr, th_rad / DEG);
    }
    q.th_rad = th_rad;
    q.a = (cy->n - 1.0) * dq / v;
    q.b = cy->n * cy->area * dx / v;
    return q;
}

/* Classical RK4 from th0 to th1 (rad) in equal sub-steps no longer than h;
 * the nodes are the steps' ends and midpoints, *at the one at th0 on entry
 * (evaluated if it is not) and the one at th1 on return. */
static double cycle_march(const cycle *cy, double th0, double th1, double p, double h,
                          node *at)
{
    double span = th1 - th0;
    int steps, k;
    double dt;
    if (!(span > 0.0)) {
        return p;
    }
    steps = (int)ceil(span / h);
    if (steps < 1) {
        steps = 1;
    }
    dt = span / (double)steps;
    if (at->th_rad != th0) {
        *at = cycle_node(cy, th0);
    }
    for (k = 0; k < steps; ++k) {
        double t = th0 + dt * (double)k;
        node mid = cycle_node(cy, t + 0.5 * dt);
        node end = cycle_node(cy, k + 1 == steps ? th1 : th0 + dt * (double)(k + 1));
        double k1 = at->a - at->b * p;
        double k2 = mid.a - mid.b * (p + 0.5 * dt * k1);
        double k3 = mid.a - mid.b * (p + 0.5 * dt * k2);
        double k4 = end.a - end.b * (p + dt * k3);
        p += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        *at = end;
    }
    return p;
}

/* Cylinder volume (m^3) at th_rad. */
static double cycle_volume_m3(const cycle *cy, double th_rad)
{
    return cy->v_c + cy->area * excitation_piston_x_m(cy->r, cy->lam, th_rad);
}

typedef struct {
    double th_deg; /* closed-cycle angle, -180..180 */
    int idx;       /* output index, -1 = breakpoint only */
} target;

static int target_cmp(const void *pa, const void *pb)
{
    const target *a = pa;
    const target *b = pb;
    if (a->th_deg < b->th_deg) {
        return -1;
    }
    if (a->th_deg > b->th_deg) {
        return 1;
    }
    return (a->idx > b->idx) - (a->idx < b->idx);
}

/* Smooth step from 1 (u <= 0) to 0 (u >= 1): half a cosine. */
static double blend_down(double u)
{
    if (u <= 0.0) {
        return 1.0;
    }
    if (u >= 1.0) {
        return 0.0;
    }
    return 0.5 * (1.0 + cos(PI * u));
}

/* The closed cycle of e at heat_load; returns the RK4 sub-step (rad) of
 * the burns: 0.02 deg, and at least 200 steps across the shortest burn, so
 * that RK4's error is far below what the tests resolve (on the Ruby 7.0
 * reference 2e-9 of the peak pressure against a 0.0025 deg integration:
 * tests/test_pressure_accuracy.c). */
static double cycle_setup(const cd_engine *e, double heat_load, cycle *cy)
{
    const cd_pressure *pr = &e->pressure;
    double h_rad, dur_min = 1e9;
    int j;
    cy->pr = pr;
    cy->r = e->crank_radius_m;
    cy->lam = exc_lambda(e);
    cy->area = exc_piston_area_m2(e);
    cy->v_c = excitation_swept_volume_m3(e) / (pr->compression_ratio - 1.0);
    cy->n = pr->polytropic_exponent;
    cy->q_j = (pr->model == CD_PRESSURE_WIEBE) ? heat_load * pr->heat_per_cycle_j : 0.0;
    if (cy->q_j > 0.0) {
        for (j = 0; j < pr->n_wiebe; ++j) {
            if (pr->wiebe_duration_deg[j] < dur_min) {
                dur_min = pr->wiebe_duration_deg[j];
            }
        }
    }
    h_rad = 0.02 * DEG;
    if (dur_min / 200.0 < 0.02) {
        h_rad = dur_min / 200.0 * DEG;
    }
    return h_rad;
}

/* RK4's sub-step after the nominal end of every burn (deg), where the
 * right-hand side is smooth and slow: the expansion and the Wiebe tails. */
#define CYCLE_TAIL_STEP_DEG 0.25

/* The closed cycle from intake valve closing (BDC, -180 deg) at p_in:
 * exact (p V^n = const) up to the first burn's start, or throughout when
 * no heat is released; from there marched by RK4 through every requested
 * angle (and the kinks: the start of each burn) to exhaust valve opening
 * (BDC, 180 deg): p_pa of the angles in the closed cycle, and *p_evo. */
static int closed_cycle(const cd_engine *e, const cycle *cy, double h_rad, int n,
                        const double *angle_deg, double p_in, double *p_pa,
                        double *p_evo, cd_err *err)
{
    const cd_pressure *pr = &e->pressure;
    target *tg = malloc(((size_t)n + 3u) * sizeof *tg);
    double p, th_prev, th_heat_deg = 1e9, th_burnt_deg = -1e9, v_ivc = cycle_volume_m3(cy, -180.0 * DEG);
    node at = {NAN, 0.0, 0.0}; /* no node yet */
    int i, j, nt = 0;
    if (tg == NULL) {
        return cd_err_set(err, e->path, 0, "", "out of memory");
    }
    for (i = 0; i < n; ++i) {
        double a = exc_wrap720_deg(angle_deg[i]);
        if (a <= 180.0) {
            tg[nt].th_deg = a;
            tg[nt++].idx = i;
        } else if (a >= 540.0) {
            tg[nt].th_deg = a - 720.0;
            tg[nt++].idx = i;
        }
    }
    if (cy->q_j > 0.0) {
        for (j = 0; j < pr->n_wiebe; ++j) {
            tg[nt].th_deg = pr->wiebe_start_deg[j];
            tg[nt++].idx = -1;
            th_heat_deg = fmin(th_heat_deg, pr->wiebe_start_deg[j]);
            th_burnt_deg = fmax(th_burnt_deg, pr->wiebe_start_deg[j] + pr->wiebe_duration_deg[j]);
        }
    }
    tg[nt].th_deg = 180.0;
    tg[nt++].idx = -2; /* sorts after any output at exactly 180 */
    qsort(tg, (size_t)nt, sizeof *tg, target_cmp);
    p = p_in;
    th_prev = -180.0;
    for (j = 0; j < nt; ++j) {
        if (tg[j].th_deg <= th_heat_deg) {
            /* no heat released yet: the exact p V^n = p_in V_ivc^n */
            p = p_in * pow(v_ivc / cycle_volume_m3(cy, tg[j].th_deg * DEG), cy->n);
        } else {
            double h = th_prev >= th_burnt_deg ? fmax(h_rad, CYCLE_TAIL_STEP_DEG * DEG) : h_rad;
            p = cycle_march(cy, th_prev * DEG, tg[j].th_deg * DEG, p, h, &at);
        }
        th_prev = tg[j].th_deg;
        if (tg[j].idx >= 0) {
            p_pa[tg[j].idx] = p;
        } else if (tg[j].idx == -2) {
            *p_evo = p;
        }
    }
    free(tg);
    return 0;
}

/* Gas exchange.  The exhaust valve opens at BDC (180 deg): the cylinder
 * blows down to exhaust pressure, modelled as a half-cosine blend over
 * CD_EXC_BLOWDOWN_DEG after BDC (near BDC dV/dth is small, so the blend
 * costs little work, and the pressure stays continuous: no step to spread
 * 1/q harmonics over every order).  Exhaust stroke at p_ex; a second
 * half-cosine over the valve overlap, centred on gas-exchange TDC (360
 * deg), hands over to p_in; intake stroke at p_in up to IVC at BDC (540
 * deg), where the closed cycle starts from p_in. */
static void gas_exchange(int n, const double *angle_deg, double p_in, double p_ex,
                         double p_evo, double *p_pa)
{
    int i;
    for (i = 0; i < n; ++i) {
        double a = exc_wrap720_deg(angle_deg[i]);
        if (a > 180.0 && a < 540.0) {
            double ov0 = 360.0 - 0.5 * CD_EXC_OVERLAP_DEG;
            if (a < 180.0 + CD_EXC_BLOWDOWN_DEG) {
                p_pa[i] = p_ex + (p_evo - p_ex) *
                                     blend_down((a - 180.0) / CD_EXC_BLOWDOWN_DEG);
            } else if (a <= ov0) {
                p_pa[i] = p_ex;
            } else if (a >= ov0 + CD_EXC_OVERLAP_DEG) {
                p_pa[i] = p_in;
            } else {
                p_pa[i] = p_in + (p_ex - p_in) * blend_down((a - ov0) / CD_EXC_OVERLAP_DEG);
            }
        }
    }
}

int excitation_pressure_at(const cd_engine *e, double gas_load,
                           double heat_load, int n, const double *angle_deg,
                           double *p_pa, cd_err *err)
{
    const cd_pressure *pr = &e->pressure;
    cycle cy;
    int i;
    double p_in, p_ex, p_evo = 0.0, h_rad;

    if (exc_check_pressure(e, err) != 0 || exc_check_load(e, "load", gas_load, err) != 0 ||
        exc_check_load(e, "load", heat_load, err) != 0) {
        return -1;
    }
    if (n < 1 || n > CD_EXC_MAX_POINTS) {
        return cd_err_set(err, e->path, 0, "points", "need 1..%d angles", CD_EXC_MAX_POINTS);
    }
    for (i = 0; i < n; ++i) {
        if (!isfinite(angle_deg[i])) {
            return cd_err_set(err, e->path, 0, "crank_angle_deg", "angle %d not finite", i);
        }
    }

    /* Manifold pressures at part load: straight line from ambient (no
     * boost, no back pressure) at zero load to the full-load values. */
    p_in = CD_EXC_P_AMBIENT_PA + gas_load * (pr->intake_pressure_pa - CD_EXC_P_AMBIENT_PA);
    p_ex = CD_EXC_P_AMBIENT_PA + gas_load * (pr->exhaust_pressure_pa - CD_EXC_P_AMBIENT_PA);
    h_rad = cycle_setup(e, heat_load, &cy);
    if (closed_cycle(e, &cy, h_rad, n, angle_deg, p_in, p_pa, &p_evo, err) != 0) {
        return -1;
    }
    gas_exchange(n, angle_deg, p_in, p_ex, p_evo, p_pa);

    /* Measured trace at full load; part load between the motored curve (at
     * the same manifold pressures) and the trace.  Written as a convex
     * combination so that heat_load = 1 returns the trace exactly. */
    if (pr->model == CD_PRESSURE_TRACE) {
        for (i = 0; i < n; ++i) {
            p_pa[i] = (1.0 - heat_load) * p_pa[i] +
                      heat_load * excitation_trace_pa(pr, angle_deg[i]);
        }
    }
    return 0;
}

/* The boost law: the full-load intake manifold pressure at speed, linear
 * between the description's points and clamped at the ends, as a fraction
 * of full boost (p(n) - p_amb) / (p_full - p_amb).  Without a law the
 * engine has full boost at every speed (fraction 1). */
double excitation_boost_fraction(const cd_engine *e, double speed_rpm)
{
    const cd_pressure *pr = &e->pressure;
    int n = pr->n_boost, i;
    double p;
    if (n <= 0 || !(pr->intake_pressure_pa > CD_EXC_P_AMBIENT_PA)) {
        return 1.0;
    }
    if (n == 1 || !(speed_rpm > pr->boost_rpm[0])) {
        p = pr->boost_intake_pa[0];
    } else if (speed_rpm >= pr->boost_rpm[n - 1]) {
        p = pr->boost_intake_pa[n - 1];
    } else {
        for (i = 1; i < n - 1 && speed_rpm >= pr->boost_rpm[i]; ++i) {
        }
        p = pr->boost_intake_pa[i - 1] + (pr->boost_intake_pa[i] - pr->boost_intake_pa[i - 1]) *
                                             (speed_rpm - pr->boost_rpm[i - 1]) /
                                             (pr->boost_rpm[i] - pr->boost_rpm[i - 1]);
    }
    return (p - CD_EXC_P_AMBIENT_PA) / (pr->intake_pressure_pa - CD_EXC_P_AMBIENT_PA);
}

double excitation_gas_load(const cd_engine *e, double speed_rpm, double engine_load)
{
    return engine_load * excitation_boost_fraction(e, speed_rpm);
}

/* A cylinder at manifold fraction gas_load and heat engine_load (or 0 when
 * it misfires) on the uniform grid of its own cycle. */
static int cylinder_pressure(const cd_engine *e, double gas_load, double engine_load,
                             int fires, int n, double *p_pa, cd_err *err)
{
    double *ang;
    int i, rc;
    if (n < 1 || n > CD_EXC_MAX_POINTS) {
        return cd_err_set(err, e->path, 0, "points", "need 1..%d points", CD_EXC_MAX_POINTS);
    }
    ang = malloc((size_t)n * sizeof *ang);
    if (ang == NULL) {
        return cd_err_set(err, e->path, 0, "", "out of memory");
    }
    for (i = 0; i < n; ++i) {
        ang[i] = 720.0 * (double)i / (double)n;
    }
    rc = excitation_pressure_at(e, gas_load, fires ? engine_load : 0.0, n, ang, p_pa, err);
    free(ang);
    return rc;
}

int excitation_cylinder_pressure_loads(const cd_engine *e, double gas_load, double heat_load,
                                       int n, double *p_pa, cd_err *err)
{
    if (exc_check_load(e, "load", gas_load, err) != 0) {
        return -1;
    }
    return cylinder_pressure(e, gas_load, heat_load, heat_load > 0.0, n, p_pa, err);
}

/* A misfiring cylinder is motored at the manifold pressures of the
 * engine's operating point, not at ambient: the turbocharger keeps
 * feeding it (Heywood, Internal Combustion Engine Fundamentals 1988, sec.
 * 13.2: the motored engine's pressure follows its intake pressure;
 * p V^n = const from the intake pressure at inlet valve closing). */
int excitation_cylinder_pressure(const cd_engine *e, double engine_load, int fires, int n,
                                 double *p_pa, cd_err *err)
{
    return cylinder_pressure(e, engine_load, engine_load, fires, n, p_pa, err);
}

int excitation_cylinder_pressure_at_speed(const cd_engine *e, double speed_rpm,
                                          double engine_load, int fires, int n, double *p_pa,
                                          cd_err *err)
{
    if (exc_check_load(e, "load", engine_load, err) != 0) {
        return -1;
    }
    return cylinder_pressure(e, excitation_gas_load(e, speed_rpm, engine_load), engine_load,
                             fires, n, p_pa, err);
}

int excitation_brake_power_w(const cd_engine *e, double speed_rpm, double engine_load,
                             double *power_w, cd_err *err)
{
    double w;
    if (excitation_indicated_work(e, excitation_gas_load(e, speed_rpm, engine_load), engine_load,
                                  &w, err) != 0) {
        return -1;
    }
    /* one cycle per two revolutions of a four-stroke */
    *power_w = e->mech_efficiency * (double)e->n_cyl * w * speed_rpm / 120.0;
    return 0;
}

int excitation_pressure(const cd_engine *e, double load, int n, double *p_pa,
                        cd_err *err)
{
    return excitation_cylinder_pressure(e, load, 1, n, p_pa, err);
}

/* W = closed integral of p dV, on a 0.05 deg grid, trapezoidal in V:
 * sum (p_i + p_i+1) / 2 (V_i+1 - V_i) around the cycle.  With the pressure
 * continuous and piecewise smooth the error is O(h^2), far below 0.01 %. */
int excitation_indicated_work(const cd_engine *e, double gas_load,
                              double heat_load, double *work_j, cd_err *err)
{
    const int n = 14400;
    double *ang, *p;
    double w = 0.0, area, lam, r, vc;
    int i;
    ang = malloc(2u * (size_t)n * sizeof *ang);
    if (ang == NULL) {
        return cd_err_set(err, e->path, 0, "", "out of memory");
    }
    p = ang + n;
    for (i = 0; i < n; ++i) {
        ang[i] = 720.0 * (double)i / (double)n;
    }
    if (excitation_pressure_at(e, gas_load, heat_load, n, ang, p, err) != 0) {
        free(ang);
        return -1;
    }
    area = exc_piston_area_m2(e);
    lam = exc_lambda(e);
    r = e->crank_radius_m;
    vc = excitation_swept_volume_m3(e) / (e->pressure.compression_ratio - 1.0);
    for (i = 0; i < n; ++i) {
        int k = (i + 1) % n;
        double v0 = vc + area * excitation_piston_x_m(r, lam, ang[i] * DEG);
        double v1 = vc + area * excitation_piston_x_m(r, lam, (k == 0 ? 720.0 : ang[k]) * DEG);
        w += 0.5 * (p[i] + p[k]) * (v1 - v0);
    }
    free(ang);
    *work_j = w;
    return 0;
}

