/* aq_tri.h -- constrained Delaunay triangle mesh of every domain
 * (second stage of the 2D generator).
 *
 * Bowyer-Watson insertion of the boundary nodes, recovery of the boundary
 * edges by flips (no boundary node is ever added: parity stays as set by
 * aq_boundary), domain marking, interior points to the spacing field, and
 * smoothing that keeps every triangle valid.
 */
#ifndef AQ_TRI_H
#define AQ_TRI_H

#include "aq_boundary.h"
#include "aq_types.h"

typedef struct aq_tri_opts {
  int interior_points;  /* In: 1 (default) refine to the spacing field; 0 boundary only */
  int smoothing_passes; /* In: node smoothing passes (default 4)                   */
  int square_points;    /* In: 1 place interior points in rows of squares (for
                         * quad meshes); 0 (default) near-equilateral      */
} aq_tri_opts;

aq_tri_opts aq_tri_opts_default(void);

/* Mesh every domain of `bnd`.  opts may be NULL.  Out: *out (caller owns,
 * aq_mesh2d_destroy) holds triangles only; nodes [0, bnd->nnodes) are the
 * boundary nodes in bnd's order, then the wells, then interior nodes. */
aq_status aq_tri_mesh(const aq_boundary *bnd, const aq_tri_opts *opts,
                      aq_mesh2d **out, aq_diag *d);

#endif /* AQ_TRI_H */
