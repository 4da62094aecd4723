/* aq_quad_strip.c -- the triangle strips of thin tips, paired as a
 * ladder.
 *
 * Near a thin tip with no interior node the triangles form a strip
 * between the two sides: each has one boundary edge and its other two
 * edges cross the strip.  Paired two by two in order, the strip becomes
 * a ladder of quads with two nodes on each side.  The advancing front
 * pairs each strip triangle with the better of its two neighbours, in
 * triangle order, and so leaves single triangles in the middle of the
 * strip (tests: test_quad_floors, graded and turned wedges of 0.5 to 3
 * degrees); the residual steps then join them across the strip, which
 * leaves quads with three nodes on one side (corners of 170 to 178
 * degrees at boundary nodes) and re-split quads far under the floor.
 * So the strip beyond each thin tip is paired in order before the front,
 * from the tip outwards.  The tip triangle itself stays unpaired (a
 * pair with its neighbour would put a straight corner on the side), as
 * does the residual at the strip's far end; after the pairing the two
 * are joined along the ladder (aq_quad_strip_join): the crossed edges
 * made to face each other, a spine node in the middle of each, every
 * ladder quad split in two along the spine and the tip triangle one quad
 * that keeps the whole tip angle.  (The parity of the strip leaves no
 * other way: the tip triangle has an odd boundary, and only a path to
 * another residual makes it even.)  At the tip of a junction polygon
 * (both sides interfaces, to two domains) the ladder may end at a fan of
 * the strip, two edges in a row on one side, and the interface nodes
 * slide too, as far as the other domains' elements allow (tip_edge,
 * ladder, cut_moves).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_strip_internal.h"
#include "aq_quad_topo_internal.h"

/* Adjacency in one of the two forms the quad stage uses. */
typedef struct walk {
  const aq_mesh2d *m;
  const aq_q_bnd_index *bix;
  const int32_t *nbr;  /* triangle across edge j: nbr[stride t + j]   */
  int stride;          /* 4 (aq_q_adjacency) or 3 (aq_qt)             */
  const aq_boundary *bnd; /* may be NULL                               */
  /* the joins (aq_quad_strip_join): nbr was built before the joins made
   * so far; an element they changed (dirty, or numbered from nclean on)
   * must not be looked at through it, and *stale is then set */
  const uint8_t *dirty; /* NULL: nbr is the mesh's now               */
  int32_t nclean;
  int *stale;
  int iface;            /* 1: the tip's two sides are both interfaces, whose
                         * nodes then slide too (face_rungs)               */
} walk;

/* 1 if element e changed since nbr was built (*stale set). */
static int changed_since(const walk *w, int32_t e) {
  if (!w->dirty || (e < w->nclean && !w->dirty[e])) return 0;
  *w->stale = 1;
  return 1;
}

/* The element across edge j of t, -1 if none (or if t or it changed
 * since nbr was built: see walk). */
static int32_t nb(const walk *w, int32_t t, int j) {
  if (changed_since(w, t)) return -1;
  int32_t n = w->nbr[w->stride * t + j];
  return n >= 0 && changed_since(w, n) ? -1 : n;
}

/* 1 if edge j of element t is closed: a boundary or interface edge. */
static int closed(const walk *w, int32_t t, int j) {
  return aq_q_edge_closed(w->m, w->bix, t, j, nb(w, t, j));
}

/* The open edge of strip triangle t other than the one to from; -1 if t
 * is not a strip triangle (aq_q_strip_tri) or from is not across exactly
 * one of its open edges.  (Walked only on an adjacency with no join in
 * it, where nb marks nothing stale.) */
static int strip_exit(const walk *w, int32_t t, int32_t from) {
  int32_t n[3] = {nb(w, t, 0), nb(w, t, 1), nb(w, t, 2)};
  int o[2];
  if (!aq_q_strip_tri(w->m, w->bix, t, n, NULL, o)) return -1;
  int in0 = n[o[0]] == from, in1 = n[o[1]] == from;
  return in0 == in1 ? -1 : in0 ? o[1] : o[0];
}

/* The strip beyond tip triangle t0 (its open edge je): up to cap
 * triangles into out (NULL: only counted); *after (may be NULL): the
 * triangle where the walk stopped (-1 none).  Returns the count. */
static int32_t strip_walk(const walk *w, int32_t t0, int je, int32_t *out, int32_t cap,
                          int32_t *after) {
  int32_t prev = t0, cur = nb(w, t0, je), n = 0;
  while (cur >= 0 && cur != t0 && n < cap) {
    int ex = strip_exit(w, cur, prev);
    if (ex < 0) break;
    if (out) out[n] = cur;
    n++;
    prev = cur;
    cur = nb(w, cur, ex);
  }
  if (after) *after = cur == t0 ? -1 : cur;
  return n;
}

