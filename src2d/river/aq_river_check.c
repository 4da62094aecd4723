/* aq_river_check.c -- the river oracle: the 1D network against the model
 * file as read (aq_river_net_check_model, contract in aq_river.h).
 *
 * The pipeline builds the net from the model with banks and its boundary;
 * this file sees neither.  It rebuilds from the source model only what the
 * contract needs: the domain on each side of every directed loop edge,
 * the domains around every point, the points of reaches with a width, the
 * junction rule, and (through the coverage oracle's edge table,
 * aq_coverage_internal.h) the position along every width-0 edge, curved
 * or straight.  From the mesh it reads coordinates, elements and domains.
 * The banks of reaches with a width are checked in aq_river_check_width.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river_check_internal.h"
#include "aq_river_keys_internal.h"

/* ---------------------------------------------------------------------------
 * What the source model says
 * ------------------------------------------------------------------------- */

static void src_free(src_info *s) {
  if (s->g_ok) cv_model_free(&s->g);
  free(s->ekey); free(s->edom); free(s->pd_start); free(s->pd_dom); free(s->nreach);
  free(s->on_width);
}

typedef struct kd { uint64_t k; int32_t d; } kd;

static int cmp_kd(const void *a, const void *b) {
  uint64_t x = ((const kd *)a)->k, y = ((const kd *)b)->k;
  return (x > y) - (x < y);
}

/* The directed loop edges, sorted, with the domain on their left, and the
 * domains around each point (a point on two loops of one domain is listed
 * once).  t: room for every loop edge, last: for every point. */
static void src_edges(src_info *s, kd *t, int32_t *last) {
  const aq_model *md = s->md;
  int32_t np = md->npoints;
  for (int32_t p = 0; p < np; p++) last[p] = -1;
  for (int32_t dom = 0; dom < md->ndomains; dom++)
    for (int32_t l = md->domain_loop_start[dom]; l < md->domain_loop_start[dom + 1]; l++)
      for (int32_t k = md->loop_start[l]; k < md->loop_start[l + 1]; k++) {
        int32_t p = md->loop_pts[k];
        int32_t q = md->loop_pts[k + 1 < md->loop_start[l + 1] ? k + 1 : md->loop_start[l]];
        t[s->nedge].k = rv_directed_key(p, q);
        t[s->nedge++].d = dom;
        if (last[p] != dom) { last[p] = dom; s->pd_start[p + 2]++; }
      }
  qsort(t, (size_t)s->nedge, sizeof *t, cmp_kd);
  for (int32_t i = 0; i < s->nedge; i++) { s->ekey[i] = t[i].k; s->edom[i] = t[i].d; }
  for (int32_t p = 0; p < np; p++) s->pd_start[p + 2] += s->pd_start[p + 1];
  for (int32_t p = 0; p < np; p++) last[p] = -1;
  for (int32_t dom = 0; dom < md->ndomains; dom++)
    for (int32_t k = md->loop_start[md->domain_loop_start[dom]];
         k < md->loop_start[md->domain_loop_start[dom + 1]]; k++) {
      int32_t p = md->loop_pts[k];
      if (last[p] != dom) { last[p] = dom; s->pd_dom[s->pd_start[p + 1]++] = dom; }
    }
}

/* The reaches through each point, the points of width reaches, and the
 * largest coordinate magnitude.  last: room for every point. */
static void src_reaches(src_info *s, int32_t *last) {
  const aq_model *md = s->md;
  int32_t np = md->npoints;
  for (int32_t p = 0; p < np; p++) last[p] = -1;
  for (int32_t r = 0; r < md->nrivers; r++)
    for (int32_t k = md->river_start[r]; k < md->river_start[r + 1]; k++) {
      int32_t p = md->river_pts[k];
      if (last[p] != r) { last[p] = r; s->nreach[p]++; }
      if (md->river_width[r] > 0) s->on_width[p] = 1;
    }
  for (int32_t p = 0; p < np; p++) {
    s->rmax = fmax(s->rmax, fabs(md->point_xy[2 * p]));
    s->rmax = fmax(s->rmax, fabs(md->point_xy[2 * p + 1]));
  }
}

