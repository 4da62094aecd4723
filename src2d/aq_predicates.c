/* aq_predicates.c -- TEMPORARY plain floating-point predicates so the tree
 * builds; being replaced by the adaptive-exact implementation. */
#include "aq_predicates.h"

double aq_orient2d(const double a[2], const double b[2], const double c[2]) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

double aq_incircle(const double a[2], const double b[2], const double c[2],
                   const double d[2]) {
  double adx = a[0] - d[0], ady = a[1] - d[1];
  double bdx = b[0] - d[0], bdy = b[1] - d[1];
  double cdx = c[0] - d[0], cdy = c[1] - d[1];
  double al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
  return adx * (bdy * cl - bl * cdy) - ady * (bdx * cl - bl * cdx) + al * (bdx * cdy - bdy * cdx);
}

static int sgn(double v) { return (v > 0) - (v < 0); }
int aq_orient2d_exact_sign(const double a[2], const double b[2], const double c[2]) {
  return sgn(aq_orient2d(a, b, c));
}
int aq_incircle_exact_sign(const double a[2], const double b[2], const double c[2],
                           const double d[2]) {
  return sgn(aq_incircle(a, b, c, d));
}
