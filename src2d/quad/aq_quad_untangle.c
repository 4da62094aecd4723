/* aq_quad_untangle.c -- untangling smoother (aq_quad_untangle_internal.h).
 *
 * The smoothers of the repair rounds move a node only to positions where
 * its quads stay valid, so a quad folded at a free node next to a fixed
 * one (a well near a corner, two close holes) can stay folded.  Here a
 * pattern search per node may pass through folded positions: it takes a
 * move that lowers the number of the node's quads not convex, or keeps
 * it and lowers the squared shortfalls of their corners (node_score).
 * Nodes near a bad quad are swept in turn until no quad is bad or
 * nothing improves.  Every move is bounded (in_bounds): on a fold that
 * cannot be opened the unbounded search walked nodes up to 1e8 away, out
 * of the domain, and left the mesh worse than it found it.
 */
#include "aq_quad_untangle_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_tuning.h"

typedef struct untangle {
  aq_mesh2d *m;
  int32_t *start, *list; /* node -> quads (CSR) */
  uint8_t *active;       /* [nnodes] node moved in this sweep */
  double *x0;            /* [2*nnodes] positions at entry */
  double *reach;         /* [nnodes] how far a node may go from x0, or -1
                          * before its first move (set then) */
} untangle;

static double quad_sj(const aq_mesh2d *m, const int32_t *q) {
  const double *x = m->xy;
  return aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]);
}

static int is_bad(const aq_mesh2d *m, int32_t e) {
  const int32_t *q = m->conn + 4 * e;
  return q[0] >= 0 && q[3] >= 0 && quad_sj(m, q) <= AQ_QUAD_CONVEX_SJ;
}

/* Scaled Jacobian of corner b of a-b-c (counter-clockwise: positive
 * when convex). */
static double corner_sj(const double *a, const double *b, const double *c) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double l = sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
  return l > 0 ? (ux * vy - uy * vx) / l : -1.0;
}

/* Objective at node v (after *nbad, its quads not convex, which a move
 * may not increase): minus the squared shortfalls of every corner of
 * v's quads below AQ_QUAD_UNTANGLE_TARGET.  Corners, not quads: where two
 * corners of one quad are folded, moving either node is an improvement
 * (the quad's worst corner alone would not tell). */
static double node_score(const untangle *u, int32_t v, int32_t *nbad) {
  const double *x = u->m->xy;
  double f = 0;
  *nbad = 0;
  for (int32_t i = u->start[v]; i < u->start[v + 1]; i++) {
    const int32_t *q = u->m->conn + 4 * u->list[i];
    if (q[0] < 0 || q[3] < 0) continue;
    *nbad += quad_sj(u->m, q) <= AQ_QUAD_CONVEX_SJ;
    for (int j = 0; j < 4; j++) {
      double c = corner_sj(x + 2 * q[(j + 3) & 3], x + 2 * q[j], x + 2 * q[(j + 1) & 3]);
      double d = c < AQ_QUAD_UNTANGLE_TARGET ? AQ_QUAD_UNTANGLE_TARGET - c : 0;
      f -= d * d;
    }
  }
  return f;
}

/* The box of the other corners of v's quads (they stay put while v
 * moves: computed once per search). */
static void star_box(const untangle *u, int32_t v, double lo[2], double hi[2]) {
  lo[0] = lo[1] = INFINITY;
  hi[0] = hi[1] = -INFINITY;
  for (int32_t i = u->start[v]; i < u->start[v + 1]; i++) {
    const int32_t *q = u->m->conn + 4 * u->list[i];
    for (int j = 0; j < 4; j++) {
      if (q[j] < 0 || q[j] == v) continue;
      for (int k = 0; k < 2; k++) {
        lo[k] = fmin(lo[k], u->m->xy[2 * q[j] + k]);
        hi[k] = fmax(hi[k], u->m->xy[2 * q[j] + k]);
      }
    }
  }
}

/* 1 if p lies within reach of v's entry position and inside the box of
 * the other corners of v's quads (star_box): the bound that keeps a node
 * from being thrown out of its star (before it, the search walked nodes
 * of a hopeless fold up to 1e8 away). */
static int in_bounds(const untangle *u, int32_t v, const double *p, const double lo[2],
                     const double hi[2]) {
  const double *o = u->x0 + 2 * v;
  if (hypot(p[0] - o[0], p[1] - o[1]) > u->reach[v]) return 0;
  return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
}

/* Pattern search on node v's position; 1 if it moved.  A step is taken
 * if it stays in bounds (in_bounds) and lowers the number of v's quads
 * not convex, or keeps it and raises node_score.  (Refusing also steps
 * that lower the star's worst corner was tried: it changed the meshes of
 * models the unbounded search had untangled, wells_cluster_16.aqm with
 * --no-feature-size from sj min 0.088 to 0.003.) */
