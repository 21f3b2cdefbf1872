/* SPDX-License-Identifier: MIT */
/* ccal-plan: error budget of a two-plane calibration (Nomura 2005) before it
 * is made: sigma of F, C, P and of the visual-line direction, from the
 * paper's closed forms and from the full covariance of the simulated set-up,
 * and the depth ratio that minimises sigma_F. Host tool (stdio). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/ccal.h"
#include "args.h"
#include "out.h"
#include "plot.h"

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-plan [--json] [--svg FILE] --focal-mm F --pixel-mm S --width-px N\n"
        "                 (--grid I | --res R) --depth-ratio M|optimal --sigma-px s\n"
        "\n"
        "Predicts the calibration error of the two-plane method (Nomura 2005): an\n"
        "I x I grid of marks is photographed filling the image (near plane), then\n"
        "moved straight back (far plane) by the depth ratio M = far/near distance;\n"
        "Cu, Cv, F, P and the pose are estimated together (eq 7-8).\n"
        "\n"
        "  --focal-mm F     lens focal length (mm)\n"
        "  --pixel-mm S     pixel width (mm)\n"
        "  --width-px N     image width (pixels); normalised units divide by N/2, so\n"
        "                   F = (F_mm / S) / (N / 2) (F = 1 is a 90 degree field of view)\n"
        "  --grid I         marks per row and column of your target: it fills the near\n"
        "                   image, so the far plane's spacing is Res = 2/(M (I - 1)), and\n"
        "                   'optimal' is the best M for this target\n"
        "  --depth-ratio M  far/near distance (> 1), or 'optimal'\n"
        "  --sigma-px s     standard deviation of a mark's image position (pixels)\n"
        "  --res R          instead of --grid, the paper's question: the far plane's mark\n"
        "                   spacing in the image (normalised) is fixed (the smallest the\n"
        "                   detector resolves), the grid size follows eq (19),\n"
        "                   I = round(1 + 2/(M Res)), and 'optimal' only counts set-ups\n"
        "                   whose near grid stays inside the image (the rounding can push\n"
        "                   it out: then a warning, and 'inside_image' false)\n"
        "  --json           print one JSON object\n"
        "  --svg FILE       plot sigma_F and sigma_RZ (CPP) against M, as Figs. 6-7\n"
        "  --help           this text\n"
        "\n"
        "Results are in the paper's normalised units (image / (N/2), lengths / grid\n"
        "spacing): sigma_F, sigma_C (Cu; Cv is the same), sigma_P, and sigma_RZ, the\n"
        "error of the visual-line gradient R/Z at an image corner relative to the\n"
        "calibrated (CPP) or true (TPP) principal point. 'closed_form' is eq (27) and\n"
        "(31), 'covariance' the full 10-parameter eq (8) of the simulated set-up.\n"
        "Example (§5.3): ccal-plan --focal-mm 16 --pixel-mm 0.013 --width-px 512 \\\n"
        "                  --grid 10 --depth-ratio 1.6 --sigma-px 1\n"
        "Exit status: 0 ok, 1 the set-up cannot be evaluated, 2 bad usage.\n");
}

static int num(const char *opt, const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (*s == '\0' || *end != '\0' || errno != 0 || !isfinite(*out)) {
        (void)fprintf(stderr, "ccal-plan: %s: '%s' is not a number\n", opt, s);
        return -1;
    }
    return 0;
}

typedef struct eval {
    int I, npts;
    double Res, extent; /* far-plane spacing used; near grid's image half-width (<= 1: inside) */
    double sF, sC, sP, rz_cpp, rz_tpp;
} eval;

static ccal_refine_ws WS;

/* grid >= 2: the user's target, filling the near image (Res = 2/(M (I-1)));
 * grid 0: the paper's fixed Res, I from eq (19) */
static int evaluate(eval *e, double F, double M, double Res, int grid, double s2u)
{
    ccal_twoplane s;
    ccal_real cov[100], G[8], S[4], tr, ext;
    if (grid >= 2) {
        Res = 2.0 / (M * (grid - 1));
    }
    if (ccal_twoplane_make(&s, (ccal_real)F, (ccal_real)M, (ccal_real)Res, grid) != CCAL_OK ||
        ccal_twoplane_covariance(cov, &WS, &s, (ccal_real)s2u) != CCAL_OK ||
        ccal_twoplane_near_extent(&ext, &s) != CCAL_OK) {
        return -1;
    }
    e->I = s.I;
    e->Res = Res;
    e->extent = (double)ext;
    e->npts = ccal_twoplane_count(&s);
    e->sF = sqrt((double)cov[22]);
    e->sC = sqrt((double)cov[0]);
    e->sP = sqrt((double)cov[33]);
    /* the top-left corner U = V = 0: (U - Cu)^2 = (V - Cv)^2 = 1 (§4.2.2) */
    ccal_visual_line_G(G, s.Cu, s.Cv, s.F, s.P, 0, 0, CCAL_VL_CPP);
    ccal_visual_line_cov(S, &tr, G, cov, 10);
    e->rz_cpp = sqrt((double)tr);
    ccal_visual_line_G(G, s.Cu, s.Cv, s.F, s.P, 0, 0, CCAL_VL_TPP);
    ccal_visual_line_cov(S, &tr, G, cov, 10);
    e->rz_tpp = sqrt((double)tr);
    return 0;
}

