/* aq_quad_ring.c -- ring split of quads with a straight or reflex corner
 * at a node that smoothing cannot move freely (a boundary node that lies
 * in only this quad of its domain, so its corner is the boundary angle).
 *
 * The quad p0..p3 is replaced by five quads without touching its edges
 * (the mesh stays conforming): four new interior nodes g_i between the
 * corners and the centroid, a ring of quads (p_i, p_i+1, g_i+1, g_i) and
 * the inner quad g0..g3.  Each corner node gets an edge into the quad,
 * which halves its angle; the inner nodes are
 * placed by a small pattern search on the worst of the five quads.  A
 * split is made only if all five quads are convex.  A quad with a model
 * corner too narrow to halve keeps it in one quad and the rest, reflex
 * at the new node there, is ring split (keep_split).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_ring_internal.h"

/* Cross and dot product of the unit edge vectors at corner b of a-b-c. */
static void corner_cd(const double *a, const double *b, const double *c, double *cr,
                      double *dt) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double lu = hypot(ux, uy), lv = hypot(vx, vy);
  if (lu <= 0.0 || lv <= 0.0) {
    *cr = 0.0;
    *dt = -1.0;
    return;
  }
  *cr = (ux * vy - uy * vx) / (lu * lv);
  *dt = (ux * vx + uy * vy) / (lu * lv);
}

/* 1 if corner i of quad q is at a non-interior node and is nearly
 * straight (sj below AQ_QUAD_FLAT_SJ, obtuse) or reflex. */
static int bad_bnd_corner(const aq_mesh2d *m, const int32_t *q, int i) {
  if (m->node_kind[q[i]] == AQ_NODE_INTERIOR) return 0;
  const double *x = m->xy;
  double cr, dt;
  corner_cd(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3], &cr, &dt);
  return cr <= 0.0 || (cr < AQ_QUAD_FLAT_SJ && dt < 0.0);
}

/* 1 if quad q is convex and has a corner under AQ_QUAD_TIP_MAX_ANGLE at
 * a node that is not interior: the ring split would halve that corner
 * (on wedges of 3 to 5 degrees, whose tip quad has a nearly straight
 * corner beside the tip, repeated splits left the tip in four quads,
 * sj 0.012 to 0.020 where the one quad keeps sin theta). */
static int narrow_tip_quad(const aq_mesh2d *m, const int32_t *q) {
  const double *x = m->xy;
  if (aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) <= AQ_QUAD_CONVEX_SJ)
    return 0;
  for (int i = 0; i < 4; i++) {
    if (m->node_kind[q[i]] == AQ_NODE_INTERIOR) continue;
    double cr, dt;
    corner_cd(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3], &cr, &dt);
    if (cr > 0.0 && atan2(cr, dt) < AQ_QUAD_TIP_MAX_ANGLE) return 1;
  }
  return 0;
}

/* Worst scaled Jacobian of the five quads of the ring split of p with
 * inner nodes g. */
static double ring_quality(const double *x, const int32_t *p, double g[4][2]) {
  double q = aq_quad_scaled_jacobian(g[0], g[1], g[2], g[3]);
  for (int i = 0; i < 4; i++) {
    int k = (i + 1) & 3;
    double v = aq_quad_scaled_jacobian(x + 2 * p[i], x + 2 * p[k], g[k], g[i]);
    if (v < q) q = v;
  }
  return q;
}

/* The inner nodes g of the ring split of p (see ring_split), g[0] kept
 * at v0 if fix0; returns the worst scaled Jacobian of the five quads. */
