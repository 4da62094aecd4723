/* aq_quad_pairs.c -- the triangle-pairing state (aq_quad_pairs_internal.h). */
#include "aq_quad_pairs_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Triangle adjacency: the shared topology's neighbours (aq_quad_topo.c),
 * packed into 3 slots per triangle. */
static aq_status build_adjacency(aq_qt *c) {
  int32_t *nb4 = NULL;
  aq_status s = aq_q_adjacency(c->m, &nb4);
  if (s != AQ_OK) return s;
  for (int32_t t = 0; t < c->nt; t++)
    for (int j = 0; j < 3; j++) c->nbr[3 * t + j] = nb4[4 * t + j];
  free(nb4);
  return AQ_OK;
}

void aq_qt_mark_bnode(aq_qt *c, int32_t t) {
  const int32_t *q = c->m->conn + 4 * t;
  const int8_t *kind = c->m->node_kind;
  c->bnode[t] = kind[q[0]] != AQ_NODE_INTERIOR || kind[q[1]] != AQ_NODE_INTERIOR ||
                kind[q[2]] != AQ_NODE_INTERIOR;
}

aq_status aq_qt_init(aq_qt *c, const aq_q_ctx *ctx) {
  aq_mesh2d *m = ctx->m;
  memset(c, 0, sizeof *c);
  c->m = m;
  c->bnd = ctx->bnd;
  c->bix = &ctx->bix;
  c->nt = m->nelems;
  size_t nt = (size_t)c->nt + 1;
  c->nbr = aq_big_alloc(3 * nt * sizeof *c->nbr);
  c->open = aq_big_alloc(3 * nt);
  c->bnode = aq_big_alloc(nt);
  c->mate = aq_big_alloc(nt * sizeof *c->mate);
  c->stamp = aq_big_calloc(nt, sizeof *c->stamp);
  c->prev = aq_big_alloc(nt * sizeof *c->prev);
  c->via = aq_big_alloc(nt * sizeof *c->via);
  c->queue = aq_big_alloc(nt * sizeof *c->queue);
  c->pq = aq_big_alloc(3 * nt * sizeof *c->pq);
  c->moves = calloc((size_t)m->ndomains + 1, sizeof *c->moves);
  if (!c->nbr || !c->open || !c->bnode || !c->mate || !c->stamp || !c->prev || !c->via ||
      !c->queue || !c->pq || !c->moves)
    return AQ_ERR_NOMEM;
  aq_status s = build_adjacency(c);
  if (s != AQ_OK) return s;
  for (size_t i = 0; i < 3 * nt; i++) c->pq[i] = NAN;
  for (int32_t t = 0; t < c->nt; t++) {
    c->mate[t] = -1;
    aq_qt_mark_bnode(c, t);
    for (int j = 0; j < 3; j++) {
      int32_t n = c->nbr[3 * t + j];
      int ok = n >= 0 && m->elem_domain[n] == m->elem_domain[t];
      if (ok) {
        int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % 3];
        if (aq_q_bnd_edge(c->bix, m->nbnodes, a, b) >= 0) ok = 0;
      }
      c->open[3 * t + j] = (uint8_t)ok;
    }
  }
  return AQ_OK;
}

void aq_qt_free(aq_qt *c) {
  free(c->nbr);
  free(c->open);
  free(c->bnode);
  free(c->mate);
  free(c->stamp);
  free(c->prev);
  free(c->via);
  free(c->queue);
  free(c->pq);
  free(c->moves);
  memset(c, 0, sizeof *c);
}

static double pair_quality_now(const aq_qt *c, int32_t t, int j) {
  int32_t n = c->nbr[3 * t + j];
  if (n < 0) return -2.0;
  const int32_t *ct = c->m->conn + 4 * t;
  int32_t a = ct[j], b = ct[(j + 1) % 3], cc = ct[(j + 2) % 3], dd = -1;
  for (int i = 0; i < 3; i++) {
    int32_t v = c->m->conn[4 * n + i];
    if (v != a && v != b) dd = v;
  }
  const double *x = c->m->xy;
  /* a corner at a node that cannot move freely must not be (nearly)
   * straight or reflex: smoothing could never repair it */
  const int32_t q[4] = {a, dd, b, cc};
  if (aq_q_quad_flat_corner_bix(c->m, c->bix, q) >= 0) return AQ_QUAD_INVALID;
  return aq_quad_scaled_jacobian(x + 2 * a, x + 2 * dd, x + 2 * b, x + 2 * cc);
}

double aq_qt_pair_quality(const aq_qt *c, int32_t t, int j) {
  double *q = c->pq + 3 * t + j;
  if (isnan(*q)) *q = pair_quality_now(c, t, j);
  return *q;
}

void aq_qt_forget(aq_qt *c, int32_t t) {
  for (int k = 0; k < 3; k++) {
    c->pq[3 * t + k] = NAN;
    int32_t n = c->nbr[3 * t + k];
    if (n < 0) continue;
    for (int l = 0; l < 3; l++)
      if (c->nbr[3 * n + l] == t) c->pq[3 * n + l] = NAN;
  }
}
