/* cmd_sweep.c - `crankdamp sweep`: steady forced response over speed, with
 * and without the damper ring, with the damper's thermal balance.
 *
 * The analysis is tools/physics/sweep.h (frequency domain, every order
 * 0.5 .. max_order with its phase; the ring as a rank-one update of the
 * shaft; the oil temperature from the fixed point of the heat balance
 *     (hA(rpm) + G_e) T = hA T_air + G_e T_engine + P(c(T)),
 * T_air the room air warmed by the engine (tools/FORMAT.md, [damper]),
 * by a safeguarded secant).  This command parses and solves every speed;
 * its outputs, written only once every speed is solved (the CSV, the
 * design warnings, the critical speeds and the plot), are cmd_sweep_out.c.
 */
#include "cli.h"
#include "cmd_sweep_shared.h"
#include "oil.h"
#include "sweep.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void sweep_details(FILE *out)
{
    fprintf(out,
            "CSV columns (with a [damper]; 'no_ring' = the ring removed):\n"
            "  speed_rpm, load, nose_amp_rad (half peak-to-peak angle of the damper\n"
            "  housing about the uniform mean rotation, as an encoder at the nose sees\n"
            "  it), nose_amp_no_ring_rad, reduction_pct (100 (1 - with / without)),\n"
            "  nose_twist_amp_rad (about the J-weighted mean angle of the shaft, ring\n"
            "  excluded), max_stress_pa, max_stress_no_ring_pa (largest nominal shear\n"
            "  stress x factor over the sections), damper_power_w, oil_temp_degc,\n"
            "  temp_rise_degc (over the room air), damper_coef_nms_per_rad, thermal_iter\n"
            "  (evaluations of the heat balance), crank_twist_nose_flywheel_amp_rad\n"
            "  and its _no_ring (nose minus flywheel: the damper housing, or\n"
            "  else the first mass on an elastic connection, minus the mass named\n"
            "  'flywheel', or else the load mass, or else the last mass),\n"
            "  then per mass M: M_amp_rad, M_twist_amp_rad (and _no_ring), per section\n"
            "  S: S_torque_amp_nm, S_stress_amp_pa, S_safety (fatigue_limit_pa / stress,\n"
            "  with the ring) (and _no_ring), then nose_order_Q_amp_rad for every order Q.\n"
            "Without a [damper] (or with --no-damper) there are no _no_ring, damper,\n"
            "oil or reduction columns and the nose columns are those of the nose mass\n"
            "above: the one case is the shaft as described (a bare CSV's viscous link\n"
            "keeps its coefficient; --no-damper removes the ring).\n"
            "Every amplitude is half of max - min over the 720-deg cycle.\n"
            "--torque MASS:AMP_NM adds at mass MASS (name or 0-based index) the torque\n"
            "AMP_NM sin(q th) at every order q = 0.5 .. max_order (phase 0 at th = 0),\n"
            "on top of the cylinders if any: the way to sweep a description without them.\n"
            "--criticals prints, instead of the CSV, per order the speeds where the\n"
            "order's nose amplitude without the ring peaks inside the range, the mode\n"
            "(nearest natural frequency, ring removed, rigid-body mode 0), amplitude and\n"
            "largest section stress of that order alone at the peak without the ring and\n"
            "at the highest point of the same order with the ring within 15 %% of it.\n"
            "Warnings on stderr: the steady oil temperature above the oil's max_temp_degc,\n"
            "a section's alternating nominal stress (its amplitude over its stress\n"
            "factor) above the material's allowable_stress_pa.\n");
}


/* The speeds are solved in chunks of SWEEP_CHUNK, each started afresh (its
 * thermal fixed point started from the no-dissipation temperature, then
 * warm from the chunk's previous speed), so that the results do not depend
 * on how many threads share the chunks. */
#define SWEEP_CHUNK 64
#define SWEEP_MAX_THREADS 8

typedef struct {
    run *x;
    int part, n_parts;   /* this worker's share of the load interpolant */
    const cd_engine *e;
    const cmd_opts *o;
    const sweep_opts *so;
    sweep *s;            /* this worker's own */
    sweep_result *res1;  /* the results of one speed */
    char *text;          /* the rows of one chunk (with x->chunk_text) */
    pthread_mutex_t *lock;
    int *next_chunk, *failed;
    cd_err err;
    int rc;
} worker;

/* The CSV rows of chunk c, formed on the worker's thread (the text does not
 * depend on which one) row by row in its scratch w->text, then kept in a
 * block of their own size (a heap block, whose release at the end costs no
 * unmapping): into x->chunk_text[c]. */