static int src_init(src_info *s, const aq_model *md) {
  memset(s, 0, sizeof *s);
  s->md = md;
  if (!cv_model_init(&s->g, md)) return 0;
  s->g_ok = 1;
  int32_t np = md->npoints, nl = md->loop_start[md->nloops];
  kd *t = malloc(((size_t)nl + 1) * sizeof *t);
  s->ekey = malloc(((size_t)nl + 1) * sizeof *s->ekey);
  s->edom = malloc(((size_t)nl + 1) * sizeof *s->edom);
  s->pd_start = calloc((size_t)np + 2, sizeof *s->pd_start);
  s->pd_dom = malloc(((size_t)nl + 1) * sizeof *s->pd_dom);
  s->nreach = calloc((size_t)np + 1, sizeof *s->nreach);
  s->on_width = calloc((size_t)np + 1, 1);
  int32_t *last = malloc(((size_t)np + 1) * sizeof *last);
  int ok = t && s->ekey && s->edom && s->pd_start && s->pd_dom && s->nreach && s->on_width && last;
  if (ok) {
    src_edges(s, t, last);
    src_reaches(s, last);
  }
  free(t); free(last);
  return ok;
}

int32_t rc_src_left(const src_info *s, int32_t p, int32_t q) {
  int32_t i = rv_find_key(s->ekey, s->nedge, rv_directed_key(p, q));
  return i >= 0 ? s->edom[i] : -1;
}

static int src_point_has(const src_info *s, int32_t p, int32_t dom) {
  for (int32_t t = s->pd_start[p]; t < s->pd_start[p + 1]; t++)
    if (s->pd_dom[t] == dom) return 1;
  return 0;
}

int rc_src_junction(const src_info *s, int32_t p) {
  return s->nreach[p] >= 2 || s->pd_start[p + 1] - s->pd_start[p] >= 3;
}

/* ---------------------------------------------------------------------------
 * What the mesh says: elements around each node
 * ------------------------------------------------------------------------- */

static int node_elems_build(const aq_mesh2d *m, node_elems *x) {
  x->start = calloc((size_t)m->nnodes + 2, sizeof *x->start);
  x->list = malloc((4 * (size_t)m->nelems + 1) * sizeof *x->list);
  if (!x->start || !x->list) return 0;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (v >= 0 && v < m->nnodes) x->start[v + 2]++;
    }
  for (int32_t v = 0; v < m->nnodes; v++) x->start[v + 2] += x->start[v + 1];
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (v >= 0 && v < m->nnodes) x->list[x->start[v + 1]++] = e;
    }
  return 1;
}

static int used_by(const aq_mesh2d *m, const node_elems *x, int32_t v, int32_t dom) {
  for (int32_t t = x->start[v]; t < x->start[v + 1]; t++)
    if (m->elem_domain[x->list[t]] == dom) return 1;
  return 0;
}

/* ---------------------------------------------------------------------------
 * The walk along one reach
 * ------------------------------------------------------------------------- */

static int same_xy(const double *a, const double *b) { return a[0] == b[0] && a[1] == b[1]; }

/* Where x lies along the straight segment a-b: *t (0 at a, 1 at b) and the
 * distance from the segment's line. */
static double seg_locate(const double *a, const double *b, const double *x, double *t) {
  double dx = b[0] - a[0], dy = b[1] - a[1], L2 = dx * dx + dy * dy;
  double rx = x[0] - a[0], ry = x[1] - a[1];
  *t = L2 > 0 ? (rx * dx + ry * dy) / L2 : 0;
  return L2 > 0 ? fabs(rx * dy - ry * dx) / sqrt(L2) : hypot(rx, ry);
}

/* 1D node i lies on edge e of reach r (points P_e -> P_e+1): 1 and *t, or
 * 0.  Width-0 edges go through the coverage oracle's edge (its B-spline
 * when curved); width edges are straight (the banks straighten them). */
static int on_edge(ctx *c, int32_t r, int32_t e, const double *x, double *t) {
  const aq_model *md = c->s->md;
  int32_t p = md->river_pts[md->river_start[r] + e], q = md->river_pts[md->river_start[r] + e + 1];
  const double *a = md->point_xy + 2 * p, *b = md->point_xy + 2 * q;
  double L = hypot(b[0] - a[0], b[1] - a[1]);
  if (md->river_width[r] == 0) {
    cv_edge ce = cv_model_edge(&c->s->g, p, q);
    if (ce.spl) {
      if (!cv_edge_locate(&c->s->g, &ce, x, t)) return 0;
      double y[2];
      aq_bspline_eval(ce.spl, cv_edge_param(&ce, *t), y);
      c->out->max_on_river = fmax(c->out->max_on_river, hypot(x[0] - y[0], x[1] - y[1]) / c->s->g.diag);
      return 1;
    }
  }
  double dist = seg_locate(a, b, x, t);
  if (!(dist <= c->s->g.tol_on && *t >= -c->s->g.tol_on / L && *t <= 1 + c->s->g.tol_on / L))
    return 0;
  c->out->max_on_river = fmax(c->out->max_on_river, dist / c->s->g.diag);
  return 1;
}

