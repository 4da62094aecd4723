/* test_tri.c -- constrained Delaunay triangle meshes of hand-built
 * boundaries and random models.  Prints the figures of every mesh and the
 * worst ones.
 *
 * Every mesh is checked for the properties of a valid mesh (check_mesh):
 * the checker passes it as Delaunay with parity; boundary nodes and wells
 * come first, unmoved; every triangle is counterclockwise; an edge has at
 * most two triangles, running opposite ways; the free edges are exactly the
 * outer boundary edges; triangles take the domains of the boundary edges
 * around them; interior edges are locally Delaunay; every domain satisfies
 * the parity identity T = 2I + B - 2 + 2H.  Then the targets: edges follow
 * the spacing and no triangle is below 20 degrees outside sharp corners
 * (square points: looser spacing, none nearly flat).
 *
 * main() lists the boundaries and model families that must meet them, and
 * the invalid boundaries that must be refused.
 */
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

/* ---- the mesh's edges, sorted once and scanned by each property -------- */

/* Every element edge as a record, sorted by node pair (an interior edge
 * gives a group of two), and the boundary's edges sorted likewise. */
typedef struct edge_tab {
  edge_rec *er, *be;
  int64_t ne;
  int32_t nbe;
} edge_tab;

static void edge_tab_build(edge_tab *t, const aq_boundary *b, const aq_mesh2d *m) {
  t->nbe = b->nedges;
  t->be = malloc(sizeof(edge_rec) * (size_t)b->nedges);
  for (int32_t k = 0; k < b->nedges; k++) {
    int32_t u = b->edge[2 * k], v = b->edge[2 * k + 1];
    t->be[k].lo = u < v ? u : v;
    t->be[k].hi = u < v ? v : u;
    t->be[k].e = k;
    t->be[k].k = 0;
  }
  qsort(t->be, (size_t)b->nedges, sizeof *t->be, cmp_edge);
  t->ne = 3 * (int64_t)m->nelems;
  t->er = malloc(sizeof(edge_rec) * (size_t)t->ne);
  for (int32_t e = 0; e < m->nelems; e++)
    for (int k = 0; k < 3; k++) {
      int32_t u = m->conn[4 * e + k], v = m->conn[4 * e + (k + 1) % 3];
      edge_rec *r = t->er + 3 * e + k;
      r->lo = u < v ? u : v;
      r->hi = u < v ? v : u;
      r->e = e;
      r->k = k;
    }
  qsort(t->er, (size_t)t->ne, sizeof *t->er, cmp_edge);
}

static void edge_tab_free(edge_tab *t) {
  free(t->er);
  free(t->be);
}

/* End of the group of records with the node pair of record i. */
static int64_t group_end(const edge_tab *t, int64_t i) {
  int64_t j = i + 1;
  while (j < t->ne && t->er[j].lo == t->er[i].lo && t->er[j].hi == t->er[i].hi) j++;
  return j;
}

/* The boundary edge of record i's node pair, or -1. */
static int32_t group_bedge(const edge_tab *t, int64_t i) {
  return find_bedge(t->be, t->nbe, t->er[i].lo, t->er[i].hi);
}

/* Node u -> v of record r, in its element's direction. */
static void rec_nodes(const aq_mesh2d *m, const edge_rec *r, int32_t *u, int32_t *v) {
  *u = m->conn[4 * r->e + r->k];
  *v = m->conn[4 * r->e + (r->k + 1) % 3];
}

/* ---- properties of one triangle mesh ------------------------------------ */

static void the_checker_passes_the_mesh_as_delaunay_with_parity(const char *name, const aq_boundary *b,
                                                               const aq_mesh2d *m) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status cst = aq_mesh2d_check(m, b, AQ_CHECK_DELAUNAY | AQ_CHECK_PARITY, &d);
  AQ_CHECK_MSG(cst == AQ_OK, "%s: aq_mesh2d_check: %s", name, d.msg);
}

