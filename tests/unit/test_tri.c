/* test_tri.c -- constrained Delaunay triangle meshes of hand-built
 * boundaries: validity (orientation, conformity, boundary edges, domains),
 * constrained Delaunay property, the parity identity T = 2I + B - 2 + 2H,
 * and the spacing and angle targets.  Prints the worst figures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_fixture.h"
#include "aq_model.h"
#include "aq_randmodel.h"
#include "aq_predicates.h"
#include "aq_test.h"
#include "aq_tri.h"

#define PI 3.14159265358979323846

typedef struct edge_rec {
  int32_t lo, hi; /* node indices, lo < hi   */
  int32_t e, k;   /* element, local edge     */
} edge_rec;

static int cmp_edge(const void *pa, const void *pb) {
  const edge_rec *a = pa, *b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return (a->e > b->e) - (a->e < b->e);
}

typedef struct quality {
  double mean_ratio, min_ratio, max_ratio; /* interior edge length / spacing */
  double min_angle;                        /* degrees, outside sharp corners */
  int64_t n_interior_edges;
  int bad_angles; /* triangles below 20 degrees outside sharp corners */
} quality;

/* Find boundary edge (a, b) in the sorted list of boundary edge keys;
 * returns its index or -1. */
static int32_t find_bedge(const edge_rec *be, int32_t nbe, int32_t a, int32_t b) {
  int32_t lo = a < b ? a : b, hi = a < b ? b : a;
  int32_t l = 0, r = nbe - 1;
  while (l <= r) {
    int32_t m = (l + r) / 2;
    if (be[m].lo == lo && be[m].hi == hi) return be[m].e;
    if (be[m].lo < lo || (be[m].lo == lo && be[m].hi < hi)) l = m + 1;
    else r = m - 1;
  }
  return -1;
}

static double angle_at(const double *p, const double *a, const double *b) {
  double ux = a[0] - p[0], uy = a[1] - p[1], vx = b[0] - p[0], vy = b[1] - p[1];
  return atan2(fabs(ux * vy - uy * vx), ux * vx + uy * vy) * 180.0 / PI;
}

