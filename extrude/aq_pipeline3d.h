/* aq_pipeline3d.h -- the layered 3D mesh after the 2D pipeline, with its
 * checks, as the aqmesh program builds it:
 *   1. aq_stack_build (layers, pinch-out) and aq_extrude;
 *   2. aq_mesh3d_check (structure) on meshes up to
 *      AQ_PIPELINE3D_CHECK_CELLS cells, on bigger ones when asked;
 *   3. aq_mesh3d_check_layers, the volume oracle against the model's
 *      surfaces, on every mesh;
 *   4. on request, aq_pipeline3d_check_volume: the TetGen comparison,
 *      held to its bound.
 */
#ifndef AQ_PIPELINE3D_H
#define AQ_PIPELINE3D_H

#include "aq_extrude.h"
#include "aq_layer_volume.h"
#include "aq_pipeline2d.h"

/* The full structural check costs about as much as the extrusion (8 s on
 * 10 million cells): always up to this size, beyond it when asked. */
#define AQ_PIPELINE3D_CHECK_CELLS 2000000

typedef struct aq_pipeline3d_opts {
  int full_check; /* In: 1 runs aq_mesh3d_check on meshes of any size (0 default) */
} aq_pipeline3d_opts;

/* Results, owned by the struct (aq_pipeline3d_free). */
typedef struct aq_pipeline3d {
  aq_mesh3d *mesh;          /* the 3D mesh                                  */
  int structure_checked;    /* aq_mesh3d_check ran                          */
  aq_layer_volume layers;   /* the volume oracle's figures                  */
  double t_3d, t_layer_check; /* seconds: stack, extrusion and structure check; oracle */
} aq_pipeline3d;

/* Build and check the 3D mesh of p (a successful aq_pipeline2d_run of a
 * model with layers).  opts may be NULL.  Out: *out (free with
 * aq_pipeline3d_free in every case). */
aq_status aq_pipeline3d_run(const aq_pipeline2d *p, const aq_pipeline3d_opts *opts,
                            aq_pipeline3d *out, aq_diag *d);

/* The TetGen volume comparison of p3's mesh, per material and in total,
 * held to *bound (1e-9 with planar surfaces, 1e-6 with rasters: twisted
 * faces are described slightly differently by the two).  Out: *vc (caller
 * frees, aq_volume_check_destroy; filled also when the bound fails).
 * AQ_ERR_VOLUME naming the material, or TetGen's status. */
aq_status aq_pipeline3d_check_volume(const aq_pipeline3d *p3, const aq_model *md,
                                     aq_volume_check **vc, double *bound, aq_diag *d);

void aq_pipeline3d_free(aq_pipeline3d *p);

#endif /* AQ_PIPELINE3D_H */
