/* SPDX-License-Identifier: MIT */
/* cornercal wire: a framed binary protocol for observation batches sent by a
 * camera co-processor over a UART (format: docs/wire.md).
 *
 * A frame is [version, type, seq (u16 LE), time (u32 LE, us), n, n records
 * of (id u16 LE, u s32 LE, v s32 LE, quality u8), CRC-16/CCITT-FALSE (u16
 * big-endian) over everything before it], COBS-encoded and sent between two
 * 0x00 delimiters. Image coordinates are fixed point: px * 1024.
 *
 * The decoder takes one byte at a time with O(1) work per byte and no
 * floating point, so it can be fed from a UART receive interrupt; a complete
 * frame is handed over by swapping buffers, and parsed outside the interrupt
 * by ccal_wire_take. Nothing is lost silently: every rejected or missed
 * frame is counted. */
#ifndef CCAL_WIRE_H
#define CCAL_WIRE_H

#include <stddef.h>
#include <stdint.h>

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef CCAL_WIRE_MAX_OBS
#define CCAL_WIRE_MAX_OBS 32 /* records per frame */
#endif
#define CCAL_WIRE_VERSION 1
#define CCAL_WIRE_TYPE_OBS 1
#define CCAL_WIRE_UNLABELLED 0xFFFFu
#define CCAL_WIRE_HEADER 9
#define CCAL_WIRE_RECORD 11
/* largest frame before encoding (header, records, CRC) */
#define CCAL_WIRE_MAX_RAW (CCAL_WIRE_HEADER + CCAL_WIRE_RECORD * CCAL_WIRE_MAX_OBS + 2)
/* largest encoded frame: COBS adds one byte per 254, plus two delimiters */
#define CCAL_WIRE_MAX_ENCODED (CCAL_WIRE_MAX_RAW + CCAL_WIRE_MAX_RAW / 254 + 3)
#define CCAL_WIRE_FIXED_ONE 1024 /* fixed-point units per pixel */

typedef struct ccal_wire_obs {
    uint16_t id;      /* point id, or CCAL_WIRE_UNLABELLED */
    int32_t u, v;     /* px * 1024 */
    uint8_t quality;  /* 0..255, the sender's confidence */
} ccal_wire_obs;

typedef struct ccal_wire_frame {
    uint8_t version, type;
    uint16_t seq;
    uint32_t time_us;
    uint8_t n;
    ccal_wire_obs obs[CCAL_WIRE_MAX_OBS];
} ccal_wire_frame;

typedef struct ccal_wire_counters {
    uint32_t bytes;        /* bytes pushed */
    uint32_t frames;       /* good frames */
    uint32_t crc_errors;   /* frames whose CRC did not match */
    uint32_t oversize;     /* frames longer than CCAL_WIRE_MAX_RAW */
    uint32_t bad_frames;   /* right CRC, wrong version/type/length, or a broken COBS code */
    uint32_t lost;         /* frames missing from the sequence numbers */
    uint32_t overruns;     /* good frames replaced before ccal_wire_take read them */
    uint32_t truncated;    /* frames cut off by the end of input (ccal_wire_end) */
} ccal_wire_counters;

/* Decoder state (caller-owned; about 2 * CCAL_WIRE_MAX_RAW bytes). */
typedef struct ccal_wire_decoder {
    uint8_t buf[2][CCAL_WIRE_MAX_RAW];
    uint16_t len, ready_len;
    uint8_t cur;           /* buffer being filled */
    uint8_t ready;         /* 1 when buf[cur ^ 1] holds an unread good frame */
    uint8_t code_left;     /* bytes left in the current COBS block */
    uint8_t last_code;     /* code of the current block */
    uint8_t in_frame, overflow;
    uint16_t crc;
    uint16_t last_seq;
    uint8_t have_seq;
    ccal_wire_counters count;
} ccal_wire_decoder;

/* CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor)
 * of n bytes, continuing from crc (start with 0xFFFF). Check: "123456789"
 * gives 0x29B1. p == NULL returns crc unchanged. */
uint16_t ccal_crc16_update(uint16_t crc, const uint8_t *p, size_t n);

/* Resets the decoder and its counters. CCAL_E_INVALID for NULL. */
ccal_status ccal_wire_decoder_init(ccal_wire_decoder *d);

/* Feeds one received byte. Returns 1 when it completed a good frame (now
 * ready for ccal_wire_take), 0 otherwise (a rejected frame is counted), -1
 * for d == NULL. Interrupt-safe: O(1), no floating point, no calls out. */
int ccal_wire_push(ccal_wire_decoder *d, uint8_t byte);

/* The input has ended (end of file, hang-up): a frame in progress (bytes
 * since the last 0x00) can never complete; it is dropped and counted in
 * count.truncated. Returns 1 when one was dropped, 0 when none was in
 * progress, -1 for d == NULL. */
int ccal_wire_end(ccal_wire_decoder *d);

/* Parses the ready frame into f and releases it. CCAL_E_NO_SOLUTION when no
 * frame is ready, CCAL_E_INVALID for NULL. (From an interrupt-driven
 * receiver, call it with that interrupt masked, or from the same context.) */
ccal_status ccal_wire_take(ccal_wire_decoder *d, ccal_wire_frame *f);

/* Encodes f into out (cap bytes): 0x00, COBS(frame + CRC), 0x00; *len is
 * the number of bytes written. CCAL_E_RANGE when cap is too small or f->n >
 * CCAL_WIRE_MAX_OBS; CCAL_E_INVALID for NULL. f->version and f->type are
 * written as given (use CCAL_WIRE_VERSION, CCAL_WIRE_TYPE_OBS). */
ccal_status ccal_wire_encode(uint8_t *out, size_t cap, size_t *len, const ccal_wire_frame *f);

/* Pixel coordinate <-> fixed point (round to nearest). CCAL_E_RANGE when
 * the rounded value does not fit an int32_t (|px| >= 2^21 - 1/2048),
 * CCAL_E_INVALID for NaN/Inf. */
ccal_status ccal_wire_from_px(int32_t *q, ccal_real px);
ccal_real ccal_wire_to_px(int32_t q);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_WIRE_H */
