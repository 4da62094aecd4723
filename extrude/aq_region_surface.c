/* aq_region_surface.c -- region boundary surfaces as closed manifold
 * pieces for the TetGen volume check (see aq_region_surface_internal.h). */
#include "aq_region_surface_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_faces_internal.h"

static double triple(const double a[3], const double b[3], const double c[3]) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

static aq_status nomem(aq_diag *d) {
  return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (volume check)");
}

/* Grow *p (elements of size sz) to hold n.  AQ_ERR_NOMEM. */
static aq_status grow(void **p, int64_t *cap, int64_t n, size_t sz) {
  if (n <= *cap) return AQ_OK;
  int64_t c = *cap ? *cap : 1024;
  while (c < n) c *= 2;
  void *q = realloc(*p, (size_t)c * sz);
  if (!q) return AQ_ERR_NOMEM;
  *p = q;
  *cap = c;
  return AQ_OK;
}

/* ------------------------------------------------------------------------ */
/* Welding and boundary faces                                                */
/* ------------------------------------------------------------------------ */

typedef struct wkey { double x, y, z; int32_t i; } wkey;

static int cmp_wkey(const void *a, const void *b) {
  const wkey *p = a, *q = b;
  if (p->x != q->x) return p->x < q->x ? -1 : 1;
  if (p->y != q->y) return p->y < q->y ? -1 : 1;
  if (p->z != q->z) return p->z < q->z ? -1 : 1;
  return (p->i > q->i) - (p->i < q->i);
}

static aq_status weld_nodes(const aq_mesh3d *m, aq_region_faces *f, aq_diag *d) {
  size_t n = (size_t)m->nnodes;
  wkey *k = malloc(sizeof *k * (n ? n : 1));
  f->weld = malloc(sizeof(int32_t) * (n ? n : 1));
  if (!k || !f->weld) {
    free(k);
    return nomem(d);
  }
  for (size_t i = 0; i < n; i++)
    k[i] = (wkey){m->xyz[3 * i], m->xyz[3 * i + 1], m->xyz[3 * i + 2], (int32_t)i};
  qsort(k, n, sizeof *k, cmp_wkey);
  for (size_t i = 0, first = 0; i < n; i++) {
    if (i > 0 && (k[i].x != k[i - 1].x || k[i].y != k[i - 1].y || k[i].z != k[i - 1].z))
      first = i;
    f->weld[k[i].i] = k[first].i;
    if (first != i) f->nwelded++;
  }
  free(k);
  return AQ_OK;
}

typedef struct scan_ctx {
  aq_region_faces *f;
  int64_t cap;
  int nomem;
} scan_ctx;

/* Face visitor: keep faces with no neighbour or a neighbour of another
 * material (one entry per side). */
static int collect_boundary(void *ctx, int64_t s, int64_t other) {
  scan_ctx *c = ctx;
  aq_region_faces *f = c->f;
  const int32_t *mat = f->m->material;
  if (other >= 0 && mat[s / 6] == mat[other / 6]) return 0;
  if (grow((void **)&f->slot, &c->cap, f->n + 2, sizeof(int64_t)) != AQ_OK) {
    c->nomem = 1;
    return 1;
  }
  f->slot[f->n++] = s;
  if (other >= 0) f->slot[f->n++] = other;
  return 0;
}

aq_status aq_region_faces_build(const aq_mesh3d *m, aq_region_faces *f, aq_diag *d) {
  memset(f, 0, sizeof *f);
  f->m = m;
  aq_status st = weld_nodes(m, f, d);
  if (st != AQ_OK) return st;
  scan_ctx c = {f, 0, 0};
  st = aq_faces_scan(m, collect_boundary, &c, d);
  if (c.nomem) st = nomem(d);
  if (st != AQ_OK) aq_region_faces_free(f);
  return st;
}

void aq_region_faces_free(aq_region_faces *f) {
  if (!f) return;
  free(f->weld);
  free(f->slot);
  memset(f, 0, sizeof *f);
}

/* ------------------------------------------------------------------------ */
/* The region's faces over welded points, interior pairs cancelled           */
/* ------------------------------------------------------------------------ */

typedef struct rface {
  int32_t v[4]; /* welded nodes, cyclic order as in the cell          */
  int32_t k[4]; /* the same sorted (-1 padded): the face's identity   */
  int n;
  int alive;
} rface;

