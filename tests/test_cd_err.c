/* test_cd_err.c - tools/io/cd_err.c: the "file:line: field: message" of
 * every refusal, as printed (cd_err_print) against strings written out by
 * hand:
 *
 *  - the parts: no line when it is 0, no field when it is empty, the
 *    program's name when there is no file;
 *  - the text from input files passes as UTF-8 (RFC 3629: a lead byte
 *    C2..DF, E0..EF or F0..F4 and 1, 2 or 3 continuation bytes 80..BF)
 *    and every other byte, control bytes included, is written as \xNN: a
 *    lead byte without its continuation bytes, a stray continuation byte,
 *    the overlong lead bytes C0 and C1, F5 and over, DEL;
 *  - a file name longer than the record holds is cut at its capacity, not
 *    written past it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cd_err.h"

/* cd_err_print of err into a string (free it) */
static char *printed(const cd_err *err)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    assert_non_null(mem);
    cd_err_print(err, mem);
    assert_int_equal(fclose(mem), 0);
    return buf;
}

static void expect(const cd_err *err, const char *want)
{
    char *got = printed(err);
    if (strcmp(got, want) != 0) {
        fail_msg("printed '%s', want '%s'", got, want);
    }
    free(got);
}

static void test_parts(void **state)
{
    cd_err err;
    (void)state;
    assert_int_equal(cd_err_set(&err, "a.ini", 12, "bore_m", "must be > %d", 0), -1);
    expect(&err, "a.ini:12: bore_m: must be > 0\n");
    (void)cd_err_set(&err, "a.ini", 0, "", "no [engine] section");
    expect(&err, "a.ini: no [engine] section\n");
    (void)cd_err_set(&err, NULL, 0, NULL, "out of memory");
    expect(&err, "crankdamp: out of memory\n");
    /* a NULL record: only the status */
    assert_int_equal(cd_err_set(NULL, "a.ini", 1, "k", "x"), -1);
}

static void test_utf8(void **state)
{
    static const struct {
        const char *in, *out;
    } cases[] = {
        {"\xc3\xa9", "\xc3\xa9"},                 /* e acute, 2 bytes */
        {"\xe2\x82\xac", "\xe2\x82\xac"},         /* euro sign, 3 bytes */
        {"\xf0\x9f\x98\x80", "\xf0\x9f\x98\x80"}, /* an emoji, 4 bytes */
        {"\xe2\x82x", "\\xe2\\x82x"},             /* 3-byte lead, one continuation, then ASCII */
        {"\xf0\x9f\x98", "\\xf0\\x9f\\x98"},      /* 4-byte lead cut by the end of the text */
        {"\x80", "\\x80"},                        /* a continuation byte alone */
        {"\xc0\xaf", "\\xc0\\xaf"},               /* overlong '/' */
        {"\xf5\x80\x80\x80", "\\xf5\\x80\\x80\\x80"}, /* beyond U+10FFFF */
        {"a\x7f" "b\tc", "a\\x7fb\\x09c"},        /* DEL and a tab */
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        cd_err err;
        char want[128];
        (void)cd_err_set(&err, "f.csv", 2, "name", "'%s' unknown", cases[i].in);
        snprintf(want, sizeof want, "f.csv:2: name: '%s' unknown\n", cases[i].out);
        expect(&err, want);
    }
}

static void test_long_file(void **state)
{
    static char path[3 * CD_ERR_FILE_LEN], want[4 * CD_ERR_FILE_LEN];
    cd_err err;
    (void)state;
    memset(path, 'p', sizeof path - 1u);
    path[sizeof path - 1u] = '\0';
    (void)cd_err_set(&err, path, 3, "k", "bad");
    assert_int_equal(strlen(err.file), (size_t)CD_ERR_FILE_LEN - 1u);
    memset(want, 'p', CD_ERR_FILE_LEN - 1u);
    strcpy(want + CD_ERR_FILE_LEN - 1u, ":3: k: bad\n");
    expect(&err, want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parts),
        cmocka_unit_test(test_utf8),
        cmocka_unit_test(test_long_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
