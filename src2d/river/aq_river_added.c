/* aq_river_added.c -- the mesh nodes along boundary edges: a reach's
 * chain in the mesh with the nodes the quad stage added on its edges
 * (template points on outer edges; its safety net's split halves every
 * edge, interfaces too) walked through (added_between), in the mesh as it
 * was before any river-node split (mesh_view).  See
 * aq_river_chain_internal.h.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_river_chain_internal.h"

int rv_elem_pos(const aq_mesh2d *m, int32_t e, int32_t v) {
  for (int j = 0; j < rv_elem_nv(m, e); j++)
    if (m->conn[4 * e + j] == v) return j;
  return -1;
}

aq_status rv_incidence(const aq_mesh2d *m, const uint8_t *want, int32_t nwant,
                       int32_t **start_out, int32_t **list_out) {
  int32_t *start = calloc((size_t)m->nnodes + 2, sizeof *start);
  if (!start) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < rv_elem_nv(m, e); j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < nwant && want[v]) start[v + 2]++;
    }
  for (int32_t v = 0; v < m->nnodes; v++) start[v + 2] += start[v + 1];
  int32_t *list = malloc(((size_t)start[m->nnodes + 1] + 1) * sizeof *list);
  if (!list) {
    free(start);
    return AQ_ERR_NOMEM;
  }
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < rv_elem_nv(m, e); j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < nwant && want[v]) list[start[v + 1]++] = e;
    }
  *start_out = start;
  *list_out = list;
  return AQ_OK;
}

/* 1 if a-w is an edge of exactly one element (a mesh boundary edge) or
 * of two elements of different domains (an interface edge: a bank of a
 * filled strip, or an edge the quad stage's safety net split). */
static int boundary_edge(const aq_mesh2d *m, const node_elems *ne, int32_t a, int32_t w) {
  int n = 0;
  int32_t dom[2] = {-1, -1};
  for (int32_t k = ne->start[a]; k < ne->start[a + 1]; k++) {
    int32_t e = ne->list[k], nv = rv_elem_nv(m, e), i = rv_elem_pos(m, e, a);
    if (m->conn[4 * e + (i + 1) % nv] == w || m->conn[4 * e + (i + nv - 1) % nv] == w) {
      if (n < 2) dom[n] = m->elem_domain[e];
      n++;
    }
  }
  return n == 1 || (n == 2 && dom[0] != dom[1]);
}

/* From boundary node a towards boundary node b along the mesh boundary
 * or an interface through nodes the quad stage added on boundary edges
 * (numbered from nbnodes on: template points on outer edges, and the
 * middles of the safety net's split on any boundary edge).  Out: out[] the added nodes in
 * order, *n their count (0: a-b is a mesh edge itself).  0 when no such
 * path exists. */
static int added_between(const aq_mesh2d *m, const node_elems *ne, int32_t a, int32_t b,
                         int32_t *out, int32_t cap, int32_t *n) {
  for (int32_t k = ne->start[a]; k < ne->start[a + 1]; k++) {
    int32_t e = ne->list[k], nv = rv_elem_nv(m, e), i = rv_elem_pos(m, e, a);
    for (int side = 0; side < 2; side++) {
      int32_t w = m->conn[4 * e + (side ? (i + 1) % nv : (i + nv - 1) % nv)];
      if (!boundary_edge(m, ne, a, w)) continue;
      if (w == b) { *n = 0; return 1; }
      int32_t prev = a, cur = w, cnt = 0;
      while (cur >= m->nbnodes && cnt < cap) { /* an added node: two boundary edges */
        out[cnt++] = cur;
        int32_t next = -1;
        for (int32_t t = ne->start[cur]; t < ne->start[cur + 1] && next < 0; t++) {
          int32_t f = ne->list[t], fv = rv_elem_nv(m, f), j = rv_elem_pos(m, f, cur);
          for (int sd = 0; sd < 2 && next < 0; sd++) {
            int32_t u = m->conn[4 * f + (sd ? (j + 1) % fv : (j + fv - 1) % fv)];
            if (u != prev && boundary_edge(m, ne, cur, u)) next = u;
          }
        }
        if (next < 0) break;
        prev = cur;
        cur = next;
      }
      if (cur == b && cnt > 0) { *n = cnt; return 1; }
    }
  }
  return 0;
}

void rv_chain_with_added(const aq_mesh2d *m, const node_elems *ne, const int32_t *c, int32_t n,
                         int32_t *out, int32_t cap, int32_t *n_out) {
  int32_t k = 0;
  out[k++] = c[0];
  for (int32_t i = 0; i < n; i++) {
    int32_t na = 0;
    if (k < cap && !added_between(m, ne, c[i], c[i + 1], out + k, cap - k - 1, &na)) na = 0;
    k += na;
    out[k++] = c[i + 1];
  }
  *n_out = k - 1;
}

void rv_view_free(mesh_view *v) {
  free(v->conn); free(v->start); free(v->list);
  memset(v, 0, sizeof *v); /* a second call (after a failed build) frees nothing */
}

aq_status rv_view_build(const aq_mesh2d *m, const int32_t *origin, mesh_view *v) {
  memset(v, 0, sizeof *v);
  v->m = *m;
  uint8_t *all = malloc((size_t)m->nnodes + 1);
  if (origin) v->conn = malloc(((size_t)4 * m->nelems + 1) * sizeof *v->conn);
  if (!all || (origin && !v->conn)) {
    free(all);
    rv_view_free(v);
    return AQ_ERR_NOMEM;
  }
  memset(all, 1, (size_t)m->nnodes + 1);
  if (origin) {
    for (int32_t i = 0; i < 4 * m->nelems; i++) v->conn[i] = m->conn[i] < 0 ? -1 : origin[m->conn[i]];
    v->m.conn = v->conn;
  }
  aq_status s = rv_incidence(&v->m, all, m->nnodes, &v->start, &v->list);
  free(all);
  v->ne.start = v->start;
  v->ne.list = v->list;
  if (s) rv_view_free(v);
  return s;
}

aq_status rv_mesh_chain_of_reach(const aq_boundary *b, const loop_index *x, const aq_model *md,
                                 int32_t r, const mesh_view *v, int32_t **nodes, int32_t *n,
                                 aq_diag *d) {
  int32_t *ch = NULL, nc = 0;
  aq_status s = rv_chain_of_reach(b, x, md, r, &ch, &nc, d);
  if (s) return s;
  int32_t cap = nc + (v->m.nnodes - v->m.nbnodes) + 2;
  int32_t *out = malloc((size_t)cap * sizeof *out);
  if (!out) {
    free(ch);
    return AQ_ERR_NOMEM;
  }
  int32_t k = 0;
  if (nc > 0) rv_chain_with_added(&v->m, &v->ne, ch, nc - 1, out, cap, &k);
  free(ch);
  *nodes = out;
  *n = nc > 0 ? k + 1 : 0;
  return AQ_OK;
}
