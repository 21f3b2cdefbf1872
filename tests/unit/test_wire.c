/* SPDX-License-Identifier: MIT */
/* The wire codec: CRC and COBS against published vectors, round trips, a
 * corrupted stream with garbage, oversize and truncated frames. */
#include <string.h>

#include "wire_stream.h"

static ccal_wire_decoder dec;

static void test_crc_check_value(void **state)
{
    const uint8_t msg[] = "123456789";
    (void)state;
    /* the catalogue check value of CRC-16/CCITT-FALSE */
    assert_int_equal(ccal_crc16_update(0xFFFFu, msg, 9), 0x29B1);
    assert_int_equal(ccal_crc16_update(0xFFFFu, msg, 0), 0xFFFF);
}

static void test_cobs_framing_by_hand(void **state)
{
    /* an empty batch: the raw frame and its COBS form, worked by hand */
    ccal_wire_frame f, g;
    uint8_t out[64];
    size_t len, i;
    uint16_t crc;
    const uint8_t raw[9] = {1, 1, 0x34, 0x12, 0, 0, 0, 0, 0};
    (void)state;
    memset(&f, 0, sizeof f);
    f.version = 1;
    f.type = 1;
    f.seq = 0x1234;
    assert_status(ccal_wire_encode(out, sizeof out, &len, &f), CCAL_OK);
    crc = ccal_crc16_update(0xFFFFu, raw, 9);
    /* 00 | 05 01 01 34 12 | 01 01 01 01 | 03 crcH crcL | 00  (crc bytes are non-zero here) */
    assert_true((crc >> 8) != 0 && (crc & 0xFF) != 0);
    {
        const uint8_t want[] = {0x00, 0x05, 1, 1, 0x34, 0x12, 0x01, 0x01, 0x01, 0x01,
                                0x03, (uint8_t)(crc >> 8), (uint8_t)(crc & 0xFF), 0x00};
        assert_int_equal(len, sizeof want);
        assert_memory_equal(out, want, sizeof want);
    }
    ccal_wire_decoder_init(&dec);
    for (i = 0; i < len; i++) {
        assert_int_equal(ccal_wire_push(&dec, out[i]), i == len - 1 ? 1 : 0);
    }
    assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
    assert_true(frames_equal(&f, &g));
    assert_status(ccal_wire_take(&dec, &g), CCAL_E_NO_SOLUTION);
    assert_status(ccal_wire_encode(out, 10, &len, &f), CCAL_E_RANGE);
    f.n = CCAL_WIRE_MAX_OBS + 1;
    assert_status(ccal_wire_encode(out, sizeof out, &len, &f), CCAL_E_RANGE);
    assert_int_equal(ccal_wire_push(NULL, 0), -1);
}

static void test_round_trip_random_batches(void **state)
{
    test_rng r = {99};
    uint8_t out[CCAL_WIRE_MAX_ENCODED];
    int t;
    (void)state;
    ccal_wire_decoder_init(&dec);
    for (t = 0; t < 500; t++) {
        ccal_wire_frame f, g;
        size_t len, i;
        int got = 0;
        random_frame(&f, &r, (uint16_t)t);
        assert_status(ccal_wire_encode(out, sizeof out, &len, &f), CCAL_OK);
        assert_true(len <= CCAL_WIRE_MAX_ENCODED);
        for (i = 1; i + 1 < len; i++) {
            assert_int_not_equal(out[i], 0); /* COBS: no zero inside */
        }
        for (i = 0; i < len; i++) {
            got += ccal_wire_push(&dec, out[i]);
        }
        assert_int_equal(got, 1);
        assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
        assert_true(frames_equal(&f, &g));
    }
    assert_int_equal(dec.count.frames, 500);
    assert_int_equal(dec.count.lost, 0);
    assert_int_equal(dec.count.crc_errors + dec.count.bad_frames + dec.count.oversize, 0);
}

