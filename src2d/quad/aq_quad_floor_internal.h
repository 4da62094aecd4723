/* aq_quad_floor_internal.h -- the floor step of the quad stage: joint
 * max-min smoothing around the quads under the quality floor
 * (aq_quad*.c only). */
#ifndef AQ_QUAD_FLOOR_INTERNAL_H
#define AQ_QUAD_FLOOR_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Where a quad's worst corner (corners that are the model's own, at a
 * model point between two boundary edges, not counted; an obtuse corner
 * at a boundary node counted as AQ_QUAD_FLOOR_SJ at
 * AQ_QUAD_FLOOR_BND_DEG) is under AQ_QUAD_FLOOR_SJ (early: under
 * AQ_QUAD_FLOOR_LADDER_SJ, or AQ_QUAD_FLOOR_SJ if more than
 * AQ_QUAD_FLOOR_MAX_POOR quads are), the nodes within
 * AQ_QUAD_FLOOR_RINGS rings of it are moved together (interior nodes
 * freely, boundary nodes along their segment) by a compass search on a
 * soft minimum of those corners.  Kept only if no quad there ends under
 * the smaller of its old value and AQ_QUAD_FLOOR_SJ and every quad stays
 * convex (early: and no move makes more corners at its node fragile,
 * aq_q_corner_fragile, as the safety net's check follows the early
 * step, after the ladders' joins, and not the last); else the search
 * runs again from the start with every move
 * held to that (and what rounding still breaks is put back).  The
 * connectivity is not
 * changed; a mesh with a triangle or a dead element slot is left as it
 * is.  ctx->topo: built here if not valid.  *moved: nodes moved
 * (0 if nothing was kept).  AQ_ERR_NOMEM. */
aq_status aq_quad_floor(aq_q_ctx *ctx, int early, int32_t *moved);

#endif /* AQ_QUAD_FLOOR_INTERNAL_H */
