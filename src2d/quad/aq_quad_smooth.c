/* aq_quad_smooth.c -- node smoothing of an all-quad mesh (last stage).
 *
 * Each pass moves every free node towards a target that blends the
 * Laplacian (mean of the edge neighbours) with the parallelogram
 * estimate of each incident quad (a + c - b for corner neighbours a, c
 * and opposite node b), which is exact on a regular grid.  Interior nodes
 * move freely; LINE/CURVE boundary nodes move along their own segment
 * (their parameter u changes, the position comes from aq_boundary_eval),
 * kept between their boundary neighbours.  A move is kept only if the
 * worst scaled Jacobian of the incident quads does not drop below
 * AQ_SMOOTH_FLOOR (or below its old value, if that was lower).
 * Afterwards the nodes of every quad under AQ_SMOOTH_POOR get a local
 * pattern search maximising that worst value.  FIXED nodes never move; no move ever
 * makes a quad non-convex.  A pass visits only the nodes near a node
 * that moved in the pass before, so regions that are already regular
 * (square points) cost one pass.
 *
 * The tip of a ladder (a thin tip joined along its ladder,
 * aq_quad_strip.c, ctx->ladder_tip), held whole in one quad, has the
 * corner sin(theta) there whatever its two side nodes do as they slide
 * along its straight sides; counted in their moves, it made that the
 * floor of every quad at them (the old worst value), so they slid until
 * the quads beside the tip were nearly as poor, and the pattern search on
 * those took the next ring down in turn (the graded 0.5-degree wedge of
 * test_quad_floors: the joined ladder's worst quad went from 0.70 to
 * 0.016 in one smoothing, 64 quads under the floor at the end).  So that
 * corner is not counted in the moves of those side nodes.  (Only at
 * ladders: at a thin tip the front paired, the graded 5-degree wedge
 * turned by 17 degrees, the freer slide ended better, 0.70 against 0.48.)
 *
 * Domains side by side (aq_par.h): a pass visits nodes, a poor-quad
 * round poor quads, in a fixed order, and each visit reads and moves only
 * the nodes of the quads around the nodes it is on.  Nodes whose quads
 * all lie in one domain are that domain's; the others (on interfaces)
 * form the shared group, and so does a poor quad with such a node.  Two
 * visits of different domains touch no common node, except shared nodes
 * they only read, so between two visits of the shared group the visits
 * can run for every domain at once (each domain's in order), and the
 * shared group's run alone at their place in the order: the result is
 * the one of the plain order bit for bit, whatever the thread count.  Flags
 * of a shared node may be set from two domains at once: those writes are
 * atomic (clear_flag), and their result does not depend on the order.  A
 * pass flags the quads of a node that moved (near): the quads of a
 * domain's node are that domain's, so no two domains write one flag.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_par.h"
#include "aq_quad_smooth_corner_internal.h"
#include "aq_quad_smooth_internal.h"

/* Clear flag[w] (atomically for a shared node: two domains' threads may
 * write it at once; the result does not depend on the order). */
static inline void clear_flag(const sm_ctx *c, uint8_t *flag, int32_t w) {
  if (c->cls && c->cls[w] < 0) __atomic_store_n(flag + w, 0, __ATOMIC_RELAXED);
  else flag[w] = 0;
}

/* c->tip: every ladder tip (ladder_tip, see aq_q_ctx; NULL: none) still
 * in one quad whose corner there is thin (under AQ_QUAD_STRIP_MAX_ANGLE),
 * and the side nodes beside it on straight segments (sliding there does
 * not change that corner); NULL if there is none.  AQ_ERR_NOMEM. */