/* The boundary's nodes first, then its wells (fixed), at their places. */
static void boundary_nodes_and_wells_come_first_unmoved(const aq_boundary *b, const aq_mesh2d *m) {
  AQ_CHECK(m->nbnodes == b->nnodes);
  AQ_CHECK(m->nnodes >= b->nnodes + b->nwells);
  for (int32_t i = 0; i < b->nnodes; i++)
    AQ_CHECK(m->xy[2 * i] == b->xy[2 * i] && m->xy[2 * i + 1] == b->xy[2 * i + 1]);
  for (int32_t w = 0; w < b->nwells; w++) {
    int32_t i = b->nnodes + w;
    AQ_CHECK(m->xy[2 * i] == b->well_xy[2 * w] && m->xy[2 * i + 1] == b->well_xy[2 * w + 1]);
    AQ_CHECK(m->node_kind[i] == AQ_NODE_FIXED);
  }
}

static void every_triangle_is_counterclockwise(const char *name, const aq_mesh2d *m) {
  int32_t bad_orient = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    AQ_CHECK(c[3] == -1);
    if (aq_orient2d_exact_sign(m->xy + 2 * c[0], m->xy + 2 * c[1], m->xy + 2 * c[2]) <= 0)
      bad_orient++;
  }
  AQ_CHECK_MSG(bad_orient == 0, "%s: %d triangles not CCW", name, (int)bad_orient);
}

/* Conforming: an edge has one or two triangles, two in opposite directions. */
static void an_edge_has_at_most_two_triangles_running_opposite_ways(const char *name, const aq_mesh2d *m,
                                                                     const edge_tab *t) {
  int32_t bad_conform = 0;
  for (int64_t i = 0; i < t->ne;) {
    int64_t j = group_end(t, i);
    int32_t u, v;
    rec_nodes(m, t->er + i, &u, &v);
    if (j - i > 2) bad_conform++;
    if (j - i == 2 && m->conn[4 * t->er[i + 1].e + t->er[i + 1].k] != v) bad_conform++;
    i = j;
  }
  AQ_CHECK_MSG(bad_conform == 0, "%s: %d non-conforming edges", name, (int)bad_conform);
}

static void the_free_edges_are_exactly_the_outer_boundary_edges(const char *name, const aq_boundary *b,
                                                                const edge_tab *t) {
  int32_t once = 0, bad_bnd = 0;
  for (int64_t i = 0; i < t->ne;) {
    int64_t j = group_end(t, i);
    int32_t bk = group_bedge(t, i);
    if (j - i == 1) {
      once++;
      if (bk < 0 || b->edge_right[bk] >= 0) bad_bnd++;
    }
    if (j - i == 2 && bk >= 0 && b->edge_right[bk] < 0) bad_bnd++;
    i = j;
  }
  int32_t nouter = 0;
  for (int32_t k = 0; k < b->nedges; k++) nouter += b->edge_right[k] < 0;
  AQ_CHECK_MSG(bad_bnd == 0, "%s: %d free edges that are not outer boundary edges", name,
               (int)bad_bnd);
  AQ_CHECK_MSG(once == nouter, "%s: %d free edges, %d outer boundary edges", name, (int)once,
               (int)nouter);
}

/* A boundary edge has its left (and right) domain's triangle on that side
 * (an outer one traversed as in the boundary); an interior edge joins two
 * triangles of one domain. */
