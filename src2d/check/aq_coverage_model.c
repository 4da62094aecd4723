/* aq_coverage_model.c -- the model side of the coverage oracle
 * (aq_coverage.h): each loop edge as a segment or a spline span, its
 * exact Green integral, and where a point lies along it.
 *
 * Nothing here reads the boundary stage's data: the splines are built
 * again from the model's curve statements, as the model file defines
 * them (aq_bspline.h), and a mesh node's place on an edge is found by
 * projection, not taken from the node's stored parameter.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "aq_coverage_internal.h"

/* 5-point Gauss-Legendre on [-1, 1]: exact for degree 9, and the Green
 * integrand of a cubic span has degree 5. */
static const double GL_X[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                               0.5384693101056831, 0.9061798459386640};
static const double GL_W[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};

void cv_sum_add(cv_sum *s, double x) {
  double t = s->s + x;
  if (fabs(s->s) >= fabs(x)) s->c += (s->s - t) + x;
  else s->c += (x - t) + s->s;
  s->s = t;
}

static uint64_t pair_key(int32_t a, int32_t b) {
  uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
  return ((uint64_t)hi << 32) | lo;
}

/* Open-addressing table: undirected point pair -> slot (curve span, and
 * how many loop edges run along the pair). */
static int64_t slot_of(const cv_model *g, uint64_t key, int insert) {
  uint64_t h = key * 0x9E3779B97F4A7C15ull;
  for (uint64_t i = h >> 20;; i++) {
    int64_t s = (int64_t)(i & g->hmask);
    if (g->hkey[s] == key) return s;
    if (g->hkey[s] == UINT64_MAX) {
      if (!insert) return -1;
      g->hkey[s] = key;
      return s;
    }
  }
}

int cv_model_init(cv_model *g, const aq_model *md) {
  g->md = md;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, r = 0;
  for (int32_t i = 0; i < md->npoints; i++) {
    double x = md->point_xy[2 * i], y = md->point_xy[2 * i + 1];
    x0 = fmin(x0, x); x1 = fmax(x1, x); y0 = fmin(y0, y); y1 = fmax(y1, y);
    r = fmax(r, fmax(fabs(x), fabs(y)));
  }
  g->ox = 0.5 * (x0 + x1);
  g->oy = 0.5 * (y0 + y1);
  g->diag = hypot(x1 - x0, y1 - y0);
  g->rmax = r;
  g->tol_on = AQ_COVERAGE_ON_EDGE * g->diag + 64.0 * DBL_EPSILON * r;
  size_t nedges = (size_t)md->loop_start[md->nloops] + (size_t)md->curve_start[md->ncurves];
  size_t cap = 64;
  while (cap < 2 * nedges + 2) cap *= 2;
  g->hmask = cap - 1;
  g->hkey = malloc(cap * sizeof *g->hkey);
  g->hcurve = malloc(cap * sizeof *g->hcurve);
  g->hspan = malloc(cap * sizeof *g->hspan);
  g->hcount = calloc(cap, sizeof *g->hcount);
  g->spl = calloc((size_t)md->ncurves + 1, sizeof *g->spl);
  if (!g->hkey || !g->hcurve || !g->hspan || !g->hcount || !g->spl) return 0;
  for (size_t i = 0; i < cap; i++) {
    g->hkey[i] = UINT64_MAX;
    g->hcurve[i] = -1;
  }
  for (int32_t c = 0; c < md->ncurves; c++) {
    int32_t c0 = md->curve_start[c], n = md->curve_start[c + 1] - c0;
    double *xy = malloc(2 * (size_t)n * sizeof *xy);
    if (!xy) return 0;
    for (int32_t i = 0; i < n; i++) {
      xy[2 * i] = md->point_xy[2 * md->curve_pts[c0 + i]];
      xy[2 * i + 1] = md->point_xy[2 * md->curve_pts[c0 + i] + 1];
    }
    int closed = n >= 2 && md->curve_pts[c0] == md->curve_pts[c0 + n - 1];
    aq_status st = aq_bspline_create(xy, n, closed, &g->spl[c]);
    free(xy);
    if (st != AQ_OK) return 0; /* a valid model's curves always build */
    for (int32_t k = 0; k + 1 < n; k++) {
      int64_t s = slot_of(g, pair_key(md->curve_pts[c0 + k], md->curve_pts[c0 + k + 1]), 1);
      g->hcurve[s] = c;
      g->hspan[s] = k;
    }
  }
  for (int32_t l = 0; l < md->nloops; l++) {
    int32_t s0 = md->loop_start[l], n = md->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      int64_t s = slot_of(g, pair_key(md->loop_pts[s0 + k], md->loop_pts[s0 + (k + 1) % n]), 1);
      g->hcount[s]++;
    }
  }
  return 1;
}

void cv_model_free(cv_model *g) {
  if (g->spl)
    for (int32_t c = 0; c < g->md->ncurves; c++) aq_bspline_destroy(g->spl[c]);
  free(g->spl);
  free(g->hkey);
  free(g->hcurve);
  free(g->hspan);
  free(g->hcount);
}

