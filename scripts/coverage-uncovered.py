#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Lists every branch outcome of src/ that the suites do not take, each with
the reason it is left (a rule on the line's source text), from gcovr's JSON.

Usage: coverage-uncovered.py COVERAGE.json OUT.txt

The reasons are classes of defensive code, each argued once here:
  propagate   CCAL_TRY_ of a callee whose inputs the caller has already
              validated; the callee's failure branch cannot be taken (also
              the chessboard's order of a window already found full;
              a rotation of a finite small vector, a camera already prepared
              once given a finite pose, the points of a fit projected again).
  validate    one operand of a validation chain (CCAL_CHECK_, *_ok_): the
              chain's failure is tested (test_arguments.c, test_catalogue.c),
              gcov counts each && / || operand's outcome separately.
  optional    an optional output pointer, tested NULL and non-NULL elsewhere,
              whose one combination at this line no test needs.
  overflow    a non-finite / out-of-range guard on a result computed from
              inputs already checked finite: reached only by magnitudes the
              catalogue of extremes does not produce at this point. Also a
              calibration's trial step outside the model (f <= 0, a folding
              lens) and a chessboard's colour sample outside the frame.
  singular    a zero / non-positive pivot, norm or determinant guard behind an
              earlier rank or conditioning test that already returns (P3P's
              triangle frames and poses behind its collinearity test, a
              vanishing leading coefficient of its quartic, the pose
              covariance after a refinement that passed its rank test; the
              centre start's 2 x 2 system and the corner refinement's, where
              a candidate has the gradients of a saddle; the projection's
              depth test in the inline copies a triangulation reaches only
              with points its own tests placed in front).
  cap         an iteration cap or sweep limit that no test problem reaches
              (the iterations converge first; a search that finds its item
              before the bound, as the closed-track orientation does once the
              degenerate case has returned); the cap itself is tested where
              the routine reports its iterations. Also the rounding-limit
              exit of a bracketed root, the generator's cap of 16 draws
              (a draw is rejected with probability below n / 2^32, so 16
              in a row never are) and the fifth P3P candidate when four
              solutions are already kept; the chessboard's lattice bound
              along the second axis (test_chessboard's hand-placed lattice
              meets it along the first; a board of the size asked for lies
              inside it), its 32 seeds and the strength bar (a tenth
              of the strongest: it never removes every candidate), and its
              refinement's 20 steps (it converges in 2-5).
  arm         one arm of a conditional expression or of a specialisation
              switch (a fast path chosen by the parameter set) that the
              suites reach through the other arm only; RANSAC's re-check
              that a re-classification left 4 inliers (the rounds' own
              m >= 4 test stops first in every test scene); the seed
              tests a chessboard's candidates pass or fail together on the
              test frames; a calibration's damped rejected step that
              promises no gain (the rounding test decides it).
