/* aq_quad_untangle_internal.h -- the last repair of the quad stage
 * (aq_quad*.c only): an untangling smoother for the quads that are still
 * not convex after the repair rounds. */
#ifndef AQ_QUAD_UNTANGLE_INTERNAL_H
#define AQ_QUAD_UNTANGLE_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Move the interior nodes of every quad that is not convex, and of the
 * quads around them, each by a pattern search that first lowers the
 * number of its quads not convex and then the squared shortfalls of
 * their corners below AQ_QUAD_UNTANGLE_TARGET (a node may pass through
 * positions where a quad is still folded, as long as that improves).
 * Bounded: a node stays within AQ_QUAD_UNTANGLE_REACH of its star's mean
 * edge length from where it was at entry and inside the box of its
 * star's other corners, and boundary nodes never move; if
 * the call ends with more quads not convex than it began with, every
 * position goes back to where it was.
 * Only positions change, and only when a quad is not convex.
 * *nbad: quads still not convex afterwards.  AQ_ERR_NOMEM. */
aq_status aq_quad_untangle(aq_q_ctx *ctx, int32_t *nbad);

#endif /* AQ_QUAD_UNTANGLE_INTERNAL_H */
