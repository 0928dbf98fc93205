/* gen_tables.h - from an engine description to the core's tables.
 *
 * gen_build computes everything in double precision (the real modal
 * shaft from ssm.h, the excitation tables from excitation.h, the oil and
 * heat tables from oil.h) and the fixed-point formats from a
 * frequency-domain worst case (response.h); gen_write emits it as C.
 * Nothing here steps the model: the core does that.
 */
#ifndef CD_GEN_TABLES_H
#define CD_GEN_TABLES_H

#include "cd_tables.h"
#include "oil.h"
#include "ssm.h"

#define CD_GEN_ANGLE_BITS CD_TABLE_ANGLE_BITS /* 512 points per 720 deg: 1.41 deg */
#define CD_GEN_N_LOAD 5          /* friction at loads 0, 0.25, 0.5, 0.75, 1 */
#define CD_GEN_GAS_ROWS CD_TABLE_GAS_ROWS_MAX
#define CD_GEN_N_CONV 24         /* convection table over 0 .. 1.25 x speed_max */
#define CD_GEN_N_SMA 17          /* SMA gap table over phase fraction 0..1 */
#define CD_GEN_ANGLE_N (1 << CD_GEN_ANGLE_BITS)
#define CD_GEN_MARGIN 4.0        /* signal head-room over the steady worst case */
#define CD_GEN_OVERSPEED 1.25    /* speed clamp over speed_max */
#define CD_GEN_HOLD_RATIO 100.0  /* lowest carried frequency over the rigid-body hold's corner */
#define CD_GEN_EXT_BITS 6        /* a format coarsens for the external torque by at most this */

typedef struct {
    double keep_hz;              /* < 0: default (2 x the top excitation frequency); 0: keep all */
    const char *ext_mass;        /* mass of the external torque input; NULL: the load mass */
    double ext_amp_nm;           /* > 0: a shaker of this amplitude ... */
    double ext_freq_hz;          /* ... and frequency enters the worst case */
    int shaker_only;             /* non-zero: the engine's own cases are left out */
    int health;                  /* non-zero: the health counters (oil ageing) on */
} cd_gen_options;

/* the shared formats of the external torque's envelope (gen_ext.c) */
enum {
    GEN_EXT_STATE, GEN_EXT_ANGLE, GEN_EXT_SPEED, GEN_EXT_TORQUE, GEN_EXT_STRESS, GEN_EXT_INPUT,
    GEN_EXT_N
};