static int chunk_keep(run *x, int c, const char *text, size_t len)
{
    char *buf = malloc(len > 0 ? len : 1);
    if (buf == NULL) {
        return -1;
    }
    memcpy(buf, text, len);
    x->chunk_text[c] = buf;
    x->chunk_len[c] = len;
    return 0;
}

static void *work(void *arg)
{
    worker *w = arg;
    w->rc = 0;
    for (;;) {
        char *q;
        int c, p;
        pthread_mutex_lock(w->lock);
        c = *w->failed ? -1 : (*w->next_chunk)++;
        pthread_mutex_unlock(w->lock);
        if (c < 0 || c * SWEEP_CHUNK >= w->x->n_pt) {
            break;
        }
        /* each speed's results in the worker's one, its summary and row
         * formed at once */
        q = w->text;
        sweep_restart(w->s);
        for (p = c * SWEEP_CHUNK; p < w->x->n_pt && p < (c + 1) * SWEEP_CHUNK; ++p) {
            sweep_result *rp = w->res1;
            if (sweep_point(w->s, w->o->from + (double)p * w->o->step, rp, &w->err) != 0) {
                w->rc = -1;
                break;
            }
            sweep_out_summary(w->x, rp, p);
            if (q != NULL) {
                q = sweep_out_csv_row(w->x, rp, q);
            }
        }
        if (w->rc == 0 && q != NULL && chunk_keep(w->x, c, w->text, (size_t)(q - w->text)) != 0) {
            cd_err_set(&w->err, "", 0, "", "out of memory");
            w->rc = -1;
        }
        if (w->rc != 0) {
            break;
        }
    }
    if (w->rc != 0) {
        pthread_mutex_lock(w->lock);
        *w->failed = 1;
        pthread_mutex_unlock(w->lock);
    }
    return w;
}

/* Phase 1: this worker's share of the pressure cycles of the load
 * interpolant (sweep_interp_part). */
static void *work_interp(void *arg)
{
    worker *w = arg;
    w->rc = sweep_interp_part(w->s, w->part, w->n_parts, &w->err);
    return w;
}

/* Runs fn on the nt workers (w[0] on this thread); the first failure into
 * err.  Returns -1 on failure. */
static int run_workers(worker *w, int nt, void *(*fn)(void *), cd_err *err)
{
    pthread_t tid[SWEEP_MAX_THREADS];
    int i, started = 1, rc = 0;
    for (i = 1; i < nt; ++i) {
        if (pthread_create(&tid[i], NULL, fn, &w[i]) != 0) {
            break;
        }
        started = i + 1;
    }
    for (i = started; i < nt; ++i) {
        fn(&w[i]); /* a thread refused: its share on this one */
    }
    fn(&w[0]);
    for (i = 1; i < started; ++i) {
        pthread_join(tid[i], NULL);
    }
    /* the first failure in speed order is the one reported */
    for (i = 0; i < nt; ++i) {
        if (w[i].rc != 0 && rc == 0) {
            *err = w[i].err;
            rc = -1;
        }
    }
    return rc;
}

/* Every speed, on as many threads as processors (at most
 * SWEEP_MAX_THREADS); s is the first worker's sweep. */
