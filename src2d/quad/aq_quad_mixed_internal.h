/* aq_quad_mixed_internal.h -- step 2 of the quad stage: the triangles left in the
 * mixed mesh (quads + triangles) removed (aq_quad*.c only). */
#ifndef AQ_QUAD_MIXED_INTERNAL_H
#define AQ_QUAD_MIXED_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Remove the triangles left in the mixed mesh ctx->m, and repair quads
 * with a straight corner at a boundary node.  An odd domain gets the
 * single-residual template on an outer edge (one new boundary node on the
 * edge's segment, plus interior nodes if the hexagon needs them);
 * remaining pairs of triangles are joined along a shortest path of
 * quads, the path's quads re-split with new nodes on interior edges only,
 * unless both triangles of the pair can take an outer-edge template of
 * their own (on one of their edges, or at the end of a short path of
 * quads) for fewer new nodes than the path would add.  ctx->tpts[dom]
 * counts the points added (ctx->tpts must not be NULL when triangles
 * are left).  Elements are renumbered (dead slots dropped): ctx->topo is
 * not touched, the caller invalidates it.  AQ_ERR_QUAD names the
 * domain, with *stranded (Out, may be NULL) 1 when it is a residual
 * triangle without a partner (not a parity failure: the triangle mesh is
 * fine for the safety net's split); AQ_ERR_NOMEM. */
aq_status aq_quad_remove_triangles(aq_q_ctx *ctx, int *stranded, aq_diag *d);

#endif /* AQ_QUAD_MIXED_INTERNAL_H */
