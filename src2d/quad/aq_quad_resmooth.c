/* aq_quad_resmooth.c -- smoothing of a finished quad mesh from chosen
 * nodes (see aq_quad_resmooth.h): the quad stage's own smoothing step. */
#include "aq_quad_resmooth.h"

#include "aq_quad_ctx_internal.h"
#include "aq_quad_smooth_internal.h"

aq_status aq_quad_resmooth(aq_mesh2d *m, const aq_boundary *bnd, int passes, const uint8_t *seed) {
  aq_q_ctx c;
  aq_status s = aq_q_ctx_init(&c, m, bnd, NULL);
  if (s == AQ_OK) s = aq_quad_smooth(&c, passes, seed);
  aq_q_ctx_free(&c);
  return s;
}