static void triangles_take_the_domains_of_the_boundary_edges_around_them(const char *name,
                                                                         const aq_boundary *b,
                                                                         const aq_mesh2d *m,
                                                                         const edge_tab *t) {
  int32_t bad_dom = 0;
  for (int64_t i = 0; i < t->ne;) {
    int64_t j = group_end(t, i);
    int32_t bk = group_bedge(t, i);
    const edge_rec *r = t->er + i;
    int32_t u, v;
    rec_nodes(m, r, &u, &v);
    if (j - i == 1 && bk >= 0 && b->edge_right[bk] < 0 &&
        (!(b->edge[2 * bk] == u && b->edge[2 * bk + 1] == v) || m->elem_domain[r->e] != b->edge_left[bk]))
      bad_dom++;
    if (j - i == 2) {
      const edge_rec *s = r + 1;
      if (bk >= 0) {
        int32_t left = (b->edge[2 * bk] == u) ? r->e : s->e;
        int32_t right = left == r->e ? s->e : r->e;
        if (m->elem_domain[left] != b->edge_left[bk] || m->elem_domain[right] != b->edge_right[bk])
          bad_dom++;
      } else if (m->elem_domain[r->e] != m->elem_domain[s->e]) {
        bad_dom++;
      }
    }
    i = j;
  }
  AQ_CHECK_MSG(bad_dom == 0, "%s: %d edges with wrong domains", name, (int)bad_dom);
}

/* Constrained Delaunay: across every interior non-boundary edge, the
 * opposite vertex is not inside the other triangle's circle. */
static void interior_edges_are_locally_delaunay(const char *name, const aq_mesh2d *m, const edge_tab *t) {
  int32_t not_delaunay = 0;
  for (int64_t i = 0; i < t->ne;) {
    int64_t j = group_end(t, i);
    if (j - i == 2 && group_bedge(t, i) < 0) {
      const edge_rec *r = t->er + i, *s = r + 1;
      const int32_t *c = m->conn + 4 * r->e;
      int32_t opp = m->conn[4 * s->e + (s->k + 2) % 3];
      if (aq_incircle_exact_sign(m->xy + 2 * c[0], m->xy + 2 * c[1], m->xy + 2 * c[2], m->xy + 2 * opp) > 0)
        not_delaunay++;
    }
    i = j;
  }
  AQ_CHECK_MSG(not_delaunay == 0, "%s: %d edges not locally Delaunay", name, (int)not_delaunay);
}

/* T = 2I + B - 2 + 2H in every domain (T triangles, I interior nodes, B
 * boundary edges, H holes), so T and B have the same parity. */
static void every_domain_satisfies_the_parity_identity(const char *name, const aq_boundary *b,
                                                      const aq_mesh2d *m) {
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
  free(ontri);
}

/* ---- figures: edge length / spacing and angles --------------------------- */

/* Mesh nodes near a sharp corner (below 40 degrees in a loop).  Near such
 * a corner the wedge between its two sides is narrower than two spacings
 * up to a distance h / tan(angle / 2); triangles with a node in that zone
 * are exempt from the angle target (no boundary node may be added there).
 * Caller frees. */
static char *sharp_corner_zones(const aq_boundary *b, const aq_mesh2d *m) {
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
  return sharp;
}

/* Interior edge length / mean spacing of its ends; the smallest angle of
 * triangles outside the sharp corner zones. */
static void measure_quality(const aq_boundary *b, const aq_mesh2d *m, const edge_tab *t, quality *q) {
  memset(q, 0, sizeof *q);
  q->min_ratio = 1e30;
  q->min_angle = 180;
  double sum = 0;
  for (int64_t i = 0; i < t->ne;) {
    int64_t j = group_end(t, i);
    if (j - i == 2 && group_bedge(t, i) < 0) {
      int32_t u, v;
      rec_nodes(m, t->er + i, &u, &v);
      double len = hypot(m->xy[2 * u] - m->xy[2 * v], m->xy[2 * u + 1] - m->xy[2 * v + 1]);
      double ratio = len / (0.5 * (m->spacing[u] + m->spacing[v]));
      sum += ratio;
      q->n_interior_edges++;
      if (ratio < q->min_ratio) q->min_ratio = ratio;
      if (ratio > q->max_ratio) q->max_ratio = ratio;
    }
    i = j;
  }
  q->mean_ratio = q->n_interior_edges ? sum / (double)q->n_interior_edges : 1.0;
  if (!q->n_interior_edges) q->min_ratio = q->max_ratio = 1.0;
  char *sharp = sharp_corner_zones(b, m);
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
  free(sharp);
}

