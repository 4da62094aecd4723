/* aq_quad_split_internal.h -- a late step of the quad stage: node splits
 * (aq_quad*.c only). */
#ifndef AQ_QUAD_SPLIT_INTERNAL_H
#define AQ_QUAD_SPLIT_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* At most budget interior nodes of five or more quads are split in two
 * with a new quad between them, each where that lowers the valence cost
 * by at least two irregular nodes.  ctx->topo: built if not valid,
 * invalid after a split.  near (if not NULL): *near is a node flag array
 * (NULL or [old nnodes], owned by the caller), grown to the new node
 * count with the nodes of the changed quads flagged.  *nsplit: splits
 * made.  AQ_ERR_NOMEM. */
aq_status aq_quad_split_nodes(aq_q_ctx *ctx, int32_t budget, uint8_t **near, int32_t *nsplit);

#endif /* AQ_QUAD_SPLIT_INTERNAL_H */
