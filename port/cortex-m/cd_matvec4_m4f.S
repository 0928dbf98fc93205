/* cd_matvec4_m4f.S - the core's inner kernel for Cortex-M4F, float build.
 *
 *   void cd_matvec4_groups_f32(const float *m, const float *v, int groups,
 *                              int cols, float *y);
 *
 * y[4g + i] = sum over c of m(4g + i, c) v[c] for every full group g of four
 * rows of a matrix in the grouped layout of core/cd_tables.h (CD_GROUP4).
 * It is the loop of matvec4() in core/crankdamp.c, written so that four
 * columns of a group (sixteen coefficients) come in with one block load: each
 * row is summed in column order, the first column's product (vmul) and then
 * one fused multiply-add per term (vfma, a single IEEE rounding), exactly as
 * the C loop with -DCD_FMA, so the
 * results are bit-identical to it (make qemu-check compares every record
 * against the host build of that C loop).  The core uses it when built with
 * -DCD_MATVEC4_GROUPS=cd_matvec4_groups_f32 -DCD_FMA -DCD_NUM=CD_NUM_FLOAT.
 *
 * AAPCS: r0-r3 and the further arguments on the stack; s16-s31 are
 * callee-saved.
 */
    .syntax unified
    .cpu cortex-m4
    .fpu fpv4-sp-d16
    .thumb
    .text

/* The four sums s16-s19 of one group's columns, each in column order: the
 * first column's products (vmul: the C loop's prod_acc, no accumulator to
 * clear), then one fused multiply-add per term; m points at the group's
 * coefficients (advanced past them), v at the vector, cols holds the
 * columns, zero a core register holding 0 (no columns: +0.0 as in C); cur
 * and cnt are scratch.  Four columns at a time (s0-s15, s24-s27), then
 * two, then one; fewer than four columns one by one. */
.macro FCOLUMNS m, v, cols, cur, cnt, zero, n
    mov     \cur, \v
    lsrs    \cnt, \cols, #2         @ column quads
    bne     .Lfbig\n
                                    @ 0 .. 3 columns
    vmov    s16, \zero              @ +0.0: no columns
    vmov    s17, \zero
    vmov    s18, \zero
    vmov    s19, \zero
    subs    \cnt, \cols, #1
    blt     .Lfdone\n
    vldmia  \m!, {s0-s3}            @ column 0
    vldmia  \cur!, {s24}
    vmul.f32 s16, s0, s24
    vmul.f32 s17, s1, s24
    vmul.f32 s18, s2, s24
    vmul.f32 s19, s3, s24
    beq     .Lfdone\n               @ (the flags of subs: one column)
.Lfone\n:
    vldmia  \m!, {s0-s3}            @ column c
    vldmia  \cur!, {s24}
    vfma.f32 s16, s0, s24
    vfma.f32 s17, s1, s24
    vfma.f32 s18, s2, s24
    vfma.f32 s19, s3, s24
    subs    \cnt, \cnt, #1
    bne     .Lfone\n
    b       .Lfdone\n
.Lfbig\n:
    vldmia  \m!, {s0-s15}           @ columns 0 .. 3 of the group
    vldmia  \cur!, {s24-s27}        @ v[0] .. v[3]
    vmul.f32 s16, s0, s24
    vmul.f32 s17, s1, s24
    vmul.f32 s18, s2, s24
    vmul.f32 s19, s3, s24
    vfma.f32 s16, s4, s25
    vfma.f32 s17, s5, s25
    vfma.f32 s18, s6, s25
    vfma.f32 s19, s7, s25
    vfma.f32 s16, s8, s26
    vfma.f32 s17, s9, s26
    vfma.f32 s18, s10, s26
    vfma.f32 s19, s11, s26
    vfma.f32 s16, s12, s27
    vfma.f32 s17, s13, s27
    vfma.f32 s18, s14, s27
    vfma.f32 s19, s15, s27
    subs    \cnt, \cnt, #1
    beq     .Lfrest\n
