/* The posix-serial port through a real pseudo-terminal pair: the corrupted
 * wire stream of the wire test goes master -> slave and slave -> master, the
 * slave set up by the port's own termios code; plus timeout, end of input,
 * file input and argument errors. */
#define _XOPEN_SOURCE 600

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <termios.h>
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

static void test_file_input_and_errors(void **state)
{
    char path[] = "/tmp/ccal-serial-XXXXXX";
    int fd = mkstemp(path), intact;
    ccal_serial s;
    ccal_wire_frame g;
    ccal_status st;
    (void)state;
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
    };
    return cmocka_run_group_tests_name("serial", tests, NULL, NULL);
}
