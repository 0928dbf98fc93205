/* a2l_health.c - the core's cd_output and cd_tables of one number type
 * as bytes, for tests/test_gen_a2l_health.c (the Makefile builds every
 * file of tests/per_type once per type with -DCD_NUM and -DCD_SUFFIX):
 * where this build's compiler puts the health members (offsetof), the
 * raw outputs after a run (the bytes a calibration tool reads at those
 * addresses), and the raw bytes of a table scalar. */
#include "cd_host.h"
#include "cd_host_num.h"
#include "crankdamp.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)

/* what the test asks of the build */
typedef struct {
    long oil_life_used, oil_life_remaining_h, fatigue_damage, fatigue_damage_rate_per_h, fatigue_max_section, flags;
    long real_size;     /* sizeof (cd_real) */
    int real_is_signed_int; /* cd_real an integer type with a sign (the fixed build) */
    long output_size;   /* sizeof (cd_output) */
} a2l_layout;

void CAT(a2l_health_layout, CD_SUFFIX)(a2l_layout *l);
long CAT(a2l_health_run, CD_SUFFIX)(const void *tables, const cd_host_input *in, double oil0_degc, long n_steps,
                                    unsigned char *bytes, size_t cap);
int CAT(a2l_health_table_raw, CD_SUFFIX)(const void *tables, const char *field, unsigned char raw[4]);

void CAT(a2l_health_layout, CD_SUFFIX)(a2l_layout *l)
{
    l->oil_life_used = (long)offsetof(cd_output, oil_life_used);
    l->oil_life_remaining_h = (long)offsetof(cd_output, oil_life_remaining_h);
    l->fatigue_damage = (long)offsetof(cd_output, fatigue_damage);
    l->fatigue_damage_rate_per_h = (long)offsetof(cd_output, fatigue_damage_rate_per_h);
    l->fatigue_max_section = (long)offsetof(cd_output, fatigue_max_section);
    l->flags = (long)offsetof(cd_output, flags);
    l->real_size = (long)sizeof(cd_real);
    l->real_is_signed_int = (cd_real)1 / (cd_real)2 == 0 && (cd_real)-1 < 0;
    l->output_size = (long)sizeof(cd_output);
}

/* cd_init at oil0_degc, n_steps of cd_step at the constant input in, then
 * cd_outputs of every group (as cd_host_run does: the same bits); the
 * cd_output's bytes into bytes.  Its size, or cd_init's error (< 0). */
long CAT(a2l_health_run, CD_SUFFIX)(const void *tables, const cd_host_input *in, double oil0_degc, long n_steps,
                                    unsigned char *bytes, size_t cap)
{
    const cd_tables *t = tables;
    static cd_state s; /* (the tests run one at a time) */
    cd_input ci;
    cd_output co;
    long k;
    int rc = (int)cd_init(&s, t, to_real(oil0_degc, t->q_temp));
    if (rc != 0) {
        return rc;
    }
    if (cap < sizeof co) {
        return -100;
    }
    ci.speed_rpm = to_real(in->speed_rpm, t->q_rpm);
    ci.load = to_real(in->load, t->q_load);
    ci.air_temp_degc = to_real(in->air_temp_degc, t->q_temp);
    ci.engine_temp_degc = to_real(in->engine_temp_degc, t->q_temp);
    ci.fire_mask = in->fire_mask;
    ci.engine_torque_off = in->engine_torque_off ? 1u : 0u;
    ci.ext_torque_nm = to_real(in->ext_torque_nm, t->q_input);
    ci.angle_valid = 0u;
    ci.crank_phase = 0u;
    memset(&co, 0, sizeof co);
    for (k = 0; k < n_steps; ++k) {
        (void)cd_step(&s, &ci);
    }
    cd_outputs(&s, CD_OUT_ALL, &co);
    memcpy(bytes, &co, sizeof co);
    return (long)sizeof co;
}

/* The raw bytes of one of the health table scalars the A2L makes
 * calibratable; -1 for another name. */
int CAT(a2l_health_table_raw, CD_SUFFIX)(const void *tables, const char *field, unsigned char raw[4])
{
    const cd_tables *t = tables;
    const cd_real *v = NULL;
    if (strcmp(field, "age_remaining_max_h") == 0) {
        v = &t->age_remaining_max_h;
    } else if (strcmp(field, "fat_inv_limit") == 0) {
        v = &t->fat_inv_limit;
    } else if (strcmp(field, "fat_inv_ultimate") == 0) {
        v = &t->fat_inv_ultimate;
    } else if (strcmp(field, "sn_inv_knee") == 0) {
        v = &t->sn_inv_knee;
    }
    if (v == NULL || sizeof *v != 4) {
        return -1;
    }
    memcpy(raw, v, 4);
    return 0;
}