static void test_corrupted_stream_with_garbage(void **state)
{
    /* 2000 frames, garbage between them, 1 % of all bytes corrupted: every
     * intact frame arrives, no corrupted one is accepted, and the lost
     * counter equals the frames that did not arrive */
    static wire_stream ws;
    size_t i;
    int intact;
    (void)state;
    ws_build(&ws, 4242, 0.01);
    ccal_wire_decoder_init(&dec);
    for (i = 0; i < ws.n; i++) {
        if (ccal_wire_push(&dec, ws.bytes[i]) == 1) {
            ccal_wire_frame g;
            assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
            ws_receive(&ws, &g);
        }
    }
    intact = ws_intact(&ws);
    print_message("stream of %d frames, %zu bytes: %d intact, %d delivered, %d wrong; counters: %u CRC "
                  "errors, %u bad, %u lost\n",
                  WS_NF, ws.n, intact, ws.delivered, ws.wrong, (unsigned)dec.count.crc_errors,
                  (unsigned)dec.count.bad_frames, (unsigned)dec.count.lost);
    assert_int_equal(ws.wrong, 0);
    assert_int_equal(ws.delivered, intact);
    assert_true(intact < WS_NF);
    assert_int_equal(dec.count.frames, (uint32_t)ws.delivered);
    assert_int_equal(dec.count.lost, (uint32_t)(WS_NF - ws.delivered));
    assert_true(dec.count.crc_errors + dec.count.bad_frames > 0);
}

/* COBS of n bytes, framed 0x00 .. 0x00, written here independently of the
 * library's encoder (code = distance to the next zero, at most 0xFF). */
static size_t cobs_frame(uint8_t *out, const uint8_t *raw, size_t n)
{
    size_t o = 1, code_at = 1, i;
    out[0] = 0x00;
    o = 2;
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
    return o;
}

/* The decoder's bounds, exactly: CCAL_WIRE_MAX_RAW decoded bytes fit,
 * one more is oversize; a frame one byte longer than its count n says,
 * with a valid CRC, is bad; the encoder refuses a buffer one byte short. */
