/* aq_river_chain.c -- the boundary nodes a width-0 reach runs through
 * (see aq_river_chain_internal.h, aq_river_reach_nodes() in aq_river.h).
 *
 * A reach edge P-Q of a width-0 river is an interface edge; in the
 * boundary loop of either domain, the nodes between P's node and Q's node
 * (no other model point lies between them) are the river nodes of that
 * edge.  Walking loops instead of segments works for straight edges and
 * for runs of curved edges alike.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_chain_internal.h"

void rv_loop_index_free(loop_index *x) {
  free(x->pnode); free(x->start); free(x->slot); free(x->loop_of);
  memset(x, 0, sizeof *x); /* a second call (after a failed build) frees nothing */
}

aq_status rv_loop_index_build(const aq_boundary *b, int32_t npoints, loop_index *x) {
  memset(x, 0, sizeof *x);
  int32_t nl = b->loop_start[b->nloops];
  x->pnode = malloc(((size_t)npoints + 1) * sizeof *x->pnode);
  x->start = calloc((size_t)b->nnodes + 2, sizeof *x->start);
  x->slot = malloc(((size_t)nl + 1) * sizeof *x->slot);
  x->loop_of = malloc(((size_t)nl + 1) * sizeof *x->loop_of);
  if (!x->pnode || !x->start || !x->slot || !x->loop_of) {
    rv_loop_index_free(x);
    return AQ_ERR_NOMEM;
  }
  for (int32_t p = 0; p < npoints; p++) x->pnode[p] = -1;
  for (int32_t v = 0; v < b->nnodes; v++)
    if (b->model_point[v] >= 0 && b->model_point[v] < npoints) x->pnode[b->model_point[v]] = v;
  for (int32_t l = 0; l < b->nloops; l++)
    for (int32_t k = b->loop_start[l]; k < b->loop_start[l + 1]; k++) {
      x->loop_of[k] = l;
      x->start[b->loop_nodes[k] + 2]++;
    }
  for (int32_t v = 0; v < b->nnodes; v++) x->start[v + 2] += x->start[v + 1];
  for (int32_t k = 0; k < nl; k++) x->slot[x->start[b->loop_nodes[k] + 1]++] = k;
  return AQ_OK;
}

/* Both ways round each loop through P's node, to the next model point. */
int32_t rv_chain_between(const aq_boundary *b, const loop_index *x, int32_t P, int32_t Q,
                         int32_t *out) {
  int32_t np = x->pnode[P], nq = x->pnode[Q];
  if (np < 0 || nq < 0) return -1;
  for (int32_t t = x->start[np]; t < x->start[np + 1]; t++) {
    int32_t k = x->slot[t], l = x->loop_of[k];
    int32_t s0 = b->loop_start[l], len = b->loop_start[l + 1] - s0, i = k - s0;
    for (int dir = 1; dir >= -1; dir -= 2) {
      int32_t j = i, cnt = 0;
      do {
        j = ((j + dir) % len + len) % len;
        cnt++;
      } while (b->model_point[b->loop_nodes[s0 + j]] < 0 && cnt < len);
      if (b->loop_nodes[s0 + j] != nq) continue;
      for (int32_t c = 1; c <= cnt; c++) out[c - 1] = b->loop_nodes[s0 + ((i + dir * c) % len + len) % len];
      return cnt;
    }
  }
  return -1;
}

aq_status rv_chain_of_reach(const aq_boundary *b, const loop_index *x, const aq_model *md,
                            int32_t r, int32_t **nodes, int32_t *n, aq_diag *d) {
  int32_t k0 = md->river_start[r], k1 = md->river_start[r + 1];
  int32_t cap = b->nnodes + 1, cnt = 0;
  int32_t *out = malloc((size_t)cap * sizeof *out);
  if (!out) return AQ_ERR_NOMEM;
  out[cnt++] = x->pnode[md->river_pts[k0]];
  for (int32_t k = k0; k + 1 < k1; k++) {
    int32_t got = rv_chain_between(b, x, md->river_pts[k], md->river_pts[k + 1], out + cnt);
    if (got < 0 || cnt + got > cap || out[0] < 0) {
      free(out);
      return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->river_line[r],
                         "river '%s': edge %d-%d not found in the boundary loops",
                         md->river_name[r], (int)md->point_id[md->river_pts[k]],
                         (int)md->point_id[md->river_pts[k + 1]]);
    }
    cnt += got;
  }
  *nodes = out;
  *n = cnt;
  return AQ_OK;
}

aq_status aq_river_reach_nodes(const aq_boundary *b, const aq_model *md, int32_t r,
                               int32_t **nodes, int32_t *n, aq_diag *d) {
  if (!b || !md || !nodes || !n || r < 0 || r >= md->nrivers)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_reach_nodes: bad argument");
  loop_index x;
  if (rv_loop_index_build(b, md->npoints, &x)) return AQ_ERR_NOMEM;
  aq_status s = rv_chain_of_reach(b, &x, md, r, nodes, n, d);
  rv_loop_index_free(&x);
  return s;
}
