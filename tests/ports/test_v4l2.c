/* SPDX-License-Identifier: MIT */
/* The v4l2 port through its ops table: a fake device serves recorded
 * frames (GREY and YUYV, padded rows; Motion-JPEG encoded here by libjpeg,
 * when the port has it) and injects each failure; after every failure
 * nothing is left open, mapped or allocated in the "driver". */
#define _DEFAULT_SOURCE

#include <errno.h>
#include <linux/videodev2.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "test_util.h"
#include "ccal_v4l2.h"
#if CCAL_V4L2_TEST_JPEG
#include <stdio.h> /* jpeglib.h needs FILE */
#include <jpeglib.h>
#endif

#define FAKE_MAX 4
#define PAD 16

typedef struct fake {
    int open_fds, maps, driver_bufs;
    int open_errno, no_streaming, sfmt_errno, sfmt_other, reqbufs_zero, dqbuf_eagain, dqbuf_eio, poll_timeout;
    int poll_eintr;
    uint32_t w, h, fourcc, bpl, size, frame;
    const uint8_t *jpeg; /* the MJPEG frame served (jpeg_len bytes) */
    size_t jpeg_len;
    int streaming;
    int queued[FAKE_MAX];
    uint8_t *mem[FAKE_MAX];
} fake;

static fake fk;

static uint8_t pattern(uint32_t x, uint32_t y, uint32_t frame)
{
    return (uint8_t)(x + 2u * y + 7u * frame);
}

static int f_open(const char *path, int flags)
{
    (void)path;
    (void)flags;
    if (fk.open_errno != 0) {
        errno = fk.open_errno;
        return -1;
    }
    fk.open_fds++;
    return 42;
}

static int f_close(int fd)
{
    assert_int_equal(fd, 42);
    fk.open_fds--;
    return 0;
}

static void free_bufs(void)
{
    int i;
    for (i = 0; i < FAKE_MAX; i++) {
        free(fk.mem[i]);
        fk.mem[i] = NULL;
        fk.queued[i] = 0;
    }
    fk.driver_bufs = 0;
}