/* Check the mesh of `b` (every assertion here can fail) and measure it. */
static void check_mesh(const char *name, const aq_boundary *b, const aq_mesh2d *m, quality *q) {
  int fails0 = aq_test_failures;
  memset(q, 0, sizeof *q);
  q->min_ratio = 1e30;
  q->min_angle = 180;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status cst = aq_mesh2d_check(m, b, AQ_CHECK_DELAUNAY | AQ_CHECK_PARITY, &d);
  AQ_CHECK_MSG(cst == AQ_OK, "%s: aq_mesh2d_check: %s", name, d.msg);
  AQ_CHECK(m->nbnodes == b->nnodes);
  AQ_CHECK(m->nnodes >= b->nnodes + b->nwells);
  for (int32_t i = 0; i < b->nnodes; i++)
    AQ_CHECK(m->xy[2 * i] == b->xy[2 * i] && m->xy[2 * i + 1] == b->xy[2 * i + 1]);
  for (int32_t w = 0; w < b->nwells; w++) {
    int32_t i = b->nnodes + w;
    AQ_CHECK(m->xy[2 * i] == b->well_xy[2 * w] && m->xy[2 * i + 1] == b->well_xy[2 * w + 1]);
    AQ_CHECK(m->node_kind[i] == AQ_NODE_FIXED);
  }
  /* orientation */
  int32_t bad_orient = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    AQ_CHECK(c[3] == -1);
    if (aq_orient2d_exact_sign(m->xy + 2 * c[0], m->xy + 2 * c[1], m->xy + 2 * c[2]) <= 0)
      bad_orient++;
  }
  AQ_CHECK_MSG(bad_orient == 0, "%s: %d triangles not CCW", name, (int)bad_orient);

  /* boundary edge keys */
  edge_rec *be = malloc(sizeof(edge_rec) * (size_t)b->nedges);
  for (int32_t k = 0; k < b->nedges; k++) {
    int32_t u = b->edge[2 * k], v = b->edge[2 * k + 1];
    be[k].lo = u < v ? u : v;
    be[k].hi = u < v ? v : u;
    be[k].e = k;
    be[k].k = 0;
  }
  qsort(be, (size_t)b->nedges, sizeof *be, cmp_edge);
  /* sharp corners: boundary nodes with an angle below 40 degrees in a
   * loop.  Near such a corner the wedge between its two sides is narrower
   * than two spacings up to a distance h / tan(angle / 2); triangles with
   * a node in that zone are exempt from the angle target (no boundary
   * node may be added there). */
  char *sharp = calloc((size_t)m->nnodes, 1);
  for (int32_t l = 0; l < b->nloops; l++) {
    int32_t s = b->loop_start[l], n = b->loop_start[l + 1] - s;
    for (int32_t i = 0; i < n; i++) {
      int32_t p = b->loop_nodes[s + i], a = b->loop_nodes[s + (i + 1) % n];
      int32_t z = b->loop_nodes[s + (i + n - 1) % n];
      double ang = angle_at(b->xy + 2 * p, b->xy + 2 * a, b->xy + 2 * z);
      double o = aq_orient2d(b->xy + 2 * z, b->xy + 2 * p, b->xy + 2 * a);
      if (o < 0) ang = 360 - ang; /* reflex */
      if (ang >= 40) continue;
      double r = b->spacing[p] / tan(ang * PI / 360.0);
      for (int32_t v = 0; v < m->nnodes; v++)
        if (hypot(m->xy[2 * v] - b->xy[2 * p], m->xy[2 * v + 1] - b->xy[2 * p + 1]) < r)
          sharp[v] = 1;
    }
  }
  /* all element edges */
  int64_t ne = 3 * (int64_t)m->nelems;
  edge_rec *er = malloc(sizeof(edge_rec) * (size_t)ne);
  for (int32_t e = 0; e < m->nelems; e++)
    for (int k = 0; k < 3; k++) {
      int32_t u = m->conn[4 * e + k], v = m->conn[4 * e + (k + 1) % 3];
      edge_rec *r = er + 3 * e + k;
      r->lo = u < v ? u : v;
      r->hi = u < v ? v : u;
      r->e = e;
      r->k = k;
    }
  qsort(er, (size_t)ne, sizeof *er, cmp_edge);
  int32_t once = 0, bad_conform = 0, bad_bnd = 0, bad_dom = 0, not_delaunay = 0;
  double sum = 0;
  for (int64_t i = 0; i < ne;) {
    int64_t j = i + 1;
    while (j < ne && er[j].lo == er[i].lo && er[j].hi == er[i].hi) j++;
    int32_t bk = find_bedge(be, b->nedges, er[i].lo, er[i].hi);
    const edge_rec *r = er + i;
    int32_t u = m->conn[4 * r->e + r->k], v = m->conn[4 * r->e + (r->k + 1) % 3];
    if (j - i > 2) bad_conform++;
    if (j - i == 1) {
      once++;
      /* must be an outer boundary edge, traversed as in bnd */
      if (bk < 0 || b->edge_right[bk] >= 0) bad_bnd++;
      else if (!(b->edge[2 * bk] == u && b->edge[2 * bk + 1] == v) ||
               m->elem_domain[r->e] != b->edge_left[bk])
        bad_dom++;
    }
    if (j - i == 2) {
      const edge_rec *s = er + i + 1;
      int32_t u2 = m->conn[4 * s->e + s->k];
      if (u2 != v) bad_conform++; /* same direction twice */
      if (bk >= 0) {
        if (b->edge_right[bk] < 0) bad_bnd++;
        int32_t left = (b->edge[2 * bk] == u) ? r->e : s->e;
        int32_t right = left == r->e ? s->e : r->e;
        if (m->elem_domain[left] != b->edge_left[bk] || m->elem_domain[right] != b->edge_right[bk])
          bad_dom++;
      } else {
        if (m->elem_domain[r->e] != m->elem_domain[s->e]) bad_dom++;
        /* constrained Delaunay: opposite vertex of s not inside circle of r */
        const int32_t *c = m->conn + 4 * r->e;
        int32_t opp = m->conn[4 * s->e + (s->k + 2) % 3];
        if (aq_incircle_exact_sign(m->xy + 2 * c[0], m->xy + 2 * c[1], m->xy + 2 * c[2],
                                   m->xy + 2 * opp) > 0)
          not_delaunay++;
        /* spacing ratio */
        double len = hypot(m->xy[2 * u] - m->xy[2 * v], m->xy[2 * u + 1] - m->xy[2 * v + 1]);
        double hm = 0.5 * (m->spacing[u] + m->spacing[v]);
        double ratio = len / hm;
        sum += ratio;
        q->n_interior_edges++;
        if (ratio < q->min_ratio) q->min_ratio = ratio;
        if (ratio > q->max_ratio) q->max_ratio = ratio;
      }
    }
    i = j;
  }
  int32_t nouter = 0;
  for (int32_t k = 0; k < b->nedges; k++) nouter += b->edge_right[k] < 0;
  AQ_CHECK_MSG(bad_conform == 0, "%s: %d non-conforming edges", name, (int)bad_conform);
  AQ_CHECK_MSG(bad_bnd == 0, "%s: %d free edges that are not outer boundary edges", name,
               (int)bad_bnd);
  AQ_CHECK_MSG(once == nouter, "%s: %d free edges, %d outer boundary edges", name, (int)once,
               (int)nouter);
  AQ_CHECK_MSG(bad_dom == 0, "%s: %d edges with wrong domains", name, (int)bad_dom);
  AQ_CHECK_MSG(not_delaunay == 0, "%s: %d edges not locally Delaunay", name, (int)not_delaunay);
  q->mean_ratio = q->n_interior_edges ? sum / (double)q->n_interior_edges : 1.0;
  if (!q->n_interior_edges) q->min_ratio = q->max_ratio = 1.0;

  /* parity identity per domain */
  int32_t *ontri = calloc((size_t)m->nnodes, sizeof(int32_t));
  for (int32_t dm = 0; dm < b->ndomains; dm++) {
    int32_t T = 0, I = 0, B = 0;
    for (int32_t e = 0; e < m->nelems; e++) {
      if (m->elem_domain[e] != dm) continue;
      T++;
      for (int k = 0; k < 3; k++) ontri[m->conn[4 * e + k]] = dm + 1;
    }
    for (int32_t k = 0; k < b->nedges; k++) B += (b->edge_left[k] == dm) + (b->edge_right[k] == dm);
    for (int32_t i = m->nbnodes; i < m->nnodes; i++) I += ontri[i] == dm + 1;
    int32_t H = b->domain_loop_start[dm + 1] - b->domain_loop_start[dm] - 1;
    AQ_CHECK_MSG(T == 2 * I + B - 2 + 2 * H, "%s: domain %d: T=%d I=%d B=%d H=%d", name, (int)dm,
                 (int)T, (int)I, (int)B, (int)H);
    AQ_CHECK_MSG(T % 2 == B % 2, "%s: domain %d: T=%d B=%d parity", name, (int)dm, (int)T,
                 (int)B);
  }
  /* angles */
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    if (sharp[c[0]] || sharp[c[1]] || sharp[c[2]]) continue;
    double amin = 180;
    for (int k = 0; k < 3; k++) {
      double a = angle_at(m->xy + 2 * c[k], m->xy + 2 * c[(k + 1) % 3], m->xy + 2 * c[(k + 2) % 3]);
      if (a < amin) amin = a;
    }
    if (amin < q->min_angle) q->min_angle = amin;
    if (amin < 20) q->bad_angles++;
  }
  free(ontri);
  free(er);
  free(be);
  free(sharp);
  printf("%-26s T=%8d N=%7d ratio mean %.3f [%.3f, %.3f]  min angle %5.2f  (<20: %d)%s\n", name,
         (int)m->nelems, (int)m->nnodes, q->mean_ratio, q->min_ratio, q->max_ratio, q->min_angle,
         q->bad_angles, aq_test_failures > fails0 ? "  FAILED" : "");
}

