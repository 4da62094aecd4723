/* aq_geom_analysis.c -- geometric features of a model (paper section 2.2.2):
 * unique edges and the loops using them, characteristic points, segments
 * and the kind of every loop (section 3.3.2).
 *
 * Segments: a straight edge is a segment by itself; consecutive curved
 * edges of one curve form one segment, which ends at a characteristic
 * point, where the curve ends, and where the pair of loops on its two
 * sides changes.  A segment runs so that a domain lies on its left (an
 * outer segment has loop_r == -1); along a curve its parameters are
 * monotonic (increasing or decreasing), unwrapped across the start of a
 * closed curve.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_boundary_internal.h"

typedef struct side_key {
  uint64_t key;
  int32_t side;
} side_key;

static int cmp_side(const void *pa, const void *pb) {
  const side_key *a = pa, *b = pb;
  if (a->key != b->key) return a->key < b->key ? -1 : 1;
  return a->side < b->side ? -1 : (a->side > b->side);
}

static uint64_t ekey(int32_t a, int32_t b, int32_t np) {
  int32_t lo = a < b ? a : b, hi = a < b ? b : a;
  return (uint64_t)lo * (uint64_t)np + (uint64_t)hi;
}

void aq_ganalysis_free(aq_ganalysis *g) {
  if (!g) return;
  free(g->ea); free(g->eb); free(g->eloop_l); free(g->eloop_r);
  free(g->ecurve); free(g->eseg); free(g->loop_edge); free(g->loop_fwd);
  free(g->pdeg); free(g->chars); free(g->seg_curve); free(g->seg_loop_l);
  free(g->seg_loop_r); free(g->seg_start); free(g->seg_edges);
  free(g->seg_efwd); free(g->seg_pts); free(g->seg_pu); free(g->loop_kind);
  memset(g, 0, sizeof *g);
}

/* Find the edge between a and b by binary search in the sorted side keys. */
static int32_t find_edge(const side_key *ks, int32_t ns, const int32_t *side_edge,
                         int32_t a, int32_t b, int32_t np) {
  uint64_t k = ekey(a, b, np);
  int32_t lo = 0, hi = ns - 1;
  while (lo <= hi) {
    int32_t mid = (lo + hi) / 2;
    if (ks[mid].key == k) return side_edge[ks[mid].side];
    if (ks[mid].key < k) lo = mid + 1; else hi = mid - 1;
  }
  return -1;
}

/* Start a new segment; returns its index. */
static int32_t seg_open(aq_ganalysis *g, int32_t curve) {
  int32_t s = g->nsegs++;
  g->seg_curve[s] = curve;
  g->seg_start[s + 1] = g->seg_start[s];
  return s;
}

/* Append edge e (run from point p to q, q's parameter qu) to segment s. */
static void seg_push(aq_ganalysis *g, int32_t s, int32_t e, int32_t p, double pu,
                     int32_t q, double qu) {
  int32_t k = g->seg_start[s + 1];
  if (k == g->seg_start[s]) {
    g->seg_pts[k + s] = p;
    g->seg_pu[k + s] = pu;
  }
  g->seg_edges[k] = e;
  g->seg_efwd[k] = (int8_t)(g->ea[e] == p);
  g->seg_pts[k + s + 1] = q;
  g->seg_pu[k + s + 1] = qu;
  g->eseg[e] = s;
  g->seg_start[s + 1] = k + 1;
}

/* Set loops of segment s; reverse it if its domain would be on the right. */
static void seg_close(aq_ganalysis *g, int32_t s) {
  int32_t k0 = g->seg_start[s], k1 = g->seg_start[s + 1];
  int32_t e = g->seg_edges[k0];
  int fwd = g->seg_efwd[k0];
  int32_t left = fwd ? g->eloop_l[e] : g->eloop_r[e];
  int32_t right = fwd ? g->eloop_r[e] : g->eloop_l[e];
  if (left < 0) { /* reverse edges and points */
    for (int32_t i = k0, j = k1 - 1; i < j; i++, j--) {
      int32_t te = g->seg_edges[i]; g->seg_edges[i] = g->seg_edges[j]; g->seg_edges[j] = te;
      int8_t tf = g->seg_efwd[i]; g->seg_efwd[i] = g->seg_efwd[j]; g->seg_efwd[j] = tf;
    }
    for (int32_t i = k0; i < k1; i++) g->seg_efwd[i] = (int8_t)!g->seg_efwd[i];
    for (int32_t i = k0 + s, j = k1 + s; i < j; i++, j--) {
      int32_t tp = g->seg_pts[i]; g->seg_pts[i] = g->seg_pts[j]; g->seg_pts[j] = tp;
      double tu = g->seg_pu[i]; g->seg_pu[i] = g->seg_pu[j]; g->seg_pu[j] = tu;
    }
    int32_t t = left; left = right; right = t;
  }
  g->seg_loop_l[s] = left;
  g->seg_loop_r[s] = right;
}

