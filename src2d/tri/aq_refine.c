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
 * point is interpolated linearly in the triangle that contains it (with
 * the feature-size limit on: the model's spacing, limited by the
 * limited nodes' spacing graded into the interior, aq_tri_grade.c).  A
 * point that falls behind a boundary edge, or nearer than 0.4 spacing to
 * one, is refused and its triangle accepted as it is.
 *
 * For quad meshes (square mode) the point is placed to make right-angled
 * triangles aligned with a cross field carried by the front (see
 * square_point): the triangles then pair into squares, and the quad
 * stage starts from a mesh that is already nearly all regular quads away
 * from the places where fronts meet.  A square point may lie outside its
 * triangle's circumcircle; the triangle then stays and asks again, and a
 * point that would land within 0.55 spacing of an existing node is
 * replaced by the equilateral one. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aq_predicates.h"
#include "aq_tri_internal.h"
#include "aq_tri_tuning.h"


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

/* Front edge e of triangle t (a constrained edge, or one shared with an
 * accepted triangle): its nodes, length and inward (left) unit normal.
 * 0 if e is not on the front or has no length. */
static int front_edge(const aq_cdt *c, int32_t t, int e, int32_t *ia, int32_t *ib, double *len,
                      double nrm[2]) {
  int32_t n = c->tn[3 * t + e];
  int front = ((c->tf[t] >> e) & 1) || (n >= 0 && (c->tf[n / 3] & AQ_TF_ACCEPT));
  if (!front) return 0;
  *ia = c->tv[3 * t + e];
  *ib = c->tv[3 * t + aq_cdt_nextv(e)];
  const double *a = c->xy + 2 * *ia, *b = c->xy + 2 * *ib;
  double lx = b[0] - a[0], ly = b[1] - a[1];
  *len = sqrt(lx * lx + ly * ly);
  if (!(*len > 0)) return 0;
  nrm[0] = -ly / *len;
  nrm[1] = lx / *len;
  return 1;
}

/* The new point for front triangle t; 0 if t has no front edge. */
static int frontal_point(const aq_cdt *c, int32_t t, double x[2]) {
  double cc[2];
  circumcentre(c, t, cc);
  double best_q = -1e300, best[2] = {0, 0};
  int found = 0;
  for (int e = 0; e < 3; e++) {
    int32_t ia, ib;
    double len, nrm[2];
    if (!front_edge(c, t, e, &ia, &ib, &len, nrm)) continue;
    const double *a = c->xy + 2 * ia, *b = c->xy + 2 * ib;
    double nx = nrm[0], ny = nrm[1];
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

/* Square placement (quad meshes).  A direction field (a cross field:
 * an angle modulo 90 degrees, stored as the unit vector of 4 * angle)
 * starts on the boundary edges and is carried by the front: a new point
 * takes the mean of its front edge's two ends.  For front edge a-b of t:
 * when the edge runs along a field axis, the point goes one spacing
 * along the inward axis from a (which 0) or b (which 1); when it runs
 * across the axes, it is the field-aligned right-angle corner over the
 * edge (the square's fourth corner).  The front then advances in rows of
 * right-angled triangle pairs.  0 if t has no front edge. */
typedef struct sq_field {
  double *f; /* [2 * cap] (cos 4a, sin 4a) per point */
  int32_t cap;
} sq_field;

static int field_grow(sq_field *F, int32_t np) {
  if (np <= F->cap) return 1;
  int32_t cap = 2 * np + 1024;
  double *g = realloc(F->f, sizeof(double) * 2 * (size_t)cap);
  if (!g) return 0;
  for (int32_t i = 2 * F->cap; i < 2 * cap; i++) g[i] = 0.0;
  F->f = g;
  F->cap = cap;
  return 1;
}

/* Field of every point from the constrained (boundary) edges. */
static int field_init(const aq_cdt *c, sq_field *F) {
  if (!field_grow(F, c->np)) return 0;
  for (int32_t t = 0; t < c->nt; t++) {
    if (c->tf[t] & AQ_TF_DEAD) continue;
    for (int e = 0; e < 3; e++) {
      if (!((c->tf[t] >> e) & 1)) continue;
      int32_t ia = c->tv[3 * t + e], ib = c->tv[3 * t + aq_cdt_nextv(e)];
      double dx = c->xy[2 * ib] - c->xy[2 * ia], dy = c->xy[2 * ib + 1] - c->xy[2 * ia + 1];
      double ang = 4.0 * atan2(dy, dx), cx = cos(ang), sy = sin(ang);
      F->f[2 * ia] += cx;
      F->f[2 * ia + 1] += sy;
      F->f[2 * ib] += cx;
      F->f[2 * ib + 1] += sy;
    }
  }
  return 1;
}

static int square_point(const aq_cdt *c, const sq_field *F, int32_t t, int which,
                        double x[2], double fx[2]) {
  for (int e = 0; e < 3; e++) {
    int32_t ia, ib;
    double len, nrm[2];
    if (!front_edge(c, t, e, &ia, &ib, &len, nrm)) continue;
    const double *a = c->xy + 2 * ia, *b = c->xy + 2 * ib;
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double nx = nrm[0], ny = nrm[1];
    double f0 = F->f[2 * ia] + F->f[2 * ib], f1 = F->f[2 * ia + 1] + F->f[2 * ib + 1];
    double fl = sqrt(f0 * f0 + f1 * f1);
    double th = fl > 1e-9 ? 0.25 * atan2(f1, f0) : atan2(ey, ex);
    fx[0] = fl > 1e-9 ? f0 / fl : cos(4.0 * th);
    fx[1] = fl > 1e-9 ? f1 / fl : sin(4.0 * th);
    double ux = cos(th), uy = sin(th);
    /* the field axis pointing most inwards */
    double ax[4][2] = {{ux, uy}, {-uy, ux}, {-ux, -uy}, {uy, -ux}};
    int k = 0;
    for (int i = 1; i < 4; i++)
      if (ax[i][0] * nx + ax[i][1] * ny > ax[k][0] * nx + ax[k][1] * ny) k = i;
    double dn = ax[k][0] * nx + ax[k][1] * ny; /* cos of the angle to the normal */
    double hm = 0.5 * (c->h[ia] + c->h[ib]);
    if (dn > AQ_SQUARE_AXIS_COS) { /* within 22.5 degrees: the edge runs along an axis */
      const double *o = which == 0 ? a : b;
      x[0] = o[0] + hm * ax[k][0];
      x[1] = o[1] + hm * ax[k][1];
      return 1;
    }
    if (which) continue;
    /* across the axes: the corner of the field-aligned rectangle on the
     * diagonal a-b, on the inner side */
    for (int i = 0; i < 2; i++) {
      double dx = ax[i][0], dy = ax[i][1], s = ex * dx + ey * dy;
      double px = a[0] + s * dx, py = a[1] + s * dy;
      if (ex * (py - a[1]) - ey * (px - a[0]) > 0.1 * len * len) {
        x[0] = px;
        x[1] = py;
        return 1;
      }
    }
  }
  return 0;
}

/* 1 if p is nearer than lim to a vertex of triangle t or of its three
 * neighbours (a square point where two fronts meet). */
static int near_vertex(const aq_cdt *c, int32_t t, const double p[2], double lim) {
  const int32_t *v = c->tv + 3 * t;
  for (int k = 0; k < 3; k++) {
    const double *q = c->xy + 2 * v[k];
    if ((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) < lim * lim) return 1;
    int32_t n = c->tn[3 * t + k];
    if (n < 0) continue;
    const int32_t *w = c->tv + 3 * (n / 3);
    for (int l = 0; l < 3; l++) {
      const double *r = c->xy + 2 * w[l];
      if ((r[0] - p[0]) * (r[0] - p[0]) + (r[1] - p[1]) * (r[1] - p[1]) < lim * lim) return 1;
    }
  }
  return 0;
}

/* Spacing at p interpolated linearly in triangle t; with the
 * feature-size limit (c->h0 set) the model's spacing is interpolated
 * (*h0 receives it) and limited by the graded spacing of the limited
 * nodes (aq_tri_grade.c). */
static double interp_h(const aq_cdt *c, const aq_hgrid *g, int32_t t, const double p[2],
                       double *h0) {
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
  const double *f = c->h0 ? c->h0 : c->h;
  double h = (1 - l1 - l2) * f[v[0]] + l1 * f[v[1]] + l2 * f[v[2]];
  *h0 = h;
  return c->h0 ? aq_hgrid_limit(g, c, p, h) : h;
}

/* Points the refinement will add, about: each domain triangle's area over
 * that of an equilateral triangle of its mean spacing. */
static double estimate_points(const aq_cdt *c) {
  double est = 0;
  for (int32_t t = 0; t < c->nt; t++) {
    if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
    const int32_t *v = c->tv + 3 * t;
    double ar = 0.5 * aq_orient2d_inline(c->xy + 2 * v[0], c->xy + 2 * v[1], c->xy + 2 * v[2]);
    double h = (c->h[v[0]] + c->h[v[1]] + c->h[v[2]]) / 3.0;
    est += ar / (AQ_REFINE_EQUI_AREA * h * h);
  }
  return est > AQ_REFINE_MAX_EST ? AQ_REFINE_MAX_EST : est;
}

/* Flag the good triangles and queue the rest; 0 when out of memory. */
static int init_front(aq_cdt *c, front_queue *hp) {
  for (int32_t t = 0; t < c->nt; t++) {
    c->tf[t] &= (uint8_t)~(AQ_TF_ACCEPT | AQ_TF_HEAP);
    if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
    if (tri_rho2(c, t) < AQ_RHO_ACCEPT * AQ_RHO_ACCEPT) c->tf[t] |= AQ_TF_ACCEPT;
  }
  for (int32_t t = 0; t < c->nt; t++)
    if (!consider(c, hp, t)) return 0;
  return 1;
}

/* The new point x for front triangle t and the triangle containing it, or
 * -1 (t is accepted as it is).  Square placement tries the start, then the
 * end of the front edge; then the equilateral point.  room: more points
 * may be added. */
static inline int32_t place_point(aq_cdt *c, sq_field *F, int square, int32_t t, int room, double x[2],
                                  double fx[2]) {
  int32_t tl = -1;
  for (int which = 0; square && which < 2 && tl < 0 && room; which++) {
    if (!square_point(c, F, t, which, x, fx)) continue;
    tl = aq_cdt_locate(c, x, t, 1);
    if (tl >= 0 && (c->tdom[tl] != c->tdom[t] ||
                    near_vertex(c, tl, x, AQ_SQUARE_NEAR_VERTEX * c->h[c->tv[3 * t]])))
      tl = -1;
  }
  if (tl >= 0) return tl;
  if (!room || !frontal_point(c, t, x)) return -1;
  tl = aq_cdt_locate(c, x, t, 1);
  return tl < 0 || c->tdom[tl] != c->tdom[t] ? -1 : tl;
}

/* The triangles the last insertion made: good ones flagged, the others
 * queued, and so is an accepted one's outer neighbour.  0 when out of memory. */
static inline int queue_new(aq_cdt *c, front_queue *hp) {
  for (int32_t k = 0; k < c->nnew; k++) {
    int32_t s = c->newt[k];
    if (tri_rho2(c, s) < AQ_RHO_ACCEPT * AQ_RHO_ACCEPT) c->tf[s] |= AQ_TF_ACCEPT;
  }
  for (int32_t k = 0; k < c->nnew; k++) {
    int32_t s = c->newt[k];
    if (c->tf[s] & AQ_TF_ACCEPT) {
      int32_t n = c->tn[3 * s];
      if (n >= 0 && !consider(c, hp, n / 3)) return 0;
    } else if (!consider(c, hp, s)) {
      return 0;
    }
  }
  return 1;
}

aq_status aq_refine_frontal(aq_cdt *c, int square, aq_diag *d) {
  front_queue hp = {NULL, 0, 0, 0};
  sq_field F = {NULL, 0};
  aq_hgrid G;
  aq_status st = aq_hgrid_build(&G, c);
  if (st != AQ_OK) return st;
  /* estimate the final size and reserve once */
  double est = estimate_points(c);
  if (aq_cdt_reserve_tris(c, c->nt + (int32_t)(AQ_REFINE_TRIS_PER_POINT * est) + 64) != AQ_OK ||
      aq_cdt_reserve_points(c, c->np + (int32_t)(AQ_REFINE_POINTS_PER_EST * est) + 64) != AQ_OK ||
      !init_front(c, &hp))
    goto nomem;

  int64_t max_points = (int64_t)(AQ_REFINE_MAX_POINTS_PER_EST * est) + 10000;
  int64_t added = 0;
#ifdef AQ_TRI_STATS
  int64_t npop = 0, nstale = 0, nrej = 0, ncavsum = 0;
#define STAT(x) x
#else
#define STAT(x)
#endif
  if (square && !field_init(c, &F)) goto nomem;
  while (hp.n > 0) {
    front_item it = front_pop(&hp);
    int32_t t = it.t;
    STAT(npop++);
    if (c->tstamp[t] != it.stamp || (c->tf[t] & (AQ_TF_DEAD | AQ_TF_ACCEPT))) {
      STAT(nstale++);
      continue;
    }
    c->tf[t] &= (uint8_t)~AQ_TF_HEAP;
    double x[2], fx[2] = {1.0, 0.0};
    int32_t tl = place_point(c, &F, square, t, added < max_points, x, fx);
    if (tl < 0) {
      if (!accept_tri(c, &hp, t)) goto nomem;
      continue;
    }
    double h0, h = interp_h(c, &G, tl, x, &h0);
    int32_t ip = aq_cdt_add_point(c, x[0], x[1], h);
    if (ip < 0) goto nomem;
    if (c->h0) c->h0[ip] = h0;
    int r = aq_cdt_insert(c, ip, tl, 2, AQ_MIN_DIST_BOUNDARY * h);
    if (r < 0) goto nomem;
    if (r == AQ_INS_REJECT) {
      STAT(nrej++);
      c->np--;
      if (!accept_tri(c, &hp, t)) goto nomem;
      continue;
    }
    added++;
    if (square) {
      if (!field_grow(&F, c->np)) goto nomem;
      F.f[2 * ip] = fx[0];
      F.f[2 * ip + 1] = fx[1];
    }
    STAT(ncavsum += c->ncav);
    if (!queue_new(c, &hp)) goto nomem;
    /* a square point may leave t standing: t asks again */
    if (!(c->tf[t] & AQ_TF_DEAD) && c->tstamp[t] == it.stamp && !consider(c, &hp, t)) goto nomem;
  }
#ifdef AQ_TRI_STATS
  fprintf(stderr, "refine: pops %lld stale %lld added %lld rejected %lld cavity tris %lld\n",
          (long long)npop, (long long)nstale, (long long)added, (long long)nrej, (long long)ncavsum);
#endif
#undef STAT
  free(hp.a);
  free(F.f);
  aq_hgrid_free(&G);
  return st;
nomem:
  free(hp.a);
  free(F.f);
  aq_hgrid_free(&G);
  (void)d;
  return AQ_ERR_NOMEM;
}