.Lfquad\n:
    vldmia  \m!, {s0-s15}           @ columns c .. c + 3 of the group
    vldmia  \cur!, {s24-s27}        @ v[c] .. v[c + 3]
    vfma.f32 s16, s0, s24
    vfma.f32 s17, s1, s24
    vfma.f32 s18, s2, s24
    vfma.f32 s19, s3, s24
    vfma.f32 s16, s4, s25
    vfma.f32 s17, s5, s25
    vfma.f32 s18, s6, s25
    vfma.f32 s19, s7, s25
    vfma.f32 s16, s8, s26
    vfma.f32 s17, s9, s26
    vfma.f32 s18, s10, s26
    vfma.f32 s19, s11, s26
    vfma.f32 s16, s12, s27
    vfma.f32 s17, s13, s27
    vfma.f32 s18, s14, s27
    vfma.f32 s19, s15, s27
    subs    \cnt, \cnt, #1
    bne     .Lfquad\n
.Lfrest\n:
    tst     \cols, #2
    beq     .Lfodd\n
    vldmia  \m!, {s0-s7}            @ two more columns
    vldmia  \cur!, {s24-s25}
    vfma.f32 s16, s0, s24
    vfma.f32 s17, s1, s24
    vfma.f32 s18, s2, s24
    vfma.f32 s19, s3, s24
    vfma.f32 s16, s4, s25
    vfma.f32 s17, s5, s25
    vfma.f32 s18, s6, s25
    vfma.f32 s19, s7, s25
.Lfodd\n:
    tst     \cols, #1
    beq     .Lfdone\n
    vldmia  \m!, {s0-s3}            @ an odd last column
    vldr    s24, [\cur]
    vfma.f32 s16, s0, s24
    vfma.f32 s17, s1, s24
    vfma.f32 s18, s2, s24
    vfma.f32 s19, s3, s24
.Lfdone\n:
.endm
    .align 2
    .global cd_matvec4_groups_f32
    .type cd_matvec4_groups_f32, %function
    .thumb_func
