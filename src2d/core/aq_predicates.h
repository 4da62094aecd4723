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

/* The floating-point filters in front of the exact predicates, written
 * once: the determinant is decided when its magnitude exceeds a bound on
 * its rounding error (Shewchuk's first-stage bounds), *det and *sum are
 * what the exact stage goes on from.  Valid only in files compiled
 * without FP contraction: the build compiles all of src2d so
 * (CMakeLists.txt). */
#define AQ_PRED_U (0x1p-53) /* unit roundoff */
#define AQ_ORIENT_BOUND ((4.0 + 64.0 * AQ_PRED_U) * AQ_PRED_U)
#define AQ_INCIRCLE_BOUND ((12.0 + 256.0 * AQ_PRED_U) * AQ_PRED_U)

static inline int aq_orient2d_filter(const double *a, const double *b, const double *c,
                                     double *det, double *sum) {
  double l = (a[0] - c[0]) * (b[1] - c[1]);
  double r = (a[1] - c[1]) * (b[0] - c[0]);
  *det = l - r;
  *sum = fabs(l) + fabs(r);
  return fabs(*det) > AQ_ORIENT_BOUND * *sum;
}

static inline int aq_incircle_filter(const double *a, const double *b, const double *c,
                                     const double *d, double *det, double *perm) {
  double adx = a[0] - d[0], ady = a[1] - d[1];
  double bdx = b[0] - d[0], bdy = b[1] - d[1];
  double cdx = c[0] - d[0], cdy = c[1] - d[1];
  double bc1 = bdx * cdy, bc2 = cdx * bdy;
  double ca1 = cdx * ady, ca2 = adx * cdy;
  double ab1 = adx * bdy, ab2 = bdx * ady;
  double la = adx * adx + ady * ady;
  double lb = bdx * bdx + bdy * bdy;
  double lc = cdx * cdx + cdy * cdy;
  *det = la * (bc1 - bc2) + lb * (ca1 - ca2) + lc * (ab1 - ab2);
  *perm = la * (fabs(bc1) + fabs(bc2)) + lb * (fabs(ca1) + fabs(ca2)) +
          lc * (fabs(ab1) + fabs(ab2));
  return fabs(*det) > AQ_INCIRCLE_BOUND * *perm;
}

/* The predicates with their filter inlined, for the hot loops of the
 * triangle stage, which cannot afford a call per test. */
static inline double aq_orient2d_inline(const double *a, const double *b, const double *c) {
  double det, sum;
  return aq_orient2d_filter(a, b, c, &det, &sum) ? det : aq_orient2d(a, b, c);
}

static inline double aq_incircle_inline(const double *a, const double *b, const double *c,
                                        const double *d) {
  double det, perm;
  return aq_incircle_filter(a, b, c, d, &det, &perm) ? det : aq_incircle(a, b, c, d);
}

#endif /* AQ_PREDICATES_H */