#define FAIL(...) aq_diag_set(c->d, AQ_ERR_INTERNAL, md->path, md->river_line[r], __VA_ARGS__)

/* Walk the 1D nodes of reach r along the source polyline.  Out: edge[i]
 * the source edge the river edge (i-1, i) lies on (edge[0] = 0), pt[i] the
 * source point node i stands on or -1, par[i] its place along its edge
 * (0 at a point). */
static aq_status walk(ctx *c, int32_t r, int32_t *edge, int32_t *pt, double *par) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  int32_t k0 = md->river_start[r], n = md->river_start[r + 1] - k0;
  int32_t i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
  int soft0 = md->river_width[r] == 0 && c->s->on_width[md->river_pts[k0]];
  int soft1 = md->river_width[r] == 0 && c->s->on_width[md->river_pts[k0 + n - 1]];
  if (nn < 2)
    return FAIL("river '%s': %d 1D nodes, the reach has %d points", md->river_name[r], (int)nn, (int)n);
  int32_t j = 0; /* last model point passed */
  double tprev = 0;
  for (int32_t i = 0; i < nn; i++) {
    const double *x = net->xy + 2 * (i0 + i);
    pt[i] = -1;
    edge[i] = j;
    par[i] = 0;
    if (i == 0) {
      if (same_xy(x, md->point_xy + 2 * md->river_pts[k0])) { pt[0] = md->river_pts[k0]; continue; }
      if (soft0 && on_edge(c, r, 0, x, &tprev) && tprev < 1) { par[0] = tprev; continue; }
      return FAIL("river '%s': the first 1D node (%.10g, %.10g) is not at the reach's first point %d",
                  md->river_name[r], x[0], x[1], (int)md->point_id[md->river_pts[k0]]);
    }
    if (j + 1 < n && same_xy(x, md->point_xy + 2 * md->river_pts[k0 + j + 1])) {
      j++;
      pt[i] = md->river_pts[k0 + j];
      tprev = 0;
      continue;
    }
    double t = 0;
    if (j + 1 < n && on_edge(c, r, j, x, &t) && t > tprev && t < 1) {
      tprev = par[i] = t;
      continue;
    }
    if (j + 1 >= n)
      return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g) comes after the reach's last point %d",
                  md->river_name[r], (int)i, (int)nn, x[0], x[1],
                  (int)md->point_id[md->river_pts[k0 + n - 1]]);
    return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g) is not on the river between points %d "
                "and %d after the node before it (a point of the reach skipped, or the node moved)",
                md->river_name[r], (int)i, (int)nn, x[0], x[1], (int)md->point_id[md->river_pts[k0 + j]],
                (int)md->point_id[md->river_pts[k0 + j + 1]]);
  }
  int ends_at_last = pt[nn - 1] == md->river_pts[k0 + n - 1] && j == n - 1;
  if (!ends_at_last && !(soft1 && j == n - 2 && pt[nn - 1] < 0)) {
    const double *x = net->xy + 2 * (i0 + nn - 1);
    return FAIL("river '%s': the last 1D node (%.10g, %.10g) is not at the reach's last point %d",
                md->river_name[r], x[0], x[1], (int)md->point_id[md->river_pts[k0 + n - 1]]);
  }
  return AQ_OK;
}

/* Checks every entry of every node shares: a mesh node used by its
 * domain, a source domain; at a model point, exactly the domains there. */