/* Open edge of t0 if corner j is a thin tip (both edges there closed),
 * else -1. */
static int tip_edge(const walk *w, int32_t t, int j) {
  const aq_mesh2d *m = w->m;
  const int32_t *q = m->conn + 4 * t;
  int32_t c = q[j], a = q[(j + 1) % 3], b = q[(j + 2) % 3];
  if (q[3] >= 0 || m->node_kind[c] != AQ_NODE_FIXED) return -1;
  /* both sides closed and at least one an outer edge (no element
   * beyond): its side nodes slide to face the other side's (face_rungs;
   * an interface node stays, as the other domain's elements would
   * deform).  One side an interface: wedge_1deg_in_square (its wedge's
   * mean sj 0.60 -> 0.91) and the graded wedges of 0.5 to 2 degrees in a
   * square of test_quad_floors, 5 to 27 quads under the floor before,
   * none now.  Both sides interfaces: only between two different
   * domains, as at the junction polygons the river stage makes between
   * the banks, where the interface nodes slide, each as far as the other
   * domains' elements at it allow (cut_moves).  basin_junction_spike and
   * river_width_junction_sliver went to the safety net's global split
   * without the ladder (14,858 and 18,772 quads instead of 3,594 and
   * 4,528), and the sliver's ladder without the slide had rungs so
   * slanted across its strip that 7 quads stayed under the floor.  A thin
   * tip inside one domain (lens_in_square, needle_in_square,
   * wedge_1deg_inside_square) keeps the tip opening of aq_quad_tip.c it
   * was tuned on. */
  if (!closed(w, t, j) || !closed(w, t, (j + 2) % 3) || closed(w, t, (j + 1) % 3)) return -1;
  int32_t n0 = nb(w, t, j), n2 = nb(w, t, (j + 2) % 3);
  if (n0 >= 0 && n2 >= 0 && m->elem_domain[n0] == m->elem_domain[n2]) return -1;
  const double *pc = m->xy + 2 * c, *pa = m->xy + 2 * a, *pb = m->xy + 2 * b;
  double ux = pa[0] - pc[0], uy = pa[1] - pc[1], vx = pb[0] - pc[0], vy = pb[1] - pc[1];
  if (atan2(ux * vy - uy * vx, ux * vx + uy * vy) > AQ_QUAD_STRIP_MAX_ANGLE) return -1;
  return (j + 1) % 3;
}

/* Close every edge of unpaired triangle t (both sides). */
static void hold(aq_qt *c, int32_t t) {
  for (int j = 0; j < 3; j++) {
    int32_t n = c->nbr[3 * t + j];
    c->open[3 * t + j] = 0;
    for (int k = 0; n >= 0 && k < 3; k++)
      if (c->nbr[3 * n + k] == t) c->open[3 * n + k] = 0;
  }
  aq_qt_forget(c, t);
}

/* 1 if triangles a and b (neighbours) form a convex quad (its corners
 * at the side nodes may still be nearly straight: the crossed edges are
 * slanted until aq_quad_strip_join makes them face each other, so the
 * pair quality, which refuses those, is not asked). */
static int pair_convex(const walk *w, int32_t a, int32_t b) {
  int k = 0;
  while (k < 3 && nb(w, a, k) != b) k++;
  if (k == 3) return 0;
  const int32_t *ca = w->m->conn + 4 * a, *cb = w->m->conn + 4 * b;
  int32_t u = ca[k], v = ca[(k + 1) % 3], d = -1;
  for (int i = 0; i < 3; i++)
    if (cb[i] != u && cb[i] != v) d = cb[i];
  const int32_t q[4] = {u, d, v, ca[(k + 2) % 3]};
  return d >= 0 && aq_q_quad_sj(w->m->xy, q) > AQ_QUAD_CONVEX_SJ;
}

/* The ladder beyond tip triangle t (open edge je) in chain (room for
 * every triangle): the strip's length, 0 if it is no ladder (shorter
 * than AQ_QUAD_STRIP_MIN, a pair not convex, or no far residual in the
 * domain); *far: the far residual (the strip's last triangle when the
 * strip is odd, else the triangle beyond it). */