static int same_pair(const aq_ganalysis *g, int32_t e, int32_t f) {
  return (g->eloop_l[e] == g->eloop_l[f] && g->eloop_r[e] == g->eloop_r[f]) ||
         (g->eloop_l[e] == g->eloop_r[f] && g->eloop_r[e] == g->eloop_l[f]);
}

/* Loop sides sorted by edge; side_edge is the edge of each side. */
typedef struct gwork {
  int32_t np, ns;      /* points, loop sides                          */
  side_key *ks;        /* [ns] sides sorted by edge key               */
  int32_t *side_loop;  /* [ns] loop of each side                      */
  int32_t *side_edge;  /* [ns] group tag, then the unique edge        */
} gwork;

static void gwork_free(gwork *w) {
  free(w->ks); free(w->side_loop); free(w->side_edge);
}

static aq_status nomem(aq_ganalysis *g, aq_diag *d) {
  aq_ganalysis_free(g);
  return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory in geometry analysis");
}

static int alloc_edges(aq_ganalysis *g, gwork *w, const aq_model *m) {
  size_t ne_max = (size_t)w->ns + 1;
  w->ks = malloc(sizeof *w->ks * ne_max);
  w->side_loop = malloc(sizeof(int32_t) * ne_max);
  w->side_edge = malloc(sizeof(int32_t) * ne_max);
  g->ea = malloc(sizeof(int32_t) * ne_max);
  g->eb = malloc(sizeof(int32_t) * ne_max);
  g->eloop_l = malloc(sizeof(int32_t) * ne_max);
  g->eloop_r = malloc(sizeof(int32_t) * ne_max);
  g->ecurve = malloc(sizeof(int32_t) * ne_max);
  g->eseg = malloc(sizeof(int32_t) * ne_max);
  g->loop_edge = malloc(sizeof(int32_t) * ne_max);
  g->loop_fwd = malloc(ne_max);
  g->pdeg = calloc((size_t)w->np + 1, sizeof(int32_t));
  g->chars = malloc(sizeof(int32_t) * ((size_t)w->np + 1));
  g->loop_kind = malloc((size_t)m->nloops + 1);
  return w->ks && w->side_loop && w->side_edge && g->ea && g->eb && g->eloop_l && g->eloop_r &&
         g->ecurve && g->eseg && g->loop_edge && g->loop_fwd && g->pdeg && g->chars && g->loop_kind;
}

/* Sides sorted by edge; the sides of one edge get one group tag -2 - i. */
static aq_status group_sides(const aq_model *m, gwork *w, aq_diag *d) {
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], s1 = m->loop_start[l + 1];
    for (int32_t i = s0; i < s1; i++) {
      int32_t a = m->loop_pts[i], b = m->loop_pts[i + 1 < s1 ? i + 1 : s0];
      w->ks[i].key = ekey(a, b, w->np);
      w->ks[i].side = i;
      w->side_loop[i] = l;
      w->side_edge[i] = -1;
    }
  }
  qsort(w->ks, (size_t)w->ns, sizeof *w->ks, cmp_side);
  for (int32_t i = 0; i < w->ns;) { /* each group: first side makes the edge */
    int32_t j = i;
    while (j < w->ns && w->ks[j].key == w->ks[i].key) j++;
    if (j - i > 2)
      return aq_diag_set(d, AQ_ERR_INTERNAL, m->path, m->loop_line[w->side_loop[w->ks[i].side]],
                         "an edge is used by more than two loops");
    for (int32_t k = i; k < j; k++) w->side_edge[w->ks[k].side] = -2 - i; /* group tag */
    i = j;
  }
  return AQ_OK;
}