static quality worst = {0, 1e30, 0, 180, 0, 0};
static double worst_mean_lo = 10, worst_mean_hi = 0;

/* Mesh b, check the mesh and (if asked) the quality targets, and record
 * the worst figures.  b stays the caller's. */
static int square_mode; /* 1: the quad pipeline's square points */
static quality worst_sq = {0, 1e30, 0, 180, 0, 0};
static long sq_bad; /* triangles below 20 degrees in square mode */

static void mesh_and_check(const char *name, const aq_boundary *b, int quality_targets) {
  aq_mesh2d *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = square_mode;
  aq_status st = aq_tri_mesh(b, &to, &m, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: aq_tri_mesh: %s: %s", name, aq_strerror(st), d.msg);
  if (st == AQ_OK) {
    quality q;
    check_mesh(name, b, m, &q);
    if (quality_targets && square_mode) {
      /* right-angled pairs: no sliver, sizes still follow the spacing */
      AQ_CHECK_MSG(q.mean_ratio >= 0.8 && q.mean_ratio <= 1.3, "%s (square points): mean ratio %.3f",
                   name, q.mean_ratio);
      /* a few sharp triangles where two fronts meet are the quad
       * stage's to pair; none nearly flat */
      AQ_CHECK_MSG(q.min_angle >= 5.0, "%s (square points): min angle %.2f", name, q.min_angle);
      sq_bad += q.bad_angles;
      if (q.min_angle < worst_sq.min_angle) worst_sq.min_angle = q.min_angle;
      if (q.mean_ratio > worst_sq.max_ratio) worst_sq.max_ratio = q.mean_ratio;
    } else if (quality_targets) {
      AQ_CHECK_MSG(q.mean_ratio >= 0.8 && q.mean_ratio <= 1.25, "%s: mean ratio %.3f", name,
                   q.mean_ratio);
      AQ_CHECK_MSG(q.bad_angles == 0, "%s: %d triangles below 20 degrees", name, q.bad_angles);
      if (q.mean_ratio < worst_mean_lo) worst_mean_lo = q.mean_ratio;
      if (q.mean_ratio > worst_mean_hi) worst_mean_hi = q.mean_ratio;
      if (q.min_angle < worst.min_angle) worst.min_angle = q.min_angle;
      if (q.min_ratio < worst.min_ratio) worst.min_ratio = q.min_ratio;
      if (q.max_ratio > worst.max_ratio) worst.max_ratio = q.max_ratio;
    }
  }
  aq_mesh2d_destroy(m);
}

/* Mesh a fixture, check it, free it. */
static void run_case(const char *name, aq_boundary *b, int quality_targets) {
  AQ_CHECK_MSG(b != NULL, "%s: fixture", name);
  if (!b) return;
  mesh_and_check(name, b, quality_targets);
  aq_fixture_free(b);
}

/* Model -> boundary -> checked triangle mesh with the quality targets;
 * frees the model. */
static void check_model(const char *name, aq_model *m) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_boundary *b = NULL;
  aq_status st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: boundary: %s", name, d.msg);
  if (st == AQ_OK) mesh_and_check(name, b, 1);
  aq_boundary_destroy(b);
  aq_model_destroy(m);
}

