/* aq_quad_topo.c -- node-to-corner lists and element adjacency of a
 * mixed mesh, shared by the clean-up and the smoothing.
 *
 * The clean-up and the smoothing run one after the other several times;
 * on most meshes the later runs change nothing, so the topology built for
 * the first stays valid and is reused.  The arrays keep their capacity
 * across rebuilds: a rebuild writes into memory already mapped.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_quad_internal.h"

/* Grow *p to hold n entries of size sz (contents not kept). */
static int grow(void **p, size_t *cap, size_t n, size_t sz) {
  if (n <= *cap) return 1;
  free(*p);
  *p = aq_big_alloc(n * sz);
  *cap = *p ? n : 0;
  return *p != NULL;
}

aq_status aq_q_topo_build(aq_q_topo *t, const aq_mesh2d *m) {
  int32_t nn = m->nnodes, ne = m->nelems;
  t->valid = 0;
  if (!grow((void **)&t->start, &t->cap_start, (size_t)nn + 2, sizeof *t->start) ||
      !grow((void **)&t->list, &t->cap_list, 4 * (size_t)ne + 1, sizeof *t->list) ||
      !grow((void **)&t->nbr, &t->cap_nbr, 4 * (size_t)ne + 1, sizeof *t->nbr))
    return AQ_ERR_NOMEM;
  int32_t *st = t->start, *li = t->list, *nb = t->nbr;
  const int32_t *conn = m->conn;
  /* counts in st[v + 2], prefix sums into st[v + 1], then each entry
   * placed at st[v + 1]++, which leaves st[v] as v's first entry */
  memset(st, 0, ((size_t)nn + 2) * sizeof *st);
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    if (q[0] < 0) continue; /* dead slot */
    int k = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < k; j++) st[q[j] + 2]++;
  }
  for (int32_t v = 0; v < nn; v++) st[v + 2] += st[v + 1];
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    nb[4 * e] = nb[4 * e + 1] = nb[4 * e + 2] = nb[4 * e + 3] = -1;
    if (q[0] < 0) continue;
    int k = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < k; j++) li[st[q[j] + 1]++] = 4 * e + j;
  }
  /* the neighbour across edge a -> b of e holds b -> a: found among the
   * corners at b, whose next node is a */
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = conn + 4 * e;
    if (q[0] < 0) continue;
    int k = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < k; j++) {
      if (nb[4 * e + j] >= 0) continue;
      int32_t a = q[j], b = q[j + 1 < k ? j + 1 : 0];
      for (int32_t i = st[b]; i < st[b + 1]; i++) {
        int32_t f = li[i] >> 2, c = li[i] & 3;
        const int32_t *r = conn + 4 * f;
        int kf = r[3] < 0 ? 3 : 4;
        if (f == e || r[c + 1 < kf ? c + 1 : 0] != a) continue;
        nb[4 * e + j] = f;
        nb[4 * f + c] = e;
        break;
      }
    }
  }
  t->valid = 1;
  return AQ_OK;
}

void aq_q_topo_free(aq_q_topo *t) {
  free(t->start);
  free(t->list);
  free(t->nbr);
  memset(t, 0, sizeof *t);
}
