/* test_quad.c -- the complete triangle-to-quad conversion, as a list of
 * properties (one test function each): on synthetic triangle meshes
 * (fixtures) and on the whole 2D pipeline over the examples and random
 * models.  Every mesh is converted once; the properties are then checked
 * over what the conversions recorded.  The quality targets are those of
 * aq_quad_tuning.h.
 *
 * Usage: test_quad [--sweep] [--shard K N] [--seed N] [--only NAME] [--verbose]
 *   --sweep    the wide sweep: 200 polar models instead of 12 (ctest label
 *              sweep, in four shards; the default run is label quick)
 *   --shard K N  only the random models i with i % N == K (the fixtures,
 *              the examples and the benchmark model in shard 0)
 *   --seed N   another range of random seeds (wider sweeps by hand)
 *   --only N   only random model N (e.g. rand17), for debugging
 *   --verbose  per-model figures and the worst corners */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad.h"
#include "aq_quad_tuning.h"
#include "aq_randmodel.h"
#include "aq_tri.h"
#include "aq_quad_test.h"
#include "aq_test.h"
#include "aq_trimesh_fixture.h"

typedef struct edge_rec {
  int32_t a, b, e;
} edge_rec;

static int cmp_edge(const void *p, const void *q) {
  const edge_rec *x = p, *y = q;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  if (x->b != y->b) return x->b < y->b ? -1 : 1;
  return 0;
}

static double orient(const double *a, const double *b, const double *c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Structural checks of an all-quad mesh: orientation of every corner,
 * edge use (<= 2, opposite directions, same or different domain), edges
 * used once on the outer rectangle, interface edges between their two
 * domains only along cut lines. */
typedef struct mesh_faults {
  int tris_left, bad_orient, bad_use, bad_dir, bad_once, outside, off_segment, fixed_moved;
} mesh_faults;

static void check_mesh(const aq_mesh2d *m, const aq_trifix_opts *o, mesh_faults *f) {
  int32_t ne = m->nelems;
  edge_rec *ed = malloc(sizeof *ed * 4 * (size_t)ne + 1);
  int bad_orient = 0, bad_tri = 0;
  if (!ed) {
    f->bad_use = -1; /* (reported as a fault) */
    return;
  }
  for (int32_t e = 0; e < ne; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[3] < 0) {
      bad_tri++;
      continue;
    }
    for (int j = 0; j < 4; j++)
      if (orient(m->xy + 2 * q[(j + 3) & 3], m->xy + 2 * q[j], m->xy + 2 * q[(j + 1) & 3]) <= 0)
        bad_orient++;
    for (int j = 0; j < 4; j++) {
      int32_t a = q[j], b = q[(j + 1) & 3];
      ed[4 * e + j].a = a < b ? a : b;
      ed[4 * e + j].b = a < b ? b : a;
      ed[4 * e + j].e = (a < b ? 1 : -1) * (e + 1);
    }
  }
  f->tris_left = bad_tri;
  f->bad_orient = bad_orient;
  if (bad_tri) {
    free(ed);
    return;
  }
  qsort(ed, 4 * (size_t)ne, sizeof *ed, cmp_edge);
  int bad_use = 0, bad_once = 0, bad_dir = 0;
  double eps = 1e-9 * (o->w + o->h);
  for (size_t i = 0; i < 4 * (size_t)ne;) {
    size_t j = i;
    while (j < 4 * (size_t)ne && ed[j].a == ed[i].a && ed[j].b == ed[i].b) j++;
    size_t use = j - i;
    if (use > 2) bad_use++;
    if (use == 2 && (ed[i].e > 0) == (ed[i + 1].e > 0)) bad_dir++;
    if (use == 1) {
      const double *p = m->xy + 2 * ed[i].a, *q = m->xy + 2 * ed[i].b;
      int on = (fabs(p[0]) < eps && fabs(q[0]) < eps) ||
               (fabs(p[0] - o->w) < eps && fabs(q[0] - o->w) < eps) ||
               (fabs(p[1]) < eps && fabs(q[1]) < eps) ||
               (fabs(p[1] - o->h) < eps && fabs(q[1] - o->h) < eps);
      if (!on) bad_once++;
    }
    i = j;
  }
  f->bad_use = bad_use;
  f->bad_dir = bad_dir;
  f->bad_once = bad_once;
  free(ed);
}