cv_edge cv_model_edge(const cv_model *g, int32_t p, int32_t q) {
  const aq_model *md = g->md;
  cv_edge e = {p, q, NULL, 0.0, 1.0, 0};
  int64_t s = slot_of(g, pair_key(p, q), 0);
  if (s >= 0) {
    e.outer = g->hcount[s] == 1;
    int32_t c = g->hcurve[s];
    if (c >= 0) {
      int32_t k = g->hspan[s];
      e.spl = g->spl[c];
      double ta = aq_bspline_param(e.spl, k), tb = aq_bspline_param(e.spl, k + 1);
      int fwd = md->curve_pts[md->curve_start[c] + k] == p;
      e.u0 = fwd ? ta : tb;
      e.u1 = fwd ? tb : ta;
    }
  }
  return e;
}

/* Green integral (x - ox) dy - (y - oy) dx over the spline from ua to ub
 * (ub < ua: backwards), halved: the signed area swept from (ox, oy). */
static double green_arc(const aq_bspline *s, double ox, double oy, double ua, double ub) {
  double lo = fmin(ua, ub), hi = fmax(ua, ub), acc = 0.0;
  /* cut at the knots inside, so that every piece is one polynomial */
  double a = lo;
  int32_t k = 0;
  while (a < hi) {
    while (k < s->nknots && !(s->knots[k] > a)) k++;
    double b = k < s->nknots && s->knots[k] < hi ? s->knots[k] : hi;
    double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int i = 0; i < 5; i++) {
      double u = mid + half * GL_X[i], p[2], d[2];
      aq_bspline_eval(s, u, p);
      aq_bspline_deriv(s, u, 1, d);
      acc += GL_W[i] * half * ((p[0] - ox) * d[1] - (p[1] - oy) * d[0]);
    }
    a = b;
  }
  return 0.5 * (ub >= ua ? acc : -acc);
}

static double cross_o(const cv_model *g, const double *a, const double *b) {
  return 0.5 * ((a[0] - g->ox) * (b[1] - g->oy) - (a[1] - g->oy) * (b[0] - g->ox));
}

double cv_edge_green(const cv_model *g, const cv_edge *e) {
  if (e->spl) return green_arc(e->spl, g->ox, g->oy, e->u0, e->u1);
  return cross_o(g, g->md->point_xy + 2 * e->p, g->md->point_xy + 2 * e->q);
}

double cv_piece_correction(const cv_model *g, const cv_edge *e, double ua, double ub,
                           const double *xa, const double *xb) {
  if (!e->spl) return 0.0;
  return green_arc(e->spl, g->ox, g->oy, ua, ub) - cross_o(g, xa, xb);
}

double cv_edge_length(const cv_model *g, const cv_edge *e) {
  if (e->spl) return aq_bspline_arclen(e->spl, fmin(e->u0, e->u1), fmax(e->u0, e->u1));
  const double *a = g->md->point_xy + 2 * e->p, *b = g->md->point_xy + 2 * e->q;
  return hypot(b[0] - a[0], b[1] - a[1]);
}

/* Closest parameter of the spline span to x: samples, then Newton on
 * (S(u) - x) . S'(u) = 0 kept inside the span. */
static double project(const aq_bspline *s, double lo, double hi, const double *x, double *dist) {
  enum { SAMPLES = 24, NEWTON = 8 };
  double best = lo, bd = INFINITY;
  for (int i = 0; i <= SAMPLES; i++) {
    double u = lo + (hi - lo) * i / SAMPLES, p[2];
    aq_bspline_eval(s, u, p);
    double dd = hypot(p[0] - x[0], p[1] - x[1]);
    if (dd < bd) { bd = dd; best = u; }
  }
  double u = best;
  for (int it = 0; it < NEWTON; it++) {
    double p[2], d1[2], d2[2];
    aq_bspline_eval(s, u, p);
    aq_bspline_deriv(s, u, 1, d1);
    aq_bspline_deriv(s, u, 2, d2);
    double rx = p[0] - x[0], ry = p[1] - x[1];
    double f = rx * d1[0] + ry * d1[1];
    double fp = d1[0] * d1[0] + d1[1] * d1[1] + rx * d2[0] + ry * d2[1];
    if (!(fp > 0)) break;
    double nu = u - f / fp;
    nu = nu < lo ? lo : (nu > hi ? hi : nu);
    if (nu == u) break;
    u = nu;
  }
  double p[2];
  aq_bspline_eval(s, u, p);
  double dd = hypot(p[0] - x[0], p[1] - x[1]);
  if (dd < bd) { bd = dd; best = u; }
  *dist = bd;
  return best;
}

int cv_edge_locate(const cv_model *g, const cv_edge *e, const double *x, double *t) {
  if (e->spl) {
    double lo = fmin(e->u0, e->u1), hi = fmax(e->u0, e->u1), dist;
    double u = project(e->spl, lo, hi, x, &dist);
    *t = (u - e->u0) / (e->u1 - e->u0); /* 0 at p, 1 at q */
    return dist <= g->tol_on;
  }
  const double *a = g->md->point_xy + 2 * e->p, *b = g->md->point_xy + 2 * e->q;
  double dx = b[0] - a[0], dy = b[1] - a[1], L2 = dx * dx + dy * dy;
  double rx = x[0] - a[0], ry = x[1] - a[1];
  *t = (rx * dx + ry * dy) / L2;
  return fabs(rx * dy - ry * dx) / sqrt(L2) <= g->tol_on && *t >= -g->tol_on / sqrt(L2) &&
         *t <= 1.0 + g->tol_on / sqrt(L2);
}

double cv_edge_param(const cv_edge *e, double t) { return e->u0 + t * (e->u1 - e->u0); }
