/* aq_import_cut_ring.c -- a zone's outer ring split in two along a river
 * and the import data's arrays rebuilt with the two pieces
 * (aq_import_cut_internal.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_import_cut_internal.h"
#include "aq_import_grid.h"

#define P aq_cut_P
#define push aq_cut_push_

int aq_cut_push_(dbuf *b, double x, double y, int two) {
  if (b->n + 2 > b->cap) {
    int32_t nc = b->cap ? 2 * b->cap : 64;
    double *na = realloc(b->a, (size_t)nc * sizeof *na);
    if (!na) return 1;
    b->a = na;
    b->cap = nc;
  }
  b->a[b->n++] = x;
  if (two) b->a[b->n++] = y;
  return 0;
}

/* Where q sits on the outer ring r: *edge (from vertex edge to the next),
 * *u along it; snapped to a vertex within tol (u = 0). */
static void locate(const aq_import_data *g, int32_t r, const double *q, double tol, int32_t *edge,
                   double *u) {
  int32_t k0 = g->ring_start[r], k1 = g->ring_start[r + 1], n = k1 - k0;
  double best = INFINITY;
  for (int32_t k = 0; k < n; k++) {
    double uu, dd = aq_grid_seg_dist(q, P(g, k0 + k), P(g, k0 + (k + 1) % n), &uu);
    if (dd < best) {
      best = dd;
      *edge = k;
      *u = uu;
    }
  }
  const double *a = P(g, k0 + *edge), *b = P(g, k0 + (*edge + 1) % n);
  double len = hypot(b[0] - a[0], b[1] - a[1]);
  if (*u * len <= tol) *u = 0;
  else if ((1 - *u) * len <= tol) {
    *edge = (*edge + 1) % n;
    *u = 0;
  }
}


/* The outer ring of part p with A and B inserted, then split at them into
 * ring1 (A .. B along the ring, back along the river's chain) and ring2. */
int aq_cut_split_ring_(cutter *c, int32_t p, const double *A, const double *B, const double *chain,
                      int32_t nch) {
  const aq_import_data *g = &c->st->data;
  int32_t r = g->part_ring_start[p], k0 = g->ring_start[r], n = g->ring_start[r + 1] - k0;
  int32_t ea, eb, ia = -1, ib = -1;
  double ua, ub;
  locate(g, r, A, c->tol, &ea, &ua);
  locate(g, r, B, c->tol, &eb, &ub);
  dbuf *w = &c->work;
  w->n = 0;
  for (int32_t k = 0; k < n; k++) {
    if (push(w, P(g, k0 + k)[0], P(g, k0 + k)[1], 1)) return -1;
    if (k == ea && ua == 0) ia = w->n / 2 - 1;
    if (k == eb && ub == 0) ib = w->n / 2 - 1;
    /* A and B inside this edge, in their order along it */
    int has_a = k == ea && ua > 0, has_b = k == eb && ub > 0;
    int b_first = has_a && has_b && ub < ua;
    for (int j = 0; j < 2; j++) {
      int take_a = (j == 0) != b_first;
      if (take_a ? !has_a : !has_b) continue;
      const double *q = take_a ? A : B;
      if (push(w, q[0], q[1], 1)) return -1;
      *(take_a ? &ia : &ib) = w->n / 2 - 1;
    }
  }
  if (ia == ib) return 1;
  int32_t m = w->n / 2;
  c->ring1.n = c->ring2.n = 0;
  for (int32_t k = ia;; k = (k + 1) % m) {
    if (push(&c->ring1, w->a[2 * k], w->a[2 * k + 1], 1)) return -1;
    if (k == ib) break;
  }
  for (int32_t i = nch - 1; i >= 0; i--)
    if (push(&c->ring1, chain[2 * i], chain[2 * i + 1], 1)) return -1;
  for (int32_t k = ib;; k = (k + 1) % m) {
    if (push(&c->ring2, w->a[2 * k], w->a[2 * k + 1], 1)) return -1;
    if (k == ia) break;
  }
  for (int32_t i = 0; i < nch; i++)
    if (push(&c->ring2, chain[2 * i], chain[2 * i + 1], 1)) return -1;
  return 0;
}

