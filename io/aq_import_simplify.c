/* aq_import_simplify.c -- see aq_import_simplify.h.  The Douglas-Peucker
 * recursion runs on an explicit stack: a border may have 10^5 vertices. */
#include "aq_import_simplify.h"

#include <math.h>
#include <stdlib.h>

#define PI_ 3.14159265358979323846

static double seg_dist(const double *p, const double *a, const double *b) {
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  double s = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
  s = s < 0 ? 0 : s > 1 ? 1 : s;
  return hypot(p[0] - a[0] - s * dx, p[1] - a[1] - s * dy);
}

double aq_simplify_turn(const double *a, const double *b, const double *c) {
  double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
  return fabs(atan2(ux * vy - uy * vx, ux * vx + uy * vy)) * 180.0 / PI_;
}

/* Point i's tolerance: tol, or tol_each[i] (< 0: the point is kept). */
static double tol_of(const double *tol_each, double tol, int32_t i) { return tol_each ? tol_each[i] : tol; }

/* Douglas-Peucker on [i0, i1] (both kept already): while a point between
 * two kept ones lies farther from their chord than its tolerance, keep the
 * one farthest in units of its own tolerance (with one tolerance: the
 * farthest, the classic rule). */
static aq_status dp(const double *vxy, const int32_t *idx, int32_t i0, int32_t i1, double tol,
                    const double *tol_each, uint8_t *keep, int32_t *stack) {
  int32_t n = 0;
  stack[n++] = i0;
  stack[n++] = i1;
  while (n > 0) {
    int32_t b = stack[--n], a = stack[--n];
    double worst = -1;
    int32_t at = -1, over = 0;
    for (int32_t i = a + 1; i < b; i++) {
      double dd = seg_dist(&vxy[2 * idx[i]], &vxy[2 * idx[a]], &vxy[2 * idx[b]]);
      double ti = tol_of(tol_each, tol, i), r = ti < 0 ? INFINITY : ti > 0 ? dd / ti : dd > 0 ? INFINITY : 0;
      over |= ti < 0 || dd > ti;
      if (r > worst) {
        worst = r;
        at = i;
      }
    }
    if (at < 0 || !over) continue;
    keep[at] = 1;
    stack[n++] = a;
    stack[n++] = at;
    stack[n++] = at;
    stack[n++] = b;
  }
  return AQ_OK;
}

/* Index in (a, b) of the point farthest from point idx[a]. */
static int32_t farthest(const double *vxy, const int32_t *idx, int32_t a, int32_t b) {
  double worst = -1;
  int32_t at = a + 1;
  for (int32_t i = a + 1; i < b; i++) {
    double dd = hypot(vxy[2 * idx[i]] - vxy[2 * idx[a]], vxy[2 * idx[i] + 1] - vxy[2 * idx[a] + 1]);
    if (dd > worst) {
      worst = dd;
      at = i;
    }
  }
  return at;
}

static aq_status simplify(const double *vxy, const int32_t *idx, int32_t n, double tol,
                          const double *tol_each, uint8_t *keep) {
  for (int32_t i = 0; i < n; i++) keep[i] = 0;
  if (n <= 0) return AQ_OK;
  keep[0] = keep[n - 1] = 1;
  if (n <= 2) return AQ_OK;
  /* each kept point pushes two intervals; at most n points are kept */
  int32_t *stack = malloc(4 * ((size_t)n + 2) * sizeof *stack);
  if (!stack) return AQ_ERR_NOMEM;
  aq_status s;
  if (idx[0] == idx[n - 1] && n >= 4) {
    int32_t m = farthest(vxy, idx, 0, n - 1);
    keep[m] = 1;
    /* the second: farthest from the chord 0-m among both sides */
    double worst = -1;
    int32_t at = -1;
    for (int32_t i = 1; i < n - 1; i++) {
      if (i == m) continue;
      double dd = seg_dist(&vxy[2 * idx[i]], &vxy[2 * idx[0]], &vxy[2 * idx[m]]);
      if (dd > worst) {
        worst = dd;
        at = i;
      }
    }
    if (at >= 0) keep[at] = 1;
    int32_t lo = at >= 0 && at < m ? at : m, hi = at >= 0 && at > m ? at : m;
    s = dp(vxy, idx, 0, lo, tol, tol_each, keep, stack);
    if (!s && hi != lo) s = dp(vxy, idx, lo, hi, tol, tol_each, keep, stack);
    if (!s) s = dp(vxy, idx, hi, n - 1, tol, tol_each, keep, stack);
  } else {
    s = dp(vxy, idx, 0, n - 1, tol, tol_each, keep, stack);
  }
  free(stack);
  return s;
}

aq_status aq_simplify_dp(const double *vxy, const int32_t *idx, int32_t n, double tol,
                         uint8_t *keep) {
  return simplify(vxy, idx, n, tol, NULL, keep);
}

aq_status aq_simplify_dp_local(const double *vxy, const int32_t *idx, int32_t n, const double *tol,
                               uint8_t *keep) {
  aq_status s = simplify(vxy, idx, n, 0, tol, keep);
  for (int32_t i = 0; !s && i < n; i++)
    if (tol[i] < 0) keep[i] = 1;
  return s;
}
