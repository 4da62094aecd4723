/* aq_run.c -- the aqmesh pipeline: model -> boundary -> triangles ->
 * quads -> (layers -> 3D) -> files.  Every stage runs before any file is
 * written, so a failing run leaves the output folder as it was. */
#include "aq_run.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "aq_svg.h"
#include "aq_tri.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void aq_run_progress(const aq_run *r, const char *fmt, ...) {
  if (r->opt.quiet) return;
  va_list ap;
  va_start(ap, fmt);
  fputs("aqmesh: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

aq_status aq_file_begin(const char *path, char **tmp, void **fp, aq_diag *d) {
  size_t n = strlen(path) + 32;
  char *t = malloc(n);
  if (!t) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory");
  snprintf(t, n, "%s.tmp-%ld", path, (long)getpid());
  FILE *f = fopen(t, "wb");
  if (!f) {
    aq_status s = aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot write: %s", strerror(errno));
    free(t);
    return s;
  }
  *tmp = t;
  *fp = f;
  return AQ_OK;
}

aq_status aq_file_commit(const char *path, char *tmp, void *fp, aq_diag *d) {
  FILE *f = fp;
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  aq_status s = AQ_OK;
  if (bad || rename(tmp, path) != 0) {
    s = aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot write: %s", strerror(errno));
    remove(tmp);
  }
  free(tmp);
  return s;
}

/* Count, per domain, the distinct nodes its elements use. */
static void nodes_per_domain(const aq_mesh2d *m, int32_t *out) {
  int32_t *mark = malloc((size_t)m->nnodes * sizeof *mark);
  for (int32_t dom = 0; dom < m->ndomains; dom++) out[dom] = 0;
  if (!mark) return;
  for (int32_t i = 0; i < m->nnodes; i++) mark[i] = -1;
  /* elements of one domain are not contiguous: mark by (domain) per pass */
  for (int32_t dom = 0; dom < m->ndomains; dom++) {
    for (int32_t e = 0; e < m->nelems; e++) {
      if (m->elem_domain[e] != dom) continue;
      for (int k = 0; k < 4; k++) {
        int32_t v = m->conn[4 * e + k];
        if (v >= 0 && mark[v] != dom) { mark[v] = dom; out[dom]++; }
      }
    }
  }
  free(mark);
}

/* Create dir and any missing parents (like mkdir -p). */
static aq_status make_dir(const char *dir, aq_diag *d) {
  size_t n = strlen(dir);
  char *p = malloc(n + 1);
  if (!p) return aq_diag_set(d, AQ_ERR_NOMEM, dir, 0, "out of memory");
  memcpy(p, dir, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (p[i] != '/' && p[i] != '\0') continue;
    char c = p[i];
    p[i] = '\0';
    if (mkdir(p, 0777) != 0 && errno != EEXIST) {
      aq_status s = aq_diag_set(d, AQ_ERR_IO, p, 0, "cannot create output folder: %s", strerror(errno));
      free(p);
      return s;
    }
    p[i] = c;
  }
  free(p);
  struct stat st;
  if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) return AQ_OK;
  return aq_diag_set(d, AQ_ERR_IO, dir, 0, "output path exists and is not a folder");
}

static char *join(const char *dir, const char *name) {
  size_t n = strlen(dir) + strlen(name) + 2;
  char *p = malloc(n);
  if (p) snprintf(p, n, "%s/%s", dir, name);
  return p;
}