static double ring_place(const aq_mesh2d *m, const int32_t p[4], int32_t v0, int fix0,
                         double g[4][2]) {
  const double *x = m->xy;
  double c[2] = {0.0, 0.0}, size = 0.0;
  for (int i = 0; i < 4; i++) {
    c[0] += 0.25 * x[2 * p[i]];
    c[1] += 0.25 * x[2 * p[i] + 1];
  }
  for (int i = 0; i < 4; i++) size += 0.25 * hypot(x[2 * p[i]] - c[0], x[2 * p[i] + 1] - c[1]);
  for (int i = 0; i < 4; i++) {
    double t = bad_bnd_corner(m, p, i) ? 0.3 : 0.5;
    g[i][0] = c[0] + t * (x[2 * p[i]] - c[0]);
    g[i][1] = c[1] + t * (x[2 * p[i] + 1] - c[1]);
  }
  if (fix0) memcpy(g[0], x + 2 * v0, sizeof g[0]);
  double q = ring_quality(x, p, g), h = 0.1 * size;
  static const double dir[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                   {0.7071, 0.7071}, {-0.7071, 0.7071},
                                   {0.7071, -0.7071}, {-0.7071, -0.7071}};
  for (int it = 0; it < 200 && h > 1e-4 * size; it++) {
    int better = 0;
    for (int i = fix0 ? 1 : 0; i < 4; i++)
      for (int k = 0; k < 8; k++) {
        double o0 = g[i][0], o1 = g[i][1];
        g[i][0] = o0 + h * dir[k][0];
        g[i][1] = o1 + h * dir[k][1];
        double v = ring_quality(x, p, g);
        if (v > q + 1e-12) {
          q = v;
          better = 1;
        } else {
          g[i][0] = o0;
          g[i][1] = o1;
        }
      }
    if (!better) h *= 0.5;
  }
  return q;
}

/* Ring split of the CCW quad p0..p3: the inner quad goes to slot e, the
 * first ring quad to slot f if f >= 0, node v (interior, unused once the
 * split is made) becomes the first inner node if v >= 0, kept where it
 * is if fix0 (a well).  *done = 1 if
 * made, which needs the worst scaled Jacobian of the five quads above
 * `need`.  The inner nodes start halfway to the centroid and are improved
 * by a pattern search on the worst of the five quads.  AQ_ERR_NOMEM. */
static aq_status ring_split(aq_mesh2d *m, const int32_t p[4], int32_t e, int32_t f0,
                            int32_t v0, int fix0, double need, int *done) {
  *done = 0;
  double sp = 0.0, g[4][2];
  for (int i = 0; i < 4; i++) sp += 0.25 * m->spacing[p[i]];
  if (ring_place(m, p, v0, fix0, g) <= need) return AQ_OK;
  if (m->nnodes + 4 > m->cap_nodes || m->nelems + 4 > m->cap_elems) {
    aq_status s = aq_mesh2d_reserve(m, m->cap_nodes * 2 + 16, m->cap_elems * 2 + 16);
    if (s != AQ_OK) return s;
  }
  int32_t gv[4];
  for (int i = 0; i < 4; i++) {
    int32_t v = (i == 0 && v0 >= 0) ? v0 : m->nnodes++;
    gv[i] = v;
    if (i == 0 && fix0) continue;
    m->xy[2 * v] = g[i][0];
    m->xy[2 * v + 1] = g[i][1];
    m->node_kind[v] = AQ_NODE_INTERIOR;
    m->node_seg[v] = -1;
    m->node_u[v] = 0.0;
    m->spacing[v] = sp;
  }
  int32_t dom = m->elem_domain[e];
  for (int i = 0; i < 4; i++) {
    int k = (i + 1) & 3;
    int32_t f = (i == 0 && f0 >= 0) ? f0 : m->nelems++;
    int32_t r[4] = {p[i], p[k], gv[k], gv[i]};
    memcpy(m->conn + 4 * f, r, sizeof r);
    m->elem_domain[f] = dom;
  }
  memcpy(m->conn + 4 * e, gv, sizeof gv);
  *done = 1;
  return AQ_OK;
}

/* Corner of quad q at a model point under AQ_QUAD_HALVED_FLOOR_ANGLE,
 * the narrowest, or -1: the ring split would halve it into two corners
 * under the floor (a junction polygon of two triangles with a straight
 * corner at a bank node beside one of 27 to 35 degrees, in width
 * variants of test_river_sweep). */
