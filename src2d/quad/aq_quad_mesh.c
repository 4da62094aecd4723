/* aq_quad_mesh.c -- mesh primitives of the quad stage (aq_quad_mesh_internal.h). */
#include "aq_alloc.h"
#include "aq_quad_mesh_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

aq_status aq_q_bnd_index_build(aq_q_bnd_index *ix, const aq_boundary *bnd) {
  memset(ix, 0, sizeof *ix);
  ix->bnd = bnd;
  if (!bnd || bnd->nedges <= 0) return AQ_OK;
  int32_t nb = bnd->nnodes;
  int32_t *st = aq_big_calloc((size_t)nb + 1, sizeof *st);
  int32_t *li = aq_big_alloc((size_t)(2 * bnd->nedges) * sizeof *li);
  int32_t *cnt = aq_big_calloc((size_t)nb + 1, sizeof *cnt);
  if (!st || !li || !cnt) {
    free(st);
    free(li);
    free(cnt);
    return AQ_ERR_NOMEM;
  }
  for (int32_t e = 0; e < bnd->nedges; e++) {
    st[bnd->edge[2 * e] + 1]++;
    st[bnd->edge[2 * e + 1] + 1]++;
  }
  for (int32_t v = 0; v < nb; v++) st[v + 1] += st[v];
  for (int32_t e = 0; e < bnd->nedges; e++)
    for (int k = 0; k < 2; k++) {
      int32_t v = bnd->edge[2 * e + k];
      li[st[v] + cnt[v]++] = e;
    }
  free(cnt);
  ix->start = st;
  ix->list = li;
  return AQ_OK;
}

void aq_q_bnd_index_free(aq_q_bnd_index *ix) {
  free(ix->start);
  free(ix->list);
  memset(ix, 0, sizeof *ix);
}

int32_t aq_q_bnd_edge(const aq_q_bnd_index *ix, int32_t nbnodes, int32_t a, int32_t b) {
  const aq_boundary *bnd = ix->bnd;
  if (!bnd || !ix->start || a < 0 || b < 0 || a >= nbnodes || b >= nbnodes) return -1;
  if (a >= bnd->nnodes || b >= bnd->nnodes) return -1;
  for (int32_t k = ix->start[a]; k < ix->start[a + 1]; k++) {
    int32_t e = ix->list[k];
    int32_t p = bnd->edge[2 * e], q = bnd->edge[2 * e + 1];
    if ((p == a && q == b) || (p == b && q == a)) return e;
  }
  return -1;
}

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

/* Drop nodes marked gone (aq_quad_mesh_internal.h). */
aq_status aq_q_drop_nodes(aq_mesh2d *m, const uint8_t *gone, int32_t n, uint8_t *carry) {
  int32_t *map = aq_big_alloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  if (!map) return AQ_ERR_NOMEM;
  int32_t nn = 0;
  for (int32_t v = 0; v < m->nnodes; v++) {
    if (v < n && gone[v] && v >= m->nbnodes) {
      map[v] = -1;
      continue;
    }
    map[v] = nn;
    if (carry) carry[nn] = carry[v];
    if (nn != v) {
      m->xy[2 * nn] = m->xy[2 * v];
      m->xy[2 * nn + 1] = m->xy[2 * v + 1];
      m->spacing[nn] = m->spacing[v];
      m->node_kind[nn] = m->node_kind[v];
      m->node_seg[nn] = m->node_seg[v];
      m->node_u[nn] = m->node_u[v];
    }
    nn++;
  }
  for (int32_t i = 0; i < 4 * m->nelems; i++)
    if (m->conn[i] >= 0) m->conn[i] = map[m->conn[i]];
  m->nnodes = nn;
  free(map);
  return AQ_OK;
}

/* Drop elements marked dead (conn[4e] == -2) (aq_quad_mesh_internal.h). */
void aq_q_compact_elems(aq_mesh2d *m) {
  int32_t ne = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (m->conn[4 * e] == -2) continue;
    if (ne != e) {
      memcpy(m->conn + 4 * ne, m->conn + 4 * e, 4 * sizeof *m->conn);
      m->elem_domain[ne] = m->elem_domain[e];
    }
    ne++;
  }
  m->nelems = ne;
}

/* Parameter near uref at which curved segment s passes through node v
 * (Newton steps on the distance); NAN if they do not reach v.  The
 * parameter is a chord length in model units, so the difference step and
 * the stopping test scale with the segment's parameter span (an absolute
 * 1 would be a different step for every unit of length). */
