/* aq_import_simplify.h -- the vertices of an imported border that the
 * model keeps: Douglas-Peucker within a tolerance, and the corners where a
 * smooth curve must stop.  Pure geometry (no GDAL). */
#ifndef AQ_IMPORT_SIMPLIFY_H
#define AQ_IMPORT_SIMPLIFY_H

#include <stdint.h>

#include "aq_status.h"

/* Douglas-Peucker over the chain idx[0..n) of points vxy[2*idx[i]]: sets
 * keep[i] = 1 for the points kept (the ends always; every dropped point
 * is within tol of the chord of the kept points around it).  A closed
 * chain (idx[0] == idx[n-1]) also keeps its two points farthest apart
 * from the start, so that it stays a polygon.  In: vxy, idx (not owned).
 * Out: keep[n] (caller's).  AQ_ERR_NOMEM. */
aq_status aq_simplify_dp(const double *vxy, const int32_t *idx, int32_t n, double tol,
                         uint8_t *keep);

/* The same with a tolerance per point, tol[n] (In, caller's): every
 * dropped point i lies within tol[i] of its chord; a point with tol[i] < 0
 * is kept.  With all tol[i] equal, the rule of aq_simplify_dp.
 * AQ_ERR_NOMEM. */
aq_status aq_simplify_dp_local(const double *vxy, const int32_t *idx, int32_t n, const double *tol,
                               uint8_t *keep);

/* Turning angle at b (degrees, 0: straight on) of the path a -> b -> c. */
double aq_simplify_turn(const double *a, const double *b, const double *c);

#endif /* AQ_IMPORT_SIMPLIFY_H */
