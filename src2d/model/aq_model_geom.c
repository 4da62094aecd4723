/* aq_model_geom.c -- geometric validation of a model: coincident points,
 * crossing / touching / overlapping loop edges and T-junctions (uniform
 * hierarchy of edge boxes), loop orientation, holes inside their outer loop,
 * interface directions, domain areas, domain overlaps and wells (ray
 * casting through the same hierarchy).  Every sign decision uses the exact
 * orientation predicate; curved edges are checked as straight chords,
 * except for wells, which are placed against the arcs (aq_model_arcs.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_model_priv.h"
#include "aq_predicates.h"
#include "aq_select.h"

typedef struct geom {
  aq_model *m;
  const char *file;
  aq_diag *d;
  aq_edges e;
  /* bounding-volume hierarchy over the edges */
  double *ebb;           /* [4*e.n] edge boxes: xmin ymin xmax ymax */
  double *cen;           /* [2*e.n] box centres                    */
  int32_t *order;        /* [e.n] edges in leaf order              */
  struct bvh_node *nodes;
  int32_t nnodes;
  /* ray-query scratch */
  uint8_t *lpar;         /* [nloops] crossing parity          */
  int32_t *ltouch, nlt;  /* loops with a toggled parity       */
  uint8_t *ltouched;     /* [nloops]                          */
  uint8_t *dpar;         /* [ndomains] domain parity          */
  int32_t *dtouch, ndt;
  uint8_t *dtouched;
  int32_t on_edge;       /* edge the query point lies on, or -1 */
  double near_r;         /* > 0: pairs() looks for points this near an edge
                          * (aq_model_geom_near_) instead of contacts     */
} geom;

static const double *P(const aq_model *m, int32_t i) { return m->point_xy + 2 * i; }

/* Sign of the orientation of a, b, c: aq_orient2d's sign is exact (its
 * filter falls back to exact arithmetic), and much faster than the
 * always-exact variant. */
static int orient(const double *a, const double *b, const double *c) {
  double v = aq_orient2d(a, b, c);
  return (v > 0) - (v < 0);
}

int aq_loop_orientation(const aq_model *m, int32_t l) {
  int32_t s = m->loop_start[l], n = m->loop_start[l + 1] - s, best = 0;
  for (int32_t k = 1; k < n; k++) {
    const double *a = P(m, m->loop_pts[s + k]), *b = P(m, m->loop_pts[s + best]);
    if (a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])) best = k;
  }
  /* the lexicographically lowest vertex is convex: its turn gives the orientation */
  return orient(P(m, m->loop_pts[s + (best + n - 1) % n]),
                                P(m, m->loop_pts[s + best]),
                                P(m, m->loop_pts[s + (best + 1) % n]));
}

/* "outer loop" / "hole" description of a loop, for messages. */
static const char *loop_kind(const geom *g, int32_t l) {
  int32_t dm = g->e.loop_domain[l];
  return l == g->m->domain_loop_start[dm] ? "outer loop" : "hole loop";
}

static const char *loop_dom(const geom *g, int32_t l) {
  return g->m->domain_name[g->e.loop_domain[l]];
}

/* ---------------------------------------------------------------------- */
/* coincident points                                                        */

typedef struct pt_key {
  double x, y;
  int32_t i;
} pt_key;

static int by_xy(const void *a, const void *b) {
  const pt_key *p = a, *q = b;
  if (p->x != q->x) return p->x < q->x ? -1 : 1;
  if (p->y != q->y) return p->y < q->y ? -1 : 1;
  return (p->i > q->i) - (p->i < q->i);
}

