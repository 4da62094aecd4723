/* aq_quad_ctx.c -- the quad stage's shared context (aq_quad_ctx_internal.h). */
#include "aq_quad_ctx_internal.h"

#include <stdlib.h>
#include <string.h>

aq_status aq_q_ctx_init(aq_q_ctx *c, aq_mesh2d *m, const aq_boundary *bnd, int32_t *tpts) {
  memset(c, 0, sizeof *c);
  c->m = m;
  c->bnd = bnd;
  c->tpts = tpts;
  c->threads = 1;
  return aq_q_bnd_index_build(&c->bix, bnd);
}

void aq_q_ctx_free(aq_q_ctx *c) {
  aq_q_bnd_index_free(&c->bix);
  aq_q_topo_free(&c->topo);
  free(c->ladder_tip);
  memset(c, 0, sizeof *c);
}
