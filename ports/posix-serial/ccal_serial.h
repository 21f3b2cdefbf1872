/* SPDX-License-Identifier: MIT */
/* cornercal posix-serial port: a tty (or pseudo-terminal, pipe, file) as the
 * byte source of the wire decoder. POSIX hosts only (Linux SBCs, the test
 * host); it depends on the core, never the reverse. No heap: the read buffer
 * lives in ccal_serial. */
#ifndef CCAL_SERIAL_H
#define CCAL_SERIAL_H

#include <stddef.h>
#include <stdint.h>

#include "ccal/status.h"
#include "ccal/wire.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CCAL_SERIAL_RX 256 /* bytes read per system call */

typedef struct ccal_serial {
    int fd;         /* -1 when closed */
    int owns_fd;    /* ccal_serial_close closes fd */
    int err;        /* errno of the last failed call, 0 otherwise */
    int eof;        /* 1 once the input ended (read 0, or hang-up) */
    size_t rx_len, rx_pos;
    uint8_t rx[CCAL_SERIAL_RX];
} ccal_serial;

/* Opens path (read-write, no controlling tty, non-blocking; a FIFO
 * read-only, so that its writer closing ends the input) and, when it is
 * a terminal, sets raw mode at baud (ccal_serial_setup). baud 0 keeps the
 * rate and skips termios (for pipes and files). CCAL_E_IO with s->err on a
 * failed open or termios call; CCAL_E_INVALID for NULL or an unsupported
 * baud rate (50 ... 4000000 where the system defines it). */
ccal_status ccal_serial_open(ccal_serial *s, const char *path, long baud);

/* 1 when baud is a rate this system's serial driver can be set to (the
 * ones ccal_serial_open and ccal_serial_setup accept), else 0. */
int ccal_serial_baud_ok(long baud);

/* Wraps an already open fd (not closed by ccal_serial_close) and makes it
 * non-blocking; with baud > 0 also ccal_serial_setup. */
ccal_status ccal_serial_attach(ccal_serial *s, int fd, long baud);

/* Raw 8N1 mode on a terminal: no echo, no canonical mode, no signals, no
 * CR/LF or flow-control translation, no output processing, receiver on,
 * modem lines ignored, VMIN = VTIME = 0 (the port waits with poll). */
ccal_status ccal_serial_setup(ccal_serial *s, long baud);

/* Reads up to cap bytes, waiting at most timeout_ms (< 0: forever) for the
 * first. *got is 0 only with a non-OK status. EINTR is retried with the
 * remaining time; EAGAIN returns to poll. CCAL_E_TIMEOUT when nothing came
 * in time; CCAL_E_IO with s->eof = 1 at end of input (read returned 0, or
 * EIO/POLLHUP after the other end of a pty closed), else with s->err. */
ccal_status ccal_serial_read(ccal_serial *s, uint8_t *buf, size_t cap, size_t *got, int timeout_ms);

/* Writes all n bytes within timeout_ms for the whole call (< 0: forever;
 * EINTR retried, EAGAIN polled). A reader that has gone gives CCAL_E_IO with
 * s->err = EPIPE (SIGPIPE is blocked around the write and never delivered
 * for it); a write that accepts nothing without an error gives CCAL_E_IO
 * with EIO. CCAL_E_TIMEOUT or CCAL_E_IO. */
ccal_status ccal_serial_write_all(ccal_serial *s, const uint8_t *buf, size_t n, int timeout_ms);

/* Feeds bytes to d until it completes a good frame, which is parsed into f.
 * Bytes after that frame stay buffered in s for the next call, so frames
 * arriving back to back are never overwritten. timeout_ms (< 0: forever)
 * bounds the whole call, on the monotonic clock, however the bytes trickle
 * in. Status as ccal_serial_read; the decoder's counters say what was
 * rejected on the way, and at the end of input a frame cut off is counted in
 * d->count.truncated (ccal_wire_end). */
ccal_status ccal_serial_next_frame(ccal_serial *s, ccal_wire_decoder *d, ccal_wire_frame *f,
                                   int timeout_ms);

/* Closes fd if the port opened it; safe to call twice. */
void ccal_serial_close(ccal_serial *s);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_SERIAL_H */
