/* aq_import_topo_chain.c -- points added on the borders, characteristic
 * vertices, chains, and the paths of rivers and boundaries along the
 * borders (aq_import_topo.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_import_grid.h"
#include "aq_import_topo_internal.h"

/* Nearest point of the polyline: distance, and *s its arc length. */
static double nearest_on(const double *p, const double *pl, int32_t n, double *s) {
  double best = INFINITY, acc = 0;
  if (s) *s = 0;
  if (n == 1) return hypot(p[0] - pl[0], p[1] - pl[1]);
  for (int32_t i = 0; i + 1 < n; i++) {
    double u, dd = aq_grid_seg_dist(p, &pl[2 * i], &pl[2 * i + 2], &u);
    double len = hypot(pl[2 * i + 2] - pl[2 * i], pl[2 * i + 3] - pl[2 * i + 1]);
    if (dd < best) {
      best = dd;
      if (s) *s = acc + u * len;
    }
    acc += len;
  }
  return best;
}

double aq_topo_dist_polyline(const double *p, const double *pl, int32_t n) {
  return nearest_on(p, pl, n, NULL);
}

/* Insert vertex v after position k of ring r (between ring_v[k] and the next). */
static aq_status ring_insert(aq_topo *t, int32_t r, int32_t k, int32_t v) {
  int32_t n = t->ring_start[t->nrings];
  int32_t *nv = realloc(t->ring_v, ((size_t)n + 2) * sizeof *nv);
  if (!nv) return AQ_ERR_NOMEM;
  t->ring_v = nv;
  memmove(&nv[k + 2], &nv[k + 1], (size_t)(n - k - 1) * sizeof *nv);
  nv[k + 1] = v;
  for (int32_t q = r + 1; q <= t->nrings; q++) t->ring_start[q]++;
  return AQ_OK;
}

static aq_status split_edge(aq_topo *t, int32_t e, int32_t v) {
  int32_t a = t->e_v[2 * e], b = t->e_v[2 * e + 1];
  for (int i = 0; i < 2; i++) {
    int32_t r = t->e_ring[2 * e + i];
    if (r < 0) continue;
    int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
    for (int32_t k = k0; k < k1; k++) {
      int32_t p = t->ring_v[k], q = t->ring_v[k + 1 < k1 ? k + 1 : k0];
      if ((p == a && q == b) || (p == b && q == a)) {
        aq_status s = ring_insert(t, r, k, v);
        if (s) return s;
        break;
      }
    }
  }
  return AQ_OK;
}

aq_status aq_topo_add_point(aq_topo *t, double x, double y, int32_t *v, aq_diag *d) {
  double p[2] = {x, y}, best = INFINITY, bu = 0;
  int32_t be = -1;
  for (int32_t i = 0; i < t->nv; i++)
    if (hypot(t->vxy[2 * i] - x, t->vxy[2 * i + 1] - y) <= t->tol) {
      *v = i;
      t->vflag[i] |= AQ_TOPO_CHAR;
      return AQ_OK;
    }
  for (int32_t e = 0; e < t->ne; e++) {
    double u, dd = aq_grid_seg_dist(p, &t->vxy[2 * t->e_v[2 * e]], &t->vxy[2 * t->e_v[2 * e + 1]], &u);
    if (dd < best) {
      best = dd;
      be = e;
      bu = u;
    }
  }
  if (be < 0 || best > t->tol)
    return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0, "the point %.3f %.3f is on no zone border "
                       "(nearest at %.3g, more than the snap tolerance %g)", x, y, best, t->tol);
  const double *a = &t->vxy[2 * t->e_v[2 * be]], *b = &t->vxy[2 * t->e_v[2 * be + 1]];
  double q[2] = {a[0] + bu * (b[0] - a[0]), a[1] + bu * (b[1] - a[1])};
  int32_t nv = t->nv;
  if (t->nv == t->capv) {
    int32_t nc = 2 * t->capv + 16;
    double *xy = realloc(t->vxy, 2 * (size_t)nc * sizeof *xy);
    if (xy) t->vxy = xy;
    double *sp = xy ? realloc(t->vsp, (size_t)nc * sizeof *sp) : NULL;
    if (sp) t->vsp = sp;
    uint8_t *f = sp ? realloc(t->vflag, (size_t)nc) : NULL;
    if (!f) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (import topology)");
    t->vflag = f;
    t->capv = nc;
  }
  t->vxy[2 * nv] = q[0];
  t->vxy[2 * nv + 1] = q[1];
  t->vsp[nv] = fmin(t->vsp[t->e_v[2 * be]], t->vsp[t->e_v[2 * be + 1]]);
  t->vflag[nv] = AQ_TOPO_CHAR;
  t->nv++;
  aq_status s = split_edge(t, be, nv);
  if (!s) s = aq_topo_edges_(t, d);
  *v = nv;
  return s == AQ_ERR_NOMEM ? aq_diag_set(d, s, NULL, 0, "out of memory (import topology)") : s;
}

/* ---- characteristic vertices and chains -------------------------------- */

static aq_status adjacency(aq_topo *t) {
  free(t->ve_start);
  free(t->ve_e);
  t->ve_start = calloc((size_t)t->nv + 1, sizeof *t->ve_start);
  t->ve_e = malloc(2 * ((size_t)t->ne + 1) * sizeof *t->ve_e);
  if (!t->ve_start || !t->ve_e) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < 2 * t->ne; e++) t->ve_start[t->e_v[e] + 1]++;
  for (int32_t v = 0; v < t->nv; v++) t->ve_start[v + 1] += t->ve_start[v];
  int32_t *fill = malloc(((size_t)t->nv + 1) * sizeof *fill);
  if (!fill) return AQ_ERR_NOMEM;
  memcpy(fill, t->ve_start, (size_t)t->nv * sizeof *fill);
  for (int32_t e = 0; e < t->ne; e++)
    for (int k = 0; k < 2; k++) t->ve_e[fill[t->e_v[2 * e + k]]++] = e;
  free(fill);
  return AQ_OK;
}

