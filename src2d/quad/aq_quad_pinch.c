/* aq_quad_pinch.c -- a pinch's sliver split at the foot of its apex.
 *
 * A model point almost on the edge across (a strip narrowing to a gap far
 * under the spacing, tests/data/models/thin_strip_pinch.aqm: 2.6e-7 m
 * under a 0.5 m strip) leaves a sliver triangle whose edge passes over
 * the point.  A quad mesh of the strip there is a ladder, each rung from
 * a node on one side to one facing it on the other; the point needs one
 * of its own, and a node of the other side moved there can leave the
 * two sides' counts between the pinch and the next fixed rung unequal (a
 * quad with three nodes on one side: a straight corner).  So the edge is
 * split at the foot of the point.  For the same reason, where the slivers
 * around a pinch leave a side node without a partner (two slivers'
 * closed edges at it), the edge across gets one at its foot, joined to it
 * by a flip; at a strip's end where the chain's ladder left the corner
 * triangle over on a first try (one side a node more than the other
 * between the run and the end), that node gets one the same way (the
 * ladder slid it onto the end's corner and left the corner triangle
 * degenerate, for a template that spoilt the end: sj 0.15 and corners of
 * 171 degrees, then the safety net).  Only there: where the ladder's
 * pairing ends with the corner's neighbour, the geometry is the same and
 * the end needs no partner (a partner there took 8 of 315 generated
 * pinches under the floors).  The parity these
 * splits change is mended on an outer edge
 * (mend_edge), or none is made.  The feature-size limit can grade the
 * strip down to a gap too wide for the split (1e-4 m: slivers 0.06 of
 * their edge); a model point that near the edge across for the model's
 * spacing gets the side nodes' partners all the same.  A model point
 * further off, but still that near for the model's spacing, with no
 * narrower pinch beside it (a gap of 1e-2 m under a spacing of 2.1:
 * 0.005 of the edge across, tests/data/models/pinch_wide_gap_net.aqm),
 * is split by a wider limit, and so are its neighbours' slivers: without
 * a partner across, its quads folded and went to the safety net.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_pinch_internal.h"

/* Parameter of boundary node v on straight segment sg (uref: beside it). */
static double seg_u(const aq_q_ctx *c, int32_t v, int32_t sg, double uref) {
  return aq_q_node_u_on_seg(c->m, c->bnd, v, sg, uref);
}

/* 3 if edge j of triangle t (its neighbour n across, -1 none) is a pinch
 * edge to split, its apex under flat (AQ_QUAD_PINCH_FLAT, or _WIDE where
 * mark_wide says) of the edge over it; if its apex is a model point over it nearer than
 * AQ_QUAD_PINCH_SEEN of the model's spacing that needs no split: 2 where
 * the apex is at least AQ_QUAD_PINCH_FLAT of the edge over it (the
 * feature-size limit graded the strip down to the gap), 1 where it is
 * flatter (its foot near an end); else 0.  *tau: the apex's foot on it,
 * as a share from its first node. */
static int pinch_edge(const aq_q_ctx *c, int32_t t, int j, int32_t n, double flat, double *tau, int32_t *seg) {
  const aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * t;
  int32_t a = q[j], b = q[(j + 1) % 3], v = q[(j + 2) % 3];
  if (v >= m->nbnodes || !c->bnd) return 0; /* (a loop's node: a well near an edge is no pinch) */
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
  if (h < flat && *tau > AQ_QUAD_PINCH_MARGIN && *tau < 1.0 - AQ_QUAD_PINCH_MARGIN) return 3;
  if (m->node_kind[v] != AQ_NODE_FIXED || !(*tau >= 0.0 && *tau <= 1.0)) return 0;
  const aq_boundary *bd = c->bnd; /* (the model's spacing: the feature-size limit grades it down) */
  double sp = bd->spacing_model && v < bd->nnodes ? bd->spacing_model[v] : m->spacing[v];
  if (!(h * sqrt(l2) < AQ_QUAD_PINCH_SEEN * sp)) return 0;
  return h >= AQ_QUAD_PINCH_FLAT ? 2 : 1;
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
static aq_status split_mid(aq_q_ctx *c, int32_t t, int j) {
  aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * t;
  int32_t a = q[j], b = q[(j + 1) % 3], v = q[(j + 2) % 3], p;
  aq_status s = aq_q_add_edge_mid(c, a, b, &p);
  int32_t t1[4] = {a, p, v, -1}, t2[4] = {p, b, v, -1};
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[t], t1, t);
  if (s == AQ_OK) s = aq_q_add_elem(m, m->elem_domain[t], t2, -1);
  return s;
}

