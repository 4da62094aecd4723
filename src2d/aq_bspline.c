/* aq_bspline.c -- interpolating cubic B-splines (see aq_bspline.h).
 *
 * The control points come from one linear system: one row per data point
 * (the curve passes through it at its chord-length parameter) plus, for open
 * curves, two rows asking for a zero second derivative at the ends.  The
 * system is small (one row per listed point), so it is solved densely with
 * partial pivoting.  Evaluation sums the four basis functions that are
 * non-zero on the knot span of u, each computed by the Cox-de Boor recursion.
 */
#include "aq_bspline.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cox-de Boor recursion.  span >= 0: the degree-0 function is 1 only on
 * that knot span (evaluation inside a known span); span < 0: indicator of
 * [U_i, U_{i+1}), with the right end umax included (open curves). */
static double cdb(const double *U, int32_t i, int p, double u, int der,
                  int32_t span, double umax) {
  if (der > p) return 0.0;
  if (p == 0) {
    if (span >= 0) return i == span ? 1.0 : 0.0;
    if (U[i] <= u && u < U[i + 1]) return 1.0;
    if (u == umax && U[i] < U[i + 1] && U[i + 1] == umax) return 1.0;
    return 0.0;
  }
  double d1 = U[i + p] - U[i], d2 = U[i + p + 1] - U[i + 1];
  double a = 0.0, b = 0.0;
  if (der == 0) {
    if (d1 > 0.0) a = (u - U[i]) / d1 * cdb(U, i, p - 1, u, 0, span, umax);
    if (d2 > 0.0) b = (U[i + p + 1] - u) / d2 * cdb(U, i + 1, p - 1, u, 0, span, umax);
    return a + b;
  }
  if (d1 > 0.0) a = cdb(U, i, p - 1, u, der - 1, span, umax) / d1;
  if (d2 > 0.0) b = cdb(U, i + 1, p - 1, u, der - 1, span, umax) / d2;
  return p * (a - b);
}

double aq_bspline_basis(const aq_bspline *s, int32_t i, int p, double u, int der) {
  if (i < 0 || p < 0 || p > 3 || i + p + 1 >= s->nknots) return 0.0;
  return cdb(s->knots, i, p, u, der, -1, s->closed ? NAN : s->umax);
}

/* Knot span k (3 <= k <= ncp-1) with U_k <= u < U_{k+1} (last span at u = umax). */
static int32_t find_span(const aq_bspline *s, double u) {
  int32_t lo = 3, hi = s->ncp - 1;
  const double *U = s->knots;
  if (u >= U[hi]) return hi;
  if (u <= U[lo]) return lo;
  while (hi - lo > 1) {
    int32_t mid = (lo + hi) / 2;
    if (u < U[mid]) hi = mid; else lo = mid;
  }
  return lo;
}

/* Map u into the parameter range: clamp (open) or wrap (closed). */
static double norm_u(const aq_bspline *s, double u) {
  if (!s->closed) return u < s->umin ? s->umin : (u > s->umax ? s->umax : u);
  double T = s->umax - s->umin;
  double w = s->umin + fmod(u - s->umin, T);
  if (w < s->umin) w += T;
  if (w >= s->umax) w -= T;
  if (w < s->umin) w = s->umin;
  return w;
}

static void eval_der(const aq_bspline *s, double u, int der, double out[2]) {
  double w = norm_u(s, u);
  int32_t k = find_span(s, w);
  out[0] = out[1] = 0.0;
  for (int32_t i = k - 3; i <= k; i++) {
    double n = cdb(s->knots, i, 3, w, der, k, 0.0);
    out[0] += n * s->cp[2 * i];
    out[1] += n * s->cp[2 * i + 1];
  }
}

void aq_bspline_eval(const aq_bspline *s, double u, double xy[2]) { eval_der(s, u, 0, xy); }

void aq_bspline_deriv(const aq_bspline *s, double u, int order, double d[2]) {
  eval_der(s, u, order < 1 ? 1 : (order > 2 ? 2 : order), d);
}

double aq_bspline_param(const aq_bspline *s, int32_t i) {
  if (i < 0) i = 0;
  if (i > s->ndata - 1 + s->closed) i = s->ndata - 1 + s->closed;
  return s->t[i];
}

/* Solve A x = b for two right-hand sides (b is [n][2], overwritten by x).
 * A is n x n row-major, destroyed.  Returns 0 when singular. */
