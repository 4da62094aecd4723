/* aq_model_geom.c -- geometric validation of a model: coincident points,
 * crossing / touching / overlapping loop edges and T-junctions (uniform
 * grid over the edges), loop orientation, holes inside their outer loop,
 * interface directions, domain areas, domain overlaps and wells (ray
 * casting through the same grid).  Every sign decision uses the exact
 * orientation predicate; curved edges are checked as straight chords.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_model_priv.h"
#include "aq_predicates.h"

typedef struct geom {
  aq_model *m;
  const char *file;
  aq_diag *d;
  aq_edges e;
  /* uniform grid of edge bounding boxes */
  double x0, y0, inv;
  int32_t nx, ny;
  int32_t *cell_start; /* [nx*ny+1] */
  int32_t *cell_edge;
  /* ray-query scratch */
  int32_t *estamp, qid;  /* [e.n] last query that saw the edge */
  uint8_t *lpar;         /* [nloops] crossing parity          */
  int32_t *ltouch, nlt;  /* loops with a toggled parity       */
  uint8_t *ltouched;     /* [nloops]                          */
  uint8_t *dpar;         /* [ndomains] domain parity          */
  int32_t *dtouch, ndt;
  uint8_t *dtouched;
  int32_t on_edge;       /* edge the query point lies on, or -1 */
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
/* grid                                                                     */

static int32_t cx(const geom *g, double x) {
  double t = (x - g->x0) * g->inv;
  if (!(t > 0)) return 0;
  if (t >= g->nx - 1) return g->nx - 1;
  return (int32_t)t;
}
static int32_t cy(const geom *g, double y) {
  double t = (y - g->y0) * g->inv;
  if (!(t > 0)) return 0;
  if (t >= g->ny - 1) return g->ny - 1;
  return (int32_t)t;
}

static void ebox(const geom *g, int32_t i, double bb[4]) {
  const double *a = P(g->m, g->e.a[i]), *b = P(g->m, g->e.b[i]);
  bb[0] = fmin(a[0], b[0]);
  bb[1] = fmin(a[1], b[1]);
  bb[2] = fmax(a[0], b[0]);
  bb[3] = fmax(a[1], b[1]);
}

static aq_status build_grid(geom *g) {
  const aq_model *m = g->m;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int32_t i = 0; i < g->e.n; i++) {
    double bb[4];
    ebox(g, i, bb);
    lo[0] = fmin(lo[0], bb[0]);
    lo[1] = fmin(lo[1], bb[1]);
    hi[0] = fmax(hi[0], bb[2]);
    hi[1] = fmax(hi[1], bb[3]);
  }
  (void)m;
  double w = hi[0] - lo[0], h = hi[1] - lo[1], side = fmax(w, h);
  double target = g->e.n > 0 ? (double)g->e.n : 1.0;
  double cell = (w > 0 && h > 0) ? sqrt(w * h / target) : side / target;
  if (!(cell > 0)) cell = 1;
  g->x0 = lo[0];
  g->y0 = lo[1];
  g->inv = 1.0 / cell;
  g->nx = (int32_t)fmin(w / cell + 1, 4096);
  g->ny = (int32_t)fmin(h / cell + 1, 4096);
  if (g->nx < 1) g->nx = 1;
  if (g->ny < 1) g->ny = 1;
  size_t nc = (size_t)g->nx * (size_t)g->ny;
  g->cell_start = calloc(nc + 1, sizeof *g->cell_start);
  if (!g->cell_start) return AQ_ERR_NOMEM;
  size_t total = 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int32_t i = 0; i < g->e.n; i++) {
      double bb[4];
      ebox(g, i, bb);
      int32_t i0 = cx(g, bb[0]), i1 = cx(g, bb[2]), j0 = cy(g, bb[1]), j1 = cy(g, bb[3]);
      for (int32_t j = j0; j <= j1; j++)
        for (int32_t k = i0; k <= i1; k++) {
          size_t c = (size_t)j * (size_t)g->nx + (size_t)k;
          if (pass == 0) g->cell_start[c + 1]++;
          else g->cell_edge[g->cell_start[c]++] = i;
        }
    }
    if (pass == 0) {
      for (size_t c = 0; c < nc; c++) g->cell_start[c + 1] += g->cell_start[c];
      total = (size_t)g->cell_start[nc];
      if (total > (size_t)INT32_MAX) return AQ_ERR_NOMEM;
      g->cell_edge = malloc((total + 1) * sizeof *g->cell_edge);
      if (!g->cell_edge) return AQ_ERR_NOMEM;
    }
  }
  for (size_t c = nc; c > 0; c--) g->cell_start[c] = g->cell_start[c - 1];
  g->cell_start[0] = 0;
  return AQ_OK;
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

