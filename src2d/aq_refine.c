/* aq_refine.c -- interior points by frontal Delaunay refinement (after
 * Rebay 1993).
 *
 * A triangle is "accepted" when its circumradius is close to that of an
 * equilateral triangle of the local spacing.  Boundary edges and accepted
 * triangles form the front; an unaccepted triangle on the front gets a
 * new point on the perpendicular bisector of its front edge, at the
 * distance that makes an equilateral triangle of the local spacing, but
 * never beyond the triangle's circumcentre (so the triangle is always
 * destroyed by the insertion).  The front is served first come, first
 * served (Rebay takes the largest triangle first; FIFO order gave the same
 * quality here and keeps memory access local).  The spacing of a new
 * point is interpolated linearly in the triangle that contains it.  A
 * point that falls behind a boundary edge, or nearer than 0.4 spacing to
 * one, is refused and its triangle accepted as it is. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aq_predicates.h"
#include "aq_tri_internal.h"

/* A triangle is accepted when R * sqrt(3) / h < AQ_RHO_ACCEPT. */
#define AQ_RHO_ACCEPT 1.40
/* A new point nearer than this fraction of its spacing to a boundary
 * edge is refused. */
#define AQ_MIN_DIST_BOUNDARY 0.40

/* The front: a FIFO ring of (triangle, stamp).  Points are created next
 * to the triangle that asked for them, so serving the front in order of
 * arrival advances it layer by layer and keeps memory access local. */
typedef struct front_item {
  int32_t t;
  uint32_t stamp;
} front_item;

typedef struct front_queue {
  front_item *a;
  int64_t head, n, cap; /* items a[(head + i) % cap], i < n */
} front_queue;

static int front_push(front_queue *hp, int32_t t, uint32_t stamp) {
  if (hp->n >= hp->cap) {
    int64_t want = hp->cap * 2 + 4096;
    front_item *p = malloc(sizeof(front_item) * (size_t)want);
    if (!p) return 0;
    for (int64_t i = 0; i < hp->n; i++) p[i] = hp->a[(hp->head + i) % hp->cap];
    free(hp->a);
    hp->a = p;
    hp->head = 0;
    hp->cap = want;
  }
  int64_t i = hp->head + hp->n++;
  if (i >= hp->cap) i -= hp->cap;
  hp->a[i].t = t;
  hp->a[i].stamp = stamp;
  return 1;
}

static front_item front_pop(front_queue *hp) {
  front_item top = hp->a[hp->head];
  if (++hp->head == hp->cap) hp->head = 0;
  hp->n--;
  return top;
}

/* rho^2 where rho = R sqrt(3) / h of triangle t (h: mean of its
 * vertices' spacing): 1 for an equilateral triangle of side h. */
static double tri_rho2(const aq_cdt *c, int32_t t) {
  const int32_t *v = c->tv + 3 * t;
  const double *a = c->xy + 2 * v[0], *b = c->xy + 2 * v[1], *p = c->xy + 2 * v[2];
  double abx = b[0] - a[0], aby = b[1] - a[1];
  double bcx = p[0] - b[0], bcy = p[1] - b[1];
  double cax = a[0] - p[0], cay = a[1] - p[1];
  double area2 = aby * cax - abx * cay; /* cross(ab, ac) */
  double l2 = (abx * abx + aby * aby) * (bcx * bcx + bcy * bcy) * (cax * cax + cay * cay);
  double h = (c->h[v[0]] + c->h[v[1]] + c->h[v[2]]) * (1.0 / 3.0);
  if (!(area2 > 0)) return 1e300;
  /* R^2 = l2 / (4 area2^2), rho^2 = 3 R^2 / h^2 */
  return 0.75 * l2 / (area2 * area2 * h * h);
}

/* Is triangle t (not accepted) on the front? */
static int on_front(const aq_cdt *c, int32_t t) {
  if (c->tf[t] & AQ_TF_CMASK) return 1;
  for (int e = 0; e < 3; e++) {
    int32_t n = c->tn[3 * t + e];
    if (n >= 0 && (c->tf[n / 3] & AQ_TF_ACCEPT)) return 1;
  }
  return 0;
}

/* Queue t if it is a domain triangle, not accepted, not queued, on the
 * front. */
