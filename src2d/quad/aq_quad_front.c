/* aq_quad_front.c -- the advancing-front initial
 * combination of triangles into quads (first quad stage).
 *
 * The first front is made of the constrained edges (mesh boundary,
 * interfaces, boundary edges of aq_boundary, edges between domains).
 * Each layer pairs triangles touching the current front with, in this
 * order: (a) a triangle with two front edges and its only candidate;
 * (b) two adjacent triangles whose front edges meet at a node; (c) a
 * triangle with one front edge and the better (scaled Jacobian) of its
 * two candidates.  The next front is the boundary of what is unpaired.
 * (The pairing state, aq_qt, is in aq_quad_pairs.c.)
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_front_internal.h"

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

aq_status aq_quad_front_combine(aq_qt *c) {
  int32_t nt = c->nt;
  uint8_t *fmask = aq_big_calloc((size_t)nt + 1, 1); /* front edges at layer start */
  int32_t *list = c->queue, *next = c->prev;
  if (!fmask) return AQ_ERR_NOMEM;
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
  return AQ_OK;
}