static aq_status check_coincident(geom *g) {
  aq_model *m = g->m;
  int32_t n = 0;
  pt_key *k = malloc(((size_t)g->e.n * 2 + 1) * sizeof *k);
  uint8_t *used = calloc((size_t)m->npoints + 1, 1);
  if (!k || !used) {
    free(k);
    free(used);
    return AQ_ERR_NOMEM;
  }
  for (int32_t i = 0; i < g->e.n; i++)
    for (int t = 0; t < 2; t++) {
      int32_t p = t ? g->e.b[i] : g->e.a[i];
      if (used[p]) continue;
      used[p] = 1;
      k[n].x = P(m, p)[0];
      k[n].y = P(m, p)[1];
      k[n++].i = p;
    }
  qsort(k, (size_t)n, sizeof *k, by_xy);
  aq_status s = AQ_OK;
  for (int32_t i = 1; i < n; i++)
    if (k[i].x == k[i - 1].x && k[i].y == k[i - 1].y) {
      int32_t p = k[i - 1].i, q = k[i].i;
      s = aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->point_line[p > q ? p : q],
                      "points %d and %d of the loops have the same coordinates (%g, %g)",
                      (int)m->point_id[p], (int)m->point_id[q], k[i].x, k[i].y);
      break;
    }
  free(k);
  free(used);
  return s;
}

/* ---------------------------------------------------------------------- */
/* bounding-volume hierarchy: median splits of the edge boxes' centres; it
 * keeps pair search and ray queries near n log n even when a few edges
 * are long or most edges crowd into a small part of the model.           */

#define AQ_BVH_LEAF 4

typedef struct bvh_node {
  double bb[4];         /* box of every edge below                     */
  int32_t left, right;  /* children, -1 for a leaf                     */
  int32_t start, count; /* range of g->order                           */
} bvh_node;

static int32_t bvh_build(geom *g, int32_t start, int32_t count) {
  int32_t id = g->nnodes++;
  bvh_node *nd = &g->nodes[id];
  double c[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  nd->bb[0] = nd->bb[1] = INFINITY;
  nd->bb[2] = nd->bb[3] = -INFINITY;
  for (int32_t k = start; k < start + count; k++) {
    const double *b = g->ebb + 4 * g->order[k], *m = g->cen + 2 * g->order[k];
    nd->bb[0] = fmin(nd->bb[0], b[0]);
    nd->bb[1] = fmin(nd->bb[1], b[1]);
    nd->bb[2] = fmax(nd->bb[2], b[2]);
    nd->bb[3] = fmax(nd->bb[3], b[3]);
    c[0] = fmin(c[0], m[0]);
    c[1] = fmin(c[1], m[1]);
    c[2] = fmax(c[2], m[0]);
    c[3] = fmax(c[3], m[1]);
  }
  nd->start = start;
  nd->count = count;
  nd->left = nd->right = -1;
  if (count <= AQ_BVH_LEAF) return id;
  int axis = (c[2] - c[0]) >= (c[3] - c[1]) ? 0 : 1;
  int32_t half = count / 2;
  aq_select_kth(g->order, start, start + count - 1, start + half, g->cen, axis);
  int32_t l = bvh_build(g, start, half);
  int32_t r = bvh_build(g, start + half, count - half);
  g->nodes[id].left = l;
  g->nodes[id].right = r;
  return id;
}

static aq_status build_bvh(geom *g) {
  double r = g->near_r > 0.0 ? g->near_r : 0.0; /* (boxes grown by it) */
  size_t n = (size_t)g->e.n;
  g->ebb = malloc((4 * n + 4) * sizeof *g->ebb);
  g->cen = malloc((2 * n + 2) * sizeof *g->cen);
  g->order = malloc((n + 1) * sizeof *g->order);
  g->nodes = malloc((2 * n + 2) * sizeof *g->nodes);
  if (!g->ebb || !g->cen || !g->order || !g->nodes) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < g->e.n; i++) {
    const double *a = P(g->m, g->e.a[i]), *b = P(g->m, g->e.b[i]);
    double *bb = g->ebb + 4 * i;
    bb[0] = fmin(a[0], b[0]) - r;
    bb[1] = fmin(a[1], b[1]) - r;
    bb[2] = fmax(a[0], b[0]) + r;
    bb[3] = fmax(a[1], b[1]) + r;
    g->cen[2 * i] = 0.5 * (bb[0] + bb[2]);
    g->cen[2 * i + 1] = 0.5 * (bb[1] + bb[3]);
    g->order[i] = i;
  }
  g->nnodes = 0;
  if (g->e.n > 0) bvh_build(g, 0, g->e.n);
  return AQ_OK;
}

