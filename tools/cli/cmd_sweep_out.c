/* cmd_sweep_out.c - the outputs of `crankdamp sweep`: the CSV columns, the
 * --criticals table, the design warnings, the plot (the command:
 * cmd_sweep.c; shared: cmd_sweep_shared.h). */
#include "cmd_sweep_shared.h"

#include "cli_plot.h"

#include "cli.h"
#include "eigen.h"
#include "oil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int has_safety(const cd_engine *e)
{
    return e->material.fatigue_limit_pa > 0.0;
}

void sweep_out_csv_header(const run *x, FILE *f)
{
    const cd_engine *e = x->e;
    int i, cs, k;
    fprintf(f, "speed_rpm,load,nose_amp_rad,");
    if (x->two) {
        fprintf(f, "nose_amp_no_ring_rad,reduction_pct,");
    }
    fprintf(f, "nose_twist_amp_rad,max_stress_pa,");
    if (x->two) {
        fprintf(f, "max_stress_no_ring_pa,damper_power_w,oil_temp_degc,temp_rise_degc,"
                   "damper_coef_nms_per_rad,thermal_iter,");
    }
    fprintf(f, "crank_twist_nose_flywheel_amp_rad");
    if (x->two) {
        fprintf(f, ",crank_twist_nose_flywheel_no_ring_amp_rad");
    }
    for (cs = 0; cs < 1 + x->two; ++cs) {
        const char *sfx = cs ? "_no_ring" : "";
        for (i = 0; i < e->n_mass; ++i) {
            fprintf(f, ",%s%s_amp_rad,%s%s_twist_amp_rad", e->mass[i].name, sfx, e->mass[i].name, sfx);
        }
        for (i = 0; i < e->n_conn; ++i) {
            if (e->conn[i].kind == CD_CONN_VISCOUS) {
                continue;
            }
            fprintf(f, ",%s%s_torque_amp_nm,%s%s_stress_amp_pa", e->conn[i].name, sfx,
                    e->conn[i].name, sfx);
            if (cs == 0 && has_safety(e)) {
                fprintf(f, ",%s_safety", e->conn[i].name);
            }
        }
    }
    for (k = 0; k < x->n_orders; ++k) {
        fprintf(f, ",nose_order_%g_amp_rad", 0.5 * (double)(k + 1));
    }
    fputc('\n', f);
}

size_t sweep_out_row_max(const run *x)
{
    /* at most 4 numbers per mass and case, 5 per section, one per order and
     * 20 more, each within 32 characters with its comma (sweep_fmt_g), and
     * the three fixed-point numbers' room beyond that (%.3f, %.4f of a
     * double: at most 309 digits before the point) */
    const cd_engine *e = x->e;
    return 32 * (size_t)(20 + 8 * e->n_mass + 10 * e->n_conn + x->n_orders) + 3 * 330 + 16;
}

void sweep_out_summary(const run *x, const sweep_result *r, int p)
{
    sweep_summary *sm = &x->sum[p];
    int i, k;
    for (i = 0; x->crit != NULL && i < 2; ++i) {
        for (k = 0; k < x->n_orders; ++k) {
            OAMP(x, p, i, k) = i <= x->two ? r->order_amp_rad[i][k] : NAN;
            OSTR(x, p, i, k) = i <= x->two ? r->order_stress_pa[i][k] : NAN;
        }
    }
    sm->speed_rpm = r->speed_rpm;
    sm->oil_temp_degc = r->oil_temp_degc;
    sm->temp_clamped = r->temp_clamped;
    for (i = 0; i < 1 + x->two; ++i) {
        sm->nose_amp_rad[i] = r->angle_amp_rad[i][x->nose];
        sm->max_stress_pa[i] = r->max_stress_pa[i];
    }
    for (i = 0; i < x->e->n_conn; ++i) {
        sm->stress_amp_pa[i] = r->stress_amp_pa[0][i];
    }
}

/* ",%.{prec}g" (lead: the comma) or "%.{prec}g" at p */
static char *num(char *p, double v, int prec, int lead)
{
    if (lead) {
        *p++ = ',';
    }
    return p + sweep_fmt_g(p, v, prec);
}

/* the columns of one case that follow the first columns: per mass, per section */
static char *row_case(const run *x, const sweep_result *r, int cs, char *p)
{
    const cd_engine *e = x->e;
    int i;
    for (i = 0; i < e->n_mass; ++i) {
        if (isnan(r->angle_amp_rad[cs][i])) {
            *p++ = ',';
            *p++ = ',';
        } else {
            p = num(p, r->angle_amp_rad[cs][i], 6, 1);
            p = num(p, r->twist_amp_rad[cs][i], 6, 1);
        }
    }
    for (i = 0; i < e->n_conn; ++i) {
        if (e->conn[i].kind == CD_CONN_VISCOUS) {
            continue;
        }
        p = num(p, r->torque_amp_nm[cs][i], 6, 1);
        *p++ = ',';
        if (!isnan(r->stress_amp_pa[cs][i])) {
            p = num(p, r->stress_amp_pa[cs][i], 6, 0);
        }
        if (cs == 0 && has_safety(e)) {
            *p++ = ',';
            if (!isnan(r->stress_amp_pa[cs][i]) && r->stress_amp_pa[cs][i] > 0.0) {
                p = num(p, e->material.fatigue_limit_pa / r->stress_amp_pa[cs][i], 4, 0);
            }
        }
    }
    return p;
}

