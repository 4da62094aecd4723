/* aq_pipeline2d.h -- the 2D pipeline as one call: a model as read ->
 * river banks -> boundary with parity -> triangles -> (quads) -> checks.
 *
 * This is the sequence the aqmesh program runs, in the library, so that
 * tests and other programs mesh exactly as the program does:
 *   1. aq_river_apply_width (a copy when no reach has a width);
 *   2. in the model's own frame (aq_frame.h) and in a canonical domain
 *      order (aq_domain_order.h): aq_boundary_build (parity control and
 *      the feature-size limit unless switched off);
 *   3. triangles: for triangle output domain by domain on opts->threads
 *      threads, merged into one mesh numbered the same whatever the
 *      threads; for quads one aq_tri_mesh of the whole in square mode
 *      (aq_tri_domains.h);
 *   4. quads: aq_mesh2d_check of the triangles (with parity), then
 *      aq_quad_convert; then back to world coordinates and the file's
 *      domain order, and aq_mesh2d_check of the final mesh there (all-quad,
 *      or parity for triangles);
 *   5. aq_coverage_check of the final mesh against the model as read (the
 *      model with the banks when a reach has a width: its domains end at
 *      banks the source does not contain).
 * Every stage's failure stops the run with its status and diagnostic.
 * The river network (aq_river_build_net) and the 3D stages come after and
 * take the result's model, boundary and mesh.
 */
#ifndef AQ_PIPELINE2D_H
#define AQ_PIPELINE2D_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_coverage.h"
#include "aq_frame.h"
#include "aq_model.h"
#include "aq_quad.h"
#include "aq_river.h"
#include "aq_types.h"

typedef struct aq_pipeline2d_opts {
  int elements;       /* In: -1 (default) the model's `option elements`; else aq_elements */
  int parity_control; /* In: 1 (default); 0 skips it (tests)                              */
  int feature_size;   /* In: 1 (default) limits the spacing to the local feature size
                       * unless the model says `option feature-size no`; 0 never     */
  int world_frame;    /* In: 0 (default) meshes in the model's own frame (aq_frame.h);
                       * 1 in world coordinates (then the mesh depends on position:
                       * for the tests that show why the frame exists)               */
  void (*stage)(void *user, const char *name); /* In: NULL (default), or called, on
                       * the calling thread, as each stage begins: "boundary",
                       * "triangles", "quads", "check", "coverage" (for progress)   */
  void *stage_user;   /* In: passed to stage, not owned                             */
  int threads;        /* In: 1 (default) one thread; 2 or more: triangle output's
                       * domains are triangulated side by side, the quad stage's
                       * smoothing and swap sequences work on the domains side by
                       * side, and the final mesh check and the coverage check run
                       * side by side (the same results bit for bit; a failure of
                       * the mesh check is the one reported first)                  */
} aq_pipeline2d_opts;

aq_pipeline2d_opts aq_pipeline2d_opts_default(void);

/* Results, owned by the struct (aq_pipeline2d_free). */
typedef struct aq_pipeline2d {
  aq_model *model;            /* the model meshed: the source with width
                                 reaches turned into banks                 */
  aq_river_map rivers;        /* what that transformation did              */
  aq_frame frame;             /* the frame the 2D stages ran in            */
  aq_boundary *bnd;
  aq_mesh2d *mesh;            /* the final 2D mesh                         */
  int elements;               /* aq_elements that was built                */
  int32_t *tris_per_domain;   /* [ndomains] triangles of the Delaunay mesh */
  int32_t *tri_nodes_per_domain; /* [ndomains] its nodes per domain        */
  int32_t tri_nodes_total;    /* nodes of the triangle mesh                */
  int tri_threads;            /* threads that made the domains' triangles
                                 (0: one mesh of the whole, aq_tri_domains.h);
                                 what differs between runs, never the mesh */
  aq_quad_stats *qstats;      /* [ndomains], NULL for triangles            */
  aq_coverage coverage;       /* the final mesh against the model          */
  int coverage_of_source;     /* 1: against the source itself; 0: against
                                 the model with river banks               */
  double t_boundary, t_tri, t_quad, t_coverage; /* seconds per stage      */
} aq_pipeline2d;

/* Run the 2D pipeline on `source` (a model as aq_model_read returns it;
 * not modified, not kept).  opts may be NULL.  Out: *out filled; on
 * failure it holds what was made so far: free it with aq_pipeline2d_free
 * in every case. */
aq_status aq_pipeline2d_run(const aq_model *source, const aq_pipeline2d_opts *opts,
                            aq_pipeline2d *out, aq_diag *d);

/* Free everything a run made; zeroes the struct.  NULL allowed. */
void aq_pipeline2d_free(aq_pipeline2d *p);

/* Rivers, after aq_pipeline2d_run on a model with rivers: with `option
 * river-nodes split` every bank gets its own copy of each river node
 * (aq_river_split_nodes, then aq_river_check_split), then the 1D network
 * (aq_river_build_net) and the river oracle against the source model
 * (aq_river_net_check_model).  Owned by the struct (aq_rivers_free). */
typedef struct aq_rivers {
  int32_t *origin;     /* after a split: node -> the node it copies; NULL   */
  aq_river_net *net;   /* the 1D network and its overland mapping          */
  aq_river_check check;/* the oracle's figures                              */
  double t_check;      /* seconds the oracle took                           */
} aq_rivers;

/* p: the 2D results (its mesh gains the split copies).  Out: *out filled
 * (free it with aq_rivers_free in every case). */
aq_status aq_pipeline2d_rivers(const aq_model *source, aq_pipeline2d *p, aq_rivers *out,
                               aq_diag *d);
void aq_rivers_free(aq_rivers *r);

/* Distinct nodes per domain used by the elements of m.  Out: out[ndomains]. */
aq_status aq_mesh2d_nodes_per_domain(const aq_mesh2d *m, int32_t *out);

#endif /* AQ_PIPELINE2D_H */
