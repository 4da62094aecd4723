/* aq_quad_net.c -- the midpoint split of the stage's triangle mesh
 * (aq_quad_net_internal.h), the last safety net of the quad stage.
 *
 * It runs only when the pairing, the clean-ups, the repair rounds, the
 * bounded untangler and the ring split of folds all leave a quad not
 * convex (aq_quad.c), so no mesh that meshes without it changes.  It
 * gives up the stage's spacing for a mesh valid by construction: the
 * triangles are first paired greedily where the pair's quad is convex
 * and good (AQ_QUAD_NET_PAIR_SJ), each such quad split into four at its
 * edge middles and vertex centroid (the bimedians of a convex quad cross
 * inside it, so the four are convex), every other triangle into three.
 * Every edge but a pair's diagonal is split, so the mesh is conforming.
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

/* One split's work: the triangles' edges sorted (E), the middle node of
 * edge j of triangle t (mid[3t + j], -1 for a pair's diagonal) and the
 * pairing (mate[t], -1 if none). */
typedef struct net_work {
  net_edge *E;
  int32_t *mid, *mate;
} net_work;

/* Corners of the quad of triangle t and its mate n across t's edge j
 * (counter-clockwise: a, d, b, c as aq_quad.c's build_quads makes it). */
static void pair_quad(const aq_mesh2d *m, int32_t t, int j, int32_t n, int32_t q[4]) {
  const int32_t *ct = m->conn + 4 * t;
  int32_t a = ct[j], b = ct[(j + 1) % 3], d = -1;
  for (int k = 0; k < 3; k++)
    if (m->conn[4 * n + k] != a && m->conn[4 * n + k] != b) d = m->conn[4 * n + k];
  q[0] = a, q[1] = d, q[2] = b, q[3] = ct[(j + 2) % 3];
}

/* Greedy pairing over the sorted edges: each interior edge of two
 * triangles of one domain, in the edges' order, pairs them if both are
 * free and their quad has a scaled Jacobian of AQ_QUAD_NET_PAIR_SJ or
 * more; its two mid entries become -1. */
static void pair_up(aq_q_ctx *ctx, int32_t nt, net_work *w) {
  const aq_mesh2d *m = ctx->m;
  for (int32_t t = 0; t < nt; t++) w->mate[t] = -1;
  for (int32_t i = 0; i + 1 < 3 * nt; i++) {
    const net_edge *e = w->E + i, *f = w->E + i + 1;
    if (e->a != f->a || e->b != f->b || (i + 2 < 3 * nt && e[2].a == e->a && e[2].b == e->b)) continue;
    int32_t t = e->t / 3, n = f->t / 3;
    if (w->mate[t] >= 0 || w->mate[n] >= 0 || m->elem_domain[t] != m->elem_domain[n] ||
        aq_q_ctx_bnd_edge(ctx, e->a, e->b) >= 0)
      continue;
    int32_t q[4];
    pair_quad(m, t, e->t % 3, n, q);
    const double *x = m->xy;
    if (aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) < AQ_QUAD_NET_PAIR_SJ)
      continue;
    w->mate[t] = n, w->mate[n] = t;
    w->mid[e->t] = w->mid[f->t] = -1;
  }
}

/* Middle node of every edge that is not a pair's diagonal. */
static aq_status add_mids(aq_q_ctx *ctx, int32_t nt, net_work *w) {
  aq_mesh2d *m = ctx->m;
  aq_status s = AQ_OK;
  for (int32_t i = 0; s == AQ_OK && i < 3 * nt;) {
    int32_t k = i, v = -1;
    if (w->mid[w->E[i].t] != -1) s = aq_q_add_edge_mid(ctx, w->E[i].a, w->E[i].b, &v);
    if (s == AQ_OK && v >= 0 && ctx->tpts) ctx->tpts[m->elem_domain[w->E[i].t / 3]]++;
    while (k < 3 * nt && w->E[k].a == w->E[i].a && w->E[k].b == w->E[i].b) {
      if (w->mid[w->E[k].t] != -1) w->mid[w->E[k].t] = v;
      k++;
    }
    i = k;
  }
  return s;
}

/* The middle node of edge u-v of triangle t. */
static int32_t mid_of(const aq_mesh2d *m, const net_work *w, int32_t t, int32_t u, int32_t v) {
  const int32_t *c = m->conn + 4 * t;
  for (int j = 0; j < 3; j++) {
    int32_t a = c[j], b = c[(j + 1) % 3];
    if ((a == u && b == v) || (a == v && b == u)) return w->mid[3 * t + j];
  }
  return -1;
}

/* The split of polygon p (n corners, 3 or 4, counter-clockwise; pm[i]
 * the middle of edge p[i]-p[i+1]) around a new node at its vertex
 * centroid: n quads into conn/dom at *ne. */
