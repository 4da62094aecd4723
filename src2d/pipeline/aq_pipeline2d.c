/* aq_pipeline2d.c -- the 2D pipeline as one call (see aq_pipeline2d.h). */
#include "aq_pipeline2d.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_domain_order.h"
#include "aq_tri.h"
#include "aq_tri_domains.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

aq_pipeline2d_opts aq_pipeline2d_opts_default(void) {
  aq_pipeline2d_opts o = {.elements = -1, .parity_control = 1, .feature_size = 1, .threads = 1};
  return o;
}

static int cmp_pair(const void *x, const void *y) {
  const int64_t a = *(const int64_t *)x, b = *(const int64_t *)y;
  return (a > b) - (a < b);
}

aq_status aq_mesh2d_nodes_per_domain(const aq_mesh2d *m, int32_t *out) {
  /* one pass: a node counts for the first domain that uses it; the uses
   * by other domains (interface nodes only, a few thousand) are listed
   * as (node, domain) pairs and counted once each afterwards */
  int32_t nd = m->ndomains;
  int32_t *mark = malloc(((size_t)m->nnodes + 1) * sizeof *mark);
  size_t n = 0, cap = 1024;
  int64_t *other = malloc(cap * sizeof *other);
  if (!mark || !other) {
    free(mark); free(other);
    return AQ_ERR_NOMEM;
  }
  for (int32_t i = 0; i < m->nnodes; i++) mark[i] = -1;
  for (int32_t i = 0; i < nd; i++) out[i] = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    int32_t dom = m->elem_domain[e];
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < 0 || mark[v] == dom) continue;
      if (mark[v] < 0) {
        mark[v] = dom;
        out[dom]++;
        continue;
      }
      if (n == cap) {
        int64_t *p = realloc(other, 2 * cap * sizeof *other);
        if (!p) {
          free(mark); free(other);
          return AQ_ERR_NOMEM;
        }
        other = p;
        cap *= 2;
      }
      other[n++] = (int64_t)v * nd + dom;
    }
  }
  qsort(other, n, sizeof *other, cmp_pair);
  for (size_t k = 0; k < n; k++)
    if (k == 0 || other[k] != other[k - 1]) out[other[k] % nd]++;
  free(mark); free(other);
  return AQ_OK;
}