/* A pinch split on an interface changes the parity of both domains'
 * triangle counts, on an outer edge of one's: each domain it changed gets
 * one more boundary node in the middle of an outer edge (parity
 * control's choice: the one longest for its spacing, where one more node
 * disturbs the spacing least), of a triangle no split changes; first
 * among those with an interior apex (an apex on the boundary may be a
 * strip's, whose ladder the node would break), then among those whose
 * apex is at least AQ_QUAD_PINCH_MEND_H of the edge above it (not a
 * sliver: a strip with no interior node, thin_strip_pinch with the strip
 * 0.3 wide and --no-feature-size).  *t, *j: the edge, t -1 if none. */
static void mend_edge(const aq_q_ctx *c, const int32_t *nbr, int32_t ne, const uint8_t *done, int32_t dom,
                      int32_t *bt, int *bj) {
  const aq_mesh2d *m = c->m;
  double bq = 0.0;
  *bt = -1;
  for (int32_t t = 0; t < ne; t++) {
    const int32_t *q = m->conn + 4 * t;
    if (q[3] >= 0 || q[0] < 0 || done[t] || m->elem_domain[t] != dom) continue;
    for (int j = 0; j < 3; j++) {
      int32_t a = q[j], b = q[(j + 1) % 3], v = q[(j + 2) % 3];
      int32_t be = nbr[4 * t + j] < 0 ? aq_q_ctx_bnd_edge(c, a, b) : -1;
      if (be < 0 || !c->bnd->edge_seg || c->bnd->edge_seg[be] < 0) continue;
      const double *pa = m->xy + 2 * a, *pb = m->xy + 2 * b, *pv = m->xy + 2 * v;
      double dx = pb[0] - pa[0], dy = pb[1] - pa[1], l2 = dx * dx + dy * dy;
      double ht = l2 > 0.0 ? (dx * (pv[1] - pa[1]) - dy * (pv[0] - pa[0])) / l2 : 0.0;
      int tier = m->node_kind[v] == AQ_NODE_INTERIOR ? 2 : ht >= AQ_QUAD_PINCH_MEND_H;
      double h = 0.5 * (m->spacing[a] + m->spacing[b]), sc = h > 0.0 ? sqrt(l2) / h : 0.0;
      if (tier > 0 && tier * 1e6 + sc > bq) {
        bq = tier * 1e6 + sc;
        *bt = t;
        *bj = j;
      }
    }
  }
}

/* 1 if the apex of triangle t lies nearer the line of its edge j than
 * AQ_QUAD_PINCH_SEEN of the model's spacing there. */
static int near_for_spacing(const aq_q_ctx *c, int32_t t, int j) {
  const aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * t;
  int32_t v = q[(j + 2) % 3];
  const double *pa = m->xy + 2 * q[j], *pb = m->xy + 2 * q[(j + 1) % 3], *pv = m->xy + 2 * v;
  double dx = pb[0] - pa[0], dy = pb[1] - pa[1], l = sqrt(dx * dx + dy * dy);
  double sp = c->bnd->spacing_model && v < c->bnd->nnodes ? c->bnd->spacing_model[v] : m->spacing[v];
  return l > 0.0 && fabs(dx * (pv[1] - pa[1]) - dy * (pv[0] - pa[0])) / l < AQ_QUAD_PINCH_SEEN * sp;
}