/* One edge per group, in loop order; its second side must run the other way. */
static aq_status make_edges(const aq_model *m, aq_ganalysis *g, gwork *w, int32_t *grp, aq_diag *d) {
  for (int32_t i = 0; i < w->ns; i++) grp[i] = -1;
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], s1 = m->loop_start[l + 1];
    for (int32_t i = s0; i < s1; i++) {
      int32_t a = m->loop_pts[i], b = m->loop_pts[i + 1 < s1 ? i + 1 : s0];
      int32_t gi = -2 - w->side_edge[i];
      if (grp[gi] < 0) {
        int32_t e = g->nedges++;
        grp[gi] = e;
        g->ea[e] = a; g->eb[e] = b;
        g->eloop_l[e] = l; g->eloop_r[e] = -1;
        g->ecurve[e] = -1; g->eseg[e] = -1;
      } else {
        int32_t e = grp[gi];
        if (g->eloop_r[e] >= 0 || g->ea[e] != b)
          return aq_diag_set(d, AQ_ERR_INTERNAL, m->path, m->loop_line[l],
                             "an interface edge is not used in opposite directions");
        g->eloop_r[e] = l;
      }
    }
  }
  for (int32_t i = 0; i < w->ns; i++) {
    w->side_edge[i] = grp[-2 - w->side_edge[i]];
    g->loop_edge[i] = w->side_edge[i];
    g->loop_fwd[i] = (int8_t)(g->ea[w->side_edge[i]] == m->loop_pts[i]);
  }
  return AQ_OK;
}

/* Points of degree >= 3. */
static void find_chars(aq_ganalysis *g, int32_t np) {
  for (int32_t e = 0; e < g->nedges; e++) { g->pdeg[g->ea[e]]++; g->pdeg[g->eb[e]]++; }
  for (int32_t p = 0; p < np; p++)
    if (g->pdeg[p] >= 3) g->chars[g->nchar++] = p;
}

static int alloc_segments(aq_ganalysis *g) {
  size_t nE = (size_t)g->nedges;
  g->seg_curve = malloc(sizeof(int32_t) * (nE + 1));
  g->seg_loop_l = malloc(sizeof(int32_t) * (nE + 1));
  g->seg_loop_r = malloc(sizeof(int32_t) * (nE + 1));
  g->seg_start = calloc(nE + 2, sizeof(int32_t));
  g->seg_edges = malloc(sizeof(int32_t) * (nE + 1));
  g->seg_efwd = malloc(nE + 1);
  g->seg_pts = malloc(sizeof(int32_t) * (2 * nE + 1));
  g->seg_pu = malloc(sizeof(double) * (2 * nE + 1));
  return g->seg_curve && g->seg_loop_l && g->seg_loop_r && g->seg_start && g->seg_edges &&
         g->seg_efwd && g->seg_pts && g->seg_pu;
}

/* A curve's segment ends before its edge k (at point cp[k]): no edge on
 * either side, a characteristic point, or another pair of loops. */
static int split_before(const aq_ganalysis *g, const int32_t *cedge, const int32_t *cp, int32_t mm, int32_t k) {
  int32_t prev = cedge[(k + mm - 1) % mm];
  return cedge[k] < 0 || prev < 0 || g->pdeg[cp[k]] >= 3 || !same_pair(g, cedge[k], prev);
}

