/* aq_boundary.c -- the boundary stage's entry points: build, destroy,
 * statistics and the validator (see aq_boundary.h).  The work is done by
 * aq_geom_analysis.c (features), aq_discretise.c (nodes) and aq_parity.c
 * (parity control; its header comment explains the rule and why it always
 * succeeds).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary_internal.h"

const char *aq_loop_kind_name(aq_loop_kind k) {
  switch (k) {
    case AQ_LOOP_SPECIAL: return "special";
    case AQ_LOOP_COMMON1: return "common1";
    case AQ_LOOP_COMMON2: return "common2";
    case AQ_LOOP_COMMON3: return "common3";
  }
  return "unknown";
}

aq_boundary_opts aq_boundary_opts_default(void) {
  aq_boundary_opts o;
  o.parity_control = 1;
  o.feature_size = 1;
  o.thin_tips = 0;
  return o;
}

void aq_boundary_destroy(aq_boundary *b) {
  if (!b) return;
  free(b->xy); free(b->spacing); free(b->kind); free(b->seg); free(b->u);
  free(b->model_point); free(b->edge); free(b->edge_left); free(b->edge_right);
  free(b->edge_seg); free(b->seg_curved); free(b->seg_curve); free(b->seg_p0);
  free(b->seg_p1); free(b->seg_left); free(b->seg_right); free(b->seg_node_start);
  free(b->seg_nodes); free(b->seg_parity_points); aq_bgeom_free(b->geom);
  free(b->domain_loop_start); free(b->loop_start); free(b->loop_nodes);
  free(b->loop_kind); free(b->loop_parity_points); free(b->char_points);
  free(b->well_xy); free(b->well_spacing); free(b->well_domain);
  free(b->spacing_model); free(b->well_spacing_model);
  free(b);
}

/* One spline per curve; a curve with coinciding consecutive points is an error. */
static aq_status make_splines(const aq_model *m, aq_bspline ***out, aq_diag *d) {
  aq_bspline **sp = calloc((size_t)m->ncurves + 1, sizeof *sp);
  if (!sp) return AQ_ERR_NOMEM;
  for (int32_t c = 0; c < m->ncurves; c++) {
    int32_t c0 = m->curve_start[c], n = m->curve_start[c + 1] - c0;
    double *xy = malloc(sizeof(double) * 2 * ((size_t)n + 1));
    if (!xy) goto nomem;
    for (int32_t i = 0; i < n; i++) {
      xy[2 * i] = m->point_xy[2 * m->curve_pts[c0 + i]];
      xy[2 * i + 1] = m->point_xy[2 * m->curve_pts[c0 + i] + 1];
    }
    int closed = n >= 2 && m->curve_pts[c0] == m->curve_pts[c0 + n - 1];
    aq_status st = aq_bspline_create(xy, n, closed, &sp[c]);
    free(xy);
    if (st == AQ_ERR_NOMEM) goto nomem;
    if (st != AQ_OK) {
      for (int32_t k = 0; k < c; k++) aq_bspline_destroy(sp[k]);
      free(sp);
      return aq_diag_set(d, AQ_ERR_GEOMETRY, m->path, m->curve_line[c],
                         "curve has too few or coinciding points for a B-spline");
    }
  }
  *out = sp;
  return AQ_OK;
nomem:
  for (int32_t k = 0; k < m->ncurves; k++) aq_bspline_destroy(sp[k]);
  free(sp);
  return AQ_ERR_NOMEM;
}

