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
  c->threads = ctx->threads > 1 ? ctx->threads : 1;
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
    if (n < 0 || (c->par && c->m->elem_domain[n] != c->m->elem_domain[t])) continue;
    for (int l = 0; l < 3; l++)
      if (c->nbr[3 * n + l] == t) c->pq[3 * n + l] = NAN;
  }
}

/* An edge side across an interface: its nodes (lower first), triangle
 * and edge. */
typedef struct qt_half {
  int32_t a, b, t, j;
} qt_half;

static int half_cmp(const void *pa, const void *pb) {
  const qt_half *x = pa, *y = pb;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  if (x->b != y->b) return x->b < y->b ? -1 : 1;
  return (x->t > y->t) - (x->t < y->t);
}

/* 1 if edge j of t is across an interface by c->nbr (the neighbour it
 * names may be out of date, but it is of the other domain still: a flip
 * keeps every triangle in its domain). */
static int across(const aq_qt *c, int32_t t, int j) {
  int32_t n = c->nbr[3 * t + j];
  return n >= 0 && c->m->elem_domain[n] != c->m->elem_domain[t];
}

/* The half-edges whose link a flip may have left out of date: the
 * interface edges of every flipped triangle (its links were copied from
 * the triangles it replaced) and, on the other side, the triangle its
 * link names if that one was not flipped (it still holds the edge: only
 * its own domain's flips change it); out: NULL to count. */
static size_t stale_halves(const aq_qt *c, qt_half *out) {
  const int32_t *conn = c->m->conn;
  size_t n = 0;
  for (int32_t t = 0; t < c->nt; t++) {
    if (!c->flipped[t]) continue;
    for (int j = 0; j < 3; j++) {
      if (!across(c, t, j)) continue;
      int32_t a = conn[4 * t + j], b = conn[4 * t + (j + 1) % 3], o = c->nbr[3 * t + j];
      qt_half k = {a < b ? a : b, a < b ? b : a, t, j};
      if (out) out[n] = k;
      n++;
      if (c->flipped[o]) continue; /* (it is in the list by itself) */
      for (int l = 0; l < 3; l++)
        if (conn[4 * o + l] == b && conn[4 * o + (l + 1) % 3] == a) {
          k.t = o;
          k.j = l;
          if (out) out[n] = k;
          n++;
        }
    }
  }
  return n;
}

aq_status aq_qt_relink_interfaces(aq_qt *c) {
  int any = 0;
  for (int32_t t = 0; t < c->nt && !any; t++) any = c->flipped[t];
  if (!any) return AQ_OK; /* (nothing left undone) */
  size_t nh = stale_halves(c, NULL);
  qt_half *h = aq_big_alloc(sizeof *h * (nh + 1));
  if (!h) return AQ_ERR_NOMEM;
  stale_halves(c, h);
  qsort(h, nh, sizeof *h, half_cmp);
  /* each edge's sides, one per domain (the other side's triangle may
   * have been named twice) */
  for (size_t i = 0, e; i < nh; i = e) {
    for (e = i + 1; e < nh && h[e].a == h[i].a && h[e].b == h[i].b; e++) continue;
    size_t o = i + 1;
    while (o < e && h[o].t == h[i].t) o++;
    if (o == e) continue;
    c->nbr[3 * h[i].t + h[i].j] = h[o].t;
    c->nbr[3 * h[o].t + h[o].j] = h[i].t;
  }
  free(h);
  /* the qualities aq_qt_forget left across (c->par) */
  for (int32_t t = 0; t < c->nt; t++) {
    if (!c->flipped[t]) continue;
    for (int k = 0; k < 3; k++) {
      if (!across(c, t, k)) continue;
      int32_t n = c->nbr[3 * t + k];
      for (int l = 0; l < 3; l++)
        if (c->nbr[3 * n + l] == t) c->pq[3 * n + l] = NAN;
    }
  }
  return AQ_OK;
}