static aq_status thin_tips(sm_ctx *c, const uint8_t *ladder_tip) {
  const aq_mesh2d *m = c->m;
  for (int32_t v = 0; ladder_tip && c->bnd && v < m->nbnodes; v++) {
    if (!ladder_tip[v] || m->node_kind[v] != AQ_NODE_FIXED) continue;
    int32_t a = -1, d = -1;
    for (int32_t k = c->start[v]; k < c->end[v] && a < 0; k++) {
      int32_t li = c->list[k], i = li & 3;
      const int32_t *q = m->conn + 4 * (li >> 2);
      const double *pa = m->xy + 2 * q[(i + 1) & 3], *pv = m->xy + 2 * v, *pd = m->xy + 2 * q[(i + 3) & 3];
      double dot = (pa[0] - pv[0]) * (pd[0] - pv[0]) + (pa[1] - pv[1]) * (pd[1] - pv[1]);
      double sj = aq_q_corner_sj(pd, pv, pa);
      if (dot > 0.0 && sj > 0.0 && sj < sin(AQ_QUAD_STRIP_MAX_ANGLE)) {
        a = q[(i + 1) & 3];
        d = q[(i + 3) & 3];
      }
    }
    if (a < 0) continue;
    if (!c->tip && !(c->tip = aq_big_calloc((size_t)m->nnodes + 1, 1))) return AQ_ERR_NOMEM;
    c->tip[v] |= TIP_CORNER;
    int32_t side[2] = {a, d};
    for (int s = 0; s < 2; s++)
      if (c->movable[side[s]] == 2 && m->node_kind[side[s]] == AQ_NODE_LINE &&
          !c->bnd->seg_curved[m->node_seg[side[s]]])
        c->tip[side[s]] |= TIP_SIDE;
  }
  return AQ_OK;
}

/* c->nd, c->threads and, with several threads, c->cls (file comment).
 * AQ_ERR_NOMEM. */
static aq_status sm_domains(sm_ctx *c, const aq_q_ctx *ctx, const aq_q_topo *t) {
  c->nd = c->m->ndomains > 0 ? c->m->ndomains : 1;
  c->threads = ctx->threads > 1 && c->nd > 1 ? ctx->threads : 1;
  if (c->threads == 1) return AQ_OK; /* (every unit then runs in order, ungrouped) */
  c->cls = aq_big_alloc(sizeof(int32_t) * ((size_t)c->m->nnodes + 1));
  if (!c->cls) return AQ_ERR_NOMEM;
  aq_q_node_domains(t, c->m, c->cls);
  return AQ_OK;
}

static aq_status sm_init(sm_ctx *c, aq_q_ctx *ctx) {
  aq_mesh2d *m = ctx->m;
  const aq_boundary *bnd = ctx->bnd;
  aq_q_topo *t = &ctx->topo;
  memset(c, 0, sizeof *c);
  c->m = m;
  c->bnd = bnd;
  int32_t nn = m->nnodes, ne = m->nelems;
  if (!t->valid && aq_q_topo_build(t, m) != AQ_OK) return AQ_ERR_NOMEM;
  c->start = t->start;
  c->end = t->end;
  c->list = t->list;
  c->bn = aq_big_alloc((size_t)(2 * nn + 2) * sizeof *c->bn);
  c->movable = aq_big_calloc((size_t)nn + 1, 1);
  if (!c->bn || !c->movable) return AQ_ERR_NOMEM;
  /* (once per smoothing, not per optimised node: the same values) */
  for (int d = 0; d < 8; d++) {
    c->dir[d][0] = cos(d * AQ_QUAD_DEG(45.0));
    c->dir[d][1] = sin(d * AQ_QUAD_DEG(45.0));
  }
  for (int32_t v = 0; v < 2 * nn; v++) c->bn[v] = -1;
  /* boundary neighbours: edges used by one element or by two domains */
  const int32_t *nbr = t->nbr;
  for (int32_t e = 0; e < ne; e++)
    for (int j = 0; j < 4; j++) {
      int32_t a = m->conn[4 * e + j], b = m->conn[4 * e + ((j + 1) & 3)];
      int32_t f = nbr[4 * e + j];
      if (f >= 0 && m->elem_domain[f] == m->elem_domain[e]) continue;
      int32_t ends[2] = {a, b};
      for (int s = 0; s < 2; s++) {
        int32_t v = ends[s], w = ends[1 - s];
        if (c->bn[2 * v] == w || c->bn[2 * v + 1] == w) continue;
        if (c->bn[2 * v] < 0) c->bn[2 * v] = w;
        else if (c->bn[2 * v + 1] < 0) c->bn[2 * v + 1] = w;
        else c->bn[2 * v] = -2; /* more than two: do not slide */
      }
    }
  for (int32_t v = 0; v < nn; v++) {
    int k = m->node_kind[v];
    if (c->end[v] == c->start[v]) continue;
    if (k == AQ_NODE_INTERIOR) c->movable[v] = 1;
    else if ((k == AQ_NODE_LINE || k == AQ_NODE_CURVE) && bnd && m->node_seg[v] >= 0 &&
             c->bn[2 * v] >= 0 && c->bn[2 * v + 1] >= 0)
      c->movable[v] = 2;
  }
  aq_status s = thin_tips(c, ctx->ladder_tip);
  return s == AQ_OK ? sm_domains(c, ctx, t) : s;
}

