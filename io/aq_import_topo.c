/* aq_import_topo.c -- building the topology of imported zones: snapping,
 * the missing vertices of shared borders, the edges (aq_import_topo.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_import_grid.h"
#include "aq_import_topo_internal.h"

/* ---- snapping: one vertex for all points within tol ------------------ */

typedef struct snap_ctx {
  const aq_topo *t;
  const double *p;
  int32_t best;
  double bestd;
} snap_ctx;

static int snap_visit(int32_t v, void *c) {
  snap_ctx *s = c;
  double dd = hypot(s->t->vxy[2 * v] - s->p[0], s->t->vxy[2 * v + 1] - s->p[1]);
  if (dd <= s->t->tol && dd < s->bestd) {
    s->bestd = dd;
    s->best = v;
  }
  return 0;
}

static aq_status new_vertex(aq_topo *t, const double *p, double sp, int32_t *v) {
  if (t->nv == t->capv) {
    int32_t nc = t->capv ? 2 * t->capv : 1024;
    double *a = realloc(t->vxy, 2 * (size_t)nc * sizeof *a);
    if (!a) return AQ_ERR_NOMEM;
    t->vxy = a;
    double *b = realloc(t->vsp, (size_t)nc * sizeof *b);
    if (!b) return AQ_ERR_NOMEM;
    t->vsp = b;
    uint8_t *f = realloc(t->vflag, (size_t)nc);
    if (!f) return AQ_ERR_NOMEM;
    t->vflag = f;
    t->capv = nc;
  }
  *v = t->nv++;
  t->vxy[2 * *v] = p[0];
  t->vxy[2 * *v + 1] = p[1];
  t->vsp[*v] = sp;
  t->vflag[*v] = 0;
  return AQ_OK;
}

static aq_status snap_point(aq_topo *t, aq_grid *g, const double *p, double sp, int32_t *v) {
  snap_ctx c = {t, p, -1, INFINITY};
  aq_grid_query(g, p[0] - t->tol, p[1] - t->tol, p[0] + t->tol, p[1] + t->tol, snap_visit, &c);
  if (c.best >= 0) {
    *v = c.best;
    if (sp < t->vsp[*v]) t->vsp[*v] = sp;
    return AQ_OK;
  }
  aq_status s = new_vertex(t, p, sp, v);
  if (!s) s = aq_grid_add(g, *v, p[0], p[1], p[0], p[1]);
  return s;
}

/* Rings as snapped vertex lists, without repeated consecutive vertices. */
static aq_status snap_rings(const aq_topo_input *in, aq_topo *t, aq_diag *d) {
  aq_grid g;
  aq_status s = aq_grid_init(&g, t->tol, in->ring_start[in->nrings]);
  int32_t n = 0;
  for (int32_t r = 0; r < in->nrings && !s; r++) {
    int32_t first = n, part = t->ring_part[r];
    t->ring_start[r] = n;
    for (int32_t k = in->ring_start[r]; k < in->ring_start[r + 1] && !s; k++) {
      int32_t v;
      s = snap_point(t, &g, &in->xy[2 * k], in->part_spacing[part], &v);
      if (!s && (n == first || t->ring_v[n - 1] != v)) t->ring_v[n++] = v;
    }
    while (!s && n - first > 1 && t->ring_v[n - 1] == t->ring_v[first]) n--;
    if (!s && n - first < 3) {
      const double *p = &in->xy[2 * in->ring_start[r]];
      s = aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                      "zone feature %lld: a ring has fewer than 3 distinct points after snapping "
                      "at %g (near %.3f %.3f)", (long long)t->part_fid[part], t->tol, p[0], p[1]);
    }
  }
  t->ring_start[in->nrings] = n;
  aq_grid_free(&g);
  return s;
}

/* ---- the missing vertices of shared borders -------------------------- */

typedef struct ins_ctx {
  const aq_topo *t;
  const double *a, *b;
  int32_t va, vb;
  const uint8_t *in_ring; /* vertices of the ring itself: never inserted */
  int32_t n, cap;
  int32_t *v;
  double *u;
  int nomem;
} ins_ctx;

static int ins_visit(int32_t v, void *c) {
  ins_ctx *s = c;
  if (v == s->va || v == s->vb || s->in_ring[v]) return 0;
  double u, dd = aq_grid_seg_dist(&s->t->vxy[2 * v], s->a, s->b, &u);
  if (dd > s->t->tol || u <= 0 || u >= 1) return 0;
  for (int32_t i = 0; i < s->n; i++)
    if (s->v[i] == v) return 0;
  if (s->n == s->cap) {
    int32_t nc = s->cap ? 2 * s->cap : 16;
    int32_t *nv = realloc(s->v, (size_t)nc * sizeof *nv);
    double *nu = nv ? realloc(s->u, (size_t)nc * sizeof *nu) : NULL;
    if (nv) s->v = nv;
    if (!nu) return s->nomem = 1;
    s->u = nu;
    s->cap = nc;
  }
  s->v[s->n] = v;
  s->u[s->n++] = u;
  return 0;
}

