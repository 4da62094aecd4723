/* aq_tri.c -- driver of the triangle stage: boundary nodes inserted in
 * Hilbert order, boundary edges recovered, wells inserted, domains
 * marked, interior points, smoothing, and the aq_mesh2d output. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_boundary.h"
#include "aq_tri.h"
#include "aq_tri_internal.h"

aq_tri_opts aq_tri_opts_default(void) {
  aq_tri_opts o;
  o.interior_points = 1;
  o.smoothing_passes = 4;
  return o;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Copy the live domain triangles of c into a new aq_mesh2d. */
static aq_status make_output(const aq_cdt *c, const aq_boundary *b, aq_mesh2d **out) {
  int32_t ntri = 0;
  for (int32_t t = 0; t < c->nt; t++)
    if (!(c->tf[t] & AQ_TF_DEAD) && c->tdom[t] >= 0) ntri++;
  int32_t nn = c->np - 3;
  aq_mesh2d *m = aq_mesh2d_new(b->ndomains, nn, ntri);
  if (!m) return AQ_ERR_NOMEM;
  m->nnodes = nn;
  m->nbnodes = b->nnodes;
  const int32_t f = c->frame;
  memcpy(m->xy, c->xy, sizeof(double) * 2 * (size_t)f);
  memcpy(m->xy + 2 * (size_t)f, c->xy + 2 * (size_t)(f + 3),
         sizeof(double) * 2 * (size_t)(nn - f));
  memcpy(m->spacing, c->h, sizeof(double) * (size_t)f);
  memcpy(m->spacing + f, c->h + f + 3, sizeof(double) * (size_t)(nn - f));
  for (int32_t i = 0; i < nn; i++) {
    if (i < b->nnodes) {
      m->node_kind[i] = b->kind ? b->kind[i] : AQ_NODE_FIXED;
      m->node_seg[i] = b->seg ? b->seg[i] : -1;
      m->node_u[i] = b->u ? b->u[i] : 0.0;
    } else {
      m->node_kind[i] = (int8_t)(i < f ? AQ_NODE_FIXED : AQ_NODE_INTERIOR);
      m->node_seg[i] = -1;
      m->node_u[i] = 0.0;
    }
  }
  int32_t e = 0;
  for (int32_t t = 0; t < c->nt; t++) {
    if ((c->tf[t] & AQ_TF_DEAD) || c->tdom[t] < 0) continue;
    for (int k = 0; k < 3; k++) {
      int32_t v = c->tv[3 * t + k];
      m->conn[4 * e + k] = v < f ? v : v - 3;
    }
    m->conn[4 * e + 3] = -1;
    m->elem_domain[e] = c->tdom[t];
    e++;
  }
  m->nelems = e;
  *out = m;
  return AQ_OK;
}

