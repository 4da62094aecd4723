/* aq_quad_residual_internal.h -- step 1b of the quad stage: residual movement and
 * recombination (aq_quad*.c only). */
#ifndef AQ_QUAD_RESIDUAL_INTERNAL_H
#define AQ_QUAD_RESIDUAL_INTERNAL_H

#include "aq_quad_pairs_internal.h"

/* Residual movement and recombination inside every domain (augmenting
 * paths, diagonal flips).  Leaves at most the residuals it could not
 * pair; moves counted in c->moves.  AQ_ERR_NOMEM. */
aq_status aq_quad_residual_move(aq_qt *c);

/* Move the single residual r of its domain next to an outer boundary
 * edge; returns the triangle that now is residual and has an outer edge
 * (its edge index in *edge), or -1 if the domain has none reachable. */
int32_t aq_quad_residual_to_outer(aq_qt *c, int32_t r, int *edge);

#endif /* AQ_QUAD_RESIDUAL_INTERNAL_H */
