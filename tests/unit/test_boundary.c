/* test_boundary.c -- geometry analysis, discretisation and parity control on
 * fixed models: the spec's two-domain example (built directly and parsed),
 * a 6x6 grid of domains, touching zones, a domain with holes, a thin strip,
 * strongly graded spacing, a curve that bulges over an edge, and two big
 * inputs: a closed curve of 5,000 points and a 20x20 grid of domains. */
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

/* ---- shared properties --------------------------------------------------------- */

static double g_worst_mean_lo = 1e9, g_worst_mean_hi = 0, g_worst_min = 1e9, g_worst_max = 0;

/* Everything that must hold for a parity-controlled boundary. */
static void check_props(const aq_boundary *b, const char *what) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_boundary_check(b, 1, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: check: %s", what, d.msg);
  for (int32_t dm = 0; dm < b->ndomains; dm++)
    AQ_CHECK_MSG(aq_boundary_domain_edges(b, dm) % 2 == 0, "%s: domain %d odd", what, dm);
  /* interface nodes are the same node indices in both domains */
  int bad = aq_bnd_test_unshared_interface_nodes(b);
  AQ_CHECK_MSG(bad == 0, "%s: %d interface nodes not shared", what, bad);
  aq_spacing_stats ss = aq_boundary_spacing_stats(b);
  AQ_CHECK_MSG(ss.mean >= 0.85 && ss.mean <= 1.2, "%s: mean spacing ratio %g", what, ss.mean);
  AQ_CHECK_MSG(ss.min >= 0.5 && ss.max <= 2.0, "%s: spacing ratio in [%g, %g]", what, ss.min, ss.max);
  g_worst_mean_lo = fmin(g_worst_mean_lo, ss.mean);
  g_worst_mean_hi = fmax(g_worst_mean_hi, ss.mean);
  g_worst_min = fmin(g_worst_min, ss.min);
  g_worst_max = fmax(g_worst_max, ss.max);
}

static int32_t parity_total(const aq_boundary *b) {
  int32_t t = 0;
  for (int32_t s = 0; s < b->nsegs; s++) t += b->seg_parity_points[s];
  return t;
}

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