static int consider(aq_cdt *c, front_queue *hp, int32_t t) {
  if (c->tdom[t] < 0 || (c->tf[t] & (AQ_TF_ACCEPT | AQ_TF_HEAP | AQ_TF_DEAD))) return 1;
  if (!on_front(c, t)) return 1;
  c->tf[t] |= AQ_TF_HEAP;
  return front_push(hp, t, c->tstamp[t]);
}

/* Accept t and queue its neighbours that now lie on the front. */
static int accept_tri(aq_cdt *c, front_queue *hp, int32_t t) {
  c->tf[t] |= AQ_TF_ACCEPT;
  for (int e = 0; e < 3; e++) {
    int32_t n = c->tn[3 * t + e];
    if (n >= 0 && !consider(c, hp, n / 3)) return 0;
  }
  return 1;
}

/* Circumcentre of triangle t (floating point: used for placement only). */
static void circumcentre(const aq_cdt *c, int32_t t, double cc[2]) {
  const int32_t *v = c->tv + 3 * t;
  const double *a = c->xy + 2 * v[0], *b = c->xy + 2 * v[1], *p = c->xy + 2 * v[2];
  double bx = b[0] - a[0], by = b[1] - a[1], cx = p[0] - a[0], cy = p[1] - a[1];
  double dd = 2.0 * (bx * cy - by * cx);
  double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  cc[0] = a[0] + (cy * b2 - by * c2) / dd;
  cc[1] = a[1] + (bx * c2 - cx * b2) / dd;
}

/* The new point for front triangle t; 0 if t has no front edge. */
static int frontal_point(const aq_cdt *c, int32_t t, double x[2]) {
  double cc[2];
  circumcentre(c, t, cc);
  const int32_t *v = c->tv + 3 * t;
  double best_q = -1e300, best[2] = {0, 0};
  int found = 0;
  for (int e = 0; e < 3; e++) {
    int32_t n = c->tn[3 * t + e];
    int front = ((c->tf[t] >> e) & 1) || (n >= 0 && (c->tf[n / 3] & AQ_TF_ACCEPT));
    if (!front) continue;
    int32_t ia = v[e], ib = v[aq_cdt_nextv(e)];
    const double *a = c->xy + 2 * ia, *b = c->xy + 2 * ib;
    double lx = b[0] - a[0], ly = b[1] - a[1];
    double len = sqrt(lx * lx + ly * ly);
    double nx = -ly / len, ny = lx / len; /* inward (left) normal */
    double mx = 0.5 * (a[0] + b[0]), my = 0.5 * (a[1] + b[1]);
    double q = (cc[0] - mx) * nx + (cc[1] - my) * ny;
    double hm = 0.5 * (c->h[ia] + c->h[ib]);
    double r = fmax(hm * 0.5773502691896258, 0.5 * len);
    double d = r + sqrt(fmax(r * r - 0.25 * len * len, 0.0));
    if (q > 0.05 * len) {
      if (d > q) d = q;
    } else {
      /* circumcentre behind the edge: stay well inside the circumcircle,
       * which meets the bisector at distance q + R */
      double rr = sqrt((cc[0] - a[0]) * (cc[0] - a[0]) + (cc[1] - a[1]) * (cc[1] - a[1]));
      double lim = 0.5 * (q + rr);
      if (d > lim) d = lim;
    }
    if (q / len > best_q) {
      best_q = q / len;
      best[0] = mx + d * nx;
      best[1] = my + d * ny;
      found = 1;
    }
  }
  x[0] = best[0];
  x[1] = best[1];
  return found;
}

/* Spacing at p interpolated linearly in triangle t. */
static double interp_h(const aq_cdt *c, int32_t t, const double p[2]) {
  const int32_t *v = c->tv + 3 * t;
  const double *a = c->xy + 2 * v[0], *b = c->xy + 2 * v[1], *q = c->xy + 2 * v[2];
  double det = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
  double l1 = ((p[0] - a[0]) * (q[1] - a[1]) - (p[1] - a[1]) * (q[0] - a[0])) / det;
  double l2 = ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / det;
  if (!(l1 >= 0)) l1 = 0;
  if (!(l2 >= 0)) l2 = 0;
  if (l1 + l2 > 1) {
    double s = l1 + l2;
    l1 /= s;
    l2 /= s;
  }
  return (1 - l1 - l2) * c->h[v[0]] + l1 * c->h[v[1]] + l2 * c->h[v[2]];
}

