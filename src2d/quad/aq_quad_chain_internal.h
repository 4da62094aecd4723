/* aq_quad_chain_internal.h -- step 1a' of the quad stage (after the ladders of thin tips): the chain of
 * slivers around a pinch paired as a ladder (aq_quad*.c only). */
#ifndef AQ_QUAD_CHAIN_INTERNAL_H
#define AQ_QUAD_CHAIN_INTERNAL_H

#include "aq_quad_pairs_internal.h"

/* A pinch (a strip narrowing to almost nothing away from a tip: a model
 * point nearly on the edge across, tests/data/models/thin_strip_pinch.aqm):
 * in every chain of unpaired strip triangles (one boundary or interface
 * edge, no interior node, one after another across their other edges)
 * each run whose neighbours pair into ladder quads (their closed edges on
 * opposite sides), that is at least AQ_QUAD_CHAIN_MIN long and holds a
 * sliver (apex under AQ_QUAD_CHAIN_PINCH of its closed edge over it, or
 * AQ_QUAD_CHAIN_PINCH_NEAR where pinch, aq_quad_pinch_split's, is 1), is
 * paired in order from its end nearer its flattest sliver (an odd run
 * leaves its other end to the front), every rung made to face (one end
 * slid along its straight segment to the foot of the other, an outer node
 * before an interface one), if then every quad is at least
 * AQ_QUAD_CHAIN_SJ and every triangle at a moved node positive (else the
 * longest part from its pinch's end that passes, halving, if the pinch is
 * at an end; else the run is left to the front as before).  The pairs' other edges are closed
 * (c->open) so the residual movement does not re-pair them.  *paired:
 * pairs made.  ends (may be NULL: not asked): *ends (In/Out, NULL or
 * [m->nbnodes], owned by the caller; allocated here on the first one)
 * set to 1 at the corner node of every corner triangle (a strip's end:
 * two closed edges) beside a run's pairs, which is then left over, the
 * strip's sides a node apart between the run and the end (the ladder
 * slid the extra node onto the corner: the pinch step can give it a
 * partner on a second try, aq_quad_pinch_split).  AQ_ERR_NOMEM. */
aq_status aq_quad_chain_pair(aq_qt *c, int pinch, int32_t *paired, uint8_t **ends);

#endif /* AQ_QUAD_CHAIN_INTERNAL_H */