/* One figure: a (and b, may be NULL) against M, axes with their units, a
 * legend. */
static void svg_plot(FILE *f, double x0, const char *title, const char *ylabel, const double *M,
                     const double *a, const double *b, int n, const char *la, const char *lb)
{
    double lo[2] = {M[0], 0}, hi[2] = {M[n - 1], 0};
    plot_panel p;
    int k, c;
    for (k = 0; k < n; k++) {
        if (isfinite(a[k])) {
            hi[1] = fmax(hi[1], a[k]);
        }
        if (b != NULL && isfinite(b[k])) {
            hi[1] = fmax(hi[1], b[k]);
        }
    }
    plot_fit(&p, x0 + 80, 40, 400, 300, lo, hi, 0, 0);
    plot_text(f, p.bx, 28, 14, "start", "title", title);
    plot_axes(f, &p, "depth ratio M (far / near distance)", ylabel);
    for (c = 0; c < (b ? 2 : 1); c++) {
        const double *v = c ? b : a;
        (void)fprintf(f, "<polyline class='mark' fill='none' stroke='%s' stroke-width='1.5' points='",
                      c ? "#d22" : "#1f5fbf");
        for (k = 0; k < n; k++) {
            if (isfinite(v[k])) {
                (void)fprintf(f, "%.1f,%.1f ", plot_px(&p, M[k]), plot_py(&p, v[k]));
            }
        }
        (void)fprintf(f, "'/>\n");
    }
    {
        const plot_key keys[2] = {{"line", "#1f5fbf", la}, {"line", "#d22", lb}};
        plot_legend(f, p.bx + p.bw - 150, p.by + 16, keys, b ? 2 : 1);
    }
}