static int32_t ladder(const walk *w, int32_t t, int je, int32_t *chain, int32_t *far) {
  int32_t after = -1, n = strip_walk(w, t, je, chain, w->m->nelems, &after);
  if (n < AQ_QUAD_STRIP_MIN) return 0;
  /* all or nothing (a ladder with a gap is none), but between two
   * interfaces (a junction polygon, see tip_edge), whose ladder ends
   * before its first pair not convex, at a fan of the strip (two edges in
   * a row on one side): that pair's first triangle is its far residual,
   * and the strip beyond is the front's or another tip's ladder's
   * (river_width_junction_sliver: one fan in a strip of 24 between tips
   * of 2.0 and 0.85 degrees, the two ladders meeting at it) */
  int jt = (je + 2) % 3, cut = nb(w, t, jt) >= 0 && nb(w, t, (jt + 2) % 3) >= 0;
  for (int32_t i = 0; i + 1 < n; i += 2)
    if (!pair_convex(w, chain[i], chain[i + 1])) {
      if (!cut || i < 2) return 0;
      n = i + 1;
      break;
    }
  *far = n % 2 ? chain[n - 1] : after;
  if (*far < 0 || w->m->conn[4 * *far + 3] >= 0 || w->m->elem_domain[*far] != w->m->elem_domain[t])
    return 0;
  return n;
}

int aq_quad_strip_at_tip(const aq_mesh2d *m, const aq_q_bnd_index *bix, const int32_t *nbr,
                         int32_t t, int j) {
  walk w = {m, bix, nbr, 4, NULL, NULL, 0, NULL, 0};
  int je = tip_edge(&w, t, j);
  if (je < 0) return 0;
  int32_t *chain = malloc(((size_t)m->nelems + 1) * sizeof *chain), far = -1;
  int yes = chain && ladder(&w, t, je, chain, &far) > 0; /* (no memory: the tip is opened) */
  free(chain);
  return yes;
}

aq_status aq_quad_strip_pair(aq_qt *c, int32_t *paired) {
  *paired = 0;
  walk w = {c->m, c->bix, c->nbr, 3, c->bnd, NULL, 0, NULL, 0};
  int32_t *chain = NULL;
  for (int32_t t = 0; t < c->nt; t++)
    for (int j = 0; j < 3; j++) {
      int je = c->mate[t] < 0 ? tip_edge(&w, t, j) : -1;
      if (je < 0) continue;
      if (!chain) chain = malloc(((size_t)c->nt + 1) * sizeof *chain);
      if (!chain) return AQ_ERR_NOMEM;
      int32_t far = -1, n = ladder(&w, t, je, chain, &far), np = n / 2, ok = n > 0 && c->mate[far] < 0;
      for (int32_t i = 0; i < np && ok; i++) ok = c->mate[chain[2 * i]] < 0 && c->mate[chain[2 * i + 1]] < 0;
      if (!ok) continue;
      for (int32_t i = 0; i < np; i++) {
        c->mate[chain[2 * i]] = chain[2 * i + 1];
        c->mate[chain[2 * i + 1]] = chain[2 * i];
      }
      *paired += np;
      hold(c, t);
      hold(c, far);
      break;
    }
  free(chain);
  return AQ_OK;
}

/* --- the join of a ladder's tip triangle to the residual beyond it ---- */

/* 1 if edge j of quad e is a rung of a ladder: the edges beside it
 * closed, the one across open, no interior node. */
static int ladder_quad(const walk *w, int32_t e, int j) {
  const int32_t *q = w->m->conn + 4 * e;
  for (int k = 0; k < 4; k++)
    if (w->m->node_kind[q[k]] == AQ_NODE_INTERIOR) return 0;
  return closed(w, e, (j + 1) & 3) && closed(w, e, (j + 3) & 3) && !closed(w, e, (j + 2) & 3);
}

/* Edge of element e (k corners) joining p and q, -1 if none. */
static int edge_of(const aq_mesh2d *m, int32_t e, int k, int32_t p, int32_t q) {
  for (int j = 0; j < k; j++) {
    int32_t a = m->conn[4 * e + j], b = m->conn[4 * e + (j + 1) % k];
    if ((a == p && b == q) || (a == q && b == p)) return j;
  }
  return -1;
}

/* The path from tip triangle t (open edge je) through ladder quads to
 * the first triangle: path[0] = t, path[1..n-2] quads, path[n-1] that
 * triangle, ent[i] the edge of path[i] towards path[i - 1] (ent[0]: je).
 * Returns n, 0 if the path leaves the ladder first or has no quad. */