cd_matvec4_groups_f32:
    push    {r4, r5, r6, lr}
    vpush   {s16-s27}
    ldr     r4, [sp, #64]           @ y: past 4 core and 12 FP registers
    cmp     r2, #0
    ble     .Ldone
    movs    r6, #0
.Lgroup:
    FCOLUMNS r0, r1, r3, r5, r12, r6, m
    vstmia  r4!, {s16-s19}
    subs    r2, r2, #1
    bne     .Lgroup
.Ldone:
    vpop    {s16-s27}
    pop     {r4, r5, r6, pc}
    .size cd_matvec4_groups_f32, . - cd_matvec4_groups_f32

/*   void cd_blocks2_f32(const float *bd, const float *u, int cols, int groups,
 *                       const float *pq, float *x, const float *hrow, float *wh);
 *
 * The modal update of the step for the first `groups` groups of four rows,
 * each holding two 2x2 blocks (rows 4g, 4g + 1: block 2g; 4g + 2, 4g + 3:
 * block 2g + 1), as the C code of modal_update() in core/crankdamp.c
 * with -DCD_FMA computes it: per row the held inputs' sum
 * a = sum over c of bd(r, c) u[c] (column order, from the first column's
 * product), then the
 * rotation x1' = fma(q, x2, fma(p, x1, a1)), x2' = fma(-q, x1, fma(p, x2,
 * a2)) (vfms: the product's negation is exact, so it is the same single
 * rounding), stored into x; and the housing's output row over the new
 * states in column order, *wh = sum over c < 4 groups of hrow[4c] x'[c]
 * (hrow: that row's first coefficient in the grouped layout, a stride of
 * four), which the C code continues over the remaining states.  The core
 * uses it with -DCD_BLOCKS2=cd_blocks2_f32.
 */
    .align 2
    .global cd_blocks2_f32
    .type cd_blocks2_f32, %function
    .thumb_func
cd_blocks2_f32:
    push    {r4-r10, lr}
    vpush   {s16-s27}
    ldr     r4, [sp, #80]           @ pq: past 8 core and 12 FP registers
    ldr     r5, [sp, #84]           @ x
    ldr     r6, [sp, #88]           @ hrow
    ldr     r7, [sp, #92]           @ wh
    movs    r10, #0
    vmov    s20, r10                @ the housing row's sum, +0.0 as in C
    cmp     r3, #0
    ble     .Lbdone
.Lbgroup:
    FCOLUMNS r0, r1, r2, r8, r9, r10, b
    vldmia  r4!, {s0-s3}            @ p, q of block 2g; p, q of block 2g + 1
    vldmia  r5, {s4-s7}             @ x[4g .. 4g + 3]
    vfma.f32 s16, s0, s4            @ a1 + p x1
    vfma.f32 s16, s1, s5            @ ... + q x2
    vfma.f32 s17, s0, s5            @ a2 + p x2
    vfms.f32 s17, s1, s4            @ ... - q x1
    vfma.f32 s18, s2, s6
    vfma.f32 s18, s3, s7
    vfma.f32 s19, s2, s7
    vfms.f32 s19, s3, s6
    vstmia  r5!, {s16-s19}
    vldr    s0, [r6]                @ the housing row at columns 4g .. 4g + 3
    vldr    s1, [r6, #16]
    vldr    s2, [r6, #32]
    vldr    s3, [r6, #48]
    adds    r6, r6, #64
    vfma.f32 s20, s0, s16
    vfma.f32 s20, s1, s17
    vfma.f32 s20, s2, s18
    vfma.f32 s20, s3, s19
    subs    r3, r3, #1
    bne     .Lbgroup
.Lbdone:
    vstr    s20, [r7]
    vpop    {s16-s27}
    pop     {r4-r10, pc}
    .size cd_blocks2_f32, . - cd_blocks2_f32

/*   float cd_matvec_row_f32(const float *m, const float *v, int cols);
 *
 * One row of a grouped matrix: sum over c of m[4 c] v[c] (m: the row's
 * first coefficient, a stride of four), in column order from the first
 * column's product, then one fused multiply-add per term: each row of
 * cd_matvec4_groups_f32, bit for bit.  matvec4() in core/crankdamp.c takes
 * it (-DCD_MATVEC_ROW=cd_matvec_row_f32) for a last group of a single row,
 * which the group kernel would run with three rows of padding: the modal
 * update's one real eigenvalue and the ninth of nine fatigue rows. */
    .align 2
    .global cd_matvec_row_f32
    .type cd_matvec_row_f32, %function
    .thumb_func
cd_matvec_row_f32:
    subs    r3, r2, #1              @ the columns after the first
    blt     .Lrzero
    vldr    s1, [r0]
    vldmia  r1!, {s5}
    vmul.f32 s0, s1, s5             @ the first column: a product
    adds    r0, r0, #16
    lsrs    r12, r3, #2             @ quads of the rest
    beq     .Lrrest
.Lrquad:
    vldr    s1, [r0]
    vldr    s2, [r0, #16]
    vldr    s3, [r0, #32]
    vldr    s4, [r0, #48]
    vldmia  r1!, {s5-s8}
    vfma.f32 s0, s1, s5
    vfma.f32 s0, s2, s6
    vfma.f32 s0, s3, s7
    vfma.f32 s0, s4, s8
    adds    r0, r0, #64
    subs    r12, r12, #1
    bne     .Lrquad
.Lrrest:
    ands    r3, r3, #3
    beq     .Lrdone
.Lrone:
    vldr    s1, [r0]
    vldmia  r1!, {s5}
    vfma.f32 s0, s1, s5
    adds    r0, r0, #16
    subs    r3, r3, #1
    bne     .Lrone
.Lrdone:
    bx      lr
.Lrzero:
    movs    r3, #0                  @ no columns: +0.0 as in C
    vmov    s0, r3
    bx      lr
    .size cd_matvec_row_f32, . - cd_matvec_row_f32
