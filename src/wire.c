/* SPDX-License-Identifier: MIT */
/* Framed observation protocol: COBS framing, CRC-16/CCITT-FALSE, byte-wise
 * decoder and encoder (see ccal/wire.h and docs/wire.md). */
#include <string.h>

#include "ccal/wire.h"
#include "ccal_internal.h"

static uint16_t crc_byte_(uint16_t crc, uint8_t b)
{
    int k;
    crc ^= (uint16_t)((uint16_t)b << 8);
    for (k = 0; k < 8; k++) {
        uint32_t c2 = (uint32_t)crc << 1;
        crc = (uint16_t)((crc & 0x8000u) ? (c2 ^ 0x1021u) : c2);
    }
    return crc;
}

uint16_t ccal_crc16_update(uint16_t crc, const uint8_t *p, size_t n)
{
    size_t i;
    if (p == NULL) {
        return crc;
    }
    for (i = 0; i < n; i++) {
        crc = crc_byte_(crc, p[i]);
    }
    return crc;
}

ccal_status ccal_wire_decoder_init(ccal_wire_decoder *d)
{
    CCAL_CHECK_(d != NULL);
    memset(d, 0, sizeof *d);
    d->crc = 0xFFFFu;
    return CCAL_OK;
}

/* Appends one decoded byte to the frame being received. */
static void put_(ccal_wire_decoder *d, uint8_t b)
{
    if (d->len >= CCAL_WIRE_MAX_RAW) {
        d->overflow = 1;
        return;
    }
    d->buf[d->cur][d->len++] = b;
    d->crc = crc_byte_(d->crc, b);
}

static void restart_(ccal_wire_decoder *d)
{
    d->len = 0;
    d->code_left = 0;
    d->last_code = 0xFF; /* no implicit zero before the first block */
    d->in_frame = 0;
    d->overflow = 0;
    d->crc = 0xFFFFu;
}

/* The frame just ended: check it and hand it over. Returns 1 for a good
 * frame. O(1): the fields that matter are at fixed offsets. */
static int end_(ccal_wire_decoder *d)
{
    const uint8_t *b = d->buf[d->cur];
    uint16_t seq;
    int good = 0;
    if (!d->in_frame) {
        return 0; /* two delimiters in a row: not a frame */
    }
    if (d->overflow) {
        d->count.oversize++;
        /* NOLINTNEXTLINE(bugprone-branch-clone): bad framing and a bad header both count as bad, the CRC test between them */
    } else if (d->code_left != 0 || d->last_code == 0xFF || d->len < CCAL_WIRE_HEADER + 2) {
        /* truncated COBS block, a final full block (the encoder always
         * closes with a shorter one: one encoding per frame), or too short */
        d->count.bad_frames++;
    } else if (d->crc != 0) {
        /* the CRC over data and its own big-endian CRC is 0 */
        d->count.crc_errors++;
    } else if (b[0] != CCAL_WIRE_VERSION || b[1] != CCAL_WIRE_TYPE_OBS || b[8] > CCAL_WIRE_MAX_OBS ||
               d->len != CCAL_WIRE_HEADER + CCAL_WIRE_RECORD * b[8] + 2) {
        d->count.bad_frames++;
    } else {
        good = 1;
        seq = (uint16_t)(b[2] | (b[3] << 8));
        if (d->have_seq) {
            d->count.lost += (uint16_t)(seq - d->last_seq - 1u);
        }
        d->last_seq = seq;
        d->have_seq = 1;
        d->count.frames++;
        if (d->ready) {
            d->count.overruns++;
        }
        d->ready_len = d->len;
        d->cur ^= 1u;
        d->ready = 1;
    }
    restart_(d);
    return good;
}

int ccal_wire_push(ccal_wire_decoder *d, uint8_t byte)
{
    if (d == NULL) {
        return -1;
    }
    d->count.bytes++;
    if (byte == 0x00) {
        return end_(d);
    }
    if (!d->in_frame) {
        d->in_frame = 1;
        d->len = 0;
        d->code_left = 0;
        d->last_code = 0xFF;
        d->crc = 0xFFFFu;
    }
    if (d->code_left == 0) {
        /* a COBS code: the zero implied by the previous block (unless it was
         * a full 254-byte block), then code - 1 data bytes follow */
        if (d->last_code != 0xFF) {
            put_(d, 0x00);
        }
        d->last_code = byte;
        d->code_left = (uint8_t)(byte - 1u);
    } else {
        put_(d, byte);
        d->code_left--;
    }
    return 0;
}

