/* aq_quad_topo.c -- node-to-corner lists and element adjacency of a
 * mixed mesh: the pairing's triangle adjacency and the mixed-mesh
 * stage's come from it, and the clean-up and the smoothing share one.
 *
 * The clean-up and the smoothing run one after the other several times;
 * on most meshes the later runs change nothing, so the topology built for
 * the first stays valid and is reused.  The arrays keep their capacity
 * across rebuilds: a rebuild writes into memory already mapped.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_quad_topo_internal.h"

/* Grow *p to hold n entries of size sz (contents not kept). */
static int grow(void **p, size_t *cap, size_t n, size_t sz) {
  if (n <= *cap) return 1;
  free(*p);
  *p = aq_big_alloc(n * sz);
  *cap = *p ? n : 0;
  return *p != NULL;
}

/* Corners of element q (3 or 4; a dead slot is skipped by the callers). */
static inline int nverts(const int32_t *q) {
  return q[3] < 0 ? 3 : 4;
}

/* Room left in each node's list for corners added by later updates. */
#define AQ_TOPO_SLACK 2

/* The element across edge j (of k) of e, found among the corners at the
 * edge's far end b (the neighbour's corner at b is followed by a); -1 if
 * none.  *corner: the neighbour's corner at b, its edge back to e. */
static int32_t twin(const aq_q_topo *t, const int32_t *conn, int32_t e, int j, int k, int *corner) {
  const int32_t *q = conn + 4 * e;
  int32_t a = q[j], b = q[j + 1 < k ? j + 1 : 0];
  for (int32_t i = t->start[b]; i < t->end[b]; i++) {
    int32_t f = t->list[i] >> 2, c = t->list[i] & 3;
    const int32_t *r = conn + 4 * f;
    int kf = nverts(r);
    if (f == e || r[c + 1 < kf ? c + 1 : 0] != a) continue;
    *corner = c;
    return f;
  }
  return -1;
}

/* Link e's edge j (of k) with its twin, on both sides. */
static void link_edge(aq_q_topo *t, const int32_t *conn, int32_t e, int j, int k) {
  int c = 0;
  int32_t f = twin(t, conn, e, j, k, &c);
  t->nbr[4 * e + j] = f;
  if (f >= 0) t->nbr[4 * f + c] = e;
}

aq_status aq_q_topo_build(aq_q_topo *t, const aq_mesh2d *m) {
  int32_t nn = m->nnodes, ne = m->nelems;
  t->valid = 0;
  size_t nlist = 4 * (size_t)ne + (size_t)AQ_TOPO_SLACK * (size_t)nn + 1;
  if (!grow((void **)&t->start, &t->cap_start, (size_t)nn + 1, sizeof *t->start) ||
      !grow((void **)&t->end, &t->cap_end, (size_t)nn + 1, sizeof *t->end) ||
      !grow((void **)&t->list, &t->cap_list, nlist, sizeof *t->list) ||
      !grow((void **)&t->nbr, &t->cap_nbr, 4 * (size_t)ne + 1, sizeof *t->nbr))
    return AQ_ERR_NOMEM;
  int32_t *st = t->start, *en = t->end, *li = t->list, *nb = t->nbr;
  const int32_t *conn = m->conn;
  /* counts in en[v], then start[v] = sum of (count + slack) before v and
   * each entry placed at en[v]++ */
  memset(en, 0, (size_t)nn * sizeof *en);
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    if (q[0] < 0) continue; /* dead slot */
    int k = nverts(q);
    for (int j = 0; j < k; j++) en[q[j]]++;
  }
  int32_t off = 0;
  for (int32_t v = 0; v < nn; v++) {
    st[v] = off;
    off += en[v] + AQ_TOPO_SLACK;
    en[v] = st[v];
  }
  st[nn] = off;
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    nb[4 * e] = nb[4 * e + 1] = nb[4 * e + 2] = nb[4 * e + 3] = -1;
    if (q[0] < 0) continue;
    int k = nverts(q);
    for (int j = 0; j < k; j++) li[en[q[j]]++] = 4 * e + j;
  }
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    if (q[0] < 0) continue;
    int k = nverts(q);
    for (int j = 0; j < k; j++)
      if (nb[4 * e + j] < 0) link_edge(t, conn, e, j, k);
  }
  t->valid = 1;
  return AQ_OK;
}