static int solve_all(run *x, const cd_engine *e, const cmd_opts *o, const sweep_opts *so, sweep *s,
                     cd_err *err)
{
    worker w[SWEEP_MAX_THREADS];
    pthread_mutex_t lock;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    int n_chunk = (x->n_pt + SWEEP_CHUNK - 1) / SWEEP_CHUNK, nt, i, j, next = 0, failed = 0, rc = 0;
    nt = ncpu < 1 ? 1 : (ncpu > SWEEP_MAX_THREADS ? SWEEP_MAX_THREADS : (int)ncpu);
    nt = nt > n_chunk ? n_chunk : nt;
    pthread_mutex_init(&lock, NULL);
    for (i = 0; i < nt; ++i) {
        memset(&w[i], 0, sizeof w[i]);
        w[i].x = x;
        w[i].e = e;
        w[i].o = o;
        w[i].so = so;
        w[i].lock = &lock;
        w[i].next_chunk = &next;
        w[i].failed = &failed;
        w[i].s = i == 0 ? s : sweep_new(e, so, &w[i].err);
        w[i].res1 = calloc(1, sizeof *w[i].res1);
        w[i].text = x->chunk_text != NULL ? malloc(SWEEP_CHUNK * sweep_out_row_max(x)) : NULL;
        if (w[i].s == NULL || w[i].res1 == NULL ||
            (x->chunk_text != NULL && w[i].text == NULL)) {
            free(w[i].res1);
            free(w[i].text);
            if (i == 0) {
                cd_err_set(err, "", 0, "", "out of memory");
                pthread_mutex_destroy(&lock);
                return -1;
            }
            if (w[i].s != NULL) {
                sweep_free(w[i].s);
            }
            nt = i; /* fewer workers: still correct */
            break;
        }
    }
    for (i = 0; i < nt; ++i) {
        w[i].part = i;
        w[i].n_parts = nt;
    }
    /* the load interpolant shared out (more than one speed: with one the
     * sweep asks for its load's cycle alone), then every worker has it all */
    if (x->n_pt > 1 && sweep_interp_needed(s, o->from, o->step, x->n_pt)) {
        rc = run_workers(w, nt, work_interp, err);
        for (i = 0; rc == 0 && i < nt; ++i) {
            for (j = 0; j < nt; ++j) {
                if (j != i) {
                    sweep_interp_merge(w[i].s, w[j].s);
                }
            }
        }
    }
    if (rc == 0) {
        rc = run_workers(w, nt, work, err);
    }
    for (i = 0; i < nt; ++i) {
        if (i > 0) {
            sweep_free(w[i].s);
        }
        free(w[i].res1);
        free(w[i].text);
    }
    pthread_mutex_destroy(&lock);
    return rc;
}

static int sweep_run(const cd_engine *e, const cmd_opts *o, const sweep_opts *so)
{
    run x;
    cd_err err;
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = NULL;
    sweep *s = NULL;
    int rc = CLI_EXIT_INPUT, p, n_chunk;

    memset(&x, 0, sizeof x);
    memset(&err, 0, sizeof err);
    x.e = e;
    x.o = o;
    x.two = e->damper.present && !o->no_damper;
    x.n_orders = so->n_orders;
    sweep_crank_ends(e, &x.nose, &x.fly);
    x.n_pt = (int)floor((o->to - o->from) / o->step + 1e-9) + 1;
    x.sum = calloc((size_t)x.n_pt, sizeof *x.sum);
    n_chunk = (x.n_pt + SWEEP_CHUNK - 1) / SWEEP_CHUNK;
    if (o->criticals) {
        x.crit = calloc((size_t)x.n_pt * 4u * (size_t)x.n_orders, sizeof *x.crit);
    } else {
        x.chunk_text = calloc((size_t)n_chunk, sizeof *x.chunk_text);
        x.chunk_len = calloc((size_t)n_chunk, sizeof *x.chunk_len);
    }
    s = sweep_new(e, so, &err);
    /* the header, or the --criticals table */
    mem = open_memstream(&buf, &len);
    if (s == NULL) {
        cd_err_print(&err, stderr);
        goto done;
    }
    if (x.sum == NULL || mem == NULL || (o->criticals && x.crit == NULL) ||
        (!o->criticals && (x.chunk_text == NULL || x.chunk_len == NULL))) {
        fprintf(stderr, "crankdamp: out of memory\n");
        goto done;
    }
    if (solve_all(&x, e, o, so, s, &err) != 0) {
        cd_err_print(&err, stderr);
        goto done;
    }
    if (o->criticals) {
        if (sweep_out_criticals(&x, mem, &err) != 0) {
            cd_err_print(&err, stderr);
            goto done;
        }
    } else {
        sweep_out_csv_header(&x, mem); /* then the rows the workers formed */
    }
    if (fclose(mem) != 0) {
        mem = NULL;
        fprintf(stderr, "crankdamp sweep: output failed\n");
        goto done;
    }
    mem = NULL;
    if (o->plot != NULL && sweep_out_plot(&x, o->plot) != 0) {
        goto done;
    }
    sweep_out_warnings(&x);
    /* everything formed: only now written */
    fwrite(buf, 1, len, stdout);
    for (p = 0; x.chunk_text != NULL && p < n_chunk; ++p) {
        fwrite(x.chunk_text[p], 1, x.chunk_len[p], stdout);
    }
    rc = CLI_EXIT_OK;
done:
    if (mem != NULL) {
        fclose(mem);
    }
    free(buf);
    for (p = 0; x.chunk_text != NULL && p < n_chunk; ++p) {
        free(x.chunk_text[p]);
    }
    free(x.chunk_text);
    free(x.chunk_len);
    free(x.crit);
    free(x.sum);
    sweep_free(s);
    return rc;
}

