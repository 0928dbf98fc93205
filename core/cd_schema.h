/* cd_schema.h - the table format as one list: every field of cd_tables,
 * its kind, Q format, length, unit and the bounds cd_init checks.
 *
 * Everything that knows the format reads it from here:
 *   core/cd_tables.h           the struct cd_tables and CD_Q_FIELDS
 *   core/cd_schema_check.h     the bounds and rules as cd_init's checks
 *                              (cd_check_impl.h, check_tables)
 *   tools/gen/gen_tables.h     the generator's field numbers and its q_*
 *   tools/gen/gen_fields.c     where each value comes from, the one scaler
 *                              to fixed point, the same bounds at generation
 *   tools/gen/gen_emit.c       the generated C source and header
 *   tools/gen/gen_memory_type.c  the tables in memory, per number type
 *   tests/test_init.c          a rejection test for every bound
 *
 * Adding a field (the format itself is one row and a version bump):
 *   1. one row in CD_TABLE_FIELDS below, where the field goes in the struct:
 *      the struct, its order in the generated source, the emitter, the
 *      in-memory builder, the Q-format list (a FORMAT row is also cd_gen's
 *      q_<name>), the bounds in cd_init and at generation, and the
 *      rejection tests of tests/test_init.c all follow from it; a rule
 *      between fields is one row in CD_TABLE_RULES (test_init.c then asks
 *      for its case by name);
 *   2. bump CD_TABLE_VERSION;
 *   3. the generator's value: one case in source() of tools/gen/gen_fields.c
 *      (-Wswitch fails the build, "enumeration value 'GEN_F_<name>' not
 *      handled", until it is there; FORMAT rows need none);
 *   4. `make tables` to regenerate tables/, then `make check`.
 * Using the value in the step is then crankdamp.c's business.  A new kind
 * (a new C type) needs one macro per reader; each reader lists every kind,
 * so that the build names the reader that lacks it.
 *
 * Rows: X(C, KIND, name, columns..., unit).  C is the caller's context,
 * passed through untouched (for instance the real type of the struct).
 * In the bound, length and rule expressions, T(f) is the value of an
 * integer field f (a dimension, flag or index), R(f) of a real field, and
 * Q(f) of a format field; each reader defines them (cd_init: t->f).
 *
 * Kinds and their columns:
 *   VERSION(name, unit)                       uint32, must be CD_TABLE_VERSION
 *   U32(name, unit)                           uint32 (the description's hash)
 *   CRC(name, unit)                           uint32, a CRC-32 of the other
 *                                             fields (crc_head: the scalars,
 *                                             crc_data: the arrays;
 *                                             cd_schema_crc.h); a mismatch
 *                                             gives CD_ERR_CRC
 *   DIM(name, lo, hi, unit)                   uint16 dimension in [lo, hi]
 *                                             (else CD_ERR_DIMENSION)
 *   FLAG(name, unit)                          uint16, 0 or 1
 *   NAMES(name, len, unit)                    const char *const *, len names
 *   INDICES(name, len, lo, hi, unit)          const uint8_t *, each in [lo, hi]
 *   INDEX(name, lo, hi, unit)                 uint8 in [lo, hi]
 *   REAL(name, q, unit)                       cd_real in format q
 *   REALS(name, q, len, line, unit)           const cd_real *, len values in
 *                                             format q (row-major); line: values
 *                                             per line of the generated source
 *                                             (0: all on one line)
 *   GROUPED(name, rows, cols, q, split, q2, unit)
 *                                             const cd_real *, a rows x cols
 *                                             matrix in groups of four rows
 *                                             (CD_GROUP4, cd_tables.h): rows
 *                                             below split in format q, the
 *                                             others in q2
 *   U32S(name, len, unit)                     const uint32_t *, len values
 *   FORMAT(name, lo, hi, unit)                int8 fixed-point format
 *                                             (fractional bits) in [lo, hi],
 *                                             checked by the fixed build only
 * VERSION gives CD_ERR_VERSION, DIM CD_ERR_DIMENSION, every other bound
 * and rule CD_ERR_TABLE.
 */
