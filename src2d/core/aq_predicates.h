/* aq_predicates.h -- robust geometric predicates.
 *
 * Each predicate returns a value whose SIGN is always correct (exact
 * arithmetic decides whenever the floating-point filter cannot).  The
 * magnitude is only an approximation.  aq_predicates.c is compiled
 * without fast-math and without FP contraction; do not change that.
 */
#ifndef AQ_PREDICATES_H
#define AQ_PREDICATES_H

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

#endif /* AQ_PREDICATES_H */
