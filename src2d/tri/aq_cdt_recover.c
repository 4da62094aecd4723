/* aq_cdt_recover.c -- boundary edges made edges of the triangulation by
 * flips (never by new points: the boundary's parity must not change),
 * and domain marking by flood fill that never crosses a boundary edge. */
#include <stdlib.h>

#include "aq_boundary.h"
#include "aq_predicates.h"
#include "aq_tri_internal.h"

/* Mark the existing edge handle h (and its twin) constrained. */
static void set_constrained(aq_cdt *c, int32_t h) {
  c->tf[h / 3] |= (uint8_t)(1 << (h % 3));
  int32_t n = c->tn[h];
  if (n >= 0) c->tf[n / 3] |= (uint8_t)(1 << (n % 3));
}

/* Push the edge (u, v) on the crossing list. */
static int push_pair(int32_t **q, int32_t *cap, int32_t *n, int32_t u, int32_t v) {
  if (*n + 2 > *cap) {
    int32_t want = *cap * 2 + 64;
    int32_t *p = realloc(*q, sizeof(int32_t) * (size_t)want);
    if (!p) return 0;
    *q = p;
    *cap = want;
  }
  (*q)[(*n)++] = u;
  (*q)[(*n)++] = v;
  return 1;
}

/* Collect the edges crossed by segment a-b into *q (pairs of vertices).
 * Returns AQ_OK, AQ_ERR_MESH if a vertex lies on the open segment, or
 * AQ_ERR_NOMEM. */
static aq_status collect_crossings(aq_cdt *c, int32_t a, int32_t b, int32_t **q,
                                   int32_t *cap, int32_t *nq) {
  const double *xy = c->xy;
  const double *pa = xy + 2 * a, *pb = xy + 2 * b;
  *nq = 0;
  /* find the triangle around a whose far edge the segment crosses */
  int32_t t0 = c->vtri[a], t = t0;
  int i = c->tv[3 * t] == a ? 0 : c->tv[3 * t + 1] == a ? 1 : 2;
  int32_t guard = c->nt + 3, cross_h = -1;
  do {
    int32_t v1 = c->tv[3 * t + aq_cdt_nextv(i)], v2 = c->tv[3 * t + aq_cdt_prevv(i)];
    double o1 = aq_orient2d_inline(pa, pb, xy + 2 * v1);
    double o2 = aq_orient2d_inline(pa, pb, xy + 2 * v2);
    if (o1 == 0) {
      const double *p1 = xy + 2 * v1;
      if ((p1[0] - pa[0]) * (pb[0] - pa[0]) + (p1[1] - pa[1]) * (pb[1] - pa[1]) > 0)
        return AQ_ERR_MESH; /* v1 on the segment (v1 != b: edge missing) */
    }
    if (o1 < 0 && o2 > 0) {
      cross_h = 3 * t + aq_cdt_nextv(i); /* edge v1->v2 */
      break;
    }
    int32_t n = c->tn[3 * t + aq_cdt_prevv(i)];
    if (n < 0) return AQ_ERR_MESH;
    t = n / 3;
    i = n % 3;
  } while (t != t0 && guard-- > 0);
  if (cross_h < 0) return AQ_ERR_MESH;
  /* walk along the segment; the crossed edge handle always runs from its
   * end right of a->b to its end left of it */
  guard = c->nt + 3;
  while (guard-- > 0) {
    int32_t u = c->tv[cross_h], v = c->tv[3 * (cross_h / 3) + aq_cdt_nextv(cross_h % 3)];
    if (!push_pair(q, cap, nq, u, v)) return AQ_ERR_NOMEM;
    int32_t n = c->tn[cross_h];
    if (n < 0) return AQ_ERR_MESH;
    int32_t s = n / 3, j = n % 3; /* s = (v, u, w) from edge j */
    int32_t w = c->tv[3 * s + aq_cdt_prevv(j)];
    if (w == b) return AQ_OK;
    double o = aq_orient2d_inline(pa, pb, xy + 2 * w);
    if (o == 0) return AQ_ERR_MESH; /* w on the segment */
    cross_h = o > 0 ? 3 * s + aq_cdt_nextv(j)  /* u->w */
                    : 3 * s + aq_cdt_prevv(j); /* w->v */
  }
  return AQ_ERR_MESH;
}

/* Recover segment a-b by flipping the edges that cross it (Sloan's
 * queue: an edge whose quad is not strictly convex goes to the back). */
static aq_status recover_one(aq_cdt *c, int32_t a, int32_t b, int32_t **q, int32_t *cap) {
  int32_t nq = 0;
  aq_status st = collect_crossings(c, a, b, q, cap, &nq);
  if (st != AQ_OK) return st;
  const double *xy = c->xy;
  const double *pa = xy + 2 * a, *pb = xy + 2 * b;
  int32_t head = 0; /* pending pairs are [head, nq) */
  int64_t npairs = nq / 2;
  int64_t guard = 10000 + 100 * npairs * npairs;
  while (head < nq && guard-- > 0) {
    int32_t u = (*q)[head], v = (*q)[head + 1];
    head += 2;
    int32_t h = aq_cdt_find_edge(c, u, v);
    if (h < 0) return AQ_ERR_MESH;
    int32_t t = h / 3, e = h % 3;
    int32_t n = c->tn[h];
    if (n < 0 || (c->tf[t] & (1 << e))) return AQ_ERR_MESH; /* crosses a constraint */
    int32_t w1 = c->tv[3 * t + aq_cdt_prevv(e)];
    int32_t w2 = c->tv[3 * (n / 3) + aq_cdt_prevv(n % 3)];
    /* strictly convex quad: w1-w2 separates u and v */
    double ou = aq_orient2d_inline(xy + 2 * w1, xy + 2 * w2, xy + 2 * u);
    double ov = aq_orient2d_inline(xy + 2 * w1, xy + 2 * w2, xy + 2 * v);
    if (!((ou > 0 && ov < 0) || (ou < 0 && ov > 0))) {
      if (!push_pair(q, cap, &nq, u, v)) return AQ_ERR_NOMEM;
    } else {
      aq_cdt_flip(c, t, e);
      if (!(w1 == a || w1 == b || w2 == a || w2 == b)) {
        double o1 = aq_orient2d_inline(pa, pb, xy + 2 * w1), o2 = aq_orient2d_inline(pa, pb, xy + 2 * w2);
        if ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0))
          if (!push_pair(q, cap, &nq, w1, w2)) return AQ_ERR_NOMEM;
      }
    }
    if (head > 4096 && head > nq / 2) {
      for (int32_t k = head; k < nq; k++) (*q)[k - head] = (*q)[k];
      nq -= head;
      head = 0;
    }
  }
  return aq_cdt_find_edge(c, a, b) >= 0 ? AQ_OK : AQ_ERR_MESH;
}