static double graded(double x, double y, void *ctx) {
  (void)y;
  (void)ctx;
  /* 100:1 from x = 0 (0.01) to x = 10 (1.0), geometric */
  double t = x / 10.0;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  return 0.01 * pow(100.0, t);
}

/* Square with nodes a few ulps off its straight sides. */
static aq_boundary *ulp_square(void) {
  aq_boundary *b = aq_fixture_square(0, 0, 1, 0.05);
  if (!b) return NULL;
  for (int32_t i = 0; i < b->nnodes; i++) {
    if (b->kind[i] != AQ_NODE_LINE) continue;
    double *p = b->xy + 2 * i;
    int k = (i % 3) - 1; /* -1, 0, +1 ulps */
    if (p[1] == 0 || p[1] == 1) p[1] = nextafter(p[1], k > 0 ? 2.0 : -1.0) * (k != 0) + p[1] * (k == 0);
    else p[0] = nextafter(p[0], k > 0 ? 2.0 : -1.0) * (k != 0) + p[0] * (k == 0);
  }
  return b;
}

/* Random model text -> model -> boundary -> triangle mesh, checked. */
static void run_model_text(const char *name, char *text) {
  AQ_CHECK_MSG(text != NULL, "%s: generator", name);
  if (!text) return;
  aq_model *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_randmodel_parse(text, &m, &d);
  free(text);
  if (st != AQ_OK) return; /* the generator may produce a text the parser refuses */
  check_model(name, m);
}

