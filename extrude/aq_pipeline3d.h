/* aq_pipeline3d.h -- the layered 3D mesh after the 2D pipeline, with its
 * checks, as the aqmesh program builds it:
 *   0. the aquifer's 2D mesh: with `river-nodes split`, the split copies
 *      of the river nodes are merged back (the split is for the overland
 *      mesh only: groundwater flows under a river), so the 3D mesh has one
 *      node column per 2D position;
 *   1. aq_stack_build (layers, pinch-out) and aq_extrude over it;
 *   2. aq_mesh3d_check (structure) on meshes up to
 *      AQ_PIPELINE3D_CHECK_CELLS cells, on bigger ones when asked;
 *   3. aq_mesh3d_check_layers, the volume oracle against the model's
 *      surfaces, on every mesh;
 *   4. the boundary sets (aq_bsets.h) and the river and well columns;
 *   5. on request, aq_pipeline3d_check_volume: the TetGen comparison,
 *      held to its bound.
 */
#ifndef AQ_PIPELINE3D_H
#define AQ_PIPELINE3D_H

#include "aq_bsets.h"
#include "aq_extrude.h"
#include "aq_layer_volume.h"
#include "aq_pipeline2d.h"

/* The full structural check costs about as much as the extrusion (8 s on
 * 10 million cells): always up to this size, beyond it when asked. */
#define AQ_PIPELINE3D_CHECK_CELLS 2000000

typedef struct aq_pipeline3d_opts {
  int full_check; /* In: 1 runs aq_mesh3d_check on meshes of any size (0 default) */
  int threads;    /* In: threads for the extrusion (< 1: one); the mesh is the
                   * same for every count (aq_extrude_threads)                  */
} aq_pipeline3d_opts;

/* Results, owned by the struct (aq_pipeline3d_free). */
typedef struct aq_pipeline3d {
  aq_mesh3d *mesh;          /* the 3D mesh                                  */
  const aq_mesh2d *base;    /* the 2D mesh it stands on: the run's mesh, or
                               aquifer2d (not owned through this pointer)   */
  aq_mesh2d *aquifer2d;     /* owned: the run's mesh with split river nodes
                               merged; NULL when nothing was split          */
  int structure_checked;    /* aq_mesh3d_check ran                          */
  aq_layer_volume layers;   /* the volume oracle's figures                  */
  aq_bsets bsets;           /* top, bottom and lateral boundary sets        */
  int32_t *reach_id;        /* [mesh->nnodes] the river reach (index into
                               the rivers' network) at the node's column, the
                               lowest at a junction; -1 elsewhere; NULL when
                               the model has no rivers                      */
  int32_t *well_id;         /* [mesh->nnodes] the well (model order) whose
                               column the node is in, -1 elsewhere; NULL when
                               the model has no wells                       */
  double t_3d, t_layer_check, t_bsets; /* seconds: stack, extrusion and structure
                               check; oracle; boundary sets and columns */
} aq_pipeline3d;

/* Build and check the 3D mesh of p (a successful aq_pipeline2d_run of a
 * model with layers).  rv: the rivers of p (aq_pipeline2d_rivers), or
 * NULL when the model has none.  opts may be NULL.  Out: *out (free with
 * aq_pipeline3d_free in every case).  Top-surface node of 2D node i of
 * p->mesh: aq_pipeline3d_top_node. */
aq_status aq_pipeline3d_run(const aq_pipeline2d *p, const aq_rivers *rv,
                            const aq_pipeline3d_opts *opts, aq_pipeline3d *out, aq_diag *d);

/* The node of the 3D mesh's top surface above node i of the run's 2D mesh
 * (with split rivers: above the node i copies).  Top-level 3D nodes are
 * numbered as the aquifer's 2D nodes (aq_extrude.h). */
static inline int32_t aq_pipeline3d_top_node(const aq_rivers *rv, int32_t i) {
  return rv && rv->origin ? rv->origin[i] : i;
}

/* The TetGen volume comparison of p3's mesh, per material and in total,
 * held to *bound (1e-9 with planar surfaces, 1e-6 with rasters: twisted
 * faces are described slightly differently by the two).  Out: *vc (caller
 * frees, aq_volume_check_destroy; filled also when the bound fails).
 * AQ_ERR_VOLUME naming the material, or TetGen's status. */
aq_status aq_pipeline3d_check_volume(const aq_pipeline3d *p3, const aq_model *md,
                                     aq_volume_check **vc, double *bound, aq_diag *d);

void aq_pipeline3d_free(aq_pipeline3d *p);

#endif /* AQ_PIPELINE3D_H */