/* (start and list belong to the shared topology) */
static void sm_free(sm_ctx *c) {
  free(c->bn);
  free(c->movable);
  free(c->tip);
  free(c->cls);
}

/* Smoothing target of v (see file comment). */
static void target(const sm_ctx *c, int32_t v, double t[2]) {
  const aq_mesh2d *m = c->m;
  const double *x = m->xy;
  double lap[2] = {0, 0}, par[2] = {0, 0};
  int n = 0;
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    int32_t e = c->list[k] >> 2, i = c->list[k] & 3;
    const int32_t *q = m->conn + 4 * e;
    int32_t a = q[(i + 1) & 3], b = q[(i + 2) & 3], d = q[(i + 3) & 3];
    for (int l = 0; l < 2; l++) {
      lap[l] += 0.5 * (x[2 * a + l] + x[2 * d + l]);
      par[l] += x[2 * a + l] + x[2 * d + l] - x[2 * b + l];
    }
    n++;
  }
  for (int l = 0; l < 2; l++) t[l] = 0.5 * (lap[l] + par[l]) / n;
}

/* Interval of u for a segment node (between its boundary neighbours). */
static void u_range(const sm_ctx *c, int32_t v, double *lo, double *hi) {
  int32_t s = c->m->node_seg[v];
  double uv = c->m->node_u[v];
  double u0 = aq_q_node_u_on_seg(c->m, c->bnd, c->bn[2 * v], s, uv);
  double u1 = aq_q_node_u_on_seg(c->m, c->bnd, c->bn[2 * v + 1], s, uv);
  if (u0 > u1) {
    double t = u0;
    u0 = u1;
    u1 = t;
  }
  double mg = AQ_SMOOTH_SEG_MARGIN * (u1 - u0);
  *lo = u0 + mg;
  *hi = u1 - mg;
}

/* Shortest edge at v.  The scaled Jacobian does not see an edge that
 * shrinks to nothing (it measures angles only), so moves are also kept
 * from collapsing v onto a neighbour. */
static double shortest_edge(const sm_ctx *c, int32_t v) {
  const aq_mesh2d *m = c->m;
  double best = INFINITY;
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    int32_t e = c->list[k] >> 2, i = c->list[k] & 3;
    int32_t w = m->conn[4 * e + ((i + 1) & 3)];
    double dx = m->xy[2 * w] - m->xy[2 * v], dy = m->xy[2 * w + 1] - m->xy[2 * v + 1];
    double l2 = dx * dx + dy * dy;
    if (l2 < best) best = l2;
  }
  return sqrt(best);
}

/* Put v at xy (interior node) or at parameter u of its segment (segment
 * node); *nx, *ny: where it is now. */
static void place(sm_ctx *c, int32_t v, const double xy[2], double u, double *nx, double *ny) {
  aq_mesh2d *m = c->m;
  *nx = xy[0];
  *ny = xy[1];
  if (c->movable[v] == 2) {
    double p[2];
    aq_boundary_eval(c->bnd, m->node_seg[v], u, p);
    *nx = p[0];
    *ny = p[1];
    m->node_u[v] = u;
  }
  m->xy[2 * v] = *nx;
  m->xy[2 * v + 1] = *ny;
}

/* Try placing v at xy (interior) or at parameter u (segment node); keep
 * it if the local worst quality stays acceptable: at least floor_q, or
 * at least the old worst quality *old_q when that was lower, and v does
 * not come closer than 0.2 spacings to a neighbour it was farther from.
 * *old_q may be NAN (not known yet): it is then computed only when the
 * new place does not clear floor_q, and stored.  Returns 1 if kept. */
