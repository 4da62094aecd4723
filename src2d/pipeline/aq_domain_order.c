/* aq_domain_order.c -- the canonical domain order and the permutations
 * that apply it and undo it (see aq_domain_order.h). */
#include "aq_domain_order.h"

#include <stdlib.h>
#include <string.h>

typedef struct pkey { double x, y; } pkey;

static int cmp_pkey(const pkey *a, const pkey *b) {
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  if (a->y != b->y) return a->y < b->y ? -1 : 1;
  return 0;
}

static int cmp_pkey_q(const void *a, const void *b) { return cmp_pkey(a, b); }

/* Domain keys: CSR of sorted points. */
typedef struct keys { int32_t *start; pkey *k; } keys;

static int cmp_domains(const keys *K, int32_t a, int32_t b) {
  int32_t na = K->start[a + 1] - K->start[a], nb = K->start[b + 1] - K->start[b];
  for (int32_t i = 0; i < na && i < nb; i++) {
    int c = cmp_pkey(&K->k[K->start[a] + i], &K->k[K->start[b] + i]);
    if (c) return c;
  }
  if (na != nb) return na < nb ? -1 : 1;
  return a < b ? -1 : (a > b); /* (never reached on a valid model) */
}

/* Merge sort of v[0..n) by cmp_domains (qsort has no context argument). */
static void msort(const keys *K, int32_t *v, int32_t *tmp, int32_t n) {
  if (n < 2) return;
  int32_t h = n / 2;
  msort(K, v, tmp, h);
  msort(K, v + h, tmp, n - h);
  int32_t i = 0, j = h, w = 0;
  while (i < h && j < n) tmp[w++] = cmp_domains(K, v[i], v[j]) <= 0 ? v[i++] : v[j++];
  while (i < h) tmp[w++] = v[i++];
  while (j < n) tmp[w++] = v[j++];
  memcpy(v, tmp, (size_t)n * sizeof *v);
}

aq_status aq_domain_canonical_order(const aq_model *m, int32_t *order) {
  int32_t nd = m->ndomains;
  keys K;
  K.start = malloc(((size_t)nd + 1) * sizeof *K.start);
  K.k = malloc(((size_t)m->loop_start[m->nloops] + 1) * sizeof *K.k);
  int32_t *tmp = malloc(((size_t)nd + 1) * sizeof *tmp);
  if (!K.start || !K.k || !tmp) {
    free(K.start); free(K.k); free(tmp);
    return AQ_ERR_NOMEM;
  }
  int32_t w = 0;
  for (int32_t dom = 0; dom < nd; dom++) {
    K.start[dom] = w;
    int32_t a = m->loop_start[m->domain_loop_start[dom]], b = m->loop_start[m->domain_loop_start[dom + 1]];
    for (int32_t i = a; i < b; i++) {
      const double *x = m->point_xy + 2 * m->loop_pts[i];
      K.k[w++] = (pkey){x[0], x[1]};
    }
    qsort(K.k + K.start[dom], (size_t)(w - K.start[dom]), sizeof *K.k, cmp_pkey_q);
    order[dom] = dom;
  }
  K.start[nd] = w;
  msort(&K, order, tmp, nd);
  free(K.start); free(K.k); free(tmp);
  return AQ_OK;
}

void aq_model_canonical_loop_starts(aq_model *m) {
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t *v = m->loop_pts + m->loop_start[l], n = m->loop_start[l + 1] - m->loop_start[l], k0 = 0;
    for (int32_t k = 1; k < n; k++) {
      const double *a = m->point_xy + 2 * v[k], *b = m->point_xy + 2 * v[k0];
      if (cmp_pkey(&(pkey){a[0], a[1]}, &(pkey){b[0], b[1]}) < 0) k0 = k;
    }
    /* rotate left by k0: three reversals */
    for (int pass = 0; pass < 3 && k0 > 0; pass++) {
      int32_t lo = pass == 0 ? 0 : pass == 1 ? k0 : 0, hi = pass == 0 ? k0 - 1 : pass == 1 ? n - 1 : n - 1;
      for (; lo < hi; lo++, hi--) { int32_t t = v[lo]; v[lo] = v[hi]; v[hi] = t; }
    }
  }
}

void aq_domain_order_invert(const int32_t *order, int32_t n, int32_t *inv) {
  for (int32_t k = 0; k < n; k++) inv[order[k]] = k;
}

/* Loops regrouped in the new domain order: CSR loop_start/loop_nodes (or
 * loop_pts) with per-loop arrays moved along.  dls: domain_loop_start.
 * Per-loop payloads: one int32 and one int8 array (either may be NULL). */
typedef struct loops_view {
  int32_t *dls, *start, *items;
  int32_t *per32;
  int8_t *per8;
} loops_view;