aq_status aq_refine_frontal(aq_cdt *c, aq_diag *d) {
  front_queue hp = {NULL, 0, 0, 0};
  aq_status st = AQ_OK;
  /* estimate the final size and reserve once */
  double est = 0;
  for (int32_t t = 0; t < c->nt; t++) {
    if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
    const int32_t *v = c->tv + 3 * t;
    double ar = 0.5 * aq_tri_orient(c->xy + 2 * v[0], c->xy + 2 * v[1], c->xy + 2 * v[2]);
    double h = (c->h[v[0]] + c->h[v[1]] + c->h[v[2]]) / 3.0;
    est += ar / (0.4330127 * h * h);
  }
  if (est > 1.5e9) est = 1.5e9;
  if (aq_cdt_reserve_tris(c, c->nt + (int32_t)(1.15 * est) + 64) != AQ_OK ||
      aq_cdt_reserve_points(c, c->np + (int32_t)(0.6 * est) + 64) != AQ_OK)
    return AQ_ERR_NOMEM;

  for (int32_t t = 0; t < c->nt; t++) {
    c->tf[t] &= (uint8_t)~(AQ_TF_ACCEPT | AQ_TF_HEAP);
    if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
    if (tri_rho2(c, t) < AQ_RHO_ACCEPT * AQ_RHO_ACCEPT) c->tf[t] |= AQ_TF_ACCEPT;
  }
  for (int32_t t = 0; t < c->nt; t++)
    if (!consider(c, &hp, t)) goto nomem;

  int64_t max_points = (int64_t)(4.0 * est) + 10000;
  int64_t added = 0;
#ifdef AQ_TRI_STATS
  int64_t npop = 0, nstale = 0, nrej = 0, ncavsum = 0;
#define STAT(x) x
#else
#define STAT(x)
#endif
  while (hp.n > 0) {
    front_item it = front_pop(&hp);
    int32_t t = it.t;
    STAT(npop++);
    if (c->tstamp[t] != it.stamp || (c->tf[t] & (AQ_TF_DEAD | AQ_TF_ACCEPT))) {
      STAT(nstale++);
      continue;
    }
    c->tf[t] &= (uint8_t)~AQ_TF_HEAP;
    double x[2];
    if (added >= max_points || !frontal_point(c, t, x)) {
      if (!accept_tri(c, &hp, t)) goto nomem;
      continue;
    }
    int32_t tl = aq_cdt_locate(c, x, t, 1);
    if (tl < 0 || c->tdom[tl] != c->tdom[t]) {
      if (!accept_tri(c, &hp, t)) goto nomem;
      continue;
    }
    double h = interp_h(c, tl, x);
    int32_t ip = aq_cdt_add_point(c, x[0], x[1], h);
    if (ip < 0) goto nomem;
    int r = aq_cdt_insert(c, ip, tl, 2, AQ_MIN_DIST_BOUNDARY * h);
    if (r < 0) goto nomem;
    if (r == AQ_INS_REJECT) {
      STAT(nrej++);
      c->np--;
      if (!accept_tri(c, &hp, t)) goto nomem;
      continue;
    }
    added++;
    STAT(ncavsum += c->ncav);
    for (int32_t k = 0; k < c->nnew; k++) {
      int32_t s = c->newt[k];
      if (tri_rho2(c, s) < AQ_RHO_ACCEPT * AQ_RHO_ACCEPT) c->tf[s] |= AQ_TF_ACCEPT;
    }
    for (int32_t k = 0; k < c->nnew; k++) {
      int32_t s = c->newt[k];
      if (c->tf[s] & AQ_TF_ACCEPT) {
        int32_t n = c->tn[3 * s];
        if (n >= 0 && !consider(c, &hp, n / 3)) goto nomem;
      } else if (!consider(c, &hp, s)) {
        goto nomem;
      }
    }
  }
#ifdef AQ_TRI_STATS
  fprintf(stderr, "refine: pops %lld stale %lld added %lld rejected %lld cavity tris %lld\n",
          (long long)npop, (long long)nstale, (long long)added, (long long)nrej, (long long)ncavsum);
#endif
  free(hp.a);
  return st;
nomem:
  free(hp.a);
  (void)d;
  return AQ_ERR_NOMEM;
}
