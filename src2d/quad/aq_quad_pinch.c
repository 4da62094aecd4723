/* aq_quad_pinch.c -- a pinch's sliver split at the foot of its apex.
 *
 * A model point almost on the edge across (a strip narrowing to a gap far
 * under the spacing, tests/data/models/thin_strip_pinch.aqm: 2.6e-7 m
 * under a 0.5 m strip) leaves a sliver triangle whose edge passes over
 * the point.  A quad mesh of the strip there is a ladder, each rung from
 * a node on one side to one facing it on the other; the point needs one
 * of its own, and a node of the other side moved there would leave the
 * two sides' counts between the pinch and the next fixed rung unequal (a
 * quad with three nodes on one side: a straight corner).  So the edge is
 * split at the foot of the point.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_pinch_internal.h"

/* Parameter of boundary node v on straight segment sg (uref: beside it). */
static double seg_u(const aq_q_ctx *c, int32_t v, int32_t sg, double uref) {
  return aq_q_node_u_on_seg(c->m, c->bnd, v, sg, uref);
}

/* 1 if edge j of triangle t (its neighbour n across, -1 none) is a pinch
 * edge; *tau: the apex's foot on it, as a share from its first node. */
static int pinch_edge(const aq_q_ctx *c, int32_t t, int j, int32_t n, double *tau, int32_t *seg) {
  const aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * t;
  int32_t a = q[j], b = q[(j + 1) % 3], v = q[(j + 2) % 3];
  if (m->node_kind[v] == AQ_NODE_INTERIOR || !c->bnd) return 0;
  if (n >= 0 && m->elem_domain[n] == m->elem_domain[t]) return 0; /* (an outer or interface edge) */
  int32_t be = aq_q_ctx_bnd_edge(c, a, b);
  if (be < 0 || !c->bnd->edge_seg || c->bnd->edge_seg[be] < 0) return 0;
  *seg = c->bnd->edge_seg[be];
  if (c->bnd->seg_curved[*seg]) return 0;
  const double *pa = m->xy + 2 * a, *pb = m->xy + 2 * b, *pv = m->xy + 2 * v;
  double dx = pb[0] - pa[0], dy = pb[1] - pa[1], l2 = dx * dx + dy * dy;
  if (!(l2 > 0.0)) return 0;
  double h = (dx * (pv[1] - pa[1]) - dy * (pv[0] - pa[0])) / l2; /* (height / length, > 0) */
  *tau = ((pv[0] - pa[0]) * dx + (pv[1] - pa[1]) * dy) / l2;
  return h < AQ_QUAD_PINCH_FLAT && *tau > AQ_QUAD_PINCH_MARGIN && *tau < 1.0 - AQ_QUAD_PINCH_MARGIN;
}

/* Split edge j of triangle t (neighbour n across, -1 none) at share tau:
 * the new node on segment sg. */
static aq_status split(aq_q_ctx *c, int32_t t, int j, int32_t n, double tau, int32_t sg) {
  aq_mesh2d *m = c->m;
  int32_t q[4], a, b, v, p;
  memcpy(q, m->conn + 4 * t, sizeof q);
  a = q[j];
  b = q[(j + 1) % 3];
  v = q[(j + 2) % 3];
  double ra = m->node_kind[b] == AQ_NODE_LINE && m->node_seg[b] == sg ? m->node_u[b] : NAN;
  double rb = m->node_kind[a] == AQ_NODE_LINE && m->node_seg[a] == sg ? m->node_u[a] : NAN;
  double ua = seg_u(c, a, sg, ra), ub = seg_u(c, b, sg, rb), u = ua + tau * (ub - ua), xy[2];
  aq_boundary_eval(c->bnd, sg, u, xy);
  double h = m->spacing[a] + tau * (m->spacing[b] - m->spacing[a]);
  aq_status s = aq_q_add_node(m, xy, AQ_NODE_LINE, sg, u, h, &p);
  int32_t t1[4] = {a, p, v, -1}, t2[4] = {p, b, v, -1};
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[t], t1, t);
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[t], t2, -1);
  if (s != AQ_OK || n < 0) return s;
  memcpy(q, m->conn + 4 * n, sizeof q);
  int k = 0;
  while (k < 3 && !(q[k] == b && q[(k + 1) % 3] == a)) k++;
  if (k == 3) return AQ_ERR_INTERNAL;
  int32_t w = q[(k + 2) % 3], n1[4] = {b, p, w, -1}, n2[4] = {p, a, w, -1};
  s = aq_q_add_elem(m, m->elem_domain[n], n1, n);
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[n], n2, -1);
  return s;
}