/* Every property of a valid mesh of b (each can fail), then its figures,
 * printed. */
static void check_mesh(const char *name, const aq_boundary *b, const aq_mesh2d *m, quality *q) {
  int fails0 = aq_test_failures;
  edge_tab t;
  edge_tab_build(&t, b, m);
  the_checker_passes_the_mesh_as_delaunay_with_parity(name, b, m);
  boundary_nodes_and_wells_come_first_unmoved(b, m);
  every_triangle_is_counterclockwise(name, m);
  an_edge_has_at_most_two_triangles_running_opposite_ways(name, m, &t);
  the_free_edges_are_exactly_the_outer_boundary_edges(name, b, &t);
  triangles_take_the_domains_of_the_boundary_edges_around_them(name, b, m, &t);
  interior_edges_are_locally_delaunay(name, m, &t);
  every_domain_satisfies_the_parity_identity(name, b, m);
  measure_quality(b, m, &t, q);
  edge_tab_free(&t);
  printf("%-26s T=%8d N=%7d ratio mean %.3f [%.3f, %.3f]  min angle %5.2f  (<20: %d)%s\n", name,
         (int)m->nelems, (int)m->nnodes, q->mean_ratio, q->min_ratio, q->max_ratio, q->min_angle,
         q->bad_angles, aq_test_failures > fails0 ? "  FAILED" : "");
}

/* ---- the quality targets --------------------------------------------------- */

static quality worst = {0, 1e30, 0, 180, 0, 0};
static double worst_mean_lo = 10, worst_mean_hi = 0;
static quality worst_sq = {0, 1e30, 0, 180, 0, 0};
static long sq_bad; /* triangles below 20 degrees with square points */

static void edges_follow_the_spacing(const char *name, const quality *q) {
  AQ_CHECK_MSG(q->mean_ratio >= 0.8 && q->mean_ratio <= 1.25, "%s: mean ratio %.3f", name, q->mean_ratio);
}

static void no_triangle_is_below_20_degrees_outside_sharp_corners(const char *name, const quality *q) {
  AQ_CHECK_MSG(q->bad_angles == 0, "%s: %d triangles below 20 degrees", name, q->bad_angles);
}

static void record_worst(const quality *q) {
  if (q->mean_ratio < worst_mean_lo) worst_mean_lo = q->mean_ratio;
  if (q->mean_ratio > worst_mean_hi) worst_mean_hi = q->mean_ratio;
  if (q->min_angle < worst.min_angle) worst.min_angle = q->min_angle;
  if (q->min_ratio < worst.min_ratio) worst.min_ratio = q->min_ratio;
  if (q->max_ratio > worst.max_ratio) worst.max_ratio = q->max_ratio;
}

/* Square points (the quad pipeline's right-angled pairs): no sliver, and
 * sizes still follow the spacing. */
static void square_point_edges_follow_the_spacing(const char *name, const quality *q) {
  AQ_CHECK_MSG(q->mean_ratio >= 0.8 && q->mean_ratio <= 1.3, "%s (square points): mean ratio %.3f",
               name, q->mean_ratio);
}

/* A few sharp triangles where two fronts meet are the quad stage's to
 * pair; none nearly flat. */
static void no_square_point_triangle_is_nearly_flat(const char *name, const quality *q) {
  AQ_CHECK_MSG(q->min_angle >= 5.0, "%s (square points): min angle %.2f", name, q->min_angle);
}

static void record_worst_square(const quality *q) {
  sq_bad += q->bad_angles;
  if (q->min_angle < worst_sq.min_angle) worst_sq.min_angle = q->min_angle;
  if (q->mean_ratio > worst_sq.max_ratio) worst_sq.max_ratio = q->mean_ratio;
}

