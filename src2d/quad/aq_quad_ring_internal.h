/* aq_quad_ring_internal.h -- the ring split, a repair step of the quad stage
 * (aq_quad*.c only). */
#ifndef AQ_QUAD_RING_INTERNAL_H
#define AQ_QUAD_RING_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Ring split of every quad of ctx->m with a straight or reflex corner at
 * a non-interior node, except a convex one with a corner under
 * AQ_QUAD_TIP_MAX_ANGLE at such a node (the split would halve that narrow
 * corner): the quad becomes four ring quads and an inner
 * quad (four new interior nodes, counted in ctx->tpts[dom] if tpts is not
 * NULL; *nsplit quads split); one with a corner at a model point under
 * AQ_QUAD_HALVED_FLOOR_ANGLE keeps that corner in one quad and ring
 * splits the rest (six quads, five new interior nodes, counted too).  Conforming: no edge changes.  Nodes may be
 * renumbered: the caller invalidates ctx->topo.  AQ_ERR_NOMEM. */
aq_status aq_quad_ring_repair(aq_q_ctx *ctx, int *nsplit);

/* A well in only two quads (their corners at the well add up to 360
 * degrees: one is never convex): the two quads' outline is ring split
 * with the well, kept in place, as one inner node (three new interior
 * nodes, counted in ctx->tpts).  *nsplit: wells so treated.  Nodes are
 * not renumbered.  AQ_ERR_NOMEM. */
aq_status aq_quad_ring_well_doublets(aq_q_ctx *ctx, int *nsplit);

/* Ring split of every quad that is not convex (a dart: a reflex corner
 * at any node, which the split's edge into the quad halves), made only
 * where all five quads come out convex (above AQ_QUAD_RING_NEED); a
 * self-intersecting quad never passes.  *nsplit: quads split; the new
 * nodes are counted in ctx->tpts.  Nodes are not renumbered; ctx->topo
 * is stale afterwards.  AQ_ERR_NOMEM. */
aq_status aq_quad_ring_folds(aq_q_ctx *ctx, int *nsplit);

#endif /* AQ_QUAD_RING_INTERNAL_H */