aq_status aq_cdt_constrain_edge(aq_cdt *c, int32_t a, int32_t b) {
  int32_t *q = NULL, cap = 0;
  aq_status st = AQ_OK;
  int32_t h = aq_cdt_find_edge(c, a, b);
  if (h < 0) {
    st = recover_one(c, a, b, &q, &cap);
    h = aq_cdt_find_edge(c, a, b);
  }
  free(q);
  if (st == AQ_OK && h < 0) st = AQ_ERR_MESH;
  if (st == AQ_OK) set_constrained(c, h);
  return st;
}

aq_status aq_cdt_recover(aq_cdt *c, const aq_boundary *b, aq_diag *d) {
  int32_t *q = NULL, cap = 0;
  aq_status st = AQ_OK;
  for (int32_t k = 0; k < b->nedges; k++) {
    int32_t u = b->edge[2 * k], v = b->edge[2 * k + 1];
    int32_t h = aq_cdt_find_edge(c, u, v);
    if (h < 0) {
      st = recover_one(c, u, v, &q, &cap);
      if (st == AQ_OK) h = aq_cdt_find_edge(c, u, v);
      if (st != AQ_OK || h < 0) {
        if (st == AQ_OK) st = AQ_ERR_MESH;
        if (st == AQ_ERR_MESH)
          aq_diag_set(d, st, NULL, 0,
                      "boundary edge %d (nodes %d-%d) cannot be recovered: a boundary "
                      "node lies on it or boundary edges cross",
                      (int)k, (int)u, (int)v);
        break;
      }
    }
    set_constrained(c, h);
  }
  free(q);
  c->constrained = 1;
  return st;
}

aq_status aq_cdt_mark_domains(aq_cdt *c, const aq_boundary *b, aq_diag *d) {
  for (int32_t t = 0; t < c->nt; t++) c->tdom[t] = -1;
  for (int32_t k = 0; k < b->nedges; k++) {
    for (int side = 0; side < 2; side++) {
      int32_t dom = side == 0 ? b->edge_left[k] : b->edge_right[k];
      if (dom < 0) continue;
      int32_t u = b->edge[2 * k + side], v = b->edge[2 * k + 1 - side];
      int32_t h = aq_cdt_find_edge(c, u, v);
      if (h < 0)
        return aq_diag_set(d, AQ_ERR_MESH, NULL, 0, "boundary edge %d missing", (int)k);
      int32_t t0 = h / 3;
      if (c->tdom[t0] == dom) continue;
      if (c->tdom[t0] >= 0)
        return aq_diag_set(d, AQ_ERR_MESH, NULL, 0,
                           "domains %d and %d overlap near boundary edge %d",
                           (int)c->tdom[t0], (int)dom, (int)k);
      c->nstk = 0;
      c->tdom[t0] = dom;
      int32_t *stk = c->stk;
      if (c->cap_stk < 64) {
        int32_t *p = realloc(c->stk, sizeof(int32_t) * 64);
        if (!p) return AQ_ERR_NOMEM;
        c->stk = stk = p;
        c->cap_stk = 64;
      }
      stk[c->nstk++] = t0;
      while (c->nstk > 0) {
        int32_t t = c->stk[--c->nstk];
        const int32_t *tv = c->tv + 3 * t;
        if (tv[0] >= c->frame && tv[0] < c->frame + 3) goto open;
        if (tv[1] >= c->frame && tv[1] < c->frame + 3) goto open;
        if (tv[2] >= c->frame && tv[2] < c->frame + 3) goto open;
        for (int e = 0; e < 3; e++) {
          if (c->tf[t] & (1 << e)) continue;
          int32_t n = c->tn[3 * t + e];
          if (n < 0) goto open;
          int32_t s = n / 3;
          if (c->tdom[s] == dom) continue;
          if (c->tdom[s] >= 0)
            return aq_diag_set(d, AQ_ERR_MESH, NULL, 0,
                               "domains %d and %d touch without a boundary edge", (int)dom,
                               (int)c->tdom[s]);
          c->tdom[s] = dom;
          if (c->nstk >= c->cap_stk) {
            int32_t want = 2 * c->cap_stk;
            int32_t *p = realloc(c->stk, sizeof(int32_t) * (size_t)want);
            if (!p) return AQ_ERR_NOMEM;
            c->stk = p;
            c->cap_stk = want;
          }
          c->stk[c->nstk++] = s;
        }
      }
    }
  }
  return AQ_OK;
open:
  return aq_diag_set(d, AQ_ERR_MESH, NULL, 0,
                     "a domain is not closed by its boundary edges (it reaches the outside)");
}
