/* sweep_fft_stages.h - internal to tools/physics/sweep_fft.c, included
 * once per lane type: the stages of the inverse FFT with FFT_LANE (a lane
 * type of FFT_W doubles, sweep_lanes.h), the functions named FFT_FN(name)
 * and compiled with FFT_ATTR, the last stage FFT_STAGE4.  Every butterfly's arithmetic is the same
 * whatever the lanes, so every lane type gives the same samples. */
/* The first stage (length NS) of the inverse transform when the spectrum's
 * middle half is zero (the orders fill less than a quarter: X[k] = 0 for
 * NS/4 <= k < 3 NS/4): of each butterfly's inputs a = X[k] and
 * d = X[k + 3 NS/4] only, its middle ones not even read; SWEEP_LANES
 * butterflies at a time. */
FFT_ATTR static void FFT_FN(stage_pruned)(const sweep_fft *f, double *restrict re, double *restrict im)
{
    const int q = NS / 4;
    const double *w1r = f->tw_re, *w1i = f->tw_im, *w2r = w1r + q, *w2i = w1i + q;
    const double *w3r = w2r + q, *w3i = w2i + q;
    int k;
    for (k = 0; k < q; k += FFT_W) {
        FFT_LANE ar, ai, dr, di, y, tr, ti, w_r, w_i;
        LANE_LOAD(ar, re + k);
        LANE_LOAD(ai, im + k);
        LANE_LOAD(dr, re + k + 3 * q);
        LANE_LOAD(di, im + k + 3 * q);
        y = ar + dr;
        LANE_STORE(re + k, y);
        y = ai + di;
        LANE_STORE(im + k, y);
        /* a - i d, a - d, a + i d */
        TWIDDLE_STORE(k + q, ar + di, ai - dr, w1r + k, w1i + k);
        TWIDDLE_STORE(k + 2 * q, ar - dr, ai - di, w2r + k, w2i + k);
        TWIDDLE_STORE(k + 3 * q, ar - di, ai + dr, w3r + k, w3i + k);
    }
}

/* One stage of length len >= 16 (the twiddles at tw_re + off), every
 * block; FFT_W butterflies at a time. */
FFT_ATTR static void FFT_FN(stage)(const sweep_fft *f, double *restrict re, double *restrict im, int len,
                                   int off)
{
    const int q = len / 4;
    const double *w1r = f->tw_re + off, *w1i = f->tw_im + off, *w2r = w1r + q, *w2i = w1i + q;
    const double *w3r = w2r + q, *w3i = w2i + q;
    int b0, k;
    for (b0 = 0; b0 < NS; b0 += len) {
        for (k = 0; k < q; k += FFT_W) {
            const int i0 = b0 + k, i1 = i0 + q, i2 = i1 + q, i3 = i2 + q;
            FFT_LANE ar, ai, br, bi, cr, ci, dr, di, s0r, s0i, d0r, d0i, s1r, s1i, d1r, d1i;
            FFT_LANE y, tr, ti, w_r, w_i;
            LANE_LOAD(ar, re + i0);
            LANE_LOAD(ai, im + i0);
            LANE_LOAD(br, re + i1);
            LANE_LOAD(bi, im + i1);
            LANE_LOAD(cr, re + i2);
            LANE_LOAD(ci, im + i2);
            LANE_LOAD(dr, re + i3);
            LANE_LOAD(di, im + i3);
            s0r = ar + cr;
            s0i = ai + ci;
            d0r = ar - cr;
            d0i = ai - ci;
            s1r = br + dr;
            s1i = bi + di;
            d1r = br - dr;
            d1i = bi - di;
            y = s0r + s1r;
            LANE_STORE(re + i0, y);
            y = s0i + s1i;
            LANE_STORE(im + i0, y);
            /* (a - c) + i (b - d), (a + c) - (b + d), (a - c) - i (b - d) */
            TWIDDLE_STORE(i1, d0r - d1i, d0i + d1r, w1r + k, w1i + k);
            TWIDDLE_STORE(i2, s0r - s1r, s0i - s1i, w2r + k, w2i + k);
            TWIDDLE_STORE(i3, d0r + d1i, d0i - d1r, w3r + k, w3i + k);
        }
    }
}

/* In-place inverse DFT (no 1/N) x[n] = sum_k X[k] e^{+2 pi i k n / N} of a
 * spectrum in natural order, the result at the places pos (sweep_fft_init):
 * radix-4 decimation in frequency (Cooley and Tukey 1965; Oppenheim and
 * Schafer, Discrete-Time Signal Processing, 9.3 and problem 9.52 on
 * higher radices).  pruned: X[k] = 0 for N/4 <= k < 3N/4. */
FFT_ATTR static void FFT_FN(ifft4)(const sweep_fft *f, double *re, double *im, int pruned)
{
    int len = NS, off = 0;
    if (pruned) {
        FFT_FN(stage_pruned)(f, re, im);
        off = 3 * (NS / 4);
        len = NS / 4;
    }
    for (; len >= 16; len /= 4) {
        FFT_FN(stage)(f, re, im, len, off);
        off += 3 * (len / 4);
    }
    FFT_STAGE4(re, im);
}

#undef FFT_LANE
#undef FFT_W
#undef FFT_FN
#undef FFT_ATTR
#undef FFT_STAGE4
