/* aq_pipeline3d.c -- the 3D stages as the program runs them (see
 * aq_pipeline3d.h). */
#include "aq_pipeline3d.h"

#include <stdlib.h>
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

/* Point data of the 3D nodes: the value of their 2D base node. */
static void columns_from_2d(const aq_mesh3d *m, const int32_t *v2d, int32_t *out) {
  for (int32_t i = 0; i < m->nnodes; i++) out[i] = v2d[m->node2d[i]];
}

/* reach_id of the 3D nodes: per base node the lowest reach through it. */
static aq_status mark_reaches(const aq_mesh3d *m, const aq_mesh2d *base, const aq_rivers *rv,
                              int32_t **out, aq_diag *d) {
  int32_t *r2 = malloc(sizeof(int32_t) * ((size_t)base->nnodes + 1));
  *out = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  if (!r2 || !*out) {
    free(r2);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (river columns)");
  }
  for (int32_t i = 0; i < base->nnodes; i++) r2[i] = -1;
  const aq_river_net *n = rv->net;
  for (int32_t r = n->nreaches - 1; r >= 0; r--)
    for (int32_t k = n->node_start[r]; k < n->node_start[r + 1]; k++)
      for (int32_t t = n->ov_start[k]; t < n->ov_start[k + 1]; t++)
        r2[aq_pipeline3d_top_node(rv, n->ov_node[t])] = r;
  columns_from_2d(m, r2, *out);
  free(r2);
  return AQ_OK;
}

/* The base node of every well (aq_mesh2d_nodes_at: wells are mesh nodes
 * at exactly the model point's position, which the coverage oracle holds
 * the 2D mesh to).  Out: node[nwells].  AQ_ERR_NOMEM, or AQ_ERR_INTERNAL
 * naming the first well that is no node. */
static aq_status well_nodes(const aq_mesh2d *base, const aq_model *md, int32_t *node, aq_diag *d) {
  double *xy = malloc(sizeof(double) * 2 * ((size_t)md->nwells + 1));
  aq_status s = xy ? AQ_OK : AQ_ERR_NOMEM;
  for (int32_t w = 0; w < md->nwells && !s; w++) {
    xy[2 * (size_t)w] = md->point_xy[2 * (size_t)md->well_pt[w]];
    xy[2 * (size_t)w + 1] = md->point_xy[2 * (size_t)md->well_pt[w] + 1];
  }
  if (!s) s = aq_mesh2d_nodes_at(base, xy, md->nwells, node);
  free(xy);
  if (s) return aq_diag_set(d, s, NULL, 0, "out of memory (well nodes)");
  for (int32_t w = 0; w < md->nwells; w++)
    if (node[w] < 0)
      return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->well_line[w],
                         "the well at point %d is not a node of the mesh",
                         (int)md->point_id[md->well_pt[w]]);
  return AQ_OK;
}

/* well_id of the 3D nodes: the well whose base node the column stands on. */
static aq_status mark_wells(const aq_mesh3d *m, const aq_mesh2d *base, const aq_model *md,
                            int32_t **out, aq_diag *d) {
  int32_t *w2 = malloc(sizeof(int32_t) * ((size_t)base->nnodes + 1));
  int32_t *node = malloc(sizeof(int32_t) * ((size_t)md->nwells + 1));
  *out = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  aq_status s = AQ_OK;
  if (!w2 || !node || !*out) s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (well columns)");
  if (!s) s = well_nodes(base, md, node, d);
  if (!s) {
    for (int32_t i = 0; i < base->nnodes; i++) w2[i] = -1;
    for (int32_t w = 0; w < md->nwells; w++) w2[node[w]] = w;
    columns_from_2d(m, w2, *out);
  }
  free(w2);
  free(node);
  return s;
}

aq_status aq_pipeline3d_run(const aq_pipeline2d *p, const aq_rivers *rv,
                            const aq_pipeline3d_opts *opts, aq_pipeline3d *out, aq_diag *d) {
  memset(out, 0, sizeof *out);
  int full = opts ? opts->full_check : 0, nthreads = opts ? opts->threads : 1;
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
  s = aq_extrude_threads(base, st, nthreads, &out->mesh, d);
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
  if (s) return s;
  t0 = now();
  s = aq_bsets_build(out->mesh, base, &out->bsets, d);
  if (!s && rv && rv->net) s = mark_reaches(out->mesh, base, rv, &out->reach_id, d);
  if (!s && p->model->nwells > 0) s = mark_wells(out->mesh, base, p->model, &out->well_id, d);
  out->t_bsets = now() - t0;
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
  aq_bsets_free(&p->bsets);
  free(p->reach_id);
  free(p->well_id);
  aq_layer_volume_free(&p->layers);
  memset(p, 0, sizeof *p);
}
