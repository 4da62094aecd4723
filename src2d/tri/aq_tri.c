/* aq_tri.c -- driver of the triangle stage: boundary nodes inserted in
 * Hilbert order, boundary edges recovered, wells inserted, domains
 * marked, graded fans (tri mode), interior points, smoothing, and the
 * aq_mesh2d output. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_boundary.h"
#include "aq_types.h"
#include "aq_tri.h"
#include "aq_tri_internal.h"

aq_tri_opts aq_tri_opts_default(void) {
  aq_tri_opts o;
  o.interior_points = 1;
  o.smoothing_passes = 4;
  o.square_points = 0;
  return o;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Move the live domain triangles of c into a new aq_mesh2d.  The point
 * arrays and two triangle arrays of c are handed over to the mesh (no
 * copy); c can only be freed afterwards. */
static aq_status make_output(aq_cdt *c, const aq_boundary *b, aq_mesh2d **out) {
  int32_t ntri = 0;
  for (int32_t t = 0; t < c->nt; t++)
    if (!(c->tf[t] & AQ_TF_DEAD) && c->tdom[t] >= 0) ntri++;
  const int32_t f = c->frame, nn = c->np - 3;
  aq_mesh2d *m = calloc(1, sizeof *m);
  int32_t *conn = realloc(c->tn, sizeof(int32_t) * 4 * ((size_t)ntri + 1));
  if (conn) c->tn = NULL;
  int8_t *kind = malloc((size_t)nn + 1);
  int32_t *seg = malloc(sizeof(int32_t) * ((size_t)nn + 1));
  double *u = malloc(sizeof(double) * ((size_t)nn + 1));
  if (!m || !conn || !kind || !seg || !u) {
    free(m);
    free(conn);
    free(kind);
    free(seg);
    free(u);
    return AQ_ERR_NOMEM;
  }
  int32_t e = 0;
  for (int32_t t = 0; t < c->nt; t++) {
    if ((c->tf[t] & AQ_TF_DEAD) || c->tdom[t] < 0) continue;
    const int32_t *v = c->tv + 3 * t;
    int32_t *q = conn + 4 * e;
    q[0] = v[0] < f ? v[0] : v[0] - 3;
    q[1] = v[1] < f ? v[1] : v[1] - 3;
    q[2] = v[2] < f ? v[2] : v[2] - 3;
    q[3] = -1;
    c->tdom[e] = c->tdom[t]; /* e <= t: in-place compaction */
    e++;
  }
  memmove(c->xy + 2 * (size_t)f, c->xy + 2 * (size_t)(f + 3),
          sizeof(double) * 2 * (size_t)(nn - f));
  memmove(c->h + f, c->h + f + 3, sizeof(double) * (size_t)(nn - f));
  aq_tri_fixed_nodes(b, f - b->nnodes, NULL, NULL, kind, seg, u);
  for (int32_t i = f; i < nn; i++) {
    kind[i] = AQ_NODE_INTERIOR;
    seg[i] = -1;
    u[i] = 0.0;
  }
  m->ndomains = b->ndomains;
  m->nnodes = nn;
  m->nbnodes = b->nnodes;
  m->xy = c->xy;
  m->spacing = c->h;
  m->node_kind = kind;
  m->node_seg = seg;
  m->node_u = u;
  m->cap_nodes = nn + 1; /* the smallest capacity of the node arrays */
  m->nelems = e;
  m->conn = conn;
  m->elem_domain = c->tdom;
  m->cap_elems = ntri + 1;
  c->xy = NULL;
  c->h = NULL;
  c->tdom = NULL;
  *out = m;
  return AQ_OK;
}

/* Seconds since *t0; *t0 becomes now. */
static double lap(double *t0) {
  double t1 = now_s(), dt = t1 - *t0;
  *t0 = t1;
  return dt;
}

/* The triangulation's points: boundary nodes, then wells; with a grade,
 * the model's spacing beside the limited one (the interior is interpolated
 * from it and limited by the grade, aq_refine.c). */
static aq_status init_cdt(aq_cdt *c, const aq_boundary *b, int32_t nw) {
  int32_t nfixed = b->nnodes + nw;
  double *xy = malloc(sizeof(double) * 2 * (size_t)nfixed);
  double *hh = malloc(sizeof(double) * (size_t)nfixed);
  aq_status st = xy && hh ? AQ_OK : AQ_ERR_NOMEM;
  if (!st) {
    aq_tri_fixed_nodes(b, nw, xy, hh, NULL, NULL, NULL);
    st = aq_cdt_init(c, nfixed, xy, hh, nfixed + 16, 2 * nfixed + 16);
  }
  free(xy);
  free(hh);
  if (st != AQ_OK) return st;
  c->nbnd = b->nnodes;
  c->nfixed = nfixed;
  if (b->spacing_grade > 0.0) {
    c->grade = b->spacing_grade;
    c->h0 = malloc(sizeof(double) * (size_t)c->cap_p);
    if (!c->h0) return AQ_ERR_NOMEM;
    memcpy(c->h0, c->h, sizeof(double) * (size_t)c->np);
    if (b->spacing_model) memcpy(c->h0, b->spacing_model, sizeof(double) * (size_t)b->nnodes);
    for (int32_t w = 0; w < nw && b->well_spacing_model; w++) c->h0[b->nnodes + w] = b->well_spacing_model[w];
  }
  return AQ_OK;
}

