/* aq_run.c -- the aqmesh pipeline: model -> boundary -> triangles ->
 * quads -> (layers -> 3D) -> files.  Every stage runs before any file is
 * written, and the files go into a staging folder that replaces the output
 * folder whole (aq_outdir.h), so a failing run leaves it as it was. */
#include "aq_run.h"

#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "aq_crs.h"
#include "aq_msh.h"
#include "aq_outdir.h"
#include "aq_render.h"
#include "aq_river_json.h"
#include "aq_svg.h"
#include "aq_tri.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void print_line(aq_ticker *t, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  aq_ticker_vprint(t, fmt, ap);
  va_end(ap);
}

void aq_run_progress(const aq_run *r, const char *fmt, ...) {
  if (r->opt.quiet) return;
  va_list ap;
  va_start(ap, fmt);
  aq_ticker_vprint(r->ticker, fmt, ap);
  va_end(ap);
}

void aq_run_warn(const aq_run *r, const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  print_line(r->ticker, "warning: %s", buf);
}

/* *out = "dir/name" (caller frees).  AQ_ERR_NOMEM. */
static aq_status join(const char *dir, const char *name, char **out, aq_diag *d) {
  size_t n = strlen(dir) + strlen(name) + 2;
  *out = malloc(n);
  if (!*out) return aq_diag_set(d, AQ_ERR_NOMEM, dir, 0, "out of memory");
  snprintf(*out, n, "%s/%s", dir, name);
  return AQ_OK;
}

/* The boundary sets beside mesh3d.vtu, one OpenGeoSys boundary mesh each. */
/* The model's crs as DIR/name (ESRI WKT: GIS programs look for a
 * NAME.prj beside NAME.*). */
static aq_status write_prj_file(aq_run *r, const char *dir, const char *name, aq_diag *d) {
  char *path = NULL;
  aq_status s = join(dir, name, &path, d);
  if (!s) s = aq_crs_write_prj(path, r->res.source->crs, d);
  free(path);
  return s;
}

/* mesh2d.prj and, with layers, mesh3d.prj beside the .vtu files. */
static aq_status write_prj(aq_run *r, const char *dir, aq_diag *d) {
  const char *names[2] = {"mesh2d.prj", "mesh3d.prj"};
  aq_status s = AQ_OK;
  for (int i = 0; i < (r->res.p3d.mesh ? 2 : 1) && !s; i++) {
    s = write_prj_file(r, dir, names[i], d);
    if (!s) aq_run_progress(r, "wrote %s/%s", r->opt.outdir, names[i]);
  }
  return s;
}

static aq_status write_bsets(aq_run *r, const char *dir, aq_diag *d) {
  const aq_bsets *b = &r->res.p3d.bsets;
  aq_status s = AQ_OK;
  for (int32_t i = 0; i < b->nsets && !s; i++) {
    char *name = aq_bset_file_name(&b->set[i], r->res.p2d.model->domain_name), *path = NULL;
    s = name ? join(dir, name, &path, d)
             : aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory");
    if (!s) s = aq_bset_write_vtu_crs(path, r->res.p3d.mesh, &b->set[i], r->crs_wkt, r->opt.compress, d);
    free(name);
    free(path);
  }
  if (!s) aq_run_progress(r, "wrote %d boundary meshes (mesh3d_top.vtu, mesh3d_bottom.vtu, "
                          "mesh3d_lateral_*.vtu): %lld faces", (int)b->nsets, (long long)b->nfaces);
  return s;
}

/* --msh: mesh2d.msh and, with layers, mesh3d.msh (io/aq_msh.h). */
static aq_status write_msh(aq_run *r, const char *dir, aq_diag *d) {
  const aq_results *res = &r->res;
  char *path = NULL;
  int binary = r->opt.msh == 1;
  aq_status s = join(dir, "mesh2d.msh", &path, d);
  if (!s) s = aq_msh_write2d(path, res->p2d.mesh, res->rivers.net, res->p2d.model, binary, d);
  if (!s) aq_run_progress(r, "wrote %s/mesh2d.msh", r->opt.outdir);
  free(path);
  path = NULL;
  if (s || !res->p3d.mesh) return s;
  s = join(dir, "mesh3d.msh", &path, d);
  if (!s) s = aq_msh_write3d(path, res->p3d.mesh, &res->p3d.bsets, res->p2d.model, binary, d);
  if (!s) aq_run_progress(r, "wrote %s/mesh3d.msh", r->opt.outdir);
  free(path);
  return s;
}

