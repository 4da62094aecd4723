/* aq_quad_front.c -- triangle adjacency and the advancing-front initial
 * combination of triangles into quads (first quad stage).
 *
 * The first front is made of the constrained edges (mesh boundary,
 * interfaces, boundary edges of aq_boundary, edges between domains).
 * Each layer pairs triangles touching the current front with, in this
 * order: (a) a triangle with two front edges and its only candidate;
 * (b) two adjacent triangles whose front edges meet at a node; (c) a
 * triangle with one front edge and the better (scaled Jacobian) of its
 * two candidates.  The next front is the boundary of what is unpaired.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_internal.h"

int32_t aq_q_bnd_edge(const aq_boundary *bnd, const int32_t *bstart,
                      const int32_t *blist, int32_t nbnodes, int32_t a, int32_t b) {
  if (!bnd || !bstart || a < 0 || b < 0 || a >= nbnodes || b >= nbnodes) return -1;
  if (a >= bnd->nnodes || b >= bnd->nnodes) return -1;
  for (int32_t k = bstart[a]; k < bstart[a + 1]; k++) {
    int32_t e = blist[k];
    int32_t p = bnd->edge[2 * e], q = bnd->edge[2 * e + 1];
    if ((p == a && q == b) || (p == b && q == a)) return e;
  }
  return -1;
}

aq_status aq_q_bnd_csr(const aq_boundary *bnd, int32_t **bstart, int32_t **blist) {
  *bstart = NULL;
  *blist = NULL;
  if (!bnd || bnd->nedges <= 0) return AQ_OK;
  int32_t nb = bnd->nnodes;
  int32_t *st = aq_big_calloc((size_t)nb + 1, sizeof *st);
  int32_t *li = aq_big_alloc((size_t)(2 * bnd->nedges) * sizeof *li);
  int32_t *cnt = aq_big_calloc((size_t)nb + 1, sizeof *cnt);
  if (!st || !li || !cnt) {
    free(st);
    free(li);
    free(cnt);
    return AQ_ERR_NOMEM;
  }
  for (int32_t e = 0; e < bnd->nedges; e++) {
    st[bnd->edge[2 * e] + 1]++;
    st[bnd->edge[2 * e + 1] + 1]++;
  }
  for (int32_t v = 0; v < nb; v++) st[v + 1] += st[v];
  for (int32_t e = 0; e < bnd->nedges; e++)
    for (int k = 0; k < 2; k++) {
      int32_t v = bnd->edge[2 * e + k];
      li[st[v] + cnt[v]++] = e;
    }
  free(cnt);
  *bstart = st;
  *blist = li;
  return AQ_OK;
}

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

aq_status aq_qt_init(aq_qt *c, aq_mesh2d *m, const aq_boundary *bnd) {
  memset(c, 0, sizeof *c);
  c->m = m;
  c->bnd = bnd;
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
  if (aq_q_bnd_csr(bnd, &c->bstart, &c->blist) != AQ_OK) return AQ_ERR_NOMEM;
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
        if (aq_q_bnd_edge(bnd, c->bstart, c->blist, m->nbnodes, a, b) >= 0) ok = 0;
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
  free(c->bstart);
  free(c->blist);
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
  if (aq_q_quad_flat_corner(c->m, q) >= 0) return AQ_QUAD_INVALID;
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

/* 1 if edge j of unpaired triangle t lies on the front (the boundary of
 * the unpaired region, or a constrained edge). */
static int is_front(const aq_qt *c, int32_t t, int j) {
  if (!c->open[3 * t + j]) return 1;
  return c->mate[c->nbr[3 * t + j]] >= 0;
}

static void pair(aq_qt *c, int32_t t, int32_t n) {
  c->mate[t] = n;
  c->mate[n] = t;
}

/* Can t be paired across edge j now? */
static int can_pair(const aq_qt *c, int32_t t, int j) {
  return c->open[3 * t + j] && c->mate[c->nbr[3 * t + j]] < 0;
}

/* Front mask of unpaired t (bit j: edge j on the front); 0 when t has no
 * open edge left (then it cannot be paired in this stage). */
static uint8_t front_mask(const aq_qt *c, int32_t t) {
  uint8_t f = 0;
  int any_open = 0;
  for (int j = 0; j < 3; j++) {
    if (is_front(c, t, j)) f |= (uint8_t)(1u << j);
    else any_open = 1;
  }
  return any_open ? f : 0;
}