static int solve2(double *A, double *b, int32_t n) {
  for (int32_t c = 0; c < n; c++) {
    int32_t piv = c;
    for (int32_t r = c + 1; r < n; r++)
      if (fabs(A[r * n + c]) > fabs(A[piv * n + c])) piv = r;
    if (fabs(A[piv * n + c]) < 1e-300) return 0;
    if (piv != c) {
      for (int32_t j = 0; j < n; j++) {
        double tmp = A[c * n + j]; A[c * n + j] = A[piv * n + j]; A[piv * n + j] = tmp;
      }
      for (int j = 0; j < 2; j++) {
        double tmp = b[2 * c + j]; b[2 * c + j] = b[2 * piv + j]; b[2 * piv + j] = tmp;
      }
    }
    for (int32_t r = c + 1; r < n; r++) {
      double f = A[r * n + c] / A[c * n + c];
      if (f == 0.0) continue;
      for (int32_t j = c; j < n; j++) A[r * n + j] -= f * A[c * n + j];
      b[2 * r] -= f * b[2 * c];
      b[2 * r + 1] -= f * b[2 * c + 1];
    }
  }
  for (int32_t r = n - 1; r >= 0; r--) {
    for (int j = 0; j < 2; j++) {
      double acc = b[2 * r + j];
      for (int32_t c = r + 1; c < n; c++) acc -= A[r * n + c] * b[2 * c + j];
      b[2 * r + j] = acc / A[r * n + r];
    }
  }
  return 1;
}

void aq_bspline_destroy(aq_bspline *s) {
  if (!s) return;
  free(s->t);
  free(s->cp);
  free(s->knots);
  free(s);
}

aq_status aq_bspline_create(const double *xy, int32_t n, int closed, aq_bspline **out) {
  *out = NULL;
  if (!xy) return AQ_ERR_ARG;
  closed = closed ? 1 : 0;
  if (closed && n >= 2 && xy[0] == xy[2 * (n - 1)] && xy[1] == xy[2 * (n - 1) + 1]) n--;
  if (n < (closed ? 3 : 2)) return AQ_ERR_ARG;
  aq_bspline *s = calloc(1, sizeof *s);
  if (!s) return AQ_ERR_NOMEM;
  s->closed = closed;
  s->ndata = n;
  s->ncp = closed ? n + 3 : n + 2;
  s->nknots = s->ncp + 4;
  s->t = malloc(sizeof(double) * (size_t)(n + 1));
  s->cp = malloc(sizeof(double) * 2 * (size_t)s->ncp);
  s->knots = malloc(sizeof(double) * (size_t)s->nknots);
  int32_t nu = closed ? n : s->ncp; /* unknowns */
  double *A = calloc((size_t)nu * (size_t)nu, sizeof(double));
  double *b = calloc(2 * (size_t)nu, sizeof(double));
  aq_status st = AQ_ERR_NOMEM;
  if (!s->t || !s->cp || !s->knots || !A || !b) goto fail;
  st = AQ_ERR_ARG;
  /* chord-length parameters */
  s->t[0] = 0.0;
  for (int32_t i = 1; i <= n; i++) {
    if (i == n && !closed) break;
    int32_t j = i % n;
    double dx = xy[2 * j] - xy[2 * (i - 1)], dy = xy[2 * j + 1] - xy[2 * (i - 1) + 1];
    double d = sqrt(dx * dx + dy * dy);
    if (!(d > 0.0)) goto fail;
    s->t[i] = s->t[i - 1] + d;
  }
  double *U = s->knots;
  if (closed) {
    double T = s->t[n];
    for (int32_t k = 0; k < s->nknots; k++) {
      int32_t j = k - 3;
      double shift = 0.0;
      while (j < 0) { j += n; shift -= T; }
      while (j > n) { j -= n; shift += T; }
      U[k] = s->t[j] + shift;
    }
    s->umin = s->t[0];
    s->umax = T;
  } else {
    for (int k = 0; k < 4; k++) {
      U[k] = s->t[0];
      U[s->nknots - 1 - k] = s->t[n - 1];
    }
    for (int32_t j = 1; j <= n - 2; j++) U[3 + j] = s->t[j];
    s->umin = s->t[0];
    s->umax = s->t[n - 1];
  }
  /* interpolation rows */
  for (int32_t i = 0; i < n; i++) {
    double u = s->t[i];
    int32_t k = find_span(s, u);
    for (int32_t c = k - 3; c <= k; c++) {
      double v = cdb(U, c, 3, u, 0, k, 0.0);
      A[(size_t)i * (size_t)nu + (size_t)(closed ? c % n : c)] += v;
    }
    b[2 * i] = xy[2 * i];
    b[2 * i + 1] = xy[2 * i + 1];
  }
  if (!closed) { /* natural ends: C'' = 0 */
    for (int e = 0; e < 2; e++) {
      double u = e ? s->umax : s->umin;
      int32_t k = find_span(s, u), row = n + e;
      for (int32_t c = k - 3; c <= k; c++)
        A[(size_t)row * (size_t)nu + (size_t)c] = cdb(U, c, 3, u, 2, k, 0.0);
    }
  }
  if (!solve2(A, b, nu)) goto fail;
  for (int32_t c = 0; c < s->ncp; c++) {
    int32_t j = closed ? c % n : c;
    s->cp[2 * c] = b[2 * j];
    s->cp[2 * c + 1] = b[2 * j + 1];
  }
  free(A);
  free(b);
  *out = s;
  return AQ_OK;
fail:
  free(A);
  free(b);
  aq_bspline_destroy(s);
  return st;
}

