/* aq_quad_pinch_internal.h -- a step of the quad stage before the
 * pairing: a pinch's sliver split at the foot of its apex (aq_quad*.c
 * only). */
#ifndef AQ_QUAD_PINCH_INTERNAL_H
#define AQ_QUAD_PINCH_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* On ctx's triangle mesh: every triangle whose apex, a node of the
 * boundary's loops (not a well), lies within AQ_QUAD_PINCH_FLAT of the
 * length of the edge across, that edge an outer or interface edge on a
 * straight segment (a pinch: a model point almost on the edge across, the
 * strip between them narrowing to nothing) and the apex's foot inside the
 * edge's middle (AQ_QUAD_PINCH_MARGIN from either end), has that edge
 * split at the foot: a new boundary node there (on the edge's segment),
 * the triangle and the one across (another domain's, if any) two each.
 * The apex then has a partner across the pinch for a ladder's rung
 * (aq_quad_chain_pair); a node of the other side moved there instead can
 * leave the sides' node counts between the pinch and the next fixed rung
 * unequal (it did in thin_strip_pinch.aqm).  Likewise, with such a split,
 * every side node whose two slivers (apex under
 * AQ_QUAD_PINCH_MISMATCH_FLAT of their closed edge) both have their
 * closed edges at it gets a partner at its foot on the closed edge of the
 * sliver beyond, joined to it by a flip; and at a strip's end whose
 * corner node is set in ctx->end_req (the chain's ladder left its corner
 * triangle over on a first try, aq_quad_chain_pair; AQ_QUAD_PINCH_END_SJ),
 * the corner triangle's open edge's node that is the apex of the sliver
 * beyond (its closed edge at the other node) gets a partner at its foot
 * on that closed edge.  A domain whose triangle
 * count's parity the splits change gets one more node in the middle of
 * one of its outer edges (see aq_quad_pinch.c); where a domain has none
 * to take it, no split is made.  The partners are also given where a
 * model point is over such an edge nearer than AQ_QUAD_PINCH_SEEN of the
 * model's spacing there and needs no split (its foot near an end, or the
 * feature-size limit grading the strip down to it).  ctx->tpts counts
 * the new nodes.  *pinch (Out): 1 if the mesh has a pinch (split or
 * not), for aq_quad_chain_pair.  AQ_ERR_NOMEM. */
aq_status aq_quad_pinch_split(aq_q_ctx *ctx, int *pinch);

#endif /* AQ_QUAD_PINCH_INTERNAL_H */