static double u_through(const aq_boundary *bnd, int32_t s, const double *x, double uref) {
  double u = uref, p[2], q[2];
  double span = fabs(aq_boundary_seg_end_u(bnd, s, 1) - aq_boundary_seg_end_u(bnd, s, 0));
  if (!(span > 0.0)) span = fabs(uref) > 0.0 ? fabs(uref) : 1.0; /* a seam-to-seam segment */
  aq_boundary_eval(bnd, s, uref, p);
  double d0 = hypot(x[0] - p[0], x[1] - p[1]);
  for (int it = 0; it < 40; it++) {
    double h = 1e-7 * (span + fabs(u));
    aq_boundary_eval(bnd, s, u, p);
    aq_boundary_eval(bnd, s, u + h, q);
    double tx = (q[0] - p[0]) / h, ty = (q[1] - p[1]) / h, tt = tx * tx + ty * ty;
    if (!(tt > 0.0)) break;
    double du = ((x[0] - p[0]) * tx + (x[1] - p[1]) * ty) / tt;
    u += du;
    if (fabs(du) <= 1e-13 * (span + fabs(u))) break;
  }
  aq_boundary_eval(bnd, s, u, p);
  return isfinite(u) && hypot(x[0] - p[0], x[1] - p[1]) <= 1e-6 * d0 ? u : NAN;
}

double aq_q_node_u_on_seg(const aq_mesh2d *m, const aq_boundary *bnd, int32_t v,
                          int32_t s, double uref) {
  if ((m->node_kind[v] == AQ_NODE_LINE || m->node_kind[v] == AQ_NODE_CURVE) &&
      m->node_seg[v] == s)
    return m->node_u[v];
  const double *x = m->xy + 2 * v;
  /* on a curve, the parameter next to uref's: a closed spline passes
   * through its seam point at two parameters, and a segment's end may be
   * either */
  if (bnd->seg_curved[s] && isfinite(uref)) {
    double u = u_through(bnd, s, x, uref);
    if (isfinite(u)) return u;
  }
  double u0 = aq_boundary_seg_end_u(bnd, s, 0), u1 = aq_boundary_seg_end_u(bnd, s, 1);
  /* an end node of the segment: the parameter of that end (both, on a
   * closed segment: the one nearer uref) */
  if (bnd->seg_node_start && bnd->seg_nodes && bnd->seg_node_start[s + 1] > bnd->seg_node_start[s]) {
    int32_t first = bnd->seg_nodes[bnd->seg_node_start[s]];
    int32_t last = bnd->seg_nodes[bnd->seg_node_start[s + 1] - 1];
    if (first == last && v == first) return fabs(u1 - uref) < fabs(u0 - uref) ? u1 : u0;
    if (v == first) return u0;
    if (v == last) return u1;
  }
  /* not a node of s: the end nearer to it */
  double p0[2], p1[2];
  aq_boundary_eval(bnd, s, u0, p0);
  aq_boundary_eval(bnd, s, u1, p1);
  return hypot(p1[0] - x[0], p1[1] - x[1]) < hypot(p0[0] - x[0], p0[1] - x[1]) ? u1 : u0;
}

double aq_quad_scaled_jacobian(const double p0[2], const double p1[2],
                               const double p2[2], const double p3[2]) {
  const double *p[4] = {p0, p1, p2, p3};
  double q = 1.0;
  for (int i = 0; i < 4; i++) {
    double c = aq_q_corner_sj(p[(i + 3) & 3], p[i], p[(i + 1) & 3]);
    if (c < q) q = c;
  }
  return q;
}

/* Valences and ideal valences (aq_quad_mesh_internal.h). */
aq_status aq_q_valences(const aq_mesh2d *m, int32_t *val, int8_t *ideal) {
  double *ang = aq_big_calloc((size_t)m->nnodes + 1, sizeof *ang);
  if (!ang) return AQ_ERR_NOMEM;
  memset(val, 0, sizeof(int32_t) * (size_t)m->nnodes);
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[0] < 0) continue; /* dead slot */
    for (int j = 0; j < 4; j++) {
      val[q[j]]++;
      if (m->node_kind[q[j]] == AQ_NODE_INTERIOR) continue; /* ideal 4 */
      const double *a = m->xy + 2 * q[(j + 3) & 3], *b = m->xy + 2 * q[j], *d = m->xy + 2 * q[(j + 1) & 3];
      double ux = d[0] - b[0], uy = d[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
      double t = atan2(ux * vy - uy * vx, ux * vx + uy * vy);
      if (t < 0) t += AQ_QUAD_DEG(360.0);
      ang[q[j]] += t;
    }
  }
  for (int32_t v = 0; v < m->nnodes; v++) {
    if (m->node_kind[v] == AQ_NODE_INTERIOR) {
      ideal[v] = 4;
      continue;
    }
    int id = (int)floor(ang[v] / AQ_QUAD_DEG(90.0) + 0.5);
    ideal[v] = (int8_t)(id < 1 ? 1 : id > 6 ? 6 : id);
  }
  free(ang);
  return AQ_OK;
}

void aq_q_mesh_copy_free(aq_q_mesh_copy *c) {
  free(c->m.xy);
  free(c->m.spacing);
  free(c->m.node_kind);
  free(c->m.node_seg);
  free(c->m.node_u);
  free(c->m.conn);
  free(c->m.elem_domain);
  memset(c, 0, sizeof *c);
}

/* Copy the nodes and elements of src into dst's arrays (room checked by
 * the caller) and its counts. */