static int32_t ladder_path(const walk *w, int32_t t, int je, int32_t *path, int *ent, int32_t cap) {
  const aq_mesh2d *m = w->m;
  int32_t n = 1, prev = t, p = m->conn[4 * t + je], q = m->conn[4 * t + (je + 1) % 3];
  path[0] = t;
  ent[0] = je;
  while (n < cap) {
    int32_t e = nb(w, prev, n == 1 ? je : (ent[n - 1] + 2) & 3);
    if (e < 0 || e == t || m->elem_domain[e] != m->elem_domain[t]) return 0;
    int k = aq_q_nverts(m, e), j = k ? edge_of(m, e, k, p, q) : -1;
    if (j < 0) return 0;
    path[n] = e;
    ent[n++] = j;
    if (k == 3) return n >= 3 ? n : 0;
    if (!ladder_quad(w, e, j)) return 0;
    p = m->conn[4 * e + ((j + 2) & 3)];
    q = m->conn[4 * e + ((j + 3) & 3)];
    prev = e;
  }
  return 0;
}

/* Middle of edge j of element e (k corners). */
static void edge_mid(const aq_mesh2d *m, int32_t e, int k, int j, double *out) {
  const double *a = m->xy + 2 * m->conn[4 * e + j], *b = m->xy + 2 * m->conn[4 * e + (j + 1) % k];
  out[0] = 0.5 * (a[0] + b[0]);
  out[1] = 0.5 * (a[1] + b[1]);
}

/* 1 if the last triangle of the path is a corner of the boundary beyond
 * its entry edge (its other two edges closed, its apex not interior):
 * it is then merged with the last ladder quad, split from the last
 * spine node to that apex (a node in the middle of its entry edge would
 * leave the apex a straight corner, as at the middle of a wedge's far
 * edge). */
static int absorbs(const walk *w, const int32_t *path, const int *ent, int32_t n) {
  int32_t r = path[n - 1];
  int j = ent[n - 1];
  return closed(w, r, (j + 1) % 3) && closed(w, r, (j + 2) % 3) &&
         w->m->node_kind[w->m->conn[4 * r + (j + 2) % 3]] != AQ_NODE_INTERIOR;
}

/* The quads of the join along path (n elements), the new nodes numbered
 * from x0, in the order of the element slots they go to (see join).
 * Returns the quad count. */
static int32_t join_quads(const aq_mesh2d *m, const int32_t *path, const int *ent, int32_t n,
                          int absorb, int32_t x0, int32_t *out) {
  int32_t nq = 0, last = absorb ? n - 2 : n - 1; /* the last element on its own */
  for (int32_t i = 0; i <= last; i++) {
    const int32_t *c = m->conn + 4 * path[i];
    int j = ent[i];
    if (i == 0 || i == n - 1) { /* a triangle: its entry edge gets its node */
      int32_t x = i == 0 ? x0 : x0 + n - 2;
      int32_t q[4] = {c[j], x, c[(j + 1) % 3], c[(j + 2) % 3]};
      memcpy(out + 4 * nq++, q, sizeof q);
      continue;
    }
    int32_t q0 = c[j], q1 = c[(j + 1) & 3], q2 = c[(j + 2) & 3], q3 = c[(j + 3) & 3];
    int32_t xa = x0 + i - 1, xb = x0 + i; /* on the entry and the exit edge */
    if (i == last) { /* the far triangle's apex instead of xb */
      const int32_t *r = m->conn + 4 * path[n - 1];
      xb = r[(ent[n - 1] + 2) % 3];
    }
    int32_t a[4] = {q0, xa, xb, q3}, b[4] = {xa, q1, q2, xb};
    memcpy(out + 4 * nq++, a, sizeof a);
    memcpy(out + 4 * nq++, b, sizeof b);
  }
  return nq;
}

/* Position of spine node i of nx (mid: the middles of the crossed edges,
 * len: their lengths, end: the far apex when absorbed, else NULL). */
static void spine_node(const double *mid, const double *len, int32_t i, int32_t nx, const double *end,
                       double *x) {
  x[0] = mid[2 * i];
  x[1] = mid[2 * i + 1];
  for (int d = 0; d < 2; d++) {
    if ((d == 0 && i != 0) || (d == 1 && (i != nx - 1 || end))) continue;
    const double *o = d == 0 ? (nx > 1 ? mid + 2 : end) : mid + 2 * (nx - 2);
    double dx = o[0] - mid[2 * i], dy = o[1] - mid[2 * i + 1], l = hypot(dx, dy);
    double sh = fmin(AQ_QUAD_STRIP_SHIFT * l, AQ_QUAD_STRIP_WIDTH_SHIFT * len[i]);
    if (l > 0.0) {
      x[0] += sh * dx / l;
      x[1] += sh * dy / l;
    }
  }
}