static int alloc_boundary(const aq_model *m, const aq_ganalysis *a, aq_boundary *b) {
  int32_t ns = a->nsegs, nl = m->nloops;
  b->ndomains = m->ndomains;
  b->nsegs = ns;
  b->nloops = nl;
  b->seg_curved = malloc((size_t)ns + 1);
  b->seg_curve = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_p0 = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_p1 = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_left = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_right = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_parity_points = calloc((size_t)ns + 1, sizeof(int32_t));
  b->domain_loop_start = malloc(sizeof(int32_t) * ((size_t)m->ndomains + 1));
  b->loop_kind = malloc((size_t)nl + 1);
  b->loop_parity_points = calloc((size_t)nl + 1, sizeof(int32_t));
  b->char_points = malloc(sizeof(int32_t) * ((size_t)a->nchar + 1));
  b->well_xy = malloc(sizeof(double) * 2 * ((size_t)m->nwells + 1));
  b->well_spacing = malloc(sizeof(double) * ((size_t)m->nwells + 1));
  b->well_domain = malloc(sizeof(int32_t) * ((size_t)m->nwells + 1));
  return b->seg_curved && b->seg_curve && b->seg_p0 && b->seg_p1 && b->seg_left && b->seg_right &&
         b->seg_parity_points && b->domain_loop_start && b->loop_kind && b->loop_parity_points &&
         b->char_points && b->well_xy && b->well_spacing && b->well_domain;
}

/* Segments, loops, characteristic points and wells as the analysis and the
 * model give them. */
static aq_status copy_features(const aq_model *m, const aq_ganalysis *a, aq_boundary *b) {
  int32_t *loop_dom = malloc(sizeof(int32_t) * ((size_t)m->nloops + 1));
  if (!loop_dom) return AQ_ERR_NOMEM;
  for (int32_t dm = 0; dm < m->ndomains; dm++) {
    b->domain_loop_start[dm] = m->domain_loop_start[dm];
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) loop_dom[l] = dm;
  }
  b->domain_loop_start[m->ndomains] = m->domain_loop_start[m->ndomains];
  for (int32_t s = 0; s < a->nsegs; s++) {
    b->seg_curved[s] = (int8_t)(a->seg_curve[s] >= 0);
    b->seg_curve[s] = a->seg_curve[s];
    b->seg_p0[s] = a->seg_pts[a->seg_start[s] + s];
    b->seg_p1[s] = a->seg_pts[a->seg_start[s + 1] + s];
    b->seg_left[s] = loop_dom[a->seg_loop_l[s]];
    b->seg_right[s] = a->seg_loop_r[s] >= 0 ? loop_dom[a->seg_loop_r[s]] : -1;
  }
  free(loop_dom);
  for (int32_t l = 0; l < m->nloops; l++) b->loop_kind[l] = a->loop_kind[l];
  b->nchar = a->nchar;
  memcpy(b->char_points, a->chars, sizeof(int32_t) * (size_t)a->nchar);
  b->nwells = m->nwells;
  for (int32_t w = 0; w < m->nwells; w++) {
    int32_t p = m->well_pt[w];
    b->well_xy[2 * w] = m->point_xy[2 * p];
    b->well_xy[2 * w + 1] = m->point_xy[2 * p + 1];
    b->well_spacing[w] = m->point_spacing[p];
    b->well_domain[w] = m->well_domain[w];
  }
  return AQ_OK;
}

/* The spacing limited to the local feature size; the wells' model spacing kept. */
static aq_status limit_to_features(const aq_model *m, const aq_ganalysis *a, int thin_tips, aq_boundary *b) {
  b->well_spacing_model = malloc(sizeof(double) * ((size_t)m->nwells + 1));
  if (!b->well_spacing_model) return AQ_ERR_NOMEM;
  memcpy(b->well_spacing_model, b->well_spacing, sizeof(double) * (size_t)m->nwells);
  aq_status st = aq_feature_limit(m, a, b->geom, b->well_spacing, thin_tips);
  if (st == AQ_OK) b->spacing_grade = AQ_FS_GRADE;
  return st;
}

/* Boundary nodes whose boundary edges are all much shorter than their
 * spacing (model points closer together than the spacing: a 2,000-point
 * circle at a sixteenth of it) take the longest of those edges as their
 * spacing, which the tri stage grades into the interior (spacing_model
 * keeps the model's): otherwise each such node is the corner of one
 * triangle or quad reaching far inside, nearly straight (issue 20: sj
 * 0.003, corners of 179.8 degrees at boundary nodes). */
