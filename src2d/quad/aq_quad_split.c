/* aq_quad_split.c -- node splits of an all-quad mesh: the inverse of the
 * clean-up's quad collapse, for irregular nodes the swaps cannot fix.
 *
 * An interior node v with V >= 5 quads, whose edge neighbours are n_0 ..
 * n_(V-1) counter-clockwise, is split along two of them, a = n_0 and
 * b = n_k: v keeps the quads between a and b one way round (k of them),
 * a new node v' takes the other V - k, and the new quad (a, v, b, v')
 * fills the gap.  v and v' end with k + 1 and V - k + 1 quads, a and b
 * gain one each.  A valence-6 node between two valence-3 neighbours
 * becomes four regular nodes; a valence-5 one, three irregular nodes
 * become one.  Each split adds a node, so a split is made only when it
 * removes at least two irregular nodes' worth of valence cost (the
 * clean-up's half units, aq_q_valence_cost), within a node budget, and
 * only if every quad it changes is convex with sj above 0.05 (the
 * smoothing that follows lifts them) and keeps its corners at nodes that
 * do not move freely at 0.3 or more.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_split_internal.h"

/* Counter-clockwise fan of interior node v: quads fq[i] = (v, nb[i], far,
 * nb[i+1]) for i < n.  Returns n, or 0 if the fan is not a closed cycle of
 * at most AQ_QUAD_SPLIT_MAXV quads. */
static int fan(const aq_mesh2d *m, const aq_q_topo *t, int32_t v, int32_t *fq, int *fc,
               int32_t *nb) {
  int n = t->end[v] - t->start[v];
  if (n < 3 || n > AQ_QUAD_SPLIT_MAXV) return 0;
  int32_t e = t->list[t->start[v]] >> 2;
  int c = t->list[t->start[v]] & 3;
  for (int i = 0; i < n; i++) {
    const int32_t *q = m->conn + 4 * e;
    fq[i] = e;
    fc[i] = c;
    nb[i] = q[(c + 1) & 3];
    /* counter-clockwise, the next quad shares edge (v, q[c+3]) */
    int32_t want = q[(c + 3) & 3], ne = -1;
    int nc = 0;
    for (int32_t k = t->start[v]; k < t->end[v]; k++) {
      const int32_t *r = m->conn + 4 * (t->list[k] >> 2);
      int j = t->list[k] & 3;
      if (r[(j + 1) & 3] == want) {
        ne = t->list[k] >> 2;
        nc = j;
      }
    }
    if (ne < 0) return 0;
    e = ne;
    c = nc;
  }
  return e == fq[0] ? n : 0;
}

/* sj above 0.05 (smoothing lifts it) and, at nodes that do not move
 * freely, every corner at least 0.3 (smoothing cannot open those).
 * kind: node kinds of q's corners. */
static int sound(const double *xy, const int32_t *q, const int8_t *kind) {
  if (aq_q_quad_sj(xy, q) <= AQ_QUAD_SPLIT_MIN_SJ) return 0;
  for (int i = 0; i < 4; i++)
    if (kind[i] != AQ_NODE_INTERIOR &&
        aq_q_corner_sj(xy + 2 * q[(i + 3) & 3], xy + 2 * q[i], xy + 2 * q[(i + 1) & 3]) < AQ_QUAD_SPLIT_CORNER_SJ)
      return 0;
  return 1;
}

static int sound_elem(const aq_mesh2d *m, int32_t e) {
  const int32_t *q = m->conn + 4 * e;
  int8_t kind[4];
  for (int i = 0; i < 4; i++) kind[i] = m->node_kind[q[i]];
  return sound(m->xy, q, kind);
}

/* Try the split of v at (a, b) = (nb[0 + r], nb[k + r]) at new positions;
 * 1 and the mesh changed if made. */
static aq_status split_at(aq_mesh2d *m, int32_t v, const int32_t *fq, const int *fc,
                          const int32_t *nb, int n, int r, int k, int *made) {
  *made = 0;
  double keep[2] = {0, 0}, give[2] = {0, 0};
  for (int i = 1; i < k; i++)
    for (int d = 0; d < 2; d++) keep[d] += m->xy[2 * nb[(r + i) % n] + d] / (k - 1);
  for (int i = k + 1; i < n; i++)
    for (int d = 0; d < 2; d++) give[d] += m->xy[2 * nb[(r + i) % n] + d] / (n - k - 1);
  double ox = m->xy[2 * v], oy = m->xy[2 * v + 1];
  int32_t a = nb[r], b = nb[(r + k) % n];
  static const double frac[3] = {0.3, 0.15, 0.45};
  for (int tr = 0; tr < 3; tr++) {
    double f = frac[tr];
    double pv[2] = {ox + f * (keep[0] - ox), oy + f * (keep[1] - oy)};
    double pw[2] = {ox + f * (give[0] - ox), oy + f * (give[1] - oy)};
    /* judge v's quads with v at pv and the others with it at pw */
    m->xy[2 * v] = pv[0];
    m->xy[2 * v + 1] = pv[1];
    int ok = 1;
    for (int i = 0; i < k && ok; i++) ok = sound_elem(m, fq[(r + i) % n]);
    m->xy[2 * v] = pw[0];
    m->xy[2 * v + 1] = pw[1];
    for (int i = k; i < n && ok; i++) ok = sound_elem(m, fq[(r + i) % n]);
    if (ok) {
      /* the new quad (a, v, b, v'): corners a, pv, b, pw */
      double tmp[8] = {m->xy[2 * a], m->xy[2 * a + 1], pv[0], pv[1],
                       m->xy[2 * b], m->xy[2 * b + 1], pw[0], pw[1]};
      int32_t ids[4] = {0, 1, 2, 3};
      int8_t kind[4] = {m->node_kind[a], AQ_NODE_INTERIOR, m->node_kind[b], AQ_NODE_INTERIOR};
      ok = sound(tmp, ids, kind);
    }
    m->xy[2 * v] = ox;
    m->xy[2 * v + 1] = oy;
    if (!ok) continue;
    int32_t w;
    aq_status s = aq_q_add_node(m, pw, AQ_NODE_INTERIOR, -1, 0.0, m->spacing[v], &w);
    if (s != AQ_OK) return s;
    m->xy[2 * v] = pv[0];
    m->xy[2 * v + 1] = pv[1];
    for (int i = k; i < n; i++) m->conn[4 * fq[(r + i) % n] + fc[(r + i) % n]] = w;
    int32_t nq[4] = {a, v, b, w};
    s = aq_q_add_elem(m, m->elem_domain[fq[0]], nq, -1);
    if (s != AQ_OK) return s;
    *made = 1;
    return AQ_OK;
  }
  return AQ_OK;
}