/* Parameter on its straight segment that puts boundary node v at
 * distance d from tip node c, an end of that segment; NAN if v is not on
 * such a segment. */
static double u_at(const walk *w, int32_t v, int32_t c, double d) {
  const aq_mesh2d *m = w->m;
  if (!w->bnd || m->node_kind[v] != AQ_NODE_LINE || m->node_seg[v] < 0) return NAN;
  int32_t sg = m->node_seg[v];
  /* (an interface stays, but where both sides are interfaces) */
  if (w->bnd->seg_curved[sg] || (w->bnd->seg_right[sg] >= 0 && !w->iface)) return NAN;
  double uc = aq_q_node_u_on_seg(m, w->bnd, c, sg, NAN), pc[2];
  aq_boundary_eval(w->bnd, sg, uc, pc);
  const double *x = m->xy + 2 * v, *xc = m->xy + 2 * c;
  double dv = hypot(x[0] - xc[0], x[1] - xc[1]);
  if (!(dv > 0.0) || hypot(pc[0] - xc[0], pc[1] - xc[1]) > AQ_QUAD_STRIP_END_TOL * dv) return NAN;
  double u = uc + (m->node_u[v] - uc) * d / dv; /* (linear in u on a straight segment) */
  return u > 0.0 && u < 1.0 ? u : NAN; /* (not past the segment's end: a side node facing the
                                        * far corner, wedge_model(1.5, 0, 0.2, 1)) */
}

/* The crossed edges made to face each other: both ends of each moved
 * along their sides to the mean of their distances from the tip c (in a
 * strip paired from a zigzag of triangles every crossed edge is slanted
 * by half a spacing, which leaves corners near 180 degrees at its ends).
 * Only nodes on a straight outer segment from c move (a moved interface
 * node would deform the other domain's elements: wedge_1deg_in_square
 * then ended in the safety net), or, between two interfaces (w->iface),
 * on a straight interface segment from c, as far as cut_moves then
 * allows; where one end cannot move, the other goes to its distance.
 * The nodes moved, with their old position and parameter, in mv / old. */
static int32_t face_rungs(const walk *w, aq_mesh2d *m, const int32_t *path, const int *ent, int32_t nx,
                          int32_t c, int32_t *mv, double *old) {
  int32_t n = 0;
  const double *xc = m->xy + 2 * c;
  for (int32_t i = 0; i < nx; i++) {
    int32_t e = path[i];
    int k = aq_q_nverts(m, e), j = i == 0 ? ent[0] : (ent[i] + 2) & 3;
    int32_t v[2] = {m->conn[4 * e + j], m->conn[4 * e + (j + 1) % k]};
    double dv[2], u[2];
    for (int s = 0; s < 2; s++) dv[s] = hypot(m->xy[2 * v[s]] - xc[0], m->xy[2 * v[s] + 1] - xc[1]);
    for (int s = 0; s < 2; s++) u[s] = u_at(w, v[s], c, 0.5 * (dv[0] + dv[1]));
    if (isnan(u[0]) != isnan(u[1])) /* one end stays: the other faces it */
      for (int s = 0; s < 2; s++)
        if (!isnan(u[s])) u[s] = u_at(w, v[s], c, dv[1 - s]);
    for (int s = 0; s < 2; s++) {
      if (isnan(u[s])) continue;
      mv[n] = v[s];
      old[3 * n] = m->xy[2 * v[s]];
      old[3 * n + 1] = m->xy[2 * v[s] + 1];
      old[3 * n + 2] = m->node_u[v[s]];
      n++;
      m->node_u[v[s]] = u[s];
      aq_boundary_eval(w->bnd, m->node_seg[v[s]], u[s], m->xy + 2 * v[s]);
    }
  }
  return n;
}

static void unface(aq_mesh2d *m, const int32_t *mv, const double *old, int32_t n) {
  for (int32_t i = 0; i < n; i++) {
    m->xy[2 * mv[i]] = old[3 * i];
    m->xy[2 * mv[i] + 1] = old[3 * i + 1];
    m->node_u[mv[i]] = old[3 * i + 2];
  }
}

/* The elements outside a path at one node: the worst quad's scaled
 * Jacobian (1 without one), whether a triangle is not positive, and
 * whether the fan is broken (the node missing from an element of it). */
typedef struct fan {
  double qmin;
  int tri_bad, broken;
} fan;