/* Sets bit to in wide at every node of a triangle with a node whose
 * bit from is set. */
static void spread(const aq_mesh2d *m, int32_t ne, uint8_t *wide, uint8_t from, uint8_t to) {
  for (int32_t t = 0; t < ne; t++) {
    const int32_t *q = m->conn + 4 * t;
    if (aq_q_nverts(m, t) != 3 || !((wide[q[0]] | wide[q[1]] | wide[q[2]]) & from)) continue;
    for (int i = 0; i < 3; i++) wide[q[i]] |= to;
  }
}

/* The nodes whose pinch edges are split by AQ_QUAD_PINCH_WIDE, bit 1 or 2
 * of wide (zeroed, a byte per node; bits 4, 8 and 16 are scratch): a
 * model point (2) that is the apex of a pinch edge by that limit and
 * nearer its edge than AQ_QUAD_PINCH_SEEN of the model's spacing (16),
 * and the nodes of the triangles at it (1: the side nodes beside it,
 * whose slivers get their split with it); not where a pinch by
 * AQ_QUAD_PINCH_FLAT is or a triangle away (4, 8): that pinch's split and
 * partners already hold the strip there (the strip's corner point 0.87 m
 * from a pinch of 1e-3 m, marked, changed 6 of 420 generated meshes, 3 a
 * little worse).  One walk over the edges: a pinch edge by the narrow
 * limit is one by the wide limit too. */
static void mark_wide(const aq_q_ctx *c, const int32_t *nbr, int32_t ne, uint8_t *wide) {
  const aq_mesh2d *m = c->m;
  for (int32_t t = 0; t < ne; t++)
    for (int j = 0; aq_q_nverts(m, t) == 3 && j < 3; j++) {
      int32_t v = m->conn[4 * t + (j + 2) % 3], sg = -1;
      double tau = 0.0;
      if (pinch_edge(c, t, j, nbr[4 * t + j], AQ_QUAD_PINCH_WIDE, &tau, &sg) != 3) continue;
      if (pinch_edge(c, t, j, nbr[4 * t + j], AQ_QUAD_PINCH_FLAT, &tau, &sg) == 3) wide[v] |= 4;
      else if (m->node_kind[v] == AQ_NODE_FIXED && near_for_spacing(c, t, j)) wide[v] |= 16;
    }
  spread(m, ne, wide, 4, 8);
  for (int32_t v = 0; v < m->nnodes; v++) /* (not with a narrow pinch near) */
    if ((wide[v] & 16) && !(wide[v] & 12)) wide[v] |= 2;
  spread(m, ne, wide, 2, 1);
}

/* The pinch splits found (up to cap: t, j, n, sg in is[4 k], tau in
 * ts[k]) with the triangles they change in done and the domains whose
 * parity they change in flip; returns the count.  *seen: the highest
 * pinch_edge kind found. */
static int32_t find_pinches(const aq_q_ctx *c, const int32_t *nbr, int32_t ne, const uint8_t *wide,
                            uint8_t *done, uint8_t *flip, int32_t *is, double *ts, int *seen) {
  const aq_mesh2d *m = c->m;
  int32_t k = 0;
  for (int32_t t = 0; t < ne; t++) {
    if (aq_q_nverts(m, t) != 3 || done[t]) continue;
    for (int j = 0; j < 3; j++) {
      int32_t n = nbr[4 * t + j], sg = -1;
      double tau = 0.0;
      double flat = wide[m->conn[4 * t + (j + 2) % 3]] & 3 ? AQ_QUAD_PINCH_WIDE : AQ_QUAD_PINCH_FLAT;
      int kind = n >= 0 && done[n] ? 0 : pinch_edge(c, t, j, n, flat, &tau, &sg);
      *seen = kind > *seen ? kind : *seen;
      if (kind < 3) continue;
      done[t] = 1;
      flip[m->elem_domain[t]] ^= 1;
      if (n >= 0) {
        done[n] = 1;
        flip[m->elem_domain[n]] ^= 1;
      }
      int32_t e[4] = {t, j, n, sg};
      memcpy(is + 4 * k, e, sizeof e);
      ts[k++] = tau;
      break;
    }
  }
  return k;
}