static int boxes_meet(const double *a, const double *b) {
  return !(a[0] > b[2] || b[0] > a[2] || a[1] > b[3] || b[1] > a[3]);
}

/* ---------------------------------------------------------------------- */
/* pairwise edge tests                                                      */

/* 1 if c (collinear with a-b) lies on the closed segment a-b. */
static int on_seg(const double *a, const double *b, const double *c) {
  return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
         c[1] <= fmax(a[1], b[1]);
}

static aq_status pair_error(geom *g, int32_t i, int32_t j, int32_t tpt, int32_t tedge) {
  const aq_model *m = g->m;
  const int32_t *id = m->point_id;
  int32_t li = g->e.use_loop[g->e.use_start[i]], lj = g->e.use_loop[g->e.use_start[j]];
  int line = m->loop_line[li] > m->loop_line[lj] ? m->loop_line[li] : m->loop_line[lj];
  if (tpt >= 0) { /* point tpt touches the interior of edge tedge */
    int32_t lo = g->e.use_loop[g->e.use_start[tedge]];
    int32_t lp = tedge == i ? lj : li;
    return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, line,
                       "point %d (of the %s of domain '%s', line %d) lies on edge %d-%d of the %s "
                       "of domain '%s' (line %d) without being one of its endpoints (T-junction)",
                       (int)id[tpt], loop_kind(g, lp), loop_dom(g, lp), (int)m->loop_line[lp],
                       (int)id[g->e.a[tedge]], (int)id[g->e.b[tedge]], loop_kind(g, lo),
                       loop_dom(g, lo), (int)m->loop_line[lo]);
  }
  if (li == lj)
    return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, line,
                       "the %s of domain '%s' crosses itself (edge %d-%d crosses edge %d-%d)",
                       loop_kind(g, li), loop_dom(g, li), (int)id[g->e.a[i]], (int)id[g->e.b[i]],
                       (int)id[g->e.a[j]], (int)id[g->e.b[j]]);
  if (m->loop_line[li] < m->loop_line[lj]) { /* name the later loop first */
    int32_t t = li;
    li = lj;
    lj = t;
    t = i;
    i = j;
    j = t;
  }
  return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, line,
                     "loop of domain '%s' crosses loop of domain '%s' (edge %d-%d crosses edge "
                     "%d-%d; the other loop is on line %d)",
                     loop_dom(g, li), loop_dom(g, lj), (int)id[g->e.a[i]], (int)id[g->e.b[i]],
                     (int)id[g->e.a[j]], (int)id[g->e.b[j]], (int)m->loop_line[lj]);
}

/* Test edges i and j (distinct undirected edges) for any forbidden contact. */
static aq_status test_pair(geom *g, int32_t i, int32_t j) {
  const aq_model *m = g->m;
  int32_t pi[2] = {g->e.a[i], g->e.b[i]}, pj[2] = {g->e.a[j], g->e.b[j]};
  for (int s = 0; s < 2; s++)
    for (int t = 0; t < 2; t++)
      if (pi[s] == pj[t]) { /* shared endpoint: only a collinear overlap is wrong */
        const double *c = P(m, pi[s]), *u = P(m, pi[1 - s]), *w = P(m, pj[1 - t]);
        if (orient(c, u, w) != 0) return AQ_OK;
        if (on_seg(c, u, w)) return pair_error(g, i, j, pj[1 - t], i);
        if (on_seg(c, w, u)) return pair_error(g, i, j, pi[1 - s], j);
        return AQ_OK;
      }
  const double *a = P(m, pi[0]), *b = P(m, pi[1]), *c = P(m, pj[0]), *d = P(m, pj[1]);
  int o1 = orient(a, b, c), o2 = orient(a, b, d);
  int o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return pair_error(g, i, j, -1, -1);
  if (o1 == 0 && on_seg(a, b, c)) return pair_error(g, i, j, pj[0], i);
  if (o2 == 0 && on_seg(a, b, d)) return pair_error(g, i, j, pj[1], i);
  if (o3 == 0 && on_seg(c, d, a)) return pair_error(g, i, j, pi[0], j);
  if (o4 == 0 && on_seg(c, d, b)) return pair_error(g, i, j, pi[1], j);
  return AQ_OK;
}

