/* test_boundary.c -- geometry analysis, discretisation and parity control on
 * fixed models: the spec's two-domain example (built directly and parsed),
 * a 6x6 grid of domains, touching zones, a domain with holes, a thin strip,
 * strongly graded spacing, a curve that bulges over an edge, and two big
 * inputs: a closed curve of 5,000 points and a 20x20 grid of domains.
 *
 * Every boundary built here has the properties of check_props: the checker
 * passes it with parity, every domain has an even number of edges,
 * interface nodes are shared by both domains, boundary edges follow the
 * spacing.  Then, one function each: the spec example without parity
 * control is valid but odd; it has three loops and five segments; parity
 * points make both loops even; the hole of A and the loop of B have the
 * same nodes; nodes are fixed at model points and else on their curve or
 * line; eval and spacing_at work inside every segment; the checker catches
 * a reversed edge, an interface edge without its right domain, a line node
 * off its line; the parsed example gives the same boundary.  A long curve
 * gives one edge per model edge, following the local point distance; grids
 * have characteristic points at every corner; touching zones meet at two;
 * every hole is a loop of the outer domain; graded spacing spans more than
 * 60 to 1; a curve bulging over an edge is refused at its line, and kept
 * above it, accepted.  And the tuning header's cone literal is the cosine
 * of its angle.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_boundary_tuning.h"
#include "aq_model.h"
#include "aq_randmodel.h"
#include "aq_bnd_test.h"
#include "aq_test.h"

/* ---- a small in-test model builder (loops given already oriented) -------- */

static int32_t *grow(int32_t *a, int32_t n) {
  int32_t *p = realloc(a, sizeof(int32_t) * (size_t)(n + 1));
  if (!p) abort();
  return p;
}

static aq_model *tb_new(int32_t np, const double *xyh) {
  aq_model *m = calloc(1, sizeof *m);
  m->path = strdup("<builder>");
  m->npoints = np;
  m->point_id = malloc(sizeof(int32_t) * (size_t)np);
  m->point_xy = malloc(sizeof(double) * 2 * (size_t)np);
  m->point_spacing = malloc(sizeof(double) * (size_t)np);
  m->point_line = malloc(sizeof(int32_t) * (size_t)np);
  for (int32_t i = 0; i < np; i++) {
    m->point_id[i] = i + 1;
    m->point_xy[2 * i] = xyh[3 * i];
    m->point_xy[2 * i + 1] = xyh[3 * i + 1];
    m->point_spacing[i] = xyh[3 * i + 2];
    m->point_line[i] = 2 + i;
  }
  m->curve_start = calloc(1, sizeof(int32_t));
  m->domain_loop_start = calloc(1, sizeof(int32_t));
  m->loop_start = calloc(1, sizeof(int32_t));
  m->river_start = calloc(1, sizeof(int32_t));
  m->smoothing = -1;
  return m;
}

/* ids are 1-based point numbers */
static void tb_curve(aq_model *m, const int *ids, int n, int line) {
  int32_t c = m->ncurves++, s = m->curve_start[c];
  m->curve_start = grow(m->curve_start, c + 1);
  m->curve_pts = grow(m->curve_pts, s + n);
  m->curve_line = grow(m->curve_line, c);
  for (int i = 0; i < n; i++) m->curve_pts[s + i] = ids[i] - 1;
  m->curve_start[c + 1] = s + n;
  m->curve_line[c] = line;
}

static void tb_domain(aq_model *m, const char *name) {
  int32_t dm = m->ndomains++;
  m->domain_name = realloc(m->domain_name, sizeof(char *) * (size_t)m->ndomains);
  m->domain_name[dm] = strdup(name);
  m->domain_material = grow(m->domain_material, dm);
  m->domain_line = grow(m->domain_line, dm);
  m->domain_loop_start = grow(m->domain_loop_start, dm + 1);
  m->domain_material[dm] = dm + 1;
  m->domain_line[dm] = 100 + dm;
  m->domain_loop_start[dm + 1] = m->domain_loop_start[dm];
}