static aq_status limit_to_close_points(aq_boundary *b) {
  int32_t nn = b->nnodes, nlim = 0;
  double *lmax = calloc((size_t)nn + 1, sizeof *lmax);
  if (!lmax) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < b->nedges; e++) {
    int32_t p = b->edge[2 * e], q = b->edge[2 * e + 1];
    double l = hypot(b->xy[2 * q] - b->xy[2 * p], b->xy[2 * q + 1] - b->xy[2 * p + 1]);
    lmax[p] = fmax(lmax[p], l);
    lmax[q] = fmax(lmax[q], l);
  }
  for (int32_t v = 0; v < nn; v++) nlim += lmax[v] > 0.0 && lmax[v] < AQ_CLOSE_POINTS * b->spacing[v];
  if (nlim > 0 && !b->spacing_model) {
    b->spacing_model = malloc(sizeof(double) * ((size_t)nn + 1));
    if (b->spacing_model) memcpy(b->spacing_model, b->spacing, sizeof(double) * (size_t)nn);
  }
  aq_status st = nlim > 0 && !b->spacing_model ? AQ_ERR_NOMEM : AQ_OK;
  for (int32_t v = 0; st == AQ_OK && v < nn; v++)
    if (lmax[v] > 0.0 && lmax[v] < AQ_CLOSE_POINTS * b->spacing[v]) b->spacing[v] = lmax[v];
  if (nlim > 0 && b->spacing_grade <= 0.0) b->spacing_grade = AQ_FS_GRADE;
  free(lmax);
  return st;
}

/* Even edge counts per loop; the parity points counted per loop. */
static aq_status control_parity(const aq_model *m, const aq_ganalysis *a, const double *ideal, int32_t *ne,
                                aq_boundary *b, aq_diag *d) {
  aq_status st = aq_parity_control(m, a, ideal, ne, b->seg_parity_points);
  if (st != AQ_OK) return aq_diag_set(d, st, m->path, 0, "parity control failed");
  for (int32_t s = 0; s < a->nsegs; s++) {
    if (!b->seg_parity_points[s]) continue;
    b->loop_parity_points[a->seg_loop_l[s]] += b->seg_parity_points[s];
    if (a->seg_loop_r[s] >= 0) b->loop_parity_points[a->seg_loop_r[s]] += b->seg_parity_points[s];
  }
  return AQ_OK;
}

/* Everything after the geometry: features, spacing, counts, nodes, check. */
static aq_status fill_boundary(const aq_model *m, const aq_boundary_opts *o, const aq_ganalysis *a,
                               aq_boundary *b, aq_diag *d) {
  int32_t *ne = malloc(sizeof(int32_t) * ((size_t)a->nedges + 1));
  double *ideal = malloc(sizeof(double) * ((size_t)a->nedges + 1));
  aq_status st = ne && ideal && alloc_boundary(m, a, b) ? copy_features(m, a, b) : AQ_ERR_NOMEM;
  if (!st && o->feature_size) st = limit_to_features(m, a, o->thin_tips, b);
  if (!st) {
    aq_discretise_counts(a, b->geom, ne, ideal);
    if (o->parity_control) st = control_parity(m, a, ideal, ne, b, d);
  }
  if (!st) st = aq_discretise_nodes(m, a, ne, b);
  if (!st && o->feature_size) st = limit_to_close_points(b);
  if (!st) st = aq_discretise_check_crossings(m, b, d);
  free(ne);
  free(ideal);
  return st;
}

static void free_splines(aq_bspline **splines, int32_t n) {
  if (!splines) return;
  for (int32_t c = 0; c < n; c++) aq_bspline_destroy(splines[c]);
  free(splines);
}