static aq_status permute_loops(loops_view v, int32_t nd, const int32_t *order) {
  int32_t nl = v.dls[nd], nit = v.start[nl];
  int32_t *dls = malloc(((size_t)nd + 1) * sizeof *dls), *st = malloc(((size_t)nl + 1) * sizeof *st);
  int32_t *it = malloc(((size_t)nit + 1) * sizeof *it), *p32 = malloc(((size_t)nl + 1) * 3 * sizeof *p32);
  int8_t *p8 = malloc((size_t)nl + 1);
  if (!dls || !st || !it || !p32 || !p8) {
    free(dls); free(st); free(it); free(p32); free(p8);
    return AQ_ERR_NOMEM;
  }
  int32_t l2 = 0, w = 0;
  for (int32_t k = 0; k < nd; k++) {
    int32_t dom = order[k];
    dls[k] = l2;
    for (int32_t l = v.dls[dom]; l < v.dls[dom + 1]; l++, l2++) {
      st[l2] = w;
      for (int32_t i = v.start[l]; i < v.start[l + 1]; i++) it[w++] = v.items[i];
      if (v.per32) p32[l2] = v.per32[l];
      if (v.per8) p8[l2] = v.per8[l];
    }
  }
  dls[nd] = l2;
  st[nl] = w;
  memcpy(v.dls, dls, ((size_t)nd + 1) * sizeof *dls);
  memcpy(v.start, st, ((size_t)nl + 1) * sizeof *st);
  memcpy(v.items, it, (size_t)nit * sizeof *it);
  for (int32_t l = 0; l < nl; l++) {
    if (v.per32) v.per32[l] = p32[l];
    if (v.per8) v.per8[l] = p8[l];
  }
  free(dls); free(st); free(it); free(p32); free(p8);
  return AQ_OK;
}

/* Apply new index newi[old] to an array of n domain references (-1 kept). */
static void renumber(int32_t *v, int32_t n, const int32_t *newi) {
  for (int32_t i = 0; v && i < n; i++)
    if (v[i] >= 0) v[i] = newi[v[i]];
}

/* Move per-domain values: out[k] = in[order[k]], for elements of `size` bytes. */
aq_status aq_domain_permute_values(void *base, size_t size, int32_t nd, const int32_t *order) {
  char *tmp = malloc(size * ((size_t)nd + 1)), *b = base;
  if (!tmp) return AQ_ERR_NOMEM;
  for (int32_t k = 0; k < nd; k++) memcpy(tmp + size * (size_t)k, b + size * (size_t)order[k], size);
  memcpy(b, tmp, size * (size_t)nd);
  free(tmp);
  return AQ_OK;
}

aq_status aq_model_permute_domains(aq_model *m, const int32_t *order) {
  int32_t nd = m->ndomains;
  int32_t *newi = malloc(((size_t)nd + 1) * sizeof *newi);
  if (!newi) return AQ_ERR_NOMEM;
  aq_domain_order_invert(order, nd, newi);
  loops_view v = {m->domain_loop_start, m->loop_start, m->loop_pts, m->loop_line, NULL};
  aq_status s = permute_loops(v, nd, order);
  if (!s) s = aq_domain_permute_values(m->domain_name, sizeof *m->domain_name, nd, order);
  if (!s) s = aq_domain_permute_values(m->domain_material, sizeof *m->domain_material, nd, order);
  if (!s) s = aq_domain_permute_values(m->domain_line, sizeof *m->domain_line, nd, order);
  if (!s) renumber(m->well_domain, m->nwells, newi);
  free(newi);
  return s;
}

aq_status aq_boundary_permute_domains(aq_boundary *b, const int32_t *order) {
  int32_t nd = b->ndomains;
  int32_t *newi = malloc(((size_t)nd + 1) * sizeof *newi);
  if (!newi) return AQ_ERR_NOMEM;
  aq_domain_order_invert(order, nd, newi);
  loops_view v = {b->domain_loop_start, b->loop_start, b->loop_nodes,
                  b->loop_parity_points, b->loop_kind};
  aq_status s = permute_loops(v, nd, order);
  if (!s) {
    renumber(b->edge_left, b->nedges, newi);
    renumber(b->edge_right, b->nedges, newi);
    renumber(b->seg_left, b->nsegs, newi);
    renumber(b->seg_right, b->nsegs, newi);
    renumber(b->well_domain, b->nwells, newi);
  }
  free(newi);
  return s;
}

aq_status aq_mesh2d_permute_domains(aq_mesh2d *m, const int32_t *order) {
  int32_t *newi = malloc(((size_t)m->ndomains + 1) * sizeof *newi);
  if (!newi) return AQ_ERR_NOMEM;
  aq_domain_order_invert(order, m->ndomains, newi);
  renumber(m->elem_domain, m->nelems, newi);
  free(newi);
  return AQ_OK;
}