aq_status aq_q_topo_update(aq_q_topo *t, const aq_mesh2d *m, const uint8_t *changed,
                           const int32_t *old_conn) {
  if (!t->valid) return aq_q_topo_build(t, m);
  int32_t ne = m->nelems;
  const int32_t *conn = m->conn;
  /* the changed elements' old corners leave their nodes' lists */
  for (int32_t e = 0; e < ne; e++) {
    if (!changed[e]) continue;
    const int32_t *q = old_conn + 4 * e;
    if (q[0] < 0) continue;
    int k = nverts(q);
    for (int j = 0; j < k; j++) {
      int32_t v = q[j];
      for (int32_t i = t->start[v]; i < t->end[v]; i++)
        if (t->list[i] == 4 * e + j) {
          t->list[i] = t->list[--t->end[v]];
          break;
        }
    }
  }
  /* their new corners join (a list out of room: rebuild) */
  for (int32_t e = 0; e < ne; e++) {
    if (!changed[e]) continue;
    const int32_t *q = conn + 4 * e;
    if (q[0] < 0) continue;
    int k = nverts(q);
    for (int j = 0; j < k; j++) {
      int32_t v = q[j];
      if (t->end[v] >= t->start[v + 1]) return aq_q_topo_build(t, m);
      t->list[t->end[v]++] = 4 * e + j;
    }
  }
  /* their edges are linked again (which also fixes the neighbours' side;
   * an edge of an unchanged element never loses its neighbour: the moves
   * hand every outer edge of a removed element to a kept one) */
  for (int32_t e = 0; e < ne; e++) {
    if (!changed[e]) continue;
    const int32_t *q = conn + 4 * e;
    t->nbr[4 * e] = t->nbr[4 * e + 1] = t->nbr[4 * e + 2] = t->nbr[4 * e + 3] = -1;
    if (q[0] < 0) continue;
    int k = nverts(q);
    for (int j = 0; j < k; j++) link_edge(t, conn, e, j, k);
  }
  return AQ_OK;
}

aq_status aq_q_adjacency(const aq_mesh2d *m, int32_t **nbr) {
  aq_q_topo t;
  memset(&t, 0, sizeof t);
  aq_status s = aq_q_topo_build(&t, m);
  if (s == AQ_OK) {
    *nbr = t.nbr; /* the caller's now */
    t.nbr = NULL;
  }
  aq_q_topo_free(&t);
  return s;
}

void aq_q_topo_free(aq_q_topo *t) {
  free(t->start);
  free(t->end);
  free(t->list);
  free(t->nbr);
  memset(t, 0, sizeof *t);
}

aq_status aq_q_topo_check(const aq_q_topo *t, const aq_mesh2d *m) {
  if (!t->valid) return AQ_ERR_INTERNAL;
  int32_t nn = m->nnodes, ne = m->nelems;
  const int32_t *conn = m->conn;
  /* every corner of a live element once in its node's list, nothing else */
  int32_t listed = 0, corners = 0;
  for (int32_t v = 0; v < nn; v++) {
    if (t->end[v] < t->start[v] || t->end[v] > t->start[v + 1]) return AQ_ERR_INTERNAL;
    for (int32_t i = t->start[v]; i < t->end[v]; i++) {
      int32_t e = t->list[i] >> 2, j = t->list[i] & 3;
      if (e < 0 || e >= ne || conn[4 * e] < 0 || conn[4 * e + j] != v) return AQ_ERR_INTERNAL;
      for (int32_t k = i + 1; k < t->end[v]; k++)
        if (t->list[k] == t->list[i]) return AQ_ERR_INTERNAL;
      listed++;
    }
  }
  for (int32_t e = 0; e < ne; e++)
    if (conn[4 * e] >= 0) corners += conn[4 * e + 3] < 0 ? 3 : 4;
  if (listed != corners) return AQ_ERR_INTERNAL;
  /* neighbours: symmetric, across the same edge in opposite directions,
   * and -1 only where no other element has that edge */
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    if (q[0] < 0) continue;
    int k = nverts(q);
    for (int j = 0; j < k; j++) {
      int c = 0;
      int32_t f = t->nbr[4 * e + j];
      if (f != twin(t, conn, e, j, k, &c)) return AQ_ERR_INTERNAL;
      /* and back across the same edge */
      if (f >= 0 && t->nbr[4 * f + c] != e) return AQ_ERR_INTERNAL;
    }
  }
  return AQ_OK;
}

