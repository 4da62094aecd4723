/* aq_mesh3d_check.c -- validator of extruded meshes (aq_extrude.h). */
#include <stdlib.h>
#include <string.h>

#include "aq_extrude.h"
#include "aq_faces_internal.h"

static int cmp_edge(const void *a, const void *b) {
  const int32_t *x = a, *y = b;
  if (x[0] != y[0]) return (x[0] > y[0]) - (x[0] < y[0]);
  return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Sorted 2D edges (min, max) used by exactly one element.  NULL on OOM. */
static int32_t *boundary_edges(const aq_mesh2d *m2, int32_t *nb) {
  int64_t ne = 0;
  int32_t *E = malloc(sizeof(int32_t) * 8 * (size_t)(m2->nelems > 0 ? m2->nelems : 1));
  if (!E) return NULL;
  for (int32_t e = 0; e < m2->nelems; e++) {
    const int32_t *q = m2->conn + 4 * (size_t)e;
    int n = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < n; j++) {
      int32_t a = q[j], b = q[(j + 1) % n];
      E[2 * ne] = a < b ? a : b;
      E[2 * ne + 1] = a < b ? b : a;
      ne++;
    }
  }
  qsort(E, (size_t)ne, 2 * sizeof(int32_t), cmp_edge);
  int32_t k = 0;
  for (int64_t i = 0; i < ne;) {
    int64_t j = i;
    while (j < ne && E[2 * j] == E[2 * i] && E[2 * j + 1] == E[2 * i + 1]) j++;
    if (j - i == 1) {
      E[2 * k] = E[2 * i];
      E[2 * k + 1] = E[2 * i + 1];
      k++;
    }
    i = j;
  }
  *nb = k;
  return E;
}

/* Context of the unshared-face test. */
typedef struct unshared {
  const aq_mesh3d *m;
  int32_t *B;      /* sorted 2D boundary edges */
  int32_t nb;
  int32_t *bottom; /* [nnodes2d] lowest 3D node of each column */
  aq_diag *d;
} unshared;

/* Face visitor: an unshared face must lie on the model's top (all nodes
 * on level 0), its bottom (all nodes lowest in their columns) or over a
 * 2D boundary edge.  Returns 1 (d filled) otherwise. */
static int check_unshared(void *ctx, int64_t s, int64_t other) {
  if (other >= 0) return 0;
  unshared *U = ctx;
  const aq_mesh3d *m = U->m;
  int32_t v[4], dn[4];
  int n = aq_faces_nodes(m, s, v), top = 1, bot = 1, nd = 0;
  for (int j = 0; j < n; j++) {
    int32_t i2 = m->node2d[v[j]];
    top &= m->node_level[v[j]] == 0;
    bot &= U->bottom[i2] == v[j];
    int seen = 0;
    for (int k = 0; k < nd; k++) seen |= dn[k] == i2;
    if (!seen) dn[nd++] = i2;
  }
  if (top || bot) return 0;
  if (nd == 2) {
    int32_t key[2] = {dn[0] < dn[1] ? dn[0] : dn[1], dn[0] < dn[1] ? dn[1] : dn[0]};
    if (bsearch(key, U->B, (size_t)U->nb, 2 * sizeof(int32_t), cmp_edge)) return 0;
  }
  aq_diag_set(U->d, AQ_ERR_INTERNAL, NULL, 0,
              "mesh3d not conforming: face %d of cell %d is unmatched inside the model",
              (int)(s % 6), (int)(s / 6));
  return 1;
}

aq_status aq_mesh3d_check(const aq_mesh3d *m, const aq_mesh2d *m2, aq_diag *d) {
  if (!m || !m2 || m->nnodes2d != m2->nnodes)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "mesh3d check: bad arguments");
  if (m->offsets[0] != 0)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "mesh3d: offsets[0] != 0");
  for (int32_t i = 0; i < m->nnodes; i++)
    if (m->node2d[i] < 0 || m->node2d[i] >= m2->nnodes || m->node_level[i] < 0 ||
        m->node_level[i] >= m->nlevels || m->xyz[3 * (size_t)i + 2] != m->elevation[i] ||
        m->xyz[3 * (size_t)i] != m2->xy[2 * (size_t)m->node2d[i]] ||
        m->xyz[3 * (size_t)i + 1] != m2->xy[2 * (size_t)m->node2d[i] + 1])
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "mesh3d: node %d does not match its 2D node", (int)i);
  for (int32_t c = 0; c < m->ncells; c++) {
    int n = aq_cell_nnodes(m->types[c]);
    if (!n || m->offsets[c + 1] - m->offsets[c] != n)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "mesh3d: cell %d has type %d with %d nodes", (int)c,
                         (int)m->types[c], (int)(m->offsets[c + 1] - m->offsets[c]));
    const int32_t *v = m->conn + m->offsets[c];
    for (int j = 0; j < n; j++) {
      if (v[j] < 0 || v[j] >= m->nnodes)
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "mesh3d: cell %d has node index %d out of range", (int)c, (int)v[j]);
      for (int k = 0; k < j; k++)
        if (v[k] == v[j])
          return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                             "mesh3d: cell %d repeats node %d", (int)c, (int)v[j]);
    }
    double jm = aq_cell_min_jacobian(m->types[c], v, m->xyz);
    if (!(jm > 0.0))
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "mesh3d: cell %d (type %d) has a corner Jacobian %g <= 0", (int)c,
                         (int)m->types[c], jm);
  }

  /* conformity */
  unshared U = {m, NULL, 0, NULL, d};
  U.B = boundary_edges(m2, &U.nb);
  U.bottom = malloc(sizeof(int32_t) * (size_t)(m2->nnodes > 0 ? m2->nnodes : 1));
  if (!U.B || !U.bottom) {
    free(U.B);
    free(U.bottom);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (mesh3d check)");
  }
  for (int32_t i = 0; i < m2->nnodes; i++) U.bottom[i] = -1;
  for (int32_t i = 0; i < m->nnodes; i++) {
    int32_t i2 = m->node2d[i];
    if (U.bottom[i2] < 0 || m->node_level[i] > m->node_level[U.bottom[i2]]) U.bottom[i2] = i;
  }
  aq_status st = aq_faces_scan(m, check_unshared, &U, d);
  free(U.B);
  free(U.bottom);
  return st;
}