/* ---- meshing a boundary ------------------------------------------------------ */

typedef enum targets {
  NO_TARGETS,     /* valid mesh only                          */
  TRI_TARGETS,    /* and the spacing and angle targets        */
  SQUARE_TARGETS  /* square points, and their looser targets  */
} targets;

/* Mesh b, check the mesh and the targets, record the worst figures.  b
 * stays the caller's. */
static void mesh_and_check(const char *name, const aq_boundary *b, targets tg) {
  aq_mesh2d *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = tg == SQUARE_TARGETS;
  aq_status st = aq_tri_mesh(b, &to, &m, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: aq_tri_mesh: %s: %s", name, aq_strerror(st), d.msg);
  if (st == AQ_OK) {
    quality q;
    check_mesh(name, b, m, &q);
    if (tg == SQUARE_TARGETS) {
      square_point_edges_follow_the_spacing(name, &q);
      no_square_point_triangle_is_nearly_flat(name, &q);
      record_worst_square(&q);
    } else if (tg == TRI_TARGETS) {
      edges_follow_the_spacing(name, &q);
      no_triangle_is_below_20_degrees_outside_sharp_corners(name, &q);
      record_worst(&q);
    }
  }
  aq_mesh2d_destroy(m);
}

/* Mesh a fixture, check it, free it. */
static void run_case(const char *name, aq_boundary *b, targets tg) {
  AQ_CHECK_MSG(b != NULL, "%s: fixture", name);
  if (!b) return;
  mesh_and_check(name, b, tg);
  aq_fixture_free(b);
}

/* Model -> boundary -> checked triangle mesh; frees the model. */
static void check_model(const char *name, aq_model *m, targets tg) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_boundary *b = NULL;
  aq_status st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: boundary: %s", name, d.msg);
  if (st == AQ_OK) mesh_and_check(name, b, tg);
  aq_boundary_destroy(b);
  aq_model_destroy(m);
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
  check_model(name, m, TRI_TARGETS);
}

/* ---- hand-built boundaries ------------------------------------------------ */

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

/* Squares, several domains, a hole, a 30 degree corner. */
static void squares_domains_and_holes_mesh_within_the_targets(void) {
  run_case("square h=0.1", aq_fixture_square(0, 0, 1, 0.1), TRI_TARGETS);
  run_case("square h=0.02", aq_fixture_square(0, 0, 1, 0.02), TRI_TARGETS);
  run_case("two squares", aq_fixture_two_squares(0.05), TRI_TARGETS);
  run_case("grid 3x3", aq_fixture_grid3x3(0.1), TRI_TARGETS);
  run_case("hole", aq_fixture_hole(0.1), TRI_TARGETS);
  run_case("L-shape 30deg", aq_fixture_lshape30(0.1), TRI_TARGETS);
}

/* UTM coordinates, long collinear sides, many-sided polygons and nodes a
 * few ulps off straight sides: the predicates stay exact. */
static void large_coordinates_and_near_collinear_nodes_mesh_within_the_targets(void) {
  run_case("UTM 1e6 h=1", aq_fixture_square(1e6, 5e6, 50, 1.0), TRI_TARGETS);
  run_case("UTM 1e6 h=0.01", aq_fixture_square(1e6, 5e6, 0.5, 0.01), TRI_TARGETS);
  run_case("long collinear sides", aq_fixture_square(0, 0, 200, 1.0), TRI_TARGETS);
  run_case("regular 64-gon", aq_fixture_regular_polygon(64, 1.0), TRI_TARGETS);
  run_case("regular 500-gon", aq_fixture_regular_polygon(500, 1.0), TRI_TARGETS);
  run_case("ulps off the sides", ulp_square(), TRI_TARGETS);
}

/* A strip 125 spacings long, a 100:1 spacing gradient, wells with their
 * own spacing. */