/* A writer's error names its file in the staging folder: name the file
 * the run was making (OUTDIR/NAME) instead. */
static void name_final_file(const aq_run *r, const aq_outdir *o, aq_diag *d) {
  size_t n = o->stage ? strlen(o->stage) : 0;
  if (!n || strncmp(d->file, o->stage, n) || (d->file[n] != '/' && d->file[n] != '\0')) return;
  char buf[sizeof d->file];
  snprintf(buf, sizeof buf, "%s%s", r->opt.outdir, d->file + n);
  memcpy(d->file, buf, sizeof buf);
}

/* --png: the 3D pictures (io/aq_render.h).  Without an X display or VTK's
 * rendering they are left out with a warning: the meshes are the run's
 * work, the pictures only show it. */
static aq_status write_png(aq_run *r, const char *dir, aq_diag *d) {
  char *png = NULL, *sec = NULL;
  aq_status s = join(dir, "mesh3d.png", &png, d);
  if (!s) s = join(dir, "mesh3d_section.png", &sec, d);
  aq_render_info info;
  if (!s) s = aq_render_mesh3d_png(png, sec, r->res.p3d.mesh, r->res.p2d.model, NULL, &info, d);
  if (!s)
    aq_run_progress(r, "wrote %s/mesh3d.png and mesh3d_section.png: %d materials, vertical "
                    "exaggeration %gx (%.3f s)", r->opt.outdir, (int)info.nmaterials,
                    info.exaggeration, info.seconds);
  if (s == AQ_ERR_UNAVAILABLE) {
    aq_run_warn(r, "no 3D picture: %s", d->msg);
    aq_diag_clear(d);
    s = AQ_OK;
  }
  free(png);
  free(sec);
  return s;
}

/* The 3D files: mesh3d.vtu, the boundary sets and, with --mf6, mf6/. */
static aq_status write_3d(aq_run *r, const char *dir, aq_diag *d) {
  char *p3d = NULL;
  aq_status s = join(dir, "mesh3d.vtu", &p3d, d);
  if (!s) s = aq_mesh3d_write_vtu_crs(p3d, r->res.p3d.mesh, r->res.p3d.reach_id,
                                      r->res.p3d.well_id, r->crs_wkt, r->opt.compress, d);
  if (!s) aq_run_progress(r, "wrote %s/mesh3d.vtu", r->opt.outdir);
  free(p3d);
  if (!s) s = write_bsets(r, dir, d);
  if (!s && r->opt.png) s = write_png(r, dir, d);
  if (!s && r->opt.mf6) {
    aq_mf6_opts mo = {r->opt.mf6_xt3d};
    s = aq_mf6_write(dir, &r->res.mf6, r->res.p2d.model, &mo, d);
    /* MODFLOW 6's DISV has no CRS option: model.prj beside model.disv */
    if (!s && r->crs_wkt) s = write_prj_file(r, dir, "mf6/model.prj", d);
    if (!s) aq_run_progress(r, "wrote %s/mf6/ (run it there with mf6)", r->opt.outdir);
  }
  return s;
}


/* The model's crs (aq_crs.h): a geographic one (degrees) is refused, since
 * the spacings and the mesh are in lengths; *wkt for the outputs. */
