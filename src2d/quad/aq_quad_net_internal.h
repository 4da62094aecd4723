/* aq_quad_net_internal.h -- the quad stage's last safety net (aq_quad*.c
 * only): an all-quad mesh that is convex by construction, for a model
 * whose folds every repair before it left. */
#ifndef AQ_QUAD_NET_INTERNAL_H
#define AQ_QUAD_NET_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Replace ctx->m by the midpoint split of the triangle mesh tri (the
 * stage's input, saved before its first step): triangles are paired
 * greedily where the pair's quad is convex with a scaled Jacobian of
 * AQ_QUAD_NET_PAIR_SJ or more (never across a boundary or interface
 * edge), each such quad becomes four quads joining a corner, the middles
 * of its two edges there and the vertex centroid, every other triangle
 * three quads the same way around its centroid.  Convex by construction
 * (the triangle's three are an affine image of three convex quads; a
 * convex quad's bimedians cross inside it); edge middles are shared by
 * the two elements of an edge (conforming, across interfaces too), and
 * the middle of a boundary edge is put on its segment at the middle of
 * the ends' parameters (on a curve: on the curve, where a quad could be
 * left not convex; the caller checks).  Every node of tri stays where it
 * is (wells, model points).  The new nodes are counted per domain in
 * ctx->tpts.  ctx->topo is invalidated.  AQ_ERR_NOMEM. */
aq_status aq_quad_net_split(aq_q_ctx *ctx, const aq_q_mesh_copy *tri);

#endif /* AQ_QUAD_NET_INTERNAL_H */
