/* SPDX-License-Identifier: MIT */
/* The posix-serial port through a real pseudo-terminal pair: the corrupted
 * wire stream of the wire test goes master -> slave and slave -> master, the
 * slave set up by the port's own termios code; plus timeout, end of input,
 * file input and argument errors. */
#define _XOPEN_SOURCE 600

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "wire_stream.h"
#include "ccal_serial.h"

static wire_stream ws;
static ccal_wire_decoder dec;

static int open_pty(char *name, size_t cap)
{
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    const char *p;
    if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0 || (p = ptsname(m)) == NULL) {
        return -1;
    }
    snprintf(name, cap, "%s", p);
    return m;
}

/* Child: write the whole stream through port w, then wait for the parent's
 * word on pipe fd `go` before exiting (closing early could drop bytes). */
static void writer(ccal_serial *w, int go)
{
    char c;
    ccal_status st = ccal_serial_write_all(w, ws.bytes, ws.n, 20000);
    ssize_t r = read(go, &c, 1);
    (void)r;
    _exit(st == CCAL_OK ? 0 : 1);
}

/* Parent: frames through port rd until the last sent frame arrives. */
static void receive_all(ccal_serial *rd)
{
    ccal_wire_frame g;
    ccal_wire_decoder_init(&dec);
    for (;;) {
        ccal_status st = ccal_serial_next_frame(rd, &dec, &g, 5000);
        assert_status(st, CCAL_OK);
        ws_receive(&ws, &g);
        if (g.seq == ws.sent[WS_NF - 1].seq) {
            break;
        }
    }
}

static void check_delivery(const char *dir)
{
    int intact = ws_intact(&ws);
    print_message("%s: %d intact, %d delivered, %d wrong; %u CRC errors, %u bad, %u lost\n", dir, intact,
                  ws.delivered, ws.wrong, (unsigned)dec.count.crc_errors, (unsigned)dec.count.bad_frames,
                  (unsigned)dec.count.lost);
    assert_int_equal(ws.wrong, 0);
    assert_int_equal(ws.delivered, intact);
    assert_true(intact < WS_NF);
    assert_int_equal(dec.count.frames, (uint32_t)ws.delivered);
    assert_int_equal(dec.count.lost, (uint32_t)(WS_NF - ws.delivered));
}

