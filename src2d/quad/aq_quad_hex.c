/* aq_quad_hex.c -- hexagon plans (aq_quad_hex_internal.h): the choice of a plan
 * to split a hexagon into quads (a chord, a fan around a new centre
 * node, or two new nodes), the creation of the nodes and elements of a
 * plan, and the node -> element index that tells whether a chord's ends
 * are already joined.
 */
#include "aq_quad_hex_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double poly_quad_sj(const aq_mesh2d *m, int32_t a, int32_t b, int32_t c, int32_t d) {
  const double *x = m->xy;
  return aq_quad_scaled_jacobian(x + 2 * a, x + 2 * b, x + 2 * c, x + 2 * d);
}

/* 1 if nodes a and b are joined by an edge of some element (a scan of
 * the whole mesh: used only for the rare hexagon splits). */
static int elem_has_edge(const aq_mesh2d *m, int32_t e, int32_t a, int32_t b) {
  const int32_t *q = m->conn + 4 * e;
  int k = q[3] < 0 ? 3 : 4;
  if (q[0] < 0) return 0;
  for (int j = 0; j < k; j++) {
    int32_t u = q[j], v = q[(j + 1) % k];
    if ((u == a && v == b) || (u == b && v == a)) return 1;
  }
  return 0;
}

int aq_q_nodes_joined(const aq_mesh2d *m, const aq_q_elem_index *r, int32_t a, int32_t b) {
  if (!r || !r->estart || r->lfail) {
    for (int32_t e = 0; e < m->nelems; e++)
      if (elem_has_edge(m, e, a, b)) return 1;
    return 0;
  }
  /* elements at a when the index was built, then those written since
   * (entries may be stale: elem_has_edge looks at the element as it is) */
  if (a < r->nn0)
    for (int32_t i = r->estart[a]; i < r->estart[a + 1]; i++)
      if (elem_has_edge(m, r->elist[i], a, b)) return 1;
  if (a < r->lcapn)
    for (int32_t i = r->lhead[a]; i >= 0; i = r->lnext[i])
      if (elem_has_edge(m, r->lelem[i], a, b)) return 1;
  return 0;
}

/* Positions of the two new nodes of the double template (flats at
 * polygon positions i and i+1). */
static void dbl_nodes(const double *x, const int32_t *p, int i, double g1[2], double g2[2]) {
  const double *a = x + 2 * p[i], *b = x + 2 * p[(i + 1) % 6];
  const double *c = x + 2 * p[(i + 3) % 6], *d = x + 2 * p[(i + 4) % 6];
  for (int l = 0; l < 2; l++) {
    g1[l] = 0.5 * a[l] + 0.25 * (c[l] + d[l]);
    g2[l] = 0.5 * b[l] + 0.25 * (c[l] + d[l]);
  }
}

/* Plan for splitting hexagon p: *chord = i for the chord (i, i+3), or
 * -1 and *fan = parity of the spoke ends for a centre fan.  A node marked
 * flat, or whose polygon angle is nearly straight, must end the chord or
 * a spoke.  Returns the worst scaled Jacobian of the result (-INFINITY
 * if no plan exists). */
