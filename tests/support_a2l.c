/* support_a2l.c - the tests' ASAP2 reader (support_a2l.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support_a2l.h"
#include "support_core.h"

#include <stdlib.h>
#include <string.h>

void sa_load(sa_file *a, const char *path)
{
    a->text = sc_read_file(path, NULL);
    sa_tokenize(a);
}

void sa_tokenize(sa_file *a)
{
    char *p = a->text;
    a->n = 0;
    while (*p != '\0' && a->n < SA_MAX_TOK) {
        if (p[0] == '/' && p[1] == '*') {
            char *e = strstr(p + 2, "*/");
            assert_non_null(e);
            p = e + 2;
        } else if (p[0] == '/' && p[1] == '/') {
            while (*p != '\0' && *p != '\n') {
                ++p;
            }
        } else if (*p == '"') {
            char *e = strchr(p + 1, '"');
            assert_non_null(e);
            *e = '\0';
            a->tok[a->n++] = p + 1;
            p = e + 1;
        } else if (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') {
            ++p;
        } else {
            a->tok[a->n++] = p;
            while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') {
                ++p;
            }
            if (*p != '\0') {
                *p++ = '\0';
            }
        }
    }
    assert_true(a->n < SA_MAX_TOK);
}

int sa_is(const sa_file *a, int i, const char *s)
{
    return i >= 0 && i < a->n && strcmp(a->tok[i], s) == 0;
}

int sa_find_block(const sa_file *a, const char *kind, const char *name)
{
    int i;
    for (i = 0; i + 2 < a->n; ++i) {
        if (sa_is(a, i, "/begin") && sa_is(a, i + 1, kind) && sa_is(a, i + 2, name)) {
            return i;
        }
    }
    return -1;
}

int sa_in_block(const sa_file *a, int b, const char *kw)
{
    int i;
    for (i = b + 2; i < a->n && !sa_is(a, i, "/end"); ++i) {
        if (sa_is(a, i, kw)) {
            return i + 1;
        }
    }
    return -1;
}

int sa_count_blocks(const sa_file *a, const char *kind, const char *prefix)
{
    int i, n = 0;
    for (i = 0; i + 2 < a->n; ++i) {
        n += sa_is(a, i, "/begin") && sa_is(a, i + 1, kind) && strncmp(a->tok[i + 2], prefix, strlen(prefix)) == 0;
    }
    return n;
}

int sa_get_meas(const sa_file *a, const char *name, sa_meas *m)
{
    const int b = sa_find_block(a, "MEASUREMENT", name);
    int s;
    if (b < 0) {
        return -1;
    }
    /* Name LongId Datatype Conversion Resolution Accuracy Lower Upper */
    m->type = a->tok[b + 4];
    m->conv = a->tok[b + 5];
    m->lo = strtod(a->tok[b + 8], NULL);
    m->hi = strtod(a->tok[b + 9], NULL);
    s = sa_in_block(a, b, "SYMBOL_LINK");
    assert_true(s > 0 && s + 1 < a->n);
    m->symbol = a->tok[s];
    m->offset = strtol(a->tok[s + 1], NULL, 10);
    return 0;
}

/* phys of raw bytes by the data type and the COMPU_METHOD conv (LINEAR or
 * the identity NO_COMPU_METHOD) */
double sa_phys_of(const sa_file *a, const char *type, const char *conv, const unsigned char *raw)
{
    double x;
    if (strcmp(type, "SLONG") == 0) {
        int32_t v;
        memcpy(&v, raw, 4);
        x = (double)v;
    } else if (strcmp(type, "FLOAT32_IEEE") == 0) {
        float v;
        memcpy(&v, raw, 4);
        x = (double)v;
    } else {
        fail_msg("data type %s", type);
        return 0.0;
    }
    if (strcmp(conv, "NO_COMPU_METHOD") == 0) {
        return x;
    } else {
        const int b = sa_find_block(a, "COMPU_METHOD", conv);
        int c;
        if (b < 0 || !sa_is(a, b + 4, "LINEAR")) {
            fail_msg("COMPU_METHOD %s: %s", conv, b < 0 ? "not defined" : "not LINEAR");
        }
        c = sa_in_block(a, b, "COEFFS_LINEAR");
        assert_true(c > 0 && c + 1 < a->n);
        return strtod(a->tok[c], NULL) * x + strtod(a->tok[c + 1], NULL);
    }
}

