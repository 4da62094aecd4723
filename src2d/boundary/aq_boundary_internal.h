/* aq_boundary_internal.h -- internals shared by the boundary stage:
 * geometry analysis (aq_geom_analysis.c), node placement
 * (aq_discretise.c), parity control (aq_parity.c) and the public entry
 * points (aq_boundary.c).  Not part of the public API.
 */
#ifndef AQ_BOUNDARY_INTERNAL_H
#define AQ_BOUNDARY_INTERNAL_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_boundary_tuning.h"
#include "aq_bspline.h"
#include "aq_model.h"

/* Geometric features of a model: unique model edges, characteristic points,
 * segments and loop kinds.  Every array is owned (aq_ganalysis_free). */
typedef struct aq_ganalysis {
  int32_t nedges;          /* unique (undirected) model edges             */
  int32_t *ea, *eb;        /* [nedges] end points, as loop `eloop_l` runs  */
  int32_t *eloop_l;        /* [nedges] loop that runs a->b (domain left)   */
  int32_t *eloop_r;        /* [nedges] loop that runs b->a, -1: outer edge */
  int32_t *ecurve;         /* [nedges] curve index or -1 (straight)        */
  int32_t *eseg;           /* [nedges] segment of the edge                 */
  int32_t *loop_edge;      /* [m->loop_start[nloops]] edge of each loop side */
  int8_t *loop_fwd;        /* same: 1 if the loop runs the edge a->b       */
  int32_t *pdeg;           /* [npoints] unique edges at the point          */
  int32_t nchar;
  int32_t *chars;          /* [nchar] characteristic points (pdeg >= 3)    */

  int32_t nsegs;
  int32_t *seg_curve;      /* [nsegs] curve or -1                          */
  int32_t *seg_loop_l;     /* [nsegs] loop with the domain on the left     */
  int32_t *seg_loop_r;     /* [nsegs] loop on the right, -1: outer         */
  int32_t *seg_start;      /* [nsegs+1] into seg_edges; points: into seg_pts
                              with an offset of the segment index          */
  int32_t *seg_edges;      /* edges of the segment, in segment order       */
  int8_t *seg_efwd;        /* 1 if the segment runs the edge a->b          */
  int32_t *seg_pts;        /* [seg_start[nsegs] + nsegs] model points in order;
                              segment s uses seg_pts[seg_start[s]+s ..
                              seg_start[s+1]+s] (one more than edges)      */
  double *seg_pu;          /* same indexing: parameter of each point
                              (straight: 0 and 1; curve: spline parameter,
                              monotonic along the segment)                 */
  int8_t *loop_kind;       /* [nloops] aq_loop_kind                        */
} aq_ganalysis;

/* Find edges, characteristic points, segments and loop kinds; splines[c]
 * gives the parameters of curve c's points.  Out: *g filled (caller frees
 * with aq_ganalysis_free). */
aq_status aq_ganalysis_build(const aq_model *m, aq_bspline *const *splines,
                             aq_ganalysis *g, aq_diag *d);
void aq_ganalysis_free(aq_ganalysis *g);

/* Private geometry behind aq_boundary.geom (owned by the boundary). */
typedef struct aq_bgeom {
  int32_t ncurves;
  aq_bspline **spline;     /* [ncurves] owned                              */
  int32_t nsegs;
  int32_t *pt_start;       /* [nsegs+1] into the pt_* arrays               */
  double *pt_u;            /* parameter of each model point on the segment */
  double *pt_s;            /* arc length from the segment start            */
  double *pt_h;            /* required spacing                             */
  double *pt_xy;           /* [2*...] position                             */
  int32_t *pt_point;       /* model point index of each                    */
  double *edge_u;          /* [2*nedges of the boundary] u at edge ends    */
  /* the spacing limited to the local feature size (aq_feature.c); all
   * NULL when the limit is off.  Piece i (from pt entry i to i+1) whose
   * spacing the limit changed has the table lim_s/lim_h[lim_start[i] ..
   * lim_start[i+1]) of (arc length from the piece start, spacing), linear
   * in between; an empty range keeps the linear spacing of pt_h. */
  int32_t *lim_start;      /* [pt_start[nsegs]+1]                          */
  double *lim_s, *lim_h;
  double *point_h;         /* [model npoints] limited spacing at each point */
} aq_bgeom;

void aq_bgeom_free(aq_bgeom *g);

/* Integral of 1/spacing over one model edge of a segment (piece k of
 * segment s): the ideal number of boundary edges on it. */
double aq_bgeom_piece_integral(const aq_bgeom *g, int32_t s, int32_t k);

/* Build segment geometry (copies parameters, computes arc lengths). */
aq_status aq_bgeom_build(const aq_model *m, const aq_ganalysis *a,
                         aq_bspline **splines, aq_bgeom **out);

/* Number of edges per model edge from the spacing field: n = max(1,
 * round(integral of 1/spacing)).  Out: ne[a->nedges], ideal[a->nedges]. */
void aq_discretise_counts(const aq_ganalysis *a, const aq_bgeom *g,
                          int32_t *ne, double *ideal);

/* Place the nodes and edges of the boundary b (b->geom set, counts given).
 * Fills nodes, edges, segments and loops of b. */
aq_status aq_discretise_nodes(const aq_model *m, const aq_ganalysis *a,
                              const int32_t *ne, aq_boundary *b);

/* Parity control on the counts: raise ne[] on some segments so that every
 * loop has an even number of edges.  Out: seg_added[a->nsegs] (0 or 1). */
aq_status aq_parity_control(const aq_model *m, const aq_ganalysis *a,
                            const double *ideal, int32_t *ne,
                            int32_t *seg_added);


/* Limit g's spacing to the local feature size (fills g->lim_start,
 * lim_s, lim_h, point_h) and well_spacing[m->nwells] (In/Out, may be
 * NULL) to the wells' distance to the boundary.  thin_tips: 1 lets the
 * two sides of a corner under AQ_FS_THIN_DEG limit each other beyond the
 * tip's length (tri mode), 0 never (the corner's sides are one feature).
 * AQ_ERR_NOMEM. */
aq_status aq_feature_limit(const aq_model *m, const aq_ganalysis *a, aq_bgeom *g,
                           double *well_spacing, int thin_tips);
/* 1 if piece i (pt entry i to i+1) has a limited spacing table. */
int aq_bgeom_limited(const aq_bgeom *g, int32_t i);
/* Limited spacing of piece i at arc length sl from its start. */
double aq_bgeom_limited_h(const aq_bgeom *g, int32_t i, double sl);

/* Check that no discretised edge of a curved segment crosses another
 * boundary edge.  AQ_ERR_GEOMETRY naming the curve's line. */
aq_status aq_discretise_check_crossings(const aq_model *m, const aq_boundary *b,
                                        aq_diag *d);

#endif /* AQ_BOUNDARY_INTERNAL_H */