/* Every node of every element of domain d lies in d's rectangle. */
static int nodes_outside_domains(const aq_mesh2d *m, const aq_trifix_opts *o) {
  double dx = o->w / o->nx, dy = o->h / o->ny;
  double xs[10], ys[10];
  int nxs = 0, nys = 0;
  xs[nxs++] = 0;
  for (int k = 0; k < o->ncx; k++) xs[nxs++] = o->cx[k] * dx;
  xs[nxs++] = o->w;
  ys[nys++] = 0;
  for (int k = 0; k < o->ncy; k++) ys[nys++] = o->cy[k] * dy;
  ys[nys++] = o->h;
  for (int i = 0; i < nxs && o->grade != 0.0; i++)
    xs[i] = o->w * (exp(o->grade * xs[i] / o->w) - 1.0) / (exp(o->grade) - 1.0);
  int bad = 0;
  double eps = 1e-9 * (o->w + o->h);
  for (int32_t e = 0; e < m->nelems; e++) {
    int d = m->elem_domain[e], ix = d % (o->ncx + 1), iy = d / (o->ncx + 1);
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < 0) continue;
      double x = m->xy[2 * v], y = m->xy[2 * v + 1];
      if (x < xs[ix] - eps || x > xs[ix + 1] + eps || y < ys[iy] - eps || y > ys[iy + 1] + eps) bad++;
    }
  }
  return bad;
}

/* ---- options ------------------------------------------------------------ */

typedef struct run_opts {
  int npolar;     /* polar models: 12, 200 with --sweep                 */
  uint64_t seed0; /* first seed of each family (--seed)                 */
  const char *only; /* --only: that random model alone                  */
  int verbose;
  int shard, nshards; /* --shard K N                                     */
} run_opts;

static int parse_args(int argc, char **argv, run_opts *ro) {
  ro->npolar = 12;
  ro->seed0 = 1000;
  ro->only = NULL;
  ro->verbose = 0;
  ro->shard = 0;
  ro->nshards = 1;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--sweep") == 0) ro->npolar = 200;
    else if (strcmp(argv[i], "--verbose") == 0) ro->verbose = 1;
    else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc) ro->seed0 = strtoull(argv[++i], NULL, 10);
    else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc) ro->only = argv[++i];
    else if (strcmp(argv[i], "--shard") == 0 && i + 2 < argc) {
      ro->shard = atoi(argv[++i]);
      ro->nshards = atoi(argv[++i]);
      if (ro->nshards < 1 || ro->shard < 0 || ro->shard >= ro->nshards) return 0;
    }
    else {
      fprintf(stderr, "usage: %s [--sweep] [--shard K N] [--seed N] [--only NAME] [--verbose]\n",
              argv[0]);
      return 0;
    }
  }
  return 1;
}

/* ---- fixtures: synthetic triangle meshes, converted once --------------- */

typedef struct fixture {
  const char *name;
  aq_trifix_opts o;
  int one_row;          /* a one-row strip: only the two interior nodes the
                         * template adds, so any irregular share         */
  aq_status s;
  char msg[1280];
  mesh_faults f;
  int32_t nt0, nn0, stat_tris, stat_quads, stat_left, nelems;
  aq_quad_stats all;
  double grow;
} fixture;

enum { NFIX = 8 };

static void fixture_opts(fixture *fx) {
  const double h = 0.8660254037844386; /* equilateral rows */
  aq_trifix_opts o;
  o = aq_trifix_opts_default();
  o.nx = 24, o.ny = 24, o.w = 24, o.h = 24 * h, o.jitter = 0.15;
  fx[0] = (fixture){.name = "equi", .o = o};
  o = aq_trifix_opts_default();
  o.kind = AQ_TRIFIX_RIGHT, o.nx = 24, o.ny = 24, o.w = 24, o.h = 24, o.jitter = 0.1, o.seed = 7;
  fx[1] = (fixture){.name = "right", .o = o};
  o = aq_trifix_opts_default();
  o.nx = 36, o.ny = 36, o.w = 36, o.h = 36 * h, o.jitter = 0.15, o.seed = 3;
  o.ncx = 2, o.cx[0] = 12, o.cx[1] = 24, o.ncy = 2, o.cy[0] = 12, o.cy[1] = 24;
  fx[2] = (fixture){.name = "multi9", .o = o};
  o = aq_trifix_opts_default();
  o.kind = AQ_TRIFIX_RIGHT, o.nx = 30, o.ny = 20, o.w = 30, o.h = 20, o.jitter = 0.1, o.seed = 11;
  o.ncx = 1, o.cx[0] = 10, o.ncy = 1, o.cy[0] = 7, o.extra_bottom = 1;
  fx[3] = (fixture){.name = "right-multi", .o = o};
  o = aq_trifix_opts_default();
  o.nx = 15, o.ny = 15, o.w = 15, o.h = 15 * h, o.jitter = 0.1, o.seed = 5;
  fx[4] = (fixture){.name = "odd", .o = o};
  o = aq_trifix_opts_default();
  o.nx = 80, o.ny = 1, o.w = 80, o.h = h, o.jitter = 0.0;
  fx[5] = (fixture){.name = "strip1", .o = o, .one_row = 1};
  o = aq_trifix_opts_default();
  o.kind = AQ_TRIFIX_RIGHT, o.nx = 80, o.ny = 3, o.w = 80, o.h = 3, o.jitter = 0.1, o.seed = 9;
  fx[6] = (fixture){.name = "strip3", .o = o};
  o = aq_trifix_opts_default();
  o.nx = 40, o.ny = 20, o.w = 40, o.h = 20 * h, o.jitter = 0.1, o.grade = 1.5;
  o.ncy = 1, o.cy[0] = 9;
  fx[7] = (fixture){.name = "graded", .o = o};
}