/* --- side nodes without a partner across ------------------------------ */

/* 1 if edge j of triangle t is closed (outer, interface, boundary). */
static int closed_e(const aq_q_ctx *c, const int32_t *nbr, int32_t t, int j) {
  return aq_q_edge_closed(c->m, &c->bix, t, j, nbr[4 * t + j]);
}

/* The closed edge of t if t is a sliver of a strip: a strip triangle
 * (aq_q_strip_tri) with its nodes the loops' (not a well's, which is no
 * interior node either: a well near an edge is no pinch), its apex under
 * AQ_QUAD_PINCH_MISMATCH_FLAT of that edge over it; else -1. */
static int sliver_edge(const aq_q_ctx *c, const int32_t *nbr, int32_t t) {
  const aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * t;
  int jc = -1;
  if (q[0] < 0 || q[3] >= 0 || q[0] >= m->nbnodes || q[1] >= m->nbnodes || q[2] >= m->nbnodes ||
      !aq_q_strip_tri(m, &c->bix, t, nbr + 4 * t, &jc, NULL))
    return -1;
  const double *a = m->xy + 2 * q[jc], *b = m->xy + 2 * q[(jc + 1) % 3], *v = m->xy + 2 * q[(jc + 2) % 3];
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  return l2 > 0.0 && (dx * (v[1] - a[1]) - dy * (v[0] - a[0])) / l2 < AQ_QUAD_PINCH_MISMATCH_FLAT ? jc : -1;
}

/* Share along edge j of t (from its first node) of the foot of point x. */
static double foot_on(const aq_mesh2d *m, int32_t t, int j, const double *x) {
  const int32_t *q = m->conn + 4 * t;
  const double *a = m->xy + 2 * q[j], *b = m->xy + 2 * q[(j + 1) % 3];
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  return l2 > 0.0 ? ((x[0] - a[0]) * dx + (x[1] - a[1]) * dy) / l2 : NAN;
}

/* A mismatch of the sides' node counts: slivers a and b (neighbours
 * across an edge x-u) with their closed edges both at x, so x has no
 * partner across; its partner goes on the closed edge at u of the sliver
 * d beyond b (or beyond a) that holds x's foot.  Found: 1, the split in
 * rec (d, its edge, the triangle across it, the segment, the triangle to
 * flip with the half at u) and *tau. */