static void thin_strips_graded_spacing_and_wells_mesh_within_the_targets(void) {
  {
    static const double strip[8] = {0, 0, 100, 0, 100, 0.8, 0, 0.8};
    aq_fixture_poly p = {0, 4, strip};
    aq_boundary *b = NULL;
    aq_fixture_polygons(&p, 1, 1, 0.2, NULL, NULL, &b);
    run_case("strip 100 x 0.8", b, TRI_TARGETS);
  }
  {
    static const double rect[8] = {0, 0, 10, 0, 10, 3, 0, 3};
    aq_fixture_poly p = {0, 4, rect};
    aq_boundary *b = NULL;
    aq_fixture_polygons(&p, 1, 1, 1, graded, NULL, &b);
    run_case("graded 100:1", b, TRI_TARGETS);
  }
  aq_boundary *b = aq_fixture_square(0, 0, 1, 0.05);
  if (b) {
    aq_fixture_add_well(b, 0.5, 0.5, 0.01, 0);
    aq_fixture_add_well(b, 0.25, 0.7, 0.05, 0);
    aq_fixture_add_well(b, 0.8, 0.2, 0.02, 0);
  }
  run_case("square with wells", b, TRI_TARGETS);
}

/* Comb: long teeth 0.1 apart with coarse spacing along them, so most
 * boundary edges are missing from the Delaunay triangulation of the
 * boundary nodes and must be recovered by flips (the coarse comb is too
 * coarse for the targets; the fine one meets them). */
static void missing_boundary_edges_are_recovered_by_flips(void) {
  enum { NT = 12 };
  double poly[2 * (4 * NT + 4)];
  int m = 0;
  for (int k = 0; k < NT; k++) {
    double x0 = 0.3 * k;
    poly[2 * m] = x0; poly[2 * m + 1] = 0; m++;
    poly[2 * m] = x0 + 0.2; poly[2 * m + 1] = 0; m++;
    poly[2 * m] = x0 + 0.2; poly[2 * m + 1] = 3; m++;
    poly[2 * m] = x0 + 0.3; poly[2 * m + 1] = 3; m++;
  }
  /* close along the top back to the start */
  poly[2 * m] = 0.3 * NT; poly[2 * m + 1] = 3.5; m++;
  poly[2 * m] = -0.1; poly[2 * m + 1] = 3.5; m++;
  poly[2 * m] = -0.1; poly[2 * m + 1] = 0; m++;
  aq_fixture_poly p = {0, m, poly};
  aq_boundary *b = NULL;
  aq_fixture_polygons(&p, 1, 1, 0.6, NULL, NULL, &b);
  run_case("comb (coarse, recovery)", b, NO_TARGETS);
  b = NULL;
  aq_fixture_polygons(&p, 1, 1, 0.05, NULL, NULL, &b);
  run_case("comb (fine)", b, TRI_TARGETS);
}

/* A star with 7 spikes of about 10 degrees: only triangles in the spikes'
 * zones may miss the angle target. */
static void sharp_spikes_miss_the_angle_target_only_near_their_tips(void) {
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
  run_case("star 7 spikes", b, TRI_TARGETS);
}