/* Convert fixture fx and record what the properties look at. */
static void convert_fixture(fixture *fx) {
  aq_mesh2d *m = NULL;
  aq_boundary *b = NULL;
  const aq_trifix_opts *o = &fx->o;
  fx->s = aq_trifix_build(o, &m, &b);
  snprintf(fx->msg, sizeof fx->msg, "fixture not built");
  if (fx->s != AQ_OK || !m) return;
  fx->nn0 = m->nnodes;
  fx->nt0 = m->nelems;
  int32_t nb0 = m->nbnodes;
  double *xy0 = malloc(sizeof(double) * 2 * (size_t)nb0 + 1);
  aq_quad_stats *st = calloc((size_t)m->ndomains + 1, sizeof *st);
  if (xy0) memcpy(xy0, m->xy, sizeof(double) * 2 * (size_t)nb0);
  aq_diag d;
  aq_diag_clear(&d);
  fx->s = xy0 && st ? aq_quad_convert(m, b, NULL, st, &d) : AQ_ERR_NOMEM;
  snprintf(fx->msg, sizeof fx->msg, "%s: %s", aq_strerror(fx->s), d.msg);
  if (fx->s == AQ_OK) {
    check_mesh(m, o, &fx->f);
    fx->f.outside = nodes_outside_domains(m, o);
    for (int32_t v = 0; v < m->nnodes; v++) {
      int k = m->node_kind[v];
      if ((k == AQ_NODE_LINE || k == AQ_NODE_CURVE) && m->node_seg[v] >= 0) {
        double p[2];
        aq_boundary_eval(b, m->node_seg[v], m->node_u[v], p);
        if (hypot(p[0] - m->xy[2 * v], p[1] - m->xy[2 * v + 1]) > 1e-9 * (o->w + o->h)) fx->f.off_segment++;
      }
      if (v < nb0 && k == AQ_NODE_FIXED &&
          (m->xy[2 * v] != xy0[2 * v] || m->xy[2 * v + 1] != xy0[2 * v + 1]))
        fx->f.fixed_moved++;
    }
    for (int32_t i = 0; i < m->ndomains; i++) {
      fx->stat_tris += st[i].triangles;
      fx->stat_quads += st[i].quads;
      fx->stat_left += st[i].triangles_left;
    }
    fx->nelems = m->nelems;
    aq_quad_quality(m, -1, &fx->all);
    fx->grow = (double)m->nnodes / fx->nn0 - 1.0;
    printf("%-14s tri %6d quads %6d | sj min %.3f mean %.3f >=.5 %.4f maxang %.1f irr %.3f "
           "nodes %+.2f%%\n", fx->name, fx->nt0, fx->nelems, fx->all.sj_min, fx->all.sj_mean,
           fx->all.sj_ge_0_5, fx->all.max_angle_deg, fx->all.irregular_share, 100.0 * fx->grow);
  }
  free(st);
  free(xy0);
  aq_mesh2d_destroy(m);
  aq_trifix_boundary_free(b);
}

static void test_every_fixture_converts(const fixture *fx) {
  for (int i = 0; i < NFIX; i++) AQ_CHECK_MSG(fx[i].s == AQ_OK, "%s: %s", fx[i].name, fx[i].msg);
}

