/* aq_fixture.h -- hand-built aq_boundary fixtures for the tests of the
 * triangle stage (independent of aq_boundary_build).
 *
 * Domains are given as polygons whose corners are shared exactly between
 * neighbouring domains.  Every straight side is cut into pieces whose
 * length follows the spacing field; a side shared by two domains is cut
 * once and used by both in opposite directions. */
#ifndef AQ_FIXTURE_H
#define AQ_FIXTURE_H

#include <stdint.h>

#include "aq_boundary.h"

/* Spacing at (x, y); ctx is passed through. */
typedef double (*aq_fixture_spacing_fn)(double x, double y, void *ctx);

typedef struct aq_fixture_poly {
  int32_t domain;   /* In: domain index (polygons sorted by domain)          */
  int32_t n;        /* In: number of corners                                 */
  const double *xy; /* In: [2n] corners, domain on the left (outer CCW, hole CW) */
} aq_fixture_poly;

/* Build a boundary from polygons.  fn may be NULL (constant spacing h).
 * Out: *out, free with aq_fixture_free.  AQ_ERR_ARG if a side is used
 * twice in the same direction or a domain has no polygon. */
aq_status aq_fixture_polygons(const aq_fixture_poly *polys, int32_t npolys, int32_t ndomains,
                              double h, aq_fixture_spacing_fn fn, void *ctx,
                              aq_boundary **out);

/* Add a well (an interior node that must exist) in domain dom. */
aq_status aq_fixture_add_well(aq_boundary *b, double x, double y, double h, int32_t dom);

/* Free a fixture boundary (every array, then the struct).  NULL is fine. */
void aq_fixture_free(aq_boundary *b);

/* Ready-made fixtures (NULL on failure). */
aq_boundary *aq_fixture_square(double x0, double y0, double side, double h);
aq_boundary *aq_fixture_two_squares(double h);        /* [0,1]x[0,1] | [1,2]x[0,1] */
aq_boundary *aq_fixture_grid3x3(double h);            /* 9 unit squares           */
aq_boundary *aq_fixture_hole(double h);               /* [0,3]^2 minus [1,2]^2    */
aq_boundary *aq_fixture_lshape30(double h);           /* L-shape, one 30-degree corner */
aq_boundary *aq_fixture_regular_polygon(int32_t n, double r); /* one node per corner */

#endif /* AQ_FIXTURE_H */