/* Squared distance from p to segment a-b. */
static double dist2_seg(const double *p, const double *a, const double *b) {
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  double t = l2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
  double ex = a[0] + t * dx - p[0], ey = a[1] + t * dy - p[1];
  return ex * ex + ey * ey;
}

/* 1 if edges i and j share no point and an end of one lies within
 * g->near_r of the other. */
static int near_pair(const geom *g, int32_t i, int32_t j) {
  int32_t pi[2] = {g->e.a[i], g->e.b[i]}, pj[2] = {g->e.a[j], g->e.b[j]};
  if (pi[0] == pj[0] || pi[0] == pj[1] || pi[1] == pj[0] || pi[1] == pj[1]) return 0;
  double r2 = g->near_r * g->near_r;
  for (int s = 0; s < 2; s++)
    if (dist2_seg(P(g->m, pi[s]), P(g->m, pj[0]), P(g->m, pj[1])) < r2 ||
        dist2_seg(P(g->m, pj[s]), P(g->m, pi[0]), P(g->m, pi[1])) < r2)
      return 1;
  return 0;
}

/* The test of a pair: a contact (test_pair), or with g->near_r a point
 * that near (AQ_ERR_GEOMETRY with no message: the search stops). */
static aq_status pair_test(geom *g, int32_t i, int32_t j) {
  if (g->near_r > 0.0) return near_pair(g, i, j) ? AQ_ERR_GEOMETRY : AQ_OK;
  return test_pair(g, i, j);
}

/* Test every pair of edges below nodes x and y (x == y: pairs within x). */
static aq_status pairs(geom *g, int32_t x, int32_t y) {
  const bvh_node *A = &g->nodes[x], *B = &g->nodes[y];
  if (!boxes_meet(A->bb, B->bb)) return AQ_OK;
  aq_status s;
  if (A->left < 0 && B->left < 0) {
    for (int32_t u = A->start; u < A->start + A->count; u++) {
      int32_t i = g->order[u];
      for (int32_t v = (x == y ? u + 1 : B->start); v < B->start + B->count; v++) {
        int32_t j = g->order[v];
        if (boxes_meet(g->ebb + 4 * i, g->ebb + 4 * j) && (s = pair_test(g, i, j))) return s;
      }
    }
    return AQ_OK;
  }
  if (x == y) {
    if ((s = pairs(g, A->left, A->left)) || (s = pairs(g, A->right, A->right))) return s;
    return pairs(g, A->left, A->right);
  }
  if (A->left < 0 || (B->left >= 0 && B->count > A->count)) {
    if ((s = pairs(g, x, B->left))) return s;
    return pairs(g, x, B->right);
  }
  if ((s = pairs(g, A->left, y))) return s;
  return pairs(g, A->right, y);
}

static aq_status check_crossings(geom *g) {
  return g->nnodes ? pairs(g, 0, 0) : AQ_OK;
}

/* ---------------------------------------------------------------------- */
/* ray casting: parity of every loop and domain around a point             */

static void toggle_loops(geom *g, int32_t ed);

/* Domain parities from the loop parities of the last query. */
static void domain_parity(geom *g) {
  for (int32_t k = 0; k < g->ndt; k++) g->dtouched[g->dtouch[k]] = 0, g->dpar[g->dtouch[k]] = 0;
  g->ndt = 0;
  for (int32_t k = 0; k < g->nlt; k++) {
    int32_t l = g->ltouch[k], dm = g->e.loop_domain[l];
    if (!g->lpar[l]) continue;
    if (!g->dtouched[dm]) g->dtouched[dm] = 1, g->dtouch[g->ndt++] = dm;
    g->dpar[dm] ^= 1;
  }
}

/* Cast a ray from p towards +x; afterwards lpar/dpar hold the crossing
 * parities of the touched loops/domains and on_edge the edge p lies on
 * (-1 if none).  Edge `skip` is ignored. */