static int cmp_rface(const void *a, const void *b) {
  const rface *p = a, *q = b;
  if (p->n != q->n) return p->n - q->n;
  for (int j = 0; j < 4; j++)
    if (p->k[j] != q->k[j]) return p->k[j] < q->k[j] ? -1 : 1;
  return 0;
}

/* 1 if cycle b (n nodes, same set as a) runs opposite to cycle a. */
static int opposite(const int32_t *a, const int32_t *b, int n) {
  int i = 0;
  while (i < n && a[i] != b[0]) i++;
  if (i == n) return 0;
  for (int j = 1; j < n; j++)
    if (a[(i - j + n) % n] != b[j]) return 0;
  return 1;
}

/* Load the region's faces over welded nodes (repeated nodes dropped: a
 * face with fewer than 3 left has no area) and cancel opposite pairs.
 * Out: *out (caller frees), *nf. */
static aq_status region_faces(const aq_region_faces *f, int32_t mat, rface **out, int64_t *nf,
                              aq_diag *d) {
  const aq_mesh3d *m = f->m;
  int64_t n = 0;
  rface *r = malloc(sizeof *r * (size_t)(f->n ? f->n : 1));
  if (!r) return nomem(d);
  for (int64_t i = 0; i < f->n; i++) {
    if (m->material[f->slot[i] / 6] != mat) continue;
    int32_t v[4];
    int nv = aq_faces_nodes(m, f->slot[i], v), k = 0;
    rface *q = &r[n];
    for (int j = 0; j < nv; j++) {
      int32_t w = f->weld[v[j]];
      if (k == 0 || (q->v[k - 1] != w && (j + 1 < nv || q->v[0] != w))) q->v[k++] = w;
    }
    if (k < 3) continue;
    q->n = k;
    q->alive = 1;
    for (int j = 0; j < 4; j++) q->k[j] = j < k ? q->v[j] : INT32_MAX;
    for (int a = 1; a < k; a++) /* insertion sort of at most 4 */
      for (int b = a; b > 0 && q->k[b - 1] > q->k[b]; b--) {
        int32_t t = q->k[b];
        q->k[b] = q->k[b - 1];
        q->k[b - 1] = t;
      }
    n++;
  }
  qsort(r, (size_t)n, sizeof *r, cmp_rface);
  for (int64_t i = 0, j; i < n; i = j) {
    for (j = i + 1; j < n && cmp_rface(&r[i], &r[j]) == 0; j++) {
    }
    for (int64_t a = i; a < j; a++)
      for (int64_t b = a + 1; b < j && r[a].alive; b++)
        if (r[b].alive && opposite(r[a].v, r[b].v, r[a].n)) r[a].alive = r[b].alive = 0;
  }
  *out = r;
  *nf = n;
  return AQ_OK;
}

/* ------------------------------------------------------------------------ */
/* Triangles                                                                 */
/* ------------------------------------------------------------------------ */

/* Points and triangles of the region before the split into pieces. */
typedef struct soup {
  double *xyz;
  int32_t *tri;
  int64_t np, nt, cap_p, cap_t;
} soup;

/* Append point x; *index gets its number.  AQ_ERR_NOMEM. */
static aq_status soup_point(soup *S, const double *x, int32_t *index) {
  if (grow((void **)&S->xyz, &S->cap_p, S->np + 1, 3 * sizeof(double)) != AQ_OK)
    return AQ_ERR_NOMEM;
  memcpy(S->xyz + 3 * S->np, x, 3 * sizeof(double));
  *index = (int32_t)S->np++;
  return AQ_OK;
}

/* Append triangle (a, b, c).  AQ_ERR_NOMEM. */
static aq_status soup_tri(soup *S, int32_t a, int32_t b, int32_t c) {
  if (grow((void **)&S->tri, &S->cap_t, S->nt + 1, 3 * sizeof(int32_t)) != AQ_OK)
    return AQ_ERR_NOMEM;
  int32_t *t = S->tri + 3 * S->nt++;
  t[0] = a, t[1] = b, t[2] = c;
  return AQ_OK;
}

