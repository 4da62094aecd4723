/* aq_quad_strip_internal.h -- step 1a' of the quad stage: the triangle
 * strips of thin tips paired in order before the advancing front
 * (aq_quad*.c only). */
#ifndef AQ_QUAD_STRIP_INTERNAL_H
#define AQ_QUAD_STRIP_INTERNAL_H

#include "aq_quad_pairs_internal.h"

/* 1 if corner j of triangle t of ctx's triangle mesh is the tip of a
 * ladder: a model point under AQ_QUAD_STRIP_MAX_ANGLE whose two edges in
 * t are boundary or interface edges, at least one an outer one (no
 * element beyond), at least AQ_QUAD_STRIP_MIN strip triangles
 * beyond t (across its third edge, one after another: one boundary edge,
 * no interior node) that pair two by two into convex quads, and a
 * triangle of the domain left for the far end.  nbr: the adjacency of
 * aq_q_adjacency (4 per element).  (No memory: 0.) */
int aq_quad_strip_at_tip(const aq_mesh2d *m, const aq_q_bnd_index *bix, const int32_t *nbr,
                         int32_t t, int j);

/* For every ladder tip (aq_quad_strip_at_tip), the strip triangles
 * beyond the tip triangle are paired two by two from the tip outwards
 * (all of them, each quad convex, or none), and the
 * tip triangle and the far residual (the strip's last triangle when the
 * strip is odd, else the triangle beyond it) are held: every edge of
 * theirs closed, so neither the front nor the residual movement pairs
 * them, and aq_quad_strip_join joins them along the ladder.  *paired:
 * pairs made.  AQ_ERR_NOMEM. */
aq_status aq_quad_strip_pair(aq_qt *c, int32_t *paired);

/* After the pairing (quads and residual triangles): where a ladder's tip
 * triangle is still a residual and the ladder's quads lead from it to
 * another residual triangle, the two are joined along the ladder: a new
 * interior node on each crossed edge (its middle; the first and the last
 * moved AQ_QUAD_STRIP_SHIFT of the way to the next along the spine, so
 * the two end quads are convex), the tip triangle and the far one become
 * one quad each and every ladder quad two.  Made only if every new quad
 * is convex.  *joined: joins made; ctx->tpts counts the new nodes and
 * ctx->ladder_tip marks each joined tip's model point (allocated here).
 * AQ_ERR_NOMEM. */
aq_status aq_quad_strip_join(aq_q_ctx *ctx, int32_t *joined);

#endif /* AQ_QUAD_STRIP_INTERNAL_H */
