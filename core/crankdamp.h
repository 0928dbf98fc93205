/* crankdamp.h - the real-time torsional model of a crankshaft with a
 * silicone-oil viscous damper: the core an engine controller calls every
 * control period.
 *
 * Freestanding C99: no libc, no libm, no allocation, no recursion, no
 * globals.  The caller owns three structs: the state (cd_state), the
 * inputs of a step (cd_input) and its outputs (cd_output).  cd_init checks
 * the generated tables (cd_tables.h) and sets the state; cd_step advances
 * the state by one fixed step of tables->step_s (50 us for the reference
 * engine); cd_outputs computes the outputs of that state, for the groups
 * asked, when the controller reads them (at 1 kHz, once per firing event:
 * any rate, the same bits as read after every step).  cd_step_outputs
 * does both, every output every step (what cd_step did before the outputs
 * had a call of their own: an old caller of cd_step(s, in, out) calls
 * cd_step_outputs(s, in, out)).
 *
 * Multi-rate.  cd_step advances everything the model's future depends on,
 * exactly, every step: the modal blocks, the damper's relative motion and
 * film torque (the housing's speed is the one output row the step needs),
 * the heat balance, viscosity, gap and SMA, the crank angle and the flags
 * the step raises.  The output rows (26 rows over 25 states for the
 * reference, most of the old step's multiply-adds) are left to
 * cd_outputs, which reads the state only: the last step's free modal
 * state, its inputs (the film torque's share and the feed-through rows D u
 * of truncated modes) and the damper's values, all kept in cd_state.
 *
 * Number type: see cd_num.h (-DCD_NUM=...).  In the fixed build every
 * cd_real field holds an int32 in the Q format named beside it (the
 * format's number of fractional bits is in the tables: t->q_rpm, ...).
 *
 * Compile-time options (littlefs style), all optional; the core and every
 * file that includes this header must see the same values:
 *   CD_NUM              number type (cd_num.h); it names the entry points
 *   CD_SUFFIX           the entry points' suffix, f64 | f32 | q31 (below);
 *                       follows from CD_NUM, may only restate it
 *   CD_OUTPUT_MAX_MASS, CD_OUTPUT_MAX_SECTION
 *                       cd_output sized to one engine (below)
 *   CD_FMA              float/double: every multiply-add one fused IEEE
 *                       operation (cd_arith.h)
 *   CD_MATVEC4_GROUPS, CD_BLOCKS2
 *                       a port's kernels for the output rows and the
 *                       modal update (float with CD_FMA:
 *                       port/cortex-m/cd_matvec4_m4f.S; fixed:
 *                       cd_matvec4_m3.S)
 *   CD_CONST_Q, CD_CONST_Q_HEADER
 *                       fixed: one engine's Q formats as constants from its
 *                       generated header (crankdamp.c; cd_init then refuses
 *                       tables of other formats: CD_ERR_QFORMAT)
 *
 * ---- For an integrator ---------------------------------------------
 *
 * Memory.  sizeof in bytes, default limits (24 masses, 24 sections) and,
 * in brackets, with -DCD_OUTPUT_MAX_MASS=13 -DCD_OUTPUT_MAX_SECTION=12
 * (the reference engine); measured with gcc 12 on x86-64 and
 * arm-none-eabi-gcc 12 (Cortex-M, any of M0/M3/M4F):
 *                      double        float        fixed
 *   cd_state  x86-64    2000          1056         1176
 *             Cortex-M  1992          1052         1176
 *   cd_input  both        56            36           36
 *   cd_output both      1080 [712]     544 [360]    544 [360]
 * (cd_state holds the last step's inputs and damper values for
 * cd_outputs: 192 bytes more than the one-call core's in double, 104 in
 * float and fixed; the over-stress criterion's cylinder means and fire
 * mask, 24 in double, 12 in float and fixed, on Cortex-M; and the health
 * counters, whether the tables use them or not: 1256 bytes in double, 676
 * in float, 776 in fixed, most of it the rainflow residues of
 * CD_TABLE_MAX_FATIGUE sections.)  The tables are const (flash); the core
 * keeps nothing else.
 *
 * Stack, bytes (make target-report: gcc's -fcallgraph-info graph from each
 * entry point down, the assembly kernels' frames added), cd_step /
 * cd_outputs with the health counters' code: Cortex-M4F float 468 / 280,
 * Cortex-M3 fixed 712 / 544, Cortex-M0 fixed 888 / 712 plus libgcc's
 * 64-bit helpers; measured by make qemu-check with a painted stack on the
 * reference's tables (no health), the deeper of the two: M4F 376, M3 792,
 * M0 908 in all.
 *
 * Instructions, call included (make target-report: QEMU, -icount, the
 * scenario of port/cortex-m/examples/scenario.h, 40000 steps of a run-up
 * 600 -> 2300 rpm at full load with one cylinder misfiring for 0.2 s, the
 * outputs read at 1 kHz): cd_step; cd_outputs of every group; the worst
 * millisecond, 20 steps and one read:
 *                                                  step       read   per ms
 *   mps2-an386 M4F float (CD_FMA, kernels)      1260 .. 1280    1659    27184
 *   mps2-an385 M3 fixed (CD_CONST_Q, kernels)   2755 .. 2773    3471    58851
 *   micro:bit  M0 fixed (CD_CONST_Q)           23976 .. 24300  41848   525870
 * (tables without health: the counters cost one test of a table flag a
 * step; with them, see "Health" below.)
 * Under QEMU -icount shift=0 an instruction takes 1 ns, so a 50 us step
 * holds 50000: on the M0 a step fits the reference engine's step, a step
 * and a read of every output do not.  On silicon count cycles, not
 * instructions (port/cortex-m/examples/ecu_example.c).
 *
 * Data dependence.  No loop runs over anything but table dimensions and
 * nothing exits early but the search of the speed's segment in the boost
 * law (one comparison per point passed).  The two warnings (CD_FLAG_OVER_TEMP,
 * CD_FLAG_OVER_STRESS) and the sign of each section's stress are computed
 * without a branch (conditional instructions on Thumb-2; but see the M0
 * below).  These inputs and states take paths of their own:
 *   - the groups asked of cd_outputs (its cost is that of the groups);
 *   - a Maxwell film (the tables' has_maxwell, a viscoelastic oil): its
 *     solve instead of the Newtonian one, measured with the reference's
 *     tables and shear_modulus_pa = 7.5e4: 82 more instructions a step on
 *     the M4F (31609 per ms), 291 on the M3, about 1600 on the M0; a
 *     Newtonian film pays the one test of the flag;
 *   - a cylinder misfiring (its fire_mask bit clear): on the M4F 5 more
 *     instructions per misfiring cylinder (measured before the boost law,
 *     on 1358 a step), on the M3 2; and in cd_outputs' CD_OUT_SECTION the
 *     section means of the over-stress criterion: one misfiring cylinder
 *     one product and one sum more per section (M4F: 75 a read), several
 *     a loop over the cylinders first (one multiply-add per section and
 *     misfiring cylinder), none while every cylinder fires;
 *   - an input NaN (float builds) or out of its range (the *_CLAMPED
 *     flags), angle_valid or engine_torque_off set; a table position at or
 *     beyond a table's end (speed at speed_max for the convection table,
 *     the oil at an end of the viscosity table); the oil temperature
 *     leaving the table's range (CD_FLAG_OIL_CLAMPED); the SMA's branch
 *     fractions outside [0, 1] (oil below As or Mf, above Af or Ms); the
 *     damper's relaxation per step held at its limit (viscous locking); in
 *     the fixed build a saturating result (CD_FLAG_SATURATED).  Measured
 *     once, with every input out of range, a resynchronisation and no
 *     cylinder firing on every other step of the scenario above (measured
 *     with the one-call core, before the outputs had a call of their own):
 *     M4F 3032, M3 5616 instructions at most, 15 and 21 above the
 *     scenario's;
 *   - on the Cortex-M0 (Thumb-1: no conditional execution) every select is
 *     a branch, and the libgcc routines the fixed build calls there take
 *     data-dependent time: __aeabi_lmul (about 1070 calls per step; it
 *     branches on the carry of its partial products) and the 64-bit
 *     division of the damper solve (__aeabi_ldivmod).  Over the 200 steps
 *     of the profile scenario (CM_PROF_DEFS, port/cortex-m/cortex-m.mk) on
 *     the micro:bit image, from step to step __aeabi_lmul varied by ~390
 *     instructions, the step's own code by ~30, the division by ~10: hence
 *     most of the M0's range above.
 *
 * Health.  Running counters an engine controller keeps, advanced by
 * cd_step every step and read with the group CD_OUT_HEALTH, when the
 * tables have them (`crankdamp tables --health`; without, each costs one
 * test of a table flag per step and the outputs are zeros):
 *   - the oil's consumed life (oil_life_used, the fraction of its life,
 *     1 = at its end point), integrated every step at the oil temperature
 *     the step ended with from a table over temperature (an Arrhenius
 *     rate: tools/gen/gen_health.c, tools/FORMAT.md [oil] ageing_*), and
 *     the hours left at this step's rate (oil_life_remaining_h, held at
 *     the tables' age_remaining_max_h, 64 lives at the reference, when
 *     longer; 0 once the life is used).  The sum loses no step's share:
 *     compensated in float and double, exact in the fixed build (a 96-bit
 *     counter; its Q30 output is held at 2 lives).
 *   - fatigue: every section with a stress factor (tables->fat_section,
 *     at most CD_TABLE_MAX_FATIGUE) has a streaming rainflow counter on
 *     its nominal shear stress, computed every step from one row over the
 *     free modal state the generator folds (core/cd_rainflow_impl.h: the
 *     four-point rule on turning points, a residue of tables->rf_stack
 *     reversals whose overflow closes its oldest range as a half cycle and
 *     raises CD_FLAG_RF_OVERFLOW), Miner's sum of the closed cycles with
 *     the mean-stress correction and the S-N curve of the description
 *     (an integer power: exact, no libm); outputs the damage per counted
 *     section (fatigue_damage: the residue's open half cycles are not in
 *     it), its rate per hour over the last second (each section's window
 *     closes on its own step: a step updates one at most) and the section
 *     with the most damage.
 * Their cost (make target-report, instr_per_ms_health; the scenario above
 * on `crankdamp tables --health` tables of the reference, 9 sections, its
 * fatigue limit lowered to 40 MPa so that cycles do damage): M4F float
 * 2150 .. 3406 a step (mean 2180, against 1393 .. 1413 without: the 9
 * stress rows over 25 states, 300 multiply-adds through the output
 * kernel, and the counters), a read 1855, 47431 a millisecond; M3 fixed
 * (the library that reads its formats from the tables) 4921 .. 8374
 * (mean 4966, 3594 without), a read 4201, 108855 a millisecond (75822
 * without).  The step's cost then depends on the data: a turning point,
 * a closing cycle and its damage (a few hundred instructions) take paths
 * of their own.
 * The counters start at zero in cd_init; a controller that keeps them
 * across power cycles saves the cd_state (its counters) and restores it
 * after cd_init (left to the integration: no call of the core does it).
 *
 * Reentrancy.  The core has no global or static data; everything a model
 * needs is in its cd_state (owned by the caller) and in the const tables.
 * One cd_state is one model: any number of them may run side by side, on
 * the same or different tables, from different tasks or interrupts, as
 * long as one cd_state is not stepped by two of them at once (the caller
 * serialises cd_init, cd_step and cd_outputs on the same state: a read
 * while a step runs sees a half-updated state).  in and out are read and
 * written only during the call.
 *
 * Flags are those of the last step only; none is sticky.  cd_step returns
 * them (a caller that reads outputs less often ORs them); cd_output.flags
 * are the last step's and those of the read itself (CD_FLAG_OVER_STRESS,
 * CD_FLAG_SATURATED of the groups computed).  While a flag is set:
 *   CD_FLAG_SATURATED       fixed build only: a result exceeded its Q
 *                           format and was held at +-(2^31 - 1); the
 *                           outputs of the step are not the model's where
 *                           they depend on it.  A saturated modal state or
 *                           ring speed is an error that decays with the
 *                           shaft's and the film's damping once the
 *                           motion is back within the formats' head-room;
 *                           the relative angle (damper_rel_angle_rad,
 *                           ring_angle_rad) is an integral with no
 *                           restoring torque, so an error there stays as
 *                           an offset until cd_init.
 *   CD_FLAG_SPEED_CLAMPED   speed NaN or outside [speed_min_rpm,
 *                           speed_max_rpm] (NaN: the minimum): the step
 *                           ran at the clamped speed (excitation, phase
 *                           advance, convection); the outputs are the
 *                           model's at that speed.  Nothing is latched:
 *                           with the input back in range the model follows
 *                           it, the transient decaying with the shaft's
 *                           damping (the crank angle resynchronises with
 *                           the next angle_valid).
 *   CD_FLAG_LOAD_CLAMPED    load NaN or outside [0, 1] (NaN: 0, motored):
 *                           likewise.
 *   CD_FLAG_TEMP_CLAMPED    air or engine temperature NaN or outside the
 *                           table's range (NaN: its minimum): the heat
 *                           balance used the clamped value; the oil
 *                           temperature carries that error, which decays
 *                           with the damper's thermal time constant
 *                           (minutes) once the input is back.
 *   CD_FLAG_TORQUE_CLAMPED  external torque NaN or beyond
 *                           +-ext_torque_max_nm: beyond, applied clamped
 *                           to +-max; a NaN (fixed: CD_FIXED_NAN) is no
 *                           torque, 0 N m applied (the one value that
 *                           cannot drive the shaft); recovers as for the
 *                           speed.
 *   CD_FLAG_OIL_CLAMPED     the oil temperature left the table's range and
 *                           is held at the end it crossed (a NaN: the
 *                           lower end); viscosity and SMA are those of that
 *                           end.  The state holds that temperature, so it
 *                           recovers as soon as the heat balance brings it
 *                           back into range.  (A start temperature
 *                           outside the range is not clamped: cd_init
 *                           refuses it, CD_ERR_INPUT.)
 *   CD_FLAG_OVER_TEMP       warning: the oil above tables->oil_limit_degc;
 *                           the outputs are valid.
 *   CD_FLAG_OVER_STRESS     warning: a section's alternating nominal
 *                           shear stress |T - T_mean| 16 / (pi d^3) above
 *                           tables->stress_limit_pa, the alternating
 *                           allowable (tools/FORMAT.md, allowable_stress_pa:
 *                           no stress factor, no mean, as class rules state
 *                           vibratory limits).  T_mean is the section's
 *                           static torque under the cylinders' cycle means
 *                           of the last step (tables->mean_gain); the
 *                           external torque is taken to have none.  A
 *                           misfiring cylinder costs a loop over the
 *                           cylinders per section in cd_outputs.  The
 *                           outputs are valid.
 *   CD_FLAG_RF_OVERFLOW     a section's rainflow residue was full at a
 *                           turning point: its oldest range was counted as
 *                           a half cycle (what ASTM E1049 does with a
 *                           residue's ranges at the end of the data) and
 *                           dropped; the damage is the counter's, earlier
 *                           than a counter with room would have counted
 *                           it.
 */