typedef struct {
    char name[64];               /* C identifier stem, e.g. ruby70 */
    unsigned long long hash;
    char source[CD_PATH_LEN];    /* description path as given */
    cd_ssm ssm;                  /* real modal shaft (ring excluded) */
    cd_model model;              /* the shaft model (ring removed) */
    int n_cyl, n_input, n_section, has_damper;
    /* the ring the core couples through its film: the [damper]'s (oil:
     * c = eta(T) S), or without [damper] the one viscous ring link of the
     * CSV (constant c = its coefficient); -1 when has_damper is 0 */
    int ring_mass, housing_mass;  /* engine mass indices */
    int oil_damper;               /* 1: [damper] with oil; 0: constant link */
    double link_c_nms_per_rad;    /* the constant link's coefficient */
    int null_cylinder;            /* 1: no cylinders; the core's one input is 0 N m */
    int housing_dof, load_dof, ext_dof;
    char mass_name[CD_MAX_MASS][CD_NAME_LEN];
    char section_name[CD_MAX_CONN][CD_NAME_LEN];
    int section_a[CD_MAX_CONN], section_b[CD_MAX_CONN];
    double section_k[CD_MAX_CONN];
    double stress_per_torque[CD_MAX_CONN];
    /* the over-stress criterion (gen_stress.c): 16 / (pi d^3), and the
     * static torque of each section per N m of each cylinder's mean */
    double nominal_stress_per_torque[CD_MAX_CONN];
    double mean_gain[CD_MAX_CONN][CD_MAX_CYL], mean_gain_sum[CD_MAX_CONN];
    double housing_speed_gain;
    double bd_tab[CD_SSM_MAX_Z * CD_SSM_MAX_IN]; /* the core's bd: housing column A Bd_h */
    double ca_h[CD_MAX_MASS], cs_h[CD_MAX_MASS];  /* Ca Bd_h, Cs Bd_h */
    double keep_hz;
    double max_excitation_hz;

    uint32_t cyl_phase[CD_MAX_CYL];
    /* the gas torque of one cylinder at manifold fraction g and heat h:
     * row 0 + g row 1 + h row 2 + g h row 3 (n_gas rows: 3, or 4 when the
     * cross term is not zero, a measured trace) */
    int n_gas;
    double gas_torque[CD_GEN_GAS_ROWS][CD_GEN_ANGLE_N];
    double gas_mean[CD_GEN_GAS_ROWS];
    double friction_nm[CD_GEN_N_LOAD]; /* at the throws, over load */
    /* bound of a cylinder's input torque at any angle, fraction and speed
     * (the map's corners, the inertia at the speed clamp, the friction) */
    double cyl_input_peak_nm;
    /* the boost law: full-load manifold fraction at speed (1 point: 1) */
    int n_boost;
    double boost_rpm[CD_MAX_POINTS], boost_fraction[CD_MAX_POINTS];
    double boost_slope_per_rpm[CD_MAX_POINTS];
    double inertia_shape[CD_GEN_ANGLE_N];
    double gas_interp_err_rel;   /* worst midpoint interpolation error / peak */
    double rpm_to_phase;

    double ring_inertia_kgm2;
    double ring_step_per_inertia;
    double eta[CD_VISC_N_T];
    int n_visc;
    double visc_t0_degc, visc_step_degc;
    double visc_interp_err_rel;
    double shear_axial_m3;
    double shear_radial_m3[CD_GEN_N_SMA];
    double gap_radial_m[CD_GEN_N_SMA];
    int n_sma;
    double step_heat_k_per_w;    /* step_s / heat capacity */
    double conv_rpm0, conv_step_rpm;
    double conv_w_per_k[CD_GEN_N_CONV];
    double engine_conductance_w_per_k;
    double sma_as, sma_af, sma_ms, sma_mf;
    /* a Maxwell film: tau / (tau + step_s) at the viscosity table's nodes,
     * and tau at the two ends of the link coefficient's range (the worst
     * case's [0] hottest, [1] coldest oil; 0 when Newtonian) */
    int has_maxwell;
    double maxwell_keep[CD_VISC_N_T];
    double worst_tau_s[2];
    double speed_min_rpm, speed_max_rpm, temp_min_degc, temp_max_degc;
    double oil_limit_degc, stress_limit_pa, ext_torque_max_nm;

    /* health (gen_health.c): the oil's ageing, life fraction per step on
     * a uniform temperature grid (has_ageing 0: zeros) */
    int has_ageing, n_age;
    double age_t0_degc, age_step_degc;
    double age_per_step[CD_TABLE_MAX_POINTS];
    double age_step_h, age_remaining_max_h;
    double age_interp_err_rel;   /* worst midpoint interpolation error / value */
    /* health: the rainflow counters of the sections with a stress factor,
     * their nominal shear stress folded into rows over the free state
     * (spt k (Ca_a - Ca_b)), the film torque's share and the feed-through */
    int has_fatigue, n_fat, rf_stack;
    int fat_section[CD_TABLE_MAX_FATIGUE];
    double fat_rows[CD_TABLE_MAX_FATIGUE * CD_SSM_MAX_Z]; /* row-major, n_state columns */
    double fat_h[CD_TABLE_MAX_FATIGUE];
    double fat_d[CD_TABLE_MAX_FATIGUE * CD_SSM_MAX_IN];   /* row-major, n_in columns */
    int fat_correction, sn_exponent, sn_exponent_low, fat_rate_steps;
    double fat_inv_limit, fat_inv_ultimate, sn_inv_knee, fat_rate_per_h;

    /* steady worst case over the speed range (full load, each misfire,
     * viscosity at both ends of the table), before the margin */
    double worst_state[CD_SSM_MAX_Z];
    double worst_input_nm, worst_angle_rad, worst_speed_rad_per_s;
    double worst_torque_nm, worst_stress_pa, worst_power_w, worst_coef;
    double block_scale[CD_SSM_MAX_Z];

    /* the external torque's envelope (gen_ext.c): the modal hold's rate on
     * the rigid-body block (1/s) and whether it applied (the absolute
     * damping may relax it faster already); per N m of external torque the
     * l1 norm of the impulse response (the largest |value| any waveform
     * of 1 N m reaches) of every unscaled modal state and, per shared
     * format, of the quantities carried in it (the worst over the film's
     * coefficient range); ext_l1_power: sqrt(c) times the relative
     * speed's, so that the film's power of the external torque alone is
     * (ext_l1_power T)^2.  ext_l1_finite 0: a mode without damping (the
     * l1 norm is infinite). */
    double hold_rate_per_s;
    int hold_applied, ext_l1_finite;
    double ext_l1_state[CD_SSM_MAX_Z];
    double ext_l1[GEN_EXT_N];
    double ext_l1_power;
    double ext_capacity_nm;      /* the largest range the formats carry (before the choice) */
    double ext_shaker_nm;        /* a shaker's amplitude (cd_gen_options), carried whatever it costs */

    /* Q formats (fractional bits): int q_time, q_pq, ... (CD_Q_FIELDS) */
#define GEN_Q_MEMBER(f) int f;
    CD_Q_FIELDS(GEN_Q_MEMBER)
#undef GEN_Q_MEMBER
} cd_gen;