static int narrow_model_corner(const aq_mesh2d *m, const int32_t *q) {
  const double *x = m->xy;
  int best = -1;
  double ba = AQ_QUAD_HALVED_FLOOR_ANGLE;
  for (int i = 0; i < 4; i++) {
    if (q[i] >= m->nbnodes || m->node_kind[q[i]] != AQ_NODE_FIXED) continue;
    double cr, dt;
    corner_cd(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3], &cr, &dt);
    double a = atan2(cr, dt);
    if (cr > 0.0 && a < ba) ba = a, best = i;
  }
  return best;
}

/* The split of quad e = q that keeps its narrow corner k whole: with a
 * new interior node g, the quad (q[k-1], q[k], q[k+1], g) holds the
 * corner and the rest (q[k+1], q[k+2], q[k-1], g), reflex at g, is ring
 * split (six quads, five new interior nodes).  g is the best of a grid
 * over the parallelogram at the corner, judged by the worst of the six
 * quads, which must be above AQ_QUAD_RING_NEED (*done = 1 if made).
 * AQ_ERR_NOMEM. */
static aq_status keep_split(aq_mesh2d *m, const int32_t q[4], int32_t e, int k, int *done) {
  *done = 0;
  if (m->nnodes + 5 > m->cap_nodes || m->nelems + 5 > m->cap_elems) {
    aq_status s = aq_mesh2d_reserve(m, m->cap_nodes * 2 + 16, m->cap_elems * 2 + 16);
    if (s != AQ_OK) return s;
  }
  int32_t a = q[k], b = q[(k + 1) & 3], c = q[(k + 2) & 3], d = q[(k + 3) & 3], gv = m->nnodes;
  int32_t p[4] = {b, c, d, gv};
  double *x = m->xy, best = -INFINITY, bg[2] = {0.0, 0.0}, g[4][2];
  m->node_kind[gv] = AQ_NODE_INTERIOR; /* (a trial node past the count until made) */
  m->node_seg[gv] = -1;
  m->node_u[gv] = 0.0;
  m->spacing[gv] = 0.25 * (m->spacing[a] + m->spacing[b] + m->spacing[c] + m->spacing[d]);
  for (int i = 1; i < AQ_QUAD_RING_KEEP_GRID; i++)
    for (int j = 1; j < AQ_QUAD_RING_KEEP_GRID; j++) {
      double s_ = (double)i / AQ_QUAD_RING_KEEP_GRID, t = (double)j / AQ_QUAD_RING_KEEP_GRID;
      for (int l = 0; l < 2; l++)
        x[2 * gv + l] = x[2 * a + l] + s_ * (x[2 * b + l] - x[2 * a + l]) + t * (x[2 * d + l] - x[2 * a + l]);
      double v = aq_quad_scaled_jacobian(x + 2 * d, x + 2 * a, x + 2 * b, x + 2 * gv);
      if (v <= best) continue;
      v = fmin(v, ring_place(m, p, -1, 0, g));
      if (v > best) best = v, bg[0] = x[2 * gv], bg[1] = x[2 * gv + 1];
    }
  if (best <= AQ_QUAD_RING_NEED) return AQ_OK;
  x[2 * gv] = bg[0];
  x[2 * gv + 1] = bg[1];
  m->nnodes++;
  int32_t r = m->nelems++, qa[4] = {d, a, b, gv};
  m->elem_domain[r] = m->elem_domain[e];
  memcpy(m->conn + 4 * r, p, sizeof p);
  memcpy(m->conn + 4 * e, qa, sizeof qa);
  aq_status s = ring_split(m, p, r, -1, -1, 0, AQ_QUAD_RING_NEED, done);
  if (s == AQ_OK && !*done) { /* (the same search as above: not expected) */
    memcpy(m->conn + 4 * e, q, 4 * sizeof *q);
    m->nelems--;
    m->nnodes--;
  }
  return s;
}

