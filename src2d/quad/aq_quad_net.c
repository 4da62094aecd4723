/* aq_quad_net.c -- the midpoint split of the stage's triangle mesh
 * (aq_quad_net_internal.h), the last safety net of the quad stage.
 *
 * It runs only when the pairing, the clean-ups, the repair rounds, the
 * bounded untangler and the ring split of folds all leave a quad not
 * convex (aq_quad.c), so no mesh that meshes without it changes.  It
 * gives up the stage's spacing (three quads per triangle, about 1.5
 * times the nodes of the paired mesh) for a mesh valid by construction.
 */
#include "aq_quad_net_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct net_edge {
  int32_t a, b; /* a < b */
  int32_t t;    /* triangle * 3 + local edge */
} net_edge;

static int cmp_edge(const void *p, const void *q) {
  const net_edge *x = p, *y = q;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  if (x->b != y->b) return x->b < y->b ? -1 : 1;
  return (x->t > y->t) - (x->t < y->t);
}

static int on_seg(const aq_mesh2d *m, int32_t v, int32_t s) {
  return (m->node_kind[v] == AQ_NODE_LINE || m->node_kind[v] == AQ_NODE_CURVE) &&
         m->node_seg[v] == s;
}

/* The middle node of edge a-b: on its boundary segment if it is a
 * boundary edge, else the edge's midpoint. */
static aq_status add_mid(aq_q_ctx *ctx, int32_t a, int32_t b, int32_t *out) {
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

/* Middle node of every edge of the triangles: mid[3t + j] for edge j
 * (corners j, j+1) of triangle t. */
static aq_status add_mids(aq_q_ctx *ctx, int32_t nt, int32_t *mid) {
  aq_mesh2d *m = ctx->m;
  net_edge *E = aq_big_alloc(((size_t)3 * nt + 1) * sizeof *E);
  if (!E) return AQ_ERR_NOMEM;
  for (int32_t t = 0; t < nt; t++)
    for (int j = 0; j < 3; j++) {
      int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % 3];
      E[3 * t + j] = (net_edge){a < b ? a : b, a < b ? b : a, 3 * t + j};
    }
  qsort(E, (size_t)3 * nt, sizeof *E, cmp_edge);
  aq_status s = AQ_OK;
  for (int32_t i = 0; s == AQ_OK && i < 3 * nt;) {
    int32_t k = i, v = -1;
    s = add_mid(ctx, E[i].a, E[i].b, &v);
    while (k < 3 * nt && E[k].a == E[i].a && E[k].b == E[i].b) mid[E[k++].t] = v;
    if (s == AQ_OK && ctx->tpts) ctx->tpts[m->elem_domain[E[i].t / 3]]++;
    i = k;
  }
  free(E);
  return s;
}

aq_status aq_quad_net_split(aq_q_ctx *ctx, const aq_q_mesh_copy *tri) {
  aq_mesh2d *m = ctx->m;
  aq_status s = aq_q_mesh_restore(tri, m);
  ctx->topo.valid = 0;
  if (s != AQ_OK) return s;
  int32_t nt = m->nelems;
  for (int32_t t = 0; t < nt; t++)
    if (m->conn[4 * t] < 0 || m->conn[4 * t + 3] >= 0) return AQ_ERR_INTERNAL;
  int32_t *mid = aq_big_alloc(((size_t)3 * nt + 1) * sizeof *mid);
  int32_t *cen = aq_big_alloc(((size_t)nt + 1) * sizeof *cen);
  s = (mid && cen) ? add_mids(ctx, nt, mid) : AQ_ERR_NOMEM;
  for (int32_t t = 0; s == AQ_OK && t < nt; t++) {
    const int32_t *c = m->conn + 4 * t;
    double g[2] = {0.0, 0.0}, sp = 0.0;
    for (int j = 0; j < 3; j++) {
      g[0] += m->xy[2 * c[j]] / 3.0;
      g[1] += m->xy[2 * c[j] + 1] / 3.0;
      sp += m->spacing[c[j]] / 3.0;
    }
    s = aq_q_add_node(m, g, AQ_NODE_INTERIOR, -1, 0.0, sp, &cen[t]);
    if (s == AQ_OK && ctx->tpts) ctx->tpts[m->elem_domain[t]]++;
  }
  if (s == AQ_OK && m->cap_elems < 3 * nt) s = aq_mesh2d_reserve(m, m->cap_nodes, 3 * nt + 16);
  /* quads of triangle t at corner j: (c_j, mid of edge j, centroid, mid
   * of edge j-1), counter-clockwise like the triangle; written from the
   * last triangle down so that slot t is read before it is overwritten */
  for (int32_t t = nt - 1; s == AQ_OK && t >= 0; t--) {
    int32_t c[3] = {m->conn[4 * t], m->conn[4 * t + 1], m->conn[4 * t + 2]}, dom = m->elem_domain[t];
    for (int j = 0; j < 3; j++) {
      int32_t *q = m->conn + 4 * (3 * t + j);
      q[0] = c[j];
      q[1] = mid[3 * t + j];
      q[2] = cen[t];
      q[3] = mid[3 * t + (j + 2) % 3];
      m->elem_domain[3 * t + j] = dom;
    }
  }
  if (s == AQ_OK) m->nelems = 3 * nt;
  free(mid);
  free(cen);
  return s;
}