/* Segments of curve c; cedge has room for its edges. */
static void curve_segments(const aq_model *m, const aq_bspline *sp, aq_ganalysis *g, const gwork *w,
                           int32_t *cedge, int32_t c) {
  const int32_t *cp = m->curve_pts + m->curve_start[c];
  int32_t mm = m->curve_start[c + 1] - m->curve_start[c] - 1; /* edges */
  if (mm < 1) return;
  int closed = cp[0] == cp[mm];
  double T = sp->umax - sp->umin;
  for (int32_t k = 0; k < mm; k++) {
    int32_t e = find_edge(w->ks, w->ns, w->side_edge, cp[k], cp[k + 1], w->np);
    if (e >= 0 && g->ecurve[e] < 0) g->ecurve[e] = c; else e = -1;
    cedge[k] = e;
  }
  int32_t k0 = 0; /* a closed curve starts at its first split */
  if (closed) {
    k0 = -1;
    for (int32_t k = 0; k < mm && k0 < 0; k++)
      if (split_before(g, cedge, cp, mm, k)) k0 = k;
    if (k0 < 0) k0 = 0;
  }
  int32_t s = -1;
  for (int32_t j = k0; j < k0 + mm; j++) {
    int32_t k = j % mm;
    int32_t e = cedge[k];
    if (e < 0) { if (s >= 0) seg_close(g, s); s = -1; continue; }
    int split = (j == k0) || (!closed && k == 0) || split_before(g, cedge, cp, mm, k);
    if (split && s >= 0) { seg_close(g, s); s = -1; }
    if (s < 0) s = seg_open(g, c);
    double pu, qu;
    if (closed) {
      pu = sp->t[k] + (double)(j / mm) * T;
      qu = sp->t[k + 1] + (double)(j / mm) * T;
    } else {
      pu = sp->t[k];
      qu = sp->t[k + 1];
    }
    seg_push(g, s, e, cp[k], pu, cp[k + 1], qu);
  }
  if (s >= 0) seg_close(g, s);
}

static void loop_kinds(const aq_model *m, aq_ganalysis *g, const gwork *w) {
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], s1 = m->loop_start[l + 1], nover = 0, nch = 0;
    for (int32_t i = s0; i < s1; i++) {
      if (g->eloop_r[w->side_edge[i]] >= 0) nover++;
      if (g->pdeg[m->loop_pts[i]] >= 3) nch++;
    }
    if (nover == s1 - s0) g->loop_kind[l] = (int8_t)(nch > 0 ? AQ_LOOP_SPECIAL : AQ_LOOP_COMMON2);
    else g->loop_kind[l] = (int8_t)(nover == 0 ? AQ_LOOP_COMMON1 : AQ_LOOP_COMMON3);
  }
}

/* Unique edges, characteristic points and loop kinds. */
static aq_status build_edges(const aq_model *m, aq_ganalysis *g, gwork *w, aq_diag *d) {
  if (!alloc_edges(g, w, m)) return nomem(g, d);
  aq_status s = group_sides(m, w, d);
  if (s) return s;
  int32_t *grp = malloc(sizeof(int32_t) * ((size_t)w->ns + 1));
  if (!grp) return nomem(g, d);
  s = make_edges(m, g, w, grp, d);
  free(grp);
  if (s) return s;
  find_chars(g, w->np);
  return AQ_OK;
}

/* Curve segments, then one segment per straight edge. */
static aq_status build_segments(const aq_model *m, aq_bspline *const *splines, aq_ganalysis *g,
                                const gwork *w, aq_diag *d) {
  int32_t maxc = 0;
  for (int32_t c = 0; c < m->ncurves; c++)
    if (m->curve_start[c + 1] - m->curve_start[c] > maxc) maxc = m->curve_start[c + 1] - m->curve_start[c];
  int32_t *cedge = malloc(sizeof(int32_t) * ((size_t)maxc + 1));
  if (!alloc_segments(g) || !cedge) {
    free(cedge);
    return nomem(g, d);
  }
  for (int32_t c = 0; c < m->ncurves; c++) curve_segments(m, splines[c], g, w, cedge, c);
  free(cedge);
  for (int32_t e = 0; e < g->nedges; e++) {
    if (g->ecurve[e] >= 0) continue;
    int32_t s = seg_open(g, -1);
    seg_push(g, s, e, g->ea[e], 0.0, g->eb[e], 1.0);
    seg_close(g, s);
  }
  return AQ_OK;
}

aq_status aq_ganalysis_build(const aq_model *m, aq_bspline *const *splines,
                             aq_ganalysis *g, aq_diag *d) {
  memset(g, 0, sizeof *g);
  gwork w;
  memset(&w, 0, sizeof w);
  w.np = m->npoints;
  w.ns = m->loop_start[m->nloops];
  aq_status s = build_edges(m, g, &w, d);
  if (!s) s = build_segments(m, splines, g, &w, d);
  if (!s) loop_kinds(m, g, &w);
  gwork_free(&w);
  if (s) aq_ganalysis_free(g);
  return s;
}