static void test_fixtures_leave_no_triangle(const fixture *fx) {
  for (int i = 0; i < NFIX; i++) {
    AQ_CHECK_MSG(fx[i].f.tris_left == 0, "%s: %d triangles left", fx[i].name, fx[i].f.tris_left);
    AQ_CHECK_MSG(fx[i].stat_left == 0, "%s: stats count %d triangles left", fx[i].name, fx[i].stat_left);
  }
}

static void test_fixture_quads_are_convex_and_conforming(const fixture *fx) {
  for (int i = 0; i < NFIX; i++) {
    const mesh_faults *f = &fx[i].f;
    const char *n = fx[i].name;
    AQ_CHECK_MSG(f->bad_orient == 0, "%s: %d non-positive corners", n, f->bad_orient);
    AQ_CHECK_MSG(f->bad_use == 0, "%s: %d edges used more than twice", n, f->bad_use);
    AQ_CHECK_MSG(f->bad_dir == 0, "%s: %d shared edges with equal direction", n, f->bad_dir);
    AQ_CHECK_MSG(f->bad_once == 0, "%s: %d open edges inside the rectangle", n, f->bad_once);
  }
}

static void test_fixture_elements_stay_in_their_domain(const fixture *fx) {
  for (int i = 0; i < NFIX; i++)
    AQ_CHECK_MSG(fx[i].f.outside == 0, "%s: %d element nodes outside their domain", fx[i].name,
                 fx[i].f.outside);
}

static void test_fixture_boundary_nodes_stay_on_their_segments(const fixture *fx) {
  for (int i = 0; i < NFIX; i++)
    AQ_CHECK_MSG(fx[i].f.off_segment == 0, "%s: %d boundary nodes off their segment", fx[i].name,
                 fx[i].f.off_segment);
}

static void test_fixture_fixed_nodes_stay_put(const fixture *fx) {
  for (int i = 0; i < NFIX; i++)
    AQ_CHECK_MSG(fx[i].f.fixed_moved == 0, "%s: %d fixed nodes moved", fx[i].name, fx[i].f.fixed_moved);
}

static void test_fixture_stats_count_every_element(const fixture *fx) {
  for (int i = 0; i < NFIX; i++) {
    if (fx[i].s != AQ_OK) continue;
    AQ_CHECK_MSG(fx[i].stat_tris == fx[i].nt0, "%s: stats count %d triangles of %d", fx[i].name,
                 fx[i].stat_tris, fx[i].nt0);
    AQ_CHECK_MSG(fx[i].stat_quads == fx[i].nelems, "%s: stats count %d quads of %d", fx[i].name,
                 fx[i].stat_quads, fx[i].nelems);
  }
}

static void test_fixtures_meet_quality_targets(const fixture *fx) {
  for (int i = 0; i < NFIX; i++) {
    if (fx[i].s != AQ_OK) continue;
    const aq_quad_stats *a = &fx[i].all;
    const char *n = fx[i].name;
    double irr = fx[i].one_row ? 1.0 : AQ_QUAD_TARGET_IRREGULAR;
    AQ_CHECK_MSG(a->sj_min >= AQ_QUAD_TARGET_SJ_MIN, "%s: sj_min %.3f", n, a->sj_min);
    AQ_CHECK_MSG(a->sj_mean >= AQ_QUAD_TARGET_SJ_MEAN, "%s: sj_mean %.3f", n, a->sj_mean);
    AQ_CHECK_MSG(a->sj_ge_0_5 >= AQ_QUAD_TARGET_GOOD_SHARE, "%s: share %.3f", n, a->sj_ge_0_5);
    AQ_CHECK_MSG(a->irregular_share <= irr, "%s: irregular %.3f", n, a->irregular_share);
    AQ_CHECK_MSG(a->max_angle_deg <= AQ_QUAD_TARGET_MAX_ANGLE, "%s: max angle %.1f", n, a->max_angle_deg);
    AQ_CHECK_MSG(fx[i].grow <= AQ_QUAD_TARGET_NODE_GROWTH, "%s: node growth %.3f", n, fx[i].grow);
  }
}

/* An inner domain with an odd triangle count cannot be converted: the
 * error names it. */