aq_status rc_entries_basic(ctx *c, int32_t r, int32_t i, int32_t pt) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  int32_t g = net->node_start[r] + i, nn = net->node_start[r + 1] - net->node_start[r];
  if (net->ov_start[g + 1] <= net->ov_start[g])
    return FAIL("river '%s': 1D node %d of %d has no overland entry", md->river_name[r], (int)i, (int)nn);
  for (int32_t t = net->ov_start[g]; t < net->ov_start[g + 1]; t++) {
    int32_t v = net->ov_node[t], dom = net->ov_domain[t];
    c->out->nentries++;
    if (v < 0 || v >= c->m->nnodes || dom < 0 || dom >= md->ndomains)
      return FAIL("river '%s': 1D node %d of %d: entry (node %d, domain %d) is out of range (%d "
                  "mesh nodes, %d domains in the model)", md->river_name[r], (int)i, (int)nn, (int)v,
                  (int)dom, (int)c->m->nnodes, (int)md->ndomains);
    if (!used_by(c->m, &c->ne, v, dom))
      return FAIL("river '%s': 1D node %d of %d: mesh node %d is used by no element of domain '%s'",
                  md->river_name[r], (int)i, (int)nn, (int)v, md->domain_name[dom]);
    if (pt >= 0 && !src_point_has(c->s, pt, dom))
      return FAIL("river '%s': 1D node %d of %d at point %d maps to domain '%s', whose loops do not "
                  "pass through that point", md->river_name[r], (int)i, (int)nn, (int)md->point_id[pt],
                  md->domain_name[dom]);
  }
  if (pt >= 0)
    for (int32_t k = c->s->pd_start[pt]; k < c->s->pd_start[pt + 1]; k++) {
      int32_t dom = c->s->pd_dom[k], found = 0;
      for (int32_t t = net->ov_start[g]; t < net->ov_start[g + 1] && !found; t++)
        found = net->ov_domain[t] == dom;
      if (!found)
        return FAIL("river '%s': 1D node %d of %d at point %d has no entry in domain '%s' (the "
                    "model's loops of that domain pass through the point)", md->river_name[r], (int)i,
                    (int)nn, (int)md->point_id[pt], md->domain_name[dom]);
    }
  return AQ_OK;
}

/* Mesh node of the first entry of 1D node g in domain dom, or -1. */
static int32_t entry_in(const aq_river_net *net, int32_t g, int32_t dom) {
  for (int32_t t = net->ov_start[g]; t < net->ov_start[g + 1]; t++)
    if (net->ov_domain[t] == dom) return net->ov_node[t];
  return -1;
}

static aq_status check_zero(ctx *c, int32_t r, const int32_t *edge, const int32_t *pt) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  int32_t k0 = md->river_start[r];
  int32_t i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
  int split = md->river_nodes == AQ_RIVER_SPLIT;
  for (int32_t i = 0; i < nn; i++) {
    int32_t g = i0 + i;
    aq_status st = rc_entries_basic(c, r, i, pt[i]);
    if (st) return st;
    for (int32_t t = net->ov_start[g]; t < net->ov_start[g + 1]; t++) {
      int32_t v = net->ov_node[t];
      if (!same_xy(c->m->xy + 2 * v, net->xy + 2 * g))
        return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g) maps to mesh node %d at (%.10g, "
                    "%.10g), not at its position", md->river_name[r], (int)i, (int)nn,
                    net->xy[2 * g], net->xy[2 * g + 1], (int)v, c->m->xy[2 * v], c->m->xy[2 * v + 1]);
      if (!split && v != net->ov_node[net->ov_start[g]])
        return FAIL("river '%s': 1D node %d of %d maps to mesh nodes %d and %d with river-nodes "
                    "shared (one node expected)", md->river_name[r], (int)i, (int)nn,
                    (int)net->ov_node[net->ov_start[g]], (int)v);
    }
    /* both banks of the river edges at this node */
    for (int side = 0; side < 2; side++) {
      int32_t e = side == 0 ? (i > 0 ? edge[i] : -1) : (i + 1 < nn ? edge[i + 1] : -1);
      if (e < 0) continue;
      int32_t p = md->river_pts[k0 + e], q = md->river_pts[k0 + e + 1];
      int32_t L = rc_src_left(c->s, p, q), R = rc_src_left(c->s, q, p);
      if (L < 0 || R < 0)
        return FAIL("river '%s': edge %d-%d is not an interface edge of the model's loops",
                    md->river_name[r], (int)md->point_id[p], (int)md->point_id[q]);
      int32_t vl = entry_in(net, g, L), vr = entry_in(net, g, R);
      if (vl < 0 || vr < 0)
        return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g) on edge %d-%d has no entry on the "
                    "bank of domain '%s'", md->river_name[r], (int)i, (int)nn, net->xy[2 * g],
                    net->xy[2 * g + 1], (int)md->point_id[p], (int)md->point_id[q],
                    md->domain_name[vl < 0 ? L : R]);
      if (split && i > 0 && i + 1 < nn && vl == vr)
        return FAIL("river '%s': 1D node %d of %d maps both banks ('%s', '%s') to mesh node %d with "
                    "river-nodes split", md->river_name[r], (int)i, (int)nn, md->domain_name[L],
                    md->domain_name[R], (int)vl);
      /* off the model's points, the two banks are all there is */
      if (pt[i] < 0)
        for (int32_t t = net->ov_start[g]; t < net->ov_start[g + 1]; t++)
          if (net->ov_domain[t] != L && net->ov_domain[t] != R)
            return FAIL("river '%s': 1D node %d of %d on edge %d-%d maps to domain '%s', which is on "
                        "neither bank", md->river_name[r], (int)i, (int)nn, (int)md->point_id[p],
                        (int)md->point_id[q], md->domain_name[net->ov_domain[t]]);
    }
  }
  return AQ_OK;
}