aq_status aq_quad_split_nodes(aq_q_ctx *ctx, int32_t budget, uint8_t **near,
                              int32_t *nsplit) {
  aq_mesh2d *m = ctx->m;
  aq_q_topo *t = &ctx->topo;
  *nsplit = 0;
  if (budget <= 0 || m->nelems <= 0) return AQ_OK;
  if (!t->valid) {
    aq_status s = aq_q_topo_build(t, m);
    if (s != AQ_OK) return s;
  }
  int32_t nn0 = m->nnodes;
  int32_t *val = aq_big_alloc(sizeof(int32_t) * ((size_t)nn0 + 1));
  int8_t *ideal = aq_big_alloc((size_t)nn0 + 1);
  /* lock[v]: v is a node of a quad an earlier split changed */
  uint8_t *lock = aq_big_calloc((size_t)nn0 + 1, 1);
  aq_status s = (val && ideal && lock) ? AQ_OK : AQ_ERR_NOMEM;
  if (s == AQ_OK) s = aq_q_valences(m, val, ideal);
  for (int32_t v = 0; v < nn0 && s == AQ_OK && *nsplit < budget; v++) {
    if (m->node_kind[v] != AQ_NODE_INTERIOR || val[v] < 5 || lock[v]) continue;
    int32_t fq[AQ_QUAD_SPLIT_MAXV], nb[AQ_QUAD_SPLIT_MAXV];
    int fc[AQ_QUAD_SPLIT_MAXV];
    int n = fan(m, t, v, fq, fc, nb);
    if (n < 5) continue;
    int busy = 0; /* a quad changed by an earlier split (new nodes lie past nn0) */
    for (int i = 0; i < n; i++)
      for (int j = 0; j < 4; j++) {
        int32_t u = m->conn[4 * fq[i] + j];
        busy |= u >= nn0 || lock[u];
      }
    if (busy) continue;
    /* best split: cost before minus after, at least 4 half units */
    int best_g = 3, br = -1, bk = -1;
    for (int r = 0; r < n; r++)
      for (int k = 2; k <= n - 2; k++) {
        int32_t a = nb[r], b = nb[(r + k) % n];
        if (a == b) continue;
        int before = aq_q_valence_cost(m, v, val[v], 4) + aq_q_valence_cost(m, a, val[a], ideal[a]) +
                     aq_q_valence_cost(m, b, val[b], ideal[b]);
        int after = aq_q_valence_cost(m, v, k + 1, 4) + aq_q_valence_cost(m, v, n - k + 1, 4) +
                    aq_q_valence_cost(m, a, val[a] + 1, ideal[a]) +
                    aq_q_valence_cost(m, b, val[b] + 1, ideal[b]);
        if (before - after > best_g) {
          best_g = before - after;
          br = r;
          bk = k;
        }
      }
    if (br < 0) continue;
    int made = 0;
    s = split_at(m, v, fq, fc, nb, n, br, bk, &made);
    if (s != AQ_OK || !made) continue;
    (*nsplit)++;
    val[v] = bk + 1;
    val[nb[br]]++;
    val[nb[(br + bk) % n]]++;
    /* the quads around v and their nodes are not split again now (the
     * topology no longer matches them) */
    for (int i = 0; i < n; i++)
      for (int j = 0; j < 4; j++) {
        int32_t u = m->conn[4 * fq[i] + j];
        if (u < nn0) lock[u] = 1;
      }
  }
  if (s == AQ_OK && *nsplit > 0) {
    t->valid = 0;
    if (near) {
      /* changed: the locked nodes and every new one */
      uint8_t *nf = *near ? realloc(*near, (size_t)m->nnodes + 1) : calloc((size_t)m->nnodes + 1, 1);
      if (!nf) s = AQ_ERR_NOMEM;
      else {
        for (int32_t v = 0; v < nn0; v++) nf[v] |= lock[v];
        memset(nf + nn0, 1, (size_t)(m->nnodes - nn0));
        *near = nf;
      }
    }
  }
  free(val);
  free(ideal);
  free(lock);
  return s;
}