/* The property test of the triangulation: 200 random polar models (the
 * random-model family of the boundary tests) must all mesh, pass the
 * checker with DELAUNAY | PARITY, and meet the spacing and angle targets. */
enum { N_RANDOM_POLAR = 200 };

static void random_models(void) {
  char name[64];
  int meshed = 0;
  for (uint64_t seed = 1; seed <= N_RANDOM_POLAR; seed++) {
    snprintf(name, sizeof name, "polar seed %llu", (unsigned long long)seed);
    aq_model *m = NULL;
    aq_diag d;
    aq_diag_clear(&d);
    aq_status gs = aq_randmodel_polar_model(seed, &m, NULL, NULL, &d);
    AQ_CHECK_MSG(gs == AQ_OK, "%s: generator: %s", name, d.msg);
    if (gs != AQ_OK) continue;
    meshed++;
    check_model(name, m);
  }
  printf("random polar models meshed and checked: %d of %d\n", meshed, N_RANDOM_POLAR);
  /* the quad pipeline's triangle meshes (square points) pass the same
   * checker */
  square_mode = 1;
  for (uint64_t seed = 1; seed <= 60; seed++) {
    snprintf(name, sizeof name, "polar seed %llu", (unsigned long long)seed);
    aq_model *m = NULL;
    if (aq_randmodel_polar_model(seed, &m, NULL, NULL, NULL) == AQ_OK) check_model(name, m);
  }
  printf("square points, 60 polar models: worst min angle %.1f, %ld triangles below 20 degrees, "
         "largest mean edge ratio %.3f\n", worst_sq.min_angle, sq_bad, worst_sq.max_ratio);
  square_mode = 0;
  for (uint64_t seed = 1; seed <= 3; seed++) {
    snprintf(name, sizeof name, "grid 4x3 seed %llu", (unsigned long long)seed);
    run_model_text(name, aq_randmodel_grid(seed, 4, 3));
    snprintf(name, sizeof name, "touching seed %llu", (unsigned long long)seed);
    run_model_text(name, aq_randmodel_touching(seed));
    snprintf(name, sizeof name, "holes seed %llu", (unsigned long long)seed);
    run_model_text(name, aq_randmodel_holes(seed, 4));
    snprintf(name, sizeof name, "strip seed %llu", (unsigned long long)seed);
    run_model_text(name, aq_randmodel_strip(seed));
  }
  /* about 1.1 million triangles: one is enough */
  run_model_text("graded seed 1", aq_randmodel_graded(1));
}

