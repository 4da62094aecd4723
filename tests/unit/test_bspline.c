/* test_bspline.c -- interpolating cubic B-splines: through every data point,
 * periodic closed curves (C2 at the seam), partition of unity of the
 * Cox-de Boor basis, straight data -> straight curve, arc length. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aq_bspline.h"
#include "aq_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void check_interpolates(const double *xy, int n, int closed) {
  aq_bspline *s = NULL;
  AQ_CHECK(aq_bspline_create(xy, n, closed, &s) == AQ_OK);
  if (!s) return;
  int nd = closed ? n - (xy[0] == xy[2 * n - 2] && xy[1] == xy[2 * n - 1]) : n;
  double worst = 0.0;
  for (int i = 0; i < nd; i++) {
    double p[2];
    aq_bspline_eval(s, aq_bspline_param(s, i), p);
    worst = fmax(worst, hypot(p[0] - xy[2 * i], p[1] - xy[2 * i + 1]));
  }
  AQ_CHECK_MSG(worst < 1e-12 * 100, "interpolation error %g (closed %d, n %d)", worst, closed, n);
  /* partition of unity: sum of all basis functions is 1 over the range */
  for (int k = 0; k <= 200; k++) {
    double u = s->umin + (s->umax - s->umin) * k / 200.0;
    if (closed && k == 200) break;
    double sum = 0.0;
    for (int i = 0; i < s->ncp; i++) sum += aq_bspline_basis(s, i, 3, u, 0);
    AQ_CHECK_MSG(fabs(sum - 1.0) < 1e-12, "partition of unity at u=%g: %g", u, sum);
    /* derivatives of the basis sum to zero */
    double dsum = 0.0;
    for (int i = 0; i < s->ncp; i++) dsum += aq_bspline_basis(s, i, 3, u, 1);
    AQ_CHECK(fabs(dsum) < 1e-9);
    /* evaluation equals the full basis sum (Cox-de Boor over all functions) */
    double p[2], q[2] = {0, 0};
    aq_bspline_eval(s, u, p);
    for (int i = 0; i < s->ncp; i++) {
      double b = aq_bspline_basis(s, i, 3, u, 0);
      q[0] += b * s->cp[2 * i];
      q[1] += b * s->cp[2 * i + 1];
    }
    AQ_CHECK(hypot(p[0] - q[0], p[1] - q[1]) < 1e-10);
  }
  aq_bspline_destroy(s);
}

