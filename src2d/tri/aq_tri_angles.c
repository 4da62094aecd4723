/* aq_tri_angles.c -- the last step of tri mode: interior points of
 * triangles with a small angle are moved to raise the smallest angle of
 * their star.
 *
 * Laplacian smoothing centres a point among its neighbours, which is
 * right in the open but leaves a point that the front placed near a
 * boundary edge (between the edge and a close well, say) apex of a flat
 * triangle on that edge.  Here each interior point of a triangle with an
 * angle under AQ_TRI_REPAIR_DEG tries a few positions: the apex of the
 * equilateral triangle on each opposite edge of its star, their mean,
 * and half-way steps to them.  The best that raises the star's smallest
 * angle and keeps every triangle positive (exact predicate) is taken;
 * Lawson flips follow each round.  Boundary nodes and wells never move,
 * so an input corner's own angle stays what the model gives it. */
#include <math.h>
#include <stdlib.h>

#include "aq_predicates.h"
#include "aq_tri_internal.h"
#include "aq_tri_tuning.h"

#define TRI_PI 3.14159265358979323846

/* Smallest angle (radians) of triangle a, b, c; 0 if not positive. */
static double tri_min_angle(const double a[2], const double b[2], const double c[2]) {
  const double *p[3] = {a, b, c};
  double best = TRI_PI;
  for (int i = 0; i < 3; i++) {
    const double *o = p[i], *u = p[(i + 1) % 3], *w = p[(i + 2) % 3];
    double ux = u[0] - o[0], uy = u[1] - o[1], wx = w[0] - o[0], wy = w[1] - o[1];
    double cr = ux * wy - uy * wx;
    if (cr <= 0.0) return 0.0;
    best = fmin(best, atan2(cr, ux * wx + uy * wy));
  }
  return best;
}

/* 1 if the angle at o of triangle (o, u, w) is under the one of tangent
 * tan_lim (below 90 degrees): angle < lim means cross < tan(lim) dot,
 * at a corner of dot > 0. */
static inline int small_at(const double *o, const double *u, const double *w, double tan_lim) {
  double ux = u[0] - o[0], uy = u[1] - o[1], wx = w[0] - o[0], wy = w[1] - o[1];
  double dot = ux * wx + uy * wy;
  return dot > 0.0 && ux * wy - uy * wx < tan_lim * dot;
}

/* 1 if triangle a, b, c has an angle under the one of tangent tan_lim.
 * No trigonometry: every triangle is asked. */
static inline int has_small_angle(const double a[2], const double b[2], const double c[2], double tan_lim) {
  return small_at(a, b, c, tan_lim) || small_at(b, c, a, tan_lim) || small_at(c, a, b, tan_lim);
}

/* The star of interior point v: the far edges (a_k, b_k), CCW seen from
 * v.  Returns their number, 0 if the star is not a closed fan. */
static int star_edges(const aq_cdt *c, int32_t v, int32_t *ea, int32_t *eb) {
  int32_t t0 = c->vtri[v], t = t0;
  int n = 0;
  if (t < 0) return 0;
  do {
    const int32_t *tv = c->tv + 3 * t;
    int i = tv[0] == v ? 0 : tv[1] == v ? 1 : tv[2] == v ? 2 : -1;
    if (i < 0 || n == AQ_TRI_REPAIR_MAX_STAR || c->tdom[t] < 0) return 0;
    ea[n] = tv[aq_cdt_nextv(i)];
    eb[n] = tv[aq_cdt_prevv(i)];
    n++;
    /* across the edge prev(i) -> i, which ends at v: the next triangle
     * around v, counter-clockwise */
    int32_t h = c->tn[3 * t + aq_cdt_prevv(i)];
    if (h < 0) return 0;
    t = h / 3;
  } while (t != t0);
  return n;
}

/* Smallest angle of the star with v at p (0 if a triangle inverts). */
static double star_quality(const aq_cdt *c, const double p[2], const int32_t *ea, const int32_t *eb,
                           int n) {
  double q = TRI_PI;
  for (int k = 0; k < n && q > 0.0; k++) {
    const double *a = c->xy + 2 * ea[k], *b = c->xy + 2 * eb[k];
    if (aq_orient2d_inline(p, a, b) <= 0.0) return 0.0;
    q = fmin(q, tri_min_angle(p, a, b));
  }
  return q;
}

/* Move v to the best candidate if it raises its star's smallest angle. */
static int improve_point(aq_cdt *c, int32_t v) {
  int32_t ea[AQ_TRI_REPAIR_MAX_STAR], eb[AQ_TRI_REPAIR_MAX_STAR];
  int n = star_edges(c, v, ea, eb);
  if (n < 3) return 0;
  double *x = c->xy + 2 * v, best[2] = {x[0], x[1]};
  double q0 = star_quality(c, x, ea, eb, n), qbest = q0;
  double mean[2] = {0.0, 0.0};
  const double s3 = 0.8660254037844386; /* sin 60 degrees */
  for (int k = 0; k <= n; k++) {
    double cand[2];
    if (k < n) {
      const double *a = c->xy + 2 * ea[k], *b = c->xy + 2 * eb[k];
      /* the equilateral apex on a->b, on v's side (left of a->b) */
      cand[0] = 0.5 * (a[0] + b[0]) - s3 * (b[1] - a[1]);
      cand[1] = 0.5 * (a[1] + b[1]) + s3 * (b[0] - a[0]);
      mean[0] += cand[0] / n;
      mean[1] += cand[1] / n;
    } else {
      cand[0] = mean[0];
      cand[1] = mean[1];
    }
    for (int half = 0; half < 2; half++) {
      double p[2] = {half ? 0.5 * (x[0] + cand[0]) : cand[0], half ? 0.5 * (x[1] + cand[1]) : cand[1]};
      double q = star_quality(c, p, ea, eb, n);
      if (q > qbest) {
        qbest = q;
        best[0] = p[0];
        best[1] = p[1];
      }
    }
  }
  if (qbest <= q0 + AQ_TRI_REPAIR_GAIN) return 0;
  x[0] = best[0];
  x[1] = best[1];
  return 1;
}

void aq_tri_repair_angles(aq_cdt *c) {
  const int32_t first = c->frame + 3 + c->nseed; /* first free interior point */
  const double tan_lim = tan(AQ_TRI_REPAIR_DEG * TRI_PI / 180.0);
  for (int round = 0; round < AQ_TRI_REPAIR_ROUNDS; round++) {
    int moved = 0;
    for (int32_t t = 0; t < c->nt; t++) {
      if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
      const int32_t *tv = c->tv + 3 * t;
      const double *xy = c->xy;
      if (!has_small_angle(xy + 2 * tv[0], xy + 2 * tv[1], xy + 2 * tv[2], tan_lim)) continue;
      for (int i = 0; i < 3; i++)
        if (tv[i] >= first) moved += improve_point(c, tv[i]);
    }
    if (!moved) break;
    aq_cdt_lawson(c, 1);
  }
}
