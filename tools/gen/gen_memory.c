/* gen_memory.c - gen_memory for the number type chosen at run time. */
#include "gen_memory.h"

#include <stdlib.h>

struct gen_memory {
    int num;       /* CD_NUM_* */
    void *tables;  /* the per-type impl, whose first member is the cd_tables */
};

gen_memory *gen_memory_create(const cd_gen *g, int num, cd_err *err)
{
    gen_memory *m = calloc(1, sizeof *m);
    if (m == NULL) {
        cd_err_set(err, g->source, 0, "", "out of memory");
        return NULL;
    }
    m->num = num;
    switch (num) {
    case CD_NUM_DOUBLE: m->tables = gen_memory_create_f64(g, err); break;
    case CD_NUM_FLOAT: m->tables = gen_memory_create_f32(g, err); break;
    case CD_NUM_FIXED: m->tables = gen_memory_create_q31(g, err); break;
    default: cd_err_set(err, g->source, 0, "", "tables in memory: no such number type (%d)", num); break;
    }
    if (m->tables == NULL) { /* err says why */
        free(m);
        return NULL;
    }
    return m;
}

const void *gen_memory_tables(const gen_memory *m)
{
    return m->tables;
}

void gen_memory_destroy(void *p)
{
    gen_memory *m = p;
    if (m == NULL) {
        return;
    }
    switch (m->num) { /* one of the three: gen_memory_create refuses others */
    case CD_NUM_DOUBLE: gen_memory_destroy_f64(m->tables); break;
    case CD_NUM_FLOAT: gen_memory_destroy_f32(m->tables); break;
    default: gen_memory_destroy_q31(m->tables); break;
    }
    free(m);
}

uint32_t gen_memory_crc(const gen_memory *m, unsigned part)
{
    switch (m->num) {
    case CD_NUM_DOUBLE: return gen_memory_crc_f64(m->tables, part);
    case CD_NUM_FLOAT: return gen_memory_crc_f32(m->tables, part);
    default: return gen_memory_crc_q31(m->tables, part);
    }
}