static aq_status write_outputs(aq_run *r, aq_diag *d) {
  double t0 = now();
  aq_status s = make_dir(r->opt.outdir, d);
  if (s) return s;
  char *p2d = join(r->opt.outdir, "mesh2d.vtu");
  char *psvg = join(r->opt.outdir, "mesh2d.svg");
  char *prep = join(r->opt.outdir, "report.json");
  if (!p2d || !psvg || !prep) { s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory"); goto done; }
  s = aq_mesh2d_write_vtu(p2d, r->mesh, r->model->domain_material, AQ_VTK_LZ4, d);
  if (s) goto done;
  aq_run_progress(r, "wrote %s", p2d);
  s = aq_svg_write(psvg, r->mesh, r->bnd, d);
  if (s) goto done;
  aq_run_progress(r, "wrote %s", psvg);
  if (r->river_net) {
    char *priv = join(r->opt.outdir, "rivers.json");
    if (!priv) { s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory"); goto done; }
    s = aq_river_write_json(priv, r->river_net, d);
    if (!s) aq_run_progress(r, "wrote %s", priv);
    free(priv);
    if (s) goto done;
  }
  if (r->mesh3d) {
    char *p3d = join(r->opt.outdir, "mesh3d.vtu");
    if (!p3d) { s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory"); goto done; }
    s = aq_mesh3d_write_vtu(p3d, r->mesh3d, r->opt.compress, d);
    if (!s) aq_run_progress(r, "wrote %s", p3d);
    free(p3d);
    if (s) goto done;
  }
  r->t_write = now() - t0;
  s = aq_report_write(r, prep, d);
  if (s) goto done;
  aq_run_progress(r, "wrote %s", prep);
done:
  free(p2d);
  free(psvg);
  free(prep);
  return s;
}

/* River nodes (split when asked) and the 1D network with its mapping. */
static aq_status run_rivers(aq_run *r, aq_diag *d) {
  aq_status s;
  if (r->model->river_nodes == AQ_RIVER_SPLIT) {
    s = aq_river_split_nodes(r->mesh, r->bnd, r->model, &r->river_origin, d);
    if (s) return s;
    s = aq_river_check_split(r->mesh, r->bnd, r->model, r->river_origin, d);
    if (s) return s;
  }
  s = aq_river_build_net(r->model, &r->rivers, r->bnd, r->mesh, r->river_origin, &r->river_net, d);
  if (s) return s;
  int32_t nj = 0;
  for (int32_t i = 0; i < r->river_net->nnodes; i++) nj += r->river_net->junction[i];
  aq_run_progress(r, "rivers: %d reaches, %d river nodes (%d at junctions), %d overland links, nodes %s",
                  (int)r->river_net->nreaches, (int)r->river_net->nnodes, (int)nj,
                  (int)r->river_net->ov_start[r->river_net->nnodes],
                  r->river_net->split ? "split" : "shared");
  return AQ_OK;
}

/* Layers -> 3D mesh -> (optional) TetGen volume check. */
static aq_status run_3d(aq_run *r, aq_diag *d) {
  double t0 = now();
  aq_stack *st = NULL;
  aq_status s = aq_stack_build(r->model, r->mesh, &st, d);
  if (s) return s;
  s = aq_extrude(r->mesh, st, &r->mesh3d, d);
  aq_stack_destroy(st);
  if (s) return s;
  /* The full 3D validator costs about as much as the extrusion itself
   * (8 s on 10 million cells): run it on ordinary meshes, and on big ones
   * only when asked (--check). */
  if (r->opt.full_check || r->mesh3d->ncells <= AQ_RUN_CHECK3D_CELLS) {
    s = aq_mesh3d_check(r->mesh3d, r->mesh, d);
    if (s) return s;
  }
  r->t_3d = now() - t0;
  aq_run_progress(r, "3D: %d cells (%d hexahedra, %d wedges, %d pyramids, %d tetrahedra), %d nodes (%.3f s)",
                  (int)r->mesh3d->ncells, (int)aq_mesh3d_count_type(r->mesh3d, AQ_VTK_HEXAHEDRON),
                  (int)aq_mesh3d_count_type(r->mesh3d, AQ_VTK_WEDGE),
                  (int)aq_mesh3d_count_type(r->mesh3d, AQ_VTK_PYRAMID),
                  (int)aq_mesh3d_count_type(r->mesh3d, AQ_VTK_TETRA), (int)r->mesh3d->nnodes, r->t_3d);
  if (!r->opt.check_volume) return AQ_OK;
  t0 = now();
  aq_run_progress(r, "volume check: tetrahedralising each material region with TetGen ...");
  s = aq_volume_check_run(r->mesh3d, &r->volume, d);
  if (s) return s;
  r->t_volume = now() - t0;
  /* Planar surfaces give planar faces, so both volumes agree to round-off;
   * raster surfaces give twisted quadrilateral faces that the two surface
   * descriptions treat slightly differently. */
  r->volume_bound = aq_layers_any_raster(r->model) ? 1e-6 : 1e-9;
  aq_run_progress(r, "volume: mesh %.9g, TetGen %.9g, relative difference %.2e (bound %.0e) (%.3f s)",
                  r->volume->total_mesh, r->volume->total_tetgen, r->volume->total_rel_error,
                  r->volume_bound, r->t_volume);
  for (int32_t i = 0; i < r->volume->nmaterials; i++)
    if (!(r->volume->rel_error[i] <= r->volume_bound))
      return aq_diag_set(d, AQ_ERR_VOLUME, r->source->path, 0,
                         "volume check failed for material %d: mesh %.12g, TetGen %.12g, "
                         "relative difference %.3e above %.0e",
                         (int)r->volume->material[i], r->volume->mesh_volume[i],
                         r->volume->tetgen_volume[i], r->volume->rel_error[i], r->volume_bound);
  if (!(r->volume->total_rel_error <= r->volume_bound))
    return aq_diag_set(d, AQ_ERR_VOLUME, r->source->path, 0,
                       "volume check failed: relative difference %.3e above %.0e",
                       r->volume->total_rel_error, r->volume_bound);
  return AQ_OK;
}

aq_status aq_run_all(aq_run *r, aq_diag *d) {
  aq_status s;
  double t0 = now();
  s = aq_model_read(r->opt.model_path, &r->source, d);
  if (s) return s;
  s = aq_river_apply_width(r->source, &r->model, &r->rivers, d);
  if (s) return s;
  aq_model *m = r->model;
  aq_run_progress(r, "model %s: %d points, %d domains, %d loops, %d layers", m->path,
                  (int)m->npoints, (int)m->ndomains, (int)m->nloops, (int)m->nlayers);
  /* The 2D stages see the model in its own frame, so that the mesh does
   * not depend on where the model sits or on its unit of length. */
  s = aq_frame_begin(m, !r->opt.world_frame, &r->frame, d);
  if (s) return s;
  const aq_model *fm = &r->frame.view;
  int elements = r->opt.elements >= 0 ? r->opt.elements : (int)m->elements;

  aq_boundary_opts bo = aq_boundary_opts_default();
  bo.parity_control = r->opt.parity_control;
  s = aq_boundary_build(fm, &bo, &r->bnd, d);
  if (s) return s;
  aq_frame_tag(&r->frame, r->bnd);
  r->t_boundary = now() - t0;
  int32_t parity_pts = 0;
  for (int32_t l = 0; l < r->bnd->nsegs; l++) parity_pts += r->bnd->seg_parity_points[l];
  aq_run_progress(r, "boundary: %d nodes, %d edges, %d points added for parity (%.3f s)",
                  (int)r->bnd->nnodes, (int)r->bnd->nedges, (int)parity_pts, r->t_boundary);

  t0 = now();
  aq_tri_opts to = aq_tri_opts_default();
  if (m->smoothing >= 0) to.smoothing_passes = m->smoothing;
  /* quad output: rows of right-angled triangles, which pair into squares */
  int want = r->opt.elements >= 0 ? r->opt.elements : (int)m->elements;
  to.square_points = want == AQ_ELEM_QUAD;
  s = aq_tri_mesh(r->bnd, &to, &r->mesh, d);
  if (s) return s;
  r->t_tri = now() - t0;
  s = aq_mesh2d_check(r->mesh, r->bnd, r->opt.parity_control ? AQ_CHECK_PARITY : 0, d);
  if (s) return s;
  int32_t nd = m->ndomains;
  r->tris_per_domain = calloc((size_t)nd, sizeof(int32_t));
  r->tri_nodes_per_domain = calloc((size_t)nd, sizeof(int32_t));
  if (!r->tris_per_domain || !r->tri_nodes_per_domain)
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory");
  for (int32_t dom = 0; dom < nd; dom++)
    r->tris_per_domain[dom] = aq_mesh2d_count_tris(r->mesh, dom);
  nodes_per_domain(r->mesh, r->tri_nodes_per_domain);
  r->tri_nodes_total = r->mesh->nnodes;
  aq_run_progress(r, "triangles: %d triangles, %d nodes (%.3f s)", (int)r->mesh->nelems,
                  (int)r->mesh->nnodes, r->t_tri);

  if (elements == AQ_ELEM_QUAD) {
    t0 = now();
    r->qstats = calloc((size_t)nd, sizeof *r->qstats);
    if (!r->qstats) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory");
    aq_quad_opts qo = aq_quad_opts_default();
    if (m->smoothing >= 0) qo.smoothing_passes = m->smoothing;
    s = aq_quad_convert(r->mesh, r->bnd, &qo, r->qstats, d);
    if (s) return s;
    r->t_quad = now() - t0;
    s = aq_mesh2d_check(r->mesh, r->bnd, AQ_CHECK_ALLQUAD, d);
    if (s) return s;
    aq_quad_stats all;
    aq_quad_quality(r->mesh, -1, &all);
    aq_run_progress(r, "quads: %d quads, %d nodes, 0 triangles left, scaled Jacobian min %.3f mean %.3f (%.3f s)",
                    (int)r->mesh->nelems, (int)r->mesh->nnodes, all.sj_min, all.sj_mean, r->t_quad);
  }
  /* back to world coordinates, and the whole check again there */
  aq_frame_restore(&r->frame, m, r->bnd, r->mesh);
  int flags = elements == AQ_ELEM_QUAD ? AQ_CHECK_ALLQUAD : (r->opt.parity_control ? AQ_CHECK_PARITY : 0);
  s = aq_mesh2d_check(r->mesh, r->bnd, flags, d);
  if (s) return s;
  if (r->source->nrivers > 0) {
    s = run_rivers(r, d);
    if (s) return s;
  }
  if (m->nlayers > 0) {
    s = run_3d(r, d);
    if (s) return s;
  }
  return write_outputs(r, d);
}

void aq_run_free(aq_run *r) {
  aq_mesh2d_destroy(r->mesh);
  aq_boundary_destroy(r->bnd);
  aq_frame_free(&r->frame);
  aq_model_destroy(r->model);
  aq_model_destroy(r->source);
  aq_river_map_free(&r->rivers);
  free(r->river_origin);
  aq_river_net_destroy(r->river_net);
  free(r->tris_per_domain);
  free(r->tri_nodes_per_domain);
  free(r->qstats);
  aq_mesh3d_destroy(r->mesh3d);
  aq_volume_check_destroy(r->volume);
  memset(r, 0, sizeof *r);
}