int ccal_wire_end(ccal_wire_decoder *d)
{
    if (d == NULL) {
        return -1;
    }
    if (!d->in_frame) {
        return 0;
    }
    restart_(d);
    d->count.truncated++;
    return 1;
}

ccal_status ccal_wire_take(ccal_wire_decoder *d, ccal_wire_frame *f)
{
    const uint8_t *b;
    int i;
    CCAL_CHECK_(d != NULL && f != NULL);
    if (!d->ready) {
        return CCAL_E_NO_SOLUTION;
    }
    b = d->buf[d->cur ^ 1u];
    f->version = b[0];
    f->type = b[1];
    f->seq = (uint16_t)(b[2] | (b[3] << 8));
    f->time_us = (uint32_t)b[4] | ((uint32_t)b[5] << 8) | ((uint32_t)b[6] << 16) | ((uint32_t)b[7] << 24);
    f->n = b[8];
    for (i = 0; i < f->n; i++) {
        const uint8_t *r = b + CCAL_WIRE_HEADER + CCAL_WIRE_RECORD * i;
        uint32_t u = (uint32_t)r[2] | ((uint32_t)r[3] << 8) | ((uint32_t)r[4] << 16) | ((uint32_t)r[5] << 24);
        uint32_t v = (uint32_t)r[6] | ((uint32_t)r[7] << 8) | ((uint32_t)r[8] << 16) | ((uint32_t)r[9] << 24);
        f->obs[i].id = (uint16_t)(r[0] | (r[1] << 8));
        f->obs[i].u = (int32_t)u;
        f->obs[i].v = (int32_t)v;
        f->obs[i].quality = r[10];
    }
    d->ready = 0;
    return CCAL_OK;
}

static void le16_(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static void le32_(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

ccal_status ccal_wire_encode(uint8_t *out, size_t cap, size_t *len, const ccal_wire_frame *f)
{
    uint8_t raw[CCAL_WIRE_MAX_RAW];
    size_t n, i, o, code_at;
    uint16_t crc;
    CCAL_CHECK_(out != NULL && len != NULL && f != NULL);
    if (f->n > CCAL_WIRE_MAX_OBS) {
        return CCAL_E_RANGE;
    }
    raw[0] = f->version;
    raw[1] = f->type;
    le16_(raw + 2, f->seq);
    le32_(raw + 4, f->time_us);
    raw[8] = f->n;
    for (i = 0; i < f->n; i++) {
        uint8_t *r = raw + CCAL_WIRE_HEADER + CCAL_WIRE_RECORD * i;
        le16_(r, f->obs[i].id);
        le32_(r + 2, (uint32_t)f->obs[i].u);
        le32_(r + 6, (uint32_t)f->obs[i].v);
        r[10] = f->obs[i].quality;
    }
    n = CCAL_WIRE_HEADER + CCAL_WIRE_RECORD * (size_t)f->n;
    crc = ccal_crc16_update(0xFFFFu, raw, n);
    raw[n++] = (uint8_t)(crc >> 8); /* big-endian: the CRC over all is then 0 */
    raw[n++] = (uint8_t)(crc & 0xFFu);
    if (cap < n + n / 254 + 3) {
        return CCAL_E_RANGE;
    }
    /* 0x00, COBS, 0x00 */
    o = 0;
    out[o++] = 0x00;
    code_at = o++;
    for (i = 0; i < n; i++) {
        if (raw[i] == 0x00) {
            out[code_at] = (uint8_t)(o - code_at);
            code_at = o++;
        } else {
            out[o++] = raw[i];
            if (o - code_at == 0xFF) {
                out[code_at] = 0xFF;
                code_at = o++;
            }
        }
    }
    out[code_at] = (uint8_t)(o - code_at);
    out[o++] = 0x00;
    *len = o;
    return CCAL_OK;
}

ccal_status ccal_wire_from_px(int32_t *q, ccal_real px)
{
    ccal_real s;
    CCAL_CHECK_(q != NULL && isfinite(px));
    if (!(ccal_fabs_(px) < CCAL_R(2097152))) {
        return CCAL_E_RANGE;
    }
    s = px * CCAL_R(CCAL_WIRE_FIXED_ONE);
    s = s >= CCAL_R(0) ? s + CCAL_R(0.5) : s - CCAL_R(0.5);
    /* the rounded value must fit: 2097151.9999 px rounds to 2^31 */
    if (!(s < CCAL_R(2147483648.0) && s > CCAL_R(-2147483649.0))) {
        return CCAL_E_RANGE;
    }
    *q = (int32_t)s;
    return CCAL_OK;
}

ccal_real ccal_wire_to_px(int32_t q)
{
    return (ccal_real)q / CCAL_R(CCAL_WIRE_FIXED_ONE);
}
