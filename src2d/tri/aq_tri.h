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

/* The fixed nodes as aq_tri_mesh lays them out: bnd's boundary nodes in
 * its order, then its first nw wells.  Out, for bnd->nnodes + nw nodes
 * (caller's arrays; xy with h, or kind with seg and u, may be NULL):
 * positions xy[2 v], spacing h (a well's own, else the first boundary
 * node's), kinds, segments and parameters (bnd's, FIXED, -1 and 0 where
 * it has none; a well FIXED, -1, 0). */
void aq_tri_fixed_nodes(const aq_boundary *bnd, int32_t nw, double *xy, double *h, int8_t *kind, int32_t *seg,
                        double *u);

#endif /* AQ_TRI_H */