static int try_move(sm_ctx *c, int32_t v, const double xy[2], double u, double *old_q,
                    double floor_q) {
  aq_mesh2d *m = c->m;
  double ox = m->xy[2 * v], oy = m->xy[2 * v + 1], ou = m->node_u[v], nx, ny;
  place(c, v, xy, u, &nx, &ny);
  double lmin, lfloor = AQ_SMOOTH_EDGE_FLOOR * m->spacing[v];
  /* the common case: good enough whatever the old place was like (told
   * first without the exact corner values when it is certain) */
  if (floor_q > 0.0 && clears_floor(c, v, k_above(floor_q), &lmin) && lmin >= lfloor) return 1;
  double q = local_min_edge(c, v, &lmin);
  if (q >= floor_q && q > 0.0 && lmin >= lfloor) return 1;
  /* otherwise compare with the old place */
  m->xy[2 * v] = ox;
  m->xy[2 * v + 1] = oy;
  m->node_u[v] = ou;
  double lmin0;
  if (isnan(*old_q)) *old_q = local_min_edge(c, v, &lmin0);
  else lmin0 = shortest_edge(c, v);
  double need = *old_q < floor_q ? *old_q : floor_q;
  int collapse = lmin < lfloor && lmin < lmin0;
  if (collapse || q < need - 1e-12 || !(q > 0.0 || q > *old_q + 1e-12)) return 0;
  place(c, v, xy, u, &nx, &ny);
  return 1;
}

/* Pattern-search step: place v at xy (interior) or at parameter u
 * (segment node) and keep it if its worst quality rises above best (by
 * more than 1e-9; *q is then the new value) without v coming closer than
 * 0.2 spacings to a neighbour it was farther from.  Returns 1 if kept.
 * (try_move with floor 1 followed by the comparison, but a place that is
 * no better is rejected at its first corner at or below best.) */
static int try_better(sm_ctx *c, int32_t v, const double xy[2], double u, double best, double *q,
                      int32_t *first) {
  aq_mesh2d *m = c->m;
  double ox = m->xy[2 * v], oy = m->xy[2 * v + 1], ou = m->node_u[v], nx = xy[0], ny = xy[1];
  /* an interior node with its quads kept is judged at xy before it is
   * put there (place would only copy xy); a segment node is placed */
  int at_xy = c->fx.n && c->movable[v] == 1;
  if (!at_xy) place(c, v, xy, u, &nx, &ny);
  double nq = local_min_above(c, v, at_xy ? xy : m->xy + 2 * v, best + 1e-9, first);
  int keep = nq > best + 1e-9;
  if (keep && at_xy) {
    m->xy[2 * v] = nx;
    m->xy[2 * v + 1] = ny;
  }
  if (keep) {
    double lmin = shortest_edge(c, v), lfloor = AQ_SMOOTH_EDGE_FLOOR * m->spacing[v];
    if (lmin < lfloor) {
      m->xy[2 * v] = ox;
      m->xy[2 * v + 1] = oy;
      keep = !(lmin < shortest_edge(c, v));
      if (keep) {
        m->xy[2 * v] = nx;
        m->xy[2 * v + 1] = ny;
      }
    }
  }
  if (!keep) {
    m->xy[2 * v] = ox;
    m->xy[2 * v + 1] = oy;
    m->node_u[v] = ou;
    return 0;
  }
  *q = nq;
  return 1;
}

/* Parameter that moves segment node v closest to the point t. */
static double u_towards(const sm_ctx *c, int32_t v, const double t[2]) {
  const aq_mesh2d *m = c->m;
  double lo, hi;
  u_range(c, v, &lo, &hi);
  if (!(hi > lo)) return m->node_u[v];
  double u = m->node_u[v], h = 1e-3 * (hi - lo), p0[2], p1[2];
  aq_boundary_eval(c->bnd, m->node_seg[v], u - h, p0);
  aq_boundary_eval(c->bnd, m->node_seg[v], u + h, p1);
  double tx = (p1[0] - p0[0]) / (2 * h), ty = (p1[1] - p0[1]) / (2 * h);
  double tt = tx * tx + ty * ty;
  if (tt <= 0) return u;
  double du = ((t[0] - m->xy[2 * v]) * tx + (t[1] - m->xy[2 * v + 1]) * ty) / tt;
  u += du;
  if (u < lo) u = lo;
  if (u > hi) u = hi;
  return u;
}