static void tb_loop(aq_model *m, const int *ids, int n) {
  int32_t l = m->nloops++, s = m->loop_start[l];
  m->loop_start = grow(m->loop_start, l + 1);
  m->loop_pts = grow(m->loop_pts, s + n);
  m->loop_line = grow(m->loop_line, l);
  for (int i = 0; i < n; i++) m->loop_pts[s + i] = ids[i] - 1;
  m->loop_start[l + 1] = s + n;
  m->loop_line[l] = 200 + l;
  m->domain_loop_start[m->ndomains] = m->nloops;
}

/* ---- the properties of every parity-controlled boundary ------------------------ */

static double g_worst_mean_lo = 1e9, g_worst_mean_hi = 0, g_worst_min = 1e9, g_worst_max = 0;

static void the_checker_passes_the_boundary_with_parity(const aq_boundary *b, const char *what) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_boundary_check(b, 1, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: check: %s", what, d.msg);
}

static void every_domain_has_an_even_number_of_edges(const aq_boundary *b, const char *what) {
  for (int32_t dm = 0; dm < b->ndomains; dm++)
    AQ_CHECK_MSG(aq_boundary_domain_edges(b, dm) % 2 == 0, "%s: domain %d odd", what, dm);
}

/* The same node indices in both domains. */
static void interface_nodes_are_shared_by_both_domains(const aq_boundary *b, const char *what) {
  int bad = aq_bnd_test_unshared_interface_nodes(b);
  AQ_CHECK_MSG(bad == 0, "%s: %d interface nodes not shared", what, bad);
}

/* Edge length / spacing: mean in [0.85, 1.2], every edge in [0.5, 2]. */
static void boundary_edges_follow_the_spacing(const aq_boundary *b, const char *what) {
  aq_spacing_stats ss = aq_boundary_spacing_stats(b);
  AQ_CHECK_MSG(ss.mean >= 0.85 && ss.mean <= 1.2, "%s: mean spacing ratio %g", what, ss.mean);
  AQ_CHECK_MSG(ss.min >= 0.5 && ss.max <= 2.0, "%s: spacing ratio in [%g, %g]", what, ss.min, ss.max);
  g_worst_mean_lo = fmin(g_worst_mean_lo, ss.mean);
  g_worst_mean_hi = fmax(g_worst_mean_hi, ss.mean);
  g_worst_min = fmin(g_worst_min, ss.min);
  g_worst_max = fmax(g_worst_max, ss.max);
}

static void check_props(const aq_boundary *b, const char *what) {
  the_checker_passes_the_boundary_with_parity(b, what);
  every_domain_has_an_even_number_of_edges(b, what);
  interface_nodes_are_shared_by_both_domains(b, what);
  boundary_edges_follow_the_spacing(b, what);
}

static int32_t parity_total(const aq_boundary *b) {
  int32_t t = 0;
  for (int32_t s = 0; s < b->nsegs; s++) t += b->seg_parity_points[s];
  return t;
}