static void copy_items(aq_mesh2d *dst, const aq_mesh2d *src) {
  size_t nn = (size_t)src->nnodes, ne = (size_t)src->nelems;
  memcpy(dst->xy, src->xy, 2 * nn * sizeof *dst->xy);
  memcpy(dst->spacing, src->spacing, nn * sizeof *dst->spacing);
  memcpy(dst->node_kind, src->node_kind, nn * sizeof *dst->node_kind);
  memcpy(dst->node_seg, src->node_seg, nn * sizeof *dst->node_seg);
  memcpy(dst->node_u, src->node_u, nn * sizeof *dst->node_u);
  memcpy(dst->conn, src->conn, 4 * ne * sizeof *dst->conn);
  memcpy(dst->elem_domain, src->elem_domain, ne * sizeof *dst->elem_domain);
  dst->nnodes = src->nnodes;
  dst->nelems = src->nelems;
}

/* The copy is only read back by aq_q_mesh_restore, never worked on: big
 * arrays (aq_alloc.h) spare its first-touch page faults (the stage saves
 * the whole triangle mesh at entry, for the safety net).  The working
 * mesh's own arrays stay plain: 2 MiB-aligned node arrays side by side
 * map node i of each to the same cache sets, which cost the quad stage a
 * third more time when tried. */
aq_status aq_q_mesh_save(aq_q_mesh_copy *c, const aq_mesh2d *m) {
  memset(c, 0, sizeof *c);
  size_t nn = (size_t)m->nnodes + 1, ne = (size_t)m->nelems + 1;
  c->m = *m;
  c->m.xy = aq_big_alloc(2 * nn * sizeof *c->m.xy);
  c->m.spacing = aq_big_alloc(nn * sizeof *c->m.spacing);
  c->m.node_kind = aq_big_alloc(nn * sizeof *c->m.node_kind);
  c->m.node_seg = aq_big_alloc(nn * sizeof *c->m.node_seg);
  c->m.node_u = aq_big_alloc(nn * sizeof *c->m.node_u);
  c->m.conn = aq_big_alloc(4 * ne * sizeof *c->m.conn);
  c->m.elem_domain = aq_big_alloc(ne * sizeof *c->m.elem_domain);
  if (!c->m.xy || !c->m.spacing || !c->m.node_kind || !c->m.node_seg || !c->m.node_u ||
      !c->m.conn || !c->m.elem_domain) {
    aq_q_mesh_copy_free(c);
    return AQ_ERR_NOMEM;
  }
  copy_items(&c->m, m);
  return AQ_OK;
}

aq_status aq_q_mesh_restore(const aq_q_mesh_copy *c, aq_mesh2d *m) {
  if (c->m.nnodes > m->cap_nodes || c->m.nelems > m->cap_elems) {
    aq_status s = aq_mesh2d_reserve(m, c->m.nnodes, c->m.nelems);
    if (s != AQ_OK) return s;
  }
  copy_items(m, &c->m);
  return AQ_OK;
}

int aq_q_quad_flat_corner_bix(const aq_mesh2d *m, const aq_q_bnd_index *ix, const int32_t *q) {
  const double *x = m->xy;
  for (int i = 0; i < 4; i++) {
    int32_t v = q[i], a = q[(i + 3) & 3], b = q[(i + 1) & 3];
    if (m->node_kind[v] == AQ_NODE_INTERIOR || !aq_q_corner_flat(x + 2 * a, x + 2 * v, x + 2 * b))
      continue;
    const double *pa = x + 2 * a, *pv = x + 2 * v, *pb = x + 2 * b;
    int acute = (pa[0] - pv[0]) * (pb[0] - pv[0]) + (pa[1] - pv[1]) * (pb[1] - pv[1]) > 0.0;
    if (ix && m->node_kind[v] == AQ_NODE_FIXED && acute && aq_q_corner_sj(pa, pv, pb) > 0.0 &&
        aq_q_bnd_edge(ix, m->nbnodes, a, v) >= 0 && aq_q_bnd_edge(ix, m->nbnodes, v, b) >= 0)
      continue; /* (the model's own corner) */
    return i;
  }
  return -1;
}

int aq_q_narrow_split(const aq_mesh2d *m, int32_t v, int32_t nx, int32_t dg, int32_t pv, double *lo,
                      double *hi) {
  if (v >= m->nbnodes || m->node_kind[v] != AQ_NODE_FIXED) return 0;
  const double *b = m->xy + 2 * v, *p[3] = {m->xy + 2 * nx, m->xy + 2 * dg, m->xy + 2 * pv};
  double ang[3]; /* (next, v, chord), (chord, v, previous), (next, v, previous) */
  for (int s = 0; s < 3; s++) {
    const double *d = p[s == 1 ? 1 : 0], *a = p[s == 0 ? 1 : 2];
    double ux = d[0] - b[0], uy = d[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
    ang[s] = atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  }
  if (!(ang[2] > 0.0 && ang[2] < AQ_QUAD_TIP_MAX_ANGLE)) return 0;
  *lo = fmin(ang[0], ang[1]);
  *hi = fmax(ang[0], ang[1]);
  return 1;
}
