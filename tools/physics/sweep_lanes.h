/* sweep_lanes.h - internal to tools/physics/sweep*.c: a pair of doubles in
 * one SSE2/NEON register where the compiler has the GNU vector extension
 * (gcc, clang), else one double, with the same operators (+ - *, a scalar
 * operand broadcast), so that the loops of the peaks' synthesis and
 * series are written once and step by SWEEP_LANES. */
#ifndef CD_SWEEP_LANES_H
#define CD_SWEEP_LANES_H

#include <string.h>

#if defined(__GNUC__)
typedef double sweep_lane __attribute__((vector_size(2 * sizeof(double))));
#define SWEEP_LANES 2
#define LANE_SUM(v) ((v)[0] + (v)[1])
#else
typedef double sweep_lane;
#define SWEEP_LANES 1
#define LANE_SUM(v) (v)
#endif

/* SWEEP_LANES consecutive doubles from p into the lane value dst, and back
 * (any lane type: its own size) */
#define LANE_LOAD(dst, p) memcpy(&(dst), (p), sizeof(dst))
#define LANE_STORE(p, src) memcpy((p), &(src), sizeof(src))

/* On x86 with gcc or clang, the hottest loops (the FFT's stages, the
 * series' sums, the samples' extremes) also in four lanes of an AVX
 * register, compiled for AVX alone (SWEEP_AVX_ATTR: no FMA, so every
 * operation rounds as in two lanes, the sums grouped alike: the same
 * results bit for bit) and taken when the processor and the system have
 * it (sweep_fft.avx, set by sweep_fft_init); -DSWEEP_NO_AVX builds the
 * generic path alone. */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__)) && !defined(SWEEP_NO_AVX)
#define SWEEP_AVX 1
typedef double sweep_lane4 __attribute__((vector_size(4 * sizeof(double))));
#define SWEEP_AVX_ATTR __attribute__((target("avx")))
#else
#define SWEEP_AVX 0
#endif

#endif
