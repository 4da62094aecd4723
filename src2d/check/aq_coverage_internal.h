/* aq_coverage_internal.h -- private to aq_coverage*.c: the model's loop
 * edges as the coverage oracle sees them (aq_coverage_model.c). */
#ifndef AQ_COVERAGE_INTERNAL_H
#define AQ_COVERAGE_INTERNAL_H

#include <stdint.h>

#include "aq_bspline.h"
#include "aq_coverage.h"

/* Compensated (Neumaier) sum: a million element areas add up to within a
 * few ulps of the total. */
typedef struct cv_sum { double s, c; } cv_sum;
void cv_sum_add(cv_sum *s, double x);
static inline double cv_sum_get(const cv_sum *s) { return s->s + s->c; }

/* The model's geometry, built once per check.  Owns the splines and the
 * edge table (cv_model_free). */
typedef struct cv_model {
  const aq_model *md;
  double ox, oy;      /* centre of the bounding box: Green integrals are
                       * taken about it, so that far-away models lose no
                       * digits to cancellation                         */
  double diag;        /* bounding-box diagonal                           */
  double rmax;        /* largest coordinate magnitude                    */
  double tol_on;      /* distance within which a node lies on an edge    */
  aq_bspline **spl;   /* [ncurves] the model's curves                    */
  uint64_t hmask;     /* edge table: undirected point pair ->             */
  uint64_t *hkey;     /*   key (UINT64_MAX: empty)                        */
  int32_t *hcurve;    /*   curve along the pair, -1                       */
  int32_t *hspan;     /*   index of the pair's first point in the curve   */
  int32_t *hcount;    /*   loop edges along the pair (1: an outer edge)   */
} cv_model;

/* One loop edge from point p to point q: a segment, or the span of spline
 * spl from parameter u0 (at p) to u1 (at q; u1 < u0 when the loop runs
 * against the curve). */
typedef struct cv_edge {
  int32_t p, q;
  const aq_bspline *spl; /* NULL: straight                                */
  double u0, u1;
  int outer;             /* no other loop runs along it                   */
} cv_edge;

int cv_model_init(cv_model *g, const aq_model *md); /* 0: out of memory */
void cv_model_free(cv_model *g);
cv_edge cv_model_edge(const cv_model *g, int32_t p, int32_t q);

/* Half the Green integral of the edge about (ox, oy): its share of the
 * signed area of a loop. */
double cv_edge_green(const cv_model *g, const cv_edge *e);
/* Length of the edge (arc length on a curve). */
double cv_edge_length(const cv_model *g, const cv_edge *e);

/* Where x lies along e: *t = 0 at p, 1 at q (by projection onto the
 * segment or the spline span); returns 1 if x is on the edge (within
 * tol_on), 0 otherwise. */
int cv_edge_locate(const cv_model *g, const cv_edge *e, const double *x, double *t);
/* Spline parameter at position t along e (t as cv_edge_locate gives it). */
double cv_edge_param(const cv_edge *e, double t);

/* Area between the arc of e from parameter ua to ub and the chord xa-xb
 * (0 on a straight edge): what a mesh edge along the arc leaves out. */
double cv_piece_correction(const cv_model *g, const cv_edge *e, double ua, double ub,
                           const double *xa, const double *xb);

#endif /* AQ_COVERAGE_INTERNAL_H */