/* Doublets left by the clean-up (an interior node v in exactly two
 * quads, which can never both be convex; the clean-up refuses them when
 * the merged quad has a straight boundary corner): the merged quad is
 * ring split (v reused as an inner node), or else merged anyway (v
 * removed, nodes renumbered).  cnt/e1/e2: scratch [nnodes]. */
static aq_status ring_doublets(aq_mesh2d *m, int wells, int32_t *tpts, int *nsplit, int32_t *cnt,
                               int32_t *e1, int32_t *e2) {
  int32_t nn = m->nnodes, ne = m->nelems, merged = 0;
  for (int32_t v = 0; v < nn; v++) cnt[v] = 0;
  for (int32_t e = 0; e < ne; e++)
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < 0) continue;
      if (cnt[v] == 0) e1[v] = e;
      else if (cnt[v] == 1) e2[v] = e;
      cnt[v]++;
    }
  for (int32_t v = 0; v < nn; v++) {
    int well = v >= m->nbnodes && m->node_kind[v] == AQ_NODE_FIXED;
    if (cnt[v] != 2 || (wells ? !well : m->node_kind[v] != AQ_NODE_INTERIOR)) continue;
    int32_t e = e1[v], f = e2[v];
    if (m->elem_domain[e] != m->elem_domain[f] || m->conn[4 * e + 3] < 0 || m->conn[4 * f + 3] < 0)
      continue;
    const int32_t *q = m->conn + 4 * e, *r = m->conn + 4 * f;
    int k = -1, kv = -1;
    for (int i = 0; i < 4; i++) {
      if (q[i] == v) k = i;
      if (r[i] == v) kv = i;
    }
    if (k < 0 || kv < 0) continue;
    int32_t a = q[(k + 1) & 3], x = q[(k + 2) & 3], b = q[(k + 3) & 3];
    if (r[(kv + 1) & 3] != b || r[(kv + 3) & 3] != a) continue;
    int32_t y = r[(kv + 2) & 3];
    if (y == x) continue;
    int32_t p[4] = {a, x, b, y};
    if (wells) { /* the well becomes the inner node of the corner nearest to it */
      int best = 0;
      double bd = INFINITY;
      for (int i = 0; i < 4; i++) {
        double dd = hypot(m->xy[2 * p[i]] - m->xy[2 * v], m->xy[2 * p[i] + 1] - m->xy[2 * v + 1]);
        if (dd < bd) bd = dd, best = i;
      }
      int32_t t[4];
      for (int i = 0; i < 4; i++) t[i] = p[(best + i) & 3];
      memcpy(p, t, sizeof t);
    }
    /* the doublet itself is never valid: any improvement is taken (a
     * negative corner left at an interior node of p is for smoothing) */
    double old = fmin(aq_quad_scaled_jacobian(m->xy + 2 * q[0], m->xy + 2 * q[1], m->xy + 2 * q[2],
                                              m->xy + 2 * q[3]),
                      aq_quad_scaled_jacobian(m->xy + 2 * r[0], m->xy + 2 * r[1], m->xy + 2 * r[2],
                                              m->xy + 2 * r[3]));
    double need = fmax(old, AQ_QUAD_RING_DOUBLET_NEED);
    int done = 0;
    aq_status s = ring_split(m, p, e, f, v, wells, need, &done);
    if (s != AQ_OK) return s;
    if (done) {
      (*nsplit)++;
      if (tpts) tpts[m->elem_domain[e]] += 3;
    } else if (wells) {
      continue; /* a well stays: the untangling smoother gets the two quads */
    } else {
      /* no ring: plain merge (a doublet of a chain merges next; the
       * clean-up and smoothing repair the rest) */
      memcpy(m->conn + 4 * e, p, sizeof p);
      m->conn[4 * f] = -2;
      merged++;
    }
    cnt[a] = cnt[b] = cnt[x] = cnt[y] = -1; /* their element lists changed */
    cnt[v] = done ? -1 : -7;                /* -7: node removed */
  }
  if (!merged) return AQ_OK;
  /* drop merged-away elements and nodes */
  aq_q_compact_elems(m);
  uint8_t *gone = aq_big_alloc((size_t)nn + 1);
  if (!gone) return AQ_ERR_NOMEM;
  for (int32_t v = 0; v < nn; v++) gone[v] = cnt[v] == -7;
  aq_status s = aq_q_drop_nodes(m, gone, nn, NULL);
  free(gone);
  return s;
}