aq_status aq_boundary_build(const aq_model *m, const aq_boundary_opts *opts,
                            aq_boundary **out, aq_diag *d) {
  aq_boundary_opts o = opts ? *opts : aq_boundary_opts_default();
  *out = NULL;
  if (!m) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "no model");
  aq_bspline **splines = NULL;
  aq_ganalysis a;
  memset(&a, 0, sizeof a);
  aq_boundary *b = NULL;
  aq_status st = make_splines(m, &splines, d);
  if (!st) st = aq_ganalysis_build(m, splines, &a, d);
  if (!st && !(b = calloc(1, sizeof *b))) st = AQ_ERR_NOMEM;
  if (!st) {
    b->frame_scale = 1.0; /* aq_frame_tag says otherwise */
    st = aq_bgeom_build(m, &a, splines, (aq_bgeom **)&b->geom);
  }
  if (!st) {
    splines = NULL; /* owned by b->geom now */
    st = fill_boundary(m, &o, &a, b, d);
  }
  aq_ganalysis_free(&a);
  free_splines(splines, m->ncurves);
  if (st) {
    if (st == AQ_ERR_NOMEM) aq_diag_set(d, st, m->path, 0, "out of memory in the boundary stage");
    aq_boundary_destroy(b);
    return st;
  }
  *out = b;
  return AQ_OK;
}

int32_t aq_boundary_domain_edges(const aq_boundary *b, int32_t dom) {
  if (dom < 0 || dom >= b->ndomains) return 0;
  int32_t l0 = b->domain_loop_start[dom], l1 = b->domain_loop_start[dom + 1];
  return b->loop_start[l1] - b->loop_start[l0];
}

aq_spacing_stats aq_boundary_spacing_stats(const aq_boundary *b) {
  aq_spacing_stats st = {0.0, INFINITY, 0.0, 0};
  const aq_bgeom *g = b->geom;
  double sum = 0.0;
  for (int32_t e = 0; e < b->nedges; e++) {
    const double *p = b->xy + 2 * b->edge[2 * e], *q = b->xy + 2 * b->edge[2 * e + 1];
    double len = hypot(q[0] - p[0], q[1] - p[1]);
    double um = 0.5 * (g->edge_u[2 * e] + g->edge_u[2 * e + 1]);
    double h = aq_boundary_spacing_at(b, b->edge_seg[e], um);
    double r = len / h;
    sum += r;
    if (r < st.min) st.min = r;
    if (r > st.max) st.max = r;
  }
  st.nedges = b->nedges;
  st.mean = b->nedges > 0 ? sum / b->nedges : 0.0;
  if (b->nedges == 0) st.min = 0.0;
  return st;
}

/* ---- validator ------------------------------------------------------------- */

typedef struct ekey_ix { uint64_t key; int32_t e; } ekey_ix;

static int cmp_ek(const void *pa, const void *pb) {
  const ekey_ix *a = pa, *b = pb;
  return a->key < b->key ? -1 : (a->key > b->key);
}

static int32_t lookup_edge(const ekey_ix *ks, int32_t n, int32_t a, int32_t b, int32_t nn) {
  int32_t lo = a < b ? a : b, hi = a < b ? b : a;
  uint64_t k = (uint64_t)lo * (uint64_t)nn + (uint64_t)hi;
  int32_t l = 0, h = n - 1;
  while (l <= h) {
    int32_t mid = (l + h) / 2;
    if (ks[mid].key == k) return ks[mid].e;
    if (ks[mid].key < k) l = mid + 1; else h = mid - 1;
  }
  return -1;
}

#define BAD(...) return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, __VA_ARGS__)

/* CSR bounds of domains and loops; segments start and end at their fixed
 * model points and list only their own nodes. */
