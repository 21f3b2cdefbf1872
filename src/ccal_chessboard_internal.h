/* SPDX-License-Identifier: MIT */
/* The chessboard detector's lattice steps, for the unit tests (internal,
 * not installed): both read the candidates ws->cand[0 .. ws->n). */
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

#endif