static aq_status split_poly(aq_q_ctx *ctx, const int32_t *p, const int32_t *pm, int n, int32_t dom,
                            int32_t *conn, int32_t *edom, int32_t *ne) {
  aq_mesh2d *m = ctx->m;
  double g[2] = {0.0, 0.0}, sp = 0.0;
  for (int i = 0; i < n; i++) {
    g[0] += m->xy[2 * p[i]] / n;
    g[1] += m->xy[2 * p[i] + 1] / n;
    sp += m->spacing[p[i]] / n;
  }
  int32_t c = -1;
  aq_status s = aq_q_add_node(m, g, AQ_NODE_INTERIOR, -1, 0.0, sp, &c);
  if (s != AQ_OK) return s;
  if (ctx->tpts) ctx->tpts[dom]++;
  for (int i = 0; i < n; i++) {
    int32_t *q = conn + 4 * (*ne);
    q[0] = p[i], q[1] = pm[i], q[2] = c, q[3] = pm[(i + n - 1) % n];
    edom[(*ne)++] = dom;
  }
  return AQ_OK;
}

/* Every pair into four quads, every other triangle into three. */
static aq_status build(aq_q_ctx *ctx, int32_t nt, const net_work *w, int32_t *conn, int32_t *edom,
                       int32_t *ne) {
  aq_mesh2d *m = ctx->m;
  aq_status s = AQ_OK;
  *ne = 0;
  for (int32_t t = 0; s == AQ_OK && t < nt; t++) {
    int32_t n = w->mate[t], p[4] = {-1, -1, -1, -1}, pm[4];
    if (n >= 0 && n < t) continue;
    int k = n < 0 ? 3 : 4;
    if (n < 0) memcpy(p, m->conn + 4 * t, 3 * sizeof *p);
    for (int j = 0; n >= 0 && j < 3; j++)
      if (w->mid[3 * t + j] == -1) pair_quad(m, t, j, n, p);
    if (p[0] < 0 || p[1] < 0) return AQ_ERR_INTERNAL;
    for (int i = 0; i < k; i++) {
      int32_t u = p[i], v = p[(i + 1) % k];
      pm[i] = mid_of(m, w, t, u, v);
      if (pm[i] < 0 && n >= 0) pm[i] = mid_of(m, w, n, u, v);
      if (pm[i] < 0) return AQ_ERR_INTERNAL;
    }
    s = split_poly(ctx, p, pm, k, m->elem_domain[t], conn, edom, ne);
  }
  return s;
}

aq_status aq_quad_net_split(aq_q_ctx *ctx, const aq_q_mesh_copy *tri) {
  aq_mesh2d *m = ctx->m;
  aq_status s = aq_q_mesh_restore(tri, m);
  ctx->topo.valid = 0;
  if (s != AQ_OK) return s;
  int32_t nt = m->nelems, ne = 0;
  for (int32_t t = 0; t < nt; t++)
    if (m->conn[4 * t] < 0 || m->conn[4 * t + 3] >= 0) return AQ_ERR_INTERNAL;
  net_work w;
  w.E = aq_big_alloc(((size_t)3 * nt + 1) * sizeof *w.E);
  w.mid = aq_big_alloc(((size_t)3 * nt + 1) * sizeof *w.mid);
  w.mate = aq_big_alloc(((size_t)nt + 1) * sizeof *w.mate);
  int32_t *conn = aq_big_alloc(((size_t)12 * nt + 4) * sizeof *conn);
  int32_t *edom = aq_big_alloc(((size_t)3 * nt + 1) * sizeof *edom);
  s = (w.E && w.mid && w.mate && conn && edom) ? AQ_OK : AQ_ERR_NOMEM;
  for (int32_t t = 0; s == AQ_OK && t < nt; t++)
    for (int j = 0; j < 3; j++) {
      int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % 3];
      w.E[3 * t + j] = (net_edge){a < b ? a : b, a < b ? b : a, 3 * t + j};
      w.mid[3 * t + j] = 0;
    }
  if (s == AQ_OK) {
    qsort(w.E, (size_t)3 * nt, sizeof *w.E, cmp_edge);
    pair_up(ctx, nt, &w);
    s = add_mids(ctx, nt, &w);
  }
  if (s == AQ_OK) s = build(ctx, nt, &w, conn, edom, &ne);
  if (s == AQ_OK && m->cap_elems < ne) s = aq_mesh2d_reserve(m, m->cap_nodes, ne + 16);
  if (s == AQ_OK) {
    memcpy(m->conn, conn, (size_t)4 * ne * sizeof *conn);
    memcpy(m->elem_domain, edom, (size_t)ne * sizeof *edom);
    m->nelems = ne;
  }
  free(w.E);
  free(w.mid);
  free(w.mate);
  free(conn);
  free(edom);
  return s;
}