/* The row of one speed, the text fprintf("%.6g" ...) would write, formed at
 * p by sweep_fmt_g. */
char *sweep_out_csv_row(const run *x, const sweep_result *r, char *p)
{
    const cd_engine *e = x->e;
    int cs, k;
    p = num(p, r->speed_rpm, 6, 0);
    p = num(p, r->load, 4, 1);
    p = num(p, r->angle_amp_rad[0][x->nose], 6, 1);
    *p++ = ',';
    if (x->two) {
        double none = r->angle_amp_rad[1][e->damper.housing];
        p = num(p, none, 6, 0);
        p += sprintf(p, ",%.3f,", 100.0 * (1.0 - r->angle_amp_rad[0][e->damper.housing] / none));
    }
    p = num(p, r->twist_amp_rad[0][x->nose], 6, 0);
    p = num(p, r->max_stress_pa[0], 6, 1);
    *p++ = ',';
    if (x->two) {
        p = num(p, r->max_stress_pa[1], 6, 0);
        p = num(p, r->power_w, 6, 1);
        p += sprintf(p, ",%.4f,%.4f", r->oil_temp_degc, r->oil_temp_degc - x->o->air);
        p = num(p, r->link_c_nms_per_rad, 6, 1);
        p += sprintf(p, ",%d,", r->thermal_iter);
    }
    p = num(p, r->crank_twist_amp_rad[0], 6, 0);
    if (x->two) {
        p = num(p, r->crank_twist_amp_rad[1], 6, 1);
    }
    for (cs = 0; cs < 1 + x->two; ++cs) {
        p = row_case(x, r, cs, p);
    }
    for (k = 0; k < x->n_orders; ++k) {
        p = num(p, r->housing_order_amp_rad[k], 6, 1);
    }
    *p++ = '\n';
    return p;
}

/* Design warnings: never silent. */
void sweep_out_warnings(const run *x)
{
    const cd_engine *e = x->e;
    int i, p;
    if (x->two && e->oil.max_temp_degc > 0.0) {
        int n_over = 0, worst = 0, first = -1, last = -1;
        for (p = 0; p < x->n_pt; ++p) {
            if (x->sum[p].oil_temp_degc > e->oil.max_temp_degc) {
                ++n_over;
                first = first < 0 ? p : first;
                last = p;
            }
            if (x->sum[p].oil_temp_degc > x->sum[worst].oil_temp_degc) {
                worst = p;
            }
        }
        if (n_over > 0) {
            fprintf(stderr,
                    "%s: warning: steady oil temperature above the oil's limit max_temp_degc %g degC "
                    "at %d speeds between %g and %g rpm (highest %.1f degC at %g rpm)\n",
                    e->path, e->oil.max_temp_degc, n_over, x->sum[first].speed_rpm,
                    x->sum[last].speed_rpm, x->sum[worst].oil_temp_degc, x->sum[worst].speed_rpm);
        }
        for (p = 0; p < x->n_pt; ++p) {
            if (x->sum[p].temp_clamped) {
                fprintf(stderr, "%s: warning: no heat balance below %g degC at %g rpm (oil temperature clamped)\n",
                        e->path, (double)CD_VISC_T_MAX_DEGC, x->sum[p].speed_rpm);
                break;
            }
        }
    }
    if (!(e->material.allowable_stress_pa > 0.0)) {
        return;
    }
    for (i = 0; i < e->n_conn; ++i) {
        /* the criterion of the core's CD_FLAG_OVER_STRESS: the alternating
         * nominal stress (the amplitude over the section's stress factor) */
        const double k = e->conn[i].stress_factor;
        int n_over = 0, worst = -1, first = -1, last = -1;
        for (p = 0; p < x->n_pt; ++p) {
            double s = x->sum[p].stress_amp_pa[i] / k;
            if (isnan(s) || !(s > e->material.allowable_stress_pa)) {
                continue;
            }
            ++n_over;
            first = first < 0 ? p : first;
            last = p;
            if (worst < 0 || s > x->sum[worst].stress_amp_pa[i]) {
                worst = p;
            }
        }
        if (n_over > 0) {
            fprintf(stderr,
                    "%s: warning: section '%s' alternating nominal stress above the allowable "
                    "allowable_stress_pa %.4g MPa%s at %d speeds between %g and %g rpm "
                    "(highest %.4g MPa at %g rpm)\n",
                    e->path, e->conn[i].name, e->material.allowable_stress_pa / 1e6,
                    x->two ? " with the damper" : "", n_over, x->sum[first].speed_rpm,
                    x->sum[last].speed_rpm, x->sum[worst].stress_amp_pa[i] / k / 1e6,
                    x->sum[worst].speed_rpm);
        }
    }
}

