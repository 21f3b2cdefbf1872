#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the seed corpus for fuzz_wire (tests/fuzz/corpus/wire/) with an
encoder of its own (COBS, CRC-16/CCITT-FALSE), independent of src/wire.c."""
import os, random, struct, sys

def crc16(b, crc=0xFFFF):
    for x in b:
        crc ^= x << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc

def cobs(raw):
    out, block = bytearray(), bytearray()
    for x in raw:
        if x == 0:
            out += bytes([len(block) + 1]) + block; block = bytearray()
        else:
            block.append(x)
            if len(block) == 254:
                out += b'\xff' + block; block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)

def frame(seq, recs, t=0):
    raw = struct.pack('<BBHIB', 1, 1, seq & 0xFFFF, t, len(recs))
    for (i, u, v, q) in recs:
        raw += struct.pack('<HiiB', i, u, v, q)
    raw += struct.pack('>H', crc16(raw))
    return b'\x00' + cobs(raw) + b'\x00'

assert crc16(b'123456789') == 0x29B1
rng = random.Random(1)
def recs(n):
    return [(rng.choice([0xFFFF, rng.randrange(1000)]), rng.randrange(-2**21, 2**21),
             rng.randrange(-2**21, 2**21), rng.randrange(256)) for _ in range(n)]
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), 'corpus', 'wire')
os.makedirs(out, exist_ok=True)
seeds = {
    'empty-batch': frame(0x1234, []),
    'one-record': frame(1, [(7, 0, 1024, 255)], 99),
    'full-batch': frame(2, recs(32), 123456),
    'three-with-garbage': frame(65535, recs(3)) + b'\x17\x00\xff' + frame(0, recs(5)) + b'\x01\x02' + frame(3, recs(1)),
    'block-boundary': frame(5, recs(23)),    # 264 raw bytes: crosses a 254-byte COBS block
    'bad-crc': frame(9, recs(2))[:-3] + b'\x55\x55\x00',
}
for name, b in seeds.items():
    with open(os.path.join(out, name), 'wb') as f:
        f.write(b)
