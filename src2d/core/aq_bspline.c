/* aq_bspline.c -- interpolating cubic B-splines (see aq_bspline.h).
 *
 * The control points come from one linear system: one row per data point
 * (the curve passes through it at its chord-length parameter) plus, for open
 * curves, two rows asking for a zero second derivative at the ends.  Every
 * row touches at most three consecutive control points, so the system is
 * solved in O(n) time and memory:
 *   open:   rows ordered (P0, C''(umin), P1 .. P(n-2), C''(umax), P(n-1))
 *           make the matrix tridiagonal; LU with partial pivoting.
 *   closed: with the unknowns shifted by one, row i touches i-1, i, i+1
 *           (mod n): a cyclic tridiagonal matrix.  Without its two corner
 *           entries it is the collocation matrix of n consecutive B-splines
 *           at points satisfying the Schoenberg-Whitney condition, hence
 *           non-singular; the corners are put back with the rank-2
 *           Sherman-Morrison-Woodbury correction.
 * Evaluation runs de Boor's algorithm on the four control points of the
 * knot span of u; the Cox-de Boor recursion builds the system's rows and
 * answers aq_bspline_basis.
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

/* Derivative of order der (0..2) at u by de Boor's algorithm: the der-th
 * derivative is a spline of degree 3-der on the same knots whose control
 * points are scaled differences of the curve's; evaluating it on the knot
 * span of u costs a few dozen flops (same values as summing the Cox-de Boor
 * basis functions, up to rounding).  w is in range, k its knot span. */
static void eval_span(const aq_bspline *s, double w, int32_t k, int der, double out[2]) {
  const double *U = s->knots;
  double d[4][2];
  for (int j = 0; j < 4; j++) {
    d[j][0] = s->cp[2 * (k - 3 + j)];
    d[j][1] = s->cp[2 * (k - 3 + j) + 1];
  }
  int p = 3, lo = 0; /* d[lo..3] hold control points k-3+lo .. k */
  for (int r = 0; r < der; r++, p--) {
    lo++;
    for (int j = 3; j >= lo; j--) {
      int32_t g = k - 3 + j; /* Q_g = p (P_g - P_{g-1}) / (U_{g+p} - U_g) */
      double f = (double)p / (U[g + p] - U[g]);
      d[j][0] = f * (d[j][0] - d[j - 1][0]);
      d[j][1] = f * (d[j][1] - d[j - 1][1]);
    }
  }
  for (int r = 1; r <= p; r++) {
    for (int j = 3; j >= lo + r; j--) {
      int32_t g = k - 3 + j;
      double a = (w - U[g]) / (U[g + p + 1 - r] - U[g]);
      d[j][0] = (1.0 - a) * d[j - 1][0] + a * d[j][0];
      d[j][1] = (1.0 - a) * d[j - 1][1] + a * d[j][1];
    }
  }
  out[0] = d[3][0];
  out[1] = d[3][1];
}