static void test_spec(void) {
  aq_model *m = spec_model();
  aq_boundary *b = NULL, *b0 = NULL;
  aq_diag d;
  aq_boundary_opts off = aq_boundary_opts_default();
  off.parity_control = 0;
  AQ_CHECK(aq_boundary_build(m, &off, &b0, &d) == AQ_OK);
  AQ_CHECK(aq_boundary_build(m, NULL, &b, &d) == AQ_OK);
  if (!b || !b0) return;
  AQ_CHECK(aq_boundary_check(b0, 0, &d) == AQ_OK);
  check_props(b, "spec example");
  AQ_CHECK(b->nloops == 3 && b->ndomains == 2);
  AQ_CHECK(b->nchar == 0);
  AQ_CHECK(b->nsegs == 5); /* the closed curve + 4 straight edges */
  int ncurved = 0;
  for (int32_t s = 0; s < b->nsegs; s++) ncurved += b->seg_curved[s];
  AQ_CHECK(ncurved == 1);
  AQ_CHECK(b->loop_kind[0] == AQ_LOOP_COMMON1);
  AQ_CHECK(b->loop_kind[1] == AQ_LOOP_COMMON2);
  AQ_CHECK(b->loop_kind[2] == AQ_LOOP_COMMON2);
  int32_t n1 = b->loop_start[1] - b->loop_start[0], n2 = b->loop_start[2] - b->loop_start[1];
  int32_t n3 = b->loop_start[3] - b->loop_start[2];
  int32_t m1 = b0->loop_start[1] - b0->loop_start[0], m2 = b0->loop_start[2] - b0->loop_start[1];
  printf("spec example: loops L1 %d, L2 %d, B %d edges (without parity control %d, %d); "
         "domain A %d, B %d; parity points %d (L1 %d, L2 %d)\n",
         n1, n2, n3, m1, m2, aq_boundary_domain_edges(b, 0), aq_boundary_domain_edges(b, 1),
         parity_total(b), b->loop_parity_points[0], b->loop_parity_points[1]);
  AQ_CHECK(n2 == n3);
  AQ_CHECK(n1 % 2 == 0 && n2 % 2 == 0);
  AQ_CHECK(n1 - m1 == b->loop_parity_points[0] && n2 - m2 == b->loop_parity_points[1]);
  AQ_CHECK(b->loop_parity_points[1] == b->loop_parity_points[2]);
  /* the hole loop of A and the loop of B have the same nodes, reversed */
  int same = 1;
  for (int32_t k = 0; k < n2; k++) {
    int32_t va = b->loop_nodes[b->loop_start[1] + k];
    int found = 0;
    for (int32_t j = 0; j < n3; j++) found |= b->loop_nodes[b->loop_start[2] + j] == va;
    same &= found;
  }
  AQ_CHECK(same);
  /* every node of the curved outline lies on the curve (check) and on the
   * outline loop; node kinds */
  int fixed = 0, curvek = 0, linek = 0;
  for (int32_t v = 0; v < b->nnodes; v++) {
    fixed += b->kind[v] == AQ_NODE_FIXED;
    curvek += b->kind[v] == AQ_NODE_CURVE;
    linek += b->kind[v] == AQ_NODE_LINE;
  }
  AQ_CHECK(fixed == 12);
  AQ_CHECK(curvek == n1 - 8 && linek == n2 - 4);
  /* eval/spacing_at work inside a segment's range */
  for (int32_t s = 0; s < b->nsegs; s++) {
    int32_t k0 = b->seg_node_start[s], k1 = b->seg_node_start[s + 1];
    double ua = b->u[b->seg_nodes[k0 + 1]], ub = b->u[b->seg_nodes[k1 - 2]];
    double xy[2];
    aq_boundary_eval(b, s, 0.5 * (ua + ub), xy);
    double h = aq_boundary_spacing_at(b, s, 0.5 * (ua + ub));
    AQ_CHECK(h >= 0.35 - 1e-12 && h <= 0.6 + 1e-12);
    AQ_CHECK(fabs(xy[0]) < 8 && fabs(xy[1]) < 5);
  }
  /* the checker catches broken boundaries */
  {
    int32_t t = b->edge[0];
    b->edge[0] = b->edge[1];
    b->edge[1] = t;
    AQ_CHECK(aq_boundary_check(b, 1, &d) != AQ_OK);
    b->edge[1] = b->edge[0];
    b->edge[0] = t;
    AQ_CHECK(aq_boundary_check(b, 1, &d) == AQ_OK);
    int32_t ie = -1;
    for (int32_t e = 0; e < b->nedges && ie < 0; e++) if (b->edge_right[e] >= 0) ie = e;
    b->edge_right[ie] = -1;
    AQ_CHECK(aq_boundary_check(b, 1, &d) != AQ_OK);
    b->edge_right[ie] = 1;
    int32_t lv = -1;
    for (int32_t v = 0; v < b->nnodes && lv < 0; v++) if (b->kind[v] == AQ_NODE_LINE) lv = v;
    b->xy[2 * lv] += 0.01;
    AQ_CHECK(aq_boundary_check(b, 1, &d) != AQ_OK);
    b->xy[2 * lv] -= 0.01;
    AQ_CHECK(aq_boundary_check(b, 1, &d) == AQ_OK);
    AQ_CHECK(aq_boundary_check(b0, 1, &d) != AQ_OK); /* L1 is odd without parity control */
  }
  /* the parsed model gives the same boundary */
  aq_model *mp = NULL;
  if (aq_randmodel_parse(spec_text, &mp, &d) == AQ_OK) {
    aq_boundary *bp = NULL;
    AQ_CHECK(aq_boundary_build(mp, NULL, &bp, &d) == AQ_OK);
    if (bp) {
      AQ_CHECK(bp->nnodes == b->nnodes && bp->nedges == b->nedges);
      check_props(bp, "spec example (parsed)");
    }
    aq_boundary_destroy(bp);
    aq_model_destroy(mp);
  } else {
    AQ_CHECK_MSG(0, "spec example does not parse: %s", d.msg);
  }
  aq_boundary_destroy(b);
  aq_boundary_destroy(b0);
  aq_model_destroy(m);
}

/* ---- fixed layouts ------------------------------------------------------------------------ */

static void test_grid(void) {
  char *t = aq_randmodel_grid(7, 6, 6);
  aq_boundary *b = build_text(t, "grid 6x6");
  free(t);
  if (!b) return;
  AQ_CHECK(b->ndomains == 36);
  AQ_CHECK(b->nchar == 25 + 20); /* interior (4 edges) + border (3 edges) points */
  AQ_CHECK(b->nsegs == 84);
  int special = 0, c3 = 0;
  for (int32_t l = 0; l < b->nloops; l++) {
    special += b->loop_kind[l] == AQ_LOOP_SPECIAL;
    c3 += b->loop_kind[l] == AQ_LOOP_COMMON3;
  }
  AQ_CHECK(special == 16 && c3 == 20);
  printf("grid 6x6: %d nodes, %d edges, %d parity points\n", b->nnodes, b->nedges, parity_total(b));
  aq_boundary_destroy(b);
  for (uint64_t seed = 1; seed <= 10; seed++) {
    t = aq_randmodel_grid(seed, 1 + (int)(seed % 7), 1 + (int)((seed * 3) % 5));
    b = build_text(t, "grid");
    free(t);
    aq_boundary_destroy(b);
  }
}

