/* aq_mesh2d.c -- allocation and counting for aq_mesh2d (the checker lives
 * in aq_mesh2d_check.c). */
#include <stdlib.h>
#include <string.h>

#include "aq_types.h"

aq_mesh2d *aq_mesh2d_new(int32_t ndomains, int32_t cap_nodes, int32_t cap_elems) {
  aq_mesh2d *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->ndomains = ndomains;
  if (aq_mesh2d_reserve(m, cap_nodes > 0 ? cap_nodes : 16,
                        cap_elems > 0 ? cap_elems : 16) != AQ_OK) {
    aq_mesh2d_destroy(m);
    return NULL;
  }
  return m;
}

/* Grow one array to `n` items of `size` bytes; keeps contents. */
static int grow(void **p, size_t n, size_t size) {
  void *q = realloc(*p, n * size);
  if (!q) return 0;
  *p = q;
  return 1;
}

aq_status aq_mesh2d_reserve(aq_mesh2d *m, int32_t cap_nodes, int32_t cap_elems) {
  if (cap_nodes > m->cap_nodes) {
    size_t n = (size_t)cap_nodes;
    if (!grow((void **)&m->xy, 2 * n, sizeof(double)) ||
        !grow((void **)&m->spacing, n, sizeof(double)) ||
        !grow((void **)&m->node_kind, n, sizeof(int8_t)) ||
        !grow((void **)&m->node_seg, n, sizeof(int32_t)) ||
        !grow((void **)&m->node_u, n, sizeof(double)))
      return AQ_ERR_NOMEM;
    m->cap_nodes = cap_nodes;
  }
  if (cap_elems > m->cap_elems) {
    size_t n = (size_t)cap_elems;
    if (!grow((void **)&m->conn, 4 * n, sizeof(int32_t)) ||
        !grow((void **)&m->elem_domain, n, sizeof(int32_t)))
      return AQ_ERR_NOMEM;
    m->cap_elems = cap_elems;
  }
  return AQ_OK;
}

void aq_mesh2d_destroy(aq_mesh2d *m) {
  if (!m) return;
  free(m->xy);
  free(m->spacing);
  free(m->node_kind);
  free(m->node_seg);
  free(m->node_u);
  free(m->conn);
  free(m->elem_domain);
  free(m);
}

static int32_t count_kind(const aq_mesh2d *m, int32_t domain, int want_quad) {
  int32_t n = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (domain >= 0 && m->elem_domain[e] != domain) continue;
    int is_quad = m->conn[4 * e + 3] >= 0;
    if (is_quad == want_quad) n++;
  }
  return n;
}

int32_t aq_mesh2d_count_tris(const aq_mesh2d *m, int32_t domain) {
  return count_kind(m, domain, 0);
}

int32_t aq_mesh2d_count_quads(const aq_mesh2d *m, int32_t domain) {
  return count_kind(m, domain, 1);
}

/* A position to look up, sorted by x then y. */
typedef struct pos_at { double x, y; int32_t k; } pos_at;
static int pos_at_cmp(const void *a, const void *b) {
  const pos_at *p = a, *q = b;
  if (p->x != q->x) return p->x < q->x ? -1 : 1;
  return p->y < q->y ? -1 : p->y > q->y;
}

aq_status aq_mesh2d_nodes_at(const aq_mesh2d *m, const double *xy, int32_t n, int32_t *node) {
  pos_at *at = malloc(sizeof *at * ((size_t)n + 1));
  if (!at) return AQ_ERR_NOMEM;
  for (int32_t k = 0; k < n; k++) {
    at[k] = (pos_at){xy[2 * (size_t)k], xy[2 * (size_t)k + 1], k};
    node[k] = -1;
  }
  qsort(at, (size_t)n, sizeof *at, pos_at_cmp);
  for (int32_t i = 0; i < m->nnodes; i++) {
    pos_at key = {m->xy[2 * (size_t)i], m->xy[2 * (size_t)i + 1], -1};
    const pos_at *hit = n > 0 ? bsearch(&key, at, (size_t)n, sizeof *at, pos_at_cmp) : NULL;
    if (!hit) continue;
    while (hit > at && !pos_at_cmp(hit - 1, &key)) hit--; /* every position equal to it */
    for (; hit < at + n && !pos_at_cmp(hit, &key); hit++)
      if (node[hit->k] < 0) node[hit->k] = i;
  }
  free(at);
  return AQ_OK;
}