void aq_tri_fixed_nodes(const aq_boundary *b, int32_t nw, double *xy, double *h, int8_t *kind, int32_t *seg,
                        double *u) {
  int32_t nb = b->nnodes;
  if (xy) {
    memcpy(xy, b->xy, sizeof(double) * 2 * (size_t)nb);
    memcpy(h, b->spacing, sizeof(double) * (size_t)nb);
    for (int32_t w = 0; w < nw; w++) {
      xy[2 * (nb + w)] = b->well_xy[2 * w];
      xy[2 * (nb + w) + 1] = b->well_xy[2 * w + 1];
      h[nb + w] = b->well_spacing ? b->well_spacing[w] : b->spacing[0];
    }
  }
  for (int32_t v = 0; kind && v < nb + nw; v++) {
    kind[v] = v < nb && b->kind ? b->kind[v] : AQ_NODE_FIXED;
    seg[v] = v < nb && b->seg ? b->seg[v] : -1;
    u[v] = v < nb && b->u ? b->u[v] : 0.0;
  }
}

/* Boundary nodes in Hilbert order, plain Bowyer-Watson. */
static aq_status insert_boundary_nodes(aq_cdt *c, const aq_boundary *b, aq_diag *d) {
  int32_t *order = malloc(sizeof(int32_t) * (size_t)b->nnodes);
  if (!order) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < b->nnodes; i++) order[i] = i;
  aq_status st = aq_cdt_hilbert_sort(c, order, b->nnodes);
  for (int32_t i = 0; i < b->nnodes && st == AQ_OK; i++) {
    int r = aq_cdt_insert(c, order[i], -1, 0, 0.0);
    if (r < 0) {
      st = (aq_status)-r;
    } else if (r == AQ_INS_REJECT) {
      /* in world coordinates (a hand-filled boundary may leave scale 0) */
      double sc = b->frame_scale > 0.0 ? b->frame_scale : 1.0;
      st = aq_diag_set(d, AQ_ERR_MESH, NULL, 0,
                       "boundary node %d (%.17g, %.17g) duplicates another node",
                       (int)order[i], b->frame_origin[0] + sc * b->xy[2 * order[i]],
                       b->frame_origin[1] + sc * b->xy[2 * order[i] + 1]);
    }
  }
  free(order);
  return st;
}

/* Boundary edges, constrained Delaunay, wells, domains; each well inside
 * its own domain. */
static aq_status recover_boundary(aq_cdt *c, const aq_boundary *b, int32_t nw, aq_diag *d) {
  aq_status st = aq_cdt_recover(c, b, d);
  if (st != AQ_OK) return st;
  aq_cdt_lawson(c, 0);
  for (int32_t w = 0; w < nw; w++) {
    int r = aq_cdt_insert(c, b->nnodes + w, -1, 0, 0.0);
    if (r < 0) return (aq_status)-r;
    if (r == AQ_INS_REJECT)
      return aq_diag_set(d, AQ_ERR_MESH, NULL, 0, "well %d lies on a boundary edge or on another node", (int)w);
  }
  st = aq_cdt_mark_domains(c, b, d);
  if (st != AQ_OK) return st;
  for (int32_t w = 0; w < nw; w++) {
    int32_t t = c->vtri[b->nnodes + w];
    if (t < 0 || c->tdom[t] < 0 || (b->well_domain && c->tdom[t] != b->well_domain[w]))
      return aq_diag_set(d, AQ_ERR_MESH, NULL, 0, "well %d is not inside its domain", (int)w);
  }
  return AQ_OK;
}

aq_status aq_tri_mesh_timed(const aq_boundary *b, const aq_tri_opts *opts,
                            aq_mesh2d **out, aq_diag *d, double times[5]) {
  aq_tri_opts o = opts ? *opts : aq_tri_opts_default();
  double tm[5] = {0, 0, 0, 0, 0}, t0 = now_s();
  if (!b || !out) return AQ_ERR_ARG;
  *out = NULL;
  if (b->nnodes < 3 || b->nedges < 3)
    return aq_diag_set(d, AQ_ERR_MESH, NULL, 0, "boundary has fewer than 3 nodes or edges");
  int32_t nw = b->nwells > 0 ? b->nwells : 0;
  aq_cdt c;
  memset(&c, 0, sizeof c);
  aq_status st = init_cdt(&c, b, nw);
  if (st == AQ_OK) st = insert_boundary_nodes(&c, b, d);
  if (st == AQ_OK) {
    tm[0] = lap(&t0);
    st = recover_boundary(&c, b, nw, d);
  }
  if (st == AQ_OK) {
    tm[1] = lap(&t0);
    /* tri mode: graded fans where boundary edges jump in length, which
     * the front does not grade (aq_tri_fan.c) */
    if (o.interior_points && !o.square_points) st = aq_tri_seed_fans(&c, b);
    if (st == AQ_OK && o.interior_points) st = aq_refine_frontal(&c, o.square_points, d);
  }
  if (st == AQ_OK) {
    tm[2] = lap(&t0);
    /* square mode: smoothing towards equilateral shapes would spoil the
     * right angles (the quad stage smooths instead) */
    st = aq_tri_smooth(&c, o.interior_points && !o.square_points ? o.smoothing_passes : 0);
    if (st == AQ_OK && o.interior_points && !o.square_points && o.smoothing_passes > 0)
      aq_tri_repair_angles(&c);
  }
  if (st == AQ_OK) {
    tm[3] = lap(&t0);
    st = make_output(&c, b, out);
    tm[4] = lap(&t0);
  }
  if (st == AQ_ERR_NOMEM) aq_diag_set(d, st, NULL, 0, "out of memory in the triangle mesher");
  aq_cdt_free(&c);
  if (times) memcpy(times, tm, sizeof tm);
  return st;
}

aq_status aq_tri_mesh(const aq_boundary *bnd, const aq_tri_opts *opts, aq_mesh2d **out,
                      aq_diag *d) {
  return aq_tri_mesh_timed(bnd, opts, out, d, NULL);
}