/* A:B:STEP */
static int parse_rpm(const char *t, cmd_opts *o)
{
    char a[64], b[64], c[64];
    const char *p1 = strchr(t, ':'), *p2 = p1 ? strchr(p1 + 1, ':') : NULL;
    if (p1 == NULL || p2 == NULL || strchr(p2 + 1, ':') != NULL || (size_t)(p1 - t) >= sizeof a ||
        (size_t)(p2 - p1 - 1) >= sizeof b || strlen(p2 + 1) >= sizeof c) {
        return -1;
    }
    memcpy(a, t, (size_t)(p1 - t));
    a[p1 - t] = '\0';
    memcpy(b, p1 + 1, (size_t)(p2 - p1 - 1));
    b[p2 - p1 - 1] = '\0';
    strcpy(c, p2 + 1);
    if (cli_to_double(a, &o->from) != 0 || cli_to_double(b, &o->to) != 0 ||
        cli_to_double(c, &o->step) != 0 || !(o->step > 0.0)) {
        return -1;
    }
    o->have_from = o->have_to = o->have_step = 1;
    return 0;
}

#define SWEEP_MAX_SPEEDS 100000 /* speeds of one sweep, at most */

/* --torque MASS:AMP_NM into so; CLI_PARSED, or the usage error's status
 * (printed). */
static int parse_torque(const cli_command *cmd, const cmd_opts *o, const cd_engine *e, sweep_opts *so)
{
    int rc = cli_torque_mass(o->torque, e, &so->torque_mass, &so->torque_amp_nm);
    if (rc == -1) {
        return cli_usage_error(cmd, "--torque", "'%s' is not MASS:AMP_NM", o->torque);
    }
    if (rc != 0) {
        return cli_usage_error(cmd, "--torque", "no shaft mass '%.*s' in %s",
                               (int)(strrchr(o->torque, ':') - o->torque), o->torque, o->file);
    }
    return CLI_PARSED;
}

/* After cli_parse: --rpm, the description, the analysis' options, the
 * checks against the description, the run. */