/* Sort the found vertices along the edge (insertion sort: few per edge). */
static void sort_found(ins_ctx *c) {
  for (int32_t i = 1; i < c->n; i++)
    for (int32_t j = i; j > 0 && c->u[j - 1] > c->u[j]; j--) {
      double tu = c->u[j];
      c->u[j] = c->u[j - 1];
      c->u[j - 1] = tu;
      int32_t tv = c->v[j];
      c->v[j] = c->v[j - 1];
      c->v[j - 1] = tv;
    }
}

static aq_status push(int32_t **a, int32_t *n, int32_t *cap, int32_t v) {
  if (*n == *cap) {
    int32_t nc = *cap ? 2 * *cap : 1024;
    int32_t *na = realloc(*a, (size_t)nc * sizeof *na);
    if (!na) return AQ_ERR_NOMEM;
    *a = na;
    *cap = nc;
  }
  (*a)[(*n)++] = v;
  return AQ_OK;
}

static aq_status insert_missing(aq_topo *t) {
  aq_grid g;
  aq_status s = aq_grid_init(&g, aq_grid_cell_size(t->vxy, t->nv, 4 * t->tol), t->nv);
  for (int32_t v = 0; v < t->nv && !s; v++)
    s = aq_grid_add(&g, v, t->vxy[2 * v], t->vxy[2 * v + 1], t->vxy[2 * v], t->vxy[2 * v + 1]);
  uint8_t *in_ring = calloc((size_t)t->nv + 1, 1);
  int32_t *nr = NULL, nn = 0, cap = 0, *nstart = malloc(((size_t)t->nrings + 1) * sizeof *nstart);
  ins_ctx c = {t, NULL, NULL, -1, -1, in_ring, 0, 0, NULL, NULL, 0};
  if (!in_ring || !nstart) s = AQ_ERR_NOMEM;
  for (int32_t r = 0; r < t->nrings && !s; r++) {
    int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
    for (int32_t k = k0; k < k1; k++) in_ring[t->ring_v[k]] = 1;
    nstart[r] = nn;
    for (int32_t k = k0; k < k1 && !s; k++) {
      c.va = t->ring_v[k];
      c.vb = t->ring_v[k + 1 < k1 ? k + 1 : k0];
      c.a = &t->vxy[2 * c.va];
      c.b = &t->vxy[2 * c.vb];
      c.n = 0;
      aq_grid_query(&g, fmin(c.a[0], c.b[0]) - t->tol, fmin(c.a[1], c.b[1]) - t->tol,
                    fmax(c.a[0], c.b[0]) + t->tol, fmax(c.a[1], c.b[1]) + t->tol, ins_visit, &c);
      if (c.nomem) s = AQ_ERR_NOMEM;
      sort_found(&c);
      if (!s) s = push(&nr, &nn, &cap, c.va);
      for (int32_t i = 0; i < c.n && !s; i++) s = push(&nr, &nn, &cap, c.v[i]);
    }
    for (int32_t k = k0; k < k1; k++) in_ring[t->ring_v[k]] = 0;
  }
  if (!s) {
    nstart[t->nrings] = nn;
    free(t->ring_v);
    free(t->ring_start);
    t->ring_v = nr;
    t->ring_start = nstart;
    nr = NULL;
    nstart = NULL;
  }
  free(nr);
  free(nstart);
  free(in_ring);
  free(c.v);
  free(c.u);
  aq_grid_free(&g);
  return s;
}

/* ---- edges ------------------------------------------------------------ */

typedef struct eref {
  int64_t key; /* lo * nv + hi */
  int32_t ring;
} eref;

static int cmp_eref(const void *a, const void *b) {
  const eref *x = a, *y = b;
  if (x->key != y->key) return x->key < y->key ? -1 : 1;
  return x->ring < y->ring ? -1 : x->ring > y->ring;
}

static aq_status edge_error(const aq_topo *t, const eref *e, int32_t n, aq_diag *d) {
  int32_t a = (int32_t)(e[0].key / t->nv), b = (int32_t)(e[0].key % t->nv);
  double x = 0.5 * (t->vxy[2 * a] + t->vxy[2 * b]), y = 0.5 * (t->vxy[2 * a + 1] + t->vxy[2 * b + 1]);
  long long f0 = (long long)t->part_fid[t->ring_part[e[0].ring]];
  long long f1 = (long long)t->part_fid[t->ring_part[e[1].ring]];
  if (n == 2)
    return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                       "zone feature %lld: its border runs twice along the edge at %.3f %.3f "
                       "(a spike or a ring touching itself along a line)", f0, x, y);
  long long f2 = (long long)t->part_fid[t->ring_part[e[2].ring]];
  return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                     "zones overlap: the border edge at %.3f %.3f belongs to %d rings (features "
                     "%lld, %lld, %lld); a border separates two zones at most", x, y, (int)n, f0,
                     f1, f2);
}

