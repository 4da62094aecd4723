/* aq_model_arcs.c -- the curved loop edges as the curves they are, for
 * point-in-domain tests (wells): the ray-casting parity of aq_model_geom.c
 * counts the chord of every edge, and a point between a chord and its
 * arc is on the other side of the real boundary.  aq_arcs_flip_() tells
 * whether the arc's crossing parity differs from the chord's, so the
 * caller can replace the one by the other.
 *
 * Each edge of a curve is one span of its cubic B-spline (aq_bspline.h:
 * knots at the data parameters), i.e. one cubic polynomial, kept here in
 * monomial form on s in [0, 1].
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_bspline.h"
#include "aq_model_priv.h"
#include "aq_predicates.h"

/* A point this close to an arc (relative to the arc's chord) is on it: no
 * mesh could separate it from the boundary. */
#define AQ_ARC_ON_REL 1e-9
/* Samples of the closest-point search before its refinement. */
#define AQ_ARC_SAMPLES 64

static void poly_eval(const double *c, double s, double out[2]) {
  for (int k = 0; k < 2; k++)
    out[k] = ((c[6 + k] * s + c[4 + k]) * s + c[2 + k]) * s + c[k];
}

/* Monomial coefficients c[8] (x0 y0 x1 y1 x2 y2 x3 y3) of span k of s
 * from four samples (Lagrange at s = 0, 1/3, 2/3, 1). */
static void span_poly(const aq_bspline *s, int32_t k, double c[8]) {
  double u0 = aq_bspline_param(s, k), u1 = aq_bspline_param(s, k + 1), v[4][2];
  for (int i = 0; i < 4; i++) aq_bspline_eval(s, u0 + (u1 - u0) * i / 3.0, v[i]);
  for (int d = 0; d < 2; d++) {
    double p0 = v[0][d], p1 = v[1][d], p2 = v[2][d], p3 = v[3][d];
    c[d] = p0;
    c[2 + d] = (-11 * p0 + 18 * p1 - 9 * p2 + 2 * p3) / 2;
    c[4 + d] = (18 * p0 - 45 * p1 + 36 * p2 - 9 * p3) / 2;
    c[6 + d] = (-9 * p0 + 27 * p1 - 27 * p2 + 9 * p3) / 2;
  }
}

aq_status aq_arcs_build_(const aq_model *m, const aq_edges *e, aq_arcs *a) {
  memset(a, 0, sizeof *a);
  a->edge_arc = malloc(((size_t)e->n + 1) * sizeof *a->edge_arc);
  if (!a->edge_arc) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < e->n; i++) a->edge_arc[i] = -1;
  int32_t nspans = m->ncurves ? m->curve_start[m->ncurves] : 0;
  a->poly = malloc(((size_t)nspans + 1) * 8 * sizeof *a->poly);
  a->box = malloc(((size_t)nspans + 1) * 4 * sizeof *a->box);
  if (!a->poly || !a->box) return AQ_ERR_NOMEM;
  for (int32_t cv = 0; cv < m->ncurves; cv++) {
    int32_t c0 = m->curve_start[cv], n = m->curve_start[cv + 1] - c0;
    double *xy = malloc(2 * (size_t)n * sizeof *xy);
    if (!xy) return AQ_ERR_NOMEM;
    for (int32_t i = 0; i < n; i++) memcpy(xy + 2 * i, m->point_xy + 2 * m->curve_pts[c0 + i], 2 * sizeof *xy);
    aq_bspline *s = NULL;
    int closed = n >= 2 && m->curve_pts[c0] == m->curve_pts[c0 + n - 1];
    aq_status st = aq_bspline_create(xy, n, closed, &s);
    free(xy);
    if (st == AQ_ERR_NOMEM) return st;
    if (st) continue; /* an unbuildable curve is refused elsewhere; its chords stand */
    for (int32_t k = 0; k + 1 < n; k++) {
      int32_t ed = aq_hmap_get(&e->map, aq_edge_key(m->curve_pts[c0 + k], m->curve_pts[c0 + k + 1]));
      if (ed < 0) continue;
      double *c = a->poly + 8 * a->n, *bb = a->box + 4 * a->n;
      span_poly(s, k, c);
      /* the span lies in the hull of its Bezier points: their box bounds it */
      for (int t = 0; t < 2; t++) {
        double b[4] = {c[t], c[t] + c[2 + t] / 3, c[t] + (2 * c[2 + t] + c[4 + t]) / 3,
                       c[t] + c[2 + t] + c[4 + t] + c[6 + t]};
        bb[t] = fmin(fmin(b[0], b[1]), fmin(b[2], b[3]));
        bb[2 + t] = fmax(fmax(b[0], b[1]), fmax(b[2], b[3]));
      }
      a->edge_arc[ed] = a->n++;
    }
    aq_bspline_destroy(s);
  }
  return AQ_OK;
}