double aq_cut_area2_(const dbuf *b) {
  double a = 0;
  int32_t n = b->n / 2;
  for (int32_t k = 0; k < n; k++) {
    const double *p = &b->a[2 * k], *q = &b->a[2 * ((k + 1) % n)];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

static int in_ring(const dbuf *b, const double *q) {
  int in = 0;
  int32_t n = b->n / 2;
  for (int32_t k = 0, j = n - 1; k < n; j = k++) {
    const double *a = &b->a[2 * k], *c = &b->a[2 * j];
    if ((a[1] > q[1]) != (c[1] > q[1]) && q[0] < (c[0] - a[0]) * (q[1] - a[1]) / (c[1] - a[1]) + a[0])
      in = !in;
  }
  return in;
}

/* Insert a copy of slot p at p + 1 in an array of n elements of size es. */
static int dup_slot(void **a, size_t es, int32_t n, int32_t p) {
  char *na = realloc(*a, (size_t)(n + 2) * es);
  if (!na) return 1;
  memmove(na + (size_t)(p + 2) * es, na + (size_t)(p + 1) * es, (size_t)(n - p - 1) * es);
  memcpy(na + (size_t)(p + 1) * es, na + (size_t)p * es, es);
  *a = na;
  return 0;
}

static char *dup_str(const char *s) {
  char *t = s ? malloc(strlen(s) + 1) : NULL;
  if (t) strcpy(t, s);
  return t;
}

/* Part p becomes ring1 (with the holes inside it) and, at p + 1, ring2
 * (with the other holes), same material, spacing and feature id. */
aq_status aq_cut_replace_part_(cutter *c, int32_t p) {
  aq_import_state *st = c->st;
  aq_import_data *g = &st->data;
  int32_t n = g->nparts;
  if (dup_slot((void **)&g->part_fid, sizeof *g->part_fid, n, p) ||
      dup_slot((void **)&g->part_spacing, sizeof *g->part_spacing, n, p) ||
      dup_slot((void **)&g->part_material, sizeof *g->part_material, n, p) ||
      dup_slot((void **)&g->part_name, sizeof *g->part_name, n, p) ||
      dup_slot((void **)&st->part_spacing, sizeof *st->part_spacing, n, p) ||
      dup_slot((void **)&st->part_name, sizeof *st->part_name, n, p) ||
      dup_slot((void **)&c->group, sizeof *c->group, n, p))
    return AQ_ERR_NOMEM;
  g->part_name[p + 1] = dup_str(g->part_name[p]);
  st->part_name[p + 1] = dup_str(st->part_name[p]);
  if ((g->part_name[p] && !g->part_name[p + 1]) || !st->part_name[p + 1]) return AQ_ERR_NOMEM;
  if (c->group[p] < 0) c->group[p] = c->group[p + 1] = p;
  /* the rings, rebuilt */
  int32_t r0 = g->part_ring_start[p], r1 = g->part_ring_start[p + 1];
  int32_t *rs = malloc(((size_t)g->nrings + 2) * sizeof *rs);
  int32_t *prs = malloc(((size_t)n + 2) * sizeof *prs);
  dbuf xy = {0};
  if (!rs || !prs) {
    free(rs);
    free(prs);
    return AQ_ERR_NOMEM;
  }
  int32_t nr = 0, fail = 0;
#define RING_FROM(ptr, cnt)                                                   \
  do {                                                                        \
    rs[nr++] = xy.n / 2;                                                      \
    for (int32_t i_ = 0; i_ < (cnt) && !fail; i_++)                           \
      fail = push(&xy, (ptr)[2 * i_], (ptr)[2 * i_ + 1], 1);                  \
  } while (0)
  for (int32_t q = 0; q < n && !fail; q++) {
    if (q != p) {
      prs[q < p ? q : q + 1] = nr;
      for (int32_t r = g->part_ring_start[q]; r < g->part_ring_start[q + 1]; r++)
        RING_FROM(P(g, g->ring_start[r]), g->ring_start[r + 1] - g->ring_start[r]);
      continue;
    }
    for (int side = 0; side < 2; side++) {
      const dbuf *outer = side ? &c->ring2 : &c->ring1;
      prs[p + side] = nr;
      RING_FROM(outer->a, outer->n / 2);
      for (int32_t r = r0 + 1; r < r1; r++)
        if (in_ring(&c->ring1, P(g, g->ring_start[r])) == !side)
          RING_FROM(P(g, g->ring_start[r]), g->ring_start[r + 1] - g->ring_start[r]);
    }
  }
#undef RING_FROM
  rs[nr] = xy.n / 2;
  prs[n + 1] = nr;
  if (fail) {
    free(rs);
    free(prs);
    free(xy.a);
    return AQ_ERR_NOMEM;
  }
  free(g->ring_start);
  free(g->part_ring_start);
  free(g->xy);
  g->ring_start = rs;
  g->part_ring_start = prs;
  g->xy = xy.a;
  g->nrings = nr;
  g->nparts = n + 1;
  return AQ_OK;
}