int main(void) {
  /* an irregular open polyline */
  double open[] = {0, 0, 1, 2, 3, 2.5, 4, 0.5, 6, 1, 7.5, 3, 9, 2};
  check_interpolates(open, 7, 0);
  /* closed: 10 points of a star-like outline (first point repeated) */
  double cl[22];
  for (int i = 0; i < 10; i++) {
    double t = 2 * M_PI * i / 10.0, r = 5 + 1.5 * sin(3 * t) + 0.3 * (i % 2);
    cl[2 * i] = r * cos(t);
    cl[2 * i + 1] = r * sin(t);
  }
  cl[20] = cl[0];
  cl[21] = cl[1];
  check_interpolates(cl, 11, 1);
  check_interpolates(cl, 10, 1);
  /* long curves (banded solver): 5,000 unevenly spaced points of a wavy
   * outline, as an open and as a closed curve */
  {
    int nbig = 5000;
    double *big = malloc(sizeof(double) * 2 * (size_t)nbig);
    if (!big) abort();
    for (int i = 0; i < nbig; i++) {
      double t = 2 * M_PI * (i + 0.4 * sin(0.37 * i)) / nbig, r = 5 + 0.8 * sin(40 * t);
      big[2 * i] = r * cos(t);
      big[2 * i + 1] = r * sin(t);
    }
    check_interpolates(big, nbig, 0);
    check_interpolates(big, nbig, 1);
    free(big);
  }
  /* minimal cases */
  double three[] = {0, 0, 1, 1, 2, 0};
  check_interpolates(three, 3, 0);
  check_interpolates(three, 3, 1);

  /* periodic: position, first and second derivative match at the seam */
  {
    aq_bspline *s = NULL;
    AQ_CHECK(aq_bspline_create(cl, 11, 1, &s) == AQ_OK);
    double e = 1e-7 * (s->umax - s->umin);
    for (int order = 0; order <= 2; order++) {
      double a[2], b[2];
      if (order == 0) {
        aq_bspline_eval(s, s->umax - e, a);
        aq_bspline_eval(s, s->umin + e, b);
      } else {
        aq_bspline_deriv(s, s->umax - e, order, a);
        aq_bspline_deriv(s, s->umin + e, order, b);
      }
      double sc = fmax(1.0, hypot(a[0], a[1]));
      AQ_CHECK_MSG(hypot(a[0] - b[0], a[1] - b[1]) < 1e-5 * sc, "seam jump in derivative %d", order);
    }
    /* and the wrap: u and u + period give the same point */
    double p[2], q[2];
    aq_bspline_eval(s, s->umin + 0.3, p);
    aq_bspline_eval(s, s->umax + 0.3, q);
    AQ_CHECK(hypot(p[0] - q[0], p[1] - q[1]) < 1e-12);
    /* the open spline through the same points is NOT periodic in curvature */
    aq_bspline *o = NULL;
    AQ_CHECK(aq_bspline_create(cl, 11, 0, &o) == AQ_OK);
    double a[2], b[2];
    aq_bspline_deriv(o, o->umax, 1, a);
    aq_bspline_deriv(o, o->umin, 1, b);
    AQ_CHECK(hypot(a[0] - b[0], a[1] - b[1]) > 1e-3);
    /* on the open curve, walking back stops at its start */
    double Lo = aq_bspline_arclen(o, o->umin, o->umax), um = 0.5 * (o->umin + o->umax);
    double wb = aq_bspline_param_before_length(o, um, 0.25 * Lo);
    AQ_CHECK(fabs(aq_bspline_arclen(o, wb, um) - 0.25 * Lo) < 1e-9 * Lo);
    AQ_CHECK(aq_bspline_param_before_length(o, um, 2 * Lo) == o->umin);
    aq_bspline_destroy(o);
    /* arc length: full period is longer than the chord polygon, and additive */
    double L = aq_bspline_arclen(s, s->umin, s->umax), poly = s->umax - s->umin;
    AQ_CHECK(L > poly && L < 1.2 * poly);
    double u1 = s->umin + 0.37 * poly, u2 = s->umax + 0.21 * poly;
    double l1 = aq_bspline_arclen(s, s->umin, u1), l2 = aq_bspline_arclen(s, u1, u2);
    double l3 = aq_bspline_arclen(s, s->umin, u2);
    AQ_CHECK(fabs(l1 + l2 - l3) < 1e-9 * L);
    AQ_CHECK(fabs(l3 - L - aq_bspline_arclen(s, s->umin, s->umin + 0.21 * poly)) < 1e-9 * L);
    double u = aq_bspline_param_at_length(s, u1, 0.5 * L);
    AQ_CHECK(fabs(aq_bspline_arclen(s, u1, u) - 0.5 * L) < 1e-9 * L);
    /* walking back: across the seam too (a closed curve's parameter wraps) */
    for (int k = 1; k <= 9; k++) {
      double len = 0.1 * k * L, w = aq_bspline_param_before_length(s, u1, len);
      AQ_CHECK_MSG(w < u1 && fabs(aq_bspline_arclen(s, w, u1) - len) < 1e-9 * L,
                   "back %g from %g: %g", len, u1, w);
    }
    aq_bspline_destroy(s);
  }
  /* circle: arc length close to 2 pi r with 24 points */
  {
    double c[50];
    for (int i = 0; i < 24; i++) {
      c[2 * i] = 3 * cos(2 * M_PI * i / 24);
      c[2 * i + 1] = 3 * sin(2 * M_PI * i / 24);
    }
    aq_bspline *s = NULL;
    AQ_CHECK(aq_bspline_create(c, 24, 1, &s) == AQ_OK);
    double L = aq_bspline_arclen(s, s->umin, s->umax);
    AQ_CHECK_MSG(fabs(L - 6 * M_PI) < 1e-4 * 6 * M_PI, "circle length %g", L);
    double worst = 0.0;
    for (int k = 0; k < 480; k++) {
      double p[2];
      aq_bspline_eval(s, s->umin + (s->umax - s->umin) * k / 480.0, p);
      worst = fmax(worst, fabs(hypot(p[0], p[1]) - 3.0));
    }
    AQ_CHECK_MSG(worst < 1e-3, "circle radius error %g", worst);
    aq_bspline_destroy(s);
  }
  /* straight data: the curve is the straight line */
  {
    double line[] = {1, 1, 2, 3, 2.5, 4, 4, 7, 4.2, 7.4};
    aq_bspline *s = NULL;
    AQ_CHECK(aq_bspline_create(line, 5, 0, &s) == AQ_OK);
    double worst = 0.0;
    for (int k = 0; k <= 300; k++) {
      double p[2];
      aq_bspline_eval(s, s->umin + (s->umax - s->umin) * k / 300.0, p);
      worst = fmax(worst, fabs((p[1] - 1) - 2 * (p[0] - 1)) / sqrt(5.0));
    }
    AQ_CHECK_MSG(worst < 1e-12, "straight data deviates by %g", worst);
    double L = aq_bspline_arclen(s, s->umin, s->umax);
    AQ_CHECK(fabs(L - hypot(3.2, 6.4)) < 1e-9);
    aq_bspline_destroy(s);
  }
  /* coinciding consecutive points are refused */
  {
    double bad[] = {0, 0, 1, 1, 1, 1, 2, 0};
    aq_bspline *s = NULL;
    AQ_CHECK(aq_bspline_create(bad, 4, 0, &s) == AQ_ERR_ARG && s == NULL);
  }
  return aq_test_result("test_bspline");
}