/* shortest_edge(c, v) with v at p, from c->fx (the same squared
 * lengths: the edge to the corner after v is a - p). */
static double fixed_shortest(const sm_fixed *f, const double *p) {
  double best = INFINITY;
  for (int r = 0; r < f->n; r++) {
    double dx = f->a[r][0] - p[0], dy = f->a[r][1] - p[1];
    double l2 = dx * dx + dy * dy;
    if (l2 < best) best = l2;
  }
  return sqrt(best);
}

/* The pattern search of optimise_node for an interior node whose quads
 * c->fx holds, from its place with worst quality best: try_better's
 * steps with v's place kept here and put in the mesh once at the end
 * (the same comparisons of the same values, so the same moves bit for
 * bit; no other visit reads v meanwhile, see the file comment). */
static void search_fixed(sm_ctx *c, int32_t v, double step, double stop, double best) {
  aq_mesh2d *m = c->m;
  const sm_fixed *f = &c->fx;
  const double(*dir)[2] = c->dir;
  double p[2] = {m->xy[2 * v], m->xy[2 * v + 1]}, lfloor = AQ_SMOOTH_EDGE_FLOOR * m->spacing[v];
  /* where each direction's test starts: the quad that refused its last
   * step (the quad that refuses depends on the direction; the order
   * changes only the cost) */
  int32_t first[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int it = 0; it < 24 && step > stop; it++) {
    int improved = 0;
    for (int d = 0; d < 8 && !improved; d++) {
      double xy[2] = {p[0] + step * dir[d][0], p[1] + step * dir[d][1]};
      double thr = best + 1e-9, kb = k_below(thr);
      if (kb > 0.0 && fixed_sure_below(f, xy, kb, first + d)) continue;
      double nq = fixed_min_above(f, xy, thr, first + d);
      if (!(nq > thr)) continue;
      double lmin = fixed_shortest(f, xy);
      if (lmin < lfloor && lmin < fixed_shortest(f, p)) continue;
      p[0] = xy[0];
      p[1] = xy[1];
      best = nq;
      improved = 1;
    }
    if (!improved) step *= 0.5;
  }
  m->xy[2 * v] = p[0];
  m->xy[2 * v + 1] = p[1];
}

/* Local pattern search on v maximising the worst quality around it.  A
 * free node at a folded quad first jumps to the best of a few global
 * guesses (the smoothing target, the mean of its edge neighbours, the
 * mean of its quads' far corners, the centre of its ring of nodes), so
 * the search can start from an untangled place. */
static int optimise_node(sm_ctx *c, int32_t v) {
  aq_mesh2d *m = c->m;
  double x0 = m->xy[2 * v], y0 = m->xy[2 * v + 1], u0 = m->node_u[v];
  double best = local_min(c, v);
  if (c->movable[v] == 1 && best <= 0.0) {
    double cand[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
    int nq = 0;
    target(c, v, cand[0]);
    for (int32_t k = c->start[v]; k < c->end[v]; k++) {
      int32_t e = c->list[k] >> 2, i = c->list[k] & 3;
      for (int l = 1; l < 4; l++) {
        const double *w = m->xy + 2 * m->conn[4 * e + ((i + l) & 3)];
        for (int d = 0; d < 2; d++) {
          cand[3][d] += w[d] / 3.0;
          if (l == 2) cand[2][d] += w[d];
          else cand[1][d] += 0.5 * w[d];
        }
      }
      nq++;
    }
    if (nq > 0) {
      double bx = m->xy[2 * v], by = m->xy[2 * v + 1];
      for (int t = 0; t < 4; t++) {
        if (t > 0)
          for (int d = 0; d < 2; d++) cand[t][d] /= nq;
        m->xy[2 * v] = cand[t][0];
        m->xy[2 * v + 1] = cand[t][1];
        double q = local_min(c, v);
        if (q > best + 1e-9) {
          best = q;
          bx = cand[t][0];
          by = cand[t][1];
        }
      }
      m->xy[2 * v] = bx;
      m->xy[2 * v + 1] = by;
    }
  }
  /* step: a fraction of the mean edge length around v */
  double len = 0;
  int n = 0;
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    int32_t e = c->list[k] >> 2, i = c->list[k] & 3;
    int32_t a = m->conn[4 * e + ((i + 1) & 3)];
    len += hypot(m->xy[2 * a] - m->xy[2 * v], m->xy[2 * a + 1] - m->xy[2 * v + 1]);
    n++;
  }
  if (!n) return 0;
  double step = 0.2 * len / n;
  const double(*dir)[2] = c->dir;
  fixed_init(c, v);
  if (c->fx.n && c->movable[v] == 1) {
    search_fixed(c, v, step, 1e-4 * len / n, best);
    c->fx.n = 0;
    return m->xy[2 * v] != x0 || m->xy[2 * v + 1] != y0 || m->node_u[v] != u0;
  }
  int32_t first = 0;
  for (int it = 0; it < 24 && step > 1e-4 * len / n; it++) {
    int improved = 0;
    for (int d = 0; d < 8; d++) {
      double xy[2] = {m->xy[2 * v] + step * dir[d][0], m->xy[2 * v + 1] + step * dir[d][1]};
      double u = m->node_u[v];
      if (c->movable[v] == 2) {
        if (d >= 2) break;
        double lo, hi;
        u_range(c, v, &lo, &hi);
        u += (d == 0 ? 1 : -1) * step / (len / n) * 0.25 * (hi - lo);
        if (u < lo || u > hi) continue;
      }
      if (try_better(c, v, xy, u, best, &best, &first)) {
        improved = 1;
        break;
      }
    }
    if (!improved) step *= 0.5;
  }
  c->fx.n = 0;
  return m->xy[2 * v] != x0 || m->xy[2 * v + 1] != y0 || m->node_u[v] != u0;
}