static aq_status check_crs(aq_run *r, aq_diag *d) {
  const aq_model *m = r->res.source;
  if (!m->crs) return AQ_OK;
  int geo = 0;
  aq_status s = aq_crs_describe(m->crs, &r->crs_wkt, &geo, d);
  if (s) {
    snprintf(d->file, sizeof d->file, "%s", m->path);
    return s;
  }
  if (geo)
    return aq_diag_set(d, AQ_ERR_MODEL, m->path, 0,
                       "the crs '%.120s' is geographic (degrees): aqmesh needs lengths; "
                       "reproject the data to a projected crs (e.g. its UTM zone, with "
                       "'aqmesh import --crs EPSG:326NN')", m->crs);
  /* every raster surface must be in the model's crs (a raster without one
   * is taken to be in it) */
  int32_t nr = 0;
  for (int32_t i = 0; i < m->nsurfaces && !s; i++)
    if (m->surface_kind[i] == AQ_SURF_RASTER) {
      nr++;
      s = aq_crs_check_raster(m->surface_path[i], m->crs, d);
      if (s) { /* the model's line that names the raster */
        snprintf(d->file, sizeof d->file, "%s", m->path);
        d->line = m->surface_line[i];
      }
    }
  if (!s && nr)
    aq_run_progress(r, "crs %s: the raster surfaces are in it too", m->crs);
  return s;
}

/* The map (mesh2d.svg) and rivers.json, on a thread of their own beside
 * the .vtu and .prj writers when there are two: they only read the 2D
 * results and the river network, as those do. */
typedef struct svg_job {
  const aq_run *r;
  const char *dir, *path;
  aq_svg_opts so;
  aq_diag d;
  aq_status s;
} svg_job;

static void *svg_run(void *arg) {
  svg_job *j = arg;
  const aq_run *r = j->r;
  const aq_pipeline2d *p = &r->res.p2d;
  j->s = aq_svg_write_map(j->path, p->mesh, p->bnd, p->model, &j->so, &j->d);
  if (!j->s && r->res.rivers.net) {
    char *priv = NULL;
    j->s = join(j->dir, "rivers.json", &priv, &j->d);
    if (!j->s) j->s = aq_river_write_json(priv, r->res.rivers.net, r->res.p3d.mesh != NULL,
                                          r->res.rivers.origin, &j->d);
    free(priv);
  }
  return NULL;
}

/* The .vtu and .prj files of the 2D mesh (write_outputs). */
static aq_status write_2d(aq_run *r, const char *dir, const char *p2d, aq_diag *d) {
  aq_status s = aq_mesh2d_write_vtu_crs(p2d, r->res.p2d.mesh, r->res.p2d.model->domain_material,
                                        r->crs_wkt, r->opt.compress, d);
  if (!s) aq_run_progress(r, "wrote %s/mesh2d.vtu", r->opt.outdir);
  if (!s && r->crs_wkt) s = write_prj(r, dir, d);
  return s;
}

/* Every file of the run into the staging folder (aq_outdir.h), then the
 * folder into place: the outputs appear together or not at all.  The
 * first failure in the order vtu, prj, map, rivers, 3D, msh is reported. */
static aq_status write_outputs(aq_run *r, aq_diag *d) {
  aq_ticker_stage(r->ticker, "writing");
  double t0 = now();
  aq_outdir o;
  aq_status s = aq_outdir_begin(&o, r->opt.outdir, d);
  if (s) return s;
  const char *dir = o.stage;
  char *p2d = NULL, *psvg = NULL, *prep = NULL;
  s = join(dir, "mesh2d.vtu", &p2d, d);
  if (!s) s = join(dir, "mesh2d.svg", &psvg, d);
  if (!s) s = join(dir, "report.json", &prep, d);
  /* the title is the model's file name (aq_svg.h); the CRS as the model
   * gives it (NULL: the map says it is unknown) */
  svg_job map = {r, dir, psvg, aq_svg_opts_default(), {0}, AQ_OK};
  map.so.crs = r->res.source ? r->res.source->crs : NULL;
  if (r->opt.svg_elements > 0) map.so.detail_max = r->opt.svg_elements;
  aq_diag_clear(&map.d);
  pthread_t th;
  int apart = !s && r->opt.threads >= 2 && pthread_create(&th, NULL, svg_run, &map) == 0;
  if (!s) s = write_2d(r, dir, p2d, d);
  if (apart) pthread_join(th, NULL);
  else if (!s) svg_run(&map);
  if (!s && map.s) {
    s = map.s;
    if (d) *d = map.d;
  }
  if (!s) aq_run_progress(r, "wrote %s/mesh2d.svg", r->opt.outdir);
  if (!s && r->res.rivers.net) aq_run_progress(r, "wrote %s/rivers.json", r->opt.outdir);
  if (!s && r->res.p3d.mesh) s = write_3d(r, dir, d);
  if (!s && r->opt.msh) s = write_msh(r, dir, d);
  r->res.t_write = now() - t0;
  if (!s) s = aq_report_write(&r->res, prep, d);
  if (!s) aq_run_progress(r, "wrote %s/report.json", r->opt.outdir);
  if (s) name_final_file(r, &o, d);
  free(p2d);
  free(psvg);
  free(prep);
  if (s) {
    aq_outdir_free(&o);
    return s;
  }
  return aq_outdir_commit(&o, d);
}

