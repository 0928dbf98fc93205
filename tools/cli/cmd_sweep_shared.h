/* cmd_sweep_shared.h - internal to tools/cli/cmd_sweep*.c: the options and
 * the results of a run, shared by the command (cmd_sweep.c: options, the
 * solve over speed) and its outputs (cmd_sweep_out.c: the CSV, the
 * --criticals table, the warnings, the plot). */
#ifndef CD_CMD_SWEEP_SHARED_H
#define CD_CMD_SWEEP_SHARED_H

#include "sweep.h"

#include <stdio.h>

/* The options of the command, as parsed. */
typedef struct {
    const char *file, *rpm, *torque, *plot;
    double from, to, step, load, air, eng;
    int have_from, have_to, have_step, have_load, misfire, no_damper, criticals;
} cmd_opts;

/* What the warnings and the plot read of one speed's results. */
typedef struct {
    double speed_rpm, oil_temp_degc;
    double nose_amp_rad[2], max_stress_pa[2];  /* with the ring, and without */
    double stress_amp_pa[CD_MAX_CONN];         /* with the ring (the first case) */
    int temp_clamped;
} sweep_summary;

typedef struct {
    const cd_engine *e;
    const cmd_opts *o;
    int n_pt, two, n_orders;
    int nose, fly;       /* the crank twist's masses (sweep_crank_ends) */
    /* every speed's summary, and with --criticals (else NULL) the nose's
     * amplitude and the largest section stress of every order in each case
     * (OAMP, OSTR) */
    sweep_summary *sum;
    double *crit;
    /* the CSV's rows of chunk c of the speeds (cmd_sweep.c: SWEEP_CHUNK),
     * formed by the worker that solved it; NULL: not formed (--criticals) */
    char **chunk_text;
    size_t *chunk_len;
} run;

/* the nose's amplitude and the largest section stress of order k in case cs
 * at speed p, of x->crit */
#define CRIT_AT(x, p, cs, what, k) \
    (x)->crit[(((size_t)(p) * 2u + (size_t)(cs)) * 2u + (what)) * (size_t)(x)->n_orders + (size_t)(k)]
#define OAMP(x, p, cs, k) CRIT_AT(x, p, cs, 0u, k)
#define OSTR(x, p, cs, k) CRIT_AT(x, p, cs, 1u, k)

/* The CSV's header line; the row of one speed written at p (room for
 * sweep_out_row_max bytes), its end returned. */
void sweep_out_csv_header(const run *x, FILE *f);
size_t sweep_out_row_max(const run *x);
char *sweep_out_csv_row(const run *x, const sweep_result *r, char *p);
/* The summary of r at speed p (and with x->crit its orders). */
void sweep_out_summary(const run *x, const sweep_result *r, int p);

/* printf("%.*g", prec, v) into out (32 bytes), the same text, faster
 * (cmd_sweep_fmt.c); returns its length. */
int sweep_fmt_g(char *out, double v, int prec);

/* Design warnings on stderr: the oil over its max_temp_degc (and a clamped
 * heat balance), a section over allowable_stress_pa. */
void sweep_out_warnings(const run *x);

/* The critical speeds (--criticals) into f; -1 with err set on failure. */
int sweep_out_criticals(const run *x, FILE *f, cd_err *err);

/* The PNG png by gnuplot; -1 (message on stderr) on failure. */
int sweep_out_plot(const run *x, const char *png);

#endif