static aq_status check_segments(const aq_boundary *b, aq_diag *d) {
  int32_t nn = b->nnodes, nd = b->ndomains;
  if (b->domain_loop_start[0] != 0 || b->domain_loop_start[nd] != b->nloops)
    BAD("domain_loop_start does not cover the loops");
  for (int32_t dm = 0; dm < nd; dm++)
    if (b->domain_loop_start[dm + 1] <= b->domain_loop_start[dm]) BAD("domain %d has no loop", dm);
  if (b->loop_start[0] != 0) BAD("loop_start[0] != 0");
  for (int32_t l = 0; l < b->nloops; l++)
    if (b->loop_start[l + 1] - b->loop_start[l] < 3) BAD("loop %d has fewer than 3 nodes", l);
  if (b->seg_node_start[0] != 0) BAD("seg_node_start[0] != 0");
  for (int32_t s = 0; s < b->nsegs; s++) {
    int32_t k0 = b->seg_node_start[s], k1 = b->seg_node_start[s + 1];
    if (k1 - k0 < 2) BAD("segment %d has fewer than 2 nodes", s);
    int32_t f = b->seg_nodes[k0], t = b->seg_nodes[k1 - 1];
    if (f < 0 || f >= nn || t < 0 || t >= nn) BAD("segment %d: node out of range", s);
    if (b->kind[f] != AQ_NODE_FIXED || b->model_point[f] != b->seg_p0[s] ||
        b->kind[t] != AQ_NODE_FIXED || b->model_point[t] != b->seg_p1[s])
      BAD("segment %d does not start and end at its fixed model points", s);
    for (int32_t k = k0 + 1; k < k1 - 1; k++) {
      int32_t v = b->seg_nodes[k];
      if (v < 0 || v >= nn || (b->seg[v] != s && b->kind[v] != AQ_NODE_FIXED))
        BAD("segment %d lists node %d of another segment", s, v);
    }
    if (b->seg_left[s] < 0 || b->seg_left[s] >= nd || b->seg_right[s] >= nd ||
        b->seg_right[s] == b->seg_left[s])
      BAD("segment %d has bad domains", s);
  }
  return AQ_OK;
}

/* Every node is a model point or lies on its segment where its parameter
 * says; each model point is at most one node. */
static aq_status check_nodes(const aq_boundary *b, aq_diag *d) {
  int32_t nn = b->nnodes;
  for (int32_t v = 0; v < nn; v++) {
    if (b->kind[v] == AQ_NODE_FIXED) {
      if (b->model_point[v] < 0 || b->seg[v] != -1) BAD("fixed node %d is not a model point", v);
    } else if (b->kind[v] == AQ_NODE_LINE || b->kind[v] == AQ_NODE_CURVE) {
      int32_t s = b->seg[v];
      if (s < 0 || s >= b->nsegs || b->model_point[v] != -1) BAD("node %d: bad segment", v);
      if (b->seg_curved[s] != (b->kind[v] == AQ_NODE_CURVE)) BAD("node %d: kind does not match its segment", v);
      double xy[2];
      aq_boundary_eval(b, s, b->u[v], xy);
      double err = hypot(xy[0] - b->xy[2 * v], xy[1] - b->xy[2 * v + 1]);
      if (!(err <= AQ_BOUNDARY_CHECK_ON_SEG * b->spacing[v])) BAD("node %d is not where its segment parameter says", v);
    } else {
      BAD("node %d has kind %d", v, b->kind[v]);
    }
    if (!(b->spacing[v] > 0.0)) BAD("node %d has no spacing", v);
  }
  int32_t maxp = -1;
  for (int32_t v = 0; v < nn; v++) if (b->model_point[v] > maxp) maxp = b->model_point[v];
  int8_t *seen = calloc((size_t)maxp + 2, 1);
  if (!seen) return AQ_ERR_NOMEM;
  for (int32_t v = 0; v < nn; v++) {
    int32_t p = b->model_point[v];
    if (p < 0) continue;
    if (seen[p]) { free(seen); BAD("model point %d has two nodes", p); }
    seen[p] = 1;
  }
  free(seen);
  return AQ_OK;
}

/* Edges have valid nodes, domains and segments and are listed once; ks
 * gets them sorted by key. */
