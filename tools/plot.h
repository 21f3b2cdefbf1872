/* SPDX-License-Identifier: MIT */
/* The pictures of the host tools (SVG): panels fitted to their data, axes
 * with ticks and units, a scale bar, a legend. Elements carry a class so a
 * test can check them: "panel", "tick", "axis-label", "scale", "legend",
 * "mark" (a data mark, which lies inside its panel). */
#ifndef CCAL_TOOLS_PLOT_H
#define CCAL_TOOLS_PLOT_H

#include <stdio.h>

typedef struct plot_panel {
    double bx, by, bw, bh;   /* the panel's box on the canvas (px) */
    double x0, x1, y0, y1;   /* the data range it shows */
    int y_down;              /* 1: data y grows downwards (image rows) */
} plot_panel;

/* Fits the data range lo..hi (x, y) into the box: 6 % padding, a span of 1
 * for a single value, and with equal = 1 one scale for both axes (the
 * larger span decides, the other is centred). */
void plot_fit(plot_panel *p, double bx, double by, double bw, double bh, const double lo[2],
              const double hi[2], int equal, int y_down);

/* Canvas coordinates of data x and y. */
double plot_px(const plot_panel *p, double x);
double plot_py(const plot_panel *p, double y);

/* Canvas length of a data length along x. */
double plot_len(const plot_panel *p, double d);

/* The SVG header (white background; class "light" is yellow text, for
 * labels on a photograph) and its end. */
void plot_begin(FILE *f, double width, double height);
void plot_end(FILE *f);

/* The panel's frame, ticks at 1-2-5 steps with their values, and the axis
 * labels (which carry the units), below and left of the frame. */
void plot_axes(FILE *f, const plot_panel *p, const char *xlabel, const char *ylabel);

/* A bar of a round data length (about a fifth of the panel) in its lower
 * left corner, labelled with the length and unit. */
void plot_scale_bar(FILE *f, const plot_panel *p, const char *unit);

/* Text at (x, y), XML-escaped; anchor "start", "middle" or "end". */
void plot_text(FILE *f, double x, double y, double size, const char *anchor, const char *cls,
               const char *text);

/* A legend: one row per entry, a sample of the mark then its label, from
 * (x, y) downwards. shape: "circle", "square", "ring", "cross", "line" or
 * "ellipse". */
typedef struct plot_key {
    const char *shape, *colour, *label;
} plot_key;
void plot_legend(FILE *f, double x, double y, const plot_key *keys, int n);

/* A round number (1, 2 or 5 times a power of ten) near v > 0. */
double plot_round(double v);

#endif