static aq_status check_crossings(geom *g) {
  size_t nc = (size_t)g->nx * (size_t)g->ny;
  for (size_t c = 0; c < nc; c++) {
    int32_t s = g->cell_start[c], t = g->cell_start[c + 1];
    for (int32_t u = s; u < t; u++) {
      double bu[4];
      ebox(g, g->cell_edge[u], bu);
      for (int32_t v = u + 1; v < t; v++) {
        double bv[4];
        ebox(g, g->cell_edge[v], bv);
        if (bu[0] > bv[2] || bv[0] > bu[2] || bu[1] > bv[3] || bv[1] > bu[3]) continue;
        /* test each pair once: in the cell holding the low corner of the box overlap */
        size_t home = (size_t)cy(g, fmax(bu[1], bv[1])) * (size_t)g->nx +
                      (size_t)cx(g, fmax(bu[0], bv[0]));
        if (home != c) continue;
        aq_status st = test_pair(g, g->cell_edge[u], g->cell_edge[v]);
        if (st) return st;
      }
    }
  }
  return AQ_OK;
}

/* ---------------------------------------------------------------------- */
/* ray casting: parity of every loop and domain around a point             */

/* Cast a ray from p towards +x; afterwards lpar/dpar hold the crossing
 * parities of the touched loops/domains and on_edge the edge p lies on
 * (-1 if none).  Edge `skip` is ignored. */
static void query(geom *g, const double *p, int32_t skip) {
  const aq_model *m = g->m;
  for (int32_t k = 0; k < g->nlt; k++) g->ltouched[g->ltouch[k]] = 0, g->lpar[g->ltouch[k]] = 0;
  for (int32_t k = 0; k < g->ndt; k++) g->dtouched[g->dtouch[k]] = 0, g->dpar[g->dtouch[k]] = 0;
  g->nlt = g->ndt = 0;
  g->on_edge = -1;
  g->qid++;
  int32_t j = cy(g, p[1]);
  for (int32_t i = cx(g, p[0]); i < g->nx; i++) {
    size_t c = (size_t)j * (size_t)g->nx + (size_t)i;
    for (int32_t u = g->cell_start[c]; u < g->cell_start[c + 1]; u++) {
      int32_t ed = g->cell_edge[u];
      if (g->estamp[ed] == g->qid || ed == skip) continue;
      g->estamp[ed] = g->qid;
      const double *a = P(m, g->e.a[ed]), *b = P(m, g->e.b[ed]);
      int o = orient(a, b, p);
      if (o == 0 && on_seg(a, b, p)) g->on_edge = ed;
      if ((a[1] > p[1]) == (b[1] > p[1])) continue;
      if ((b[1] > a[1]) ? o <= 0 : o >= 0) continue; /* p is not left of the edge */
      for (int32_t w = g->e.use_start[ed]; w < g->e.use_start[ed + 1]; w++) {
        int32_t l = g->e.use_loop[w];
        if (!g->ltouched[l]) g->ltouched[l] = 1, g->ltouch[g->nlt++] = l;
        g->lpar[l] ^= 1;
      }
    }
  }
  for (int32_t k = 0; k < g->nlt; k++) {
    int32_t l = g->ltouch[k], dm = g->e.loop_domain[l];
    if (!g->lpar[l]) continue;
    if (!g->dtouched[dm]) g->dtouched[dm] = 1, g->dtouch[g->ndt++] = dm;
    g->dpar[dm] ^= 1;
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

static aq_status check_wells(geom *g) {
  aq_model *m = g->m;
  for (int32_t w = 0; w < m->nwells; w++) {
    const double *p = P(m, m->well_pt[w]);
    int pid = (int)m->point_id[m->well_pt[w]];
    query(g, p, -1);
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
  }
  return AQ_OK;
}

static void geom_free(geom *g) {
  aq_edges_free(&g->e);
  free(g->cell_start);
  free(g->cell_edge);
  free(g->estamp);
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
  g.estamp = calloc((size_t)g.e.n + 1, sizeof *g.estamp);
  g.lpar = calloc(nl, 1);
  g.ltouched = calloc(nl, 1);
  g.ltouch = malloc(nl * sizeof *g.ltouch);
  g.dpar = calloc(nd, 1);
  g.dtouched = calloc(nd, 1);
  g.dtouch = malloc(nd * sizeof *g.dtouch);
  if (!g.estamp || !g.lpar || !g.ltouched || !g.ltouch || !g.dpar || !g.dtouched || !g.dtouch)
    s = AQ_ERR_NOMEM;
  if (!s) s = check_coincident(&g);
  if (!s) s = build_grid(&g);
  if (!s) s = check_crossings(&g);
  if (!s) s = check_holes(&g);
  if (!s) s = orient_loops(&g);
  if (!s) refresh_directions(&g);
  if (!s) s = check_overlaps(&g);
  if (!s) s = check_wells(&g);
  geom_free(&g);
  return s;
}