static void run_direction(ccal_serial *from, ccal_serial *to, const char *dir)
{
    int go[2], status = -1;
    pid_t pid;
    ws_build(&ws, 4242, 0.01); /* the child writes its copy of this stream */
    assert_int_equal(pipe(go), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(go[1]);
        writer(from, go[0]);
    }
    close(go[0]);
    receive_all(to);
    assert_int_equal(write(go[1], "x", 1), 1);
    close(go[1]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    check_delivery(dir);
}

static void test_pty_both_directions(void **state)
{
    char name[128];
    int m;
    ccal_serial ms, sl;
    struct termios t;
    (void)state;
    m = open_pty(name, sizeof name);
    assert_true(m >= 0);
    assert_status(ccal_serial_open(&sl, name, 115200), CCAL_OK);
    assert_status(ccal_serial_attach(&ms, m, 0), CCAL_OK);
    /* the port's raw set-up: the stream holds every byte value, so any line
     * discipline processing left on (CR/LF, XON/XOFF, echo) would break it */
    assert_int_equal(tcgetattr(sl.fd, &t), 0);
    assert_int_equal(t.c_lflag & (ICANON | ECHO | ISIG), 0);
    assert_int_equal(t.c_iflag & (ICRNL | IXON), 0);
    assert_int_equal(t.c_oflag & OPOST, 0);
    assert_true(cfgetispeed(&t) == B115200 && cfgetospeed(&t) == B115200);
    run_direction(&ms, &sl, "master -> slave");
    run_direction(&sl, &ms, "slave -> master");
    /* nothing more to read: a timeout, reported as such and not too early */
    {
        uint8_t b[4];
        size_t got = 1;
        assert_status(ccal_serial_read(&sl, b, sizeof b, &got, 50), CCAL_E_TIMEOUT);
        assert_int_equal(got, 0);
    }
    /* the master closes: the slave sees the end of input */
    ccal_serial_close(&ms);
    close(m);
    {
        uint8_t b[4];
        size_t got = 1;
        assert_status(ccal_serial_read(&sl, b, sizeof b, &got, 1000), CCAL_E_IO);
        assert_int_equal(sl.eof, 1);
    }
    ccal_serial_close(&sl);
    ccal_serial_close(&sl);
}

/* A scratch path under $TMPDIR (default /tmp). */
static void tmp_path(char *path, size_t cap, const char *name)
{
    const char *dir = getenv("TMPDIR");
    snprintf(path, cap, "%s/%s", dir != NULL && dir[0] != '\0' ? dir : "/tmp", name);
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One encoded frame with seq and two marks. */
static size_t one_frame(uint8_t *out, size_t cap, uint16_t seq)
{
    ccal_wire_frame f;
    size_t len = 0;
    memset(&f, 0, sizeof f);
    f.version = CCAL_WIRE_VERSION;
    f.type = CCAL_WIRE_TYPE_OBS;
    f.seq = seq;
    f.n = 2;
    f.obs[0].id = CCAL_WIRE_UNLABELLED;
    f.obs[0].u = 1000;
    f.obs[1].id = 7;
    f.obs[1].v = -5000;
    assert_status(ccal_wire_encode(out, cap, &len, &f), CCAL_OK);
    return len;
}

/* The timeout bounds the whole call: a writer sending one garbage byte
 * every 10 ms for 2 s must not hold a 200 ms call for longer (each read
 * used to restart the clock: 2 s). */
static void test_slow_writer_deadline(void **state)
{
    int p[2], status;
    pid_t pid;
    ccal_serial s;
    ccal_wire_frame g;
    double t0, dt;
    ccal_status st;
    (void)state;
    assert_int_equal(pipe(p), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int k;
        close(p[0]);
        for (k = 0; k < 200; k++) {
            const struct timespec ten = {0, 10000000L};
            uint8_t b = 0x55;
            if (write(p[1], &b, 1) != 1) {
                break;
            }
            nanosleep(&ten, NULL);
        }
        _exit(0);
    }
    close(p[1]);
    assert_status(ccal_serial_attach(&s, p[0], 0), CCAL_OK);
    ccal_wire_decoder_init(&dec);
    t0 = now_s();
    st = ccal_serial_next_frame(&s, &dec, &g, 200);
    dt = now_s() - t0;
    print_message("slow writer: %s after %.3f s (timeout 0.2 s), %u bytes seen\n", ccal_status_str(st), dt,
                  (unsigned)dec.count.bytes);
    assert_status(st, CCAL_E_TIMEOUT);
    assert_true(dec.count.bytes > 0); /* bytes did arrive during the call */
    assert_true(dt < 0.6);            /* 0.2 s plus scheduling slack (emulators) */
    close(p[0]);
    kill(pid, SIGKILL);
    assert_int_equal(waitpid(pid, &status, 0), pid);
}

/* The writer hangs up in the middle of a frame: the good frame before it is
 * delivered, then the end of input, and the cut frame is counted. */
static void test_hangup_mid_frame(void **state)
{
    int p[2];
    uint8_t a[CCAL_WIRE_MAX_ENCODED], b[CCAL_WIRE_MAX_ENCODED];
    size_t na = one_frame(a, sizeof a, 1), nb = one_frame(b, sizeof b, 2);
    ccal_serial s;
    ccal_wire_frame g;
    (void)state;
    assert_int_equal(pipe(p), 0);
    assert_int_equal(write(p[1], a, na), (ssize_t)na);
    assert_int_equal(write(p[1], b, nb / 2), (ssize_t)(nb / 2));
    close(p[1]);
    assert_status(ccal_serial_attach(&s, p[0], 0), CCAL_OK);
    ccal_wire_decoder_init(&dec);
    assert_status(ccal_serial_next_frame(&s, &dec, &g, 1000), CCAL_OK);
    assert_int_equal(g.seq, 1);
    assert_status(ccal_serial_next_frame(&s, &dec, &g, 1000), CCAL_E_IO);
    assert_int_equal(s.eof, 1);
    assert_int_equal(dec.count.truncated, 1);
    assert_int_equal(dec.count.frames, 1);
    close(p[0]);
}

/* A FIFO ends when its writer closes (opened read-write, the port was a
 * writer itself and waited for ever). */
static void test_fifo_end_of_input(void **state)
{
    char path[256];
    int go[2], status;
    pid_t pid;
    ccal_serial s;
    ccal_wire_frame g;
    char c;
    (void)state;
    tmp_path(path, sizeof path, "ccal-serial-fifo");
    unlink(path);
    assert_int_equal(mkfifo(path, 0600), 0);
    assert_status(ccal_serial_open(&s, path, 0), CCAL_OK);
    assert_int_equal(pipe(go), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        uint8_t a[CCAL_WIRE_MAX_ENCODED];
        size_t na = one_frame(a, sizeof a, 9);
        int fd = open(path, O_WRONLY);
        close(go[0]);
        if (fd < 0 || write(fd, a, na) != (ssize_t)na) {
            _exit(1);
        }
        close(fd);
        _exit(write(go[1], "x", 1) == 1 ? 0 : 1);
    }
    close(go[1]);
    assert_int_equal(read(go[0], &c, 1), 1); /* the writer has been and gone */
    close(go[0]);
    ccal_wire_decoder_init(&dec);
    assert_status(ccal_serial_next_frame(&s, &dec, &g, 2000), CCAL_OK);
    assert_int_equal(g.seq, 9);
    assert_status(ccal_serial_next_frame(&s, &dec, &g, 2000), CCAL_E_IO);
    assert_int_equal(s.eof, 1);
    ccal_serial_close(&s);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    unlink(path);
}

/* Writing to a pipe whose reader has closed: a status, and the process
 * lives (SIGPIPE used to kill it). */
static void test_closed_reader(void **state)
{
    int p[2];
    uint8_t a[CCAL_WIRE_MAX_ENCODED];
    size_t na = one_frame(a, sizeof a, 3);
    ccal_serial s;
    (void)state;
    assert_int_equal(pipe(p), 0);
    close(p[0]);
    assert_status(ccal_serial_attach(&s, p[1], 0), CCAL_OK);
    assert_status(ccal_serial_write_all(&s, a, na, 1000), CCAL_E_IO);
    assert_int_equal(s.err, EPIPE);
    assert_status(ccal_serial_write_all(&s, a, na, 1000), CCAL_E_IO); /* and again */
    close(p[1]);
}

static void test_file_input_and_errors(void **state)
{
    char path[256];
    int fd, intact;
    ccal_serial s;
    ccal_wire_frame g;
    ccal_status st;
    (void)state;
    tmp_path(path, sizeof path, "ccal-serial-XXXXXX");
    fd = mkstemp(path);
    assert_true(fd >= 0);
    ws_build(&ws, 77, 0.01);
    assert_int_equal(write(fd, ws.bytes, ws.n), (ssize_t)ws.n);
    close(fd);
    assert_status(ccal_serial_open(&s, path, 0), CCAL_OK); /* a capture file: no termios */
    ccal_wire_decoder_init(&dec);
    while ((st = ccal_serial_next_frame(&s, &dec, &g, 1000)) == CCAL_OK) {
        ws_receive(&ws, &g);
    }
    assert_status(st, CCAL_E_IO);
    assert_int_equal(s.eof, 1);
    assert_int_equal(s.err, 0);
    intact = ws_intact(&ws);
    assert_int_equal(ws.wrong, 0);
    assert_int_equal(ws.delivered, intact);
    ccal_serial_close(&s);
    /* raw mode on a file is refused by the system and kept as errno */
    assert_status(ccal_serial_open(&s, path, 0), CCAL_OK);
    assert_status(ccal_serial_setup(&s, 9600), CCAL_E_IO);
    assert_int_equal(s.err, ENOTTY);
    ccal_serial_close(&s);
    unlink(path);
    assert_status(ccal_serial_open(&s, "/nonexistent/tty", 9600), CCAL_E_IO);
    assert_int_equal(s.err, ENOENT);
    assert_status(ccal_serial_open(&s, path, 12345), CCAL_E_INVALID);
    assert_status(ccal_serial_open(NULL, path, 9600), CCAL_E_INVALID);
    assert_status(ccal_serial_attach(&s, -1, 0), CCAL_E_INVALID);
    assert_status(ccal_serial_next_frame(&s, NULL, &g, 0), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pty_both_directions),
        cmocka_unit_test(test_file_input_and_errors),
        cmocka_unit_test(test_slow_writer_deadline),
        cmocka_unit_test(test_hangup_mid_frame),
        cmocka_unit_test(test_fifo_end_of_input),
        cmocka_unit_test(test_closed_reader),
    };
    return cmocka_run_group_tests_name("serial", tests, NULL, NULL);
}
