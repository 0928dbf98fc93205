/* cmd_sweep_fmt.c - printf's %.Ng without printf: the sweep's CSV has some
 * 180 numbers per speed, and at 1 rpm steps formatting them with fprintf
 * cost as much as the analysis.  The digits come from one scaling by an
 * exact power of ten (a single correctly rounded operation) and are
 * rounded to nearest; whenever the scaled value lies so close to a rounding
 * boundary that this could differ from the exact decimal expansion, or the
 * power of ten is not exact, the text is snprintf's.  So the output is
 * byte for byte what printf("%.Ng") writes (ISO C99 7.19.6.1: the style
 * e is used when the exponent is below -4 or not below the precision,
 * trailing zeros and a trailing point removed). */
#include "cmd_sweep_shared.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* 10^0 .. 10^22: exactly representable in binary64 */
static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* "00" "01" .. "99" */
static const char digit_pairs[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                     "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                     "8081828384858687888990919293949596979899";

/* the prec digits of |v| rounded and its decimal exponent; -1: ask snprintf */
static int digits(double a, int prec, long *mant, int *exp10)
{
    int be, e, tries;
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    be = (int)((bits >> 52) & 0x7ff);
    if (be == 0) {
        (void)frexp(a, &be); /* subnormal */
    } else {
        be -= 1022; /* frexp's exponent: a in [2^(be-1), 2^be) */
    }
    /* e within one of floor(log10 a) (the truncation towards zero of a
     * negative product is corrected by the loop below) */
    e = (int)((double)(be - 1) * 0.30102999566398120);
    for (tries = 0; tries < 4; ++tries) {
        int k = prec - 1 - e;
        double sc, fl, fr;
        if (k > 22 || k < -22) {
            return -1;
        }
        sc = k >= 0 ? a * pow10_exact[k] : a / pow10_exact[-k];
        if (sc >= pow10_exact[prec]) {
            ++e;
            continue;
        }
        if (sc < pow10_exact[prec - 1]) {
            --e;
            continue;
        }
        fl = (double)(long long)sc; /* 1 <= sc < 10^15: the truncation is the floor */
        fr = sc - fl;
        /* sc is within half an ulp (< 1e-9 here) of the exact product */
        if (fabs(fr - 0.5) < 1e-6) {
            return -1;
        }
        *mant = (long)fl + (fr > 0.5);
        if (*mant == (long)pow10_exact[prec]) {
            *mant /= 10;
            ++e;
        }
        *exp10 = e;
        return 0;
    }
    return -1;
}

int sweep_fmt_g(char *out, double v, int prec)
{
    char d[24], *p = out;
    long mant;
    int e, nd, i, last;
    if (!(prec >= 1 && prec <= 15) || !isfinite(v) || v == 0.0 ||
        digits(fabs(v), prec, &mant, &e) != 0) {
        return snprintf(out, 32, "%.*g", prec, v);
    }
    if (v < 0.0) {
        *p++ = '-';
    }
    /* two digits at a time from the table of 00 .. 99 */
    for (i = prec - 1; i >= 1; i -= 2) {
        const int r = (int)(mant % 100);
        mant /= 100;
        d[i] = digit_pairs[2 * r + 1];
        d[i - 1] = digit_pairs[2 * r];
    }
    if (i == 0) {
        d[0] = (char)('0' + mant);
    }
    for (last = prec - 1; last > 0 && d[last] == '0'; --last) {
    }
    nd = last + 1; /* significant digits left after the trailing zeros */
    if (e < -4 || e >= prec) {
        *p++ = d[0];
        if (nd > 1) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)(nd - 1));
            p += nd - 1;
        }
        int ae = e < 0 ? -e : e;
        *p++ = 'e';
        *p++ = e < 0 ? '-' : '+';
        if (ae >= 100) {
            *p++ = (char)('0' + ae / 100);
        }
        *p++ = (char)('0' + ae / 10 % 10);
        *p++ = (char)('0' + ae % 10);
    } else if (e >= 0) {
        memcpy(p, d, (size_t)(e + 1));
        p += e + 1;
        if (nd > e + 1) {
            *p++ = '.';
            memcpy(p, d + e + 1, (size_t)(nd - e - 1));
            p += nd - e - 1;
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (i = 0; i < -e - 1; ++i) {
            *p++ = '0';
        }
        memcpy(p, d, (size_t)nd);
        p += nd;
    }
    *p = '\0';
    return (int)(p - out);
}