double aq_q_hex_plan(const aq_mesh2d *m, const aq_q_elem_index *r, const int32_t *p,
                       const int *flat_in, int *chord, int *fan, int *dbl) {
  const double *x = m->xy;
  int flat[6];
  for (int k = 0; k < 6; k++) {
    const double *a = x + 2 * p[(k + 5) % 6], *b = x + 2 * p[k], *c = x + 2 * p[(k + 1) % 6];
    double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
    double ang = atan2(ux * vy - uy * vx, ux * vx + uy * vy); /* interior angle */
    if (ang < 0) ang += AQ_QUAD_DEG(360.0);
    flat[k] = flat_in[k] || ang > AQ_QUAD_HEX_STRAIGHT;
  }
  double bq = -INFINITY;
  *chord = -1;
  *fan = -1;
  *dbl = -1;
  for (int i = 0; i < 3; i++) {
    int ok = 1;
    for (int k = 0; k < 6; k++)
      if (flat[k] && k != i && k != i + 3) ok = 0;
    if (!ok || aq_q_nodes_joined(m, r, p[i], p[i + 3])) continue;
    double q0 = poly_quad_sj(m, p[i], p[i + 1], p[i + 2], p[i + 3]);
    double q1 = poly_quad_sj(m, p[i + 3], p[(i + 4) % 6], p[(i + 5) % 6], p[i]);
    double q = q0 < q1 ? q0 : q1;
    if (q > bq) {
      bq = q;
      *chord = i;
    }
  }
  double g[2] = {0, 0};
  for (int i = 0; i < 6; i++) {
    g[0] += x[2 * p[i]] / 6.0;
    g[1] += x[2 * p[i] + 1] / 6.0;
  }
  for (int st = 0; st < 2; st++) {
    int ok = 1;
    for (int k = 0; k < 6; k++)
      if (flat[k] && (k % 2) != st) ok = 0;
    if (!ok) continue;
    double q = INFINITY;
    for (int i = 0; i < 6; i += 2) {
      double v = aq_quad_scaled_jacobian(g, x + 2 * p[(st + i) % 6], x + 2 * p[(st + i + 1) % 6],
                                         x + 2 * p[(st + i + 2) % 6]);
      if (v < q) q = v;
    }
    /* a fan adds a node: prefer a chord unless it is much worse */
    if (q - AQ_QUAD_HEX_FAN_COST > bq) {
      bq = q - AQ_QUAD_HEX_FAN_COST;
      *chord = -1;
      *fan = st;
    }
  }
  /* two new nodes: flats at i, i+1 (and nowhere else) */
  for (int i = 0; i < 6; i++) {
    int ok = 1;
    for (int k = 0; k < 6; k++)
      if (flat[k] && k != i && k != (i + 1) % 6) ok = 0;
    if (!ok) continue;
    double g1[2], g2[2];
    dbl_nodes(x, p, i, g1, g2);
    const double *P[6];
    for (int k = 0; k < 6; k++) P[k] = x + 2 * p[(i + k) % 6];
    /* P[0] = first flat; quads (P5,P0,g1,P4) (P0,P1,g2,g1) (P1,P2,P3,g2) (g1,g2,P3,P4) */
    double q = aq_quad_scaled_jacobian(P[5], P[0], g1, P[4]);
    double v = aq_quad_scaled_jacobian(P[0], P[1], g2, g1);
    if (v < q) q = v;
    v = aq_quad_scaled_jacobian(P[1], P[2], P[3], g2);
    if (v < q) q = v;
    v = aq_quad_scaled_jacobian(g1, g2, P[3], P[4]);
    if (v < q) q = v;
    if (q - AQ_QUAD_HEX_DBL_COST > bq) {
      bq = q - AQ_QUAD_HEX_DBL_COST;
      *chord = -1;
      *fan = -1;
      *dbl = i;
    }
  }
  return bq;
}

aq_status aq_q_elem_index_build(aq_q_elem_index *r, const aq_mesh2d *m) {
  free(r->estart);
  free(r->elist);
  r->nn0 = m->nnodes;
  r->ne0 = m->nelems;
  r->nl = 0;
  r->lfail = 0;
  for (int32_t v = 0; v < r->lcapn; v++) r->lhead[v] = -1;
  r->estart = aq_big_calloc((size_t)m->nnodes + 2, sizeof *r->estart);
  r->elist = aq_big_alloc((4 * (size_t)m->nelems + 1) * sizeof *r->elist);
  if (!r->estart || !r->elist) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++)
      if (m->conn[4 * e + j] >= 0) r->estart[m->conn[4 * e + j] + 2]++;
  for (int32_t v = 0; v < m->nnodes; v++) r->estart[v + 2] += r->estart[v + 1];
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++)
      if (m->conn[4 * e + j] >= 0) r->elist[r->estart[m->conn[4 * e + j] + 1]++] = e;
  return AQ_OK;
}

void aq_q_elem_index_free(aq_q_elem_index *r) {
  free(r->estart);
  free(r->elist);
  free(r->lhead);
  free(r->lnext);
  free(r->lelem);
  memset(r, 0, sizeof *r);
}

/* (On allocation failure the index is dropped: full scans, the same
 * answers.) */