/* Model text -> boundary, with the properties above checked. */
static aq_boundary *build_text(const char *text, const char *what) {
  aq_model *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_randmodel_parse(text, &m, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: parse: line %d: %s", what, d.line, d.msg);
  if (st != AQ_OK) return NULL;
  aq_boundary *b = NULL;
  st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: build: %s", what, d.msg);
  aq_model_destroy(m);
  if (b) check_props(b, what);
  return b;
}

/* The tuning header gives the cone as a cosine literal beside its angle in
 * degrees: the literal must be exactly the double of that cosine. */
static void the_cone_cosine_literal_is_the_cosine_of_its_angle(void) {
  const double pi = 3.14159265358979323846;
  AQ_CHECK(cos(AQ_FS_CONE_DEG * pi / 180.0) == AQ_FS_CONE);
  AQ_CHECK(sin(AQ_FS_THIN_DEG * pi / 180.0) == AQ_FS_THIN_SIN);
}

/* ---- the spec's example ---------------------------------------------------------------- */

static const double spec_pts[] = {
    0.0, -4.0, 0.60, 5.0, -3.0, 0.60, 7.0, 0.0, 0.45, 5.0, 3.5, 0.60,
    0.0, 4.5, 0.60, -5.0, 3.0, 0.60, -7.5, 0.0, 0.45, -5.0, -3.5, 0.60,
    -1.5, -1.5, 0.35, 1.5, -1.5, 0.35, 1.5, 1.5, 0.35, -1.5, 1.5, 0.35};

static aq_model *spec_model(void) {
  aq_model *m = tb_new(12, spec_pts);
  int curve[] = {1, 2, 3, 4, 5, 6, 7, 8, 1};
  tb_curve(m, curve, 9, 10);
  tb_domain(m, "A");
  int l1[] = {1, 2, 3, 4, 5, 6, 7, 8}, l2[] = {9, 12, 11, 10}, l3[] = {9, 10, 11, 12};
  tb_loop(m, l1, 8);
  tb_loop(m, l2, 4);
  tb_domain(m, "B");
  tb_loop(m, l3, 4);
  return m;
}

static const char *spec_text =
    "aqmesh 1\n"
    "point 1   0.0  -4.0  0.60\npoint 2   5.0  -3.0  0.60\npoint 3   7.0   0.0  0.45\n"
    "point 4   5.0   3.5  0.60\npoint 5   0.0   4.5  0.60\npoint 6  -5.0   3.0  0.60\n"
    "point 7  -7.5   0.0  0.45\npoint 8  -5.0  -3.5  0.60\n"
    "curve 1 2 3 4 5 6 7 8 1\n"
    "point 9  -1.5 -1.5  0.35\npoint 10  1.5 -1.5  0.35\npoint 11  1.5  1.5  0.35\n"
    "point 12 -1.5  1.5  0.35\n"
    "domain A material 1\nloop 1 2 3 4 5 6 7 8\nloop 9 12 11 10\n"
    "domain B material 2\nloop 9 10 11 12\n";

/* Domain A (curved outline L1, hole L2) around domain B: the boundary with
 * parity control (b) and without it (b0). */
typedef struct spec {
  aq_model *m;
  aq_boundary *b, *b0;
} spec;

static int spec_example(spec *s) {
  aq_diag d;
  s->m = spec_model();
  s->b = s->b0 = NULL;
  aq_boundary_opts off = aq_boundary_opts_default();
  off.parity_control = 0;
  AQ_CHECK(aq_boundary_build(s->m, &off, &s->b0, &d) == AQ_OK);
  AQ_CHECK(aq_boundary_build(s->m, NULL, &s->b, &d) == AQ_OK);
  return s->b && s->b0;
}

static void spec_free(spec *s) {
  aq_boundary_destroy(s->b);
  aq_boundary_destroy(s->b0);
  aq_model_destroy(s->m);
}

static int32_t loop_len(const aq_boundary *b, int32_t l) { return b->loop_start[l + 1] - b->loop_start[l]; }

/* Valid, but L1 is odd: only the parity check refuses it. */
static void without_parity_control_the_spec_boundary_is_valid_but_odd(const spec *s) {
  aq_diag d;
  AQ_CHECK(aq_boundary_check(s->b0, 0, &d) == AQ_OK);
  AQ_CHECK(aq_boundary_check(s->b0, 1, &d) != AQ_OK);
}

/* No characteristic point; the closed curve and 4 straight edges. */
static void the_spec_example_has_three_loops_and_five_segments(const spec *s) {
  const aq_boundary *b = s->b;
  AQ_CHECK(b->nloops == 3 && b->ndomains == 2);
  AQ_CHECK(b->nchar == 0);
  AQ_CHECK(b->nsegs == 5);
  int ncurved = 0;
  for (int32_t sg = 0; sg < b->nsegs; sg++) ncurved += b->seg_curved[sg];
  AQ_CHECK(ncurved == 1);
  AQ_CHECK(b->loop_kind[0] == AQ_LOOP_COMMON1);
  AQ_CHECK(b->loop_kind[1] == AQ_LOOP_COMMON2);
  AQ_CHECK(b->loop_kind[2] == AQ_LOOP_COMMON2);
}

/* Parity points make L1 and L2 even; the hole of A and the loop of B get
 * the same ones. */
static void parity_points_make_both_loops_even(const spec *s) {
  const aq_boundary *b = s->b, *b0 = s->b0;
  int32_t n1 = loop_len(b, 0), n2 = loop_len(b, 1), n3 = loop_len(b, 2);
  int32_t m1 = loop_len(b0, 0), m2 = loop_len(b0, 1);
  printf("spec example: loops L1 %d, L2 %d, B %d edges (without parity control %d, %d); "
         "domain A %d, B %d; parity points %d (L1 %d, L2 %d)\n",
         n1, n2, n3, m1, m2, aq_boundary_domain_edges(b, 0), aq_boundary_domain_edges(b, 1),
         parity_total(b), b->loop_parity_points[0], b->loop_parity_points[1]);
  AQ_CHECK(n2 == n3);
  AQ_CHECK(n1 % 2 == 0 && n2 % 2 == 0);
  AQ_CHECK(n1 - m1 == b->loop_parity_points[0] && n2 - m2 == b->loop_parity_points[1]);
  AQ_CHECK(b->loop_parity_points[1] == b->loop_parity_points[2]);
}

static void the_hole_of_a_and_the_loop_of_b_have_the_same_nodes(const spec *s) {
  const aq_boundary *b = s->b;
  int32_t n2 = loop_len(b, 1), n3 = loop_len(b, 2);
  int same = 1;
  for (int32_t k = 0; k < n2; k++) {
    int32_t va = b->loop_nodes[b->loop_start[1] + k];
    int found = 0;
    for (int32_t j = 0; j < n3; j++) found |= b->loop_nodes[b->loop_start[2] + j] == va;
    same &= found;
  }
  AQ_CHECK(same);
}

/* The 12 model points are fixed, the other outline nodes on the curve, the
 * other hole nodes on its lines. */
static void nodes_are_fixed_at_model_points_and_else_on_their_curve_or_line(const spec *s) {
  const aq_boundary *b = s->b;
  int fixed = 0, curvek = 0, linek = 0;
  for (int32_t v = 0; v < b->nnodes; v++) {
    fixed += b->kind[v] == AQ_NODE_FIXED;
    curvek += b->kind[v] == AQ_NODE_CURVE;
    linek += b->kind[v] == AQ_NODE_LINE;
  }
  AQ_CHECK(fixed == 12);
  AQ_CHECK(curvek == loop_len(b, 0) - 8 && linek == loop_len(b, 1) - 4);
}

static void eval_and_spacing_at_work_inside_every_segment(const spec *s) {
  const aq_boundary *b = s->b;
  for (int32_t sg = 0; sg < b->nsegs; sg++) {
    int32_t k0 = b->seg_node_start[sg], k1 = b->seg_node_start[sg + 1];
    double ua = b->u[b->seg_nodes[k0 + 1]], ub = b->u[b->seg_nodes[k1 - 2]];
    double xy[2];
    aq_boundary_eval(b, sg, 0.5 * (ua + ub), xy);
    double h = aq_boundary_spacing_at(b, sg, 0.5 * (ua + ub));
    AQ_CHECK(h >= 0.35 - 1e-12 && h <= 0.6 + 1e-12);
    AQ_CHECK(fabs(xy[0]) < 8 && fabs(xy[1]) < 5);
  }
}

/* Reversed and back: refused, then accepted again. */
static void the_checker_catches_a_reversed_edge(spec *s) {
  aq_diag d;
  aq_boundary *b = s->b;
  int32_t t = b->edge[0];
  b->edge[0] = b->edge[1];
  b->edge[1] = t;
  AQ_CHECK(aq_boundary_check(b, 1, &d) != AQ_OK);
  b->edge[1] = b->edge[0];
  b->edge[0] = t;
  AQ_CHECK(aq_boundary_check(b, 1, &d) == AQ_OK);
}

static void the_checker_catches_an_interface_edge_without_its_right_domain(spec *s) {
  aq_diag d;
  aq_boundary *b = s->b;
  int32_t ie = -1;
  for (int32_t e = 0; e < b->nedges && ie < 0; e++) if (b->edge_right[e] >= 0) ie = e;
  b->edge_right[ie] = -1;
  AQ_CHECK(aq_boundary_check(b, 1, &d) != AQ_OK);
  b->edge_right[ie] = 1;
}

/* Moved and back: refused, then accepted again. */
static void the_checker_catches_a_line_node_off_its_line(spec *s) {
  aq_diag d;
  aq_boundary *b = s->b;
  int32_t lv = -1;
  for (int32_t v = 0; v < b->nnodes && lv < 0; v++) if (b->kind[v] == AQ_NODE_LINE) lv = v;
  b->xy[2 * lv] += 0.01;
  AQ_CHECK(aq_boundary_check(b, 1, &d) != AQ_OK);
  b->xy[2 * lv] -= 0.01;
  AQ_CHECK(aq_boundary_check(b, 1, &d) == AQ_OK);
}

static void the_parsed_spec_example_gives_the_same_boundary(const spec *s) {
  aq_diag d;
  aq_model *mp = NULL;
  if (aq_randmodel_parse(spec_text, &mp, &d) != AQ_OK) {
    AQ_CHECK_MSG(0, "spec example does not parse: %s", d.msg);
    return;
  }
  aq_boundary *bp = NULL;
  AQ_CHECK(aq_boundary_build(mp, NULL, &bp, &d) == AQ_OK);
  if (bp) {
    AQ_CHECK(bp->nnodes == s->b->nnodes && bp->nedges == s->b->nedges);
    check_props(bp, "spec example (parsed)");
  }
  aq_boundary_destroy(bp);
  aq_model_destroy(mp);
}

/* ---- big inputs ------------------------------------------------------------------------ */

/* A closed curve of 5,000 points with the spacing equal to the point
 * distance. */
typedef struct long_curve {
  aq_model *m;
  aq_boundary *b;
} long_curve;

enum { LONG_N = 5000 };

static int long_curve_build(long_curve *c) {
  double *xyh = malloc(sizeof(double) * 3 * LONG_N);
  int *ids = malloc(sizeof(int) * (LONG_N + 1));
  if (!xyh || !ids) abort();
  double R = 500.0, h = 2.0 * 3.14159265358979323846 * R / LONG_N;
  for (int i = 0; i < LONG_N; i++) {
    double t = 2.0 * 3.14159265358979323846 * i / LONG_N, r = R * (1.0 + 0.05 * sin(7.0 * t));
    xyh[3 * i] = r * cos(t);
    xyh[3 * i + 1] = r * sin(t);
    xyh[3 * i + 2] = h;
    ids[i] = i + 1;
  }
  ids[LONG_N] = 1;
  c->m = tb_new(LONG_N, xyh);
  tb_curve(c->m, ids, LONG_N + 1, 7);
  tb_domain(c->m, "A");
  tb_loop(c->m, ids, LONG_N);
  free(xyh);
  free(ids);
  c->b = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_boundary_build(c->m, NULL, &c->b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "long curve: %s", d.msg);
  return c->b != NULL;
}

/* One curved segment, one boundary edge per model edge, all nodes on the
 * spline. */
static void a_long_curve_gives_one_edge_per_model_edge(const long_curve *c) {
  const aq_boundary *b = c->b;
  AQ_CHECK(b->nsegs == 1 && b->seg_curved[0]);
  AQ_CHECK_MSG(b->nedges == LONG_N, "long curve: %d edges", b->nedges);
  AQ_CHECK(b->nnodes == LONG_N);
}

/* aq_boundary_spacing_at at every edge midpoint: edges follow the local
 * point distance, which the wobble makes differ from the mean distance h by
 * up to about 10 %. */
static void long_curve_edges_follow_the_local_point_distance(const long_curve *c) {
  aq_spacing_stats ss = aq_boundary_spacing_stats(c->b);
  AQ_CHECK_MSG(ss.min > 0.9 && ss.max < 1.12, "long curve: edge/spacing ratios in [%g, %g]", ss.min, ss.max);
  printf("long curve: %d nodes, ratio range [%.6f, %.6f]\n", c->b->nnodes, ss.min, ss.max);
}

/* A 20x20 grid of domains: characteristic points everywhere, parity holds. */
static void a_20x20_grid_has_characteristic_points_at_every_corner(void) {
  char *t = aq_randmodel_grid(11, 20, 20);
  aq_boundary *b = build_text(t, "grid 20x20");
  free(t);
  if (!b) return;
  AQ_CHECK(b->ndomains == 400);
  AQ_CHECK(b->nchar == 19 * 19 + 4 * 19);
  AQ_CHECK(b->nsegs == 2 * 20 * 21);
  printf("grid 20x20: %d nodes, %d edges, %d parity points\n", b->nnodes, b->nedges,
         parity_total(b));
  aq_boundary_destroy(b);
}

/* ---- fixed layouts ------------------------------------------------------------------------ */

/* Interior corners (4 edges) and border points (3 edges) are
 * characteristic; corner loops are special, edge loops COMMON3. */
static void a_6x6_grid_has_characteristic_points_at_every_corner(void) {
  char *t = aq_randmodel_grid(7, 6, 6);
  aq_boundary *b = build_text(t, "grid 6x6");
  free(t);
  if (!b) return;
  AQ_CHECK(b->ndomains == 36);
  AQ_CHECK(b->nchar == 25 + 20);
  AQ_CHECK(b->nsegs == 84);
  int special = 0, c3 = 0;
  for (int32_t l = 0; l < b->nloops; l++) {
    special += b->loop_kind[l] == AQ_LOOP_SPECIAL;
    c3 += b->loop_kind[l] == AQ_LOOP_COMMON3;
  }
  AQ_CHECK(special == 16 && c3 == 20);
  printf("grid 6x6: %d nodes, %d edges, %d parity points\n", b->nnodes, b->nedges, parity_total(b));
  aq_boundary_destroy(b);
}

static void grids_of_every_shape_have_every_boundary_property(void) {
  for (uint64_t seed = 1; seed <= 10; seed++) {
    char *t = aq_randmodel_grid(seed, 1 + (int)(seed % 7), 1 + (int)((seed * 3) % 5));
    aq_boundary *b = build_text(t, "grid");
    free(t);
    aq_boundary_destroy(b);
  }
}

/* Three zones touching at two characteristic points: loops around them are
 * special. */
static void touching_zones_meet_at_two_characteristic_points(void) {
  for (uint64_t seed = 1; seed <= 5; seed++) {
    char *t = aq_randmodel_touching(seed);
    aq_boundary *b = build_text(t, "touching zones");
    free(t);
    if (!b) continue;
    AQ_CHECK(b->ndomains == 3 && b->nloops == 4);
    AQ_CHECK(b->nchar == 2);
    AQ_CHECK(b->loop_kind[0] == AQ_LOOP_COMMON1);
    AQ_CHECK(b->loop_kind[1] == AQ_LOOP_SPECIAL);
    AQ_CHECK(b->loop_kind[2] == AQ_LOOP_SPECIAL && b->loop_kind[3] == AQ_LOOP_SPECIAL);
    AQ_CHECK(b->nsegs == 4 + 7);
    aq_boundary_destroy(b);
  }
}

/* Each hole is a loop of the outer domain, shared (COMMON2) only with the
 * one inner domain there may be. */
static void every_hole_is_a_loop_of_the_outer_domain(void) {
  for (uint64_t seed = 1; seed <= 6; seed++) {
    int nh = 2 + (int)(seed % 4);
    char *t = aq_randmodel_holes(seed, nh);
    aq_boundary *b = build_text(t, "holes");
    free(t);
    if (!b) continue;
    AQ_CHECK(b->domain_loop_start[1] == 1 + nh);
    AQ_CHECK(b->nchar == 0);
    for (int32_t l = 1; l <= nh; l++)
      AQ_CHECK(b->loop_kind[l] == (b->ndomains == 2 && l == 1 ? AQ_LOOP_COMMON2 : AQ_LOOP_COMMON1));
    aq_boundary_destroy(b);
  }
}

static void thin_strips_have_every_boundary_property(void) {
  for (uint64_t seed = 1; seed <= 4; seed++) {
    char *t = aq_randmodel_strip(seed);
    aq_boundary *b = build_text(t, "thin strip");
    free(t);
    aq_boundary_destroy(b);
  }
}

static void graded_spacing_spans_more_than_60_to_1(void) {
  for (uint64_t seed = 1; seed <= 4; seed++) {
    char *t = aq_randmodel_graded(seed);
    aq_boundary *b = build_text(t, "graded");
    free(t);
    if (b) {
      double hmin = 1e9, hmax = 0;
      for (int32_t v = 0; v < b->nnodes; v++) {
        hmin = fmin(hmin, b->spacing[v]);
        hmax = fmax(hmax, b->spacing[v]);
      }
      AQ_CHECK(hmax / hmin > 60.0);
      if (seed == 1) printf("graded: %d nodes, spacing %g .. %g\n", b->nnodes, hmin, hmax);
    }
    aq_boundary_destroy(b);
  }
}

/* ---- a curve over an edge ------------------------------------------------------------------ */

/* An outline whose curve 3-4-5-6 dips to y = 0.05 between x = 4 and 6. */
static aq_model *bulge_model(void) {
  const double pts[] = {0, 0, 0.3, 10, 0, 0.3, 10, 3, 0.3, 6, 0.05, 0.3, 4, 0.05, 0.3, 0, 3, 0.3};
  aq_model *m = tb_new(6, pts);
  int c[] = {3, 4, 5, 6};
  tb_curve(m, c, 4, 42);
  tb_domain(m, "A");
  int l[] = {1, 2, 3, 4, 5, 6};
  tb_loop(m, l, 6);
  return m;
}

/* Its spline dips below the straight bottom edge: refused at the curve's
 * line. */
static void a_curve_bulging_over_an_edge_is_refused_at_its_line(aq_model *m) {
  aq_boundary *b = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_ERR_GEOMETRY && d.line == 42 && b == NULL && strstr(d.msg, "crosses"),
               "bulge: status %d line %d: %s", st, d.line, d.msg);
}

