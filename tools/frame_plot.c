/* SPDX-License-Identifier: MIT */
/* A grey frame as a picture's panel (see frame_plot.h). */
#include "frame_plot.h"

#if CCAL_HAVE_PNG
#include "png_embed.h"
#endif

void frame_panel_size(int w, int h, double *bw, double *bh)
{
    const double s = w > 640 ? 640.0 / w : 1.0;
    *bw = s * w;
    *bh = s * h;
}

int frame_panel(FILE *f, plot_panel *p, const uint8_t *px, int w, int h, double bx, double by)
{
    p->bx = bx;
    p->by = by;
    frame_panel_size(w, h, &p->bw, &p->bh);
    p->x0 = -0.5;
    p->x1 = w - 0.5;
    p->y0 = -0.5;
    p->y1 = h - 0.5;
    p->y_down = 1;
    plot_axes(f, p, "u (px)", "v (px)");
#if CCAL_HAVE_PNG
    return png_embed_grey(f, px, w, h, p->bx, p->by, p->bw, p->bh);
#else
    (void)px;
    plot_text(f, bx + p->bw / 2, by + p->bh / 2, 12, "middle", "note", "(frame not drawn: built without libpng)");
    return 0;
#endif
}