#ifndef CRANKDAMP_H
#define CRANKDAMP_H

#include "cd_arith.h"
#include "cd_tables.h"

/* Entry points per number type (CMSIS-DSP style): the core built with
 * CD_NUM_DOUBLE exports cd_init_f64 / cd_step_f64, CD_NUM_FLOAT
 * cd_init_f32 / cd_step_f32, CD_NUM_FIXED cd_init_q31 / cd_step_q31, and a
 * caller's cd_init / cd_step are macros for the ones of the CD_NUM it is
 * compiled with.  So an application built for one number type does not
 * link against a core built for another (undefined cd_step_f32, ...):
 * `make link-check` proves it with the Cortex-M libraries.  CD_SUFFIX is
 * that suffix (f64, f32, q31); it may be given on the command line (the
 * host tools compile one source per type with it) but must then name the
 * type of CD_NUM.
 * With CD_OUTPUT_MAX_MASS or CD_OUTPUT_MAX_SECTION set (below), the entry
 * points carry those limits too (cd_step_q31_m13_s12), so that a caller and
 * a core with different cd_output layouts do not link either. */
#define CD_CAT_(a, b) a##_##b
#define CD_CAT(a, b) CD_CAT_(a, b)
#define CD_SUFFIX_ID_f64 CD_NUM_DOUBLE
#define CD_SUFFIX_ID_f32 CD_NUM_FLOAT
#define CD_SUFFIX_ID_q31 CD_NUM_FIXED
#if !defined(CD_SUFFIX)
#if CD_NUM == CD_NUM_DOUBLE
#define CD_SUFFIX f64
#elif CD_NUM == CD_NUM_FLOAT
#define CD_SUFFIX f32
#else
#define CD_SUFFIX q31
#endif
#elif CD_CAT(CD_SUFFIX_ID, CD_SUFFIX) != CD_NUM
#error "CD_SUFFIX names another number type than CD_NUM (f64: DOUBLE, f32: FLOAT, q31: FIXED)"
#endif

