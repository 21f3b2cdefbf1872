/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the wire decoder. Properties checked on every input:
 *  - every accepted frame re-encodes to exactly the bytes it came from;
 *  - the counters add up: bytes = input length; frames = frames handed
 *    over; frames + CRC errors + oversize + bad = delimited segments;
 *    lost = the sequence gaps between accepted frames.
 * Build: clang -fsanitize=fuzzer,address,undefined (scripts/fuzz-wire.sh). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/wire.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static ccal_wire_decoder dec;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t enc[CCAL_WIRE_MAX_ENCODED];
    size_t i, seg_start = 0, segments = 0, handed = 0;
    uint32_t lost = 0;
    uint16_t last_seq = 0;
    int have_seq = 0;
    ccal_wire_decoder_init(&dec);
    for (i = 0; i < size; i++) {
        int r = ccal_wire_push(&dec, data[i]);
        if (data[i] == 0x00) {
            if (i > seg_start) {
                segments++;
            }
        }
        if (r == 1) {
            ccal_wire_frame f;
            size_t len = 0;
            if (ccal_wire_take(&dec, &f) != CCAL_OK) {
                abort();
            }
            handed++;
            /* re-encode: 0x00 + the segment + its closing 0x00 */
            if (ccal_wire_encode(enc, sizeof enc, &len, &f) != CCAL_OK || len != i - seg_start + 2 ||
                memcmp(enc + 1, data + seg_start, len - 1) != 0) {
                abort();
            }
            if (have_seq) {
                lost += (uint16_t)(f.seq - last_seq - 1u);
            }
            last_seq = f.seq;
            have_seq = 1;
        } else if (r != 0) {
            abort();
        }
        if (data[i] == 0x00) {
            seg_start = i + 1;
        }
    }
    if (dec.count.bytes != (uint32_t)size || dec.count.frames != handed || dec.count.lost != lost ||
        dec.count.overruns != 0 ||
        dec.count.frames + dec.count.crc_errors + dec.count.oversize + dec.count.bad_frames != segments) {
        abort();
    }
    return 0;
}