/* The fan of node v outside path (n).  A moved node is on a straight
 * segment (face_rungs), so its elements are a fan from one boundary edge
 * to the other (an interface: across the other domain's elements too),
 * walked across the edges at the node from a path element that has it. */
static fan fan_at(const walk *w, const aq_mesh2d *m, int32_t v, const int32_t *path, int32_t n) {
  fan r = {1.0, 0, 0};
  int32_t e0 = -1;
  for (int32_t p = 0; p < n && e0 < 0; p++)
    for (int k = 0; k < aq_q_nverts(m, path[p]); k++)
      if (m->conn[4 * path[p] + k] == v) e0 = path[p];
  for (int dir = 0; dir < 2 && e0 >= 0 && !r.broken; dir++) {
    int32_t e = e0;
    for (int32_t steps = 0; steps <= m->nelems; steps++) {
      int k = aq_q_nverts(m, e), c = 0;
      while (c < k && m->conn[4 * e + c] != v) c++;
      if (c == k) {
        r.broken = 1;
        break;
      }
      int32_t f = nb(w, e, dir ? c : (c + k - 1) % k), inpath = 0;
      if (f < 0 || f == e0) break;
      for (int32_t i = 0; i < n && !inpath; i++) inpath = path[i] == f;
      const int32_t *q = m->conn + 4 * f;
      if (!inpath && aq_q_nverts(m, f) == 4) r.qmin = fmin(r.qmin, aq_q_quad_sj(m->xy, q));
      if (!inpath && aq_q_nverts(m, f) == 3) {
        const double *a = m->xy + 2 * q[0], *b = m->xy + 2 * q[1], *d = m->xy + 2 * q[2];
        if (!((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]) > 0.0)) r.tri_bad = 1;
      }
      e = f;
    }
  }
  return r;
}

/* 1 if every element outside path (n) at the moved nodes mv (nmv) is
 * still sound: quads convex, triangles positive (fan_at). */
static int others_ok(const walk *w, const aq_mesh2d *m, const int32_t *mv, int32_t nmv,
                     const int32_t *path, int32_t n) {
  for (int32_t i = 0; i < nmv; i++) {
    fan f = fan_at(w, m, mv[i], path, n);
    if (f.broken || f.tri_bad || !(f.qmin > AQ_QUAD_CONVEX_SJ)) return 0;
  }
  return 1;
}

/* 1 if the elements outside path at v are fine: no broken fan or
 * triangle not positive, and quads convex or no worse than before (q0:
 * fan_at's qmin then; a neighbour's quad with a straight corner at an
 * interface node is not the ladder's to mend). */
static int fan_fine(const walk *w, const aq_mesh2d *m, int32_t v, const int32_t *path, int32_t n, double q0) {
  fan f = fan_at(w, m, v, path, n);
  return !f.broken && !f.tri_bad && (f.qmin > AQ_QUAD_CONVEX_SJ || f.qmin >= q0);
}

/* Where both sides are interfaces (w->iface), the moves face_rungs made
 * of the mv's nodes (old: their positions and parameters before) are
 * made node by node, cut back to half, a quarter, an eighth or none
 * until the other domains' elements at the node are fine (fan_fine): an
 * interface node's move deforms the elements beyond it, and in a thin
 * neighbour the whole move can fold one.  q0 [nmv]: the fans' worst
 * before.  1 if every moved node's fan is fine at the end. */
static int cut_moves(const walk *w, aq_mesh2d *m, const int32_t *mv, const double *old, int32_t nmv,
                     const int32_t *path, int32_t n, double *q0) {
  double *u1 = q0 + nmv;
  for (int32_t i = 0; i < nmv; i++) { /* all back first: the fans as they were */
    u1[i] = m->node_u[mv[i]];
    m->xy[2 * mv[i]] = old[3 * i];
    m->xy[2 * mv[i] + 1] = old[3 * i + 1];
    m->node_u[mv[i]] = old[3 * i + 2];
  }
  for (int32_t i = 0; i < nmv; i++) q0[i] = fan_at(w, m, mv[i], path, n).qmin;
  for (int32_t i = 0; i < nmv; i++) {
    int32_t v = mv[i];
    for (double f = 1.0; f >= AQ_QUAD_STRIP_CUT_MIN; f *= 0.5) {
      m->node_u[v] = old[3 * i + 2] + f * (u1[i] - old[3 * i + 2]);
      aq_boundary_eval(w->bnd, m->node_seg[v], m->node_u[v], m->xy + 2 * v);
      if (fan_fine(w, m, v, path, n, q0[i])) break;
      m->xy[2 * v] = old[3 * i];
      m->xy[2 * v + 1] = old[3 * i + 1];
      m->node_u[v] = old[3 * i + 2];
    }
  }
  for (int32_t i = 0; i < nmv; i++)
    if (!fan_fine(w, m, mv[i], path, n, q0[i])) return 0;
  return 1;
}