/* cd_output sized to one engine (optional): a firmware that runs one
 * engine sets these from its generated header (CD_<ENGINE>_N_MASS,
 * CD_<ENGINE>_N_SECTION, e.g. -DCD_OUTPUT_MAX_MASS=13
 * -DCD_OUTPUT_MAX_SECTION=12 for cd_ruby70.h) to shrink cd_output and
 * cd_outputs' stack; cd_init then refuses tables with more masses or sections
 * (CD_ERR_DIMENSION).  Decimal numbers (they become part of the entry
 * points' names); the core and every caller must be compiled with the same
 * values, as with CD_NUM. */
#if defined(CD_OUTPUT_MAX_MASS) || defined(CD_OUTPUT_MAX_SECTION)
#ifndef CD_OUTPUT_MAX_MASS
#define CD_OUTPUT_MAX_MASS CD_TABLE_MAX_MASS
#endif
#ifndef CD_OUTPUT_MAX_SECTION
#define CD_OUTPUT_MAX_SECTION CD_TABLE_MAX_SECTION
#endif
#define CD_CAT3_(a, b, m, c) a##_##b##_m##m##_s##c
#define CD_CAT3(a, b, m, c) CD_CAT3_(a, b, m, c)
#define CD_API(name) CD_CAT3(name, CD_SUFFIX, CD_OUTPUT_MAX_MASS, CD_OUTPUT_MAX_SECTION)
#else
#define CD_OUTPUT_MAX_MASS CD_TABLE_MAX_MASS
#define CD_OUTPUT_MAX_SECTION CD_TABLE_MAX_SECTION
#define CD_API(name) CD_CAT(name, CD_SUFFIX)
#endif
#if CD_OUTPUT_MAX_MASS < 2 || CD_OUTPUT_MAX_MASS > CD_TABLE_MAX_MASS
#error "CD_OUTPUT_MAX_MASS: 2 .. CD_TABLE_MAX_MASS"
#endif
#if CD_OUTPUT_MAX_SECTION < 1 || CD_OUTPUT_MAX_SECTION > CD_TABLE_MAX_SECTION
#error "CD_OUTPUT_MAX_SECTION: 1 .. CD_TABLE_MAX_SECTION"
#endif
#define cd_init CD_API(cd_init)
#define cd_step CD_API(cd_step)
#define cd_outputs CD_API(cd_outputs)
#define cd_step_outputs CD_API(cd_step_outputs)
#define cd_qformat_mismatch CD_API(cd_qformat_mismatch)
#define cd_table_crc CD_API(cd_table_crc)