static int f_ioctl(int fd, unsigned long req, void *arg)
{
    assert_int_equal(fd, 42);
    if (req == VIDIOC_QUERYCAP) {
        struct v4l2_capability *c = arg;
        c->capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_DEVICE_CAPS | (fk.no_streaming ? 0 : V4L2_CAP_STREAMING);
        c->device_caps = c->capabilities & ~(uint32_t)V4L2_CAP_DEVICE_CAPS;
        return 0;
    }
    if (req == VIDIOC_S_FMT) {
        struct v4l2_format *f = arg;
        if (fk.sfmt_errno != 0) {
            errno = fk.sfmt_errno;
            return -1;
        }
        fk.w = f->fmt.pix.width > 64 ? 64 : f->fmt.pix.width; /* the driver adjusts the size */
        fk.h = f->fmt.pix.height;
        fk.fourcc = fk.sfmt_other ? V4L2_PIX_FMT_MJPEG : f->fmt.pix.pixelformat;
        fk.bpl = fk.fourcc == V4L2_PIX_FMT_MJPEG ? 0u : fk.w * (fk.fourcc == V4L2_PIX_FMT_YUYV ? 2u : 1u) + PAD;
        fk.size = fk.fourcc == V4L2_PIX_FMT_MJPEG ? 2u * fk.w * fk.h : fk.bpl * fk.h; /* compressed: no rows */
        f->fmt.pix.width = fk.w;
        f->fmt.pix.pixelformat = fk.fourcc;
        f->fmt.pix.bytesperline = fk.bpl;
        f->fmt.pix.sizeimage = fk.size;
        return 0;
    }
    if (req == VIDIOC_REQBUFS) {
        struct v4l2_requestbuffers *rb = arg;
        int i;
        free_bufs();
        if (rb->count == 0 || fk.reqbufs_zero) {
            rb->count = 0;
            return 0;
        }
        rb->count = rb->count > FAKE_MAX ? FAKE_MAX : rb->count;
        for (i = 0; i < (int)rb->count; i++) {
            fk.mem[i] = calloc(1, fk.size);
        }
        fk.driver_bufs = (int)rb->count;
        return 0;
    }
    if (req == VIDIOC_QUERYBUF) {
        struct v4l2_buffer *b = arg;
        assert_true(b->index < (uint32_t)fk.driver_bufs);
        b->length = fk.size;
        b->m.offset = b->index * 4096u;
        return 0;
    }
    if (req == VIDIOC_QBUF) {
        struct v4l2_buffer *b = arg;
        assert_true(b->index < (uint32_t)fk.driver_bufs);
        assert_int_equal(fk.queued[b->index], 0);
        fk.queued[b->index] = 1;
        return 0;
    }
    if (req == VIDIOC_DQBUF) {
        struct v4l2_buffer *b = arg;
        uint32_t i, x, y;
        if (fk.dqbuf_eagain > 0) {
            fk.dqbuf_eagain--;
            errno = EAGAIN;
            return -1;
        }
        if (fk.dqbuf_eio) {
            errno = EIO;
            return -1;
        }
        for (i = 0; i < (uint32_t)fk.driver_bufs && !fk.queued[i]; i++) {
        }
        assert_true(fk.streaming && i < (uint32_t)fk.driver_bufs);
        fk.queued[i] = 0;
        memset(fk.mem[i], 0xEE, fk.size); /* padding the port must skip */
        if (fk.fourcc == V4L2_PIX_FMT_MJPEG) {
            assert_true(fk.jpeg_len <= fk.size);
            memcpy(fk.mem[i], fk.jpeg, fk.jpeg_len);
            b->index = i;
            b->bytesused = (uint32_t)fk.jpeg_len;
            b->sequence = fk.frame++;
            return 0;
        }
        for (y = 0; y < fk.h; y++) {
            for (x = 0; x < fk.w; x++) {
                uint8_t *p = fk.mem[i] + fk.bpl * y;
                if (fk.fourcc == V4L2_PIX_FMT_YUYV) {
                    p[2 * x] = pattern(x, y, fk.frame);
                    p[2 * x + 1] = (uint8_t)(x % 2 ? 100 : 150); /* V or U */
                } else {
                    p[x] = pattern(x, y, fk.frame);
                }
            }
        }
        b->index = i;
        b->bytesused = fk.size;
        b->sequence = fk.frame++;
        return 0;
    }
    if (req == VIDIOC_STREAMON || req == VIDIOC_STREAMOFF) {
        fk.streaming = req == VIDIOC_STREAMON;
        return 0;
    }
    errno = ENOTTY;
    return -1;
}

static void *f_mmap(void *addr, size_t len, int prot, int flags, int fd, off_t off)
{
    (void)addr;
    (void)prot;
    (void)flags;
    assert_int_equal(fd, 42);
    assert_true(off % 4096 == 0 && off / 4096 < fk.driver_bufs && len == fk.size);
    fk.maps++;
    return fk.mem[off / 4096];
}

static int f_munmap(void *addr, size_t len)
{
    (void)addr;
    (void)len;
    fk.maps--;
    return 0;
}

static int f_poll(struct pollfd *p, nfds_t n, int timeout)
{
    (void)timeout;
    assert_int_equal(n, 1);
    if (fk.poll_eintr > 0) {
        fk.poll_eintr--;
        errno = EINTR;
        return -1;
    }
    if (fk.poll_timeout) {
        return 0;
    }
    p->revents = POLLIN;
    return 1;
}

static const ccal_v4l2_ops fake_ops = {f_open, f_close, f_ioctl, f_mmap, f_munmap, f_poll};

static int setup(void **state)
{
    (void)state;
    free_bufs();
    memset(&fk, 0, sizeof fk);
    return 0;
}

static void assert_released(void)
{
    assert_int_equal(fk.open_fds, 0);
    assert_int_equal(fk.maps, 0);
    assert_int_equal(fk.driver_bufs, 0);
}