static void query(geom *g, const double *p, int32_t skip) {
  const aq_model *m = g->m;
  for (int32_t k = 0; k < g->nlt; k++) g->ltouched[g->ltouch[k]] = 0, g->lpar[g->ltouch[k]] = 0;
  for (int32_t k = 0; k < g->ndt; k++) g->dtouched[g->dtouch[k]] = 0, g->dpar[g->dtouch[k]] = 0;
  g->nlt = g->ndt = 0;
  g->on_edge = -1;
  int32_t stack[256], top = 0;
  if (g->nnodes) stack[top++] = 0;
  while (top > 0) {
    const bvh_node *nd = &g->nodes[stack[--top]];
    if (nd->bb[1] > p[1] || nd->bb[3] < p[1] || nd->bb[2] < p[0]) continue;
    if (nd->left >= 0) {
      stack[top++] = nd->left; /* depth <= 2 log2(n) + 2: fits */
      stack[top++] = nd->right;
      continue;
    }
    for (int32_t u = nd->start; u < nd->start + nd->count; u++) {
      int32_t ed = g->order[u];
      if (ed == skip) continue;
      const double *a = P(m, g->e.a[ed]), *b = P(m, g->e.b[ed]);
      int o = orient(a, b, p);
      if (o == 0 && on_seg(a, b, p)) g->on_edge = ed;
      if ((a[1] > p[1]) == (b[1] > p[1])) continue;
      if ((b[1] > a[1]) ? o <= 0 : o >= 0) continue; /* p is not left of the edge */
      toggle_loops(g, ed);
    }
  }
  domain_parity(g);
}

/* Toggle the parity of every loop using edge ed. */
static void toggle_loops(geom *g, int32_t ed) {
  for (int32_t w = g->e.use_start[ed]; w < g->e.use_start[ed + 1]; w++) {
    int32_t l = g->e.use_loop[w];
    if (!g->ltouched[l]) g->ltouched[l] = 1, g->ltouch[g->nlt++] = l;
    g->lpar[l] ^= 1;
  }
}

static void edge_mid(const geom *g, int32_t ed, double out[2]) {
  const double *a = P(g->m, g->e.a[ed]), *b = P(g->m, g->e.b[ed]);
  out[0] = a[0] + 0.5 * (b[0] - a[0]);
  out[1] = a[1] + 0.5 * (b[1] - a[1]);
}

/* Every hole strictly inside its outer loop and outside its sibling holes. */
static aq_status check_holes(geom *g) {
  aq_model *m = g->m;
  for (int32_t dm = 0; dm < m->ndomains; dm++) {
    int32_t outer = m->domain_loop_start[dm];
    for (int32_t h = outer + 1; h < m->domain_loop_start[dm + 1]; h++) {
      int32_t p0 = m->loop_pts[m->loop_start[h]], p1 = m->loop_pts[m->loop_start[h] + 1];
      int32_t ed = aq_hmap_get(&g->e.map, aq_edge_key(p0, p1));
      double mid[2];
      edge_mid(g, ed, mid);
      query(g, mid, ed);
      if (!g->lpar[outer])
        return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->loop_line[h],
                           "hole of domain '%s' is not inside its outer loop (line %d)",
                           m->domain_name[dm], (int)m->loop_line[outer]);
      for (int32_t k = 0; k < g->nlt; k++) {
        int32_t l = g->ltouch[k];
        if (l != h && l != outer && g->lpar[l] && g->e.loop_domain[l] == dm)
          return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->loop_line[h],
                             "hole of domain '%s' lies inside another hole of the same domain "
                             "(line %d)",
                             m->domain_name[dm], (int)m->loop_line[l]);
      }
    }
  }
  return AQ_OK;
}

