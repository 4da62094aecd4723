/* aq_quad_ctx.c -- the quad stage's shared context (aq_quad_ctx_internal.h). */
#include "aq_quad_ctx_internal.h"

#include <math.h>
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
  free(c->end_req);
  memset(c, 0, sizeof *c);
}

/* 1 if node v lies inside segment s (not at one of its ends). */
static int on_seg(const aq_mesh2d *m, int32_t v, int32_t s) {
  return (m->node_kind[v] == AQ_NODE_LINE || m->node_kind[v] == AQ_NODE_CURVE) &&
         m->node_seg[v] == s;
}

int aq_q_edge_mid_at(const aq_mesh2d *m, const aq_boundary *bnd, int32_t a, int32_t b, int32_t be, int plain,
                     double xy[2], int32_t *seg, double *u) {
  xy[0] = 0.5 * (m->xy[2 * a] + m->xy[2 * b]);
  xy[1] = 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1]);
  *seg = -1;
  *u = 0.0;
  if (be < 0 || !bnd->edge_seg || bnd->edge_seg[be] < 0) return plain;
  int32_t s = *seg = bnd->edge_seg[be];
  /* (each end's reference: the other end's parameter, when that is a
   * node inside s) */
  double ra = on_seg(m, b, s) ? m->node_u[b] : NAN, rb = on_seg(m, a, s) ? m->node_u[a] : NAN;
  *u = 0.5 * (aq_q_node_u_on_seg(m, bnd, a, s, ra) + aq_q_node_u_on_seg(m, bnd, b, s, rb));
  aq_boundary_eval(bnd, s, *u, xy);
  return bnd->seg_curved && bnd->seg_curved[s] ? AQ_NODE_CURVE : AQ_NODE_LINE;
}

aq_status aq_q_add_mid(aq_mesh2d *m, const aq_boundary *bnd, int32_t a, int32_t b, int32_t be, int plain,
                       int32_t *out) {
  double xy[2], u;
  int32_t seg;
  int kind = aq_q_edge_mid_at(m, bnd, a, b, be, plain, xy, &seg, &u);
  return aq_q_add_node(m, xy, kind, seg, u, 0.5 * (m->spacing[a] + m->spacing[b]), out);
}

aq_status aq_q_add_edge_mid(aq_q_ctx *ctx, int32_t a, int32_t b, int32_t *out) {
  int32_t be = aq_q_ctx_bnd_edge(ctx, a, b);
  /* (a boundary edge without a segment keeps its midpoint) */
  return aq_q_add_mid(ctx->m, ctx->bnd, a, b, be, be >= 0 ? AQ_NODE_FIXED : AQ_NODE_INTERIOR, out);
}