/* The junction flags against the source's rule: a node at a model point
 * (a reach end always stands for its point) is a junction as the point
 * is; a node between points is none. */
static aq_status check_junctions(ctx *c, int32_t r, const int32_t *pt) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  int32_t k0 = md->river_start[r], n = md->river_start[r + 1] - k0;
  int32_t i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
  for (int32_t i = 0; i < nn; i++) {
    int32_t p = i == 0 ? md->river_pts[k0] : i == nn - 1 ? md->river_pts[k0 + n - 1] : pt[i];
    int want = p >= 0 && rc_src_junction(c->s, p);
    if ((net->junction[i0 + i] != 0) != want)
      return FAIL("river '%s': 1D node %d of %d is%s marked a junction, the model says it is%s",
                  md->river_name[r], (int)i, (int)nn, net->junction[i0 + i] ? "" : " not",
                  want ? "" : " not");
  }
  return AQ_OK;
}

#undef FAIL

/* ---------------------------------------------------------------------------
 * Entry point
 * ------------------------------------------------------------------------- */

aq_status aq_river_net_check_model(const aq_river_net *net, const aq_mesh2d *m,
                                   const aq_model *source, aq_river_check *out, aq_diag *d) {
  aq_river_check local;
  if (!out) out = &local;
  memset(out, 0, sizeof *out);
  if (!net || !m || !source)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_net_check_model: bad argument");
  const aq_model *md = source;
  if (net->nreaches != md->nrivers)
    return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, 0, "river network has %d reaches, the model %d",
                       (int)net->nreaches, (int)md->nrivers);
  if ((md->river_nodes == AQ_RIVER_SPLIT) != (net->split != 0))
    return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, 0, "river network says river-nodes %s, the "
                       "model %s", net->split ? "split" : "shared",
                       md->river_nodes == AQ_RIVER_SPLIT ? "split" : "shared");
  for (int32_t r = 0; r < md->nrivers; r++) {
    int32_t a = net->node_start[r], b = net->node_start[r + 1];
    if (strcmp(net->name[r], md->river_name[r]) != 0 || net->width[r] != md->river_width[r] ||
        a < 0 || b < a || b > net->nnodes)
      return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->river_line[r],
                         "river '%s': network reach %d is '%s' (width %g, nodes %d..%d), not the "
                         "model's", md->river_name[r], (int)r, net->name[r], net->width[r], (int)a, (int)b);
    if (net->ov_start[a] < 0 || net->ov_start[b] < net->ov_start[a])
      return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->river_line[r],
                         "river '%s': overland entry lists out of order", md->river_name[r]);
  }
  ctx c = {net, m, NULL, {NULL, NULL}, out, d};
  src_info s;
  int32_t *edge = NULL, *pt = NULL;
  double *par = NULL;
  aq_status st = AQ_OK;
  int32_t maxn = 0;
  for (int32_t r = 0; r < md->nrivers; r++)
    if (net->node_start[r + 1] - net->node_start[r] > maxn) maxn = net->node_start[r + 1] - net->node_start[r];
  edge = malloc(((size_t)maxn + 1) * sizeof *edge);
  pt = malloc(((size_t)maxn + 1) * sizeof *pt);
  par = malloc(((size_t)maxn + 1) * sizeof *par);
  int sok = src_init(&s, md);
  c.s = &s;
  if (!edge || !pt || !par || !sok || !node_elems_build(m, &c.ne)) {
    st = aq_diag_set(d, AQ_ERR_NOMEM, md->path, 0, "out of memory checking the river network");
    goto done;
  }
  for (int32_t r = 0; r < md->nrivers && !st; r++) {
    st = walk(&c, r, edge, pt, par);
    if (!st) st = md->river_width[r] > 0 ? rc_check_width(&c, r, edge, pt, par) : check_zero(&c, r, edge, pt);
    if (!st) st = check_junctions(&c, r, pt);
    out->nnodes += net->node_start[r + 1] - net->node_start[r];
  }
done:
  src_free(&s);
  free(c.ne.start); free(c.ne.list); free(edge); free(pt); free(par);
  return st;
}
