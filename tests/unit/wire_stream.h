/* SPDX-License-Identifier: MIT */
/* Shared by the wire and serial tests: random observation frames and a
 * byte stream of them with garbage in between and corrupted bytes, plus the
 * bookkeeping that checks what a receiver delivers from it. */
#ifndef WIRE_STREAM_H
#define WIRE_STREAM_H

#include <string.h>

#include "test_util.h"
#include "ccal/wire.h"

static inline void random_frame(ccal_wire_frame *f, test_rng *r, uint16_t seq)
{
    int i;
    memset(f, 0, sizeof *f);
    f->version = CCAL_WIRE_VERSION;
    f->type = CCAL_WIRE_TYPE_OBS;
    f->seq = seq;
    f->time_us = (uint32_t)(test_uniform(r) * 4294967295.0);
    f->n = (uint8_t)(test_uniform(r) * (CCAL_WIRE_MAX_OBS + 1));
    for (i = 0; i < f->n; i++) {
        f->obs[i].id = (uint16_t)(test_uniform(r) < 0.2 ? CCAL_WIRE_UNLABELLED : test_uniform(r) * 1000);
        f->obs[i].u = (int32_t)(test_range(r, -1e6, 1e6));
        f->obs[i].v = (int32_t)(test_range(r, -1e6, 1e6));
        f->obs[i].quality = (uint8_t)(test_uniform(r) * 256);
        if (i == 0) {
            f->obs[i].u = 0; /* zero bytes inside the payload exercise COBS */
        }
    }
}

static inline int frames_equal(const ccal_wire_frame *a, const ccal_wire_frame *b)
{
    int i;
    if (a->version != b->version || a->type != b->type || a->seq != b->seq || a->time_us != b->time_us ||
        a->n != b->n) {
        return 0;
    }
    for (i = 0; i < a->n; i++) {
        if (a->obs[i].id != b->obs[i].id || a->obs[i].u != b->obs[i].u || a->obs[i].v != b->obs[i].v ||
            a->obs[i].quality != b->obs[i].quality) {
            return 0;
        }
    }
    return 1;
}

#define WS_NF 2000

typedef struct wire_stream {
    uint8_t bytes[WS_NF * (CCAL_WIRE_MAX_ENCODED + 16)];
    size_t n;
    size_t start[WS_NF], end[WS_NF];
    uint8_t hit[WS_NF];      /* 1 when a byte of frame t was corrupted */
    ccal_wire_frame sent[WS_NF];
    int next, delivered, wrong; /* receiver bookkeeping (ws_receive) */
} wire_stream;

/* WS_NF frames (seq wrapping past 65535), 0..11 garbage bytes before each,
 * then a fraction `rate` of the bytes between the first and the last frame
 * flipped (those two stay intact so losses fall between known seqs). */
static inline void ws_build(wire_stream *ws, uint32_t seed, double rate)
{
    test_rng r;
    size_t i;
    int t;
    r.s = seed;
    ws->n = 0;
    for (t = 0; t < WS_NF; t++) {
        size_t len = 0, g, ng = (size_t)(test_uniform(&r) * 12);
        for (g = 0; g < ng; g++) { /* garbage, zeros included */
            ws->bytes[ws->n++] = (uint8_t)(test_uniform(&r) * 256);
        }
        random_frame(&ws->sent[t], &r, (uint16_t)(t + 65000));
        (void)ccal_wire_encode(ws->bytes + ws->n, sizeof ws->bytes - ws->n, &len, &ws->sent[t]);
        ws->start[t] = ws->n;
        ws->end[t] = ws->n + len;
        ws->n += len;
    }
    memset(ws->hit, 0, sizeof ws->hit);
    for (i = 0; i < ws->n; i++) {
        if (test_uniform(&r) < rate && i >= ws->end[0] && i < ws->start[WS_NF - 1]) {
            ws->bytes[i] ^= (uint8_t)(1 + test_uniform(&r) * 255);
            for (t = 0; t < WS_NF; t++) {
                if (i >= ws->start[t] && i < ws->end[t]) {
                    ws->hit[t] = 1;
                }
            }
        }
    }
    ws->next = ws->delivered = ws->wrong = 0;
}

/* Books one received frame: it must be a sent frame, later than the last
 * one, intact. */
static inline void ws_receive(wire_stream *ws, const ccal_wire_frame *g)
{
    while (ws->next < WS_NF && ws->sent[ws->next].seq != g->seq) {
        ws->next++;
    }
    if (ws->next == WS_NF || !frames_equal(g, &ws->sent[ws->next]) || ws->hit[ws->next]) {
        ws->wrong++;
    } else {
        ws->delivered++;
    }
}

static inline int ws_intact(const wire_stream *ws)
{
    int t, k = 0;
    for (t = 0; t < WS_NF; t++) {
        k += !ws->hit[t];
    }
    return k;
}

#endif /* WIRE_STREAM_H */