aq_status aq_tri_mesh_timed(const aq_boundary *b, const aq_tri_opts *opts,
                            aq_mesh2d **out, aq_diag *d, double times[5]) {
  aq_tri_opts o = opts ? *opts : aq_tri_opts_default();
  double tm[5] = {0, 0, 0, 0, 0}, t0 = now_s(), t1;
  if (!b || !out) return AQ_ERR_ARG;
  *out = NULL;
  if (b->nnodes < 3 || b->nedges < 3)
    return aq_diag_set(d, AQ_ERR_MESH, NULL, 0, "boundary has fewer than 3 nodes or edges");
  int32_t nw = b->nwells > 0 ? b->nwells : 0;
  int32_t nfixed = b->nnodes + nw;
  double *xy = malloc(sizeof(double) * 2 * (size_t)nfixed);
  double *hh = malloc(sizeof(double) * (size_t)nfixed);
  int32_t *order = malloc(sizeof(int32_t) * (size_t)b->nnodes);
  aq_cdt c;
  memset(&c, 0, sizeof c);
  aq_status st = AQ_OK;
  if (!xy || !hh || !order) {
    st = AQ_ERR_NOMEM;
    goto done;
  }
  memcpy(xy, b->xy, sizeof(double) * 2 * (size_t)b->nnodes);
  memcpy(hh, b->spacing, sizeof(double) * (size_t)b->nnodes);
  for (int32_t w = 0; w < nw; w++) {
    xy[2 * (b->nnodes + w)] = b->well_xy[2 * w];
    xy[2 * (b->nnodes + w) + 1] = b->well_xy[2 * w + 1];
    hh[b->nnodes + w] = b->well_spacing ? b->well_spacing[w] : b->spacing[0];
  }
  st = aq_cdt_init(&c, nfixed, xy, hh, nfixed + 16, 2 * nfixed + 16);
  if (st != AQ_OK) goto done;
  c.nbnd = b->nnodes;
  c.nfixed = nfixed;

  /* 1. boundary nodes, Hilbert order, plain Bowyer-Watson */
  for (int32_t i = 0; i < b->nnodes; i++) order[i] = i;
  st = aq_cdt_hilbert_sort(&c, order, b->nnodes);
  if (st != AQ_OK) goto done;
  for (int32_t i = 0; i < b->nnodes; i++) {
    int r = aq_cdt_insert(&c, order[i], -1, 0, 0.0);
    if (r < 0) {
      st = (aq_status)-r;
      goto done;
    }
    if (r == AQ_INS_REJECT) {
      st = aq_diag_set(d, AQ_ERR_MESH, NULL, 0,
                       "boundary node %d (%.17g, %.17g) duplicates another node",
                       (int)order[i], b->xy[2 * order[i]], b->xy[2 * order[i] + 1]);
      goto done;
    }
  }
  t1 = now_s();
  tm[0] = t1 - t0;
  t0 = t1;

  /* 2. boundary edges, constrained Delaunay, wells, domains */
  st = aq_cdt_recover(&c, b, d);
  if (st != AQ_OK) goto done;
  aq_cdt_lawson(&c, 0);
  for (int32_t w = 0; w < nw; w++) {
    int r = aq_cdt_insert(&c, b->nnodes + w, -1, 0, 0.0);
    if (r < 0) {
      st = (aq_status)-r;
      goto done;
    }
    if (r == AQ_INS_REJECT) {
      st = aq_diag_set(d, AQ_ERR_MESH, NULL, 0,
                       "well %d lies on a boundary edge or on another node", (int)w);
      goto done;
    }
  }
  st = aq_cdt_mark_domains(&c, b, d);
  if (st != AQ_OK) goto done;
  for (int32_t w = 0; w < nw; w++) {
    int32_t t = c.vtri[b->nnodes + w];
    if (t < 0 || c.tdom[t] < 0 || (b->well_domain && c.tdom[t] != b->well_domain[w])) {
      st = aq_diag_set(d, AQ_ERR_MESH, NULL, 0, "well %d is not inside its domain", (int)w);
      goto done;
    }
  }
  t1 = now_s();
  tm[1] = t1 - t0;
  t0 = t1;

  /* 3. interior points */
  if (o.interior_points) {
    st = aq_refine_frontal(&c, d);
    if (st != AQ_OK) goto done;
  }
  t1 = now_s();
  tm[2] = t1 - t0;
  t0 = t1;

  /* 4. smoothing */
  st = aq_tri_smooth(&c, o.interior_points ? o.smoothing_passes : 0);
  if (st != AQ_OK) goto done;
  t1 = now_s();
  tm[3] = t1 - t0;
  t0 = t1;

  st = make_output(&c, b, out);
  tm[4] = now_s() - t0;
done:
  if (st == AQ_ERR_NOMEM) aq_diag_set(d, st, NULL, 0, "out of memory in the triangle mesher");
  aq_cdt_free(&c);
  free(xy);
  free(hh);
  free(order);
  if (times) memcpy(times, tm, sizeof tm);
  return st;
}

aq_status aq_tri_mesh(const aq_boundary *bnd, const aq_tri_opts *opts, aq_mesh2d **out,
                      aq_diag *d) {
  return aq_tri_mesh_timed(bnd, opts, out, d, NULL);
}