/* Rivers (aq_pipeline2d_rivers), with progress lines. */
static aq_status run_rivers(aq_run *r, aq_diag *d) {
  aq_ticker_stage(r->ticker, "rivers");
  aq_status s = aq_pipeline2d_rivers(r->res.source, &r->res.p2d, &r->res.rivers, d);
  if (s) return s;
  const aq_river_check *rc = &r->res.rivers.check;
  const aq_river_net *net = r->res.rivers.net;
  aq_run_progress(r, "river check: %d river nodes and %d overland links against the model, on the "
                  "river within %.1e of the model's size, banks at W/2 within %.1e of W (%.3f s)",
                  (int)rc->nnodes, (int)rc->nentries, rc->max_on_river, rc->max_bank,
                  r->res.rivers.t_check);
  int32_t nj = 0;
  for (int32_t i = 0; i < net->nnodes; i++) nj += net->junction[i];
  aq_run_progress(r, "rivers: %d reaches, %d river nodes (%d at junctions), %d overland links, nodes %s",
                  (int)net->nreaches, (int)net->nnodes, (int)nj, (int)net->ov_start[net->nnodes],
                  net->split ? "split" : "shared");
  return AQ_OK;
}

/* Layers -> 3D mesh -> checks (aq_pipeline3d.h), with progress lines. */
static aq_status run_3d(aq_run *r, aq_diag *d) {
  aq_pipeline3d_opts o = {.full_check = r->opt.full_check, .threads = r->opt.threads};
  aq_ticker_stage(r->ticker, "3D mesh and its checks");
  aq_status s = aq_pipeline3d_run(&r->res.p2d, &r->res.rivers, &o, &r->res.p3d, d);
  if (s) return s;
  const aq_mesh3d *m3 = r->res.p3d.mesh;
  aq_run_progress(r, "3D: %d cells (%d hexahedra, %d wedges, %d pyramids, %d tetrahedra), %d nodes (%.3f s)",
                  (int)m3->ncells, (int)aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON),
                  (int)aq_mesh3d_count_type(m3, AQ_VTK_WEDGE), (int)aq_mesh3d_count_type(m3, AQ_VTK_PYRAMID),
                  (int)aq_mesh3d_count_type(m3, AQ_VTK_TETRA), (int)m3->nnodes, r->res.p3d.t_3d);
  aq_run_progress(r, "layers: every layer's volume equals the integral of its thickness from the "
                  "model's surfaces, error at most %.1e relative (%.3f s)",
                  r->res.p3d.layers.max_rel_error, r->res.p3d.t_layer_check);
  for (int32_t l = 0; r->res.p3d.layers.mesh_cells && l < r->res.p3d.layers.nlayers; l++)
    if (r->res.p3d.layers.mesh_cells[l] == 0) {
      char msg[600];
      aq_layer_dropped_message(r->res.p2d.model, l, msg, sizeof msg);
      aq_run_warn(r, "%s", msg);
    }
  if (!r->opt.check_volume) return AQ_OK;
  double t0 = now();
  aq_run_progress(r, "volume check: tetrahedralising each material region with TetGen ...");
  aq_ticker_stage(r->ticker, "volume check (TetGen)");
  s = aq_pipeline3d_check_volume(&r->res.p3d, r->res.p2d.model, &r->res.volume, &r->res.volume_bound, d);
  r->res.t_volume = now() - t0;
  if (r->res.volume)
    aq_run_progress(r, "volume: mesh %.9g, TetGen %.9g, relative difference %.2e (bound %.0e) (%.3f s)",
                    r->res.volume->total_mesh, r->res.volume->total_tetgen, r->res.volume->total_rel_error,
                    r->res.volume_bound, r->res.t_volume);
  return s;
}

