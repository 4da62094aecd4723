/* aq_coverage.h -- the coverage oracle: does a 2D mesh cover the MODEL?
 *
 * aq_mesh2d_check() compares a mesh with the discretised boundary that the
 * pipeline itself produced, so it cannot see a fault upstream of that
 * boundary (a loop point lost while the model was rewritten, say).  This
 * validator reads only the mesh's coordinates, elements and domains, and
 * the model's points, loops, curves and wells:
 *
 *   1. every model point of every loop is a mesh node (same coordinates,
 *      bit for bit: model points are fixed nodes), used by that domain;
 *      every well is a node used by its domain;
 *   2. the mesh edges that bound a domain (a domain's element on one side,
 *      no element of the same domain on the other) tile the domain's loop
 *      edges exactly once each, walked in loop order from point to point,
 *      each mesh edge on its model edge: on the segment, or on the curve's
 *      B-spline (found by projection, within round-off) and moving forward
 *      along it; no bounding mesh edge is left over;
 *   3. per domain, the mesh area plus the area between every curved
 *      bounding mesh edge and its arc equals the domain's exact area from
 *      the model (Green's theorem: exact for straight edges, Gauss-Legendre
 *      on every spline span for curved ones, where it is exact too: the
 *      integrand is a polynomial of degree 5 on a span);
 *   4. the mesh's total area equals the area inside the model's outer
 *      edges (loop edges no other loop runs along backwards): no gap and
 *      no overlap between domains.
 * Bounds (relative to the model, no absolute epsilon): a node lies on an
 * edge when it is within AQ_COVERAGE_ON_EDGE times the model's size plus
 * a few ulps of the largest coordinate; areas agree within
 * AQ_COVERAGE_AREA_REL of the domain's area plus the rounding of boundary
 * nodes (16 ulps of the largest coordinate times the domain's perimeter).
 * Without the arc corrections of item 3 the mesh area differs from the
 * model's by the chord error, reported as chord_area.
 *
 * The mesh must have no split river nodes (run it before
 * aq_river_split_nodes): two nodes at one model point are an error.
 * Cost: linear in the mesh (one bucket pass over the half-edges, one pass
 * over the nodes), plus a projection per node on a curved edge.
 */
#ifndef AQ_COVERAGE_H
#define AQ_COVERAGE_H

#include <stdint.h>

#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* Relative tolerance of "this node lies on that model edge", times the
 * model's bounding-box diagonal: far below any spacing a model can ask
 * for, far above the rounding of a node placed on a segment or a spline. */
#define AQ_COVERAGE_ON_EDGE 1e-9
/* Relative area tolerance per domain: the issue of the oracle asks for
 * 1e-12 on straight-edged domains; sums of a million element areas stay
 * within it with compensated summation. */
#define AQ_COVERAGE_AREA_REL 1e-12

/* Figures of one check; arrays owned by the struct (aq_coverage_free). */
typedef struct aq_coverage {
  int32_t ndomains;
  double *model_area;  /* Out: [ndomains] exact area from the model          */
  double *mesh_area;   /* Out: [ndomains] sum of the element areas           */
  double *chord_area;  /* Out: [ndomains] area between arcs and their chords:
                        * model_area - mesh_area up to round-off              */
  double *rel_error;   /* Out: [ndomains] |mesh + chord - model| / model      */
  double max_rel_error;/* Out: worst of rel_error                             */
  double union_model;  /* Out: area inside the model's outer edges            */
  double union_mesh;   /* Out: total mesh area plus all arc corrections       */
  int32_t nbound_edges;/* Out: mesh edges walked along the model's loops      */
} aq_coverage;

/* Check mesh m against model md (the domains of m are md's, in order).
 * out may be NULL; when given it is filled (free with aq_coverage_free)
 * also when the check fails, as far as it got.  AQ_OK, or AQ_ERR_INTERNAL
 * with d naming the model file, the line of the domain, loop or point,
 * and what is missing (the missing area, the uncovered edge); AQ_ERR_NOMEM. */
aq_status aq_coverage_check(const aq_mesh2d *m, const aq_model *md, aq_coverage *out,
                            aq_diag *d);

/* Free the arrays of a coverage report (the struct is the caller's). */
void aq_coverage_free(aq_coverage *c);

/* Exact area of domain dom of md (its outer loop minus its holes, curved
 * edges on their splines).  Returns a negative value when out of memory. */
double aq_model_domain_area(const aq_model *md, int32_t dom);

#endif /* AQ_COVERAGE_H */