/* Errors of cd_init (negative, returned, never printed). */
enum cd_error {
    CD_OK = 0,
    CD_ERR_NULL = -1,      /* a NULL argument */
    CD_ERR_VERSION = -2,   /* tables of another format version */
    CD_ERR_DIMENSION = -3, /* a dimension beyond the compile-time limits */
    CD_ERR_TABLE = -4,     /* an inconsistent table value */
    CD_ERR_CRC = -7,       /* a CRC-32 of the tables (crc_head, crc_data)
                            * does not match their contents: corrupted
                            * in storage or in memory (cd_table_crc) */
    CD_ERR_QFORMAT = -5,   /* a core pinned to one engine's Q formats
                            * (CD_CONST_Q: the fixed Cortex-M libraries
                            * libcrankdamp_*_fixed_ENGINE.a) given tables of
                            * other formats, i.e. of another engine:
                            * cd_qformat_mismatch names the first field that
                            * differs; rebuild the library for the engine
                            * (make target ENGINE=...) */
    CD_ERR_INPUT = -6      /* cd_init's oil_temp_degc NaN (fixed:
                            * CD_FIXED_NAN) or outside the tables'
                            * [temp_min_degc, temp_max_degc] */
};

/* The fixed build's NaN: an input a port could not convert (a NaN
 * sensor sample) is passed as CD_FIXED_NAN, which no saturating result of
 * the core reaches (they end at +-(2^31 - 1)).  Every input and cd_init
 * take it as the float builds take a NaN: the speed, load and temperatures
 * clamp it to their minimum, the external torque to 0, cd_init refuses it
 * (CD_ERR_INPUT). */
