/* aq_quad_tip.c -- narrow tips of the triangle mesh, opened before the
 * pairing.
 *
 * Where a domain meets a model point (a corner or a junction of domains)
 * in a narrow wedge, its only triangle there, t0 = (c, a, b), has edges
 * (c, a) and (b, c) on the boundary, so the pairing must join it to the
 * triangle t1 across (a, b).  If the third node of t1 is a boundary node
 * too (a thin wedge with no interior node near its tip), the quad of the
 * two has a straight corner at a or b; no later re-split mends that
 * without halving the wedge angle at c (two quads there), which leaves
 * it with a scaled Jacobian of about sin(angle / 2).  So the edge of t1
 * that crosses the wedge from x is split at its middle p first (with the
 * triangle beyond it): t0 then pairs with (a, b, p) into the quad
 * (c, a, p, b), which keeps the whole wedge angle at c, and p lies in
 * four triangles, so it does not end as a node of two quads.  Each split
 * adds one interior node and two triangles, which keeps every domain's
 * triangle count even.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_strip_internal.h"
#include "aq_quad_tip_internal.h"

/* 1 if corner j of triangle t is a narrow tip: a model point whose two
 * edges in t lie on the boundary, with an angle under AQ_QUAD_TIP_MAX_ANGLE, and
 * the edge across it inside the domain. */
static int is_tip(const aq_mesh2d *m, const aq_q_bnd_index *bix, int32_t t, int j) {
  const int32_t *q = m->conn + 4 * t;
  int32_t c = q[j], a = q[(j + 1) % 3], b = q[(j + 2) % 3];
  if (m->node_kind[c] != AQ_NODE_FIXED) return 0;
  const double *pc = m->xy + 2 * c, *pa = m->xy + 2 * a, *pb = m->xy + 2 * b;
  double ux = pa[0] - pc[0], uy = pa[1] - pc[1], vx = pb[0] - pc[0], vy = pb[1] - pc[1];
  if (atan2(ux * vy - uy * vx, ux * vx + uy * vy) > AQ_QUAD_TIP_MAX_ANGLE) return 0;
  return aq_q_bnd_edge(bix, m->nbnodes, c, a) >= 0 &&
         aq_q_bnd_edge(bix, m->nbnodes, b, c) >= 0 &&
         aq_q_bnd_edge(bix, m->nbnodes, a, b) < 0;
}

aq_status aq_quad_open_tips(aq_q_ctx *ctx, int32_t *added) {
  aq_mesh2d *m = ctx->m;
  const aq_q_bnd_index *bix = &ctx->bix;
  int32_t *tpts = ctx->tpts;
  *added = 0;
  if (!ctx->bnd || m->nelems <= 0) return AQ_OK;
  int32_t ne = m->nelems;
  aq_status s = AQ_OK;
  /* most meshes have no narrow tip: look before building anything */
  int any = 0;
  for (int32_t t = 0; s == AQ_OK && t < ne && !any; t++)
    for (int j = 0; j < 3 && !any; j++) {
      int32_t c = m->conn[4 * t + j]; /* (a tip is a boundary node: numbered first) */
      if (c < m->nbnodes && m->node_kind[c] == AQ_NODE_FIXED) any = is_tip(m, bix, t, j);
    }
  if (!any) return AQ_OK;
  int32_t *nbr = NULL; /* nbr[4e+j]: element across edge (j, j+1) */
  s = aq_q_adjacency(m, &nbr);
  uint8_t *split = calloc((size_t)ne + 1, 1); /* changed by an earlier tip */
  if (s == AQ_OK && !split) s = AQ_ERR_NOMEM;
  for (int32_t t = 0; s == AQ_OK && t < ne; t++) {
    for (int j = 0; j < 3 && s == AQ_OK; j++) {
      int32_t c = m->conn[4 * t + j];
      if (split[t] || c >= m->nbnodes || m->node_kind[c] != AQ_NODE_FIXED ||
          !is_tip(m, bix, t, j) || aq_quad_strip_at_tip(m, bix, nbr, t, j))
        continue; /* (a ladder's tip stays as it is: aq_quad_strip.c) */
      const int32_t *q = m->conn + 4 * t;
      int32_t a = q[(j + 1) % 3], b = q[(j + 2) % 3];
      int32_t dom = m->elem_domain[t], t1 = nbr[4 * t + (j + 1) % 3]; /* across (a, b) */
      if (t1 < 0 || split[t1] || m->elem_domain[t1] != dom) continue;
      int32_t r[3];
      memcpy(r, m->conn + 4 * t1, sizeof r);
      int kx = r[0] != a && r[0] != b ? 0 : r[1] != a && r[1] != b ? 1 : 2;
      if (m->node_kind[r[kx]] == AQ_NODE_INTERIOR) continue; /* the tip has its interior node */
      /* the edge of t1 at x that crosses the wedge (the other lies on its
       * side, or both cross it: the longer) */
      int kk = -1;
      double best = -1.0;
      for (int side = 0; side < 2; side++) {
        int k = side ? kx : (kx + 2) % 3; /* edge (r[k], r[k+1]) contains x */
        int32_t u = r[k], w = r[(k + 1) % 3];
        if (aq_q_bnd_edge(bix, m->nbnodes, u, w) >= 0) continue;
        double l = hypot(m->xy[2 * w] - m->xy[2 * u], m->xy[2 * w + 1] - m->xy[2 * u + 1]);
        if (l > best) {
          best = l;
          kk = k;
        }
      }
      if (kk < 0) continue;
      int32_t u = r[kk], w = r[(kk + 1) % 3], z = r[(kk + 2) % 3];
      int32_t t2 = nbr[4 * t1 + kk]; /* across (u, w) */
      if (t2 < 0 || split[t2] || t2 == t || m->elem_domain[t2] != dom) continue;
      int32_t y = -1;
      for (int k = 0; k < 3; k++)
        if (m->conn[4 * t2 + k] != u && m->conn[4 * t2 + k] != w) y = m->conn[4 * t2 + k];
      /* the middle of (u, w) splits t1 = (u, w, z) and t2 = (w, u, y) */
      double p[2] = {0.5 * (m->xy[2 * u] + m->xy[2 * w]), 0.5 * (m->xy[2 * u + 1] + m->xy[2 * w + 1])};
      int32_t v;
      s = aq_q_add_node(m, p, AQ_NODE_INTERIOR, -1, 0.0, 0.5 * (m->spacing[u] + m->spacing[w]), &v);
      const int32_t nt[4][4] = {{u, v, z, -1}, {v, w, z, -1}, {w, v, y, -1}, {v, u, y, -1}};
      const int32_t slot[4] = {t1, -1, t2, -1};
      for (int k = 0; k < 4 && s == AQ_OK; k++) s = aq_q_add_elem(m, dom, nt[k], slot[k]);
      if (s == AQ_OK) {
        split[t1] = split[t2] = 1;
        (*added)++;
        if (tpts) tpts[dom]++;
      }
    }
  }
  free(nbr);
  free(split);
  return s;
}