/* The same outline with the dip kept above the bottom edge is accepted. */
static void the_same_curve_kept_above_the_edge_is_accepted(aq_model *m) {
  aq_boundary *b = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  m->point_xy[2 * 3 + 1] = m->point_xy[2 * 4 + 1] = 1.5;
  aq_status st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "no bulge: %s", d.msg);
  if (b) check_props(b, "no bulge");
  aq_boundary_destroy(b);
}

int main(void) {
  the_cone_cosine_literal_is_the_cosine_of_its_angle();
  spec s;
  if (spec_example(&s)) {
    without_parity_control_the_spec_boundary_is_valid_but_odd(&s);
    check_props(s.b, "spec example");
    the_spec_example_has_three_loops_and_five_segments(&s);
    parity_points_make_both_loops_even(&s);
    the_hole_of_a_and_the_loop_of_b_have_the_same_nodes(&s);
    nodes_are_fixed_at_model_points_and_else_on_their_curve_or_line(&s);
    eval_and_spacing_at_work_inside_every_segment(&s);
    the_checker_catches_a_reversed_edge(&s);
    the_checker_catches_an_interface_edge_without_its_right_domain(&s);
    the_checker_catches_a_line_node_off_its_line(&s);
    the_parsed_spec_example_gives_the_same_boundary(&s);
  }
  spec_free(&s);
  long_curve c;
  if (long_curve_build(&c)) {
    check_props(c.b, "long curve");
    a_long_curve_gives_one_edge_per_model_edge(&c);
    long_curve_edges_follow_the_local_point_distance(&c);
  }
  aq_boundary_destroy(c.b);
  aq_model_destroy(c.m);
  a_20x20_grid_has_characteristic_points_at_every_corner();
  a_6x6_grid_has_characteristic_points_at_every_corner();
  grids_of_every_shape_have_every_boundary_property();
  touching_zones_meet_at_two_characteristic_points();
  every_hole_is_a_loop_of_the_outer_domain();
  thin_strips_have_every_boundary_property();
  graded_spacing_spans_more_than_60_to_1();
  aq_model *bulge = bulge_model();
  a_curve_bulging_over_an_edge_is_refused_at_its_line(bulge);
  the_same_curve_kept_above_the_edge_is_accepted(bulge);
  aq_model_destroy(bulge);
  printf("spacing ratios: mean in [%.3f, %.3f], edges in [%.3f, %.3f]\n", g_worst_mean_lo,
         g_worst_mean_hi, g_worst_min, g_worst_max);
  return aq_test_result("test_boundary");
}