static int mismatch(const aq_q_ctx *c, const int32_t *nbr, const uint8_t *done, int32_t a, int32_t b,
                    int32_t rec[5], double *tau) {
  const aq_mesh2d *m = c->m;
  int ja = sliver_edge(c, nbr, a), jb = sliver_edge(c, nbr, b);
  if (ja < 0 || jb < 0) return 0;
  const int32_t *qa = m->conn + 4 * a, *qb = m->conn + 4 * b;
  int32_t x = -1;
  for (int i = 0; i < 2; i++)
    for (int k = 0; k < 2; k++)
      if (qa[(ja + i) % 3] == qb[(jb + k) % 3]) x = qa[(ja + i) % 3];
  if (x < 0) return 0; /* (their closed edges on opposite sides) */
  for (int side = 0; side < 2; side++) {
    int32_t t = side ? a : b, o = side ? b : a; /* d lies beyond t, away from o */
    const int32_t *qt = m->conn + 4 * t;
    for (int k = 0; k < 3; k++) {
      int32_t d = nbr[4 * t + k];
      if (d < 0 || d == o || closed_e(c, nbr, t, k) || done[d]) continue;
      int jd = sliver_edge(c, nbr, d);
      int32_t nd = jd >= 0 ? nbr[4 * d + jd] : -1, be = -1;
      if (jd < 0 || (nd >= 0 && (done[nd] || m->elem_domain[nd] == m->elem_domain[d]))) continue;
      const int32_t *qd = m->conn + 4 * d;
      be = aq_q_ctx_bnd_edge(c, qd[jd], qd[(jd + 1) % 3]);
      if (be < 0 || !c->bnd->edge_seg || c->bnd->edge_seg[be] < 0 || c->bnd->seg_curved[c->bnd->edge_seg[be]])
        continue;
      double f = foot_on(m, d, jd, m->xy + 2 * x);
      if (!(f > 0.0 && f < 1.0) || (qd[jd] != qt[(k + 1) % 3] && qd[(jd + 1) % 3] != qt[(k + 1) % 3] &&
                                     qd[jd] != qt[k] && qd[(jd + 1) % 3] != qt[k]))
        continue;
      *tau = fmin(fmax(f, AQ_QUAD_PINCH_MARGIN), 1.0 - AQ_QUAD_PINCH_MARGIN);
      int32_t r[5] = {d, jd, nd, c->bnd->edge_seg[be], t};
      memcpy(rec, r, sizeof r);
      return 1;
    }
  }
  return 0;
}

/* A mismatch at a strip's end: t a corner triangle there (its nodes the
 * loops', two closed edges meeting at a corner of at least
 * AQ_QUAD_PINCH_END_SJ, the strip's end and a side, that corner node set
 * in c->end_req, non-NULL), its open edge x-p to
 * a sliver d whose closed edge is at p and whose apex is x: the rungs p-q
 * (the end) and p-x share p, so x has no partner across; its partner
 * goes on d's closed edge at x's foot (d's halves then pair, the one at p
 * with t, the other with the strip's next sliver).  Found: 1, the split
 * in rec as mismatch's (no triangle to flip: -1) and *tau.  (A ladder
 * slid x onto the end's corner q instead, the triangle t left over
 * degenerate: tests/data/models/pinch_far_end_net.aqm, --no-feature-size.) */
static int end_mismatch(const aq_q_ctx *c, const int32_t *nbr, const uint8_t *done, int32_t t, int32_t rec[5],
                        double *tau) {
  const aq_mesh2d *m = c->m;
  const int32_t *qt = m->conn + 4 * t;
  int jo = -1;
  if (qt[0] < 0 || qt[3] >= 0 || done[t]) return 0;
  int32_t corner = aq_q_corner_tri(m, &c->bix, t, nbr + 4 * t, &jo);
  if (corner < 0 || !c->end_req[corner]) return 0;
  const double *xy = m->xy; /* (a strip's end, not a tip) */
  if (aq_q_corner_sj(xy + 2 * qt[(jo + 1) % 3], xy + 2 * corner, xy + 2 * qt[jo]) < AQ_QUAD_PINCH_END_SJ) return 0;
  int32_t d = nbr[4 * t + jo];
  int jd = d >= 0 && !done[d] ? sliver_edge(c, nbr, d) : -1;
  if (jd < 0) return 0;
  const int32_t *qd = m->conn + 4 * d;
  int32_t x = qd[(jd + 2) % 3], nd = nbr[4 * d + jd]; /* (d's apex) */
  if ((x != qt[jo] && x != qt[(jo + 1) % 3]) || (nd >= 0 && (done[nd] || m->elem_domain[nd] == m->elem_domain[d])))
    return 0;
  int32_t be = aq_q_ctx_bnd_edge(c, qd[jd], qd[(jd + 1) % 3]);
  if (be < 0 || !c->bnd->edge_seg || c->bnd->edge_seg[be] < 0 || c->bnd->seg_curved[c->bnd->edge_seg[be]])
    return 0;
  double f = foot_on(m, d, jd, m->xy + 2 * x);
  if (!(f > 0.0 && f < 1.0)) return 0;
  *tau = fmin(fmax(f, AQ_QUAD_PINCH_MARGIN), 1.0 - AQ_QUAD_PINCH_MARGIN);
  int32_t r[5] = {d, jd, nd, c->bnd->edge_seg[be], -1};
  memcpy(rec, r, sizeof r);
  return 1;
}