int main(void) {
  run_case("square h=0.1", aq_fixture_square(0, 0, 1, 0.1), 1);
  run_case("square h=0.02", aq_fixture_square(0, 0, 1, 0.02), 1);
  run_case("two squares", aq_fixture_two_squares(0.05), 1);
  run_case("grid 3x3", aq_fixture_grid3x3(0.1), 1);
  run_case("hole", aq_fixture_hole(0.1), 1);
  run_case("L-shape 30deg", aq_fixture_lshape30(0.1), 1);
  run_case("UTM 1e6 h=1", aq_fixture_square(1e6, 5e6, 50, 1.0), 1);
  run_case("UTM 1e6 h=0.01", aq_fixture_square(1e6, 5e6, 0.5, 0.01), 1);
  run_case("long collinear sides", aq_fixture_square(0, 0, 200, 1.0), 1);
  run_case("regular 64-gon", aq_fixture_regular_polygon(64, 1.0), 1);
  run_case("regular 500-gon", aq_fixture_regular_polygon(500, 1.0), 1);
  run_case("ulps off the sides", ulp_square(), 1);
  {
    static const double strip[8] = {0, 0, 100, 0, 100, 0.8, 0, 0.8};
    aq_fixture_poly p = {0, 4, strip};
    aq_boundary *b = NULL;
    aq_fixture_polygons(&p, 1, 1, 0.2, NULL, NULL, &b);
    run_case("strip 100 x 0.8", b, 1);
  }
  {
    static const double rect[8] = {0, 0, 10, 0, 10, 3, 0, 3};
    aq_fixture_poly p = {0, 4, rect};
    aq_boundary *b = NULL;
    aq_fixture_polygons(&p, 1, 1, 1, graded, NULL, &b);
    run_case("graded 100:1", b, 1);
  }
  {
    aq_boundary *b = aq_fixture_square(0, 0, 1, 0.05);
    if (b) {
      aq_fixture_add_well(b, 0.5, 0.5, 0.01, 0);
      aq_fixture_add_well(b, 0.25, 0.7, 0.05, 0);
      aq_fixture_add_well(b, 0.8, 0.2, 0.02, 0);
    }
    run_case("square with wells", b, 1);
  }
  /* comb: long teeth 0.1 apart with coarse spacing along them, so most
   * boundary edges are missing from the Delaunay triangulation of the
   * boundary nodes and must be recovered by flips */
  {
    enum { NT = 12 };
    double xy[2 * (4 * NT + 2)];
    int n = 0;
    for (int k = 0; k < NT; k++) {
      double x0 = 0.3 * k;
      xy[2 * n] = x0; xy[2 * n + 1] = 0; n++;
      xy[2 * n] = x0 + 0.2; xy[2 * n + 1] = 0; n++;
      xy[2 * n] = x0 + 0.2; xy[2 * n + 1] = 3; n++;
      xy[2 * n] = x0 + 0.3; xy[2 * n + 1] = 3; n++;
    }
    xy[2 * n] = 0.3 * NT; xy[2 * n + 1] = 3.5; n++;
    /* close along the top back to the start: replace the last corner */
    double poly[2 * (4 * NT + 4)];
    int m = 0;
    for (int i = 0; i < n; i++) { poly[2 * m] = xy[2 * i]; poly[2 * m + 1] = xy[2 * i + 1]; m++; }
    poly[2 * m] = -0.1; poly[2 * m + 1] = 3.5; m++;
    poly[2 * m] = -0.1; poly[2 * m + 1] = 0; m++;
    /* the first corner (0,0) follows (-0.1,0): drop the duplicate edge */
    aq_fixture_poly p = {0, m, poly};
    aq_boundary *b = NULL;
    aq_fixture_polygons(&p, 1, 1, 0.6, NULL, NULL, &b);
    run_case("comb (coarse, recovery)", b, 0);
    b = NULL;
    aq_fixture_polygons(&p, 1, 1, 0.05, NULL, NULL, &b);
    run_case("comb (fine)", b, 1);
  }
  /* star with 7 sharp spikes (about 10 degrees) */
  {
    enum { NS = 7 };
    double poly[4 * NS];
    for (int k = 0; k < NS; k++) {
      double a0 = 2 * PI * k / NS, a1 = a0 + PI / NS;
      poly[4 * k] = 3 * cos(a0);
      poly[4 * k + 1] = 3 * sin(a0);
      poly[4 * k + 2] = 0.8 * cos(a1);
      poly[4 * k + 3] = 0.8 * sin(a1);
    }
    aq_fixture_poly p = {0, 2 * NS, poly};
    aq_boundary *b = NULL;
    aq_fixture_polygons(&p, 1, 1, 0.1, NULL, NULL, &b);
    run_case("star 7 spikes", b, 1);
  }
  /* boundary only: still a valid constrained Delaunay mesh */
  {
    aq_boundary *b = aq_fixture_grid3x3(0.1);
    aq_tri_opts o = aq_tri_opts_default();
    o.interior_points = 0;
    aq_mesh2d *m = NULL;
    aq_status st = aq_tri_mesh(b, &o, &m, NULL);
    AQ_CHECK(st == AQ_OK);
    if (st == AQ_OK) {
      quality q;
      check_mesh("grid 3x3 boundary only", b, m, &q);
      AQ_CHECK(m->nnodes == b->nnodes);
    }
    aq_mesh2d_destroy(m);
    aq_fixture_free(b);
  }
  /* a duplicated boundary node is reported, not meshed */
  {
    aq_boundary *b = aq_fixture_square(0, 0, 1, 0.25);
    b->xy[2 * 5] = b->xy[2 * 4];
    b->xy[2 * 5 + 1] = b->xy[2 * 4 + 1];
    aq_mesh2d *m = NULL;
    aq_diag d;
    aq_diag_clear(&d);
    aq_status st = aq_tri_mesh(b, NULL, &m, &d);
    AQ_CHECK(st == AQ_ERR_MESH && m == NULL);
    aq_fixture_free(b);
  }
  random_models();
  /* invalid boundaries are reported, not meshed: a node on another
   * boundary edge, and two boundary edges that cross */
  for (int kind = 0; kind < 2; kind++) {
    aq_boundary *b = aq_fixture_square(0, 0, 1, 0.1);
    int32_t u = -1, v = -1; /* two LINE nodes of the bottom side */
    for (int32_t i = 0; i < b->nnodes; i++)
      if (b->kind[i] == AQ_NODE_LINE && b->xy[2 * i + 1] == 0) {
        if (u < 0) u = i;
        else if (v < 0) v = i;
      }
    if (kind == 0) { /* swap two collinear nodes: edges overlap */
      double t = b->xy[2 * u];
      b->xy[2 * u] = b->xy[2 * v];
      b->xy[2 * v] = t;
    } else { /* pull one node across the square: edges cross others */
      b->xy[2 * u + 1] = 1.5;
    }
    aq_mesh2d *m = NULL;
    aq_diag d;
    aq_diag_clear(&d);
    aq_status st = aq_tri_mesh(b, NULL, &m, &d);
    AQ_CHECK_MSG(st == AQ_ERR_MESH && m == NULL, "invalid boundary %d: %s", kind, aq_strerror(st));
    aq_mesh2d_destroy(m);
    aq_fixture_free(b);
  }
  printf("worst over fixtures and random models: mean ratio in [%.3f, %.3f], edge ratio in [%.3f, %.3f], "
         "min angle %.2f\n",
         worst_mean_lo, worst_mean_hi, worst.min_ratio, worst.max_ratio, worst.min_angle);
  return aq_test_result("test_tri");
}