/* 1 if quad a, b, c, e is not planar to 1e-12 relative to its size. */
static int nonplanar(const double *a, const double *b, const double *c, const double *e) {
  double u[3], v[3], w[3], s = 0.0;
  for (int k = 0; k < 3; k++) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = e[k] - a[k];
    s = fmax(s, fmax(fabs(u[k]), fmax(fabs(v[k]), fabs(w[k]))));
  }
  return fabs(triple(u, v, w)) > 1e-12 * s * s * s;
}

/* One live face as triangles; local[] maps welded nodes to soup points.
 * AQ_ERR_NOMEM. */
static aq_status face_tris(const aq_mesh3d *m, const rface *f, int32_t *local, soup *S,
                     int64_t *nonplanar_count) {
  int32_t q[4];
  aq_status st = AQ_OK;
  for (int j = 0; j < f->n && st == AQ_OK; j++) {
    if (local[f->v[j]] < 0) st = soup_point(S, m->xyz + 3 * (size_t)f->v[j], &local[f->v[j]]);
    q[j] = local[f->v[j]];
  }
  if (st != AQ_OK) return st;
  if (f->n == 3) return soup_tri(S, q[0], q[1], q[2]);
  const double *a = m->xyz + 3 * (size_t)f->v[0], *b = m->xyz + 3 * (size_t)f->v[1];
  const double *c = m->xyz + 3 * (size_t)f->v[2], *e = m->xyz + 3 * (size_t)f->v[3];
  if (!nonplanar(a, b, c, e)) { /* planar: two triangles are exact */
    st = soup_tri(S, q[0], q[1], q[2]);
    return st == AQ_OK ? soup_tri(S, q[0], q[2], q[3]) : st;
  }
  (*nonplanar_count)++;
  /* The fan around the vertex average bounds exactly the volume of the
   * bilinear face: with the origin at a, A = b-a, B = e-a, C = a-b+c-e,
   * both fluxes of x equal -det(A, B, C)/4. */
  double mid[3];
  for (int k = 0; k < 3; k++) mid[k] = 0.25 * (a[k] + b[k] + c[k] + e[k]);
  int32_t ic = -1;
  st = soup_point(S, mid, &ic);
  for (int j = 0; j < 4 && st == AQ_OK; j++) st = soup_tri(S, q[j], q[(j + 1) & 3], ic);
  return st;
}

/* ------------------------------------------------------------------------ */
/* Pieces                                                                    */
/* ------------------------------------------------------------------------ */

static int32_t uf_find(int32_t *par, int32_t x) {
  while (par[x] != x) x = par[x] = par[par[x]];
  return x;
}

static void uf_join(int32_t *par, int32_t a, int32_t b) {
  a = uf_find(par, a), b = uf_find(par, b);
  if (a != b) par[a > b ? a : b] = a < b ? a : b;
}

/* A triangle's use of an edge: lo < hi are the points, fwd = 1 if the
 * triangle runs lo -> hi. */
typedef struct hedge { int32_t lo, hi, t, fwd; } hedge;

static int cmp_hedge(const void *a, const void *b) {
  const hedge *p = a, *q = b;
  if (p->lo != q->lo) return p->lo < q->lo ? -1 : 1;
  if (p->hi != q->hi) return p->hi < q->hi ? -1 : 1;
  return (p->t > q->t) - (p->t < q->t);
}

typedef struct around { double angle; int32_t t, fwd; } around;

static int cmp_around(const void *a, const void *b) {
  const around *p = a, *q = b;
  return (p->angle > q->angle) - (p->angle < q->angle);
}

/* Pair the triangles h[0..n) around one edge with more than two of them
 * (see the header): sort by angle about lo -> hi and join each forward
 * triangle with the backward one before it.  0 if they do not alternate. */
static int32_t third_point(const int32_t *t, int32_t lo, int32_t hi) {
  for (int k = 0; k < 2; k++)
    if (t[k] != lo && t[k] != hi) return t[k];
  return t[2];
}

/* Component of (point c - p) perpendicular to u (uu = |u|^2). */
static void perp(const double *xyz, int32_t c, const double *p, const double *u, double uu,
                 double w[3]) {
  double wu = 0;
  for (int k = 0; k < 3; k++) w[k] = xyz[3 * (size_t)c + k] - p[k], wu += w[k] * u[k];
  for (int k = 0; k < 3; k++) w[k] -= wu / uu * u[k];
}