/* Nodes the first pass visits with a seed: the seeds and the nodes of
 * the quads around them (ring; it later also gets every node that
 * moves). */
static void seed_ring(const sm_ctx *c, const uint8_t *seed, uint8_t *ring) {
  const aq_mesh2d *m = c->m;
  for (int32_t v = 0; v < m->nnodes; v++)
    if (seed[v])
      for (int32_t k = c->start[v]; k < c->end[v]; k++) {
        const int32_t *q = m->conn + 4 * (c->list[k] >> 2);
        for (int j = 0; j < 4; j++) ring[q[j]] = 1;
      }
}

/* One smoothing move of node v (to its target, else halfway); ring (if
 * not NULL) gets v if it moved.  Returns 1 if it moved far enough that
 * the nodes of its quads are visited again (its quads then flagged in
 * near[]: see smooth_pass). */
static int smooth_node(sm_ctx *c, int32_t v, uint8_t *near, uint8_t *ring) {
  aq_mesh2d *m = c->m;
  double x0 = m->xy[2 * v], y0 = m->xy[2 * v + 1];
  double t[2];
  target(c, v, t);
  if (c->movable[v] == 1) {
    /* already where it would go (a regular region): nothing to try */
    int32_t e0 = c->list[c->start[v]] >> 2, i0 = c->list[c->start[v]] & 3;
    int32_t w = m->conn[4 * e0 + ((i0 + 1) & 3)];
    double lx = m->xy[2 * w] - x0, ly = m->xy[2 * w + 1] - y0;
    double tx = t[0] - x0, ty = t[1] - y0;
    if (tx * tx + ty * ty <= 1e-10 * (lx * lx + ly * ly)) return 0;
  }
  double q0 = NAN; /* worst quality at the old place, when needed */
  double u = c->movable[v] == 2 ? u_towards(c, v, t) : 0.0;
  if (!try_move(c, v, t, u, &q0, AQ_SMOOTH_FLOOR)) {
    double h[2] = {0.5 * (t[0] + m->xy[2 * v]), 0.5 * (t[1] + m->xy[2 * v + 1])};
    double uh = 0.5 * (u + m->node_u[v]);
    try_move(c, v, h, uh, &q0, AQ_SMOOTH_FLOOR);
  }
  double dx = m->xy[2 * v] - x0, dy = m->xy[2 * v + 1] - y0;
  if (ring && (dx != 0.0 || dy != 0.0)) ring[v] = 1; /* its quads may have got worse */
  int32_t k0 = c->start[v];
  if (k0 == c->end[v]) return 0;
  int32_t e0 = c->list[k0] >> 2, i0 = c->list[k0] & 3;
  int32_t w = m->conn[4 * e0 + ((i0 + 1) & 3)];
  double lx = m->xy[2 * w] - x0, ly = m->xy[2 * w + 1] - y0;
  if (dx * dx + dy * dy <= 1e-5 * (lx * lx + ly * ly)) return 0;
  for (int32_t k = k0; k < c->end[v]; k++) near[c->list[k] >> 2] = 1;
  return 1;
}

