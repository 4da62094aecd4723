/* aq_quad_swapseq_internal.h -- the final step of the quad stage: sequences of
 * diagonal swaps (aq_quad*.c only). */
#ifndef AQ_QUAD_SWAPSEQ_INTERNAL_H
#define AQ_QUAD_SWAPSEQ_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* From each irregular interior node, the best sequence of up to max_len
 * (at most AQ_QUAD_SEQ_MAX) diagonal swaps, each on a quad at a node
 * whose valence the swap before changed, that lowers the valence cost,
 * if the quads around stay at sj AQ_QUAD_SEQ_SJ or more, with a mean of
 * AQ_QUAD_SEQ_MEAN or more, once the interior nodes of the changed quads
 * sit at the mean of their neighbours (those positions are kept).  Not
 * next to a model point.  ctx->topo: built if not valid, patched after
 * each pass that changed something.  near: In/Out as in aq_quad_cleanup
 * (numbering does not change).  *made: sequences made.  AQ_ERR_NOMEM. */
aq_status aq_quad_swap_sequences(aq_q_ctx *ctx, int max_len, uint8_t **near, int32_t *made);

#endif /* AQ_QUAD_SWAPSEQ_INTERNAL_H */