#ifndef CD_SCHEMA_H
#define CD_SCHEMA_H

/* Bump on any change of the list below or of the meaning of a field; the
 * generated sources refuse to compile against another version. */
#define CD_TABLE_VERSION 7

/* the two parts of the tables' CRC (the CRC kind below; cd_schema_crc.h) */
#define CD_CRC_HEAD 0u /* the scalars: crc_head */
#define CD_CRC_DATA 1u /* the arrays: crc_data */

#define CD_TABLE_MAX_MASS 24   /* compile-time limits of the core's state */
#define CD_TABLE_MAX_STATE 48
#define CD_TABLE_MAX_INPUT 20
#define CD_TABLE_MAX_SECTION 24
#define CD_TABLE_MAX_CYL 16
/* characters of a mass or section name, its terminating 0 excluded (the
 * CRC reads no further: a corrupted terminator is not followed) */
#define CD_TABLE_NAME_MAX 31
/* points of a uniform table (load, viscosity, convection, SMA): the core's
 * position in a table, (n - 1) 2^23, must fit an int32 */
#define CD_TABLE_MAX_POINTS 255
/* the excitation tables' resolution, 2^9 points per cycle: the core
 * interpolates the crank angle's low 23 bits */
#define CD_TABLE_ANGLE_BITS 9
/* rows of the gas-torque map: the constant part, per unit manifold
 * fraction, per unit heat, and (a measured trace) their cross term */
#define CD_TABLE_GAS_ROWS_MIN 3
#define CD_TABLE_GAS_ROWS_MAX 4

/* Fixed-point formats (fractional bits).  Any format lies in
 * [CD_Q_MIN, CD_Q_MAX], the generator's range: the core shifts 64-bit
 * products by differences of formats, and a shift must stay below 63.  A
 * signal (state, input, speed, temperature, power) keeps at least one
 * integer bit and no negative format: [0, CD_Q_SIGNAL_MAX]. */
#define CD_Q_MIN (-8)
#define CD_Q_MAX 62
#define CD_Q_SIGNAL_MAX 30
#define CD_Q_FRACTION 30       /* loads and the SMA fraction, 0..1 */
#define CD_Q_COEF_MAX 40       /* the damping coefficient c (a = c G in Q(q_coef + q_gain)) */
/* the ageing table's format: its entries (life fractions of a step, 1e-16
 * .. 1e-6) summed exactly with their Q23 interpolation weights in the
 * fixed core's 96-bit counter, Q(q_age + 23): at most Q95, and the
 * consumed fraction (Q30) a right shift of it */
#define CD_Q_AGE_MIN 8
#define CD_Q_AGE_MAX 72
/* the rainflow counters' compile-time limits: sections counted, residue
 * reversals per section, the S-N exponent */
#define CD_TABLE_MAX_FATIGUE 12
#define CD_RF_MAX_STACK 8
#define CD_SN_EXPONENT_MAX 31

/* the inputs: one torque per cylinder, the load, the housing, the external torque */
#define CD_TABLE_EXTRA_INPUTS 3