/* Join along path (absorb: the far triangle merged with the last ladder
 * quad) if every new quad is convex; *made 1 if made.  Slots:
 * the tip quad in the tip triangle's, each ladder quad's two in its own
 * and a new one (the last, when absorbing, in its own and the far
 * triangle's), the far quad in the far triangle's. */
static aq_status join(const walk *w, aq_mesh2d *m, const int32_t *path, const int *ent, int32_t n,
                      int absorb, int32_t c, int32_t *quads, int *made) {
  *made = 0;
  int32_t nx = absorb ? n - 2 : n - 1, x0 = m->nnodes; /* a node on each crossed edge */
  aq_status s = aq_mesh2d_reserve(m, m->nnodes + nx + 16, m->nelems + n + 16);
  if (s != AQ_OK) return s;
  double *mid = malloc(((size_t)9 * nx + 3) * sizeof *mid), *len = mid ? mid + 2 * nx : NULL;
  double *old = mid ? len + nx : NULL; /* [6 nx] */
  int32_t *mv = malloc(((size_t)2 * nx + 1) * sizeof *mv);
  if (!mid || !mv) {
    free(mid);
    free(mv);
    return AQ_ERR_NOMEM;
  }
  int32_t nmv = face_rungs(w, m, path, ent, nx, c, mv, old);
  double *q0 = w->iface ? malloc(((size_t)2 * nmv + 2) * sizeof *q0) : NULL;
  if (w->iface && !q0) {
    unface(m, mv, old, nmv);
    free(mid);
    free(mv);
    return AQ_ERR_NOMEM;
  }
  int fans = w->iface ? cut_moves(w, m, mv, old, nmv, path, n, q0) : 1;
  free(q0);
  for (int32_t i = 0; i < nx; i++) {
    int32_t e = path[i];
    int k = aq_q_nverts(m, e), j = i == 0 ? ent[0] : (ent[i] + 2) & 3;
    const double *a = m->xy + 2 * m->conn[4 * e + j], *b = m->xy + 2 * m->conn[4 * e + (j + 1) % k];
    edge_mid(m, e, k, j, mid + 2 * i);
    len[i] = hypot(b[0] - a[0], b[1] - a[1]);
  }
  const int32_t *r = m->conn + 4 * path[n - 1];
  const double *end = absorb ? m->xy + 2 * r[(ent[n - 1] + 2) % 3] : NULL;
  for (int32_t i = 0; i < nx; i++) spine_node(mid, len, i, nx, end, m->xy + 2 * (x0 + i));
  int32_t nq = join_quads(m, path, ent, n, absorb, x0, quads);
  int ok = (w->iface ? fans : others_ok(w, m, mv, nmv, path, n)) && !*w->stale;
  for (int32_t i = 0; i < nq && ok; i++) ok = aq_q_quad_sj(m->xy, quads + 4 * i) > AQ_QUAD_CONVEX_SJ;
  if (!ok) unface(m, mv, old, nmv);
  int32_t dom = m->elem_domain[path[0]];
  for (int32_t i = 0; ok && s == AQ_OK && i < nx; i++) {
    int32_t v, e = path[i], j = i == 0 ? ent[0] : (ent[i] + 2) & 3;
    int k = aq_q_nverts(m, e);
    double p[2] = {m->xy[2 * (x0 + i)], m->xy[2 * (x0 + i) + 1]};
    double h = 0.5 * (m->spacing[m->conn[4 * e + j]] + m->spacing[m->conn[4 * e + (j + 1) % k]]);
    s = aq_q_add_node(m, p, AQ_NODE_INTERIOR, -1, 0.0, h, &v);
  }
  int32_t last = absorb ? n - 2 : n - 1;
  for (int32_t i = 0, k = 0; ok && s == AQ_OK && i <= last; i++) {
    int two = i > 0 && i < n - 1;
    s = aq_q_add_elem(m, dom, quads + 4 * k++, path[i]);
    if (two && s == AQ_OK) s = aq_q_add_elem(m, dom, quads + 4 * k++, absorb && i == last ? path[n - 1] : -1);
  }
  free(mid);
  free(mv);
  *made = ok && s == AQ_OK;
  return s;
}

