#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""End to end: frames of a known scene rendered here (discs at the projected
marks, soft edges, noise sigma 2 grey levels, fixed seed) -> ccal-capture
(file input) -> wire bytes -> a pseudo-terminal -> ccal-serial (opening the
pty slave with its own raw termios set-up) -> one pose per frame, compared
with the truth: rotation within 5e-4 rad and translation within 0.5 mm per
component, RMS residual below 0.05 px (about 5 times what a run shows). Also ccal-capture --svg, --save
(PGM and PNG written back pixel for pixel) and usage errors of both tools.
Usage: test-capture-serial.py CCAL_CAPTURE CCAL_SERIAL (CCAL_TOOL_WRAPPER
may name an emulator, e.g. qemu-arm)."""
import json, math, os, random, shlex, subprocess, sys, tempfile, termios, time
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import discs
from pinhole import rodrigues

capture, serial = sys.argv[1], sys.argv[2]
wrap = shlex.split(os.environ.get("CCAL_TOOL_WRAPPER", ""))
W, H, F, CU, CV = 480, 360, 600.0, 240.0, 180.0
NF = 10

def truth(i):
    return [0.05 + 0.002 * i, -0.10 + 0.003 * i, 0.02], [0.05 + 0.004 * i, -0.03, 1.5 - 0.005 * i]

marks = [(-0.3 + 0.2 * (k % 4), -0.2 + 0.2 * ((k // 4) % 3), 0.25 if k % 2 else 0.0) for k in range(12)]

def project(r, t, X):
    R = rodrigues(r)
    x = [sum(R[i][j] * X[j] for j in range(3)) + t[i] for i in range(3)]
    return CU + F * x[0] / x[2], CV + F * x[1] / x[2]

def render_pgm(path, centres, rng):
    with open(path, "wb") as f:
        f.write(b"P5\n# rendered by test-capture-serial.py\n%d %d\n255\n" % (W, H)
                + discs.render(W, H, centres, radius=5.0, bg=30.0, amp=190.0, sigma=2.0, rng=rng))

def run(args, **kw):
    return subprocess.run(wrap + args, capture_output=True, **kw)

fails = []
def check(cond, what):
    if not cond:
        fails.append(what)
        print("FAIL:", what)

tmp = tempfile.mkdtemp()
import atexit, shutil
atexit.register(shutil.rmtree, tmp, True)  # the frames and logs go, whatever happens
rng = random.Random(5)

def render_frames(proj, prefix):
    """NF frames of the moving scene through the projection proj."""
    paths = []
    for i in range(NF):
        r, t = truth(i)
        p = os.path.join(tmp, "%s%02d.pgm" % (prefix, i))
        render_pgm(p, [proj(r, t, X) for X in marks], rng)
        paths.append(p)
    return paths

frames = render_frames(project, "f")
r0, t0 = truth(0)
with open(os.path.join(tmp, "scene.txt"), "w") as f:
    # the starting camera: the last calibration, ~0.6 degrees and 2 cm off
    f.write("# marks (m) and the starting camera\ncamera %g %g %g 1 %.6f %.6f %.6f %.6f %.6f %.6f\n"
            % (CU, CV, F, r0[0], r0[1] + 0.01, r0[2], t0[0] + 0.02, t0[1], t0[2]))
    for k, X in enumerate(marks):
        f.write("mark %d %g %g %g\n" % (k, X[0], X[1], X[2]))

cap = run([capture, "--svg", os.path.join(tmp, "last.svg")] + frames)
check(cap.returncode == 0, "ccal-capture exit status %d: %s" % (cap.returncode, cap.stderr.decode()))
wire = cap.stdout
check(b"12 marks" in cap.stderr, "ccal-capture found 12 marks per frame: " + cap.stderr.decode())
check(os.path.getsize(os.path.join(tmp, "last.svg")) > 1000, "--svg written")
# --save writes every frame back, PGM or PNG by the name, pixel for pixel
def pgm_pixels(path):
    data = open(path, "rb").read()
    head = [t for t in data.split(b"\n", 4)[:4] if not t.startswith(b"#")]
    w, h = (int(v) for v in head[1].split())
    return w, h, data[-w * h:]
for ext in ("pgm", "png"):
    pattern = os.path.join(tmp, "saved%03d." + ext)
    sv = run([capture, "--save", pattern, "-o", os.devnull] + frames[:3])
    ok = sv.returncode == 0 and all(os.path.exists(pattern % i) for i in range(3))
    if ok and ext == "pgm":
        ok = all(pgm_pixels(pattern % i)[2] == pgm_pixels(frames[i])[2] for i in range(3))
    if ok and ext == "png":
        import peer
        cv2, np = peer.require("cv2", "numpy")  # OpenCV decodes the PNGs (Debian's python3-opencv)
        ok = all(cv2.imread(pattern % i, cv2.IMREAD_UNCHANGED).tobytes() == pgm_pixels(frames[i])[2]
                 for i in range(3))
    check(ok, "--save %s: every frame written back exactly (exit %d %s)" % (ext, sv.returncode, sv.stderr[-200:]))
for bad in ("frame.png", "frame%s.png", "frame%d%d.png"):
    sv = run([capture, "--save", os.path.join(tmp, bad), "-o", os.devnull, frames[0]])
    check(sv.returncode == 2 and b"wants one %d" in sv.stderr, "--save %s refused (exit %d)" % (bad, sv.returncode))

master, slave = os.openpty()
name = os.ttyname(slave)
proc = subprocess.Popen(wrap + [serial, "--scene", os.path.join(tmp, "scene.txt"), "--json",
                                "--frames", str(NF), "--timeout-ms", "20000", name],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
# wait until ccal-serial has put the line into raw mode (shared by both fds)
deadline = time.time() + 20
while time.time() < deadline and termios.tcgetattr(slave)[3] & termios.ICANON:
    time.sleep(0.01)
check(not termios.tcgetattr(slave)[3] & termios.ICANON, "ccal-serial set raw mode")
sent = 0
while sent < len(wire):  # a pty may take less than all of it at once
    sent += os.write(master, wire[sent:])
out, err = proc.communicate(timeout=120)
os.close(master)
os.close(slave)
check(proc.returncode == 0, "ccal-serial exit status %d: %s" % (proc.returncode, err.decode()))
lines = [json.loads(l) for l in out.decode().splitlines() if l.strip()]
check(len(lines) == NF, "%d pose lines" % len(lines))
worst_r = worst_t = worst_rms = 0.0
for d in lines:
    r, t = truth(d["seq"])
    check(d["status"] == "ok" and d["matched"] == 12, "frame %d: %s, %d matched" % (d["seq"], d["status"], d["matched"]))
    worst_r = max([worst_r] + [abs(a - b) for a, b in zip(d["r"], r)])
    worst_t = max([worst_t] + [abs(a - b) for a, b in zip(d["t"], t)])
    worst_rms = max(worst_rms, d["rms_px"])
print("end to end: %d frames, worst |dr| %.2e rad, |dt| %.2f mm, rms %.3f px; %s"
      % (len(lines), worst_r, worst_t * 1e3, worst_rms, err.decode().strip()))
check(worst_r < 5e-4 and worst_t < 5e-4 and worst_rms < 0.05, "poses within tolerance")
check("0 CRC errors" in err.decode() and "0 lost" in err.decode(), "decoder counters clean")

# the same bytes from a file give the same poses
wf = os.path.join(tmp, "wire.bin")
with open(wf, "wb") as f:
    f.write(wire)
again = run([serial, "--scene", os.path.join(tmp, "scene.txt"), "--json", wf])
check(again.returncode == 0 and [json.loads(l) for l in again.stdout.decode().splitlines()] == lines,
      "file input gives the same poses")
# a camera with a lens (radtan, a cheap wide lens): frames rendered through
# it; ccal-serial --camera with the calibrated camera file recovers the poses
# as well as the pinhole run above, and the same frames without the file
# (the pinhole scene camera) leave residuals of pixels
K1, K2, P1, P2 = -0.30, 0.10, 0.001, -0.0008

def project_lens(r, t, X):
    R = rodrigues(r)
    x = [sum(R[i][j] * X[j] for j in range(3)) + t[i] for i in range(3)]
    a, b = x[0] / x[2], x[1] / x[2]
    r2 = a * a + b * b
    q = 1 + K1 * r2 + K2 * r2 * r2
    ad = a * q + 2 * P1 * a * b + P2 * (r2 + 2 * a * a)
    bd = b * q + P1 * (r2 + 2 * b * b) + 2 * P2 * a * b
    return CU + F * ad, CV + F * bd

lframes = render_frames(project_lens, "l")
lwire = run([capture] + lframes)
check(lwire.returncode == 0, "ccal-capture of the lens frames: %s" % lwire.stderr.decode())
lwf = os.path.join(tmp, "lens.bin")
with open(lwf, "wb") as f:
    f.write(lwire.stdout)
cam = os.path.join(tmp, "cam.yaml")
with open(cam, "w") as f:
    f.write("%%YAML:1.0\n---\nimage_width: %d\nimage_height: %d\n" % (W, H))
    f.write("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
            "   data: [ %r, 0., %r, 0., %r, %r, 0., 0., 1. ]\n" % (F, CU, F, CV))
    f.write("distortion_model: plumb_bob\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n"
            "   dt: d\n   data: [ %r, %r, %r, %r, 0. ]\n" % (K1, K2, P1, P2))
probe = run([serial, "--scene", os.path.join(tmp, "scene.txt"), "--camera", cam, "--json", lwf])
if b"no YAML reader" in probe.stderr:
    print("lens run skipped: this cross build has no libyaml for the target")
else:
    check(probe.returncode == 0, "ccal-serial --camera exit status %d: %s" % (probe.returncode, probe.stderr.decode()))
    ll = [json.loads(l) for l in probe.stdout.decode().splitlines() if l.strip()]
    wr = wt = wrms = 0.0
    for d in ll:
        r, t = truth(d["seq"])
        check(d["status"] == "ok", "lens frame %d: %s" % (d["seq"], d["status"]))
        wr = max([wr] + [abs(a - b) for a, b in zip(d["r"], r)])
        wt = max([wt] + [abs(a - b) for a, b in zip(d["t"], t)])
        wrms = max(wrms, d["rms_px"])
    pin = run([serial, "--scene", os.path.join(tmp, "scene.txt"), "--json", lwf])
    prms = max([json.loads(l)["rms_px"] for l in pin.stdout.decode().splitlines() if l.strip()] or [float("inf")])
    print("lens frames: with --camera %d poses, worst |dr| %.2e rad, |dt| %.2f mm, rms %.3f px; "
          "the pinhole's worst rms %.2f px" % (len(ll), wr, wt * 1e3, wrms, prms))
    check(len(ll) == NF and wr < 5e-4 and wt < 5e-4 and wrms < 0.05, "lens poses within tolerance")
    check(prms > 10 * wrms, "without the lens the residuals are much larger")
# usage errors
for args in ([capture], [capture, "--bogus", frames[0]], [serial, wf], [serial, "--scene", "/nonexistent", wf],
             [capture, os.path.join(tmp, "scene.txt")]):
    rc = run(args).returncode
    check(rc == 2, "%s: exit status %d, want 2" % (" ".join(os.path.basename(a) for a in args), rc))
for tool in (capture, serial):
    h = run([tool, "--help"])
    check(h.returncode == 0 and b"usage:" in h.stdout, os.path.basename(tool) + " --help")
sys.exit(1 if fails else 0)