/* The over-stress criterion's tables of e into g (gen_stress.c): needs the
 * shaft model and the sections of g. */
int gen_stress_tables(const cd_engine *e, cd_gen *g, cd_err *err);

/* The excitation tables of e into g (gen_excitation.c): the gas-torque
 * rows, the friction over load, the boost law, the inertia shape, the
 * firing phases and rpm_to_phase (needs g->ssm and g->null_cylinder). */
int gen_excitation_tables(const cd_engine *e, cd_gen *g, cd_err *err);

/* The health tables of e into g (gen_health.c), with their formats: with
 * opt->health and an oil damper, the ageing law of [oil] (its keys are
 * then required) on the temperature range of the tables; with
 * opt->health, the rainflow counters of the sections with a stress factor
 * (their stress rows folded over the modal state, the material's S-N
 * curve: a whole exponent is required); otherwise the neutral tables.
 * Needs the shaft's modal model and formats (q_state, q_input), the
 * sections, g->oil_damper, g->temp_min_degc and g->temp_max_degc. */
int gen_health_tables(const cd_engine *e, const cd_gen_options *opt, cd_gen *g, cd_err *err);

/* ---- the tables field by field (gen_fields.c) -------------------------
 * The generator's view of the table format (core/cd_schema.h): each field
 * of cd_tables by number, its entries as the generator holds them, and
 * the one conversion to fixed point.  The emitter (gen_emit.c) and the
 * in-memory builder (gen_memory_type.c) write cd_tables from these only. */

/* GEN_F_version, GEN_F_hash_lo, ...: the fields in the struct's order */
#define GEN_FIELD_ID(C, kind, name, ...) GEN_F_##name,
enum gen_field { CD_TABLE_FIELDS(GEN_FIELD_ID, ~) GEN_N_FIELDS };
#undef GEN_FIELD_ID

/* the kinds of cd_schema.h */
typedef enum {
    GEN_K_VERSION, GEN_K_U32, GEN_K_CRC, GEN_K_DIM, GEN_K_FLAG, GEN_K_NAMES, GEN_K_INDICES,
    GEN_K_INDEX, GEN_K_REAL, GEN_K_REALS, GEN_K_GROUPED, GEN_K_U32S, GEN_K_FORMAT
} gen_kind;

typedef struct {
    const char *name; /* as in cd_tables */
    gen_kind kind;
    const char *unit;
} gen_field_info;

/* Every field, indexed by enum gen_field. */
extern const gen_field_info gen_fields[GEN_N_FIELDS];

/* Largest fractional bits q in [lo, hi] with max_abs 2^q < 2^31 - 1 (every
 * value of an array of that largest magnitude fits an int32); hi for all
 * zeros or NaN, lo for inf (gen_tables.c). */
int gen_q_fit_in(double max_abs, int lo, int hi);

/* The largest |v[i]| of v[0..n) (0 for n = 0). */
double gen_max_abs(const double *v, int n);

/* Entries of field f (1 for a scalar; a grouped matrix with its padding). */
long gen_field_len(const cd_gen *g, int f);
/* Values per line of an array in the generated source (0: all on one). */
int gen_field_line(const cd_gen *g, int f);
/* Entry i of a real field, in the core's order (grouped layout included). */
double gen_field_real(const cd_gen *g, int f, long i);
/* Entry i of an integer field (version, hash, dimension, flag, index,
 * phase, format). */
long long gen_field_int(const cd_gen *g, int f, long i);
/* Entry i of a names field. */
const char *gen_field_text(const cd_gen *g, int f, long i);

/* The one scaler: entry i of real field f as the fixed build stores it,
 * round(v 2^q) for its format q.  A value that does not fit an int32
 * (|v 2^q| >= 2^31 - 1, or not a number) is refused: -1 with err naming the
 * description and the field.  Every build's tables, emitted or in memory,
 * go through here, so that no build holds a value the others refuse. */
int gen_fixed(const cd_gen *g, int f, long i, int32_t *out, cd_err *err);

/* Every bound and rule of the format (cd_schema.h) that cd_init checks, at
 * generation: -1 with err naming the field or rule when one fails. */