static void test_odd_inner_domain_is_refused_naming_it(void) {
  aq_mesh2d *m = NULL;
  aq_boundary *b = NULL;
  aq_trifix_opts o = aq_trifix_opts_default();
  o.nx = 24, o.ny = 23, o.w = 24, o.h = 23 * 0.8660254037844386, o.seed = 2;
  o.ncx = 2, o.cx[0] = 8, o.cx[1] = 16, o.ncy = 2, o.cy[0] = 8, o.cy[1] = 15;
  AQ_CHECK(aq_trifix_build(&o, &m, &b) == AQ_OK);
  if (!m) return;
  AQ_CHECK(aq_mesh2d_count_tris(m, 4) % 2 == 1);
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_quad_convert(m, b, NULL, NULL, &d);
  AQ_CHECK(s == AQ_ERR_QUAD);
  AQ_CHECK_MSG(strstr(d.msg, "domain 4") != NULL, "message: %s", d.msg);
  aq_mesh2d_destroy(m);
  aq_trifix_boundary_free(b);
}

/* ---- the whole pipeline: model -> boundary -> triangles -> quads -------- */

typedef struct pipe_sum {
  int runs, ok, quad_err, nq, fail;
  int over_irr, over_grow; /* models above the irregular and growth targets */
  int parse_bad, err_bad, check_bad, off_bad, sj_bad; /* models with that fault */
  double sj_min, sj_mean_min, ge05_min, irr_max, ang_max, grow_max, sum_mean;
  double last_grow; /* node growth of the last model run (0 if it did not convert) */
} pipe_sum;

/* Where the corners under AQ_QUAD_TARGET_SJ_MIN are (--verbose). */
static void print_poor_corners(const aq_mesh2d *m) {
  const double *x = m->xy;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    for (int j = 0; j < 4; j++) {
      const double *pa = x + 2 * q[(j + 3) & 3], *pb = x + 2 * q[j], *pc = x + 2 * q[(j + 1) & 3];
      double ux = pc[0] - pb[0], uy = pc[1] - pb[1], vx = pa[0] - pb[0], vy = pa[1] - pb[1];
      double cr = (ux * vy - uy * vx) / sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
      if (cr >= AQ_QUAD_TARGET_SJ_MIN) continue;
      int val = 0;
      for (int32_t f = 0; f < m->nelems; f++)
        for (int l = 0; l < 4; l++) val += m->conn[4 * f + l] == q[j];
      printf("  poor corner: quad %d node %d kind %d valence %d at (%.3f, %.3f) sj %.3f %s\n",
             (int)e, (int)q[j], (int)m->node_kind[q[j]], val, pb[0], pb[1], cr,
             ux * vx + uy * vy < 0 ? "obtuse" : "acute");
    }
  }
}

/* A converted mesh's faults and figures, into ps. */
static void record_quads(const char *name, const aq_mesh2d *m, const aq_boundary *b,
                         const aq_quad_stats *st, int32_t nn0, const run_opts *ro, pipe_sum *ps) {
  int32_t tp = 0;
  for (int32_t i = 0; i < m->ndomains; i++) tp += st[i].template_points;
  aq_diag d;
  aq_diag_clear(&d);
  /* template points split outer boundary edges: check those meshes
   * without the boundary's edge list */
  if (aq_mesh2d_check(m, tp ? NULL : b, AQ_CHECK_ALLQUAD, &d) != AQ_OK) {
    fprintf(stderr, "%s: check: %s\n", name, d.msg);
    ps->check_bad++;
  }
  int off = 0;
  for (int32_t v = 0; v < m->nnodes; v++) {
    int k = m->node_kind[v];
    if ((k == AQ_NODE_LINE || k == AQ_NODE_CURVE) && m->node_seg[v] >= 0) {
      double p[2];
      aq_boundary_eval(b, m->node_seg[v], m->node_u[v], p);
      double tol = 1e-9 * (1.0 + fabs(p[0]) + fabs(p[1]));
      if (hypot(p[0] - m->xy[2 * v], p[1] - m->xy[2 * v + 1]) > tol) off++;
    }
  }
  if (off) fprintf(stderr, "%s: %d boundary nodes off their segment\n", name, off);
  ps->off_bad += off > 0;
  aq_quad_stats all;
  aq_quad_quality(m, -1, &all);
  double grow = (double)m->nnodes / nn0 - 1.0;
  ps->ok++;
  ps->nq += all.quads;
  ps->sum_mean += all.sj_mean * all.quads;
  if (ps->ok == 1 || all.sj_min < ps->sj_min) ps->sj_min = all.sj_min;
  if (ps->ok == 1 || all.sj_mean < ps->sj_mean_min) ps->sj_mean_min = all.sj_mean;
  if (ps->ok == 1 || all.sj_ge_0_5 < ps->ge05_min) ps->ge05_min = all.sj_ge_0_5;
  if (all.irregular_share > ps->irr_max) ps->irr_max = all.irregular_share;
  if (all.max_angle_deg > ps->ang_max) ps->ang_max = all.max_angle_deg;
  if (grow > ps->grow_max) ps->grow_max = grow;
  ps->over_irr += all.irregular_share > AQ_QUAD_TARGET_IRREGULAR;
  ps->over_grow += grow > AQ_QUAD_TARGET_NODE_GROWTH;
  ps->last_grow = grow;
  if (!(all.sj_min > 0.0)) fprintf(stderr, "%s: sj_min %.3f\n", name, all.sj_min);
  ps->sj_bad += !(all.sj_min > 0.0);
  if (ro->verbose && all.sj_min < AQ_QUAD_TARGET_SJ_MIN) print_poor_corners(m);
  if (ro->verbose)
    printf("%-14s tri-nodes %6d quads %6d | sj min %.3f mean %.3f >=.5 %.4f maxang %.1f irr %.3f "
           "nodes %+.2f%%\n", name, nn0, all.quads, all.sj_min, all.sj_mean, all.sj_ge_0_5,
           all.max_angle_deg, all.irregular_share, 100.0 * grow);
}