/* Mismatch r (see mismatch) recorded as the k-th: the triangles it splits
 * done, the parity of their domains flipped; returns k + 1. */
static int32_t record_mismatch(const aq_mesh2d *m, const int32_t r[5], double tau, uint8_t *done, uint8_t *flip,
                               int32_t *is, double *ts, int32_t k) {
  done[r[0]] = 1;
  flip[m->elem_domain[r[0]]] ^= 1;
  if (r[2] >= 0) {
    done[r[2]] = 1;
    flip[m->elem_domain[r[2]]] ^= 1;
  }
  memcpy(is + 5 * k, r, 5 * sizeof *r);
  ts[k] = tau;
  return k + 1;
}

/* Mismatches (see mismatch) among the slivers no split changes: up to
 * ne, recorded in is (5 each) and ts, the triangles they change in done,
 * the domains whose parity they change in flip. */
static int32_t find_mismatches(const aq_q_ctx *c, const int32_t *nbr, int32_t ne, int mids, uint8_t *done,
                               uint8_t *flip, int32_t *is, double *ts) {
  const aq_mesh2d *m = c->m;
  int32_t k = 0;
  for (int32_t a = 0; mids && a < ne; a++)
    for (int j = 0; j < 3 && !done[a]; j++) {
      int32_t b = nbr[4 * a + j], r[5];
      double tau;
      if (b <= a || done[b] || closed_e(c, nbr, a, j) || !mismatch(c, nbr, done, a, b, r, &tau)) continue;
      done[a] = done[b] = 1;
      k = record_mismatch(m, r, tau, done, flip, is, ts, k);
    }
  for (int32_t t = 0; c->end_req && t < ne; t++) { /* and at the strips' ends the chain asked for */
    int32_t r[5];
    double tau;
    if (!end_mismatch(c, nbr, done, t, r, &tau)) continue;
    done[t] = 1;
    k = record_mismatch(m, r, tau, done, flip, is, ts, k);
  }
  return k;
}

/* Triangles t and h (sharing an edge) flipped to the other diagonal if
 * both new ones are positive. */
static void flip_pair(aq_mesh2d *m, int32_t t, int32_t h) {
  int32_t *qt = m->conn + 4 * t, *qh = m->conn + 4 * h;
  for (int k = 0; k < 3; k++)
    for (int l = 0; l < 3; l++)
      if (qt[k] == qh[(l + 1) % 3] && qt[(k + 1) % 3] == qh[l]) {
        int32_t s0 = qt[k], s1 = qt[(k + 1) % 3], ot = qt[(k + 2) % 3], oh = qh[(l + 2) % 3];
        int32_t n1[3] = {s0, oh, ot}, n2[3] = {oh, s1, ot};
        const double *x = m->xy;
        double c1 = (x[2 * oh] - x[2 * s0]) * (x[2 * ot + 1] - x[2 * s0 + 1]) -
                    (x[2 * oh + 1] - x[2 * s0 + 1]) * (x[2 * ot] - x[2 * s0]);
        double c2 = (x[2 * s1] - x[2 * oh]) * (x[2 * ot + 1] - x[2 * oh + 1]) -
                    (x[2 * s1 + 1] - x[2 * oh + 1]) * (x[2 * ot] - x[2 * oh]);
        if (c1 <= 0.0 || c2 <= 0.0) return;
        memcpy(qt, n1, sizeof n1);
        memcpy(qh, n2, sizeof n2);
        return;
      }
}