/* ---- arc length ---------------------------------------------------------- */

static double speed(const aq_bspline *s, double u) {
  double d[2];
  eval_der(s, u, 1, d);
  return sqrt(d[0] * d[0] + d[1] * d[1]);
}

static double gl5(const aq_bspline *s, double a, double b) {
  static const double x[5] = {0.0, 0.5384693101056831, -0.5384693101056831,
                              0.9061798459386640, -0.9061798459386640};
  static const double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                              0.2369268850561891, 0.2369268850561891};
  double h = 0.5 * (b - a), m = 0.5 * (a + b), acc = 0.0;
  for (int i = 0; i < 5; i++) acc += w[i] * speed(s, m + h * x[i]);
  return acc * h;
}

static double adapt(const aq_bspline *s, double a, double b, double whole, double tol, int depth) {
  double m = 0.5 * (a + b);
  double l = gl5(s, a, m), r = gl5(s, m, b);
  double err = fabs(l + r - whole);
  if (depth <= 0 || err <= tol || err <= 64.0 * DBL_EPSILON * fabs(l + r)) return l + r;
  return adapt(s, a, m, l, 0.5 * tol, depth - 1) + adapt(s, m, b, r, 0.5 * tol, depth - 1);
}

/* Smallest knot (data parameter, unwrapped) strictly greater than u. */
static double next_break(const aq_bspline *s, double u) {
  double shift = 0.0, w = u;
  int32_t last = s->ndata - 1 + s->closed;
  if (s->closed) {
    double T = s->umax - s->umin;
    shift = floor((u - s->umin) / T) * T;
    w = u - shift;
    if (w >= s->umax) { w -= T; shift += T; }
  }
  for (int32_t j = 0; j <= last; j++)
    if (s->t[j] > w) return s->t[j] + shift;
  return INFINITY;
}

double aq_bspline_arclen(const aq_bspline *s, double u0, double u1) {
  if (u1 < u0) return -aq_bspline_arclen(s, u1, u0);
  if (!s->closed) {
    u0 = norm_u(s, u0);
    u1 = norm_u(s, u1);
  }
  double total = 0.0, u = u0;
  while (u < u1) {
    double nb = next_break(s, u);
    double e = nb < u1 && nb > u ? nb : u1;
    double whole = gl5(s, u, e);
    total += adapt(s, u, e, whole, 1e-12 * (fabs(whole) + 1e-300), 20);
    u = e;
  }
  return total;
}

double aq_bspline_param_at_length(const aq_bspline *s, double u0, double len) {
  if (len <= 0.0) return u0;
  /* bracket [lo, hi] locally: grow a step from the speed at u0 */
  double sp0 = speed(s, u0);
  double step = sp0 > 0.0 ? 1.5 * len / sp0 : 0.01 * (s->umax - s->umin);
  double lo = u0, hi = u0 + step, cur_hi = aq_bspline_arclen(s, u0, hi);
  while (cur_hi < len) {
    if (!s->closed && hi >= s->umax) return s->umax;
    double nh = hi + 2.0 * (hi - u0);
    if (!s->closed && nh > s->umax) nh = s->umax;
    cur_hi += aq_bspline_arclen(s, hi, nh);
    hi = nh;
  }
  double u = u0 + (hi - u0) * len / cur_hi;
  double cur = aq_bspline_arclen(s, u0, u);
  double tol = 1e-12 * len;
  for (int it = 0; it < 60; it++) {
    double f = cur - len;
    if (fabs(f) <= tol) break;
    if (f < 0.0) lo = u; else hi = u;
    double sp = speed(s, u);
    double nu = sp > 0.0 ? u - f / sp : 0.5 * (lo + hi);
    if (!(nu > lo && nu < hi)) nu = 0.5 * (lo + hi);
    cur += aq_bspline_arclen(s, u, nu);
    u = nu;
  }
  return u;
}
