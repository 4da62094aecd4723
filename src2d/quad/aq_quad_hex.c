/* aq_quad_hex.c -- hexagons of the mixed-mesh stage: polygons of
 * elements with inserted nodes, the choice of a plan to split a hexagon
 * into quads (a chord, a fan around a new centre node, or two new nodes),
 * and the creation of the nodes and elements of a plan.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_internal.h"

aq_status aq_q_add_node(aq_mesh2d *m, const double xy[2], int kind, int32_t seg,
                          double u, double spacing, int32_t *out) {
  if (m->nnodes + 1 > m->cap_nodes) {
    aq_status s = aq_mesh2d_reserve(m, m->cap_nodes * 2 + 16, m->cap_elems);
    if (s != AQ_OK) return s;
  }
  int32_t v = m->nnodes++;
  m->xy[2 * v] = xy[0];
  m->xy[2 * v + 1] = xy[1];
  m->node_kind[v] = (int8_t)kind;
  m->node_seg[v] = seg;
  m->node_u[v] = u;
  m->spacing[v] = spacing;
  *out = v;
  return AQ_OK;
}

aq_status aq_q_add_elem(aq_mesh2d *m, int32_t dom, const int32_t q[4], int32_t replace) {
  int32_t e = replace;
  if (e < 0) {
    if (m->nelems + 1 > m->cap_elems) {
      aq_status s = aq_mesh2d_reserve(m, m->cap_nodes, m->cap_elems * 2 + 16);
      if (s != AQ_OK) return s;
    }
    e = m->nelems++;
  }
  memcpy(m->conn + 4 * e, q, 4 * sizeof *q);
  m->elem_domain[e] = dom;
  return AQ_OK;
}

/* Polygon of element e with new nodes mid[j] (-1: none) inserted on its
 * edges; flat[i] = 1 for an inserted node.  Returns the node count. */

int aq_q_elem_poly(const aq_mesh2d *m, int32_t e, const int32_t mid[4], int32_t *poly,
                     int *flat) {
  int k = aq_q_nverts(m, e), np = 0;
  for (int j = 0; j < k; j++) {
    poly[np] = m->conn[4 * e + j];
    flat[np++] = 0;
    if (mid[j] >= 0) {
      poly[np] = mid[j];
      flat[np++] = 1;
    }
  }
  return np;
}

/* 1 if the n nodes of polygon p are all different. */
int aq_q_poly_simple(const int32_t *p, int n) {
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      if (p[a] == p[b]) return 0;
  return 1;
}

/* Union of two CCW polygons that share the edge a-b (a->b in P, b->a in
 * Q).  Returns the node count of out, 0 if the edge is not found. */
int aq_q_merge_poly(const int32_t *p, const int *fp, int np, const int32_t *q,
                      const int *fq, int nq, int32_t a, int32_t b, int32_t *out, int *fout) {
  int ia = -1, ib = -1, n = 0;
  for (int i = 0; i < np; i++)
    if (p[i] == a && p[(i + 1) % np] == b) ia = i;
  for (int i = 0; i < nq; i++)
    if (q[i] == b && q[(i + 1) % nq] == a) ib = i;
  if (ia < 0 || ib < 0) return 0;
  for (int i = 0; i < np; i++) { /* b ... a around P */
    int t = (ia + 1 + i) % np;
    out[n] = p[t];
    fout[n++] = fp[t];
  }
  for (int i = 2; i < nq; i++) { /* after a, before b around Q */
    int t = (ib + i) % nq;
    out[n] = q[t];
    fout[n++] = fq[t];
  }
  return n;
}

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

int aq_q_nodes_joined(const aq_mesh2d *m, const aq_q_rm *r, int32_t a, int32_t b) {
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
double aq_q_hex_plan(const aq_mesh2d *m, const aq_q_rm *r, const int32_t *p,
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

/* Element e (an old slot) is rewritten: the edge index must look at it
 * (on allocation failure the index is dropped: full scans). */
void aq_q_index_elem(aq_q_rm *r, int32_t e) {
  if (!r || r->lfail || e < 0) return;
  const aq_mesh2d *m = r->m;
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
static aq_status split_hex_plan(aq_mesh2d *m, const aq_q_rm *r, int32_t dom, const int32_t *p,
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

aq_status aq_q_split_hex(aq_mesh2d *m, aq_q_rm *r, int32_t dom, const int32_t *p,
                         const int *flat, int32_t replace, int32_t *added) {
  int32_t ne0 = m->nelems;
  aq_status s = split_hex_plan(m, r, dom, p, flat, replace, added);
  /* index what was written, for aq_q_nodes_joined */
  if (s == AQ_OK && r) {
    aq_q_index_elem(r, replace);
    for (int32_t e = ne0; e < m->nelems; e++) aq_q_index_elem(r, e);
  }
  return s;
}
