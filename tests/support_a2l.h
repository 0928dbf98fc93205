/* support_a2l.h - a reader of ASAP2 (ASAM MCD-2 MC) files written for the
 * tests, independent of the generator (tools/gen/gen_a2l.c): the file as
 * tokens, its blocks by kind and name, a MEASUREMENT's fields, a value's
 * physical value from its raw bytes by the data type and COMPU_METHOD, a
 * COMPU_VTAB's verbal values.  Every function fails the calling CMocka
 * test on a malformed file. */
#ifndef CD_SUPPORT_A2L_H
#define CD_SUPPORT_A2L_H

#include <stddef.h>

#define SA_MAX_TOK 80000

typedef struct {
    char *text;
    char *tok[SA_MAX_TOK]; /* words and "strings" (without quotes) */
    int n;
} sa_file;

/* A MEASUREMENT as a tool reads it. */
typedef struct {
    const char *type, *conv, *symbol;
    double lo, hi;
    long offset;
} sa_meas;

/* The file at path read and split into tokens (free(a->text) after). */
void sa_load(sa_file *a, const char *path);

/* Split a->text into tokens: "strings" (without their quotes), words;
 * comments (C and C++ style) skipped. */
void sa_tokenize(sa_file *a);

/* Token i is s. */
int sa_is(const sa_file *a, int i, const char *s);

/* The token index of "/begin kind name", -1 if none. */
int sa_find_block(const sa_file *a, const char *kind, const char *name);

/* The index of the token after keyword kw inside the block at b (-1: none). */
int sa_in_block(const sa_file *a, int b, const char *kw);

/* The number of blocks of kind whose name starts with prefix. */
int sa_count_blocks(const sa_file *a, const char *kind, const char *prefix);

/* The MEASUREMENT name into m: 0, or -1 when there is none. */
int sa_get_meas(const sa_file *a, const char *name, sa_meas *m);

/* The physical value of 4 raw bytes (little endian, as the host) of data
 * type type (SLONG, FLOAT32_IEEE) by the COMPU_METHOD conv (LINEAR, or
 * NO_COMPU_METHOD: the identity). */
double sa_phys_of(const sa_file *a, const char *type, const char *conv, const unsigned char *raw);

/* The verbal value of v in the COMPU_VTAB of the TAB_VERB method conv
 * (NULL: none). */
const char *sa_verbal(const sa_file *a, const char *conv, unsigned v);

/* The identifier a mass or section name has in the file: prefix "." name
 * with every '-' written "__" (ASAM MCD-2 MC identifiers hold letters,
 * digits, '_' and '.' only). */
void sa_ident(const char *prefix, const char *name, char *out, size_t cap);

/* Every block's name (MEASUREMENT, CHARACTERISTIC, COMPU_METHOD,
 * COMPU_VTAB, RECORD_LAYOUT) a valid ASAP2 identifier: a letter or '_'
 * first, then letters, digits, '_', '.', '[' and ']'; returns how many. */
int sa_check_identifiers(const sa_file *a);

/* Every /begin has its /end, in order. */
void sa_check_nesting(const sa_file *a);

#endif