/* Split outer edge j of triangle t at its middle (on its segment). */
static aq_status split_mid(aq_q_ctx *c, int32_t t, int j, int32_t sg) {
  aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * t;
  int32_t a = q[j], b = q[(j + 1) % 3];
  double ra = (m->node_kind[b] == AQ_NODE_LINE || m->node_kind[b] == AQ_NODE_CURVE) && m->node_seg[b] == sg
                  ? m->node_u[b] : NAN;
  double rb = (m->node_kind[a] == AQ_NODE_LINE || m->node_kind[a] == AQ_NODE_CURVE) && m->node_seg[a] == sg
                  ? m->node_u[a] : NAN;
  double ua = seg_u(c, a, sg, ra), ub = seg_u(c, b, sg, rb), xy[2];
  aq_boundary_eval(c->bnd, sg, 0.5 * (ua + ub), xy);
  int32_t v = q[(j + 2) % 3], p;
  aq_status s = aq_q_add_node(m, xy, c->bnd->seg_curved[sg] ? AQ_NODE_CURVE : AQ_NODE_LINE, sg,
                              0.5 * (ua + ub), 0.5 * (m->spacing[a] + m->spacing[b]), &p);
  int32_t t1[4] = {a, p, v, -1}, t2[4] = {p, b, v, -1};
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[t], t1, t);
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[t], t2, -1);
  return s;
}

/* A pinch split on an interface changes the parity of both domains'
 * triangle counts, on an outer edge of one: each domain it changed gets
 * one more boundary node in the middle of an outer edge, the one longest
 * for its spacing among those whose triangle has an interior apex
 * (parity control's choice: where one more node disturbs the spacing
 * least; an apex on the boundary may be a strip's, whose ladder the node
 * would break), among the triangles no split changed (the adjacency is
 * theirs).  A domain without one stays odd (the pairing's odd-domain
 * step takes it). */
static aq_status mend_parity(aq_q_ctx *c, const int32_t *nbr, int32_t ne, const uint8_t *done,
                             const uint8_t *flip) {
  aq_mesh2d *m = c->m;
  for (int32_t dom = 0; dom < m->ndomains; dom++) {
    if (!flip[dom]) continue;
    int32_t best = -1, bsg = -1;
    int bj = 0;
    double bq = 0.0;
    for (int32_t t = 0; t < ne; t++) {
      const int32_t *q = m->conn + 4 * t;
      if (q[3] >= 0 || q[0] < 0 || done[t] || m->elem_domain[t] != dom) continue;
      for (int j = 0; j < 3; j++) {
        int32_t a = q[j], b = q[(j + 1) % 3], be = nbr[4 * t + j] < 0 ? aq_q_ctx_bnd_edge(c, a, b) : -1;
        if (be < 0 || !c->bnd->edge_seg || c->bnd->edge_seg[be] < 0 ||
            m->node_kind[q[(j + 2) % 3]] != AQ_NODE_INTERIOR)
          continue;
        double l = hypot(m->xy[2 * b] - m->xy[2 * a], m->xy[2 * b + 1] - m->xy[2 * a + 1]);
        double h = 0.5 * (m->spacing[a] + m->spacing[b]), sc = h > 0.0 ? l / h : 0.0;
        if (sc > bq) {
          bq = sc;
          best = t;
          bj = j;
          bsg = c->bnd->edge_seg[be];
        }
      }
    }
    if (best >= 0) {
      aq_status s = split_mid(c, best, bj, bsg);
      if (s != AQ_OK) return s;
      if (c->tpts) c->tpts[dom]++;
    }
  }
  return AQ_OK;
}

aq_status aq_quad_pinch_split(aq_q_ctx *ctx) {
  aq_mesh2d *m = ctx->m;
  int32_t nsplit = 0;
  if (!ctx->bnd) return AQ_OK;
  int32_t *nbr = NULL, ne = m->nelems;
  uint8_t *done = NULL; /* triangles a split changed: the adjacency is stale there */
  uint8_t *flip = NULL; /* [ndomains] 1: the splits changed the domain's parity */
  aq_status s = AQ_OK;
  for (int32_t t = 0; s == AQ_OK && t < ne; t++) {
    if (aq_q_nverts(m, t) != 3 || (done && done[t])) continue;
    for (int j = 0; j < 3; j++) {
      if (!nbr && ((s = aq_q_adjacency(m, &nbr)) != AQ_OK || !(done = calloc((size_t)ne + 1, 1)) ||
                   !(flip = calloc((size_t)m->ndomains + 1, 1)))) {
        if (s == AQ_OK) s = AQ_ERR_NOMEM;
        break;
      }
      int32_t n = nbr[4 * t + j], sg = -1;
      double tau = 0.0;
      if ((n >= 0 && done[n]) || !pinch_edge(ctx, t, j, n, &tau, &sg)) continue;
      s = split(ctx, t, j, n, tau, sg);
      done[t] = 1;
      flip[m->elem_domain[t]] ^= 1;
      if (n >= 0) {
        done[n] = 1;
        flip[m->elem_domain[n]] ^= 1;
      }
      nsplit++;
      if (ctx->tpts) ctx->tpts[m->elem_domain[t]]++;
      break;
    }
  }
  if (s == AQ_OK && nsplit > 0) s = mend_parity(ctx, nbr, ne, done, flip);
  free(nbr);
  free(done);
  free(flip);
  return s;
}