/* Run the whole 2D pipeline on a model text and record the result: with
 * parity control every domain must convert; without it, a failure must
 * be AQ_ERR_QUAD naming a domain. */
static void run_model(const char *name, const char *text, int parity, int square,
                      const run_opts *ro, pipe_sum *ps) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_model_parse(text, name, &mod, &d);
  if (s != AQ_OK) {
    fprintf(stderr, "%s: parse: %s\n", name, d.msg);
    ps->parse_bad++;
    return;
  }
  aq_boundary_opts bo = aq_boundary_opts_default();
  bo.parity_control = parity;
  s = aq_boundary_build(mod, &bo, &b, &d);
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = square;
  if (s == AQ_OK) s = aq_tri_mesh(b, &to, &m, &d);
  if (s != AQ_OK) { /* not this stage's business: counted, not asserted */
    printf("%-14s skipped: earlier stage: %s\n", name, d.msg);
    aq_boundary_destroy(b);
    aq_model_destroy(mod);
    return;
  }
  ps->runs++;
  ps->last_grow = 0.0;
  int32_t nn0 = m->nnodes;
  aq_quad_stats *st = calloc((size_t)m->ndomains + 1, sizeof *st);
  aq_diag_clear(&d);
  s = st ? aq_quad_convert(m, b, NULL, st, &d) : AQ_ERR_NOMEM;
  if (parity && s != AQ_OK) {
    printf("%-14s FAILED: %s\n", name, d.msg);
    ps->fail++;
  }
  if (s != AQ_OK) {
    if (ro->verbose) printf("%-14s quad error: %s\n", name, d.msg);
    if (!(s == AQ_ERR_QUAD && strstr(d.msg, "domain ") != NULL)) {
      fprintf(stderr, "%s: %s: %s\n", name, aq_strerror(s), d.msg);
      ps->err_bad++;
    }
    ps->quad_err++;
  } else {
    record_quads(name, m, b, st, nn0, ro, ps);
  }
  free(st);
  aq_mesh2d_destroy(m);
  aq_boundary_destroy(b);
  aq_model_destroy(mod);
}

static void print_sum(const char *what, const pipe_sum *ps) {
  printf("%-22s runs %3d ok %3d quad-err %2d | sj min %.3f, worst mean %.3f, all mean %.3f, "
         "worst >=.5 %.4f, max angle %.1f, irr max %.3f (%d over %.2f), node growth max %.2f%% "
         "(%d over %.0f%%)\n",
         what, ps->runs, ps->ok, ps->quad_err, ps->sj_min, ps->sj_mean_min,
         ps->nq ? ps->sum_mean / ps->nq : 0.0, ps->ge05_min, ps->ang_max, ps->irr_max,
         ps->over_irr, AQ_QUAD_TARGET_IRREGULAR, 100.0 * ps->grow_max, ps->over_grow,
         100.0 * AQ_QUAD_TARGET_NODE_GROWTH);
}

/* The sets the pipeline properties are stated over. */
typedef struct pipe_sets {
  pipe_sum ex;    /* the examples (square points, parity control)          */
  pipe_sum rnd;   /* random models on the program's path (square points)   */
  pipe_sum equi;  /* every third, from near-equilateral triangles          */
  pipe_sum nopar; /* the same without parity control                       */
  double strip_grow; /* thin strips (family 3): the worst node growth      */
} pipe_sets;

