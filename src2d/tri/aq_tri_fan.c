/* aq_tri_fan.c -- tri mode: graded fans at boundary nodes where the
 * boundary's edges jump in length (issue 20 item 3).
 *
 * Beside a thin wedge's tip, the neighbouring domain sees the tip edge
 * (as long as the tip point's spacing) next to edges 1 / sin(angle)
 * times shorter (as wide as the wedge): at the node P between them the
 * triangles must grow by that ratio within P's corner (180 degrees on a
 * straight side).  The front places one point per front edge by the
 * spacing; on the long edge the first one makes a right-angled triangle
 * that takes 45 degrees of P's corner for a growth of 1.4, the rest of
 * the corner is too narrow for the jump, and a fan of 10 to 16 degree
 * triangles stayed at P (no placement by the spacing alone, no later
 * point insertion or smoothing undid it: the long edge cannot be split,
 * the wedge's side of it would need its other side split too, down to
 * the tip).  So, after the domains are marked and before the front, each
 * corner at a line or curve node whose two boundary edges differ in
 * length by more than AQ_FAN_RATIO gets the spokes of a fan: n triangles
 * (one per AQ_FAN_STEP_DEG of the corner and at least one per growth of
 * AQ_FAN_MAX_GROWTH), spoke k at k / n of the corner from the short
 * edge, g^k times its length (g^n: the ratio).  With 6 triangles in 180
 * degrees a ratio of 57 (a 1-degree wedge) makes triangles of 30, 25 and
 * 125 degrees.  The spokes and the fan's outer edges are constrained, so
 * that later insertions do not cut the fan's triangles; the spokes'
 * spacing is AQ_FAN_H times their length, so that the front accepts the
 * fan's triangles as they are; and the spokes are the points right after
 * the frame (c->nseed), which the smoothing and the angle repair do not
 * move.  Quad meshes get no fans: the quad stage's floors were tuned on
 * the triangles of square mode. */
#include <math.h>
#include <stdlib.h>

#include "aq_boundary.h"
#include "aq_tri_internal.h"
#include "aq_tri_tuning.h"
#include "aq_types.h"

#define TRI_PI 3.14159265358979323846

static double angle_at(const aq_cdt *c, int32_t t, int i) {
  const int32_t *v = c->tv + 3 * t;
  const double *o = c->xy + 2 * v[i], *u = c->xy + 2 * v[aq_cdt_nextv(i)], *w = c->xy + 2 * v[aq_cdt_prevv(i)];
  double ux = u[0] - o[0], uy = u[1] - o[1], wx = w[0] - o[0], wy = w[1] - o[1];
  return atan2(fabs(ux * wy - uy * wx), ux * wx + uy * wy);
}

/* The corner at vertex i of t, t's edge i (from it) a boundary edge:
 * walking counter-clockwise to the next boundary edge, its far end *b
 * and the corner's angle.  0 if the walk leaves the domain or loops. */
static double corner_ccw(const aq_cdt *c, int32_t t, int i, int32_t *b) {
  int32_t v = c->tv[3 * t + i], u = t;
  int j = i;
  double sum = 0.0;
  for (int guard = 0; guard < AQ_FAN_MAX_STAR; guard++) {
    sum += angle_at(c, u, j);
    int e = aq_cdt_prevv(j); /* the edge ending at v */
    if ((c->tf[u] >> e) & 1) {
      *b = c->tv[3 * u + e];
      return sum;
    }
    int32_t h = c->tn[3 * u + e];
    if (h < 0) return 0.0;
    u = aq_cdt_tri_of(h);
    if (u == t || c->tdom[u] != c->tdom[t]) return 0.0;
    const int32_t *w = c->tv + 3 * u;
    j = w[0] == v ? 0 : w[1] == v ? 1 : 2;
  }
  return 0.0;
}

/* The spokes of the fan at point p of t's corner (vertex i) from
 * neighbour ia counter-clockwise to ib (angle phi): 2 if spokes were
 * inserted (t may be gone), 1 if there was nothing to do, 0 on OOM. */
