/* aq_import_grid.c -- see aq_import_grid.h.  Open addressing on the cell
 * key, entries of a cell linked through next[]. */
#include "aq_import_grid.h"

#include <math.h>
#include <stdlib.h>

/* A box wider than this many cells per side is clipped to it: the cell
 * size is chosen from the data, so only a few very long segments reach it,
 * and they stay correct (they land in every cell they overlap) but slow. */
#define AQ_GRID_MAX_SPAN 4096

static uint64_t mix(int64_t k) {
  uint64_t x = (uint64_t)k * 0x9E3779B97F4A7C15ull;
  return x ^ (x >> 29);
}

static int64_t cell_key(int64_t ix, int64_t iy) { return ix * 0x100000000ll + iy; }

aq_status aq_grid_init(aq_grid *g, double cell, int32_t expect) {
  g->cell = cell;
  g->cap = 64;
  while (g->cap < 2 * (size_t)(expect > 0 ? expect : 1)) g->cap *= 2;
  g->key = malloc(g->cap * sizeof *g->key);
  g->head = malloc(g->cap * sizeof *g->head);
  g->n = g->capn = 0;
  g->next = g->item = NULL;
  if (!g->key || !g->head) return AQ_ERR_NOMEM;
  for (size_t i = 0; i < g->cap; i++) g->head[i] = -1;
  return AQ_OK;
}

void aq_grid_free(aq_grid *g) {
  free(g->key);
  free(g->head);
  free(g->next);
  free(g->item);
  g->key = NULL;
  g->head = g->next = g->item = NULL;
}

/* Slot of key k (its own, or the empty one where it would go). */
static size_t slot(const aq_grid *g, int64_t k) {
  size_t i = (size_t)mix(k) & (g->cap - 1);
  while (g->head[i] >= 0 && g->key[i] != k) i = (i + 1) & (g->cap - 1);
  return i;
}

static aq_status grow_table(aq_grid *g) {
  aq_grid ng = *g;
  ng.cap = 2 * g->cap;
  ng.key = malloc(ng.cap * sizeof *ng.key);
  ng.head = malloc(ng.cap * sizeof *ng.head);
  if (!ng.key || !ng.head) {
    free(ng.key);
    free(ng.head);
    return AQ_ERR_NOMEM;
  }
  for (size_t i = 0; i < ng.cap; i++) ng.head[i] = -1;
  for (size_t i = 0; i < g->cap; i++) {
    if (g->head[i] < 0) continue;
    size_t j = slot(&ng, g->key[i]);
    ng.key[j] = g->key[i];
    ng.head[j] = g->head[i];
  }
  free(g->key);
  free(g->head);
  *g = ng;
  return AQ_OK;
}

static aq_status add_one(aq_grid *g, int32_t item, int64_t k) {
  if (g->n == g->capn) {
    int32_t nc = g->capn ? 2 * g->capn : 256;
    int32_t *nn = realloc(g->next, (size_t)nc * sizeof *nn);
    if (!nn) return AQ_ERR_NOMEM;
    g->next = nn;
    int32_t *ni = realloc(g->item, (size_t)nc * sizeof *ni);
    if (!ni) return AQ_ERR_NOMEM;
    g->item = ni;
    g->capn = nc;
  }
  size_t i = slot(g, k);
  g->key[i] = k;
  g->next[g->n] = g->head[i];
  g->item[g->n] = item;
  g->head[i] = g->n++;
  return AQ_OK;
}

static void range(const aq_grid *g, double a, double b, int64_t *i0, int64_t *i1) {
  *i0 = (int64_t)floor(a / g->cell);
  *i1 = (int64_t)floor(b / g->cell);
  if (*i1 - *i0 > AQ_GRID_MAX_SPAN) *i1 = *i0 + AQ_GRID_MAX_SPAN;
}

aq_status aq_grid_add(aq_grid *g, int32_t item, double x0, double y0, double x1, double y1) {
  int64_t ix0, ix1, iy0, iy1;
  range(g, x0, x1, &ix0, &ix1);
  range(g, y0, y1, &iy0, &iy1);
  for (int64_t ix = ix0; ix <= ix1; ix++)
    for (int64_t iy = iy0; iy <= iy1; iy++) {
      if ((size_t)g->n * 2 >= g->cap && grow_table(g)) return AQ_ERR_NOMEM;
      if (add_one(g, item, cell_key(ix, iy))) return AQ_ERR_NOMEM;
    }
  return AQ_OK;
}

int aq_grid_query(const aq_grid *g, double x0, double y0, double x1, double y1,
                  int (*fn)(int32_t item, void *ctx), void *ctx) {
  int64_t ix0, ix1, iy0, iy1;
  range(g, x0, x1, &ix0, &ix1);
  range(g, y0, y1, &iy0, &iy1);
  for (int64_t ix = ix0; ix <= ix1; ix++)
    for (int64_t iy = iy0; iy <= iy1; iy++) {
      size_t i = slot(g, cell_key(ix, iy));
      for (int32_t e = g->head[i]; e >= 0; e = g->next[e]) {
        int r = fn(g->item[e], ctx);
        if (r) return r;
      }
    }
  return 0;
}

double aq_grid_seg_dist(const double *p, const double *a, const double *b, double *u) {
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  double s = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
  if (s < 0) s = 0;
  if (s > 1) s = 1;
  if (u) *u = s;
  return hypot(p[0] - a[0] - s * dx, p[1] - a[1] - s * dy);
}

double aq_grid_cell_size(const double *xy, int32_t n, double min_cell) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int32_t v = 0; v < n; v++) {
    x0 = fmin(x0, xy[2 * v]);
    x1 = fmax(x1, xy[2 * v]);
    y0 = fmin(y0, xy[2 * v + 1]);
    y1 = fmax(y1, xy[2 * v + 1]);
  }
  double c = hypot(x1 - x0, y1 - y0) / sqrt((double)(n > 0 ? n : 1));
  return fmax(c, min_cell);
}

