/* SPDX-License-Identifier: MIT */
/* POSIX serial port for the wire decoder (see ccal_serial.h). */
#define _POSIX_C_SOURCE 200809L

#include "ccal_serial.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

typedef struct baud_entry {
    long rate;
    speed_t code;
} baud_entry;

static const baud_entry bauds[] = {
    {50, B50}, {75, B75}, {110, B110}, {134, B134}, {150, B150}, {200, B200},
    {300, B300}, {600, B600}, {1200, B1200}, {1800, B1800}, {2400, B2400},
    {4800, B4800}, {9600, B9600}, {19200, B19200}, {38400, B38400},
#ifdef B57600
    {57600, B57600},
#endif
#ifdef B115200
    {115200, B115200},
#endif
#ifdef B230400
    {230400, B230400},
#endif
#ifdef B460800
    {460800, B460800},
#endif
#ifdef B500000
    {500000, B500000},
#endif
#ifdef B921600
    {921600, B921600},
#endif
#ifdef B1000000
    {1000000, B1000000},
#endif
#ifdef B2000000
    {2000000, B2000000},
#endif
#ifdef B3000000
    {3000000, B3000000},
#endif
#ifdef B4000000
    {4000000, B4000000},
#endif
};

static int baud_code(long rate, speed_t *code)
{
    size_t i;
    for (i = 0; i < sizeof bauds / sizeof bauds[0]; ++i) {
        if (bauds[i].rate == rate) {
            *code = bauds[i].code;
            return 1;
        }
    }
    return 0;
}

static long now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long)t.tv_sec * 1000L + t.tv_nsec / 1000000L;
}

/* Time left of timeout_ms started at t0; -1 means forever. */
static int remaining(int timeout_ms, long t0)
{
    long left;
    if (timeout_ms < 0) {
        return -1;
    }
    left = (long)timeout_ms - (now_ms() - t0);
    return left > 0 ? (int)left : 0;
}

static ccal_status io_fail(ccal_serial *s, int e)
{
    s->err = e;
    return CCAL_E_IO;
}

static void reset(ccal_serial *s)
{
    s->fd = -1;
    s->owns_fd = 0;
    s->err = 0;
    s->eof = 0;
    s->rx_len = 0;
    s->rx_pos = 0;
}

int ccal_serial_baud_ok(long baud)
{
    speed_t code;
    return baud_code(baud, &code);
}

ccal_status ccal_serial_setup(ccal_serial *s, long baud)
{
    struct termios t;
    speed_t code;
    if (s == NULL || s->fd < 0 || !baud_code(baud, &code)) {
        return CCAL_E_INVALID;
    }
    if (tcgetattr(s->fd, &t) != 0) {
        return io_fail(s, errno);
    }
    t.c_iflag &= ~(tcflag_t)(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON |
                             IXOFF | IXANY | INPCK);
    t.c_oflag &= ~(tcflag_t)OPOST;
    t.c_lflag &= ~(tcflag_t)(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
    t.c_cflag &= ~(tcflag_t)(CSIZE | PARENB | CSTOPB);
    t.c_cflag |= (tcflag_t)(CS8 | CREAD | CLOCAL);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (cfsetispeed(&t, code) != 0 || cfsetospeed(&t, code) != 0) {
        return io_fail(s, errno);
    }
    if (tcsetattr(s->fd, TCSANOW, &t) != 0) {
        return io_fail(s, errno);
    }
    s->err = 0;
    return CCAL_OK;
}

ccal_status ccal_serial_attach(ccal_serial *s, int fd, long baud)
{
    int fl;
    speed_t code;
    if (s == NULL || fd < 0 || baud < 0 || (baud > 0 && !baud_code(baud, &code))) {
        return CCAL_E_INVALID;
    }
    reset(s);
    fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) != 0) {
        return io_fail(s, errno);
    }
    s->fd = fd;
    return baud > 0 ? ccal_serial_setup(s, baud) : CCAL_OK;
}

ccal_status ccal_serial_open(ccal_serial *s, const char *path, long baud)
{
    int fd;
    speed_t code;
    ccal_status st;
    if (s == NULL || path == NULL || baud < 0 || (baud > 0 && !baud_code(baud, &code))) {
        return CCAL_E_INVALID;
    }
    reset(s);
    {
        /* a FIFO is opened read-only: read-write would make this process a
         * writer too, and the FIFO would never report the end of input */
        struct stat sb;
        int flags = (stat(path, &sb) == 0 && S_ISFIFO(sb.st_mode)) ? O_RDONLY : O_RDWR;
        do {
            fd = open(path, flags | O_NOCTTY | O_NONBLOCK);
        } while (fd < 0 && errno == EINTR);
    }
    if (fd < 0 && (errno == EACCES || errno == EISDIR || errno == EROFS)) {
        fd = open(path, O_RDONLY | O_NOCTTY | O_NONBLOCK); /* a capture file */
    }
    if (fd < 0) {
        return io_fail(s, errno);
    }
    s->fd = fd;
    s->owns_fd = 1;
    st = CCAL_OK;
    if (baud > 0 && isatty(fd)) {
        st = ccal_serial_setup(s, baud);
    }
    if (st != CCAL_OK) {
        int e = s->err;
        ccal_serial_close(s);
        s->err = e;
    }
    return st;
}

