/* aq_bspline.h -- cubic B-splines that interpolate given points.
 *
 * A curve of the model (`curve` statement) is the cubic B-spline through
 * its listed points, parameterised by chord length: the parameter of data
 * point i is the summed distance between consecutive data points up to i.
 *   open curve:   clamped knots (4-fold at both ends, interior knots at the
 *                 data parameters), natural end conditions (C'' = 0 at the
 *                 two ends); n >= 2 points (2 points give a straight line).
 *   closed curve: periodic knots at the data parameters; the curve is C2
 *                 everywhere, also across its first point; n >= 3 distinct
 *                 points.  Parameters outside [umin, umax) wrap around.
 * Basis functions follow the Cox-de Boor recursion (a term whose
 * denominator is zero counts as zero).
 */
#ifndef AQ_BSPLINE_H
#define AQ_BSPLINE_H

#include <stdint.h>

#include "aq_status.h"

typedef struct aq_bspline {
  int closed;        /* 1: periodic curve                                  */
  int32_t ndata;     /* data points (closed: distinct ones)                */
  double *t;         /* [ndata+closed] owned: parameter of data point i;
                        closed: t[ndata] = period (the first point again)  */
  int32_t ncp;       /* control points (closed: ndata + 3, last 3 repeat)  */
  double *cp;        /* [2*ncp] owned                                      */
  int32_t nknots;    /* ncp + 4                                            */
  double *knots;     /* [nknots] owned                                     */
  double umin, umax; /* parameter range (t[0], t[last])                    */
} aq_bspline;

/* Build the interpolating cubic spline through the n points xy[2*n].
 * closed: periodic; a last point equal to the first is dropped.  Out:
 * *out owned by the caller (aq_bspline_destroy).  AQ_ERR_ARG if there are
 * too few points or two consecutive points coincide, AQ_ERR_NOMEM. */
aq_status aq_bspline_create(const double *xy, int32_t n, int closed,
                            aq_bspline **out);

/* Free a spline (NULL allowed). */
void aq_bspline_destroy(aq_bspline *s);

/* Position at parameter u (clamped to the range for open curves, wrapped
 * for closed ones).  Out: xy[2]. */
void aq_bspline_eval(const aq_bspline *s, double u, double xy[2]);

/* Derivative of order 1 or 2 with respect to u.  Out: d[2]. */
void aq_bspline_deriv(const aq_bspline *s, double u, int order, double d[2]);

/* Parameter of data point i (0 <= i <= ndata for closed curves, where
 * i == ndata is the period end). */
double aq_bspline_param(const aq_bspline *s, int32_t i);

/* Arc length from u0 to u1 (u1 >= u0; for closed curves u1 may exceed
 * umax and the length wraps around), adaptive Gauss-Legendre quadrature
 * per knot span.  Returns a negative length if u1 < u0. */
double aq_bspline_arclen(const aq_bspline *s, double u0, double u1);

/* Parameter u >= u0 at which the arc length from u0 reaches `len`
 * (Newton's method safeguarded by bisection). */
double aq_bspline_param_at_length(const aq_bspline *s, double u0, double len);

/* The parameter u <= u0 with arc length len from u to u0 (walking against
 * the parameter); clamped at umin on an open curve. */
double aq_bspline_param_before_length(const aq_bspline *s, double u0, double len);

/* Cox-de Boor value of the basis function N_{i,p} (degree p, 0 <= p <= 3)
 * of the spline's knot vector at u (no wrapping), or its derivative of
 * order der (0..p).  Used by evaluation and by the tests. */
double aq_bspline_basis(const aq_bspline *s, int32_t i, int p, double u, int der);

#endif /* AQ_BSPLINE_H */