/* The benchmark's model (bench/grid_model.py 3 1000 10): 3 x 3 square
 * domains, interior grid points where four domains meet. */
static void bench_grid_text(char *text, size_t cap) {
  int n = 3, len = snprintf(text, cap, "aqmesh 1\n");
  for (int j = 0; j <= n; j++)
    for (int i = 0; i <= n; i++)
      len += snprintf(text + len, cap - (size_t)len, "point %d %.6f %.6f 10\n", 1 + j * (n + 1) + i,
                      1000.0 * i / n, 1000.0 * j / n);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      int p0 = 1 + j * (n + 1) + i;
      len += snprintf(text + len, cap - (size_t)len, "domain d%d_%d material %d\nloop %d %d %d %d\n",
                      i, j, 1 + j * n + i, p0, p0 + 1, p0 + n + 2, p0 + n + 1);
    }
}

/* Every model of every set, converted once. */
static void run_pipeline(const run_opts *ro, pipe_sets *ps) {
  memset(ps, 0, sizeof *ps);
  /* (three_reaches_width needs the CLI's filling of wide reaches) */
  const char *examples[] = {"basin.aqm", "two_domains.aqm", "three_reaches.aqm"};
  int first = !ro->only && ro->shard == 0; /* (shard 0 runs the fixed models) */
  for (int i = 0; i < 3 && first; i++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", AQ_EXAMPLES_DIR, examples[i]);
    char *t = aq_test_read_file(path);
    AQ_CHECK_MSG(t != NULL, "cannot read %s", path);
    if (!t) continue;
    run_model(examples[i], t, 1, 1, ro, &ps->ex);
    free(t);
  }
  /* npolar polar models, one graded model (large), and 27 seeds of each
   * of the seven small families: over 200 models */
  int npolar = ro->npolar, nfam = 27;
  for (int i = 0; i < npolar + 1 + 7 * nfam; i++) {
    char name[64];
    snprintf(name, sizeof name, "rand%d", i);
    if ((ro->only && strcmp(ro->only, name) != 0) || i % ro->nshards != ro->shard) continue;
    int fam = i < npolar ? -1 : i == npolar ? 7 : (i - npolar - 1) / nfam;
    uint64_t seed = ro->seed0 + (uint64_t)(i < npolar ? i : i == npolar ? npolar + 5 : (i - npolar - 1) % nfam);
    char *t = aq_randmodel_family(fam, seed);
    if (!t) continue;
    /* the CLI's path (square points); every third model also from a
     * near-equilateral triangle mesh, with and without parity control
     * (graded: large, once) */
    ps->rnd.last_grow = 0.0;
    run_model(name, t, 1, 1, ro, &ps->rnd);
    if (fam == 3 && ps->rnd.last_grow > ps->strip_grow) ps->strip_grow = ps->rnd.last_grow;
    if (i % 3 == 0 && fam != 7) {
      run_model(name, t, 1, 0, ro, &ps->equi);
      run_model(name, t, 0, 0, ro, &ps->nopar);
    }
    free(t);
  }
  if (first) {
    char text[4096];
    bench_grid_text(text, sizeof text);
    run_model("bench-grid", text, 1, 1, ro, &ps->rnd);
    run_model("bench-grid-eq", text, 1, 0, ro, &ps->equi);
  }
  print_sum("examples", &ps->ex);
  print_sum("random models", &ps->rnd);
  print_sum("random, equilateral", &ps->equi);
  print_sum("random, no parity", &ps->nopar);
  printf("%-22s node growth max %.2f%%\n", "random, thin strips", 100.0 * ps->strip_grow);
}

static void test_every_model_parses(const pipe_sets *ps) {
  const pipe_sum *sets[] = {&ps->ex, &ps->rnd, &ps->equi, &ps->nopar};
  for (int k = 0; k < 4; k++) AQ_CHECK_MSG(sets[k]->parse_bad == 0, "%d models not parsed", sets[k]->parse_bad);
}

static void test_models_with_parity_control_all_convert(const pipe_sets *ps) {
  AQ_CHECK_MSG(ps->rnd.fail == 0, "%d of %d random models failed", ps->rnd.fail, ps->rnd.runs);
  AQ_CHECK_MSG(ps->equi.fail == 0, "%d of %d random models failed from equilateral triangles",
               ps->equi.fail, ps->equi.runs);
  AQ_CHECK_MSG(ps->ex.ok == ps->ex.runs, "%d of %d examples converted", ps->ex.ok, ps->ex.runs);
}