static void test_touching(void) {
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

static void test_holes(void) {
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

static void test_strip_graded(void) {
  for (uint64_t seed = 1; seed <= 4; seed++) {
    char *t = aq_randmodel_strip(seed);
    aq_boundary *b = build_text(t, "thin strip");
    free(t);
    aq_boundary_destroy(b);
    t = aq_randmodel_graded(seed);
    b = build_text(t, "graded");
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

/* A curve whose spline dips below the straight bottom edge: refused. */
static void test_bulge(void) {
  const double pts[] = {0, 0, 0.3, 10, 0, 0.3, 10, 3, 0.3, 6, 0.05, 0.3, 4, 0.05, 0.3, 0, 3, 0.3};
  aq_model *m = tb_new(6, pts);
  int c[] = {3, 4, 5, 6};
  tb_curve(m, c, 4, 42);
  tb_domain(m, "A");
  int l[] = {1, 2, 3, 4, 5, 6};
  tb_loop(m, l, 6);
  aq_boundary *b = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_ERR_GEOMETRY && d.line == 42 && b == NULL && strstr(d.msg, "crosses"),
               "bulge: status %d line %d: %s", st, d.line, d.msg);
  /* the same outline with the dip kept above the bottom edge is accepted */
  m->point_xy[2 * 3 + 1] = m->point_xy[2 * 4 + 1] = 1.5;
  st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "no bulge: %s", d.msg);
  if (b) check_props(b, "no bulge");
  aq_boundary_destroy(b);
  aq_model_destroy(m);
}

/* A closed curve of 5,000 points with the spacing equal to the point
 * distance: one boundary edge per model edge, all nodes on the spline, the
 * spacing field read back at every edge midpoint. */
static void test_long_curve(void) {
  enum { N = 5000 };
  double *xyh = malloc(sizeof(double) * 3 * N);
  int *ids = malloc(sizeof(int) * (N + 1));
  if (!xyh || !ids) abort();
  double R = 500.0, h = 2.0 * 3.14159265358979323846 * R / N;
  for (int i = 0; i < N; i++) {
    double t = 2.0 * 3.14159265358979323846 * i / N, r = R * (1.0 + 0.05 * sin(7.0 * t));
    xyh[3 * i] = r * cos(t);
    xyh[3 * i + 1] = r * sin(t);
    xyh[3 * i + 2] = h;
    ids[i] = i + 1;
  }
  ids[N] = 1;
  aq_model *m = tb_new(N, xyh);
  tb_curve(m, ids, N + 1, 7);
  tb_domain(m, "A");
  tb_loop(m, ids, N);
  aq_boundary *b = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_boundary_build(m, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "long curve: %s", d.msg);
  if (b) {
    check_props(b, "long curve");
    AQ_CHECK(b->nsegs == 1 && b->seg_curved[0]);
    AQ_CHECK_MSG(b->nedges == N, "long curve: %d edges", b->nedges);
    AQ_CHECK(b->nnodes == N);
    /* aq_boundary_spacing_at at every edge midpoint: the constant spacing */
    aq_spacing_stats ss = aq_boundary_spacing_stats(b);
    /* edges follow the local point distance, which the wobble makes differ
     * from the mean distance h by up to about 10 % */
    AQ_CHECK_MSG(ss.min > 0.9 && ss.max < 1.12, "long curve: edge/spacing ratios in [%g, %g]", ss.min, ss.max);
    printf("long curve: %d nodes, ratio range [%.6f, %.6f]\n", b->nnodes, ss.min, ss.max);
  }
  aq_boundary_destroy(b);
  aq_model_destroy(m);
  free(xyh);
  free(ids);
}

/* A 20x20 grid of domains: characteristic points everywhere, parity holds. */
static void test_big_grid(void) {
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

/* The tuning header gives the cone as a cosine literal beside its angle in
 * degrees: the literal must be exactly the double of that cosine. */
static void test_tuning_degrees(void) {
  const double pi = 3.14159265358979323846;
  AQ_CHECK(cos(AQ_FS_CONE_DEG * pi / 180.0) == AQ_FS_CONE);
}

int main(void) {
  test_tuning_degrees();
  test_spec();
  test_long_curve();
  test_big_grid();
  test_grid();
  test_touching();
  test_holes();
  test_strip_graded();
  test_bulge();
  printf("spacing ratios: mean in [%.3f, %.3f], edges in [%.3f, %.3f]\n", g_worst_mean_lo,
         g_worst_mean_hi, g_worst_min, g_worst_max);
  return aq_test_result("test_boundary");
}
