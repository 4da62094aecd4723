/* aq_quad_front_internal.h -- step 1a of the quad stage: the advancing-front
 * initial combination of triangles into pairs (aq_quad*.c only). */
#ifndef AQ_QUAD_FRONT_INTERNAL_H
#define AQ_QUAD_FRONT_INTERNAL_H

#include "aq_quad_pairs_internal.h"

/* Pair triangles layer by layer from the constrained edges (fills
 * c->mate).  AQ_ERR_NOMEM. */
aq_status aq_quad_front_combine(aq_qt *c);

#endif /* AQ_QUAD_FRONT_INTERNAL_H */