static int fan_at(aq_cdt *c, int32_t t, int i, double phi, int32_t ia, int32_t ib) {
  int32_t p = c->tv[3 * t + i];
  /* copies: adding a point may move the coordinates */
  const double P[2] = {c->xy[2 * p], c->xy[2 * p + 1]}, A[2] = {c->xy[2 * ia], c->xy[2 * ia + 1]};
  const double B[2] = {c->xy[2 * ib], c->xy[2 * ib + 1]};
  double la = hypot(A[0] - P[0], A[1] - P[1]), lb = hypot(B[0] - P[0], B[1] - P[1]);
  double l = fmin(la, lb), ratio = fmax(la, lb) / l;
  if (!(ratio > AQ_FAN_RATIO) || phi > AQ_FAN_MAX_CORNER_DEG * TRI_PI / 180.0) return 1;
  int n = (int)ceil(phi / (AQ_FAN_STEP_DEG * TRI_PI / 180.0) - 1e-9);
  int ng = (int)ceil(log(ratio) / log(AQ_FAN_MAX_GROWTH) - 1e-9);
  if (n < ng) n = ng;
  if (n < 2) n = 2;
  double g = pow(ratio, 1.0 / n);
  /* from the short edge's direction, counter-clockwise from A or
   * clockwise from B */
  double th0 = la < lb ? atan2(A[1] - P[1], A[0] - P[0]) : atan2(B[1] - P[1], B[0] - P[0]);
  double dir = la < lb ? 1.0 : -1.0, hmax = fmax(c->h[ia], c->h[ib]);
  int32_t dom = c->tdom[t], prev = la < lb ? ia : ib, last = la < lb ? ib : ia;
  int kprev = 0; /* the spoke prev is (0: the short edge) */
  for (int k = 1; k < n; k++) {
    double r = l * pow(g, k), th = th0 + dir * phi * k / n;
    double x[2] = {P[0] + r * cos(th), P[1] + r * sin(th)};
    /* the walk starts at the long edge, in the part of the corner the
     * constrained spokes so far have not closed off */
    int32_t he = la < lb ? aq_cdt_find_edge(c, last, p) : aq_cdt_find_edge(c, p, last);
    int32_t tl = aq_cdt_locate(c, x, he >= 0 ? aq_cdt_tri_of(he) : t, 1);
    if (tl < 0 || c->tdom[tl] != dom) continue;
    double h = fmin(AQ_FAN_H * r, hmax);
    int32_t ip = aq_cdt_add_point(c, x[0], x[1], h);
    if (ip < 0) return 0;
    if (c->h0) c->h0[ip] = h;
    int rr = aq_cdt_insert(c, ip, tl, 2, AQ_MIN_DIST_BOUNDARY * r);
    if (rr < 0) return 0;
    if (rr == AQ_INS_REJECT) {
      c->np--;
      continue;
    }
    c->nseed++;
    /* the spoke and the outer edge kept as they are by the front */
    aq_status st = aq_cdt_constrain_edge(c, p, ip);
    if (st == AQ_OK) st = aq_cdt_constrain_edge(c, prev, ip);
    if (st == AQ_ERR_NOMEM) return 0;
    prev = ip;
    kprev = k;
  }
  if (prev == (la < lb ? ia : ib)) return 1;
  /* The outer edge to the long edge's far end only when the fan's last
   * spoke stands: from an earlier one (the last spokes refused, near the
   * boundary) it would cut across the far end's own corner, and a
   * 40.3-degree river junction corner there was split 24 + 16 degrees
   * (test_river_sweep's basin variants); the front fills that part. */
  if (kprev != n - 1) return 2;
  return aq_cdt_constrain_edge(c, prev, last) == AQ_ERR_NOMEM ? 0 : 2;
}

aq_status aq_tri_seed_fans(aq_cdt *c, const aq_boundary *b) {
  if (c->np != c->frame + 3) return AQ_OK; /* seeds come right after the frame */
  int32_t nt0 = c->nt;
  for (int32_t t = 0; t < nt0; t++) {
    if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
    for (int i = 0; i < 3; i++) {
      int32_t v = c->tv[3 * t + i];
      if (v >= c->nbnd || !b->kind || b->kind[v] == AQ_NODE_FIXED) continue;
      if (!((c->tf[t] >> i) & 1)) continue; /* the corner starts at t's edge i */
      int32_t ia = c->tv[3 * t + aq_cdt_nextv(i)], ib = -1;
      double phi = corner_ccw(c, t, i, &ib);
      int r = phi > 0.0 && ib >= 0 ? fan_at(c, t, i, phi, ia, ib) : 1;
      if (r == 0) return AQ_ERR_NOMEM;
      if (r == 2) break; /* t was rewritten */
    }
  }
  return AQ_OK;
}