static aq_status check_edges(const aq_boundary *b, ekey_ix *ks, aq_diag *d) {
  int32_t nn = b->nnodes, nE = b->nedges, nd = b->ndomains;
  for (int32_t e = 0; e < nE; e++) {
    int32_t p = b->edge[2 * e], q = b->edge[2 * e + 1];
    if (p < 0 || p >= nn || q < 0 || q >= nn || p == q) BAD("edge %d: bad nodes", e);
    if (b->edge_left[e] < 0 || b->edge_left[e] >= nd || b->edge_right[e] < -1 ||
        b->edge_right[e] >= nd || b->edge_right[e] == b->edge_left[e])
      BAD("edge %d: bad domains", e);
    if (b->edge_seg[e] < 0 || b->edge_seg[e] >= b->nsegs) BAD("edge %d: bad segment", e);
    int32_t lo = p < q ? p : q, hi = p < q ? q : p;
    ks[e].key = (uint64_t)lo * (uint64_t)nn + (uint64_t)hi;
    ks[e].e = e;
  }
  qsort(ks, (size_t)nE, sizeof *ks, cmp_ek);
  for (int32_t i = 1; i < nE; i++)
    if (ks[i].key == ks[i - 1].key) BAD("edge %d is listed twice", ks[i].e);
  return AQ_OK;
}

/* Each domain's loops run its edges with the domain on their left, each
 * edge once per side; with require_parity every count is even. */
static aq_status check_loops(const aq_boundary *b, const ekey_ix *ks, int32_t *usel, int32_t *user,
                             int require_parity, aq_diag *d) {
  int32_t nn = b->nnodes, nE = b->nedges;
  for (int32_t dm = 0; dm < b->ndomains; dm++) {
    int64_t total = 0;
    for (int32_t l = b->domain_loop_start[dm]; l < b->domain_loop_start[dm + 1]; l++) {
      int32_t k0 = b->loop_start[l], k1 = b->loop_start[l + 1];
      total += k1 - k0;
      for (int32_t k = k0; k < k1; k++) {
        int32_t p = b->loop_nodes[k], q = b->loop_nodes[k + 1 < k1 ? k + 1 : k0];
        if (p < 0 || p >= nn || q < 0 || q >= nn) BAD("loop %d: node out of range", l);
        int32_t e = lookup_edge(ks, nE, p, q, nn);
        if (e < 0) BAD("loop %d: nodes %d-%d are not an edge", l, p, q);
        int fwd = b->edge[2 * e] == p;
        if ((fwd ? b->edge_left[e] : b->edge_right[e]) != dm)
          BAD("loop %d runs edge %d with its domain on the wrong side", l, e);
        (fwd ? usel : user)[e]++;
      }
      if (require_parity && ((k1 - k0) & 1)) BAD("loop %d has an odd number of edges (%d)", l, k1 - k0);
    }
    if (require_parity && (total & 1)) BAD("domain %d has an odd number of edges", dm);
  }
  for (int32_t e = 0; e < nE; e++) {
    if (usel[e] != 1) BAD("edge %d is used %d times by its left domain", e, usel[e]);
    if (user[e] != (b->edge_right[e] >= 0 ? 1 : 0))
      BAD("edge %d is used %d times by its right domain", e, user[e]);
  }
  return AQ_OK;
}

#undef BAD

aq_status aq_boundary_check(const aq_boundary *b, int require_parity, aq_diag *d) {
  if (!b) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "no boundary");
  int32_t nE = b->nedges;
  ekey_ix *ks = malloc(sizeof *ks * ((size_t)nE + 1));
  int32_t *usel = calloc((size_t)nE + 1, sizeof(int32_t));
  int32_t *user = calloc((size_t)nE + 1, sizeof(int32_t));
  aq_status st = ks && usel && user ? check_segments(b, d) : AQ_ERR_NOMEM;
  if (!st) st = check_nodes(b, d);
  if (!st) st = check_edges(b, ks, d);
  if (!st) st = check_loops(b, ks, usel, user, require_parity, d);
  if (st == AQ_ERR_NOMEM) aq_diag_set(d, st, NULL, 0, "out of memory checking the boundary");
  free(ks);
  free(usel);
  free(user);
  return st;
}
