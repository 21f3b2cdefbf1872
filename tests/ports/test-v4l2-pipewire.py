#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The unmodified v4l2 port against an independent V4L2 implementation:
PipeWire's V4L2 emulation (pw-v4l2, an LD_PRELOAD library) serving frames
that GStreamer plays from a file rendered here (12 discs of known sub-pixel
centres, soft edges, no noise). ccal-capture --device /dev/video0 captures
through real system calls, in GREY, in YUYV (converted by GStreamer) and
in Motion-JPEG (encoded by GStreamer's jpegenc, decoded by the port with
libjpeg), and every sent centroid must lie within 0.05 px of a rendered
centre; the frames saved by --save are the rendered ones (MJPEG: within
JPEG's rounding).
There is no kernel video device here; this is the only real-driver test.
Run inside a D-Bus session: dbus-run-session -- test-v4l2-pipewire.py CCAL_CAPTURE"""
import math, os, shutil, signal, struct, subprocess, sys, tempfile, time
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import discs

capture = sys.argv[1]
W, H, NREP = 320, 240, 600   # 600 identical frames = 20 s at 30 fps: far more than the 5 needed
centres = [(30.3 + 50 * (k % 6) + 0.17 * k, 60.6 + 110 * (k // 6) + 0.09 * k) for k in range(12)]

def cobs_frames(data):
    out = []
    for seg in data.split(b"\x00"):
        if not seg:
            continue
        raw, i = bytearray(), 0
        while i < len(seg):
            code = seg[i]
            raw += seg[i + 1:i + code]
            i += code
            if code < 0xFF and i < len(seg):
                raw.append(0)
        out.append(bytes(raw))
    return out

def parse(raw):
    n = raw[8]
    recs = [struct.unpack_from("<HiiB", raw, 9 + 11 * k) for k in range(n)]
    return [(u / 1024.0, v / 1024.0) for (_, u, v, _) in recs]

tmp = tempfile.mkdtemp()
env = dict(os.environ, XDG_RUNTIME_DIR=tmp)
procs = []
def start(args, log):
    p = subprocess.Popen(args, env=env, stdout=open(os.path.join(tmp, log), "w"), stderr=subprocess.STDOUT,
                         start_new_session=True)
    procs.append(p)
    return p

def wait_for(pred, secs):
    t = time.time() + secs
    while time.time() < t:
        if pred():
            return True
        time.sleep(0.1)
    return False

def node_up():
    r = subprocess.run(["pw-cli", "ls", "Node"], env=env, capture_output=True, text=True)
    return "ccal-frames" in r.stdout

fails = []
try:
    frame = discs.render(W, H, centres)
    with open(os.path.join(tmp, "frames.gray"), "wb") as f:
        for _ in range(NREP):
            f.write(frame)
    start(["pipewire"], "pipewire.log")
    if not wait_for(lambda: subprocess.run(["pw-cli", "info", "0"], env=env, capture_output=True).returncode == 0, 10):
        raise SystemExit("pipewire did not start: " + open(os.path.join(tmp, "pipewire.log")).read())
    start(["wireplumber"], "wireplumber.log")
    # event, not a fixed sleep: the session manager has connected (its client
    # is "WirePlumber") and published the default metadata
    def wp_up():
        clients = subprocess.run(["pw-cli", "ls", "Client"], env=env, capture_output=True, text=True).stdout
        meta = subprocess.run(["pw-cli", "ls", "Metadata"], env=env, capture_output=True, text=True).stdout
        return "wireplumber" in clients.lower() and 'metadata.name = "default"' in meta
    if not wait_for(wp_up, 20):
        raise SystemExit("wireplumber did not connect: " + open(os.path.join(tmp, "wireplumber.log")).read())
    for fmt, caps in (("GREY", None), ("YUYV", "YUY2"), ("MJPEG", "jpeg")):
        chain = ["gst-launch-1.0", "-q", "filesrc", "location=" + os.path.join(tmp, "frames.gray"), "!",
                 "rawvideoparse", "format=gray8", "width=%d" % W, "height=%d" % H, "framerate=30/1", "!"]
        if caps == "jpeg":  # Motion-JPEG, as a webcam sends it (GStreamer's jpegenc, plugins-good)
            chain += ["videoconvert", "!", "video/x-raw,format=I420", "!", "jpegenc", "quality=100", "!",
                      "image/jpeg", "!"]
        elif caps:
            chain += ["videoconvert", "!", "video/x-raw,format=" + caps, "!"]
        chain += ["pipewiresink", "mode=provide",
                  "stream-properties=props,media.class=Video/Source,node.name=ccal-frames,node.description=ccal-frames"]
        gst = start(chain, "gst-%s.log" % fmt)
        if not wait_for(node_up, 10):
            fails.append("%s: the GStreamer node did not appear" % fmt)
            continue
        saved = os.path.join(tmp, fmt + "%d.pgm")
        args = ["pw-v4l2", capture, "--device", "/dev/video0", "--count", "5", "--size", "%dx%d" % (W, H),
                "--save", saved]
        if fmt == "YUYV":
            args.append("--yuyv")
        if fmt == "MJPEG":
            args.append("--mjpeg")
        r = subprocess.run(args, env=env, capture_output=True, timeout=60)
        frames = [parse(raw) for raw in cobs_frames(r.stdout)]
        worst = 0.0
        for fr in frames:
            for (u, v) in fr:
                worst = max(worst, min(math.hypot(u - cx, v - cy) for (cx, cy) in centres))
        print("%s: exit %d, %d frames, marks %s, worst centroid error %.4f px; %s"
              % (fmt, r.returncode, len(frames), [len(f) for f in frames], worst,
                 r.stderr.decode().splitlines()[0] if r.stderr else ""))
        if r.returncode != 0 or len(frames) != 5 or any(len(f) != 12 for f in frames) or worst > 0.05:
            fails.append("%s capture: %s" % (fmt, r.stderr.decode()))
        # --save: the grey frame the marks came from (GREY and YUYV's luma are
        # the rendered bytes exactly; MJPEG within JPEG's rounding)
        if r.returncode == 0:
            got = open(saved % 4, "rb").read()[-W * H:]
            err = max(abs(a - b) for a, b in zip(got, frame))
            print("%s: the saved frame differs from the rendered one by at most %d grey levels" % (fmt, err))
            # MJPEG: GStreamer's grey -> I420 conversion, then JPEG's
            # rounding: seen 6 levels
            if len(got) != W * H or err > (12 if fmt == "MJPEG" else 0):
                fails.append("%s: the saved frame is not the captured one (%d levels off)" % (fmt, err))
        os.killpg(gst.pid, signal.SIGTERM)
        gst.wait(timeout=10)
        wait_for(lambda: not node_up(), 5)
finally:
    for p in reversed(procs):
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
    shutil.rmtree(tmp, ignore_errors=True)
for f in fails:
    print("FAIL:", f)
sys.exit(1 if fails else 0)