void aq_arcs_free_(aq_arcs *a) {
  free(a->edge_arc);
  free(a->poly);
  free(a->box);
  memset(a, 0, sizeof *a);
}

/* Crossings of the ray from p towards +x with the arc, under the chord
 * test's half-open rule (a crossing is a change of y > py); the ends use
 * the exact end points a and b. */
static int arc_crossings(const double *c, const double *a, const double *b, const double *p) {
  double cut[4] = {0, 1, 1, 1}; /* [0, roots of y' in (0,1) ..., 1] */
  int nc = 1;
  double qa = 3 * c[7], qb = 2 * c[5], qc = c[3];
  if (qa != 0) {
    double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      double r = sqrt(disc), q = -0.5 * (qb + (qb >= 0 ? r : -r));
      double r1 = q / qa, r2 = q != 0 ? qc / q : r1;
      if (r1 > r2) { double t = r1; r1 = r2; r2 = t; }
      if (r1 > 0 && r1 < 1) cut[nc++] = r1;
      if (r2 > 0 && r2 < 1 && r2 != r1) cut[nc++] = r2;
    }
  } else if (qb != 0 && -qc / qb > 0 && -qc / qb < 1) {
    cut[nc++] = -qc / qb;
  }
  cut[nc] = 1;
  int n = 0;
  for (int i = 0; i < nc; i++) {
    double s0 = cut[i], s1 = cut[i + 1], v0[2], v1[2];
    poly_eval(c, s0, v0);
    poly_eval(c, s1, v1);
    if (i == 0) v0[1] = a[1];
    if (i + 1 == nc) v1[1] = b[1];
    int up0 = v0[1] > p[1], up1 = v1[1] > p[1];
    if (up0 == up1) continue;
    for (int it = 0; it < 100 && s1 - s0 > 0; it++) { /* y monotone on [s0, s1] */
      double sm = 0.5 * (s0 + s1), v[2];
      if (sm <= s0 || sm >= s1) break;
      poly_eval(c, sm, v);
      if ((v[1] > p[1]) == up0) s0 = sm; else s1 = sm;
    }
    double x[2];
    poly_eval(c, 0.5 * (s0 + s1), x);
    n += x[0] > p[0];
  }
  return n;
}

/* Distance from p to the arc: the best of a few samples, refined by
 * ternary search around it (the arc is smooth on the span). */
static double arc_distance(const double *c, const double *p) {
  double best = INFINITY, sb = 0;
  for (int i = 0; i <= AQ_ARC_SAMPLES; i++) {
    double s = (double)i / AQ_ARC_SAMPLES, v[2];
    poly_eval(c, s, v);
    double dd = hypot(v[0] - p[0], v[1] - p[1]);
    if (dd < best) best = dd, sb = s;
  }
  double lo = fmax(0, sb - 1.0 / AQ_ARC_SAMPLES), hi = fmin(1, sb + 1.0 / AQ_ARC_SAMPLES);
  for (int it = 0; it < 100; it++) {
    double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3, v1[2], v2[2];
    poly_eval(c, m1, v1);
    poly_eval(c, m2, v2);
    if (hypot(v1[0] - p[0], v1[1] - p[1]) < hypot(v2[0] - p[0], v2[1] - p[1])) hi = m2;
    else lo = m1;
  }
  double v[2];
  poly_eval(c, 0.5 * (lo + hi), v);
  return fmin(best, hypot(v[0] - p[0], v[1] - p[1]));
}

int aq_arcs_flip_(const aq_arcs *a, const aq_model *m, const aq_edges *e, int32_t ed, const double *p) {
  int32_t k = a->edge_arc[ed];
  if (k < 0) return 0;
  const double *bb = a->box + 4 * k, *c = a->poly + 8 * k;
  const double *pa = m->point_xy + 2 * e->a[ed], *pb = m->point_xy + 2 * e->b[ed];
  double chord = hypot(pb[0] - pa[0], pb[1] - pa[1]), tol = AQ_ARC_ON_REL * chord;
  if (p[0] < bb[0] - tol || p[1] < bb[1] - tol || p[0] > bb[2] + tol || p[1] > bb[3] + tol)
    return 0; /* outside the hull's box: neither in the lens nor on the arc */
  if (arc_distance(c, p) <= tol) return -1;
  /* the polynomial runs from the curve's point k to k+1, which may be e->b */
  double c0[2];
  poly_eval(c, 0, c0);
  int fwd = hypot(c0[0] - pa[0], c0[1] - pa[1]) <= hypot(c0[0] - pb[0], c0[1] - pb[1]);
  int arc = arc_crossings(c, fwd ? pa : pb, fwd ? pb : pa, p);
  int chord_cross = 0;
  if ((pa[1] > p[1]) != (pb[1] > p[1])) {
    double o = aq_orient2d(pa, pb, p);
    chord_cross = (pb[1] > pa[1]) ? o > 0 : o < 0;
  }
  return (arc ^ chord_cross) & 1;
}
