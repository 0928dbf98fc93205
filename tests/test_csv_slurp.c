/* test_csv_slurp.c - tools/io/csvread.c's reading of a whole input file
 * (every description and CSV goes through it): refused by name and
 * reason, nothing returned,
 *
 *  - a file holding a NUL byte: not a text file, at the line of the first
 *    NUL (lines counted by hand);
 *  - a file larger than CSV_MAX_FILE (64 MiB; a sparse file here);
 *  - a character device (/dev/null) and a directory: not regular files;
 *
 * and a text of exactly the bytes written accepted, its length exact. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvread.h"

#define DIR_T "build/test_csv_slurp"

static int setup(void **state)
{
    (void)state;
    return system("mkdir -p " DIR_T) == 0 ? 0 : -1;
}

static void write_bytes(const char *path, const char *bytes, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static void refused(const char *path, int line, const char *msg)
{
    char *text = (char *)1;
    size_t len = 1;
    cd_err err;
    memset(&err, 0, sizeof err);
    assert_int_equal(csv_slurp(path, &text, &len, NULL, &err), -1);
    assert_null(text);
    assert_int_equal(len, 0);
    assert_string_equal(err.file, path);
    assert_int_equal(err.line, line);
    if (strcmp(err.msg, msg) != 0) {
        fail_msg("%s: '%s', want '%s'", path, err.msg, msg);
    }
}

static void test_text(void **state)
{
    static const char ok[] = "rpm,load\n1500,1\n";
    char *text = NULL;
    size_t len = 0;
    cd_err err;
    (void)state;
    write_bytes(DIR_T "/ok.csv", ok, sizeof ok - 1u);
    assert_int_equal(csv_slurp(DIR_T "/ok.csv", &text, &len, NULL, &err), 0);
    assert_int_equal(len, sizeof ok - 1u);
    assert_memory_equal(text, ok, len);
    free(text);
}

static void test_nul(void **state)
{
    static const char on_1[] = "a\0b\n";
    static const char on_3[] = "a,b\n1,2\n3,\0\n4,5\n";
    (void)state;
    write_bytes(DIR_T "/nul1.csv", on_1, sizeof on_1 - 1u);
    refused(DIR_T "/nul1.csv", 1, "NUL byte: not a text file");
    write_bytes(DIR_T "/nul3.csv", on_3, sizeof on_3 - 1u);
    refused(DIR_T "/nul3.csv", 3, "NUL byte: not a text file");
}

static void test_not_regular_or_too_large(void **state)
{
    char msg[64];
    (void)state;
    refused("/dev/null", 0, "is a device: give a regular file");
    refused(DIR_T, 0, "is a directory: give a regular file");
    /* one byte over the limit */
    assert_int_equal(system("truncate -s 67108865 " DIR_T "/big.csv"), 0);
    snprintf(msg, sizeof msg, "file larger than %ld bytes", CSV_MAX_FILE);
    refused(DIR_T "/big.csv", 0, msg);
    assert_int_equal(remove(DIR_T "/big.csv"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_text),
        cmocka_unit_test(test_nul),
        cmocka_unit_test(test_not_regular_or_too_large),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