static void capture_run(uint32_t fourcc)
{
    static uint8_t grey[64 * 48];
    ccal_v4l2 c;
    int k;
    assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 80, 48, fourcc, 3), CCAL_OK);
    assert_int_equal(c.width, 64); /* adjusted by the driver */
    assert_int_equal(c.height, 48);
    assert_int_equal(c.nbufs, 3);
    assert_int_equal(fk.maps, 3);
    fk.poll_eintr = 1;
    fk.dqbuf_eagain = 2; /* the first frame: two EAGAIN, then data */
    for (k = 0; k < 10; k++) {
        uint32_t seq = 99, x, y, bad = 0;
        assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, &seq, 100), CCAL_OK);
        assert_int_equal(seq, (uint32_t)k);
        for (y = 0; y < 48; y++) {
            for (x = 0; x < 64; x++) {
                bad += grey[64 * y + x] != pattern(x, y, (uint32_t)k);
            }
        }
        assert_int_equal(bad, 0);
    }
    assert_status(ccal_v4l2_grab(&c, grey, 64 * 48 - 1, NULL, 100), CCAL_E_RANGE);
    ccal_v4l2_close(&c);
    assert_released();
    assert_false(fk.streaming);
    ccal_v4l2_close(&c);
}

static void test_capture_grey_and_yuyv(void **state)
{
    (void)state;
    capture_run(V4L2_PIX_FMT_GREY);
    setup(NULL);
    capture_run(V4L2_PIX_FMT_YUYV);
}

#if CCAL_V4L2_TEST_JPEG
/* the pattern of frame 0, w x h, as a JPEG of quality 100 (heap: the caller frees) */
static unsigned char *encode_(uint32_t w, uint32_t h, unsigned long *len)
{
    struct jpeg_compress_struct j;
    struct jpeg_error_mgr err;
    unsigned char *out = NULL;
    uint8_t row[64];
    uint32_t x;
    j.err = jpeg_std_error(&err);
    jpeg_create_compress(&j);
    *len = 0;
    jpeg_mem_dest(&j, &out, len);
    j.image_width = w;
    j.image_height = h;
    j.input_components = 1;
    j.in_color_space = JCS_GRAYSCALE;
    jpeg_set_defaults(&j);
    jpeg_set_quality(&j, 100, TRUE);
    jpeg_start_compress(&j, TRUE);
    while (j.next_scanline < h) {
        JSAMPROW r = row;
        for (x = 0; x < w; x++) {
            row[x] = pattern(x, j.next_scanline, 0);
        }
        (void)jpeg_write_scanlines(&j, &r, 1);
    }
    jpeg_finish_compress(&j);
    jpeg_destroy_compress(&j);
    return out;
}
#endif

/* Motion-JPEG: a frame decoded to within JPEG's rounding of the pattern
 * (quality 100: a grey level or two); a frame cut short, one of another
 * size and bytes that are no JPEG are CCAL_E_FRAME, and the next good
 * frame is read again. Without libjpeg the port refuses the format. */
static void test_capture_mjpeg(void **state)
{
    ccal_v4l2 c;
    (void)state;
    assert_int_equal(ccal_v4l2_has_mjpeg(), CCAL_V4L2_TEST_JPEG);
#if CCAL_V4L2_TEST_JPEG
    {
        static uint8_t grey[64 * 48];
        static const uint8_t junk[200] = {0xff, 0xd8, 0xff, 0x00, 1, 2, 3};
        unsigned long len, small_len;
        unsigned char *jpg = encode_(64, 48, &len), *small = encode_(32, 24, &small_len);
        uint32_t x, y, worst = 0;
        assert_non_null(jpg);
        assert_non_null(small);
        fk.jpeg = jpg;
        fk.jpeg_len = len;
        assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 80, 48, V4L2_PIX_FMT_MJPEG, 2), CCAL_OK);
        assert_int_equal(c.width, 64);
        assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 100), CCAL_OK);
        for (y = 0; y < 48; y++) {
            for (x = 0; x < 64; x++) {
                const int d = (int)grey[64 * y + x] - (int)pattern(x, y, 0);
                worst = (uint32_t)(d < 0 ? -d : d) > worst ? (uint32_t)(d < 0 ? -d : d) : worst;
            }
        }
        print_message("mjpeg: %lu bytes, worst grey error %u\n", len, worst);
        assert_true(worst <= 2);
        fk.jpeg_len = len / 2; /* cut short */
        assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 100), CCAL_E_FRAME);
        fk.jpeg = small;
        fk.jpeg_len = small_len;
        assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 100), CCAL_E_FRAME);
        fk.jpeg = junk;
        fk.jpeg_len = sizeof junk;
        assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 100), CCAL_E_FRAME);
        fk.jpeg = jpg;
        fk.jpeg_len = len;
        assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 100), CCAL_OK);
        ccal_v4l2_close(&c);
        assert_released();
        free(jpg);
        free(small);
    }
