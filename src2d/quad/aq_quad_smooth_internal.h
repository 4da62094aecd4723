/* aq_quad_smooth_internal.h -- the smoothing step of the quad stage (aq_quad*.c
 * only). */
#ifndef AQ_QUAD_SMOOTH_INTERNAL_H
#define AQ_QUAD_SMOOTH_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Smoothing of the all-quad mesh ctx->m (never inverts an element).
 * ctx->topo: built here if not valid; the connectivity is not changed.
 * seed: NULL to smooth every node, else a flag per node: the first pass
 * visits the flagged nodes and the nodes of their quads (later passes the
 * nodes near those that moved), and the poor-quad search only the quads
 * with one of those nodes or a node that moved.  AQ_ERR_NOMEM. */
aq_status aq_quad_smooth(aq_q_ctx *ctx, int passes, const uint8_t *seed);

#endif /* AQ_QUAD_SMOOTH_INTERNAL_H */