aq_status aq_run_all(aq_run *r, aq_diag *d) {
  /* a folder the run may not replace is refused before the meshing */
  r->ticker = aq_ticker_start(!r->opt.quiet);
  r->res.threads = r->opt.threads;
  aq_status s = aq_outdir_check(r->opt.outdir, d);
  if (!s) s = aq_model_read(r->opt.model_path, &r->res.source, d);
  if (!s && r->opt.mf6) s = aq_mf6_check_model(r->res.source, d);
  if (!s) s = check_crs(r, d);
  if (s) return s;
  const aq_model *src = r->res.source;
  aq_run_progress(r, "model %s: %d points, %d domains, %d loops, %d layers", src->path,
                  (int)src->npoints, (int)src->ndomains, (int)src->nloops, (int)src->nlayers);
  aq_pipeline2d_opts po = aq_pipeline2d_opts_default();
  po.elements = r->opt.elements;
  po.parity_control = r->opt.parity_control;
  po.feature_size = r->opt.feature_size;
  po.world_frame = r->opt.world_frame;
  po.threads = r->opt.threads;
  po.stage = aq_ticker_stage;
  po.stage_user = r->ticker;
  aq_pipeline2d *p = &r->res.p2d;
  s = aq_pipeline2d_run(src, &po, p, d);
  if (p->bnd) {
    int32_t parity_pts = 0;
    for (int32_t l = 0; l < p->bnd->nsegs; l++) parity_pts += p->bnd->seg_parity_points[l];
    aq_run_progress(r, "boundary: %d nodes, %d edges, %d points added for parity (%.3f s)",
                    (int)p->bnd->nnodes, (int)p->bnd->nedges, (int)parity_pts, p->t_boundary);
  }
  if (p->tris_per_domain) {
    int32_t ntri = 0;
    for (int32_t dom = 0; dom < src->ndomains; dom++) ntri += p->tris_per_domain[dom];
    aq_run_progress(r, "triangles: %d triangles, %d nodes (%.3f s)", (int)ntri,
                    (int)p->tri_nodes_total, p->t_tri);
  }
  if (s) return s;
  if (p->qstats && !r->opt.quiet) { /* (a pass over the mesh, for this line only) */
    aq_quad_stats all;
    aq_quad_quality(p->mesh, -1, &all);
    aq_run_progress(r, "quads: %d quads, %d nodes, 0 triangles left, scaled Jacobian min %.3f mean %.3f (%.3f s)",
                    (int)p->mesh->nelems, (int)p->mesh->nnodes, all.sj_min, all.sj_mean, p->t_quad);
  }
  aq_run_progress(r, "coverage: every domain whole, %d boundary edges on the model's loops, area "
                  "error at most %.1e relative (%.3f s)",
                  (int)p->coverage.nbound_edges, p->coverage.max_rel_error, p->t_coverage);
  if (src->nrivers > 0) {
    s = run_rivers(r, d);
    if (s) return s;
  }
  if (p->model->nlayers > 0) {
    s = run_3d(r, d);
    if (!s && r->opt.mf6)
      s = aq_mf6_build(p->model, r->res.p3d.mesh, r->res.p3d.base, &r->res.mf6, d);
    if (s) return s;
  }
  return write_outputs(r, d);
}

void aq_run_free(aq_run *r) {
  aq_ticker_stop(r->ticker);
  aq_pipeline2d_free(&r->res.p2d);
  aq_model_destroy(r->res.source);
  aq_rivers_free(&r->res.rivers);
  aq_pipeline3d_free(&r->res.p3d);
  aq_volume_check_destroy(r->res.volume);
  aq_mf6_free(&r->res.mf6);
  free(r->crs_wkt);
  memset(r, 0, sizeof *r);
}