#else
    assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 64, 48, V4L2_PIX_FMT_MJPEG, 2), CCAL_E_INVALID);
    assert_released();
#endif
}

static void open_fails(const char *call, int err)
{
    ccal_v4l2 c;
    assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 64, 48, V4L2_PIX_FMT_GREY, 2), CCAL_E_IO);
    assert_string_equal(c.failed, call);
    assert_int_equal(c.err, err);
    assert_released();
    ccal_v4l2_close(&c);
}

static void test_open_failures(void **state)
{
    (void)state;
    fk.open_errno = ENOENT;
    open_fails("open", ENOENT);
    setup(NULL);
    fk.no_streaming = 1;
    open_fails("VIDIOC_QUERYCAP", ENOTSUP);
    setup(NULL);
    fk.sfmt_errno = EBUSY;
    open_fails("VIDIOC_S_FMT", EBUSY);
    setup(NULL);
    fk.sfmt_other = 1;
    open_fails("VIDIOC_S_FMT", EINVAL);
    setup(NULL);
    fk.reqbufs_zero = 1;
    open_fails("VIDIOC_REQBUFS", ENOMEM);
    {
        ccal_v4l2 c;
        assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 64, 48, V4L2_PIX_FMT_RGB24, 2), CCAL_E_INVALID);
        assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 64, 48, V4L2_PIX_FMT_GREY, 0), CCAL_E_INVALID);
        assert_status(ccal_v4l2_open(&c, &fake_ops, NULL, 64, 48, V4L2_PIX_FMT_GREY, 2), CCAL_E_INVALID);
        assert_status(ccal_v4l2_open(NULL, &fake_ops, "/dev/video0", 64, 48, V4L2_PIX_FMT_GREY, 2), CCAL_E_INVALID);
        assert_released();
    }
}

static void test_grab_failures(void **state)
{
    static uint8_t grey[64 * 48];
    ccal_v4l2 c;
    (void)state;
    assert_status(ccal_v4l2_open(&c, &fake_ops, "/dev/video0", 64, 48, V4L2_PIX_FMT_GREY, 2), CCAL_OK);
    fk.poll_timeout = 1;
    assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 10), CCAL_E_TIMEOUT);
    fk.poll_timeout = 0;
    fk.dqbuf_eagain = 1000000; /* EAGAIN for ever: the timeout still holds */
    assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 20), CCAL_E_TIMEOUT);
    fk.dqbuf_eagain = 0;
    fk.dqbuf_eio = 1;
    assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 20), CCAL_E_IO);
    assert_string_equal(c.failed, "VIDIOC_DQBUF");
    assert_int_equal(c.err, EIO);
    ccal_v4l2_close(&c);
    assert_released();
    assert_status(ccal_v4l2_grab(&c, grey, sizeof grey, NULL, 20), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_capture_grey_and_yuyv, setup),
        cmocka_unit_test_setup(test_capture_mjpeg, setup),
        cmocka_unit_test_setup(test_open_failures, setup),
        cmocka_unit_test_setup(test_grab_failures, setup),
    };
    int r = cmocka_run_group_tests_name("v4l2", tests, NULL, NULL);
    free_bufs();
    return r;
}