aq_status aq_topo_edges_(aq_topo *t, aq_diag *d) {
  int32_t n = t->ring_start[t->nrings];
  eref *e = malloc(((size_t)n + 1) * sizeof *e);
  if (!e) return AQ_ERR_NOMEM;
  for (int32_t r = 0; r < t->nrings; r++) {
    int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
    for (int32_t k = k0; k < k1; k++) {
      int32_t a = t->ring_v[k], b = t->ring_v[k + 1 < k1 ? k + 1 : k0];
      int32_t lo = a < b ? a : b, hi = a < b ? b : a;
      e[k].key = (int64_t)lo * t->nv + hi;
      e[k].ring = r;
    }
  }
  qsort(e, (size_t)n, sizeof *e, cmp_eref);
  free(t->e_v);
  free(t->e_use);
  free(t->e_ring);
  t->ne = 0;
  t->e_v = malloc(2 * ((size_t)n + 1) * sizeof *t->e_v);
  t->e_use = malloc(((size_t)n + 1) * sizeof *t->e_use);
  t->e_ring = malloc(2 * ((size_t)n + 1) * sizeof *t->e_ring);
  aq_status s = (!t->e_v || !t->e_use || !t->e_ring) ? AQ_ERR_NOMEM : AQ_OK;
  for (int32_t i = 0; i < n && !s;) {
    int32_t j = i;
    while (j < n && e[j].key == e[i].key) j++;
    int same = j - i == 2 && e[i].ring == e[i + 1].ring;
    if (j - i > 2 || same) s = edge_error(t, &e[i], j - i, d);
    int32_t k = t->ne++;
    t->e_v[2 * k] = (int32_t)(e[i].key / t->nv);
    t->e_v[2 * k + 1] = (int32_t)(e[i].key % t->nv);
    t->e_use[k] = j - i;
    t->e_ring[2 * k] = e[i].ring;
    t->e_ring[2 * k + 1] = j - i > 1 ? e[i + 1].ring : -1;
    i = j;
  }
  free(e);
  return s;
}

/* ---- building ---------------------------------------------------------- */

aq_status aq_topo_build(const aq_topo_input *in, double tol, aq_topo *t, aq_diag *d) {
  memset(t, 0, sizeof *t);
  t->tol = tol;
  t->nparts = in->nparts;
  t->nrings = in->nrings;
  int32_t npts = in->ring_start[in->nrings];
  t->part_fid = malloc(((size_t)in->nparts + 1) * sizeof *t->part_fid);
  t->part_ring_start = malloc(((size_t)in->nparts + 1) * sizeof *t->part_ring_start);
  t->ring_part = malloc(((size_t)in->nrings + 1) * sizeof *t->ring_part);
  t->ring_start = malloc(((size_t)in->nrings + 1) * sizeof *t->ring_start);
  t->ring_v = malloc(((size_t)npts + 1) * sizeof *t->ring_v);
  if (!t->part_fid || !t->part_ring_start || !t->ring_part || !t->ring_start || !t->ring_v)
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (import topology)");
  memcpy(t->part_fid, in->part_fid, (size_t)in->nparts * sizeof *t->part_fid);
  memcpy(t->part_ring_start, in->part_ring_start, ((size_t)in->nparts + 1) * sizeof(int32_t));
  for (int32_t p = 0; p < in->nparts; p++)
    for (int32_t r = in->part_ring_start[p]; r < in->part_ring_start[p + 1]; r++) t->ring_part[r] = p;
  aq_status s = snap_rings(in, t, d);
  if (!s) s = insert_missing(t);
  if (!s) s = aq_topo_edges_(t, d);
  if (!s) s = aq_topo_check_(t, d);
  if (s == AQ_ERR_NOMEM) aq_diag_set(d, s, NULL, 0, "out of memory (import topology)");
  return s;
}

void aq_topo_free(aq_topo *t) {
  free(t->part_fid);
  free(t->ring_part);
  free(t->part_ring_start);
  free(t->vxy);
  free(t->vsp);
  free(t->vflag);
  free(t->ring_start);
  free(t->ring_v);
  free(t->e_v);
  free(t->e_use);
  free(t->e_ring);
  free(t->ve_start);
  free(t->ve_e);
  free(t->chain_start);
  free(t->chain_v);
  memset(t, 0, sizeof *t);
}
