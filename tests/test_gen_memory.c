/* test_gen_memory.c - tools/gen/gen_memory.c, the generator's tables in
 * memory for the number type chosen at run time: each of the three types
 * gives tables its core accepts (cd_init checks the CRC fields against its
 * own sums of the values), with CRC fields that differ between the types
 * (their values differ); a number type that is none of the three is
 * refused with a message naming it, and destroying NULL does nothing. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "cd_host.h"
#include "crankdamp.h"
#include "gen_memory.h"
#include "support_core.h"

static void test_types(void **state)
{
    static const int nums[3] = {CD_NUM_DOUBLE, CD_NUM_FLOAT, CD_NUM_FIXED};
    cd_gen *g = sc_reference_gen();
    uint32_t head[3], data[3];
    cd_err err;
    int k, j;
    (void)state;
    for (k = 0; k < 3; ++k) {
        gen_memory *m = gen_memory_create(g, nums[k], &err);
        cd_host_model *h;
        int rc = -1;
        assert_non_null(m);
        head[k] = gen_memory_crc(m, CD_CRC_HEAD);
        data[k] = gen_memory_crc(m, CD_CRC_DATA);
        h = cd_host_create(gen_memory_tables(m), sc_all_types[k], 40.0, &rc);
        assert_int_equal(rc, 0);
        assert_non_null(h);
        cd_host_destroy(h);
        gen_memory_destroy(m);
        for (j = 0; j < k; ++j) {
            assert_true(head[j] != head[k] && data[j] != data[k]);
        }
    }
    memset(&err, 0, sizeof err);
    assert_null(gen_memory_create(g, 7, &err));
    assert_string_equal(err.msg, "tables in memory: no such number type (7)");
    gen_memory_destroy(NULL);
    free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_types),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