void aq_q_node_domains(const aq_q_topo *t, const aq_mesh2d *m, int32_t *cls) {
  int32_t nd = m->ndomains > 0 ? m->ndomains : 1;
  for (int32_t v = 0; v < m->nnodes; v++) {
    int32_t k0 = t->start[v], cl = -1;
    if (k0 < t->end[v]) cl = m->elem_domain[t->list[k0] >> 2];
    for (int32_t k = k0 + 1; k < t->end[v] && cl >= 0; k++)
      if (m->elem_domain[t->list[k] >> 2] != cl) cl = -1;
    cls[v] = cl >= 0 && cl < nd ? cl : -1;
  }
}

aq_status aq_q_near_shared(const aq_q_topo *t, const aq_mesh2d *m, const int32_t *cls, int reach,
                           uint8_t *near) {
  int32_t nn = m->nnodes, head = 0, tail = 0;
  int32_t *queue = aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1));
  uint8_t *dist = aq_big_alloc((size_t)nn + 1);
  if (!queue || !dist) {
    free(queue);
    free(dist);
    return AQ_ERR_NOMEM;
  }
  /* breadth first from every shared node (dist: steps, up to reach) */
  for (int32_t v = 0; v < nn; v++) {
    near[v] = cls[v] < 0;
    dist[v] = 0;
    if (cls[v] < 0) queue[tail++] = v;
  }
  while (head < tail) {
    int32_t v = queue[head++];
    if (dist[v] >= reach) continue;
    for (int32_t i = t->start[v]; i < t->end[v]; i++) {
      const int32_t *q = m->conn + 4 * (t->list[i] >> 2);
      int k = nverts(q);
      for (int j = 0; j < k; j++)
        if (!near[q[j]]) {
          near[q[j]] = 1;
          dist[q[j]] = (uint8_t)(dist[v] + 1);
          queue[tail++] = q[j];
        }
    }
  }
  free(queue);
  free(dist);
  return AQ_OK;
}

int aq_q_edge_closed(const aq_mesh2d *m, const aq_q_bnd_index *ix, int32_t t, int j, int32_t n) {
  if (n < 0 || m->elem_domain[n] != m->elem_domain[t]) return 1;
  const int32_t *q = m->conn + 4 * t;
  return aq_q_bnd_edge(ix, m->nbnodes, q[j], q[(j + 1) % nverts(q)]) >= 0;
}

int aq_q_strip_tri(const aq_mesh2d *m, const aq_q_bnd_index *ix, int32_t t, const int32_t nb[3], int *jc,
                   int open[2]) {
  const int32_t *q = m->conn + 4 * t;
  int nc = 0, no = 0, c = -1, o[3];
  for (int j = 0; j < 3; j++) {
    if (m->node_kind[q[j]] == AQ_NODE_INTERIOR) return 0;
    if (aq_q_edge_closed(m, ix, t, j, nb[j])) nc++, c = j;
    else o[no++] = j;
  }
  if (nc != 1) return 0;
  if (jc) *jc = c;
  if (open) open[0] = o[0], open[1] = o[1];
  return 1;
}

int32_t aq_q_corner_tri(const aq_mesh2d *m, const aq_q_bnd_index *ix, int32_t t, const int32_t nb[3], int *jo) {
  const int32_t *q = m->conn + 4 * t;
  int nc = 0, o = -1;
  for (int j = 0; j < 3; j++) {
    if (q[j] >= m->nbnodes) return -1;
    if (aq_q_edge_closed(m, ix, t, j, nb[j])) nc++;
    else o = j;
  }
  if (nc != 2) return -1;
  if (jo) *jo = o;
  return q[(o + 2) % 3];
}
