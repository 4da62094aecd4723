/* aq_predicates.h -- robust geometric predicates.
 *
 * Each predicate returns a value whose SIGN is always correct (exact
 * arithmetic decides whenever the floating-point filter cannot).  The
 * magnitude is only an approximation.  aq_predicates.c is compiled
 * without fast-math and without FP contraction; do not change that.
 */
#ifndef AQ_PREDICATES_H
#define AQ_PREDICATES_H

#include <math.h>

/* > 0 if a, b, c are counter-clockwise, < 0 if clockwise, 0 if collinear. */
double aq_orient2d(const double a[2], const double b[2], const double c[2]);

/* > 0 if d lies inside the circle through a, b, c (a, b, c CCW),
 * < 0 outside, 0 on it.  For clockwise a, b, c the sign flips. */
double aq_incircle(const double a[2], const double b[2], const double c[2],
                   const double d[2]);

/* Sign only (-1, 0, +1), always computed exactly (for validators). */
int aq_orient2d_exact_sign(const double a[2], const double b[2], const double c[2]);
int aq_incircle_exact_sign(const double a[2], const double b[2], const double c[2],
                           const double d[2]);

/* Inline floating-point filters in front of the exact predicates: the
 * determinant is returned when its magnitude exceeds a bound on its
 * rounding error (Shewchuk's first-stage bounds, slightly enlarged);
 * otherwise aq_orient2d / aq_incircle decide.  The sign is always exact,
 * provided the including file is compiled without FP contraction, as the
 * bounds require: the build compiles all of src2d so (CMakeLists.txt).
 * For the hot loops of the triangle stage, which cannot afford a call per
 * test. */
static inline double aq_orient2d_inline(const double *a, const double *b, const double *c) {
  double l = (a[0] - c[0]) * (b[1] - c[1]);
  double r = (a[1] - c[1]) * (b[0] - c[0]);
  double det = l - r;
  double bound = 4.5e-16 * (fabs(l) + fabs(r));
  if (det > bound || -det > bound) return det;
  return aq_orient2d(a, b, c);
}

static inline double aq_incircle_inline(const double *a, const double *b, const double *c,
                                     const double *d) {
  double adx = a[0] - d[0], ady = a[1] - d[1];
  double bdx = b[0] - d[0], bdy = b[1] - d[1];
  double cdx = c[0] - d[0], cdy = c[1] - d[1];
  double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  double cdxady = cdx * ady, adxcdy = adx * cdy;
  double adxbdy = adx * bdy, bdxady = bdx * ady;
  double alift = adx * adx + ady * ady;
  double blift = bdx * bdx + bdy * bdy;
  double clift = cdx * cdx + cdy * cdy;
  double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  double perm = (fabs(bdxcdy) + fabs(cdxbdy)) * alift + (fabs(cdxady) + fabs(adxcdy)) * blift +
                (fabs(adxbdy) + fabs(bdxady)) * clift;
  double bound = 1.4e-15 * perm;
  if (det > bound || -det > bound) return det;
  return aq_incircle(a, b, c, d);
}

#endif /* AQ_PREDICATES_H */