A line no rule explains is listed as UNEXPLAINED and the script exits 1.
"""
import json
import re
import sys

RULES = [
    ("propagate", re.compile(r"CCAL_TRY_\(|build_\(ws, &cost, pb\) != CCAL_OK|ccal_rodrigues\(Rv, NULL, r\)|"
                             r"p00 < 0 \|\||window_\(ws, &i0|"
                             r"ccal_camera_prepare\(&ws->prep, e\)|"
                             r"ccal_camera_project_prepared\(prep, X \+ 3 \* i, p, NULL, NULL, NULL\) == CCAL_OK|"
                             r"ccal_corner_edge_direction\(d\[r\]|ccal_corner_reproject\(ws->calc")),
    ("validate", re.compile(r"CCAL_CHECK_\(|_ok_\(|^return .*(!= NULL|== NULL).*&&|^\(?[a-z_>.\-]+ == NULL \|\||"
                            r"^[a-z_>.\-]+ (<|>=) .*\|\||isfinite\(pb->")),
    ("optional", re.compile(r"^if \(\w+ (!=|==) NULL\)|\? *\w+ *: *NULL|N \? ")),
    ("overflow", re.compile(r"isfinite|finite_n_|REAL_MAX_|cam_ok_|2147483648|!d->in_frame|p == NULL|"
                            r"ccal_camera_prepare\(&ws->prep, c\) != CCAL_OK|eval_\(ws, &ct, ctr|"
                            r"!\(u >= CCAL_R\(1\)\)|g1 >= 0 && g2 >= 0|"
                            r"ccal_chi2_sf\(|ccal_camera_prepare\(&ws->prep, cur\)")),
    ("cap", re.compile(r"max_iter|sweep|it < 100|dof <= 0|2 \* n <= nf|nout >= max_blobs|CCAL_DETECT_MAX_BLOBS|"
                       r"dcount\[j\] < 255|I > 4096|I < 2|used == 0|!found|n_tilt|lambda > CCAL_R\(1e12\)|"
                       r"CCAL_LENS_R_MAX|i > 0; i--|it < 200|GAMMA_CAP_|r < lim|xn == lo|count < CCAL_P3P_MAX|"
                       r"ti < -lim|tries < 32|while \(ws->n > 0 && ws->cand|for \(it = 0; it < 20; it\+\+\)|"
                       r"dbl <= 4|CCAL_CORNERIMG_MAX_LINES|m < CCAL_CORNERIMG_RAY_SAMPLE|"
                       # cornerimg's sweep: the point at hand against the level raised
                       # when the point buffer filled (a frame's own count of points)
                       r"^if \(m < \*t\) \{")),
    ("singular", re.compile(r"== CCAL_R\(0\)|> CCAL_R\(0\)\)|>= CCAL_R\(0\)\)|chol|inv3_|reduce_|factor_|"
                            r"det > k \* CCAL_EPS_ \* \(a \* c\)|!ccal_solve_sym2_\(|"
                            r"PARALLEL_TOL_|sym2_principal_|!= CCAL_R\(0\)|lo == hi|rcond|rank_tol_|^if \(ok\)|"
                            r"solve_damped_\(ws, nf, CCAL_R\(0\)\)|frame_\(|pose_of_depths_\(|A\[deg\]|"
                            r"ccal_refine_covariance\(ws->cov|CCAL_MASK_POSE, CCAL_COV_GIVEN\) != CCAL_OK|"
                            r"ccal_lstsq_\(A, 6, 4|abs_orient_\(|ccal_fabs_\(c->t\[2\]\)\)\)\)|"
                            # cornerimg: fewer than two points, or a line's points lost in
                            # a refit; two of three lines parallel
                            r"^if \(m < 2\)|MIN_LINE_\)|det > CCAL_R\(1e-3\)|!meet_\(")),
    ("arm", re.compile(r"\?|^\} else if|^if \(nf == |accum_|method == |with_lens|J0 == NULL|solved|step_\(|"
                       r"grad_scaled_|floor_cost|differs|accepted|nmatch|naccepted|\bst\b|best|lhs|"
                       r"c > CCAL_R\(1\)|g0 <=|p > q|ccal_lens_distort\(|r_valid|e0 \|\||min_area|b\[0\]|"
                       r"!cnt.feasible|behind|bestc|ok = ok|p->status == CCAL_OK|-C / R|rv >|s != CCAL_OK|"
                       r"k != 0|x3\[2\]|fx > CCAL_R|ccal_camera_prepare_|ccal_camera_jac_|off <=|L\[n|U\[n|LD\[n|"
                       r"mask >>|sy / sx|dY == |if \(n > |lim\)\)|nt >= lo|local_rot|CCAL_E_DIVERGED;|"
                       r"pred <= ftol \* cost && lambda|cr \* cr > CCAL_R\(0.25\)|l0 < CCAL_R\(9\) \* l1|"
                       r"^if \(m < 4\) \{")),
]


def main():
    data = json.load(open(sys.argv[1]))
    out = []
    counts = {}
    unexplained = 0
    for f in data["files"]:
        src = open(f["file"]).read().split("\n")
        for line in f["lines"]:
            miss = sum(1 for b in line.get("branches", []) if b["count"] == 0)
            if miss == 0:
                continue
            text = src[line["line_number"] - 1].strip()
            why = next((name for name, rx in RULES if rx.search(text)), None)
            if why is None:
                why = "UNEXPLAINED"
                unexplained += 1
            counts[why] = counts.get(why, 0) + miss
            out.append("%s:%d: %d untaken, %s: %s" % (f["file"], line["line_number"], miss, why, text[:100]))
    with open(sys.argv[2], "w") as fh:
        fh.write("\n".join(out) + "\n")
    total = sum(counts.values())
    print("uncovered branch outcomes: %d (%s); listed in %s" %
          (total, ", ".join("%s %d" % kv for kv in sorted(counts.items(), key=lambda kv: -kv[1])), sys.argv[2]))
    if unexplained:
        for o in out:
            if "UNEXPLAINED" in o:
                print(o)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