/* ccal_serial_read with the time counted from t0 (the caller's start). */
static ccal_status read_since_(ccal_serial *s, uint8_t *buf, size_t cap, size_t *got, int timeout_ms,
                               long t0)
{
    if (got != NULL) {
        *got = 0;
    }
    if (s == NULL || buf == NULL || got == NULL || cap == 0 || s->fd < 0) {
        return CCAL_E_INVALID;
    }
    if (s->eof) {
        return CCAL_E_IO;
    }
    for (;;) {
        struct pollfd p;
        ssize_t r;
        int pr;
        p.fd = s->fd;
        p.events = POLLIN;
        p.revents = 0;
        pr = poll(&p, 1, remaining(timeout_ms, t0));
        if (pr < 0) {
            if (errno == EINTR) {
                continue;
            }
            return io_fail(s, errno);
        }
        if (pr == 0) {
            return CCAL_E_TIMEOUT;
        }
        if ((p.revents & POLLNVAL) != 0) {
            return io_fail(s, EBADF);
        }
        r = read(s->fd, buf, cap);
        if (r > 0) {
            *got = (size_t)r;
            s->err = 0;
            return CCAL_OK;
        }
        if (r == 0 || errno == EIO) { /* end of file, or the pty's other end closed */
            s->eof = 1;
            s->err = r == 0 ? 0 : EIO;
            return CCAL_E_IO;
        }
        if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) {
            return io_fail(s, errno);
        }
        if (remaining(timeout_ms, t0) == 0) {
            return CCAL_E_TIMEOUT;
        }
    }
}

ccal_status ccal_serial_read(ccal_serial *s, uint8_t *buf, size_t cap, size_t *got, int timeout_ms)
{
    return read_since_(s, buf, cap, got, timeout_ms, now_ms());
}

/* write(2) with SIGPIPE blocked for this thread, so a closed reader gives
 * EPIPE instead of killing the process; a SIGPIPE that this write raised
 * is consumed, one that was already pending is left alone. */
static ssize_t write_nosig_(int fd, const void *p, size_t n)
{
    sigset_t pipe_set, old, pending;
    ssize_t w;
    int e, was_pending;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    if (pthread_sigmask(SIG_BLOCK, &pipe_set, &old) != 0) {
        return write(fd, p, n);
    }
    was_pending = sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1;
    w = write(fd, p, n);
    e = errno;
    if (w < 0 && e == EPIPE && !was_pending) {
        struct timespec zero = {0, 0};
        while (sigtimedwait(&pipe_set, NULL, &zero) < 0 && errno == EINTR) {
        }
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    errno = e;
    return w;
}

ccal_status ccal_serial_write_all(ccal_serial *s, const uint8_t *buf, size_t n, int timeout_ms)
{
    size_t done = 0;
    long t0;
    if (s == NULL || (buf == NULL && n > 0) || s->fd < 0) {
        return CCAL_E_INVALID;
    }
    t0 = now_ms();
    while (done < n) {
        ssize_t w = write_nosig_(s->fd, buf + done, n - done);
        if (w > 0) {
            done += (size_t)w;
            continue;
        }
        if (w == 0) {
            return io_fail(s, EIO); /* accepts nothing and says no error: never retried */
        }
        if (errno == EINTR) {
            continue;
        }
        if (errno != EAGAIN && errno != EWOULDBLOCK) {
            return io_fail(s, errno);
        }
        {
            struct pollfd p;
            int pr;
            p.fd = s->fd;
            p.events = POLLOUT;
            p.revents = 0;
            pr = poll(&p, 1, remaining(timeout_ms, t0));
            if (pr < 0 && errno != EINTR) {
                return io_fail(s, errno);
            }
            if (pr == 0) {
                return CCAL_E_TIMEOUT;
            }
        }
    }
    s->err = 0;
    return CCAL_OK;
}

ccal_status ccal_serial_next_frame(ccal_serial *s, ccal_wire_decoder *d, ccal_wire_frame *f,
                                   int timeout_ms)
{
    long t0 = now_ms();
    if (s == NULL || d == NULL || f == NULL || s->fd < 0) {
        return CCAL_E_INVALID;
    }
    for (;;) {
        ccal_status st;
        while (s->rx_pos < s->rx_len) {
            if (ccal_wire_push(d, s->rx[s->rx_pos++]) == 1) {
                return ccal_wire_take(d, f);
            }
        }
        s->rx_pos = 0;
        s->rx_len = 0;
        /* one deadline for the whole call: a slow stream of garbage cannot
         * stretch it */
        st = read_since_(s, s->rx, sizeof s->rx, &s->rx_len, timeout_ms, t0);
        if (st == CCAL_E_IO && s->eof) {
            (void)ccal_wire_end(d); /* a frame cut off by the end is counted */
        }
        if (st != CCAL_OK) {
            return st;
        }
    }
}

void ccal_serial_close(ccal_serial *s)
{
    if (s == NULL) {
        return;
    }
    if (s->owns_fd && s->fd >= 0) {
        close(s->fd);
    }
    s->fd = -1;
    s->owns_fd = 0;
    s->rx_len = 0;
    s->rx_pos = 0;
}