static int pair_around(const soup *S, const hedge *h, int n, around *buf, int32_t *par) {
  const double *p = S->xyz + 3 * (size_t)h[0].lo, *q = S->xyz + 3 * (size_t)h[0].hi;
  double u[3], e1[3], e2[3], uu = 0;
  for (int k = 0; k < 3; k++) u[k] = q[k] - p[k], uu += u[k] * u[k];
  perp(S->xyz, third_point(S->tri + 3 * (size_t)h[0].t, h[0].lo, h[0].hi), p, u, uu, e1);
  e2[0] = u[1] * e1[2] - u[2] * e1[1];
  e2[1] = u[2] * e1[0] - u[0] * e1[2];
  e2[2] = u[0] * e1[1] - u[1] * e1[0];
  for (int i = 0; i < n; i++) {
    double w[3];
    perp(S->xyz, third_point(S->tri + 3 * (size_t)h[i].t, h[i].lo, h[i].hi), p, u, uu, w);
    double x = w[0] * e1[0] + w[1] * e1[1] + w[2] * e1[2];
    double y = w[0] * e2[0] + w[1] * e2[1] + w[2] * e2[2];
    buf[i] = (around){i == 0 ? 0.0 : atan2(y, x), h[i].t, h[i].fwd};
  }
  qsort(buf, (size_t)n, sizeof *buf, cmp_around);
  for (int i = 0; i < n; i++) {
    const around *prev = &buf[(i + n - 1) % n];
    if (buf[i].fwd == prev->fwd) return 0;
    if (buf[i].fwd) uf_join(par, buf[i].t, prev->t);
  }
  return 1;
}

/* Join the triangles of S across every edge into pieces (par[]). */
static aq_status join_edges(const soup *S, int32_t *par, int32_t *nonmanifold, aq_diag *d) {
  hedge *h = malloc(sizeof *h * (size_t)(3 * S->nt + 1));
  around *buf = malloc(sizeof *buf * (size_t)(3 * S->nt + 1));
  if (!h || !buf) {
    free(h), free(buf);
    return nomem(d);
  }
  for (int64_t t = 0; t < S->nt; t++)
    for (int k = 0; k < 3; k++) {
      int32_t a = S->tri[3 * t + k], b = S->tri[3 * t + (k + 1) % 3];
      h[3 * t + k] = (hedge){a < b ? a : b, a < b ? b : a, (int32_t)t, a < b};
    }
  qsort(h, (size_t)(3 * S->nt), sizeof *h, cmp_hedge);
  aq_status st = AQ_OK;
  for (int64_t i = 0, j; i < 3 * S->nt && st == AQ_OK; i = j) {
    for (j = i + 1; j < 3 * S->nt && h[j].lo == h[i].lo && h[j].hi == h[i].hi; j++) {
    }
    int n = (int)(j - i), ok;
    if (n == 2) {
      ok = h[i].fwd != h[i + 1].fwd;
      if (ok) uf_join(par, h[i].t, h[i + 1].t);
    } else {
      ok = n % 2 == 0 && pair_around(S, h + i, n, buf, par);
      (*nonmanifold)++;
    }
    if (!ok)
      st = aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0,
                       "region surface is not a solid's boundary: %d triangles on one edge "
                       "do not alternate in direction", n);
  }
  free(h);
  free(buf);
  return st;
}

/* Lay the soup out piece by piece (par[] final), each piece with its own
 * points numbered from 0, and its sign. */