int gen_check(const cd_gen *g, cd_err *err);

/* The bounds cd_init checks on an integer field (dimension, flag, index,
 * format, version), written in the dimensions of g: 1, or 0 for a field
 * without bounds. */
int gen_field_bounds(const cd_gen *g, int f, long *lo, long *hi);

/* The row of entry idx of a grouped matrix with cols columns (CD_GROUP4). */
int gen_group4_row(int idx, int cols);

/* Defaults: modes kept to twice the excitation band, the external torque
 * at the load mass, no shaker. */
void gen_options_default(cd_gen_options *opt);

/* g must be zeroed (calloc).  The tables it builds pass gen_check. */
int gen_build(const cd_engine *e, const cd_gen_options *opt, cd_gen *g, cd_err *err);

/* The steady worst case of the signals over the speed range, for the
 * damper coefficients link_c[0 .. n_c) (gen_worst.c; gen_build's part). */
int gen_worst_case(const cd_engine *e, const cd_gen_options *opt, cd_gen *g,
                   const double *link_c, int n_c, cd_err *err);

/* The external torque's envelope of g (gen_ext.c; gen_build's part, after
 * the worst case and before the blocks are scaled): the l1 gains of
 * cd_gen, for the film coefficients link_c[0 .. n_c). */
int gen_ext_envelope(cd_gen *g, const double *link_c, int n_c, cd_err *err);

/* The modal hold on the rigid-body block (gen_ext.c; gen_build's part,
 * right after the modal model): the shaft's mean speed relaxes to the
 * measured one at hold_rate_per_s = 2 pi f_low / CD_GEN_HOLD_RATIO, f_low
 * the lowest frequency the model carries (order 0.5 at speed_min_rpm, a
 * shaker's frequency, the first elastic mode), unless the absolute
 * damping relaxes it faster already (tools/FORMAT.md, the external
 * torque; ssm_hold_rigid). */
void gen_hold_rigid(const cd_engine *e, const cd_gen_options *opt, cd_gen *g);

/* The largest |T| of external torque that the formats of g carry for
 * every waveform on top of the engine's steady worst case: per format
 * (full scale - worst) / l1 gain; for the heat balance's power, whose sum
 * also holds heat_paths_w, (sqrt(room) - sqrt(P_worst)) / ext_l1_power. */
double gen_ext_capacity(const cd_gen *g, double heat_paths_w);

/* The range a signal of kind k (GEN_EXT_*) needs for the external
 * torque's whole accepted range on top of the engine's steady worst case
 * worst (any waveform of |T| <= ext_torque_max_nm, its mean included,
 * reaches at most the l1 gain times that), at most CD_GEN_EXT_BITS
 * coarser than CD_GEN_MARGIN worst (beyond, the range narrows) unless a
 * shaker's amplitude needs more: the amplitude asked for is carried. */
double gen_ext_need(const cd_gen *g, double worst, int k);

/* The largest heat flow of the oil's two paths: (hA + G) times the widest
 * difference the temperature clamps allow. */
double gen_heat_paths_w(const cd_gen *g);

/* Write DIR/cd_NAME.h and DIR/cd_NAME.c atomically (temporary files then
 * rename): either both new files are there or the old ones are untouched.
 * generator (e.g. "crankdamp 0.1.0") is named in the files' first line.
 * Tables that fail gen_check, or a value that does not fit its format
 * (gen_fixed), are refused with nothing written. */
int gen_write(const cd_gen *g, const char *dir, const char *generator, cd_err *err);

/* Text copied from the inputs (the description's path) into a generated
 * file, made harmless there (gen_emit.c):
 *  - gen_comment_text: for a C comment: bytes outside printable ASCII, the
 *    backslash and the characters of a comment end or start ("*" before
 *    "/", "/" before "*") and of a trigraph ("??") become \xNN, so nothing
 *    can close the comment, splice a line or start a nested one;
 *  - gen_a2l_text: for an A2L string: bytes outside printable ASCII, '"'
 *    and the backslash become '_'.
 * Both return out (at most cap - 1 characters, cut at a whole escape). */
#define GEN_TEXT_LEN (4 * CD_PATH_LEN + 1)
const char *gen_comment_text(const char *in, char *out, size_t cap);
const char *gen_a2l_text(const char *in, char *out, size_t cap);

/* Human summary (dimensions, modes kept, sizes in bytes, Q formats). */
void gen_summary(const cd_gen *g, FILE *out);

/* Bytes of the table arrays when a real takes real_bytes (4: float and
 * fixed builds, 8: double), names excluded. */
long gen_table_bytes(const cd_gen *g, int real_bytes);

#endif