#define CD_FIXED_NAN INT32_MIN

/* The inputs of a step.  The core models the vibration about the mean
 * speed the ECU measures (speed_rpm, which also advances the crank angle):
 * the shaft's rigid-body speed in the outputs is its J-weighted mean speed
 * less the measured one.  The cylinders' mean torque is taken out at the
 * load mass, so the engine's own excitation has no mean.  The external
 * torque (ext_torque_nm, at tables->ext_mass: a load fluctuation, a power
 * take-off, a test rig's shaker) may have one: a mean or slow torque
 * accelerates the whole engine, and the ECU sees that in the speed it
 * measures.  So the deviation of the rigid-body speed decays: through the
 * absolute damping, or, where that is slower, through the generator's
 * modal hold on the rigid-body block, a corner of 1/100 of the lowest
 * frequency the model carries (order 0.5 at the lowest speed: 0.05 Hz on
 * the reference, whose absolute damping relaxes faster, at 0.64 Hz); its
 * effect on the rigid-body share of a speed at the lowest order is at most
 * 1 % (amplitude 0.005 %, phase 0.6 deg); angles about the mean and
 * section torques carry none of it.  Every external torque within
 * +-tables->ext_torque_max_nm, of any waveform (its mean, a square wave at
 * a resonance), is carried by the fixed build's formats on top of the
 * engine's own worst case: the generator sizes them from the l1 norm of
 * the impulse response from this input to every quantity they hold, or
 * narrows the range to what they carry (tools/FORMAT.md, "The external
 * torque"); beyond it the torque is clamped (CD_FLAG_TORQUE_CLAMPED). */