static int move_node(untangle *u, int32_t v) {
  aq_mesh2d *m = u->m;
  double *p = m->xy + 2 * v, len = 0;
  int32_t nl = 0;
  for (int32_t i = u->start[v]; i < u->start[v + 1]; i++) {
    const int32_t *q = m->conn + 4 * u->list[i];
    for (int j = 0; j < 4; j++) {
      if (q[j] < 0 || q[j] == v) continue;
      const double *w = m->xy + 2 * q[j];
      len += hypot(w[0] - p[0], w[1] - p[1]), nl++;
    }
  }
  if (nl == 0) return 0;
  static const double dir[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                   {0.7071, 0.7071}, {-0.7071, 0.7071},
                                   {0.7071, -0.7071}, {-0.7071, -0.7071}};
  if (u->reach[v] < 0) u->reach[v] = AQ_QUAD_UNTANGLE_REACH * len / nl;
  double h = AQ_QUAD_UNTANGLE_STEP * len / nl, h_end = AQ_QUAD_UNTANGLE_STOP * h;
  double lo[2], hi[2];
  star_box(u, v, lo, hi);
  int32_t nb = 0, nw = 0, run = 0;
  double best = node_score(u, v, &nb), x0 = p[0], y0 = p[1], h0 = h;
  while (h > h_end) {
    int better = 0;
    for (int k = 0; k < 8; k++) {
      double ox = p[0], oy = p[1];
      p[0] = ox + h * dir[k][0];
      p[1] = oy + h * dir[k][1];
      int ok = in_bounds(u, v, p, lo, hi);
      double w = ok ? node_score(u, v, &nw) : 0.0;
      if (ok && (nw < nb || (nw == nb && w > best + 1e-12))) best = w, nb = nw, better = 1;
      else p[0] = ox, p[1] = oy;
    }
    if (!better) h *= 0.5, run = 0;
    else if (++run >= AQ_QUAD_UNTANGLE_CRAWL && h < h0) h *= 2.0, run = 0;
  }
  return p[0] != x0 || p[1] != y0;
}

/* Mark the interior nodes of the bad quads and of the quads around
 * them; the number of bad quads. */
static int32_t mark_region(untangle *u) {
  aq_mesh2d *m = u->m;
  int32_t nbad = 0;
  memset(u->active, 0, (size_t)m->nnodes);
  for (int32_t e = 0; e < m->nelems; e++) {
    if (!is_bad(m, e)) continue;
    nbad++;

    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      for (int32_t i = u->start[v]; i < u->start[v + 1]; i++)
        for (int k = 0; k < 4; k++) {
          int32_t w = m->conn[4 * u->list[i] + k];
          if (w >= 0 && m->node_kind[w] == AQ_NODE_INTERIOR) u->active[w] = 1;
        }
    }
  }
  return nbad;
}

aq_status aq_quad_untangle(aq_q_ctx *ctx, int32_t *nbad) {
  aq_mesh2d *m = ctx->m;
  untangle u;
  memset(&u, 0, sizeof u);
  u.m = m;
  *nbad = 0;
  size_t nn = (size_t)m->nnodes;
  u.start = calloc(nn + 2, sizeof *u.start);
  u.list = malloc(((size_t)m->nelems * 4 + 1) * sizeof *u.list);
  u.active = malloc(nn + 1);
  u.x0 = malloc((2 * nn + 2) * sizeof *u.x0);
  u.reach = malloc((nn + 1) * sizeof *u.reach);
  aq_status s = (u.start && u.list && u.active && u.x0 && u.reach) ? AQ_OK : AQ_ERR_NOMEM;
  if (s == AQ_OK) {
    memcpy(u.x0, m->xy, 2 * nn * sizeof *u.x0);
    for (size_t v = 0; v < nn; v++) u.reach[v] = -1.0;
  }
  for (int32_t e = 0; s == AQ_OK && e < m->nelems; e++)
    for (int j = 0; j < 4; j++)
      if (m->conn[4 * e + j] >= 0) u.start[m->conn[4 * e + j] + 1]++;
  for (size_t v = 0; s == AQ_OK && v < nn; v++) u.start[v + 1] += u.start[v];
  for (int32_t e = 0; s == AQ_OK && e < m->nelems; e++)
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (v >= 0) u.list[u.start[v]++] = e;
    }
  for (size_t v = nn; s == AQ_OK && v > 0; v--) u.start[v] = u.start[v - 1];
  if (s == AQ_OK) u.start[0] = 0;
  int32_t nbad0 = -1;
  for (int sweep = 0; s == AQ_OK && sweep < AQ_QUAD_UNTANGLE_SWEEPS; sweep++) {
    *nbad = mark_region(&u);
    if (nbad0 < 0) nbad0 = *nbad;
    if (*nbad == 0) break;
    int moved = 0;
    for (int32_t v = 0; v < m->nnodes; v++)
      if (u.active[v]) moved |= move_node(&u, v);
    if (!moved) break;
  }
  if (s == AQ_OK && *nbad) *nbad = mark_region(&u);
  /* never worse than it began: more quads not convex, back to the entry */
  if (s == AQ_OK && *nbad > nbad0) {
    memcpy(m->xy, u.x0, 2 * nn * sizeof *u.x0);
    *nbad = nbad0;
  }
  free(u.x0);
  free(u.reach);
  free(u.start);
  free(u.list);
  free(u.active);
  return s;
}