#define CD_TABLE_FIELDS(X, C) \
    X(C, VERSION, version, "") /* CD_TABLE_VERSION */ \
    X(C, U32, hash_lo, "")     /* FNV-1a 64 of the description's files */ \
    X(C, U32, hash_hi, "") \
    X(C, CRC, crc_head, "")    /* CRC-32 of the scalars (cd_schema_crc.h) */ \
    X(C, CRC, crc_data, "")    /* CRC-32 of the arrays */ \
    /* dimensions */ \
    X(C, DIM, n_mass, 2, CD_TABLE_MAX_MASS, "")       /* shaft masses (ring excluded) */ \
    X(C, DIM, n_state, 1, CD_TABLE_MAX_STATE, "")     /* retained real modal states */ \
    X(C, DIM, n_block, 1, T(n_state), "")             /* 1x1 and 2x2 blocks of them */ \
    X(C, DIM, n_input, T(n_cyl) + CD_TABLE_EXTRA_INPUTS, \
      T(n_cyl) + CD_TABLE_EXTRA_INPUTS, "") \
    X(C, DIM, n_section, 0, CD_TABLE_MAX_SECTION, "") /* elastic sections (shaft and branches) */ \
    X(C, DIM, n_cyl, 1, CD_TABLE_MAX_CYL, "") \
    X(C, DIM, angle_bits, CD_TABLE_ANGLE_BITS, CD_TABLE_ANGLE_BITS, "") /* 2^angle_bits points / cycle */ \
    X(C, DIM, n_load, 2, CD_TABLE_MAX_POINTS, "")     /* friction table points, uniform load 0..1 */ \
    X(C, DIM, n_gas, CD_TABLE_GAS_ROWS_MIN, CD_TABLE_GAS_ROWS_MAX, "") /* rows of gas_torque */ \
    X(C, DIM, n_boost, 1, CD_TABLE_MAX_POINTS, "")    /* points of the boost law */ \
    X(C, DIM, n_visc, 2, CD_TABLE_MAX_POINTS, "")     /* viscosity table points */ \
    X(C, DIM, n_conv, 2, CD_TABLE_MAX_POINTS, "")     /* convection table points */ \
    X(C, DIM, n_sma, 1, CD_TABLE_MAX_POINTS, "")      /* SMA gap points over phase fraction 0..1 */ \
    X(C, FLAG, has_damper, "")      /* 0: no ring, the housing input is unused */ \
    X(C, FLAG, has_feedthrough, "") /* 0: every mode kept, da and ds are not used */ \
    /* names for the host tools (not used by the step) */ \
    X(C, NAMES, mass_name, T(n_mass), "") \
    X(C, NAMES, section_name, T(n_section), "") \
    X(C, INDICES, section_mass_a, T(n_section), 0, T(n_mass) - 1, "") /* output mass indices */ \
    X(C, INDICES, section_mass_b, T(n_section), 0, T(n_mass) - 1, "") \
    X(C, INDEX, housing_mass, 0, T(n_mass) - 1, "") /* output index of the damper housing */ \
    X(C, INDEX, load_mass, 0, T(n_mass) - 1, "")    /* of the load mass */ \
    X(C, INDEX, ext_mass, 0, T(n_mass) - 1, "")     /* where the external torque acts */ \
    /* time step and the shaft in real modal form */ \
    X(C, REAL, step_s, q_time, "s") \
    X(C, INDICES, block_size, T(n_block), 1, 2, "") /* 2 (all first), then 1 */ \
    X(C, REALS, block_pq, q_pq, 2 * T(n_block), 2, "") /* p, q of each block */ \
    /* n_state x n_input; the housing column is A Bd_h */ \
    X(C, GROUPED, bd, T(n_state), T(n_input), q_bd, T(n_state), q_bd, "per N m") \
    /* 2 n_mass x n_state: the angle rows (rad, q_ca), then the speed rows (rad/s, q_cs) */ \
    X(C, GROUPED, cas, 2 * T(n_mass), T(n_state), q_ca, T(n_mass), q_cs, "rad or rad/s") \
    /* n_mass x n_input, static correction of the truncated modes (if has_feedthrough) */ \
    X(C, REALS, da, q_da, T(has_feedthrough) * T(n_mass) * T(n_input), T(n_input), "rad per N m") \
    X(C, REALS, ds, q_ds, T(has_feedthrough) * T(n_mass) * T(n_input), T(n_input), "rad/s per N m") \
    X(C, REALS, ca_h, q_ca_h, T(n_mass), 0, "rad per N m")   /* Ca Bd_h, per N m of film torque */ \
    X(C, REALS, cs_h, q_cs_h, T(n_mass), 0, "rad/s per N m") /* Cs Bd_h */ \
    X(C, REALS, section_k, q_k, T(n_section), 0, "N m/rad") \
    X(C, REALS, stress_per_torque, q_stress_per_torque, T(n_section), 0, "1/m3") /* SCF 16 / (pi d^3); 0 none */ \
    /* rad/s at the housing after one step of 1 N m there */ \
    X(C, REAL, housing_speed_gain, q_gain, "rad/s per N m") \
    /* excitation */ \
    X(C, U32S, cyl_phase, T(n_cyl), "2^32 = 720 deg") /* firing offsets */ \
    /* n_gas x 2^angle_bits: the gas torque of one cylinder, exactly affine \
     * in the manifold fraction g (the intake and exhaust pressures' share of \
     * full boost, ambient at 0) and bilinear with the heat fraction h (the \
     * fuel's share of full load): T = row0 + g row1 + h row2 + g h row3 \
     * (row3 only with a measured trace; a Wiebe cycle has none).  Fired at \
     * load L and speed n: g = L boost(n), h = L; a misfire: h = 0 */ \
    X(C, REALS, gas_torque, q_gas, T(n_gas) << T(angle_bits), 8, "N m") \
    X(C, REALS, gas_mean, q_gas, T(n_gas), 0, "N m") /* cycle mean of each row */ \
    /* n_load: the friction torque at the throws over load, taken off every \
     * cylinder (fired or not) and put back at the load mass */ \
    X(C, REALS, friction_nm, q_gas, T(n_load), 0, "N m") \
    /* the boost law: the full-load manifold fraction at speed, linear between \
     * ascending speeds and constant beyond the ends; slope per segment (the \
     * last 0) */ \
    X(C, REALS, boost_rpm, q_rpm, T(n_boost), 0, "rpm") \
    X(C, REALS, boost_fraction, q_load, T(n_boost), 0, "") \
    X(C, REALS, boost_slope_per_rpm, q_boost_slope, T(n_boost), 0, "1/rpm") \
    /* 2^angle_bits: reciprocating torque / rpm^2 */ \
    X(C, REALS, inertia_shape, q_inertia_shape, 1 << T(angle_bits), 8, "N m/rpm2") \
    X(C, REAL, rpm_to_phase, q_rpm_to_phase, "phase per step per rpm") \
    /* damper: ring, oil, heat, SMA gap */ \
    X(C, REAL, ring_step_per_inertia, q_ring, "rad/s per N m") /* step_s / J_ring */ \
    X(C, REAL, visc_t0_degc, q_temp, "degC")                   /* first point of the viscosity table */ \
    X(C, REAL, visc_inv_step_per_degc, q_visc_step, "1/K")     /* 1 / table spacing */ \
    X(C, REALS, eta, q_eta, T(n_visc), 8, "Pa s")              /* dynamic viscosity */ \
    X(C, REAL, shear_axial_m3, q_shear, "m3")                  /* S of the faces */ \
    /* S of the cylinders over the SMA fraction (1 point without SMA) */ \
    X(C, REALS, shear_radial_m3, q_shear, T(n_sma), 0, "m3") \
    X(C, REALS, gap_radial_m, q_gap, T(n_sma), 0, "m")         /* the radial gap there */ \
    X(C, REAL, step_heat_k_per_w, q_heat, "K/W")               /* step_s / heat capacity */ \
    X(C, REAL, conv_rpm0, q_rpm, "rpm")                        /* first point of the convection table */ \
    X(C, REAL, conv_inv_step_per_rpm, q_conv_step, "1/rpm") \
    X(C, REALS, conv_w_per_k, q_conv, T(n_conv), 8, "W/K") \
    X(C, REAL, engine_conductance_w_per_k, q_conv, "W/K") \
    X(C, REAL, sma_as_degc, q_temp, "degC") \
    X(C, REAL, sma_af_degc, q_temp, "degC") \
    X(C, REAL, sma_ms_degc, q_temp, "degC") \
    X(C, REAL, sma_mf_degc, q_temp, "degC") \
    /* the Maxwell film of a viscoelastic oil (0: Newtonian, no table): at \
     * the viscosity table's temperatures, tau / (tau + step_s) with the \
     * oil's relaxation time tau = eta / G (tools/physics/maxwell.h) */ \
    X(C, FLAG, has_maxwell, "") \
    X(C, REALS, maxwell_keep, q_load, T(has_maxwell) * T(n_visc), 8, "") \
    /* input clamps and warning limits */ \
    X(C, REAL, speed_min_rpm, q_rpm, "rpm")     /* clamp of the speed input: the description's \
                                                 * speed_min_rpm (0 without cylinders) .. 1.25 x \
                                                 * speed_max_rpm (overspeed) */ \
    X(C, REAL, speed_max_rpm, q_rpm, "rpm") \
    X(C, REAL, temp_min_degc, q_temp, "degC")   /* clamp of temperatures (table range) */ \
    X(C, REAL, temp_max_degc, q_temp, "degC") \
    X(C, REAL, oil_limit_degc, q_temp, "degC")  /* over-temperature flag */ \
    X(C, REAL, stress_limit_pa, q_stress, "Pa") /* over-stress flag: the alternating allowable */ \
    X(C, REAL, ext_torque_max_nm, q_input, "N m") /* clamp of the external torque */ \
    /* the over-stress criterion (crankdamp.h, CD_FLAG_OVER_STRESS): the \
     * alternating nominal stress |T - T_mean| 16 / (pi d^3) against \
     * stress_limit_pa, T_mean the section's static torque under the \
     * cylinders' cycle means (taken out at the load mass): T_mean = \
     * mean_gain_sum m_fired + sum over the misfiring c of mean_gain (m_misfired - m_fired) */ \
    X(C, REALS, nominal_stress_per_torque, q_stress_per_torque, T(n_section), 0, "1/m3") /* 16 / (pi d^3); 0 none */ \
    X(C, REALS, mean_gain, q_mean_gain, T(n_section) * T(n_cyl), T(n_cyl), "") /* [section][cylinder], N m per N m */ \
    X(C, REALS, mean_gain_sum, q_mean_gain, T(n_section), 0, "")   /* over the cylinders */ \
    /* fixed-point formats: the arrays and scalars above name theirs; the \
     * signals' formats are set from the worst case with head-room */ \
    X(C, FORMAT, q_time, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_pq, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_bd, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_state, 0, CD_Q_SIGNAL_MAX, "")   /* modal states */ \
    X(C, FORMAT, q_input, 0, CD_Q_SIGNAL_MAX, "")   /* input torques */ \
    X(C, FORMAT, q_ca, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_da, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_angle, CD_Q_MIN, CD_Q_MAX, "")   /* output angles */ \
    X(C, FORMAT, q_cs, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_ds, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_speed, 0, CD_Q_SIGNAL_MAX, "")   /* output speeds */ \
    X(C, FORMAT, q_k, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_torque, CD_Q_MIN, CD_Q_MAX, "")  /* section torques */ \
    X(C, FORMAT, q_stress_per_torque, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_stress, CD_Q_MIN, CD_Q_MAX, "")  /* stresses */ \
    X(C, FORMAT, q_gain, 0, CD_Q_MAX, "")           /* the core forms 2^(q_gain + q) */ \
    X(C, FORMAT, q_gas, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_boost_slope, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_inertia_shape, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_rpm_to_phase, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_rpm, CD_Q_MIN, CD_Q_MAX, "")     /* every speed in rpm */ \
    X(C, FORMAT, q_load, CD_Q_FRACTION, CD_Q_FRACTION, "") /* load, SMA fraction */ \
    X(C, FORMAT, q_ring, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_eta, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_shear, CD_Q_MIN, CD_Q_MAX, "")   /* both shear_* */ \
    X(C, FORMAT, q_coef, 0, CD_Q_COEF_MAX, "")      /* damping coefficient */ \
    X(C, FORMAT, q_temp, 0, CD_Q_SIGNAL_MAX, "")    /* every temperature */ \
    X(C, FORMAT, q_heat, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_conv, CD_Q_MIN, CD_Q_MAX, "")    /* conv_w_per_k, engine_conductance */ \
    X(C, FORMAT, q_power, 0, CD_Q_SIGNAL_MAX, "")   /* damper power */ \
    X(C, FORMAT, q_visc_step, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_conv_step, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_gap, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_rpm2, CD_Q_MIN, CD_Q_MAX, "")    /* a speed squared in rpm2 (inertia torque) */ \
    X(C, FORMAT, q_ca_h, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_cs_h, CD_Q_MIN, CD_Q_MAX, "") \
    /* health (the ECU's running counters; the core's "health" section): \
     * the oil's thermo-oxidative ageing, life consumed per step over the \
     * oil temperature (uniform from age_t0_degc; zeros without ageing) */ \
    X(C, FLAG, has_health, "")                        /* has_ageing or has_fatigue: the step's one test */ \
    X(C, FLAG, has_ageing, "")                        /* 0: no ageing counted */ \
    X(C, DIM, n_age, 2, CD_TABLE_MAX_POINTS, "")      /* points of the ageing table */ \
    X(C, REAL, age_t0_degc, q_temp, "degC")           /* its first point */ \
    X(C, REAL, age_inv_step_per_degc, q_age_step, "1/K") \
    X(C, REALS, age_per_step, q_age, T(n_age), 8, "1") /* life fraction per step at each point */ \
    X(C, REAL, age_step_h, q_age_step_h, "h")         /* the step in hours */ \
    X(C, REAL, age_remaining_max_h, q_age_hours, "h") /* remaining life held at this */ \
    X(C, FORMAT, q_age_step, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_age, CD_Q_AGE_MIN, CD_Q_AGE_MAX, "") /* the core's 96-bit sum: see crankdamp.h */ \
    X(C, FORMAT, q_age_step_h, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_age_hours, 0, CD_Q_SIGNAL_MAX, "") /* remaining hours */ \
    /* streaming rainflow and Miner damage per section: the nominal shear \
     * stress of the sections with a stress factor (fat_section), as rows \
     * over the free state, the film torque's share and the feed-through */ \
    X(C, FLAG, has_fatigue, "")                       /* 0: no damage counted */ \
    X(C, DIM, n_fat, 0, CD_TABLE_MAX_FATIGUE, "")     /* sections counted */ \
    X(C, INDICES, fat_section, T(n_fat), 0, T(n_section) - 1, "") /* their section indices */ \
    X(C, DIM, rf_stack, 4, CD_RF_MAX_STACK, "")       /* residue reversals per section (a power of 2) */ \
    X(C, GROUPED, fat_rows, T(n_fat), T(n_state), q_fat, T(n_fat), q_fat, "Pa") \
    X(C, REALS, fat_h, q_fat_h, T(n_fat), 0, "Pa per N m")  /* the film torque's share */ \
    X(C, REALS, fat_d, q_fat_d, T(has_feedthrough) * T(n_fat) * T(n_input), T(n_input), "Pa per N m") \
    X(C, INDEX, fat_correction, 0, 2, "")             /* mean stress: 0 none, 1 Goodman, 2 Gerber */ \
    X(C, REAL, fat_inv_limit, q_fat_inv, "1/Pa")      /* 1 / the fatigue limit (the S-N knee) */ \
    X(C, REAL, fat_inv_ultimate, q_fat_inv_u, "1/Pa") /* 1 / the ultimate shear strength */ \
    X(C, DIM, sn_exponent, 1, CD_SN_EXPONENT_MAX, "") /* Basquin slope k above the limit */ \
    X(C, DIM, sn_exponent_low, 0, 2 * CD_SN_EXPONENT_MAX, "") /* below it (0: no damage) */ \
    X(C, REAL, sn_inv_knee, q_sn, "1")                /* 1 / the knee's cycles */ \
    X(C, DIM, fat_rate_steps, 1, 65535, "")           /* steps of the damage rate's window */ \
    X(C, REAL, fat_rate_per_h, q_fat_rate, "1/h")     /* 1 / that window in hours */ \
    X(C, FORMAT, q_fat, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_fat_h, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_fat_d, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_fat_inv, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_fat_inv_u, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_sn, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_fat_rate, CD_Q_MIN, CD_Q_MAX, "") \
    X(C, FORMAT, q_damage, 0, CD_Q_SIGNAL_MAX, "")    /* damage outputs */ \
    X(C, FORMAT, q_damage_rate, 0, CD_Q_SIGNAL_MAX, "") /* damage per hour */ \
    X(C, FORMAT, q_mean_gain, CD_Q_MIN, CD_Q_MAX, "")