/* Status flags of a step (cd_output.flags); all are cleared each step. */
#define CD_FLAG_SPEED_CLAMPED 0x0002u  /* speed NaN or outside [min, max] */
#define CD_FLAG_LOAD_CLAMPED 0x0004u   /* load NaN or outside [0, 1] */
#define CD_FLAG_TEMP_CLAMPED 0x0008u   /* air or engine temperature off the table */
#define CD_FLAG_OIL_CLAMPED 0x0010u    /* oil temperature left the table range */
#define CD_FLAG_OVER_TEMP 0x0020u      /* oil above its limit */
#define CD_FLAG_OVER_STRESS 0x0040u    /* a section's alternating nominal stress above the limit */
#define CD_FLAG_TORQUE_CLAMPED 0x0080u /* external torque NaN or beyond its range */
#define CD_FLAG_RF_OVERFLOW 0x0100u    /* a rainflow residue was full: its oldest range closed as a half cycle */
/* CD_FLAG_SATURATED (0x0001, cd_arith.h): a fixed-point result saturated */

typedef struct {
    cd_real speed_rpm;         /* measured mean engine speed (q_rpm) */
    cd_real load;              /* 0..1 of full load (q_load) */
    cd_real air_temp_degc;     /* air around the damper (q_temp) */
    cd_real engine_temp_degc;  /* crank nose / coolant (q_temp) */
    uint32_t fire_mask;        /* bit c set: cylinder c + 1 fires; clear: misfire / cut-out */
    uint32_t engine_torque_off; /* non-zero: no cylinder torque at all (shaker tests) */
    cd_real ext_torque_nm;     /* external torque at tables->ext_mass, any waveform within
                                * +-tables->ext_torque_max_nm, its mean included (q_input) */
    uint32_t angle_valid;      /* non-zero: resynchronise the crank angle to ... */
    uint32_t crank_phase;      /* ... this: 2^32 = 720 deg, 0 = firing TDC of cylinder 1 */
} cd_input;

typedef struct {
    /* every shaft mass, about the mean rotation (ring excluded) */
    cd_real angle_rad[CD_OUTPUT_MAX_MASS];         /* q_angle */
    cd_real speed_rad_per_s[CD_OUTPUT_MAX_MASS];   /* q_speed */
    /* every elastic section */
    cd_real torque_nm[CD_OUTPUT_MAX_SECTION];      /* q_torque */
    cd_real stress_pa[CD_OUTPUT_MAX_SECTION];      /* nominal shear x factor, q_stress */
    /* the damper */
    cd_real ring_angle_rad;                        /* ring about the mean rotation, q_angle */
    cd_real ring_speed_rad_per_s;                  /* q_speed */
    cd_real damper_rel_angle_rad;                  /* housing minus ring, q_angle */
    cd_real damper_rel_speed_rad_per_s;            /* housing minus ring (end of step), q_speed */
    cd_real damper_torque_nm;                      /* oil film torque on the ring, q_input */
    cd_real damper_power_w;                        /* dissipated in the film, q_power */
    cd_real damper_coef_nms_per_rad;               /* c = eta S this step, q_coef */
    cd_real oil_temp_degc;                         /* q_temp */
    cd_real oil_eta_pas;                           /* dynamic viscosity, q_eta */
    cd_real gap_radial_m;                          /* SMA gap (fixed gap without SMA), q_gap */
    cd_real sma_fraction;                          /* austenite fraction 0..1, q_load */
    uint32_t crank_phase;                          /* crank angle now, 2^32 = 720 deg */
    uint32_t flags;                                /* CD_FLAG_* */
    /* health (CD_OUT_HEALTH; zeros when the tables count none) */
    cd_real oil_life_used;                         /* consumed fraction of the oil's life, q_load */
    cd_real oil_life_remaining_h;                  /* hours left at the present temperature, q_age_hours */
    /* per counted section j (tables->fat_section[j] is its section) */
    cd_real fatigue_damage[CD_TABLE_MAX_FATIGUE];  /* Miner's sum of the closed cycles, q_damage */
    cd_real fatigue_damage_rate_per_h[CD_TABLE_MAX_FATIGUE]; /* over the last second, q_damage_rate */
    uint32_t fatigue_max_section;                  /* the section (index) with the most damage */
} cd_output;

