/* aq_quad_tip_internal.h -- step 0 of the quad stage: narrow tips of the triangle
 * mesh opened before the pairing (aq_quad*.c only). */
#ifndef AQ_QUAD_TIP_INTERNAL_H
#define AQ_QUAD_TIP_INTERNAL_H

#include "aq_quad_ctx_internal.h"

/* Where a domain's only triangle at a model point spans under
 * AQ_QUAD_TIP_MAX_ANGLE and the triangle across from it has no interior
 * node, an edge of that triangle is split at its middle, so the pairing
 * can keep the whole tip angle in one quad.  *added: tips opened (one
 * interior node and two triangles each), also counted per domain in
 * ctx->tpts (may be NULL).  Needs ctx->bnd (nothing is done without).
 * AQ_ERR_NOMEM. */
aq_status aq_quad_open_tips(aq_q_ctx *ctx, int32_t *added);

#endif /* AQ_QUAD_TIP_INTERNAL_H */