/* Walk the chain from characteristic vertex v along edge e into chain_v. */
static void walk(aq_topo *t, int32_t v, int32_t e, uint8_t *used, int32_t *n) {
  t->chain_v[(*n)++] = v;
  for (;;) {
    used[e] = 1;
    int32_t w = t->e_v[2 * e] == v ? t->e_v[2 * e + 1] : t->e_v[2 * e];
    t->chain_v[(*n)++] = w;
    if (t->vflag[w] & AQ_TOPO_CHAR) return;
    int32_t k = t->ve_start[w], f = t->ve_e[k] == e ? t->ve_e[k + 1] : t->ve_e[k];
    v = w;
    e = f;
  }
}

/* A corner of the data at the scale of the mesh: a turn sharper than
 * t->corner_deg between two edges each at least t->corner_len x the
 * spacing long (a digitising zigzag of short edges is no corner). */
static int is_corner(const aq_topo *t, int32_t v) {
  if (t->corner_deg <= 0 || t->ve_start[v + 1] - t->ve_start[v] != 2) return 0;
  int32_t w[2];
  for (int k = 0; k < 2; k++) {
    int32_t e = t->ve_e[t->ve_start[v] + k];
    w[k] = t->e_v[2 * e] == v ? t->e_v[2 * e + 1] : t->e_v[2 * e];
  }
  const double *a = &t->vxy[2 * w[0]], *b = &t->vxy[2 * v], *c = &t->vxy[2 * w[1]];
  double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
  double lmin = t->corner_len * t->vsp[v];
  if (hypot(ux, uy) < lmin || hypot(vx, vy) < lmin) return 0;
  double turn = fabs(atan2(ux * vy - uy * vx, ux * vx + uy * vy)) * 57.29577951308232;
  return turn > t->corner_deg;
}

aq_status aq_topo_finish(aq_topo *t, aq_diag *d) {
  aq_status s = adjacency(t);
  uint8_t *used = s ? NULL : calloc((size_t)t->ne + 1, 1);
  free(t->chain_start);
  free(t->chain_v);
  t->chain_start = malloc(((size_t)t->ne + 2) * sizeof *t->chain_start);
  t->chain_v = malloc(2 * ((size_t)t->ne + 1) * sizeof *t->chain_v);
  if (!used || !t->chain_start || !t->chain_v) {
    free(used);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (import chains)");
  }
  for (int32_t v = 0; v < t->nv; v++)
    if (t->ve_start[v + 1] - t->ve_start[v] != 2 || is_corner(t, v)) t->vflag[v] |= AQ_TOPO_CHAR;
  int32_t n = 0;
  t->nchains = 0;
  for (int pass = 0; pass < 2; pass++) /* pass 1: closed chains with no characteristic vertex */
    for (int32_t e = 0; e < t->ne; e++) {
      if (used[e]) continue;
      int32_t v = t->e_v[2 * e];
      if (!(t->vflag[v] & AQ_TOPO_CHAR) && (t->vflag[t->e_v[2 * e + 1]] & AQ_TOPO_CHAR))
        v = t->e_v[2 * e + 1];
      if (!(t->vflag[v] & AQ_TOPO_CHAR)) {
        if (pass == 0) continue;
        t->vflag[v] |= AQ_TOPO_CHAR;
      }
      t->chain_start[t->nchains++] = n;
      walk(t, v, e, used, &n);
    }
  t->chain_start[t->nchains] = n;
  free(used);
  return AQ_OK;
}

/* ---- paths along the borders ------------------------------------------- */

aq_status aq_topo_path(const aq_topo *t, int32_t v0, int32_t v1, int use, const double *pl,
                       int32_t npl, int32_t **path, int32_t *npath, aq_diag *d) {
  *path = NULL;
  *npath = 0;
  int32_t *stack = malloc(((size_t)t->nv + 1) * sizeof *stack);
  int32_t *it = malloc(((size_t)t->nv + 1) * sizeof *it);
  uint8_t *seen = calloc((size_t)t->nv + 1, 1);
  if (!stack || !it || !seen) {
    free(stack);
    free(it);
    free(seen);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (import paths)");
  }
  int32_t n = 0;
  stack[n] = v0;
  it[n++] = t->ve_start[v0];
  seen[v0] = 1;
  while (n > 0 && stack[n - 1] != v1) { /* depth first, never backwards along the line */
    int32_t v = stack[n - 1];
    if (it[n - 1] >= t->ve_start[v + 1]) {
      n--;
      continue;
    }
    int32_t e = t->ve_e[it[n - 1]++];
    int32_t w = t->e_v[2 * e] == v ? t->e_v[2 * e + 1] : t->e_v[2 * e];
    if (t->e_use[e] != use || seen[w]) continue;
    const double *a = &t->vxy[2 * v], *b = &t->vxy[2 * w];
    double m[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])}, sa, sb;
    nearest_on(a, pl, npl, &sa);
    if (nearest_on(b, pl, npl, &sb) > t->tol || nearest_on(m, pl, npl, NULL) > t->tol ||
        sb < sa - t->tol)
      continue;
    seen[w] = 1;
    stack[n] = w;
    it[n++] = t->ve_start[w];
  }
  free(it);
  free(seen);
  if (n == 0) {
    free(stack);
    return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0, "no path along the borders");
  }
  *path = stack;
  *npath = n;
  return AQ_OK;
}