/* The rainflow counter and damage of one section (core/cd_rainflow_impl.h). */
typedef struct {
    cd_real res[CD_RF_MAX_STACK];    /* the residue's confirmed reversals, a ring from base (q_stress) */
    cd_real top;                     /* the running extreme, the residue's last point (q_stress) */
#if CD_NUM == CD_NUM_FIXED
    uint64_t damage;                 /* Miner's sum, Q62 */
    uint64_t mark;                   /* at the start of the rate's window */
#else
    cd_real damage;                  /* Miner's sum */
#if CD_NUM == CD_NUM_FLOAT
    cd_real comp;                    /* its compensation (Kahan) */
#endif
    cd_real mark;                    /* at the start of the rate's window */
#endif
    cd_real rate;                    /* damage per hour over the last window, q_damage_rate */
    uint8_t n, base;                 /* confirmed reversals in the ring, its first */
    uint8_t started;                 /* top holds a sample */
    int8_t dir;                      /* top's direction: 1 rising, -1 falling, 0 the first point */
} cd_rf;

typedef struct {
    const cd_tables *t;
    int n_block2;                    /* the tables' 2x2 blocks (they come first) */
    cd_real x[CD_TABLE_MAX_STATE];   /* modal states without the last film torque (q_state) */
    /* the inputs of the last step (q_input): the outputs' feed-through
     * and, at the housing (u[n_cyl + 1]), minus the last film torque,
     * applied to the state next step */
    cd_real u[CD_TABLE_MAX_INPUT];
    uint32_t phase;                  /* crank angle, 2^32 = 720 deg */
    uint32_t flags;                  /* CD_FLAG_* of the last step */
    /* the damper's values of the last step, for cd_outputs */
    cd_real torque;                  /* film torque on the ring, q_input */
    cd_real power;                   /* dissipated in the film, q_power */
    cd_real coef;                    /* c = eta S, q_coef */
    cd_real eta;                     /* q_eta */
    cd_real gap;                     /* q_gap */
    cd_real ring_speed;              /* q_speed */
    cd_real rel_speed;               /* housing - ring at the end of the last step, q_speed */
    cd_real rel_angle;               /* housing - ring, q_angle */
    cd_real sma_fraction;            /* q_load */
#if CD_NUM == CD_NUM_FIXED
    cd_acc oil_temp;                 /* q_temp + CD_TEMP_EXTRA_BITS fractional bits */
#else
    cd_real oil_temp;                /* degC */
    cd_real oil_temp_comp;           /* compensated-sum remainder (Kahan) */
#endif
    cd_real damper_g;                /* housing + ring speed change per N m over a step (q_gain) */
    cd_real damper_inv_g;            /* 1 / damper_g (fixed: format q_inv_g) */
    int8_t q_inv_g;
#if CD_NUM == CD_NUM_FIXED
    int32_t sma_inv_heat, sma_inv_cool; /* 2^46 / branch width (q_temp) */
#endif
    /* the Maxwell film (tables' has_maxwell): the film torque at the end
     * of the last step, the spring's state (q_input), and the share of a
     * step the spring keeps, tau / (tau + step_s), at the oil's
     * temperature (q_load) */
    cd_real film_end;
    cd_real maxwell_keep;
    /* health counters (core/cd_health_impl.h) */
#if CD_NUM == CD_NUM_FIXED
    uint64_t age_lo;                 /* consumed oil life: Q(q_age + 23), 96 bits with age_hi */
    uint64_t age_step;               /* the last step's share, Q(q_age + 23) */
    uint32_t age_hi;
#else
    cd_real age;                     /* consumed oil life fraction */
    cd_real age_comp;                /* compensated-sum remainder (Kahan) */
    cd_real age_step;                /* the last step's share */
#endif
    cd_rf rf[CD_TABLE_MAX_FATIGUE];  /* per counted section */
    uint32_t rf_tick;                /* step in the damage rate's window */
    /* the over-stress criterion's section means (cd_outputs): the
     * cylinders' cycle-mean torques of the last step, misfiring [0] and
     * firing [1] (q_input; 0 with engine_torque_off), and its fire mask */
    cd_real cyl_mean[2];
    uint32_t mean_fire_mask;
} cd_state;


