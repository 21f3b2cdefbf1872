/* SPDX-License-Identifier: MIT */
/* SVG pictures of the host tools (see plot.h). */
#include <math.h>
#include <string.h>

#include "plot.h"

#define FONT_ "font-family='sans-serif'"

void plot_fit(plot_panel *p, double bx, double by, double bw, double bh, const double lo[2],
              const double hi[2], int equal, int y_down)
{
    double c[2], s[2];
    int k;
    for (k = 0; k < 2; k++) {
        c[k] = 0.5 * (lo[k] + hi[k]);
        s[k] = hi[k] - lo[k];
        if (!(s[k] > 0) || !isfinite(s[k])) {
            s[k] = 1;
        }
        s[k] *= 1.12;
    }
    if (equal) {
        /* one scale: data per canvas pixel the larger of the two */
        const double q = fmax(s[0] / bw, s[1] / bh);
        s[0] = q * bw;
        s[1] = q * bh;
    }
    p->bx = bx;
    p->by = by;
    p->bw = bw;
    p->bh = bh;
    p->x0 = c[0] - 0.5 * s[0];
    p->x1 = c[0] + 0.5 * s[0];
    p->y0 = c[1] - 0.5 * s[1];
    p->y1 = c[1] + 0.5 * s[1];
    p->y_down = y_down;
}

double plot_px(const plot_panel *p, double x)
{
    return p->bx + (x - p->x0) / (p->x1 - p->x0) * p->bw;
}

double plot_py(const plot_panel *p, double y)
{
    const double t = (y - p->y0) / (p->y1 - p->y0);
    return p->y_down ? p->by + t * p->bh : p->by + (1 - t) * p->bh;
}

double plot_len(const plot_panel *p, double d)
{
    return d / (p->x1 - p->x0) * p->bw;
}

void plot_begin(FILE *f, double width, double height)
{
    (void)fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' viewBox='0 0 %.0f %.0f'>\n"
                     "<style>.light{fill:#fd0}</style>\n"
                     "<rect width='100%%' height='100%%' fill='white'/>\n",
                  width, height, width, height);
}

void plot_end(FILE *f)
{
    (void)fprintf(f, "</svg>\n");
}

double plot_round(double v)
{
    const double e = pow(10, floor(log10(v))), m = v / e;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
}

void plot_text(FILE *f, double x, double y, double size, const char *anchor, const char *cls,
               const char *text)
{
    (void)fprintf(f, "<text class='%s' x='%.1f' y='%.1f' " FONT_ " font-size='%.0f' text-anchor='%s'>", cls, x, y,
                  size, anchor);
    for (; *text != '\0'; text++) {
        if (*text == '<') {
            (void)fputs("&lt;", f);
        } else if (*text == '>') {
            (void)fputs("&gt;", f);
        } else if (*text == '&') {
            (void)fputs("&amp;", f);
        } else {
            (void)fputc(*text, f);
        }
    }
    (void)fputs("</text>\n", f);
}

/* tick values of [a, b] at a round step giving 4 to 10 ticks */
static double tick_step_(double a, double b)
{
    return plot_round((b - a) / 6);
}

void plot_axes(FILE *f, const plot_panel *p, const char *xlabel, const char *ylabel)
{
    char buf[64];
    double st;
    long k, k1;
    (void)fprintf(f, "<rect class='panel' x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='#fafafa' stroke='#888'/>\n",
                  p->bx, p->by, p->bw, p->bh);
    /* ticks at whole multiples k st of the step inside the range */
    st = tick_step_(p->x0, p->x1);
    for (k = (long)ceil(p->x0 / st), k1 = (long)floor(p->x1 / st); k <= k1; k++) {
        const double v = (double)k * st, x = plot_px(p, v);
        (void)fprintf(f, "<line class='tick' x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#888'/>\n", x,
                      p->by + p->bh, x, p->by + p->bh + 4);
        (void)snprintf(buf, sizeof buf, "%g", v);
        plot_text(f, x, p->by + p->bh + 15, 9, "middle", "tick", buf);
    }
    st = tick_step_(p->y0, p->y1);
    for (k = (long)ceil(p->y0 / st), k1 = (long)floor(p->y1 / st); k <= k1; k++) {
        const double v = (double)k * st, y = plot_py(p, v);
        (void)fprintf(f, "<line class='tick' x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#888'/>\n", p->bx - 4,
                      y, p->bx, y);
        (void)snprintf(buf, sizeof buf, "%g", v);
        plot_text(f, p->bx - 6, y + 3, 9, "end", "tick", buf);
    }
    plot_text(f, p->bx + p->bw / 2, p->by + p->bh + 30, 11, "middle", "axis-label", xlabel);
    (void)fprintf(f, "<g transform='translate(%.1f %.1f) rotate(-90)'>", p->bx - 52, p->by + p->bh / 2);
    plot_text(f, 0, 0, 11, "middle", "axis-label", ylabel);
    (void)fprintf(f, "</g>\n");
}

void plot_scale_bar(FILE *f, const plot_panel *p, const char *unit)
{
    const double d = plot_round(0.2 * (p->x1 - p->x0)), len = plot_len(p, d);
    const double x = p->bx + 10, y = p->by + p->bh - 10;
    char buf[64];
    /* on a light backing, so that it reads on a photograph too */
    (void)fprintf(f, "<rect class='scale' x='%.1f' y='%.1f' width='%.1f' height='22' fill='white' "
                     "fill-opacity='0.75'/>\n",
                  x - 4, y - 18, len + 8);
    (void)fprintf(f, "<path class='scale' d='M%.1f %.1fv-4v4h%.1fv-4' fill='none' stroke='#000' stroke-width='1.5'/>\n",
                  x, y, len);
    (void)snprintf(buf, sizeof buf, "%g %s", d, unit);
    plot_text(f, x + len / 2, y - 6, 9, "middle", "scale", buf);
}

void plot_legend(FILE *f, double x, double y, const plot_key *keys, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        const double yy = y + 14 * i, cx = x + 6, cy = yy - 3;
        const char *s = keys[i].shape, *c = keys[i].colour;
        if (strcmp(s, "circle") == 0) {
            (void)fprintf(f, "<circle class='legend' cx='%.1f' cy='%.1f' r='3' fill='%s'/>\n", cx, cy, c);
        } else if (strcmp(s, "square") == 0) {
            (void)fprintf(f, "<rect class='legend' x='%.1f' y='%.1f' width='7' height='7' fill='%s'/>\n", cx - 3.5,
                          cy - 3.5, c);
        } else if (strcmp(s, "ring") == 0) {
            (void)fprintf(f, "<circle class='legend' cx='%.1f' cy='%.1f' r='3.5' fill='none' stroke='%s'/>\n", cx,
                          cy, c);
        } else if (strcmp(s, "cross") == 0) {
            (void)fprintf(f, "<path class='legend' d='M%.1f %.1fh8M%.1f %.1fv8' stroke='%s'/>\n", cx - 4, cy, cx,
                          cy - 4, c);
        } else if (strcmp(s, "ellipse") == 0) {
            (void)fprintf(f, "<ellipse class='legend' cx='%.1f' cy='%.1f' rx='6' ry='3.5' fill='none' stroke='%s'/>\n",
                          cx, cy, c);
        } else {
            (void)fprintf(f, "<line class='legend' x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='%s' "
                             "stroke-width='1.5'/>\n",
                          cx - 6, cy, cx + 6, cy, c);
        }
        plot_text(f, x + 16, yy, 10, "start", "legend", keys[i].label);
    }
}
