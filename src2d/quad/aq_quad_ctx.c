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

static int on_seg(const aq_mesh2d *m, int32_t v, int32_t s) {
  return (m->node_kind[v] == AQ_NODE_LINE || m->node_kind[v] == AQ_NODE_CURVE) &&
         m->node_seg[v] == s;
}

aq_status aq_q_add_edge_mid(aq_q_ctx *ctx, int32_t a, int32_t b, int32_t *out) {
  aq_mesh2d *m = ctx->m;
  const aq_boundary *bnd = ctx->bnd;
  double xy[2] = {0.5 * (m->xy[2 * a] + m->xy[2 * b]), 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1])};
  int kind = AQ_NODE_INTERIOR;
  int32_t seg = -1;
  double u = 0.0;
  int32_t be = aq_q_ctx_bnd_edge(ctx, a, b);
  if (be >= 0) {
    kind = AQ_NODE_FIXED; /* a boundary edge without a segment keeps its midpoint */
    if (bnd->edge_seg && bnd->edge_seg[be] >= 0) {
      seg = bnd->edge_seg[be];
      double ra = on_seg(m, b, seg) ? m->node_u[b] : NAN, rb = on_seg(m, a, seg) ? m->node_u[a] : NAN;
      u = 0.5 * (aq_q_node_u_on_seg(m, bnd, a, seg, ra) + aq_q_node_u_on_seg(m, bnd, b, seg, rb));
      aq_boundary_eval(bnd, seg, u, xy);
      kind = bnd->seg_curved && bnd->seg_curved[seg] ? AQ_NODE_CURVE : AQ_NODE_LINE;
    }
  }
  return aq_q_add_node(m, xy, kind, seg, u, 0.5 * (m->spacing[a] + m->spacing[b]), out);
}