static void test_over_200_random_models_run(const pipe_sets *ps, const run_opts *ro) {
  if (!ro->only)
    AQ_CHECK_MSG(ps->rnd.runs >= 200 / ro->nshards, "only %d random models ran", ps->rnd.runs);
}

/* Without parity control a domain may be odd: then the error is
 * AQ_ERR_QUAD naming the domain, never another one. */
static void test_failures_name_a_domain(const pipe_sets *ps) {
  const pipe_sum *sets[] = {&ps->ex, &ps->rnd, &ps->equi, &ps->nopar};
  for (int k = 0; k < 4; k++)
    AQ_CHECK_MSG(sets[k]->err_bad == 0, "%d failures not naming a domain", sets[k]->err_bad);
}

static void test_converted_meshes_pass_the_all_quad_check(const pipe_sets *ps) {
  const pipe_sum *sets[] = {&ps->ex, &ps->rnd, &ps->equi, &ps->nopar};
  for (int k = 0; k < 4; k++) {
    AQ_CHECK_MSG(sets[k]->check_bad == 0, "%d meshes fail the all-quad check", sets[k]->check_bad);
    AQ_CHECK_MSG(sets[k]->sj_bad == 0, "%d meshes with a quad not convex", sets[k]->sj_bad);
  }
}

static void test_converted_boundary_nodes_stay_on_their_curves(const pipe_sets *ps) {
  const pipe_sum *sets[] = {&ps->ex, &ps->rnd, &ps->equi, &ps->nopar};
  for (int k = 0; k < 4; k++)
    AQ_CHECK_MSG(sets[k]->off_bad == 0, "%d meshes with boundary nodes off their curve", sets[k]->off_bad);
}

/* The quality targets over every mesh of a set (aq_quad_test_targets). */
static void check_targets(const char *what, const pipe_sum *ps) {
  const aq_quad_worst w = {ps->sj_min, ps->sj_mean_min, ps->ge05_min, ps->ang_max, ps->irr_max, ps->grow_max};
  aq_quad_test_targets(what, &w);
}

static void test_random_models_meet_quality_targets(const pipe_sets *ps) {
  check_targets("random models", &ps->rnd);
}

static void test_examples_meet_quality_targets(const pipe_sets *ps, const run_opts *ro) {
  if (!ro->only && ro->shard == 0) check_targets("examples", &ps->ex);
}

/* On the thin strips the leftover triangles lie far apart: outer-edge
 * templates instead of long split paths keep the node growth down. */
static void test_thin_strips_keep_node_growth_bounded(const pipe_sets *ps) {
  AQ_CHECK_MSG(ps->strip_grow <= AQ_QUAD_TARGET_NODE_GROWTH, "thin strips: node growth %.2f%% > %.0f%%",
               100.0 * ps->strip_grow, 100.0 * AQ_QUAD_TARGET_NODE_GROWTH);
}

int main(int argc, char **argv) {
  run_opts ro;
  if (!parse_args(argc, argv, &ro)) return 2;
  if (!ro.only && ro.shard == 0) {
    fixture fx[NFIX];
    fixture_opts(fx);
    for (int i = 0; i < NFIX; i++) convert_fixture(&fx[i]);
    test_every_fixture_converts(fx);
    test_fixtures_leave_no_triangle(fx);
    test_fixture_quads_are_convex_and_conforming(fx);
    test_fixture_elements_stay_in_their_domain(fx);
    test_fixture_boundary_nodes_stay_on_their_segments(fx);
    test_fixture_fixed_nodes_stay_put(fx);
    test_fixture_stats_count_every_element(fx);
    test_fixtures_meet_quality_targets(fx);
    test_odd_inner_domain_is_refused_naming_it();
  }
  pipe_sets ps;
  run_pipeline(&ro, &ps);
  test_every_model_parses(&ps);
  test_models_with_parity_control_all_convert(&ps);
  test_over_200_random_models_run(&ps, &ro);
  test_failures_name_a_domain(&ps);
  test_converted_meshes_pass_the_all_quad_check(&ps);
  test_converted_boundary_nodes_stay_on_their_curves(&ps);
  test_random_models_meet_quality_targets(&ps);
  test_examples_meet_quality_targets(&ps, &ro);
  test_thin_strips_keep_node_growth_bounded(&ps);
  return aq_test_result("test_quad");
}
