/* aq_boundary.h -- geometry analysis, boundary discretisation and parity
 * control (first stage of the 2D generator).
 *
 * From a valid aq_model this module
 *   1. finds the unique geometric edges, interface (overlapped) edges,
 *      characteristic points (shared by >= 3 edges) and segments (a
 *      straight edge; or a run of curved edges of one curve, split at
 *      characteristic points), and classifies every loop as special or
 *      common case 1/2/3;
 *   2. places boundary nodes on every segment to the spacing field (curved
 *      segments on the interpolating cubic B-spline); an interface segment
 *      is discretised once and shared by both domains;
 *   3. applies parity control so that every domain has an even number of
 *      boundary edges (see aq_boundary.c for the rule and why it always
 *      succeeds).
 *
 * Everything in aq_boundary is owned by it (aq_boundary_destroy).
 */
#ifndef AQ_BOUNDARY_H
#define AQ_BOUNDARY_H

#include <stdint.h>

#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

typedef enum aq_loop_kind {
  AQ_LOOP_SPECIAL = 0, /* all edges overlapped, >= 1 characteristic point */
  AQ_LOOP_COMMON1 = 1, /* no overlapped edge (outer boundary)             */
  AQ_LOOP_COMMON2 = 2, /* all edges overlapped, no characteristic point   */
  AQ_LOOP_COMMON3 = 3  /* both overlapped and non-overlapped edges        */
} aq_loop_kind;

const char *aq_loop_kind_name(aq_loop_kind k); /* "special", "common1", ... */

typedef struct aq_boundary_opts {
  int parity_control;  /* In: 1 (default) makes every domain even; 0 skips it (tests) */
  int feature_size;    /* In: 1 (default) limits the spacing to the local feature
                          size (aq_feature.c); 0 keeps the model's spacing */
  int thin_tips;       /* In: 1 lets the sides of a thin corner (under 20
                          degrees) limit each other's spacing beyond the
                          tip (triangle meshes: 20 degrees along thin
                          wedges); 0 (default) never: the quad stage is
                          tuned on that boundary.  Needs feature_size. */
} aq_boundary_opts;

/* Default options (parity control and the feature-size limit on, thin tips off). */
aq_boundary_opts aq_boundary_opts_default(void);