/* The adjacency of the mesh now into *nbr (replacing it), nothing dirty
 * (the joins so far are in it). */
static aq_status fresh_adjacency(aq_mesh2d *m, int32_t **nbr, uint8_t **dirty, int32_t *nclean) {
  free(*nbr);
  *nbr = NULL;
  free(*dirty);
  *nclean = m->nelems;
  *dirty = calloc((size_t)m->nelems + 1, 1);
  if (!*dirty) return AQ_ERR_NOMEM;
  return aq_q_adjacency(m, nbr);
}

/* join, its last triangle's apex absorbed where absorbs says so, and
 * again without if that made nothing (the apex in line with a side);
 * nothing is tried once the walk finds its neighbours stale.  *ab: 1 if
 * the join made absorbed the apex. */
static aq_status join_either(const walk *w, aq_mesh2d *m, const int32_t *path, const int *ent, int32_t n,
                             int32_t tip, int32_t *quads, int *made, int *ab) {
  aq_status s = AQ_OK;
  *made = 0;
  *ab = absorbs(w, path, ent, n);
  if (!*w->stale) s = join(w, m, path, ent, n, *ab, tip, quads, made);
  if (s == AQ_OK && !*made && *ab && !*w->stale) s = join(w, m, path, ent, n, *ab = 0, tip, quads, made);
  return s;
}

/* Every thin tip in element order, each joined along its ladder if it has
 * one.  The adjacency is built once and kept while the joins are apart:
 * a tip whose look at the mesh meets an element an earlier join changed
 * (walk.stale) is looked at again on a fresh adjacency, so every tip
 * sees the mesh as it is and the cost stays linear in the elements when
 * the tips are apart. */
aq_status aq_quad_strip_join(aq_q_ctx *ctx, int32_t *joined) {
  aq_mesh2d *m = ctx->m;
  *joined = 0;
  int32_t *nbr = NULL, *path = NULL, *quads = NULL, cap = 0, nclean = 0; /* (path's room) */
  uint8_t *dirty = NULL;
  int *ent = NULL;
  aq_status s = AQ_OK;
  for (int32_t t = 0; s == AQ_OK && t < m->nelems; t++) {
    if (aq_q_nverts(m, t) != 3) continue;
    for (int j = 0; j < 3 && s == AQ_OK; j++) {
      if (!nbr) {
        s = fresh_adjacency(m, &nbr, &dirty, &nclean);
        if (s == AQ_OK && !path) {
          cap = m->nelems + 1;
          path = malloc((size_t)cap * sizeof *path);
          ent = malloc((size_t)cap * sizeof *ent);
          quads = malloc((size_t)8 * cap * sizeof *quads);
          if (!path || !ent || !quads) s = AQ_ERR_NOMEM;
        }
        if (s != AQ_OK) break;
      }
      int stale = 0;
      walk w = {m, &ctx->bix, nbr, 4, ctx->bnd, dirty, nclean, &stale, 0};
      int je = tip_edge(&w, t, j);
      if (je >= 0) w.iface = nb(&w, t, j) >= 0 && nb(&w, t, (j + 2) % 3) >= 0;
      int32_t n = je >= 0 && !stale ? ladder_path(&w, t, je, path, ent, cap) : 0;
      int32_t tip = m->conn[4 * t + j]; /* (the join rewrites t's slot) */
      int made = 0, ab = 0;
      if (n > 0 && !stale) {
        s = join_either(&w, m, path, ent, n, tip, quads, &made, &ab);
        if (s == AQ_OK && !made && w.iface && !stale) { /* the interfaces' nodes where they are */
          w.iface = 0;
          s = join_either(&w, m, path, ent, n, tip, quads, &made, &ab);
        }
      }
      if (stale && !made) { /* this corner again, on the mesh as it is */
        free(nbr);
        nbr = NULL;
        j--;
        continue;
      }
      if (made && !ctx->ladder_tip && !(ctx->ladder_tip = calloc((size_t)m->nbnodes + 1, 1)))
        s = AQ_ERR_NOMEM;
      if (made && s == AQ_OK) {
        if (tip < m->nbnodes) ctx->ladder_tip[tip] = 1; /* (a model point: always) */
        (*joined)++;
        if (ctx->tpts) ctx->tpts[m->elem_domain[t]] += n - 1 - ab;
        for (int32_t i = 0; i < n; i++)
          if (path[i] < nclean) dirty[path[i]] = 1;
        break;
      }
    }
  }
  free(nbr);
  free(dirty);
  free(path);
  free(ent);
  free(quads);
  return s;
}