/* Rules between fields: X(C, KIND, name, condition), the condition true
 * for valid tables.  TABLE: every build (CD_ERR_TABLE); FIXED: the fixed
 * build only (CD_ERR_TABLE).  The block structure (2x2 blocks first, their
 * sizes summing to n_state) is checked by cd_init itself. */
#define CD_TABLE_RULES(X, C) \
    X(C, TABLE, speed_range, R(speed_max_rpm) > R(speed_min_rpm)) \
    X(C, TABLE, temp_range, R(temp_max_degc) > R(temp_min_degc)) \
    X(C, TABLE, step_positive, R(step_s) > 0) \
    X(C, TABLE, visc_spacing, R(visc_inv_step_per_degc) > 0) \
    X(C, TABLE, conv_spacing, R(conv_inv_step_per_rpm) > 0) \
    X(C, TABLE, heat_step, R(step_heat_k_per_w) >= 0) \
    X(C, TABLE, ring_inertia, !T(has_damper) || R(ring_step_per_inertia) > 0) \
    /* the SMA's hysteresis loop (austenite start/finish on heating, \
     * martensite start/finish on cooling) */ \
    X(C, TABLE, sma_cooling, T(n_sma) <= 1 || R(sma_mf_degc) < R(sma_ms_degc)) \
    X(C, TABLE, sma_heating, T(n_sma) <= 1 || R(sma_as_degc) < R(sma_af_degc)) \
    X(C, TABLE, sma_starts, T(n_sma) <= 1 || R(sma_mf_degc) <= R(sma_as_degc)) \
    X(C, TABLE, sma_finishes, T(n_sma) <= 1 || R(sma_ms_degc) <= R(sma_af_degc)) \
    /* products summed in one accumulator need one format */ \
    X(C, FIXED, pq_bd_sum, Q(q_pq) + Q(q_state) == Q(q_bd) + Q(q_input)) \
    X(C, FIXED, ca_sum, Q(q_ca) + Q(q_state) == Q(q_ca_h) + Q(q_input)) \
    X(C, FIXED, cs_sum, Q(q_cs) + Q(q_state) == Q(q_cs_h) + Q(q_input)) \
    X(C, FIXED, fat_sum, Q(q_fat) + Q(q_state) == Q(q_fat_h) + Q(q_input)) \
    /* the rainflow residue is a ring indexed with a mask */ \
    X(C, TABLE, rf_stack_pow2, (T(rf_stack) & (T(rf_stack) - 1)) == 0) \
    /* the heat step's shift, power x (step / heat capacity) to the oil \
     * temperature's CD_TEMP_EXTRA_BITS (crankdamp.h) finer format */ \
    X(C, FIXED, heat_shift_min, Q(q_power) + Q(q_heat) - Q(q_temp) - CD_TEMP_EXTRA_BITS >= 1) \
    X(C, FIXED, heat_shift_max, Q(q_power) + Q(q_heat) - Q(q_temp) - CD_TEMP_EXTRA_BITS <= CD_Q_MAX)

#endif
