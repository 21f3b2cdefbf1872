/* SPDX-License-Identifier: MIT */
/* Kaneko & Ikemoto 2002 (seed 001), Table 1 "original values" and Table 2.
 * Transcribed from Kaneko & Ikemoto 2002, Tables 1 and 2 (see README.md here); point 4's
 * y is 5.75781 as in the paper's text (Table 1's 5.75751 is a slip). */
#ifndef CCAL_TEST_DATA_KANEKO2002_H
#define CCAL_TEST_DATA_KANEKO2002_H

/* camera: Ox, Oy, Oz (m), theta, phi, alpha (rad), B (px) */
static const double kaneko_cameras[2][7] = {
    {1.46, 9.72, 1.84, -3.11, -0.133, 0.08, 790},  /* A */
    {5.64, 9.44, 1.78, 2.46, -0.126, 0.018, 735},  /* B */
};

/* points 1..5 (m); 1-3 known, 4-5 unknown in the paper's example */
static const double kaneko_points[5][3] = {
    {0.0, 0.0, 1.09},
    {0.75, 0.0, 1.09},
    {1.5, 0.06, 1.09},
    {2.06250, 5.75781, 0.96875},
    {2.58333, 5.82292, 0.70833},
};

/* Table 2: [point][camera] = {XGB 6 digits, ZGB 6 digits, XGB px, ZGB px} */
static const double kaneko_table2[5][2][4] = {
    {{395.631, 200.165, 396, 200}, {148.830, 211.275, 149, 211}},
    {{334.456, 204.920, 334, 205}, {103.012, 214.214, 103, 214}},
    {{273.585, 210.029, 274, 210}, {54.7430, 217.636, 55, 218}},
    {{168.188, 328.070, 168, 328}, {320.997, 277.367, 321, 277}},
    {{70.3021, 387.964, 70, 388}, {271.207, 326.446, 271, 326}},
};

#endif
