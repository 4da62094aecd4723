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