static aq_status nomem(aq_diag *d) { return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory"); }

static void stage(const aq_pipeline2d_opts *o, const char *name) {
  if (o->stage) o->stage(o->stage_user, name);
}

/* Triangles: boundary, Delaunay mesh, its check and its counts. */
static aq_status triangles(aq_pipeline2d *p, const aq_pipeline2d_opts *o, aq_diag *d) {
  stage(o, "boundary");
  double t0 = now();
  aq_boundary_opts bo = aq_boundary_opts_default();
  bo.parity_control = o->parity_control;
  bo.feature_size = o->feature_size && p->model->feature_size;
  /* triangles follow a thin wedge's width up to its tip; quads keep the
   * boundary their stage's floors were tuned on */
  bo.thin_tips = p->elements != AQ_ELEM_QUAD;
  aq_status s = aq_boundary_build(&p->frame.view, &bo, &p->bnd, d);
  if (s) return s;
  aq_frame_tag(&p->frame, p->bnd);
  p->t_boundary = now() - t0;
  stage(o, "triangles");
  t0 = now();
  aq_tri_opts to = aq_tri_opts_default();
  if (p->model->smoothing >= 0) to.smoothing_passes = p->model->smoothing;
  /* quad output: rows of right-angled triangles, which pair into squares */
  to.square_points = p->elements == AQ_ELEM_QUAD;
  /* tri mode: domain by domain on o->threads threads, merged, the same
   * mesh for every thread count; square mode: one mesh of the whole
   * (aq_tri_domains.h) */
  s = aq_tri_domains_mesh(p->bnd, &to, o->threads, &p->mesh, &p->tri_threads, d);
  if (s) return s;
  p->t_tri = now() - t0;
  /* the quad stage's input is checked here; the final mesh (triangles
   * or quads) once, back in world coordinates (aq_pipeline2d_run) */
  if (p->elements == AQ_ELEM_QUAD) {
    s = aq_mesh2d_check(p->mesh, p->bnd, o->parity_control ? AQ_CHECK_PARITY : 0, d);
    if (s) return s;
  }
  int32_t nd = p->model->ndomains;
  p->tris_per_domain = calloc((size_t)nd + 1, sizeof(int32_t));
  p->tri_nodes_per_domain = calloc((size_t)nd + 1, sizeof(int32_t));
  if (!p->tris_per_domain || !p->tri_nodes_per_domain) return nomem(d);
  for (int32_t e = 0; e < p->mesh->nelems; e++) p->tris_per_domain[p->mesh->elem_domain[e]]++;
  if (aq_mesh2d_nodes_per_domain(p->mesh, p->tri_nodes_per_domain)) return nomem(d);
  p->tri_nodes_total = p->mesh->nnodes;
  return AQ_OK;
}

/* Triangles and quads of p->model (in whatever domain order it has). */
static aq_status mesh_all(aq_pipeline2d *p, const aq_pipeline2d_opts *o, aq_diag *d) {
  aq_status s = triangles(p, o, d);
  if (s || p->elements != AQ_ELEM_QUAD) return s;
  stage(o, "quads");
  double t0 = now();
  p->qstats = calloc((size_t)p->model->ndomains + 1, sizeof *p->qstats);
  if (!p->qstats) return nomem(d);
  aq_quad_opts qo = aq_quad_opts_default();
  if (p->model->smoothing >= 0) qo.smoothing_passes = p->model->smoothing;
  qo.threads = o->threads;
  s = aq_quad_convert(p->mesh, p->bnd, &qo, p->qstats, d);
  if (s) return s;
  p->t_quad = now() - t0;
  return AQ_OK;
}

/* Every result renumbered by `order` (see aq_domain_order.h). */
static aq_status permute_results(aq_pipeline2d *p, const int32_t *order) {
  int32_t nd = p->model->ndomains;
  aq_status s = aq_model_permute_domains(p->model, order);
  if (!s && p->bnd) s = aq_boundary_permute_domains(p->bnd, order);
  if (!s && p->mesh) s = aq_mesh2d_permute_domains(p->mesh, order);
  if (!s && p->tris_per_domain) s = aq_domain_permute_values(p->tris_per_domain, sizeof(int32_t), nd, order);
  if (!s && p->tri_nodes_per_domain)
    s = aq_domain_permute_values(p->tri_nodes_per_domain, sizeof(int32_t), nd, order);
  if (!s && p->qstats) s = aq_domain_permute_values(p->qstats, sizeof *p->qstats, nd, order);
  return s;
}

/* A stage's message "domain K: ..." names a domain by its index in the
 * canonical order: name it as the file does, at its statement's line.
 * order: the canonical order (canonical domain K is file domain
 * order[K]); m in the file's order. */
static void name_domain(aq_diag *d, const aq_model *m, const int32_t *order) {
  int k, n = 0;
  if (!d || sscanf(d->msg, "domain %d:%n", &k, &n) != 1 || n == 0 || k < 0 || k >= m->ndomains) return;
  char rest[sizeof d->msg];
  snprintf(rest, sizeof rest, "%s", d->msg + n);
  snprintf(d->msg, sizeof d->msg, "domain '%.200s':%.800s", m->domain_name[order[k]], rest);
  if (d->line == 0 && m->path) { /* the stages know no file: point at the domain's statement */
    snprintf(d->file, sizeof d->file, "%s", m->path);
    d->line = m->domain_line[order[k]];
  }
}

/* The coverage check, on a thread of its own or not. */
typedef struct coverage_job {
  aq_pipeline2d *p;
  const aq_model *against;
  aq_diag d;
  aq_status s;
} coverage_job;

static void *coverage_run(void *arg) {
  coverage_job *j = arg;
  double t0 = now();
  j->s = aq_coverage_check(j->p->mesh, j->against, &j->p->coverage, &j->d);
  j->p->t_coverage = now() - t0;
  return NULL;
}

/* The final mesh's check, on what the later stages get (conformity,
 * orientation, the boundary, all-quad or parity), and the coverage check
 * against the model.  Both only read the mesh, so with two threads they
 * run side by side; the mesh check's failure is reported first either
 * way, as when they run one after the other. */
static aq_status final_checks(aq_pipeline2d *p, const aq_model *source, const aq_pipeline2d_opts *o,
                              aq_diag *d) {
  int width = 0;
  for (int32_t i = 0; i < source->nrivers; i++) width |= source->river_width[i] > 0;
  p->coverage_of_source = !width;
  coverage_job job = {p, width ? p->model : source, {0}, AQ_OK};
  aq_diag_clear(&job.d);
  pthread_t th;
  int apart = o->threads >= 2 && pthread_create(&th, NULL, coverage_run, &job) == 0;
  stage(o, "check");
  int flags = p->elements == AQ_ELEM_QUAD ? AQ_CHECK_ALLQUAD : (o->parity_control ? AQ_CHECK_PARITY : 0);
  aq_status s = aq_mesh2d_check(p->mesh, p->bnd, flags, d);
  if (apart) {
    pthread_join(th, NULL);
  } else if (!s) {
    stage(o, "coverage");
    coverage_run(&job);
  }
  if (s) return s;
  if (job.s && d) *d = job.d;
  return job.s;
}

aq_status aq_pipeline2d_run(const aq_model *source, const aq_pipeline2d_opts *opts,
                            aq_pipeline2d *p, aq_diag *d) {
  aq_pipeline2d_opts o = opts ? *opts : aq_pipeline2d_opts_default();
  memset(p, 0, sizeof *p);
  aq_status s = aq_river_apply_width(source, &p->model, &p->rivers, d);
  if (s) return s;
  p->elements = o.elements >= 0 ? o.elements : (int)p->model->elements;
  /* mesh with canonical loop starts and in the canonical domain order,
   * then give everything back in the file's domain order */
  int32_t nd = p->model->ndomains;
  int32_t *order = malloc(((size_t)nd + 1) * sizeof *order), *back = malloc(((size_t)nd + 1) * sizeof *back);
  aq_model_canonical_loop_starts(p->model);
  s = order && back ? aq_domain_canonical_order(p->model, order) : AQ_ERR_NOMEM;
  if (!s) s = aq_model_permute_domains(p->model, order);
  if (!s) s = aq_frame_begin(p->model, !o.world_frame, &p->frame, d);
  if (s) {
    free(order); free(back);
    return nomem(d);
  }
  aq_status sm = mesh_all(p, &o, d);
  if (p->bnd) aq_frame_restore(&p->frame, p->model, p->bnd, p->mesh);
  aq_domain_order_invert(order, nd, back);
  s = permute_results(p, back);
  if (sm) {
    name_domain(d, p->model, order);
    free(order); free(back);
    return sm;
  }
  free(order); free(back);
  if (s) return nomem(d);
  return final_checks(p, source, &o, d);
}

void aq_pipeline2d_free(aq_pipeline2d *p) {
  if (!p) return;
  aq_mesh2d_destroy(p->mesh);
  aq_boundary_destroy(p->bnd);
  aq_frame_free(&p->frame);
  aq_model_destroy(p->model);
  aq_river_map_free(&p->rivers);
  free(p->tris_per_domain);
  free(p->tri_nodes_per_domain);
  free(p->qstats);
  aq_coverage_free(&p->coverage);
  memset(p, 0, sizeof *p);
}

aq_status aq_pipeline2d_rivers(const aq_model *source, aq_pipeline2d *p, aq_rivers *r,
                               aq_diag *d) {
  memset(r, 0, sizeof *r);
  aq_status s;
  if (p->model->river_nodes == AQ_RIVER_SPLIT) {
    s = aq_river_split_nodes(p->mesh, p->bnd, p->model, &r->origin, d);
    if (s) return s;
    s = aq_river_check_split(p->mesh, p->bnd, p->model, r->origin, d);
    if (s) return s;
  }
  s = aq_river_build_net(p->model, &p->rivers, p->bnd, p->mesh, r->origin, &r->net, d);
  if (s) return s;
  /* the oracle: the mapping against the model file as read, not against
   * the banks and boundary it was built from (linear in the net) */
  double t0 = now();
  s = aq_river_net_check_model(r->net, p->mesh, source, &r->check, d);
  r->t_check = now() - t0;
  return s;
}

void aq_rivers_free(aq_rivers *r) {
  if (!r) return;
  free(r->origin);
  aq_river_net_destroy(r->net);
  memset(r, 0, sizeof *r);
}