/* Reverse loops so that the domain is on the left; check the areas. */
static aq_status orient_loops(geom *g) {
  aq_model *m = g->m;
  for (int32_t dm = 0; dm < m->ndomains; dm++) {
    double area2 = 0;
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) {
      int want = l == m->domain_loop_start[dm] ? 1 : -1, o = aq_loop_orientation(m, l);
      int32_t s = m->loop_start[l], n = m->loop_start[l + 1] - s;
      if (o == 0)
        return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->loop_line[l],
                           "the %s of domain '%s' encloses no area (its points are collinear)",
                           loop_kind(g, l), m->domain_name[dm]);
      if (o != want) /* keep the first point, reverse the rest */
        for (int32_t i = 1, j = n - 1; i < j; i++, j--) {
          int32_t t = m->loop_pts[s + i];
          m->loop_pts[s + i] = m->loop_pts[s + j];
          m->loop_pts[s + j] = t;
        }
      for (int32_t k = 0; k < n; k++) {
        const double *a = P(m, m->loop_pts[s + k]), *b = P(m, m->loop_pts[s + (k + 1) % n]);
        area2 += (a[0] - b[0]) * (a[1] + b[1]);
      }
    }
    if (!(area2 > 0))
      return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->domain_line[dm],
                         "domain '%s' encloses no area (its holes cover its outer loop)",
                         m->domain_name[dm]);
  }
  return AQ_OK;
}

/* After reversing loops, recompute which way each loop runs along its edges
 * (edge indices, and hence the grid, stay as they are). */
static void refresh_directions(geom *g) {
  const aq_model *m = g->m;
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s = m->loop_start[l], n = m->loop_start[l + 1] - s;
    for (int32_t k = 0; k < n; k++) {
      int32_t p = m->loop_pts[s + k], q = m->loop_pts[s + (k + 1) % n];
      int32_t ed = aq_hmap_get(&g->e.map, aq_edge_key(p, q));
      for (int32_t u = g->e.use_start[ed]; u < g->e.use_start[ed + 1]; u++)
        if (g->e.use_loop[u] == l) g->e.use_fwd[u] = (int8_t)(p == g->e.a[ed]);
    }
  }
}

/* Interface edges run in opposite directions; no domain overlaps another. */
static aq_status check_overlaps(geom *g) {
  aq_model *m = g->m;
  const int32_t *id = m->point_id;
  for (int32_t ed = 0; ed < g->e.n; ed++) {
    int32_t u0 = g->e.use_start[ed], u1 = g->e.use_start[ed + 1];
    if (u1 - u0 == 2 && g->e.use_fwd[u0] == g->e.use_fwd[u0 + 1]) {
      int32_t l0 = g->e.use_loop[u0], l1 = g->e.use_loop[u0 + 1];
      return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file,
                         m->loop_line[l0] > m->loop_line[l1] ? m->loop_line[l0] : m->loop_line[l1],
                         "domains '%s' and '%s' overlap: both lie on the same side of their "
                         "shared edge %d-%d",
                         loop_dom(g, l0), loop_dom(g, l1), (int)id[g->e.a[ed]], (int)id[g->e.b[ed]]);
    }
  }
  if (m->ndomains < 2) return AQ_OK;
  for (int32_t ed = 0; ed < g->e.n; ed++) {
    double mid[2];
    edge_mid(g, ed, mid);
    query(g, mid, ed);
    int32_t u0 = g->e.use_start[ed], u1 = g->e.use_start[ed + 1];
    for (int32_t k = 0; k < g->ndt; k++) {
      int32_t other = g->dtouch[k], uses = 0;
      if (!g->dpar[other]) continue;
      for (int32_t u = u0; u < u1; u++) uses |= g->e.loop_domain[g->e.use_loop[u]] == other;
      if (uses) continue;
      int32_t l = g->e.use_loop[u0];
      return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->loop_line[l],
                         "domain '%s' overlaps domain '%s' (its edge %d-%d lies inside '%s'; "
                         "make it a hole of '%s' if it is meant to be enclosed)",
                         loop_dom(g, l), m->domain_name[other], (int)id[g->e.a[ed]],
                         (int)id[g->e.b[ed]], m->domain_name[other], m->domain_name[other]);
    }
  }
  return AQ_OK;
}

/* The last query's parities with every curved edge counted as its arc,
 * not its chord; on_edge becomes the edge whose arc or straight edge p
 * lies on (a point on a chord only is not on the loop). */
static void query_arcs(geom *g, const aq_arcs *a, const double *p) {
  if (g->on_edge >= 0 && a->edge_arc[g->on_edge] >= 0) g->on_edge = -1;
  for (int32_t ed = 0; ed < g->e.n && g->on_edge < 0; ed++) {
    int f = a->edge_arc[ed] >= 0 ? aq_arcs_flip_(a, g->m, &g->e, ed, p) : 0;
    if (f < 0) g->on_edge = ed;
    else if (f) toggle_loops(g, ed);
  }
  domain_parity(g);
}

