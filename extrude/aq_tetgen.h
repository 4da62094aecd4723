/* aq_tetgen.h -- independent volume check of a closed surface with TetGen.
 *
 * The C interface of extrude/aq_tetgen_adapter.cpp (C++, the only file that
 * includes tetgen.h).  Built without TetGen, aq_tetgen_volume returns
 * AQ_ERR_UNAVAILABLE (extrude/aq_tetgen_stub.c).  TetGen runs in a forked
 * child process, so a TetGen crash or its printing never reaches the
 * caller; the surface is copied into TetGen's own arrays there.
 */
#ifndef AQ_TETGEN_H
#define AQ_TETGEN_H

#include <stdint.h>

#include "aq_status.h"

/* Tetrahedralise the closed triangulated surface (xyz[3*npoints],
 * tris[3*ntris], 0-based; In, not owned) with TetGen and return the sum of
 * the volumes of its tetrahedra in *volume and their number in *ntets
 * (Out; ntets may be NULL).  Every edge must be shared by an even number
 * of triangles, otherwise the surface is open: AQ_ERR_EXTERNAL, as for a
 * self-intersecting surface or any other TetGen failure; AQ_ERR_ARG for
 * indices out of range or repeated in a triangle; AQ_ERR_UNAVAILABLE
 * without TetGen. */
aq_status aq_tetgen_volume(int32_t npoints, const double *xyz, int32_t ntris,
                           const int32_t *tris, double *volume, int64_t *ntets,
                           aq_diag *d);

#endif /* AQ_TETGEN_H */