static void boundary_nodes_alone_give_a_valid_constrained_delaunay_mesh(void) {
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

static void a_duplicated_boundary_node_is_reported_not_meshed(void) {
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

/* ---- random models ----------------------------------------------------------- */

/* The property test of the triangulation: 200 random polar models (the
 * random-model family of the boundary tests) must all mesh, pass the
 * checker with DELAUNAY | PARITY, and meet the spacing and angle targets. */
enum { N_RANDOM_POLAR = 200 };

static void random_polar_models_mesh_within_the_targets(void) {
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
    check_model(name, m, TRI_TARGETS);
  }
  printf("random polar models meshed and checked: %d of %d\n", meshed, N_RANDOM_POLAR);
}

/* The quad pipeline's triangle meshes (square points) pass the same
 * checker. */
static void square_point_meshes_of_polar_models_are_valid_and_never_flat(void) {
  char name[64];
  for (uint64_t seed = 1; seed <= 60; seed++) {
    snprintf(name, sizeof name, "polar seed %llu", (unsigned long long)seed);
    aq_model *m = NULL;
    if (aq_randmodel_polar_model(seed, &m, NULL, NULL, NULL) == AQ_OK) check_model(name, m, SQUARE_TARGETS);
  }
  printf("square points, 60 polar models: worst min angle %.1f, %ld triangles below 20 degrees, "
         "largest mean edge ratio %.3f\n", worst_sq.min_angle, sq_bad, worst_sq.max_ratio);
}

/* Grids, touching domains, holes, strips, and one graded model of about
 * 1.1 million triangles (one is enough). */
static void every_random_model_family_meshes_within_the_targets(void) {
  char name[64];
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
  run_model_text("graded seed 1", aq_randmodel_graded(1));
}

/* ---- invalid boundaries are reported, not meshed ------------------------- */

/* A unit square (h = 0.1) and two LINE nodes u, v of its bottom side. */
static aq_boundary *square_with_two_bottom_nodes(int32_t *u, int32_t *v) {
  aq_boundary *b = aq_fixture_square(0, 0, 1, 0.1);
  *u = *v = -1;
  for (int32_t i = 0; i < b->nnodes; i++)
    if (b->kind[i] == AQ_NODE_LINE && b->xy[2 * i + 1] == 0) {
      if (*u < 0) *u = i;
      else if (*v < 0) *v = i;
    }
  return b;
}

static void expect_mesh_refused(aq_boundary *b, int kind) {
  aq_mesh2d *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_tri_mesh(b, NULL, &m, &d);
  AQ_CHECK_MSG(st == AQ_ERR_MESH && m == NULL, "invalid boundary %d: %s", kind, aq_strerror(st));
  aq_mesh2d_destroy(m);
  aq_fixture_free(b);
}

/* Two collinear nodes swapped: the bottom side's edges overlap. */
static void overlapping_boundary_edges_are_reported_not_meshed(void) {
  int32_t u, v;
  aq_boundary *b = square_with_two_bottom_nodes(&u, &v);
  double t = b->xy[2 * u];
  b->xy[2 * u] = b->xy[2 * v];
  b->xy[2 * v] = t;
  expect_mesh_refused(b, 0);
}

/* One node pulled across the square: its edges cross others. */
static void crossing_boundary_edges_are_reported_not_meshed(void) {
  int32_t u, v;
  aq_boundary *b = square_with_two_bottom_nodes(&u, &v);
  b->xy[2 * u + 1] = 1.5;
  expect_mesh_refused(b, 1);
}

int main(void) {
  squares_domains_and_holes_mesh_within_the_targets();
  large_coordinates_and_near_collinear_nodes_mesh_within_the_targets();
  thin_strips_graded_spacing_and_wells_mesh_within_the_targets();
  missing_boundary_edges_are_recovered_by_flips();
  sharp_spikes_miss_the_angle_target_only_near_their_tips();
  boundary_nodes_alone_give_a_valid_constrained_delaunay_mesh();
  a_duplicated_boundary_node_is_reported_not_meshed();
  random_polar_models_mesh_within_the_targets();
  square_point_meshes_of_polar_models_are_valid_and_never_flat();
  every_random_model_family_meshes_within_the_targets();
  overlapping_boundary_edges_are_reported_not_meshed();
  crossing_boundary_edges_are_reported_not_meshed();
  printf("worst over fixtures and random models: mean ratio in [%.3f, %.3f], edge ratio in [%.3f, %.3f], "
         "min angle %.2f\n",
         worst_mean_lo, worst_mean_hi, worst.min_ratio, worst.max_ratio, worst.min_angle);
  return aq_test_result("test_tri");
}