typedef struct aq_boundary {
  int32_t ndomains;
  double spacing_grade; /* growth of the spacing per unit length it was graded
                           to (feature-size limit), which the interior keeps
                           too; 0: not graded                             */

  /* --- nodes ------------------------------------------------------------ */
  int32_t nnodes;
  double *xy;           /* [2*nnodes]                                      */
  double *spacing;      /* [nnodes] required spacing at the node          */
  double *spacing_model;/* [nnodes] the model's spacing there, before the
                           feature-size limit (what the interior is
                           interpolated from); NULL: the limit is off     */
  int8_t *kind;         /* [nnodes] AQ_NODE_FIXED, AQ_NODE_LINE, AQ_NODE_CURVE */
  int32_t *seg;         /* [nnodes] segment of a LINE/CURVE node, else -1 */
  double *u;            /* [nnodes] parameter on that segment (see aq_boundary_eval) */
  int32_t *model_point; /* [nnodes] model point index, or -1              */

  /* --- edges: each geometric boundary edge once ------------------------- */
  int32_t nedges;
  int32_t *edge;        /* [2*nedges] nodes a, b                          */
  int32_t *edge_left;   /* [nedges] domain to the left of a->b (>= 0)     */
  int32_t *edge_right;  /* [nedges] domain to the right, -1: outer edge   */
  int32_t *edge_seg;    /* [nedges] segment the edge lies on              */

  /* --- segments ---------------------------------------------------------- */
  int32_t nsegs;
  int8_t *seg_curved;   /* [nsegs] 0 straight, 1 on a B-spline            */
  int32_t *seg_curve;   /* [nsegs] curve index (model), -1 if straight    */
  int32_t *seg_p0, *seg_p1; /* [nsegs] model points at the two ends       */
  int32_t *seg_left, *seg_right; /* [nsegs] domains, as for edges          */
  int32_t *seg_node_start; /* [nsegs+1] into seg_nodes                    */
  int32_t *seg_nodes;   /* nodes in order from seg_p0's node to seg_p1's  */
  int32_t *seg_parity_points; /* [nsegs] nodes added by parity control    */
  void *geom;           /* private: segment geometry for aq_boundary_eval  */

  /* --- loops (same order as the model's) ---------------------------------- */
  int32_t nloops;
  int32_t *domain_loop_start; /* [ndomains+1]                              */
  int32_t *loop_start;  /* [nloops+1] into loop_nodes                      */
  int32_t *loop_nodes;  /* boundary nodes, domain on the left              */
  int8_t *loop_kind;    /* [nloops] aq_loop_kind                           */
  int32_t *loop_parity_points; /* [nloops] points parity control inserted on this loop */

  /* --- characteristic points -------------------------------------------- */
  int32_t nchar;
  int32_t *char_points; /* model point indices                             */

  /* --- wells (interior nodes that must exist) ---------------------------- */
  int32_t nwells;
  double *well_xy;      /* [2*nwells]                                      */
  double *well_spacing; /* [nwells] (limited to the distance to the boundary) */
  double *well_spacing_model; /* [nwells] the model's; NULL: limit off     */
  int32_t *well_domain; /* [nwells]                                        */
  /* --- frame (src2d/pipeline/aq_frame.h): world = origin + scale * xy ------------ */
  double frame_origin[2]; /* (0, 0) and                                    */
  double frame_scale;     /* 1 when built from world coordinates; only for
                             messages that name a position                 */
} aq_boundary;

/* Build the discretised, parity-controlled boundary of a valid model.
 * opts may be NULL (defaults).  Out: *out owned by the caller.  On error
 * (AQ_ERR_GEOMETRY: for example a curved edge that crosses another edge
 * once discretised) d names the model file and line. */
aq_status aq_boundary_build(const aq_model *m, const aq_boundary_opts *opts,
                            aq_boundary **out, aq_diag *d);

void aq_boundary_destroy(aq_boundary *b);

/* Position on segment `seg` at parameter u (the parameter range of a
 * segment runs from the u of its first node to the u of its last). */
void aq_boundary_eval(const aq_boundary *b, int32_t seg, double u, double xy[2]);

/* Parameter of segment `seg` at its end point: end 0 (seg_p0's node) or
 * 1 (seg_p1's); 0 and 1 on a straight segment, the spline's parameter at
 * the model point on a curved one. */
double aq_boundary_seg_end_u(const aq_boundary *b, int32_t seg, int end);

/* Required spacing on segment `seg` at parameter u (interpolated along
 * the segment between its end points' spacings, then limited to the
 * local feature size unless that was switched off). */
double aq_boundary_spacing_at(const aq_boundary *b, int32_t seg, double u);

/* Number of boundary edges of domain dom (all its loops). */
int32_t aq_boundary_domain_edges(const aq_boundary *b, int32_t dom);

/* Spacing ratio statistics over all boundary edges: length / required
 * spacing at the edge's midpoint. */
typedef struct aq_spacing_stats {
  double mean, min, max;
  int32_t nedges;
} aq_spacing_stats;
aq_spacing_stats aq_boundary_spacing_stats(const aq_boundary *b);

/* Validate: CSR bounds, every loop closed and consistent with the edge
 * list, each interface edge used by exactly its two domains in opposite
 * directions, nodes of fixed kind at model points, and (if parity control
 * was on) every domain with an even edge count. */
aq_status aq_boundary_check(const aq_boundary *b, int require_parity, aq_diag *d);

#endif /* AQ_BOUNDARY_H */
