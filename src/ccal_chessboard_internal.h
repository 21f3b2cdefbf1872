/* SPDX-License-Identifier: MIT */
/* The chessboard detector's parts, for the unit tests (internal, not
 * installed): the lattice's steps (both read the candidates ws->cand[0 ..
 * ws->n)), each pass alone and the refinement. */
#ifndef CCAL_CHESSBOARD_INTERNAL_H
#define CCAL_CHESSBOARD_INTERNAL_H

#include "ccal/chessboard.h"

/* The two lattice steps st at seed s from its four nearest candidates:
 * two opposite pairs (each pair's sum under a tenth of its length), at
 * more than 30 degrees to each other (sin^2 > 1/4) and of like length
 * (squared lengths within 9 times); 0 when they are not. */
int ccal_chessboard_seed_steps_(const ccal_chessboard_ws *ws, int s, ccal_real st[2][2]);

/* Grows the lattice from seed s (cell (0, 0)) with the seed's steps st, to
 * at most lim cells each way; each candidate's cell in ws->cand[k].gi, gj
 * (INT16_MIN when none). Returns the cells taken. */
int ccal_chessboard_grow_(ccal_chessboard_ws *ws, int s, ccal_real st[2][2], int lim);

/* ccal_chessboard_grow_ with a cell without a candidate filled from the
 * frame's response (the coarse pass's second growth): the largest value
 * within 0.4 steps of the prediction (at most 2 CCAL_CHESSBOARD_RADIUS px)
 * off the search's rim, at or above min_response, over 3 px from every
 * taken candidate (a free one within 3 px is moved there), appended when
 * the candidates are not full. */
int ccal_chessboard_grow_fill_(ccal_chessboard_ws *ws, int s, ccal_real st[2][2], int lim, const uint8_t *img,
                               int width, int height, int stride, int32_t min_response);

/* The lattice's cells, hashed into ws->cell (all -1: empty): the
 * candidate at cell (i, j) or -1, and candidate k taking cell (i, j). */
int ccal_chessboard_at_(const ccal_chessboard_ws *ws, int i, int j);
void ccal_chessboard_take_(ccal_chessboard_ws *ws, int k, int i, int j);

/* ccal_chessboard_find with the coarse pass only (passes 1), the full pass
 * only (2) or both (3: ccal_chessboard_find). */
ccal_status ccal_chessboard_find_passes_(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws,
                                         const uint8_t *img, int width, int height, int stride, int cols, int rows,
                                         const ccal_chessboard_cfg *cfg, int passes);

/* The sub-pixel refinement of (u, v) with the window's half-size win
 * (1..15, the frame as for ccal_chessboard_find); 0 when the estimate
 * leaves the window or the frame or the system is singular. */
int ccal_chessboard_refine_(ccal_real *u, ccal_real *v, ccal_chessboard_ws *ws, const uint8_t *img, int width,
                            int height, int stride, int win);

#endif