static int run(int argc, char **argv)
{
    double fmm = NAN, pix = NAN, width = NAN, grid = NAN, M = NAN, sig = NAN, Res = NAN;
    int optimal = 0, json = 0, i;
    const char *svg = NULL;
    double F, s2u, Mopt27, Mcov = NAN, sF27, sRZ31;
    int I, inside;
    eval e;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        double *dst = NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--json") == 0) {
            json = 1;
            continue;
        } else if (strcmp(a, "--svg") == 0 && i + 1 < argc) {
            svg = argv[++i];
            continue;
        } else if (strcmp(a, "--depth-ratio") == 0 && i + 1 < argc && strcmp(argv[i + 1], "optimal") == 0) {
            optimal = 1;
            i++;
            continue;
        } else if (strcmp(a, "--focal-mm") == 0) {
            dst = &fmm;
        } else if (strcmp(a, "--pixel-mm") == 0) {
            dst = &pix;
        } else if (strcmp(a, "--width-px") == 0) {
            dst = &width;
        } else if (strcmp(a, "--grid") == 0) {
            dst = &grid;
        } else if (strcmp(a, "--depth-ratio") == 0) {
            dst = &M;
        } else if (strcmp(a, "--sigma-px") == 0) {
            dst = &sig;
        } else if (strcmp(a, "--res") == 0) {
            dst = &Res;
        }
        if (dst == NULL || i + 1 >= argc) {
            (void)fprintf(stderr, "ccal-plan: unexpected argument '%s'\n\n", a);
            usage(stderr);
            return 2;
        }
        if (num(a, argv[++i], dst) != 0) {
            return 2;
        }
    }
    if (isnan(fmm) || isnan(pix) || isnan(width) || (isnan(grid) && isnan(Res)) || (isnan(M) && !optimal) ||
        isnan(sig)) {
        (void)fprintf(stderr, "ccal-plan: --focal-mm, --pixel-mm, --width-px, --grid or --res, --depth-ratio and"
                        " --sigma-px are required\n\n");
        usage(stderr);
        return 2;
    }
    if (!isnan(grid) && !isnan(Res)) {
        (void)fprintf(stderr, "ccal-plan: give --grid (your target: its size is fixed and it fills the near image)"
                        " or --res (the paper's fixed far-plane spacing: the grid size follows eq 19), not"
                        " both\n");
        return 2;
    }
    if (!(fmm > 0) || !(pix > 0) || !(width >= 2) || (!isnan(grid) && (!(grid >= 2) || grid != floor(grid) ||
        grid > 4096)) || (!optimal && !(M > 1)) || !(sig > 0) || (!isnan(Res) && !(Res > 0))) {
        (void)fprintf(stderr, "ccal-plan: need focal, pixel, sigma > 0, width >= 2, an integer grid in 2..4096, "
                        "depth ratio > 1, res > 0\n");
        return 2;
    }
    F = (fmm / pix) / (width / 2);
    s2u = (sig / (width / 2)) * (sig / (width / 2));
    I = isnan(grid) ? 0 : (int)grid;
    {
        ccal_real mc, dummy;
        if (I >= 2) {
            /* the target is given: the optimum keeps it, filling the near image */
            if (ccal_optimal_depth_ratio_grid(&mc, &dummy, &WS, (ccal_real)F, I) == CCAL_OK) {
                Mcov = (double)mc;
            }
        } else if (ccal_optimal_depth_ratio_cov(&mc, &dummy, &WS, (ccal_real)F, (ccal_real)Res) == CCAL_OK) {
            Mcov = (double)mc;
        }
    }
    if (optimal) {
        if (!isfinite(Mcov)) {
            (void)fprintf(stderr, "ccal-plan: no optimal depth ratio could be evaluated\n");
            return 1;
        }
        M = Mcov;
    }
    if (evaluate(&e, F, M, Res, I, s2u) != 0) {
        (void)fprintf(stderr, "ccal-plan: the set-up (F %g, M %g) cannot be evaluated "
                        "(too many points, or a singular normal matrix)\n", F, M);
        return 1;
    }
    Res = e.Res;
    {
        ccal_real m27;
        /* the paper's closed-form optimum, at this set-up's Res */
        if (ccal_optimal_depth_ratio_eq27(&m27, NULL, (ccal_real)Res) != CCAL_OK) {
            (void)fprintf(stderr, "ccal-plan: eq (27) cannot be minimised for Res %g\n", Res);
            return 1;
        }
        Mopt27 = (double)m27;
    }
    inside = e.extent <= 1.0 + 1e-6; /* rounding of the float build */
    if (!inside) {
        (void)fprintf(stderr, "ccal-plan: warning: the near grid's image reaches %.3f of the half-width: its outer"
                        " marks fall outside the image (eq 19 rounds the grid up)\n",
                e.extent);
    }
    {
        ccal_real v;
        ccal_sigma_f2_eq27(&v, (ccal_real)F, (ccal_real)M, (ccal_real)Res, (ccal_real)s2u);
        sF27 = sqrt((double)v);
        ccal_sigma_rz2_eq31(&v, v, (ccal_real)F);
        sRZ31 = sqrt((double)v);
    }
    if (json) {
        static const char *k1[] = {"{\"F\": ", ", \"Res\": ", ", \"depth_ratio\": "};
        const double v1[] = {F, Res, M};
        for (i = 0; i < 3; i++) {
            (void)fputs(k1[i], stdout);
            tool_jnum(stdout, v1[i]);
        }
        printf(", \"mode\": \"%s\", \"grid_used\": %d, \"points\": %d, \"near_extent\": ",
               I >= 2 ? "grid" : "res", e.I, e.npts);
        tool_jnum(stdout, e.extent);
        printf(", \"inside_image\": %s", inside ? "true" : "false");
        tool_jkey(stdout, ", \"sigma_U\": ", sqrt(s2u));
        tool_jkey(stdout, ", \"optimal_depth_ratio\": {\"closed_form\": ", Mopt27);
        tool_jkey(stdout, ", \"covariance\": ", Mcov);
        tool_jkey(stdout, "}, \"sigma_F\": {\"closed_form\": ", sF27);
        tool_jkey(stdout, ", \"covariance\": ", e.sF);
        tool_jkey(stdout, "}, \"sigma_C\": {\"covariance\": ", e.sC);
        tool_jkey(stdout, "}, \"sigma_P\": {\"covariance\": ", e.sP);
        tool_jkey(stdout, "}, \"sigma_RZ_cpp\": {\"closed_form\": ", sRZ31);
        tool_jkey(stdout, ", \"covariance\": ", e.rz_cpp);
        tool_jkey(stdout, "}, \"sigma_RZ_tpp\": {\"covariance\": ", e.rz_tpp);
        printf("}, \"units\": \"normalised: image / (width/2); sigma_RZ is a tangent (rad)\"}\n");
    } else {
        printf("ccal-plan: two-plane calibration error budget (Nomura 2005)\n");
        printf("  F = %.4f (normalised; %.2f deg field of view), sigma_U = %.3e (%.3g px)\n", F,
               2 * atan(1 / F) * 180 / 3.14159265358979323846, sqrt(s2u), sig);
        printf("  depth ratio M = %.4f%s, far-plane spacing Res = %.4f, grid %d x %d (%d points)%s\n", M,
               optimal ? " (optimal)" : "", Res, e.I, e.I, e.npts,
               I >= 2 ? ", your target" : ", grid from eq (19)");
        printf("  near grid image half-width %.4f of the image's (%s)\n", e.extent,
               inside ? "inside" : "OUTSIDE: outer marks are not seen");
        if (isfinite(Mcov)) {
            printf("  optimal M: %.4f (full covariance, %s), %.4f (eq 27 at this Res)\n\n", Mcov,
                   I >= 2 ? "this target filling the near image" : "this Res", Mopt27);
        } else {
            printf("  optimal M: n/a (full covariance), %.4f (eq 27 at this Res)\n\n", Mopt27);
        }
        printf("                 closed form     covariance   (normalised units)\n");
        printf("  sigma_F        %11.4e   %11.4e   (%.3f px of focal length)\n", sF27, e.sF, e.sF * width / 2);
        printf("  sigma_C             -        %11.4e   (%.3f px)\n", e.sC, e.sC * width / 2);
        printf("  sigma_P             -        %11.4e\n", e.sP);
        printf("  sigma_RZ CPP   %11.4e   %11.4e   (%.4f deg at the image corner)\n", sRZ31, e.rz_cpp,
               atan(e.rz_cpp) * 180 / 3.14159265358979323846);
        printf("  sigma_RZ TPP        -        %11.4e\n", e.rz_tpp);
        printf("  closed forms: eq (27), (31); covariance: eq (8) of all %d points, 10 parameters\n", e.npts);
    }
    if (svg != NULL) {
        enum { NM = 96 };
        double Ms[NM], a[NM], b[NM], c[NM], d[NM];
        FILE *f = fopen(svg, "w");
        int k;
        if (f == NULL) {
            perror(svg);
            return 2;
        }
        for (k = 0; k < NM; k++) {
            eval q;
            ccal_real v;
            Ms[k] = 1.1 + 0.02 * k;
            ccal_sigma_f2_eq27(&v, (ccal_real)F, (ccal_real)Ms[k],
                               (ccal_real)(I >= 2 ? 2.0 / (Ms[k] * (I - 1)) : Res), (ccal_real)s2u);
            a[k] = sqrt((double)v);
            ccal_sigma_rz2_eq31(&v, v, (ccal_real)F);
            d[k] = sqrt((double)v);
            if (evaluate(&q, F, Ms[k], Res, I, s2u) == 0) {
                b[k] = q.sF;
                c[k] = q.rz_cpp;
            } else {
                b[k] = NAN;
                c[k] = NAN;
            }
        }
        plot_begin(f, 1080, 420);
        svg_plot(f, 0, "sigma_F against depth ratio (Fig. 6)", "sigma_F (normalised: f px / (N / 2))", Ms, a, b, NM,
                 "eq (27)", "eq (8), covariance");
        svg_plot(f, 540, "sigma_RZ (CPP) against depth ratio (Fig. 7)", "sigma_RZ (gradient R/Z, normalised)", Ms, d, c, NM, "eq (31)",
                 "eq (8), covariance");
        {
            char buf[200];
            (void)snprintf(buf, sizeof buf, "F = %.3f, Res = %.4f, sigma_U = %.3e (normalised); the grid size follows "
                                            "eq (19) for each M (the steps: whole marks)",
                           F, Res, sqrt(s2u));
            plot_text(f, 80, 410, 12, "start", "caption", buf);
        }
        plot_end(f);
        if (tool_close_written(f, "ccal-plan", svg) != 0) {
            return 2;
        }
    }
    return 0;
}

static const tool_opt OPTS_[] = {{"--json", 0}, {"--svg", 1}, {"--depth-ratio", 1}, {"--focal-mm", 1}, {"--pixel-mm", 1}, {"--width-px", 1}, {"--grid", 1}, {"--sigma-px", 1}, {"--res", 1}};

int main(int argc, char **argv)
{
    {
        int rc_ = tool_args("ccal-plan", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
        if (rc_ != 0) {
            return rc_;
        }
    }
    int rc = run(argc, argv);
    /* a report that could not be written is a failure (disk full, closed pipe) */
    if (tool_close_stdout("ccal-plan") != 0 && rc == 0) {
        rc = 2;
    }
    return rc;
}
