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

/* m with every split copy replaced by the node it copies.  The copies are
 * the last nodes (aq_river_split_nodes appends them, origin[v] <= v), so
 * the merged mesh is m's first n0 nodes with the elements renumbered. */
static aq_status merge_split_nodes(const aq_mesh2d *m, const int32_t *origin, aq_mesh2d **out,
                                   aq_diag *d) {
  int32_t n0 = 0;
  while (n0 < m->nnodes && origin[n0] == n0) n0++;
  for (int32_t v = n0; v < m->nnodes; v++)
    if (origin[v] < 0 || origin[v] >= n0)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "aquifer mesh: split copy %d of node %d is not after the originals",
                         (int)v, (int)origin[v]);
  aq_mesh2d *a = aq_mesh2d_new(m->ndomains, n0, m->nelems);
  if (!a) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (aquifer mesh)");
  a->nnodes = n0;
  a->nbnodes = m->nbnodes < n0 ? m->nbnodes : n0;
  memcpy(a->xy, m->xy, sizeof(double) * 2 * (size_t)n0);
  memcpy(a->spacing, m->spacing, sizeof(double) * (size_t)n0);
  memcpy(a->node_kind, m->node_kind, sizeof(int8_t) * (size_t)n0);
  memcpy(a->node_seg, m->node_seg, sizeof(int32_t) * (size_t)n0);
  memcpy(a->node_u, m->node_u, sizeof(double) * (size_t)n0);
  a->nelems = m->nelems;
  for (size_t k = 0; k < 4 * (size_t)m->nelems; k++)
    a->conn[k] = m->conn[k] < 0 ? m->conn[k] : origin[m->conn[k]];
  memcpy(a->elem_domain, m->elem_domain, sizeof(int32_t) * (size_t)m->nelems);
  *out = a;
  return AQ_OK;
}

aq_status aq_pipeline3d_run(const aq_pipeline2d *p, const aq_rivers *rv,
                            const aq_pipeline3d_opts *opts, aq_pipeline3d *out, aq_diag *d) {
  memset(out, 0, sizeof *out);
  int full = opts ? opts->full_check : 0;
  double t0 = now();
  aq_status s = AQ_OK;
  out->base = p->mesh;
  if (rv && rv->origin) {
    if ((s = merge_split_nodes(p->mesh, rv->origin, &out->aquifer2d, d))) return s;
    out->base = out->aquifer2d;
  }
  const aq_mesh2d *base = out->base;
  aq_stack *st = NULL;
  s = aq_stack_build(p->model, base, &st, d);
  if (s) return s;
  s = aq_extrude(base, st, &out->mesh, d);
  aq_stack_destroy(st);
  if (s) return s;
  if (full || out->mesh->ncells <= AQ_PIPELINE3D_CHECK_CELLS) {
    s = aq_mesh3d_check(out->mesh, base, d);
    if (s) return s;
    out->structure_checked = 1;
  }
  out->t_3d = now() - t0;
  /* the volume oracle runs on every 3D mesh, big or not: it is linear and
   * reads the model's surfaces, not the stack the mesh came from */
  t0 = now();
  s = aq_mesh3d_check_layers(out->mesh, base, p->model, &out->layers, d);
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
  aq_mesh2d_destroy(p->aquifer2d);
  aq_layer_volume_free(&p->layers);
  memset(p, 0, sizeof *p);
}
