/* aq_quad_front.h -- step 1a of the quad stage: the advancing-front
 * initial combination of triangles into pairs (aq_quad*.c only). */
#ifndef AQ_QUAD_FRONT_H
#define AQ_QUAD_FRONT_H

#include "aq_quad_pairs.h"

/* Pair triangles layer by layer from the constrained edges (fills
 * c->mate).  AQ_ERR_NOMEM. */
aq_status aq_quad_front_combine(aq_qt *c);

#endif /* AQ_QUAD_FRONT_H */