/* The critical speeds: per order, the interior peaks over speed without the ring. */
int sweep_out_criticals(const run *x, FILE *f, cd_err *err)
{
    const cd_engine *e = x->e;
    cd_model *m = calloc(1, sizeof *m);
    double w2[CD_MAX_MASS], *phi = malloc(CD_MAX_MASS * CD_MAX_MASS * sizeof *phi);
    int k, p, cs = x->two ? 1 : 0;
    if (m == NULL || phi == NULL) {
        free(m);
        free(phi);
        return cd_err_set(err, "", 0, "", "out of memory");
    }
    if (model_build(e, CD_RING_NONE, 0.0, m, err) != 0 ||
        eigen_solve(m->n, m->k_nm_per_rad, m->j_kgm2, w2, phi) != 0) {
        free(m);
        free(phi);
        return err->msg[0] ? -1 : cd_err_set(err, e->path, 0, "", "eigen-analysis failed");
    }
    fprintf(f, "order,speed_rpm,mode,natural_freq_hz,nose_amp_no_ring_rad,stress_no_ring_pa");
    if (x->two) {
        fprintf(f, ",speed_with_ring_rpm,nose_amp_rad,stress_pa");
    }
    fputc('\n', f);
    for (k = 0; k < x->n_orders; ++k) {
        double q = 0.5 * (double)(k + 1);
        for (p = 1; p + 1 < x->n_pt; ++p) {
            const double *a0 = &OAMP(x, p - 1, cs, k);
            double a = OAMP(x, p, cs, k);
            double f_hz = q * x->sum[p].speed_rpm / 60.0, best = HUGE_VAL;
            int mode = 0, r, pw, qq;
            if (!(a > *a0 && a >= OAMP(x, p + 1, cs, k))) {
                continue;
            }
            for (r = 0; r < m->n; ++r) {
                double d = fabs(sqrt(w2[r]) / (2.0 * CD_PI) - f_hz);
                if (d < best) {
                    best = d;
                    mode = r;
                }
            }
            fprintf(f, "%g,%.6g,%d,%.5g,%.6g,%.6g", q, x->sum[p].speed_rpm, mode,
                    sqrt(w2[mode]) / (2.0 * CD_PI), a, OSTR(x, p, cs, k));
            if (x->two) {
                pw = p;
                for (qq = 0; qq < x->n_pt; ++qq) {
                    if (fabs(x->sum[qq].speed_rpm - x->sum[p].speed_rpm) <= 0.15 * x->sum[p].speed_rpm &&
                        OAMP(x, qq, 0, k) > OAMP(x, pw, 0, k)) {
                        pw = qq;
                    }
                }
                fprintf(f, ",%.6g,%.6g,%.6g", x->sum[pw].speed_rpm, OAMP(x, pw, 0, k),
                        OSTR(x, pw, 0, k));
            }
            fputc('\n', f);
        }
    }
    free(m);
    free(phi);
    return 0;
}

/* The plot: nose amplitude and largest stress, with and without the ring
 * (the data inline in the script; cli_plot writes beside png and renames). */
int sweep_out_plot(const run *x, const char *png)
{
    const char *with = x->two ? "with damper" : "as described";
    char *script = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&script, &len);
    int p, rc;
    if (mem == NULL) {
        fprintf(stderr, "crankdamp sweep: out of memory\n");
        return -1;
    }
    fprintf(mem, "set terminal pngcairo size 900,700\nset output \"@OUT@\"\nset grid\n"
                 "set multiplot layout 2,1\n$d << EOD\n");
    for (p = 0; p < x->n_pt; ++p) {
        const sweep_summary *r = &x->sum[p];
        fprintf(mem, "%g %g %g %g %g\n", r->speed_rpm, r->nose_amp_rad[0],
                r->max_stress_pa[0] / 1e6, x->two ? r->nose_amp_rad[1] : NAN,
                x->two ? r->max_stress_pa[1] / 1e6 : NAN);
    }
    fprintf(mem, "EOD\nset title \"%s: steady torsional response\" noenhanced\n"
                 "set ylabel 'nose half peak-to-peak (rad)'\n"
                 "plot $d using 1:2 with lines lw 2 title '%s'%s\n"
                 "set title ''\nset xlabel 'engine speed (rpm)'\n"
                 "set ylabel 'largest section stress (MPa)'\n"
                 "plot $d using 1:3 with lines lw 2 title '%s'%s\nunset multiplot\n",
            x->e->name[0] ? x->e->name : "sweep", with,
            x->two ? ", $d using 1:4 with lines lw 2 title 'ring removed'" : "", with,
            x->two ? ", $d using 1:5 with lines lw 2 title 'ring removed'" : "");
    if (fclose(mem) != 0) {
        free(script);
        fprintf(stderr, "crankdamp sweep: out of memory\n");
        return -1;
    }
    rc = cli_plot("sweep", script, png);
    free(script);
    return rc;
}
