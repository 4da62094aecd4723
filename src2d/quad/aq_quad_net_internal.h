/* aq_quad_net_internal.h -- the quad stage's last safety net (aq_quad*.c
 * only): an all-quad mesh that is convex by construction, for a model
 * whose folds every repair before it left. */
#ifndef AQ_QUAD_NET_INTERNAL_H
#define AQ_QUAD_NET_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Replace ctx->m by the midpoint split of the triangle mesh tri (the
 * stage's input, saved before its first step): every triangle becomes
 * three quads, each joining a corner, the middles of its two edges there
 * and the centroid.  An affine image of three convex quads, so every
 * quad is convex on any valid triangle; edge middles are shared by the
 * two triangles of an edge (conforming, across interfaces too), and the
 * middle of a boundary edge is put on its segment at the middle of the
 * ends' parameters (on a curve: on the curve, where a quad could, on a
 * coarse curve, be left not convex; the stage's check then names it).
 * Every node of tri stays where it is (wells, model points).  The new
 * nodes are counted per domain in ctx->tpts.  ctx->topo is invalidated.
 * AQ_ERR_NOMEM. */
aq_status aq_quad_net_split(aq_q_ctx *ctx, const aq_q_mesh_copy *tri);

#endif /* AQ_QUAD_NET_INTERNAL_H */