static int sweep_parsed(const cli_command *cmd, cmd_opts *o)
{
    sweep_opts so;
    cd_engine *e;
    int rc;

    if (o->rpm != NULL && parse_rpm(o->rpm, o) != 0) {
        return cli_usage_error(cmd, "--rpm", "'%s' is not A:B:STEP with STEP > 0", o->rpm);
    }
    e = cli_load_engine(o->file);
    if (e == NULL) {
        return CLI_EXIT_INPUT;
    }
    memset(&so, 0, sizeof so);
    so.load = o->have_load ? o->load : -1.0;
    so.misfire = o->misfire;
    so.torque_mass = -1;
    so.air_degc = o->air;
    so.engine_degc = o->eng;
    so.no_ring = o->no_damper;
    so.n_orders = (int)floor(2.0 * e->max_order + 0.5);
    if (so.n_orders > CD_RESP_MAX_ORDERS) {
        so.n_orders = CD_RESP_MAX_ORDERS;
    }
    rc = CLI_PARSED;
    if (o->torque != NULL) {
        rc = parse_torque(cmd, o, e, &so);
    }
    if (rc != CLI_PARSED) {
        /* usage error already printed */
    } else if (e->n_cyl < 1 && o->torque == NULL) {
        fprintf(stderr, "%s: cylinders: sweep needs an excitation: this description has no "
                        "cylinders (add [engine] cylinders and [pressure], or give --torque MASS:AMP_NM)\n",
                o->file);
        rc = CLI_EXIT_INPUT;
    } else if (o->misfire > e->n_cyl) {
        rc = cli_usage_error(cmd, "--misfire", "cylinder %d, but the engine has %d cylinders",
                             o->misfire, e->n_cyl);
    } else {
        o->from = o->have_from ? o->from : e->speed_min_rpm;
        o->to = o->have_to ? o->to : e->speed_max_rpm;
        /* the speed count is set by the input: capped before any cast */
        rc = !(o->from > 0.0) || !(o->to >= o->from)
                 ? cli_usage_error(cmd, "--from", "need 0 < --from <= --to (from %g, to %g)",
                                   o->from, o->to)
             : !((o->to - o->from) / o->step < (double)SWEEP_MAX_SPEEDS)
                 ? cli_usage_error(cmd, "--step",
                                   "%g rpm gives more than %d speeds from %g to %g rpm",
                                   o->step, SWEEP_MAX_SPEEDS, o->from, o->to)
                 : sweep_run(e, o, &so);
    }
    free(e);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    cmd_opts o;
    const cli_option opt[] = {
        {.name = "--rpm", .metavar = "A:B:STEP", .kind = CLI_STRING, .dest = &o.rpm,
         .help = "speeds A to B by STEP (default: the description's\n"
                 "speed_min_rpm:speed_max_rpm:25)"},
        {.name = "--from", .metavar = "RPM", .kind = CLI_DOUBLE, .dest = &o.from,
         .flags = CLI_MIN_OPEN, .lo = 0.0, .count = &o.have_from,
         .help = "first speed (alias of --rpm's A)"},
        {.name = "--to", .metavar = "RPM", .kind = CLI_DOUBLE, .dest = &o.to,
         .flags = CLI_MIN_OPEN, .lo = 0.0, .count = &o.have_to,
         .help = "last speed (alias of --rpm's B)"},
        {.name = "--step", .metavar = "RPM", .kind = CLI_DOUBLE, .dest = &o.step,
         .flags = CLI_MIN_OPEN, .lo = 0.0, .count = &o.have_step,
         .help = "speed step (alias of --rpm's STEP; default 25)"},
        {.name = "--load", .metavar = "L", .kind = CLI_DOUBLE, .dest = &o.load,
         .flags = CLI_MIN | CLI_MAX, .lo = 0.0, .hi = 1.0, .count = &o.have_load,
         .help = "load at every speed (default: the [load] schedule,\n"
                 "full load without one)"},
        {.name = "--no-damper", .kind = CLI_FLAG, .dest = &o.no_damper,
         .help = "the ring removed only (no thermal balance)"},
        {.name = "--misfire", .metavar = "C", .kind = CLI_INT, .dest = &o.misfire,
         .flags = CLI_MIN | CLI_MAX, .lo = 1.0, .hi = CD_MAX_CYL,
         .help = "cylinder C does not fire"},
        {.name = "--torque", .metavar = "MASS:AMP_NM", .kind = CLI_STRING, .dest = &o.torque,
         .help = "AMP_NM sin(q th) at every order q at MASS (see below)"},
        {.name = "--criticals", .kind = CLI_FLAG, .dest = &o.criticals,
         .help = "print the critical speeds per order instead of the CSV"},
        {.name = "--plot", .metavar = "FILE.png", .kind = CLI_STRING, .dest = &o.plot,
         .help = "write a PNG (gnuplot) with and without the damper"},
        {.name = "--air-temp", .metavar = "T", .kind = CLI_DOUBLE, .dest = &o.air,
         .flags = CLI_MIN | CLI_MAX, .lo = CD_VISC_T_MIN_DEGC, .hi = CD_VISC_T_MAX_DEGC,
         .help = "degC of the room air (default 25); the damper's air\n"
                 "is warmer by [damper] air_heating_k_per_kw x brake kW"},
        {.name = "--engine-temp", .metavar = "T", .kind = CLI_DOUBLE, .dest = &o.eng,
         .flags = CLI_MIN | CLI_MAX, .lo = CD_VISC_T_MIN_DEGC, .hi = CD_VISC_T_MAX_DEGC,
         .help = "degC of the crank nose (default 85)"},
    };
    const cli_command cmd = {
        .name = "sweep",
        .synopsis = "FILE [--rpm A:B:STEP] [--load L] [--no-damper] [--misfire C]\n"
                    "[--torque MASS:AMP_NM] [--criticals] [--plot FILE.png]\n"
                    "[--air-temp T] [--engine-temp T] [--from RPM --to RPM --step RPM]",
        .about = "Steady forced response over the speed range (frequency domain, every\n"
                 "order 0.5 .. max_order with its phase), with the damper ring on its\n"
                 "viscous link and with the ring removed, and the damper's steady oil\n"
                 "temperature from its heat balance (dissipation, housing convection,\n"
                 "heat path from the engine).",
        .details = sweep_details,
        .opt = opt,
        .n_opt = (int)(sizeof opt / sizeof opt[0]),
        .file = &o.file,
    };
    int rc;

    memset(&o, 0, sizeof o);
    o.step = 25.0;
    o.air = 25.0;
    o.eng = 85.0;
    rc = cli_parse(&cmd, argc, argv);
    if (rc != CLI_PARSED) {
        return rc;
    }
    return sweep_parsed(&cmd, &o);
}