aq_status aq_quad_pinch_split(aq_q_ctx *ctx, int *pinch) {
  aq_mesh2d *m = ctx->m;
  *pinch = 0;
  if (!ctx->bnd) return AQ_OK;
  int32_t *nbr = NULL, ne = m->nelems, nd = m->ndomains;
  aq_status s = aq_q_adjacency(m, &nbr);
  uint8_t *done = calloc((size_t)ne + 1, 1); /* triangles a split changes */
  uint8_t *flip = calloc((size_t)nd + 1, 1); /* 1: the splits change the domain's parity */
  int32_t *is = malloc(((size_t)4 * ne + 4) * sizeof *is), *mend = malloc(((size_t)2 * nd + 2) * sizeof *mend);
  double *ts = malloc(((size_t)ne + 1) * sizeof *ts);
  uint8_t *wide = calloc((size_t)m->nnodes + 1, 1); /* mark_wide's */
  if (s == AQ_OK && (!done || !flip || !is || !ts || !mend || !wide)) s = AQ_ERR_NOMEM;
  int seen = 0;
  if (s == AQ_OK) mark_wide(ctx, nbr, ne, wide);
  int32_t np = s == AQ_OK ? find_pinches(ctx, nbr, ne, wide, done, flip, is, ts, &seen) : 0;
  int32_t *ms = malloc(((size_t)5 * ne + 5) * sizeof *ms);
  double *mt = malloc(((size_t)ne + 1) * sizeof *mt);
  if (s == AQ_OK && (!ms || !mt)) s = AQ_ERR_NOMEM;
  *pinch = seen > 0;
  int32_t nm = s == AQ_OK && (seen >= 2 || ctx->end_req)
                   ? find_mismatches(ctx, nbr, ne, seen >= 2, done, flip, ms, mt)
                   : 0;
  int ok = np + nm > 0; /* (every domain the splits make odd has its mend, or no split is made) */
  for (int32_t d = 0; ok && d < nd; d++) {
    int j = 0;
    mend[2 * d] = -1;
    if (flip[d]) mend_edge(ctx, nbr, ne, done, d, &mend[2 * d], &j);
    mend[2 * d + 1] = j;
    ok = !flip[d] || mend[2 * d] >= 0;
  }
  for (int32_t k = 0; ok && s == AQ_OK && k < np; k++) {
    s = split(ctx, is[4 * k], is[4 * k + 1], is[4 * k + 2], ts[k], is[4 * k + 3]);
    if (ctx->tpts) ctx->tpts[m->elem_domain[is[4 * k]]]++;
  }
  for (int32_t k = 0; ok && s == AQ_OK && k < nm; k++) { /* the partner, then the flip that joins it */
    const int32_t *r = ms + 5 * k, *qd = m->conn + 4 * r[0];
    int32_t u = r[4] >= 0 && (qd[r[1]] == m->conn[4 * r[4]] || qd[r[1]] == m->conn[4 * r[4] + 1] ||
                              qd[r[1]] == m->conn[4 * r[4] + 2])
                    ? qd[r[1]] : qd[(r[1] + 1) % 3];
    int32_t half = qd[r[1]] == u ? r[0] : m->nelems; /* (split: the first half in d's slot) */
    s = split(ctx, r[0], r[1], r[2], mt[k], r[3]);
    if (s == AQ_OK && r[4] >= 0) flip_pair(m, r[4], half);
    if (ctx->tpts) ctx->tpts[m->elem_domain[r[0]]]++;
  }
  for (int32_t d = 0; ok && s == AQ_OK && d < nd; d++)
    if (mend[2 * d] >= 0) {
      s = split_mid(ctx, mend[2 * d], mend[2 * d + 1]);
      if (ctx->tpts) ctx->tpts[d]++;
    }
  free(nbr);
  free(done);
  free(flip);
  free(is);
  free(ts);
  free(wide);
  free(mend);
  free(ms);
  free(mt);
  return s;
}