/* The nodes of the quads around v may now have other results: still[]
 * cleared (v moved). */
static void unsettle(const sm_ctx *c, int32_t v, uint8_t *still) {
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    const int32_t *q = c->m->conn + 4 * (c->list[k] >> 2);
    for (int j = 0; j < 4; j++) clear_flag(c, still, q[j]);
  }
}

/* Work of one pass or poor-quad round, done by domains side by side
 * (file comment, aq_par_seq_run).  A unit is a node (pass) or a poor
 * quad (round), in the group of its domain or in the shared group. */
typedef struct sm_job {
  sm_ctx *ctx;            /* [threads] copies of one context (own fx)     */
  uint8_t *active, *ring; /* pass: as in aq_quad_smooth                   */
  uint8_t *near;          /* [nelems] pass: see smooth_pass               */
  int *moved;             /* [threads] pass: a node moved far enough      */
  uint8_t *still;         /* round: see optimise_poor                     */
  int32_t *units, *grp;   /* the units in order and their groups          */
  aq_par_seq seq;         /* the runs' scratch                            */
} sm_job;

/* A pass unit: node v. */
static void pass_unit(void *arg, int32_t v, int worker) {
  sm_job *j = arg;
  if (smooth_node(&j->ctx[worker], v, j->near, j->ring)) j->moved[worker] = 1;
}

/* A round unit: poor quad e (its nodes not left still, once, in order). */
static void poor_unit(void *arg, int32_t e, int worker) {
  sm_job *j = arg;
  sm_ctx *c = &j->ctx[worker];
  const aq_mesh2d *m = c->m;
  if (not_poor(m, e)) return;
  for (int k = 0; k < 4; k++) {
    int32_t v = m->conn[4 * e + k];
    if (!c->movable[v] || j->still[v]) continue;
    if (optimise_node(c, v)) unsettle(c, v, j->still);
    else j->still[v] = 1;
  }
}

static void run_units(sm_job *j, int32_t n, aq_par_fn fn, int32_t min_par) {
  aq_par_seq_run(&j->seq, j->ctx->threads, n, j->units, j->grp, min_par, fn, j);
}

/* The worst quads (the ring's only, if ring is not NULL): local
 * optimisation of their nodes, in rounds over the list of poor quads
 * found once.  optimise_node depends only on v and the nodes of its
 * quads, so a node it left where it was is not optimised again until
 * one of those moves (still[v]: the same search would start from the
 * same place and find nothing again; the mesh is the same bit for bit,
 * a small saving: 15 M of 2,060 M instructions of the smoothing on the
 * 50,000-quad basin).  A poor quad with a node of several domains is a
 * unit of the shared group.  AQ_ERR_NOMEM. */
static aq_status optimise_poor(sm_job *j, const uint8_t *ring) {
  sm_ctx *c = j->ctx;
  aq_mesh2d *m = c->m;
  int32_t nbad = 0;
  uint8_t *still = aq_big_calloc((size_t)m->nnodes + 1, 1);
  if (!still) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (ring && !(ring[q[0]] | ring[q[1]] | ring[q[2]] | ring[q[3]])) continue;
    if (not_poor(m, e)) continue;
    int32_t g = c->cls ? m->elem_domain[e] : 0;
    for (int k = 0; k < 4 && c->cls; k++)
      if (c->cls[q[k]] < 0) g = -1;
    j->units[nbad] = e;
    j->grp[nbad++] = g;
  }
  j->still = still;
  for (int round = 0; round < AQ_SMOOTH_POOR_ROUNDS; round++) run_units(j, nbad, poor_unit, AQ_SMOOTH_PAR_MIN_QUADS);
  free(still);
  return AQ_OK;
}