void aq_q_elem_index_add(aq_q_elem_index *r, const aq_mesh2d *m, int32_t e) {
  if (!r || r->lfail || e < 0) return;
  int k = aq_q_nverts(m, e);
  if (m->nnodes > r->lcapn) {
    int32_t cap = 2 * m->nnodes + 64;
    int32_t *h = realloc(r->lhead, (size_t)cap * sizeof *h);
    if (!h) {
      r->lfail = 1;
      return;
    }
    for (int32_t v = r->lcapn; v < cap; v++) h[v] = -1;
    r->lhead = h;
    r->lcapn = cap;
  }
  if (r->nl + k > r->lcap) {
    int32_t cap = 2 * (r->nl + k) + 256;
    int32_t *nx = realloc(r->lnext, (size_t)cap * sizeof *nx);
    if (nx) r->lnext = nx;
    int32_t *el = nx ? realloc(r->lelem, (size_t)cap * sizeof *el) : NULL;
    if (el) r->lelem = el;
    if (!nx || !el) {
      r->lfail = 1;
      return;
    }
    r->lcap = cap;
  }
  for (int j = 0; j < k; j++) {
    int32_t v = m->conn[4 * e + j];
    r->lelem[r->nl] = e;
    r->lnext[r->nl] = r->lhead[v];
    r->lhead[v] = r->nl++;
  }
}

/* The quads of hexagon p by its plan (aq_q_hex_plan); the first goes to
 * slot `replace`. */
static aq_status split_hex_plan(aq_mesh2d *m, const aq_q_elem_index *r, int32_t dom, const int32_t *p,
                                const int *flat, int32_t replace, int32_t *added) {
  int best, fan, dbl;
  aq_status s;
  double bq = aq_q_hex_plan(m, r, p, flat, &best, &fan, &dbl);
  if (dbl >= 0) {
    double g1[2], g2[2];
    int32_t v1, v2;
    dbl_nodes(m->xy, p, dbl, g1, g2);
    double sp = m->spacing[p[dbl]];
    s = aq_q_add_node(m, g1, AQ_NODE_INTERIOR, -1, 0.0, sp, &v1);
    if (s == AQ_OK) s = aq_q_add_node(m, g2, AQ_NODE_INTERIOR, -1, 0.0, sp, &v2);
    if (s != AQ_OK) return s;
    *added += 2;
    int32_t P[6];
    for (int k = 0; k < 6; k++) P[k] = p[(dbl + k) % 6];
    int32_t q0[4] = {P[5], P[0], v1, P[4]}, q1[4] = {P[0], P[1], v2, v1};
    int32_t q2[4] = {P[1], P[2], P[3], v2}, q3[4] = {v1, v2, P[3], P[4]};
    s = aq_q_add_elem(m, dom, q0, replace);
    if (s == AQ_OK) s = aq_q_add_elem(m, dom, q1, -1);
    if (s == AQ_OK) s = aq_q_add_elem(m, dom, q2, -1);
    if (s == AQ_OK) s = aq_q_add_elem(m, dom, q3, -1);
    return s;
  }
  if (best < 0 && fan < 0) {
    /* no clean plan: the chord through the first marked node (smoothing
     * has to repair it) */
    best = 0;
    for (int k = 0; k < 6; k++)
      if (flat[k]) best = k % 3;
  }
  (void)bq;
  if (best >= 0) {
    int32_t q0[4], q1[4];
    aq_q_hexagon_split(p, best, q0, q1);
    s = aq_q_add_elem(m, dom, q0, replace);
    if (s == AQ_OK) s = aq_q_add_elem(m, dom, q1, -1);
    return s;
  }
  double g[2] = {0, 0}, sp = 0;
  for (int i = 0; i < 6; i++) {
    g[0] += m->xy[2 * p[i]] / 6.0;
    g[1] += m->xy[2 * p[i] + 1] / 6.0;
    sp += m->spacing[p[i]] / 6.0;
  }
  int32_t gv;
  s = aq_q_add_node(m, g, AQ_NODE_INTERIOR, -1, 0.0, sp, &gv);
  if (s != AQ_OK) return s;
  (*added)++;
  for (int i = 0; i < 6; i += 2) {
    int32_t q[4] = {gv, p[(fan + i) % 6], p[(fan + i + 1) % 6], p[(fan + i + 2) % 6]};
    s = aq_q_add_elem(m, dom, q, i == 0 ? replace : -1);
    if (s != AQ_OK) return s;
  }
  return AQ_OK;
}

aq_status aq_q_split_hex(aq_mesh2d *m, aq_q_elem_index *r, int32_t dom, const int32_t *p,
                         const int *flat, int32_t replace, int32_t *added) {
  int32_t ne0 = m->nelems;
  aq_status s = split_hex_plan(m, r, dom, p, flat, replace, added);
  /* index what was written, for aq_q_nodes_joined */
  if (s == AQ_OK && r) {
    aq_q_elem_index_add(r, m, replace);
    for (int32_t e = ne0; e < m->nelems; e++) aq_q_elem_index_add(r, m, e);
  }
  return s;
}