void aq_quad_front_combine(aq_qt *c) {
  int32_t nt = c->nt;
  uint8_t *fmask = aq_big_calloc((size_t)nt + 1, 1); /* front edges at layer start */
  int32_t *list = c->queue, *next = c->prev;
  if (!fmask) return; /* residual movement pairs everything instead */
  int32_t nl = 0;
  for (int32_t t = 0; t < nt; t++) {
    fmask[t] = front_mask(c, t);
    if (fmask[t]) list[nl++] = t;
  }
  while (nl > 0) {
    int32_t made = 0;
    /* (a) two front edges: the third edge is the only candidate */
    for (int32_t i = 0; i < nl; i++) {
      int32_t t = list[i];
      uint8_t f = fmask[t];
      if (c->mate[t] >= 0 || (f != 3 && f != 5 && f != 6)) continue;
      int j = (f == 3) ? 2 : (f == 5) ? 1 : 0;
      if (can_pair(c, t, j) && aq_qt_pair_quality(c, t, j) > AQ_QUAD_QMIN) {
        pair(c, t, c->nbr[3 * t + j]);
        made++;
      }
    }
    /* (b) two adjacent triangles, each with one front edge, the two
     * front edges sharing a node */
    for (int32_t i = 0; i < nl; i++) {
      int32_t t = list[i];
      uint8_t f = fmask[t];
      if (c->mate[t] >= 0 || (f != 1 && f != 2 && f != 4)) continue;
      int fj = (f == 1) ? 0 : (f == 2) ? 1 : 2;
      int best = -1;
      double bq = -10.0;
      for (int j = 0; j < 3; j++) {
        if (j == fj || !can_pair(c, t, j)) continue;
        int32_t n = c->nbr[3 * t + j];
        uint8_t g = fmask[n];
        if (g != 1 && g != 2 && g != 4) continue;
        int gj = (g == 1) ? 0 : (g == 2) ? 1 : 2;
        const int32_t *ct = c->m->conn + 4 * t, *cn = c->m->conn + 4 * n;
        int32_t t0 = ct[fj], t1 = ct[(fj + 1) % 3];
        int32_t n0 = cn[gj], n1 = cn[(gj + 1) % 3];
        if (t0 != n0 && t0 != n1 && t1 != n0 && t1 != n1) continue;
        double q = aq_qt_pair_quality(c, t, j);
        if (q > bq) {
          bq = q;
          best = j;
        }
      }
      if (best >= 0 && bq > AQ_QUAD_QMIN) {
        pair(c, t, c->nbr[3 * t + best]);
        made++;
      }
    }
    /* (c) one front edge: better of the two candidates */
    for (int32_t i = 0; i < nl; i++) {
      int32_t t = list[i];
      if (c->mate[t] >= 0) continue;
      int best = -1;
      double bq = -10.0;
      for (int j = 0; j < 3; j++) {
        if (!can_pair(c, t, j)) continue;
        double q = aq_qt_pair_quality(c, t, j);
        if (q > bq) {
          bq = q;
          best = j;
        }
      }
      if (best >= 0 && bq > AQ_QUAD_QMIN) {
        pair(c, t, c->nbr[3 * t + best]);
        made++;
      }
    }
    if (made == 0) break;
    /* next front: boundary of the unpaired region near this layer */
    c->cur++;
    int32_t nn = 0;
    for (int32_t i = 0; i < nl; i++) {
      int32_t t = list[i];
      int32_t cand[6];
      int nc = 0;
      if (c->mate[t] < 0) {
        cand[nc++] = t;
      } else {
        int32_t mt = c->mate[t];
        for (int j = 0; j < 3; j++) {
          if (c->nbr[3 * t + j] >= 0) cand[nc++] = c->nbr[3 * t + j];
          if (c->nbr[3 * mt + j] >= 0) cand[nc++] = c->nbr[3 * mt + j];
        }
      }
      for (int k = 0; k < nc; k++) {
        int32_t n = cand[k];
        if (c->mate[n] >= 0 || c->stamp[n] == c->cur) continue;
        c->stamp[n] = c->cur;
        fmask[n] = front_mask(c, n);
        if (fmask[n]) next[nn++] = n;
      }
    }
    int32_t *tmp = list;
    list = next;
    next = tmp;
    nl = nn;
  }
  free(fmask);
}