/* the verbal value of index v in the COMPU_VTAB a TAB_VERB method names */
const char *sa_verbal(const sa_file *a, const char *conv, unsigned v)
{
    int b = sa_find_block(a, "COMPU_METHOD", conv), r, n, i;
    if (b < 0 || !sa_is(a, b + 4, "TAB_VERB")) {
        fail_msg("COMPU_METHOD %s: %s", conv, b < 0 ? "not defined" : "not TAB_VERB");
    }
    r = sa_in_block(a, b, "COMPU_TAB_REF");
    assert_true(r > 0);
    b = sa_find_block(a, "COMPU_VTAB", a->tok[r]);
    if (b < 0 || !sa_is(a, b + 4, "TAB_VERB")) {
        fail_msg("COMPU_VTAB %s: %s", a->tok[r], b < 0 ? "not defined" : "not TAB_VERB");
    }
    n = atoi(a->tok[b + 5]);
    for (i = 0; i < n; ++i) {
        assert_false(sa_is(a, b + 6 + 2 * i, "/end") || sa_is(a, b + 7 + 2 * i, "/end"));
        if (strtoul(a->tok[b + 6 + 2 * i], NULL, 10) == v) {
            return a->tok[b + 7 + 2 * i];
        }
    }
    return NULL;
}

void sa_check_nesting(const sa_file *a)
{
    const char *stack[32];
    int depth = 0, i;
    for (i = 0; i + 1 < a->n; ++i) {
        if (sa_is(a, i, "/begin")) {
            assert_true(depth < 32);
            stack[depth++] = a->tok[i + 1];
        } else if (sa_is(a, i, "/end")) {
            assert_true(depth > 0);
            assert_string_equal(stack[--depth], a->tok[i + 1]);
        }
    }
    assert_int_equal(depth, 0);
}


void sa_ident(const char *prefix, const char *name, char *out, size_t cap)
{
    const char *q;
    size_t n;
    assert_true(strlen(prefix) + 1 + 2 * strlen(name) < cap);
    strcpy(out, prefix);
    strcat(out, ".");
    n = strlen(out);
    for (q = name; *q != '\0'; ++q) {
        if (*q == '-') {
            out[n++] = '_';
            out[n++] = '_';
        } else {
            out[n++] = *q;
        }
    }
    out[n] = '\0';
}

static int sa_ident_ok(const char *s)
{
    const char *q;
    if (!((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z') || s[0] == '_')) {
        return 0;
    }
    for (q = s; *q != '\0'; ++q) {
        const char c = *q;
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
              c == '.' || c == '[' || c == ']')) {
            return 0;
        }
    }
    return 1;
}

int sa_check_identifiers(const sa_file *a)
{
    static const char *const kinds[] = {"MEASUREMENT", "CHARACTERISTIC", "COMPU_METHOD", "COMPU_VTAB",
                                        "RECORD_LAYOUT"};
    int i, k, n = 0;
    for (i = 0; i + 2 < a->n; ++i) {
        for (k = 0; k < (int)(sizeof kinds / sizeof kinds[0]); ++k) {
            if (sa_is(a, i, "/begin") && sa_is(a, i + 1, kinds[k])) {
                if (!sa_ident_ok(a->tok[i + 2])) {
                    fail_msg("%s '%s' is not an ASAP2 identifier", kinds[k], a->tok[i + 2]);
                }
                ++n;
            }
        }
    }
    return n;
}