static void test_bounds_exactly(void **state)
{
    static uint8_t raw[CCAL_WIRE_MAX_RAW + 8], out[2 * CCAL_WIRE_MAX_ENCODED];
    ccal_wire_frame f, g;
    size_t i, n, len;
    uint16_t crc;
    test_rng r = {99};
    (void)state;
    /* k codes 0x01 decode to k - 1 zero bytes */
    ccal_wire_decoder_init(&dec);
    ccal_wire_push(&dec, 0);
    for (i = 0; i < CCAL_WIRE_MAX_RAW + 1; i++) {
        ccal_wire_push(&dec, 0x01);
    }
    ccal_wire_push(&dec, 0);
    assert_int_equal(dec.count.oversize, 0); /* MAX_RAW bytes: fits (a CRC error) */
    assert_int_equal(dec.count.crc_errors, 1);
    for (i = 0; i < CCAL_WIRE_MAX_RAW + 2; i++) {
        ccal_wire_push(&dec, 0x01);
    }
    ccal_wire_push(&dec, 0);
    assert_int_equal(dec.count.oversize, 1); /* MAX_RAW + 1: oversize */
    /* header n = 1, one record, one byte too many, a CRC that matches */
    memset(raw, 0, sizeof raw);
    raw[0] = CCAL_WIRE_VERSION;
    raw[1] = CCAL_WIRE_TYPE_OBS;
    raw[2] = 5;
    raw[8] = 1;
    for (i = CCAL_WIRE_HEADER; i < CCAL_WIRE_HEADER + CCAL_WIRE_RECORD + 1; i++) {
        raw[i] = (uint8_t)(i * 7 + 1);
    }
    n = CCAL_WIRE_HEADER + CCAL_WIRE_RECORD + 1;
    crc = ccal_crc16_update(0xFFFFu, raw, n);
    raw[n++] = (uint8_t)(crc >> 8);
    raw[n++] = (uint8_t)(crc & 0xFF);
    ccal_wire_decoder_init(&dec);
    len = cobs_frame(out, raw, n);
    for (i = 0; i < len; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    assert_int_equal(dec.count.bad_frames, 1);
    assert_int_equal(dec.count.frames, 0);
    /* the same without the extra byte is a good frame: the test's encoder is right */
    n = CCAL_WIRE_HEADER + CCAL_WIRE_RECORD;
    crc = ccal_crc16_update(0xFFFFu, raw, n);
    raw[n++] = (uint8_t)(crc >> 8);
    raw[n++] = (uint8_t)(crc & 0xFF);
    len = cobs_frame(out, raw, n);
    for (i = 0; i < len; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    assert_int_equal(dec.count.frames, 1);
    assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
    assert_int_equal(g.seq, 5);
    /* a full frame (32 records: more than 254 raw bytes, so COBS adds a code) */
    random_frame(&f, &r, 1);
    f.n = CCAL_WIRE_MAX_OBS;
    for (i = 0; i < f.n; i++) {
        f.obs[i].id = (uint16_t)(0x0101 + i);
        f.obs[i].u = 0x01010101;
        f.obs[i].v = 0x02020202;
        f.obs[i].quality = 9;
    }
    assert_status(ccal_wire_encode(out, sizeof out, &len, &f), CCAL_OK);
    assert_status(ccal_wire_encode(out, len, &n, &f), CCAL_OK);
    assert_int_equal(n, len);
    assert_status(ccal_wire_encode(out, len - 1, &n, &f), CCAL_E_RANGE);
}

static void test_oversize_and_truncated(void **state)
{
    ccal_wire_frame f, g;
    uint8_t out[CCAL_WIRE_MAX_ENCODED];
    size_t len, i;
    test_rng r = {7};
    (void)state;
    ccal_wire_decoder_init(&dec);
    /* 1000 non-zero bytes: too long for any frame */
    ccal_wire_push(&dec, 0);
    for (i = 0; i < 1000; i++) {
        assert_int_equal(ccal_wire_push(&dec, (uint8_t)(1 + i % 200)), 0);
    }
    assert_int_equal(ccal_wire_push(&dec, 0), 0);
    assert_int_equal(dec.count.oversize, 1);
    /* a frame cut short: counted, and the next one still arrives */
    random_frame(&f, &r, 1);
    f.n = 3;
    ccal_wire_encode(out, sizeof out, &len, &f);
    for (i = 0; i < len / 2; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    ccal_wire_push(&dec, 0);
    assert_int_equal(dec.count.crc_errors + dec.count.bad_frames, 1);
    f.seq = 2;
    ccal_wire_encode(out, sizeof out, &len, &f);
    for (i = 0; i < len; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
    assert_true(frames_equal(&f, &g));
    /* an unread frame replaced by the next one is an overrun */
    f.seq = 3;
    ccal_wire_encode(out, sizeof out, &len, &f);
    for (i = 0; i < len; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    f.seq = 4;
    ccal_wire_encode(out, sizeof out, &len, &f);
    for (i = 0; i < len; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    assert_int_equal(dec.count.overruns, 1);
    assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
    assert_int_equal(g.seq, 4);
}

static void test_one_encoding_per_frame(void **state)
{
    /* 23 records = 264 raw bytes; with a zero only at byte 9 the last COBS
     * block is a full 254 bytes, which the encoder closes with a code 0x01.
     * The same data without that 0x01 decodes alike but is not what the
     * encoder writes: rejected, so an accepted frame re-encodes to itself */
    ccal_wire_frame f, g;
    uint8_t out[CCAL_WIRE_MAX_ENCODED];
    size_t len = 0, i;
    int q, k;
    (void)state;
    memset(&f, 0, sizeof f);
    f.version = CCAL_WIRE_VERSION;
    f.type = CCAL_WIRE_TYPE_OBS;
    f.seq = 0x0101;
    f.time_us = 0x01010101u;
    f.n = 23;
    for (k = 0; k < 23; k++) {
        f.obs[k].id = (uint16_t)(k == 0 ? 0x0100 : 0x0101); /* byte 9 is the only zero */
        f.obs[k].u = f.obs[k].v = 0x01010101;
        f.obs[k].quality = 1;
    }
    for (q = 1; q < 256; q++) { /* a CRC without zero bytes */
        f.obs[22].quality = (uint8_t)q;
        assert_status(ccal_wire_encode(out, sizeof out, &len, &f), CCAL_OK);
        if (len == 1 + 1 + 9 + 1 + 254 + 1 + 1) {
            break;
        }
    }
    assert_true(q < 256);
    assert_int_equal(out[11], 0xFF);
    assert_int_equal(out[len - 2], 0x01);
    ccal_wire_decoder_init(&dec);
    for (i = 0; i < len; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    assert_status(ccal_wire_take(&dec, &g), CCAL_OK);
    assert_true(frames_equal(&f, &g));
    out[len - 2] = 0x00; /* drop the closing code: ..., 254 bytes, 0x00 */
    for (i = 0; i < len - 1; i++) {
        ccal_wire_push(&dec, out[i]);
    }
    assert_status(ccal_wire_take(&dec, &g), CCAL_E_NO_SOLUTION);
    assert_int_equal(dec.count.bad_frames, 1);
    assert_int_equal(dec.count.frames, 1);
}

static void test_fixed_point(void **state)
{
    int32_t q;
    (void)state;
    assert_status(ccal_wire_from_px(&q, (ccal_real)123.4567), CCAL_OK);
    assert_int_equal(q, 126420); /* round(123.4567 * 1024) */
    assert_near(ccal_wire_to_px(q), 123.4567, 1.0 / 2048);
    assert_status(ccal_wire_from_px(&q, (ccal_real)-0.25), CCAL_OK);
    assert_int_equal(q, -256);
    assert_status(ccal_wire_from_px(&q, (ccal_real)3e6), CCAL_E_RANGE);
    assert_status(ccal_wire_from_px(&q, (ccal_real)NAN), CCAL_E_INVALID);
}

static void test_from_px_rounds_to_nearest(void **state)
{
    /* q = round(px * 1024), halves away from zero: fractions of a unit just
     * below and above one half, on both sides of zero (in float only below
     * 4096 units, where the spacing of px * 1024 is 2^-11, finer than 0.003) */
    static const int32_t ks[4] = {0, 7, TOL(123456, 1234), TOL(2000000, 4000)}; /* float: below 4096 units, as said */
    int i, sgn;
    (void)state;
    for (i = 0; i < 4; i++) {
        for (sgn = -1; sgn <= 1; sgn += 2) {
            int32_t q;
            const double k = (double)ks[i];
            assert_status(ccal_wire_from_px(&q, (ccal_real)(sgn * (k + 0.497) / CCAL_WIRE_FIXED_ONE)), CCAL_OK);
            assert_int_equal(q, (int32_t)(sgn * ks[i]));
            assert_status(ccal_wire_from_px(&q, (ccal_real)(sgn * (k + 0.503) / CCAL_WIRE_FIXED_ONE)), CCAL_OK);
            assert_int_equal(q, (int32_t)(sgn * (ks[i] + 1)));
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_from_px_rounds_to_nearest),
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_cobs_framing_by_hand),
        cmocka_unit_test(test_round_trip_random_batches),
        cmocka_unit_test(test_corrupted_stream_with_garbage),
        cmocka_unit_test(test_oversize_and_truncated),
        cmocka_unit_test(test_bounds_exactly),
        cmocka_unit_test(test_one_encoding_per_frame),
        cmocka_unit_test(test_fixed_point),
    };
    return cmocka_run_group_tests_name("wire", tests, NULL, NULL);
}
