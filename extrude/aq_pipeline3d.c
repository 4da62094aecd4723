/* aq_pipeline3d.c -- the 3D stages as the program runs them (see
 * aq_pipeline3d.h). */
#include "aq_pipeline3d.h"

#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

aq_status aq_pipeline3d_run(const aq_pipeline2d *p, const aq_pipeline3d_opts *opts,
                            aq_pipeline3d *out, aq_diag *d) {
  memset(out, 0, sizeof *out);
  int full = opts ? opts->full_check : 0;
  double t0 = now();
  aq_stack *st = NULL;
  aq_status s = aq_stack_build(p->model, p->mesh, &st, d);
  if (s) return s;
  s = aq_extrude(p->mesh, st, &out->mesh, d);
  aq_stack_destroy(st);
  if (s) return s;
  if (full || out->mesh->ncells <= AQ_PIPELINE3D_CHECK_CELLS) {
    s = aq_mesh3d_check(out->mesh, p->mesh, d);
    if (s) return s;
    out->structure_checked = 1;
  }
  out->t_3d = now() - t0;
  /* the volume oracle runs on every 3D mesh, big or not: it is linear and
   * reads the model's surfaces, not the stack the mesh came from */
  t0 = now();
  s = aq_mesh3d_check_layers(out->mesh, p->mesh, p->model, &out->layers, d);
  out->t_layer_check = now() - t0;
  return s;
}

aq_status aq_pipeline3d_check_volume(const aq_pipeline3d *p3, const aq_model *md,
                                     aq_volume_check **vc, double *bound, aq_diag *d) {
  aq_status s = aq_volume_check_run(p3->mesh, vc, d);
  if (s) return s;
  const aq_volume_check *v = *vc;
  *bound = aq_layers_any_raster(md) ? 1e-6 : 1e-9;
  for (int32_t i = 0; i < v->nmaterials; i++)
    if (!(v->rel_error[i] <= *bound))
      return aq_diag_set(d, AQ_ERR_VOLUME, md->path, 0,
                         "volume check failed for material %d: mesh %.12g, TetGen %.12g, "
                         "relative difference %.3e above %.0e",
                         (int)v->material[i], v->mesh_volume[i], v->tetgen_volume[i],
                         v->rel_error[i], *bound);
  if (!(v->total_rel_error <= *bound))
    return aq_diag_set(d, AQ_ERR_VOLUME, md->path, 0,
                       "volume check failed: relative difference %.3e above %.0e",
                       v->total_rel_error, *bound);
  return AQ_OK;
}

void aq_pipeline3d_free(aq_pipeline3d *p) {
  if (!p) return;
  aq_mesh3d_destroy(p->mesh);
  aq_layer_volume_free(&p->layers);
  memset(p, 0, sizeof *p);
}