static aq_status lay_out(const soup *S, int32_t *par, aq_region_pieces *p, aq_diag *d) {
  int32_t nt = (int32_t)S->nt, np = 0;
  int32_t *id = malloc(sizeof(int32_t) * (size_t)(nt + 1)); /* piece of a root */
  int32_t *order = malloc(sizeof(int32_t) * (size_t)(nt + 1));
  int32_t *mark = malloc(sizeof(int32_t) * (size_t)(S->np + 1));
  if (!id || !order || !mark) goto oom;
  p->npieces = 0;
  for (int32_t t = 0; t < nt; t++) id[t] = -1;
  for (int32_t t = 0; t < nt; t++) {
    int32_t r = uf_find(par, t);
    if (id[r] < 0) id[r] = p->npieces++;
  }
  size_t nq = (size_t)p->npieces + 1;
  free(p->pt_start), free(p->tri_start), free(p->sign), free(p->tri), free(p->xyz);
  p->pt_start = calloc(nq, sizeof(int32_t));
  p->tri_start = calloc(nq, sizeof(int32_t));
  p->sign = calloc(nq, 1);
  p->tri = malloc(sizeof(int32_t) * 3 * (size_t)(nt + 1));
  p->xyz = malloc(sizeof(double) * 3 * (size_t)(3 * nt + 1)); /* at most 3 points a triangle */
  if (!p->pt_start || !p->tri_start || !p->sign || !p->tri || !p->xyz) goto oom;
  for (int32_t t = 0; t < nt; t++) p->tri_start[id[uf_find(par, t)] + 1]++;
  for (int32_t k = 0; k < p->npieces; k++) p->tri_start[k + 1] += p->tri_start[k];
  memcpy(order, p->tri_start, sizeof(int32_t) * (size_t)p->npieces);
  for (int32_t t = 0; t < nt; t++) {
    int32_t k = id[uf_find(par, t)];
    p->tri[3 * (size_t)order[k]] = t; /* triangle index for now */
    order[k]++;
  }
  for (int64_t i = 0; i < S->np; i++) mark[i] = -1;
  p->signed_volume = 0;
  for (int32_t k = 0; k < p->npieces; k++) {
    p->pt_start[k] = np;
    int32_t base = np;
    double vol = 0;
    for (int32_t j = p->tri_start[k]; j < p->tri_start[k + 1]; j++) {
      const int32_t *src = S->tri + 3 * (size_t)p->tri[3 * (size_t)j];
      int32_t v[3];
      for (int c = 0; c < 3; c++) {
        if (mark[src[c]] < base) { /* first use in this piece */
          mark[src[c]] = np;
          memcpy(p->xyz + 3 * (size_t)np++, S->xyz + 3 * (size_t)src[c], 3 * sizeof(double));
        }
        v[c] = mark[src[c]];
      }
      double a[3][3];
      for (int c = 0; c < 3; c++)
        for (int e = 0; e < 3; e++) a[c][e] = p->xyz[3 * (size_t)v[c] + e] - p->xyz[3 * (size_t)base + e];
      vol += triple(a[0], a[1], a[2]) / 6.0;
      for (int c = 0; c < 3; c++) p->tri[3 * (size_t)j + c] = v[c] - base;
    }
    p->sign[k] = vol >= 0 ? 1 : -1;
    p->signed_volume += vol;
  }
  p->pt_start[p->npieces] = np;
  free(id), free(order), free(mark);
  return AQ_OK;
oom:
  free(id), free(order), free(mark);
  return nomem(d);
}

aq_status aq_region_pieces_build(const aq_region_faces *f, int32_t mat, aq_region_pieces *p,
                                 aq_diag *d) {
  const aq_mesh3d *m = f->m;
  rface *rf = NULL;
  int64_t nf = 0;
  soup S = {0};
  int32_t *local = NULL, *par = NULL;
  p->nonplanar = 0;
  p->nonmanifold_edges = 0;
  aq_status st = region_faces(f, mat, &rf, &nf, d);
  if (st != AQ_OK) return st;
  local = malloc(sizeof(int32_t) * (size_t)(m->nnodes > 0 ? m->nnodes : 1));
  if (!local) goto oom;
  for (int32_t i = 0; i < m->nnodes; i++) local[i] = -1;
  for (int64_t i = 0; i < nf; i++)
    if (rf[i].alive && face_tris(m, &rf[i], local, &S, &p->nonplanar) != AQ_OK) goto oom;
  if (S.nt >= INT32_MAX / 3 || S.np >= INT32_MAX / 3) {
    st = aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "region surface too large for the volume check");
    goto done;
  }
  par = malloc(sizeof(int32_t) * (size_t)(S.nt + 1));
  if (!par) goto oom;
  for (int32_t t = 0; t < (int32_t)S.nt; t++) par[t] = t;
  st = join_edges(&S, par, &p->nonmanifold_edges, d);
  if (st == AQ_OK) st = lay_out(&S, par, p, d);
  goto done;
oom:
  st = nomem(d);
done:
  free(rf);
  free(local);
  free(par);
  free(S.xyz);
  free(S.tri);
  return st;
}

void aq_region_pieces_free(aq_region_pieces *p) {
  if (!p) return;
  free(p->xyz);
  free(p->tri);
  free(p->pt_start);
  free(p->tri_start);
  free(p->sign);
  memset(p, 0, sizeof *p);
}