/* One pass: the active movable nodes, ascending.  Returns 1 if a node
 * moved far enough to visit its neighbours again.  Then active holds the
 * nodes of the next pass: those of the quads flagged in near (a quad of
 * a node that moved far enough), near is cleared.  (Flagging the quads,
 * and their nodes once after the pass, instead of the 16 node entries
 * of the 4 quads of every node that moves: 85 M of the sweeps' 733 M
 * instructions on the 50,000-quad basin went there; the same nodes.) */
static int smooth_pass(sm_job *j) {
  sm_ctx *c = j->ctx;
  const aq_mesh2d *m = c->m;
  int32_t n = 0;
  for (int32_t v = 0; v < m->nnodes; v++) {
    if (!c->movable[v] || !j->active[v]) continue;
    j->units[n] = v;
    j->grp[n++] = c->cls ? c->cls[v] : 0;
  }
  memset(j->moved, 0, sizeof(int) * (size_t)c->threads);
  run_units(j, n, pass_unit, AQ_SMOOTH_PAR_MIN_NODES);
  int any = 0;
  for (int t = 0; t < c->threads; t++) any |= j->moved[t];
  memset(j->active, 0, (size_t)m->nnodes);
  for (int32_t e = 0; e < m->nelems; e++)
    if (j->near[e]) {
      const int32_t *q = m->conn + 4 * e;
      j->active[q[0]] = j->active[q[1]] = j->active[q[2]] = j->active[q[3]] = 1;
      j->near[e] = 0;
    }
  return any;
}

static void job_free(sm_job *j) {
  free(j->ctx);
  free(j->moved);
  free(j->units);
  free(j->grp);
  aq_par_seq_free(&j->seq);
}

/* The job's arrays for c (units: at most one per node or element). */
static aq_status job_init(sm_job *j, const sm_ctx *c) {
  size_t n = (size_t)(c->m->nnodes > c->m->nelems ? c->m->nnodes : c->m->nelems) + 1;
  memset(j, 0, sizeof *j);
  j->ctx = malloc(sizeof(sm_ctx) * (size_t)c->threads);
  j->moved = calloc((size_t)c->threads, sizeof(int));
  j->units = aq_big_alloc(sizeof(int32_t) * n);
  j->grp = aq_big_alloc(sizeof(int32_t) * n);
  int seq = aq_par_seq_init(&j->seq, c->threads > 1 ? (int32_t)n : 0, c->nd);
  if (!j->ctx || !j->moved || !j->units || !j->grp || !seq) return AQ_ERR_NOMEM;
  for (int t = 0; t < c->threads; t++) j->ctx[t] = *c;
  return AQ_OK;
}

aq_status aq_quad_smooth(aq_q_ctx *ctx, int passes, const uint8_t *seed) {
  aq_mesh2d *m = ctx->m;
  sm_ctx c;
  sm_job j;
  aq_status s = sm_init(&c, ctx);
  if (s == AQ_OK) s = job_init(&j, &c);
  else memset(&j, 0, sizeof j);
  /* active[v]: v is visited in this pass; in the next one if near flags a
   * quad of v after it (smooth_pass: v or
   * a node of a quad around it moved by more than 0.3% of an edge:
   * chasing smaller moves kept tens of thousands of nodes busy on a
   * regular grid; 1% already changed the worst quads of some models) */
  uint8_t *active = s == AQ_OK ? aq_big_alloc((size_t)m->nnodes + 1) : NULL;
  /* seed, the nodes of the quads around seeds, and every node that moves */
  uint8_t *ring = s == AQ_OK && seed ? aq_big_calloc((size_t)m->nnodes + 1, 1) : NULL;
  uint8_t *near = s == AQ_OK ? aq_big_calloc((size_t)m->nelems + 1, 1) : NULL;
  if (s == AQ_OK && (!active || !near || (seed && !ring))) s = AQ_ERR_NOMEM;
  if (s == AQ_OK) {
    j.active = active;
    j.ring = ring;
    j.near = near;
    if (ring) {
      seed_ring(&c, seed, ring);
      memcpy(active, ring, (size_t)m->nnodes);
    } else {
      memset(active, 1, (size_t)m->nnodes + 1);
    }
    for (int p = 0; p < passes; p++)
      if (!smooth_pass(&j)) break;
    s = optimise_poor(&j, ring);
  }
  free(active);
  free(near);
  free(ring);
  job_free(&j);
  sm_free(&c);
  return s;
}