/* Derivative of order der at any u (wrapped or clamped first). */
static void eval_der(const aq_bspline *s, double u, int der, double out[2]) {
  double w = norm_u(s, u);
  eval_span(s, w, find_span(s, w), der, out);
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

/* Tridiagonal system with partial pivoting (as LAPACK's gtsv): dl[n-1]
 * sub-, d[n] main, du[n-1] super-diagonal, du2[n] scratch for the fill-in;
 * all destroyed.  b is [n][nrhs] (nrhs <= 4), overwritten by the solution.
 * Returns 0 when singular. */
static int solve_tri(double *dl, double *d, double *du, double *du2, double *b,
                     int32_t n, int nrhs) {
  for (int32_t i = 0; i < n; i++) du2[i] = 0.0;
  for (int32_t i = 0; i + 1 < n; i++) {
    if (fabs(d[i]) >= fabs(dl[i])) { /* no row swap */
      if (fabs(d[i]) < 1e-300) return 0;
      double f = dl[i] / d[i];
      d[i + 1] -= f * du[i];
      for (int j = 0; j < nrhs; j++) b[nrhs * (i + 1) + j] -= f * b[nrhs * i + j];
      dl[i] = 0.0;
    } else { /* swap rows i and i+1 */
      double f = d[i] / dl[i];
      d[i] = dl[i];
      double t = d[i + 1];
      d[i + 1] = du[i] - f * t;
      if (i + 2 < n) {
        du2[i] = du[i + 1];
        du[i + 1] = -f * du2[i];
      }
      du[i] = t;
      for (int j = 0; j < nrhs; j++) {
        double bi = b[nrhs * i + j];
        b[nrhs * i + j] = b[nrhs * (i + 1) + j];
        b[nrhs * (i + 1) + j] = bi - f * b[nrhs * (i + 1) + j];
      }
    }
  }
  if (fabs(d[n - 1]) < 1e-300) return 0;
  for (int j = 0; j < nrhs; j++) {
    for (int32_t i = n - 1; i >= 0; i--) {
      double acc = b[nrhs * i + j];
      if (i + 1 < n) acc -= du[i] * b[nrhs * (i + 1) + j];
      if (i + 2 < n) acc -= du2[i] * b[nrhs * (i + 2) + j];
      b[nrhs * i + j] = acc / d[i];
    }
  }
  return 1;
}

/* Put value v at (row, col) of the tridiagonal matrix (dl, d, du), or of
 * the corners (closed curves: c[0] = A[0][n-1], c[1] = A[n-1][0]).
 * Returns 0 if the entry lies outside that structure. */
static int put(double *dl, double *d, double *du, double *c, int32_t n,
               int32_t row, int32_t col, double v) {
  if (v == 0.0) return 1;
  if (col == row) d[row] += v;
  else if (col == row + 1) du[row] += v;
  else if (col == row - 1) dl[col] += v;
  else if (c && n >= 3 && row == 0 && col == n - 1) c[0] += v;
  else if (c && n >= 3 && row == n - 1 && col == 0) c[1] += v;
  else return 0;
  return 1;
}

void aq_bspline_destroy(aq_bspline *s) {
  if (!s) return;
  free(s->t);
  free(s->cp);
  free(s->knots);
  free(s);
}

/* The interpolation system: tridiagonal (dl, dg, du; du2 scratch), the
 * corners of a closed curve's cyclic matrix, right-hand sides b[nu][nrhs]. */
typedef struct bsys {
  double *dl, *dg, *du, *du2, *b;
  double corner[2];
  int32_t nu;
  int nrhs;
} bsys;

/* Chord-length parameters t[0..n] (t[n]: closed only); 0 when two
 * consecutive points coincide. */
static int chord_params(aq_bspline *s, const double *xy, int32_t n) {
  s->t[0] = 0.0;
  for (int32_t i = 1; i <= n; i++) {
    if (i == n && !s->closed) break;
    int32_t j = i % n;
    double dx = xy[2 * j] - xy[2 * (i - 1)], dy = xy[2 * j + 1] - xy[2 * (i - 1) + 1];
    double d = sqrt(dx * dx + dy * dy);
    if (!(d > 0.0)) return 0;
    s->t[i] = s->t[i - 1] + d;
  }
  return 1;
}

/* Knots: periodic (closed) or clamped with the interior parameters (open). */
static void make_knots(aq_bspline *s, int32_t n) {
  double *U = s->knots;
  if (s->closed) {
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
}

/* Interpolation rows (open: row j+1 for interior points; closed: the
 * unknown of control point c is column (c - 1) mod n), then the natural
 * ends C'' = 0 (open) or the Woodbury columns e0, e_{n-1} (closed). */
static aq_status fill_rows(const aq_bspline *s, const double *xy, int32_t n, bsys *y) {
  const double *U = s->knots;
  int closed = s->closed, nrhs = y->nrhs;
  for (int32_t i = 0; i < n; i++) {
    double u = s->t[i];
    int32_t k = find_span(s, u);
    int32_t row = closed ? i : (i == 0 ? 0 : (i == n - 1 ? n + 1 : i + 1));
    for (int32_t c = k - 3; c <= k; c++) {
      double v = cdb(U, c, 3, u, 0, k, 0.0);
      int32_t col = closed ? (c % n + n - 1) % n : c;
      if (!put(y->dl, y->dg, y->du, closed ? y->corner : NULL, y->nu, row, col, v)) return AQ_ERR_INTERNAL;
    }
    y->b[nrhs * row] = xy[2 * i];
    y->b[nrhs * row + 1] = xy[2 * i + 1];
  }
  if (closed) {
    y->b[2] = 1.0;
    y->b[nrhs * (n - 1) + 3] = 1.0;
    return AQ_OK;
  }
  for (int e = 0; e < 2; e++) {
    double u = e ? s->umax : s->umin;
    int32_t k = find_span(s, u), row = e ? n : 1;
    for (int32_t c = k - 3; c <= k; c++)
      if (!put(y->dl, y->dg, y->du, NULL, y->nu, row, c, cdb(U, c, 3, u, 2, k, 0.0))) return AQ_ERR_INTERNAL;
  }
  return AQ_OK;
}

/* A = T + e0 c0 e_{n-1}^T + e_{n-1} c1 e0^T: with T [x y z0 z1] =
 * [bx by e0 e_{n-1}] solved, x -= Z (I + V^T Z)^-1 V^T x with
 * V^T x = (c0 x[n-1], c1 x[0]).  0 when I + V^T Z is singular. */
static int woodbury(bsys *y, int32_t n) {
  int nrhs = y->nrhs;
  double *b = y->b;
  const double *z0 = b + nrhs * (size_t)(n - 1), *zf = b; /* rows n-1 and 0 */
  double m00 = 1.0 + y->corner[0] * z0[2], m01 = y->corner[0] * z0[3];
  double m10 = y->corner[1] * zf[2], m11 = 1.0 + y->corner[1] * zf[3];
  double det = m00 * m11 - m01 * m10;
  if (!(fabs(det) > 1e-14 * (fabs(m00 * m11) + fabs(m01 * m10)))) return 0;
  for (int j = 0; j < 2; j++) {
    double r0 = y->corner[0] * z0[j], r1 = y->corner[1] * zf[j];
    double y0 = (m11 * r0 - m01 * r1) / det, y1 = (m00 * r1 - m10 * r0) / det;
    for (int32_t i = 0; i < n; i++)
      b[nrhs * i + j] -= b[nrhs * i + 2] * y0 + b[nrhs * i + 3] * y1;
  }
  return 1;
}

/* Control points of s from its parameters and knots. */
static aq_status solve_control_points(aq_bspline *s, const double *xy, int32_t n) {
  bsys y;
  y.nu = s->closed ? n : s->ncp;  /* unknowns */
  y.nrhs = s->closed ? 4 : 2;     /* closed: x, y and the two Woodbury columns */
  y.corner[0] = y.corner[1] = 0.0;
  size_t nw = (size_t)y.nu * (size_t)(4 + y.nrhs);
  double *w = calloc(nw, sizeof(double));
  if (!w) return AQ_ERR_NOMEM;
  y.dl = w;
  y.dg = w + y.nu;
  y.du = w + 2 * (size_t)y.nu;
  y.du2 = w + 3 * (size_t)y.nu;
  y.b = w + 4 * (size_t)y.nu;
  aq_status st = fill_rows(s, xy, n, &y);
  if (st == AQ_OK && (!solve_tri(y.dl, y.dg, y.du, y.du2, y.b, y.nu, y.nrhs) || (s->closed && !woodbury(&y, n))))
    st = AQ_ERR_ARG;
  if (st == AQ_OK)
    for (int32_t c = 0; c < s->ncp; c++) {
      int32_t j = s->closed ? (c % n + n - 1) % n : c;
      s->cp[2 * c] = y.b[y.nrhs * j];
      s->cp[2 * c + 1] = y.b[y.nrhs * j + 1];
    }
  free(w);
  return st;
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
  aq_status st = AQ_ERR_NOMEM;
  if (s->t && s->cp && s->knots) st = chord_params(s, xy, n) ? AQ_OK : AQ_ERR_ARG;
  if (st == AQ_OK) {
    make_knots(s, n);
    st = solve_control_points(s, xy, n);
  }
  if (st != AQ_OK) {
    aq_bspline_destroy(s);
    return st;
  }
  *out = s;
  return AQ_OK;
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
  /* [a, b] lies within one knot span (callers split at the knots): find it
   * once, at the midpoint */
  double h = 0.5 * (b - a), wm = norm_u(s, 0.5 * (a + b)), acc = 0.0;
  int32_t k = find_span(s, wm);
  for (int i = 0; i < 5; i++) {
    double d[2], wi = wm + h * x[i];
    if (wi >= s->knots[k] && wi <= s->knots[k + 1]) eval_span(s, wi, k, 1, d);
    else eval_der(s, a + (1.0 + x[i]) * h, 1, d); /* not within the span */
    acc += w[i] * sqrt(d[0] * d[0] + d[1] * d[1]);
  }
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
  if (!(s->t[last] > w)) return INFINITY;
  int32_t lo = 0, hi = last; /* smallest j with t[j] > w lies in [lo, hi] */
  while (lo < hi) {
    int32_t mid = lo + (hi - lo) / 2;
    if (s->t[mid] > w) hi = mid; else lo = mid + 1;
  }
  double nb = s->t[lo] + shift;
  if (!(nb > u)) { /* rounding of the shift: take the break after it */
    if (lo < last) nb = s->t[lo + 1] + shift;
    else if (s->closed) nb = s->t[1] + shift + (s->umax - s->umin);
    else nb = INFINITY;
  }
  return nb;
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

/* The parameter at arc length len from u0 walking in direction dir (+1:
 * increasing u, -1: decreasing), clamped at the open curve's end: the
 * bracket [near, far] grows from the speed at u0, then Newton's method
 * safeguarded by bisection.  The expressions are those of the forward walk
 * times dir, so dir = +1 computes exactly what the forward walk did. */
static double param_along(const aq_bspline *s, double u0, double len, double dir) {
  if (len <= 0.0) return u0;
  double end = dir > 0.0 ? s->umax : s->umin;
  double sp0 = speed(s, u0);
  double step = sp0 > 0.0 ? 1.5 * len / sp0 : 0.01 * (s->umax - s->umin);
  double near = u0, far = u0 + dir * step, cur_far = dir * aq_bspline_arclen(s, u0, far);
  while (cur_far < len) {
    if (!s->closed && dir * (far - end) >= 0.0) return end;
    double nf = far + 2.0 * (far - u0);
    if (!s->closed && dir * (nf - end) > 0.0) nf = end;
    cur_far += dir * aq_bspline_arclen(s, far, nf);
    far = nf;
  }
  double u = u0 + (far - u0) * len / cur_far;
  double cur = dir * aq_bspline_arclen(s, u0, u);
  double tol = 1e-12 * len;
  for (int it = 0; it < 60; it++) {
    double f = cur - len; /* > 0: u went too far */
    if (fabs(f) <= tol) break;
    if (f < 0.0) near = u; else far = u;
    double sp = speed(s, u);
    double nu = sp > 0.0 ? u - dir * f / sp : 0.5 * (near + far);
    if (!(dir * (nu - near) > 0.0 && dir * (far - nu) > 0.0)) nu = 0.5 * (near + far);
    cur += dir * aq_bspline_arclen(s, u, nu);
    u = nu;
  }
  return u;
}

double aq_bspline_param_at_length(const aq_bspline *s, double u0, double len) {
  return param_along(s, u0, len, 1.0);
}

double aq_bspline_param_before_length(const aq_bspline *s, double u0, double len) {
  return param_along(s, u0, len, -1.0);
}