/* Well w strictly inside exactly one domain (arcs: the model's curves, or
 * NULL without any); fills well_domain[w]. */
static aq_status check_well(geom *g, const aq_arcs *arcs, int32_t w) {
  aq_model *m = g->m;
  const double *p = P(m, m->well_pt[w]);
  int pid = (int)m->point_id[m->well_pt[w]];
  query(g, p, -1);
  if (arcs) query_arcs(g, arcs, p);
  if (g->on_edge >= 0) {
    int32_t l = g->e.use_loop[g->e.use_start[g->on_edge]];
    return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->well_line[w],
                       "well point %d lies on a loop (on edge %d-%d of the %s of domain '%s'); "
                       "a well must be strictly inside a domain",
                       pid, (int)m->point_id[g->e.a[g->on_edge]],
                       (int)m->point_id[g->e.b[g->on_edge]], loop_kind(g, l), loop_dom(g, l));
  }
  int32_t found = -1, count = 0;
  for (int32_t k = 0; k < g->ndt; k++)
    if (g->dpar[g->dtouch[k]]) found = g->dtouch[k], count++;
  if (count != 1)
    return aq_diag_set(g->d, AQ_ERR_GEOMETRY, g->file, m->well_line[w],
                       count ? "well point %d lies inside more than one domain"
                             : "well point %d lies outside every domain",
                       pid);
  m->well_domain[w] = found;
  return AQ_OK;
}

static aq_status check_wells(geom *g) {
  aq_model *m = g->m;
  aq_arcs arcs;
  memset(&arcs, 0, sizeof arcs);
  int curved = m->nwells > 0 && m->ncurves > 0;
  aq_status st = curved ? aq_arcs_build_(m, &g->e, &arcs) : AQ_OK;
  for (int32_t w = 0; w < m->nwells && !st; w++) st = check_well(g, curved ? &arcs : NULL, w);
  aq_arcs_free_(&arcs);
  return st;
}

static void geom_free(geom *g) {
  aq_edges_free(&g->e);
  free(g->ebb);
  free(g->cen);
  free(g->order);
  free(g->nodes);
  free(g->lpar);
  free(g->ltouch);
  free(g->ltouched);
  free(g->dpar);
  free(g->dtouch);
  free(g->dtouched);
}

aq_status aq_model_geom_check_(aq_model *m, const char *file, aq_diag *d) {
  geom g;
  memset(&g, 0, sizeof g);
  g.m = m;
  g.file = file;
  g.d = d;
  aq_status s = aq_edges_build(m, &g.e);
  if (s) return s;
  size_t nl = (size_t)m->nloops + 1, nd = (size_t)m->ndomains + 1;
  g.lpar = calloc(nl, 1);
  g.ltouched = calloc(nl, 1);
  g.ltouch = malloc(nl * sizeof *g.ltouch);
  g.dpar = calloc(nd, 1);
  g.dtouched = calloc(nd, 1);
  g.dtouch = malloc(nd * sizeof *g.dtouch);
  if (!g.lpar || !g.ltouched || !g.ltouch || !g.dpar || !g.dtouched || !g.dtouch)
    s = AQ_ERR_NOMEM;
  if (!s) s = check_coincident(&g);
  if (!s) s = build_bvh(&g);
  if (!s) s = check_crossings(&g);
  if (!s) s = check_holes(&g);
  if (!s) s = orient_loops(&g);
  if (!s) refresh_directions(&g);
  if (!s) s = check_overlaps(&g);
  if (!s) s = check_wells(&g);
  geom_free(&g);
  return s;
}

int aq_model_geom_near_(aq_model *m, double r) {
  geom g;
  memset(&g, 0, sizeof g);
  g.m = m;
  g.near_r = r;
  aq_status s = aq_edges_build(m, &g.e);
  if (!s) s = build_bvh(&g);
  if (!s) s = check_crossings(&g);
  geom_free(&g);
  return s == AQ_OK ? 0 : s == AQ_ERR_GEOMETRY ? 1 : -1;
}