aq_status aq_quad_ring_repair(aq_q_ctx *ctx, int *nsplit) {
  aq_mesh2d *m = ctx->m;
  int32_t *tpts = ctx->tpts;
  *nsplit = 0;
  int32_t ne = m->nelems;
  for (int32_t e = 0; e < ne; e++) {
    int32_t q[4];
    memcpy(q, m->conn + 4 * e, sizeof q);
    if (q[3] < 0) continue;
    int bad = 0;
    for (int i = 0; i < 4 && !bad; i++) bad = bad_bnd_corner(m, q, i);
    if (!bad || narrow_tip_quad(m, q)) continue;
    int32_t dom = m->elem_domain[e];
    int done = 0, k = narrow_model_corner(m, q);
    aq_status s = k >= 0 ? keep_split(m, q, e, k, &done) : AQ_OK;
    if (s == AQ_OK && done) {
      (*nsplit)++;
      if (tpts) tpts[dom] += 5;
      continue;
    }
    if (s == AQ_OK) s = ring_split(m, q, e, -1, -1, 0, AQ_QUAD_RING_NEED, &done);
    if (s != AQ_OK) return s;
    if (done) {
      (*nsplit)++;
      if (tpts) tpts[dom] += 4;
    }
  }
  size_t nn = (size_t)m->nnodes + 1;
  int32_t *cnt = aq_big_alloc(nn * sizeof *cnt), *e1 = aq_big_alloc(nn * sizeof *e1);
  int32_t *e2 = aq_big_alloc(nn * sizeof *e2);
  aq_status s = (cnt && e1 && e2) ? ring_doublets(m, 0, tpts, nsplit, cnt, e1, e2) : AQ_ERR_NOMEM;
  free(cnt);
  free(e1);
  free(e2);
  return s;
}

aq_status aq_quad_ring_folds(aq_q_ctx *ctx, int *nsplit) {
  aq_mesh2d *m = ctx->m;
  const double *x = m->xy;
  *nsplit = 0;
  int32_t ne = m->nelems;
  for (int32_t e = 0; e < ne; e++) {
    int32_t q[4];
    memcpy(q, m->conn + 4 * e, sizeof q);
    if (q[0] < 0 || q[3] < 0 ||
        aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) > AQ_QUAD_CONVEX_SJ)
      continue;
    int done = 0;
    aq_status s = ring_split(m, q, e, -1, -1, 0, AQ_QUAD_RING_NEED, &done);
    x = m->xy; /* (the split may have grown the arrays) */
    if (s != AQ_OK) return s;
    if (done) {
      (*nsplit)++;
      if (ctx->tpts) ctx->tpts[m->elem_domain[e]] += 4;
    }
  }
  return AQ_OK;
}

aq_status aq_quad_ring_well_doublets(aq_q_ctx *ctx, int *nsplit) {
  aq_mesh2d *m = ctx->m;
  *nsplit = 0;
  size_t nn = (size_t)m->nnodes + 1;
  int32_t *cnt = aq_big_alloc(nn * sizeof *cnt), *e1 = aq_big_alloc(nn * sizeof *e1);
  int32_t *e2 = aq_big_alloc(nn * sizeof *e2);
  aq_status s = (cnt && e1 && e2) ? ring_doublets(m, 1, ctx->tpts, nsplit, cnt, e1, e2) : AQ_ERR_NOMEM;
  free(cnt);
  free(e1);
  free(e2);
  return s;
}
