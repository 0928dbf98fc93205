/* cd_schema_crc.h - the CRC-32s of a cd_tables, field by field from the
 * table format's list (cd_schema.h), for cd_init's integrity check and
 * the generator's stored values (the CRC fields crc_head and crc_data).
 *
 * Two CRCs, so that a corrupted length is caught before any array is read
 * at that length: crc_head over the scalars (VERSION, U32, DIM, FLAG,
 * INDEX, REAL, FORMAT: the dimensions and flags that set the arrays'
 * lengths among them), crc_data over the arrays (NAMES, INDICES, REALS,
 * GROUPED, U32S) at the lengths the scalars give.  Each field, in the
 * list's order, feeds its value's bytes, least significant byte first:
 * uint32 fields (VERSION, U32, and each U32S entry) 4 bytes, DIM and FLAG 2, INDEX and FORMAT 1, each
 * INDICES entry 1; a real (REAL, each REALS and GROUPED entry, the groups'
 * padding included) its bit pattern: 4 bytes in the float and fixed
 * builds, 8 in the double build; each NAMES entry its characters (at
 * most CD_TABLE_NAME_MAX) and a terminating 0 (none for a NULL list).  The CRC is CRC-32/ISO-HDLC (the CRC of IEEE 802.3, zlib
 * and PNG: reflected polynomial 0xEDB88320, initial value and final XOR
 * 0xFFFFFFFF; its check value, the CRC of the ASCII "123456789", is
 * 0xCBF43926).
 *
 * CD_TABLE_CRC_FEED(crc) expands to one statement per field in a function
 * that has the tables in `t`, a uint32_t crc, and the schema's T(f)
 * (cd_schema.h) and the feeders crc_u32, crc_u16, crc_u8, crc_real and
 * crc_name (cd_check_impl.h).
 */
#ifndef CD_SCHEMA_CRC_H
#define CD_SCHEMA_CRC_H

#include "cd_schema.h"

#define CD_TABLE_CRC_HEAD(crc) CD_TABLE_FIELDS(CD_CRC_H_, crc)
#define CD_CRC_H_(c, kind, ...) CD_CRC_H_##kind(c, __VA_ARGS__)
#define CD_CRC_H_VERSION(c, name, unit) c = crc_u32(c, t->name);
#define CD_CRC_H_U32(c, name, unit) c = crc_u32(c, t->name);
#define CD_CRC_H_CRC(c, name, unit)
#define CD_CRC_H_DIM(c, name, lo, hi, unit) c = crc_u16(c, t->name);
#define CD_CRC_H_FLAG(c, name, unit) c = crc_u16(c, t->name);
#define CD_CRC_H_INDEX(c, name, lo, hi, unit) c = crc_u8(c, t->name);
#define CD_CRC_H_FORMAT(c, name, lo, hi, unit) c = crc_u8(c, (uint8_t)t->name);
#define CD_CRC_H_REAL(c, name, q, unit) c = crc_real(c, t->name);
#define CD_CRC_H_NAMES(c, ...)
#define CD_CRC_H_INDICES(c, ...)
#define CD_CRC_H_REALS(c, ...)
#define CD_CRC_H_GROUPED(c, ...)
#define CD_CRC_H_U32S(c, ...)

#define CD_TABLE_CRC_DATA(crc) CD_TABLE_FIELDS(CD_CRC_D_, crc)
#define CD_CRC_D_(c, kind, ...) CD_CRC_D_##kind(c, __VA_ARGS__)
#define CD_CRC_D_VERSION(c, ...)
#define CD_CRC_D_U32(c, ...)
#define CD_CRC_D_CRC(c, ...)
#define CD_CRC_D_DIM(c, ...)
#define CD_CRC_D_FLAG(c, ...)
#define CD_CRC_D_INDEX(c, ...)
#define CD_CRC_D_FORMAT(c, ...)
#define CD_CRC_D_REAL(c, ...)
#define CD_CRC_D_NAMES(c, name, len, unit) \
    { \
        long i_; \
        for (i_ = 0; t->name != 0 && i_ < (long)(len); ++i_) { \
            c = crc_name(c, t->name[i_]); \
        } \
    }
#define CD_CRC_D_INDICES(c, name, len, lo, hi, unit) \
    { \
        long i_; \
        for (i_ = 0; i_ < (long)(len); ++i_) { \
            c = crc_u8(c, t->name[i_]); \
        } \
    }
#define CD_CRC_D_REALS(c, name, q, len, line, unit) \
    { \
        long i_; \
        for (i_ = 0; i_ < (long)(len); ++i_) { \
            c = crc_real(c, t->name[i_]); \
        } \
    }
#define CD_CRC_D_GROUPED(c, name, rows, cols, q, split, q2, unit) \
    { \
        long i_; \
        for (i_ = 0; i_ < (long)CD_ROWS4(rows) * (long)(cols); ++i_) { \
            c = crc_real(c, t->name[i_]); \
        } \
    }
#define CD_CRC_D_U32S(c, name, len, unit) \
    { \
        long i_; \
        for (i_ = 0; i_ < (long)(len); ++i_) { \
            c = crc_u32(c, t->name[i_]); \
        } \
    }

#endif