/* Extra fractional bits of the fixed build's oil temperature, so that the
 * tiny per-step heating (~1e-6 K) is not lost to rounding. */
#define CD_TEMP_EXTRA_BITS 24

/* Check the tables and set the state: every vibration at rest, the oil
 * and the SMA at oil_temp_degc (q_temp in the fixed build); the damper's
 * values of a step (film torque, power, coefficient, viscosity, gap) are
 * zero until the first cd_step computes them.  CD_OK, or the first error
 * found (the state is then not usable).  oil_temp_degc must lie in the
 * tables' [temp_min_degc, temp_max_degc] (the viscosity table's range,
 * -40 .. 200 degC for the reference): a NaN (fixed: CD_FIXED_NAN) or a
 * value outside is CD_ERR_INPUT, not clamped, because no start temperature
 * can be guessed for the caller.  A controller whose sensor reads below
 * the range on a cold morning passes temp_min_degc itself (the model's
 * viscosity is that of the table's end either way). */
enum cd_error cd_init(cd_state *s, const cd_tables *t, cd_real oil_temp_degc);

/* The Q format field ("q_state", "q_torque", ...) of t that is the first,
 * in the table format's order, to differ from the formats this core was
 * pinned to (CD_CONST_Q), when cd_init returned CD_ERR_QFORMAT; 0 when they
 * all agree, t is NULL, or the core reads its formats from the tables (it
 * is not pinned: every build but CD_CONST_Q). */
const char *cd_qformat_mismatch(const cd_tables *t);

/* The CRC-32s of t as cd_init checks them (cd_schema_crc.h):
 * CD_CRC_HEAD over the scalars, against t->crc_head; CD_CRC_DATA over the
 * arrays at the lengths the scalars give, against t->crc_data (read only
 * when the head's CRC holds: a corrupted length is not followed).  For a
 * firmware that checks its tables in storage, and for the generator. */
uint32_t cd_table_crc(const cd_tables *t, unsigned part);

/* Output groups of cd_outputs (any combination; CD_OUT_ALL: every field
 * of cd_output). */
#define CD_OUT_ANGLE 0x01u   /* angle_rad of every mass, ring_angle_rad */
#define CD_OUT_SPEED 0x02u   /* speed_rad_per_s of every mass */
#define CD_OUT_SECTION 0x04u /* torque_nm, stress_pa of every section and
                              * CD_FLAG_OVER_STRESS (the twists need the
                              * angles: angle_rad and ring_angle_rad are
                              * written too) */
#define CD_OUT_DAMPER 0x08u  /* the damper_*, ring_speed, oil, eta, gap
                              * and SMA fields */
#define CD_OUT_HEALTH 0x10u  /* oil_life_used, oil_life_remaining_h, the
                              * fatigue_* fields of the counted sections */
#define CD_OUT_ALL 0x1Fu

/* One step of t->step_s: the state alone (modal states, the damper's
 * relative motion and film torque, the heat balance, viscosity, gap and
 * SMA, the crank angle).  in is read.  Returns the flags of the step
 * (every CD_FLAG_* but CD_FLAG_OVER_STRESS, which only cd_outputs can
 * raise); the state keeps them for cd_outputs until the next step.  An
 * application that reads outputs less often than it steps ORs these to
 * see every step's flags. */
uint32_t cd_step(cd_state *s, const cd_input *in);

/* The outputs of the state after the last cd_step, for the groups asked
 * (CD_OUT_*), when the controller reads them: at any rate, the same bits
 * as when read after every step.  The state is not changed; out is
 * written for the groups asked (for the tables' masses and sections;
 * every other field and slot is left alone) and always crank_phase and
 * flags: the last step's flags, plus CD_FLAG_OVER_STRESS and
 * CD_FLAG_SATURATED of the groups computed.  The cost depends on the
 * groups asked (the shaft's output rows are most of it), not on the
 * data. */
void cd_outputs(const cd_state *s, uint32_t groups, cd_output *out);

/* cd_step, then cd_outputs(s, CD_OUT_ALL, out): every output every step
 * (what cd_step did before the outputs had a call of their own). */
void cd_step_outputs(cd_state *s, const cd_input *in, cd_output *out);

#endif
