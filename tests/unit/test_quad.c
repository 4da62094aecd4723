/* test_quad.c -- complete triangle-to-quad conversion on synthetic
 * meshes: zero triangles, valid and conforming quads, boundary nodes on
 * their segments, fixed nodes unmoved, and the quality figures. */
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
static void check_mesh(const char *name, const aq_mesh2d *m, const aq_trifix_opts *o) {
  int32_t ne = m->nelems;
  edge_rec *ed = malloc(sizeof *ed * 4 * (size_t)ne);
  int bad_orient = 0, bad_tri = 0;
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
  AQ_CHECK_MSG(bad_tri == 0, "%s: %d triangles left", name, bad_tri);
  AQ_CHECK_MSG(bad_orient == 0, "%s: %d non-positive corners", name, bad_orient);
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
  AQ_CHECK_MSG(bad_use == 0, "%s: %d edges used more than twice", name, bad_use);
  AQ_CHECK_MSG(bad_dir == 0, "%s: %d shared edges with equal direction", name, bad_dir);
  AQ_CHECK_MSG(bad_once == 0, "%s: %d open edges inside the rectangle", name, bad_once);
  free(ed);
}

/* Every node of every element of domain d lies in d's rectangle. */
static void check_domains(const char *name, const aq_mesh2d *m, const aq_trifix_opts *o) {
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
  AQ_CHECK_MSG(bad == 0, "%s: %d element nodes outside their domain", name, bad);
}

typedef struct targets {
  double sj_min, sj_mean, ge05, irr, max_angle;
} targets;

static void run_fixture(const char *name, const aq_trifix_opts *o, targets want) {
  aq_mesh2d *m = NULL;
  aq_boundary *b = NULL;
  AQ_CHECK(aq_trifix_build(o, &m, &b) == AQ_OK);
  if (!m) return;
  int32_t nn0 = m->nnodes, nt0 = m->nelems, nb0 = m->nbnodes;
  double *xy0 = malloc(sizeof(double) * 2 * (size_t)nb0);
  memcpy(xy0, m->xy, sizeof(double) * 2 * (size_t)nb0);
  aq_quad_stats *st = calloc((size_t)m->ndomains, sizeof *st);
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_quad_convert(m, b, NULL, st, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s: %s", name, aq_strerror(s), d.msg);
  check_mesh(name, m, o);
  check_domains(name, m, o);
  /* boundary nodes stay on their segments; fixed nodes stay put */
  int off = 0, moved = 0;
  for (int32_t v = 0; v < m->nnodes; v++) {
    int k = m->node_kind[v];
    if ((k == AQ_NODE_LINE || k == AQ_NODE_CURVE) && m->node_seg[v] >= 0) {
      double p[2];
      aq_boundary_eval(b, m->node_seg[v], m->node_u[v], p);
      if (hypot(p[0] - m->xy[2 * v], p[1] - m->xy[2 * v + 1]) > 1e-9 * (o->w + o->h)) off++;
    }
    if (v < nb0 && k == AQ_NODE_FIXED &&
        (m->xy[2 * v] != xy0[2 * v] || m->xy[2 * v + 1] != xy0[2 * v + 1]))
      moved++;
  }
  AQ_CHECK_MSG(off == 0, "%s: %d boundary nodes off their segment", name, off);
  AQ_CHECK_MSG(moved == 0, "%s: %d fixed nodes moved", name, moved);
  int32_t sumt = 0, sumq = 0, tp = 0, left = 0, res = 0, mv = 0;
  for (int32_t i = 0; i < m->ndomains; i++) {
    sumt += st[i].triangles;
    sumq += st[i].quads;
    tp += st[i].template_points;
    left += st[i].triangles_left;
    res += st[i].residual_after_combination;
    mv += st[i].moves;
  }
  AQ_CHECK_MSG(sumt == nt0, "%s: stats count %d triangles of %d", name, sumt, nt0);
  AQ_CHECK(sumq == m->nelems);
  AQ_CHECK(left == 0);
  aq_quad_stats all;
  aq_quad_quality(m, -1, &all);
  double grow = (double)m->nnodes / nn0 - 1.0;
  printf("%-14s tri %6d dom %d resid %4d moves %5d tpts %d quads %6d | sj min %.3f mean %.3f "
         ">=.5 %.4f maxang %.1f irr %.3f nodes %+.2f%%\n",
         name, nt0, m->ndomains, res, mv, tp, sumq, all.sj_min, all.sj_mean, all.sj_ge_0_5,
         all.max_angle_deg, all.irregular_share, 100.0 * grow);
  AQ_CHECK_MSG(all.sj_min > 0.0, "%s: sj_min %.3f", name, all.sj_min);
  AQ_CHECK_MSG(all.sj_min >= want.sj_min, "%s: sj_min %.3f < %.3f", name, all.sj_min, want.sj_min);
  AQ_CHECK_MSG(all.sj_mean >= want.sj_mean, "%s: sj_mean %.3f < %.3f", name, all.sj_mean, want.sj_mean);
  AQ_CHECK_MSG(all.sj_ge_0_5 >= want.ge05, "%s: share %.3f < %.3f", name, all.sj_ge_0_5, want.ge05);
  AQ_CHECK_MSG(all.irregular_share <= want.irr, "%s: irregular %.3f > %.3f", name,
               all.irregular_share, want.irr);
  AQ_CHECK_MSG(all.max_angle_deg <= want.max_angle, "%s: max angle %.1f > %.1f", name,
               all.max_angle_deg, want.max_angle);
  AQ_CHECK_MSG(grow <= AQ_QUAD_TARGET_NODE_GROWTH, "%s: node growth %.3f", name, grow);
  free(st);
  free(xy0);
  aq_mesh2d_destroy(m);
  aq_trifix_boundary_free(b);
}

/* ---- real pipeline: model -> boundary -> triangles -> quads ------------ */

typedef struct pipe_sum {
  int runs, ok, quad_err, nq, fail;
  int over_irr, over_grow; /* models above 20% irregular, above 2% node growth */
  double sj_min, sj_mean_min, ge05_min, irr_max, ang_max, grow_max, sum_mean;
  double last_grow; /* node growth of the last model run (0 if it did not convert) */
} pipe_sum;

/* Run the whole 2D pipeline on a model text.  With parity control every
 * domain must convert; without it, a failure must be AQ_ERR_QUAD naming
 * a domain.  Invariants are asserted; quality figures are accumulated. */
static void run_model(const char *name, const char *text, int parity, int square, pipe_sum *ps) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_model_parse(text, name, &mod, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: parse: %s", name, d.msg);
  if (s != AQ_OK) return;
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
  aq_quad_stats *st = calloc((size_t)m->ndomains, sizeof *st);
  aq_diag_clear(&d);
  s = aq_quad_convert(m, b, NULL, st, &d);
  if (parity && s != AQ_OK) {
    printf("%-14s FAILED: %s\n", name, d.msg);
    ps->fail++;
  }
  if (s != AQ_OK) {
    if (getenv("AQ_QUAD_VERBOSE")) printf("%-14s quad error: %s\n", name, d.msg);
    AQ_CHECK_MSG(s == AQ_ERR_QUAD && strstr(d.msg, "domain ") != NULL, "%s: %s", name, d.msg);
    ps->quad_err++;
  } else {
    int32_t tp = 0;
    for (int32_t i = 0; i < m->ndomains; i++) tp += st[i].template_points;
    aq_diag_clear(&d);
    /* template points split outer boundary edges: check those meshes
     * without the boundary's edge list */
    aq_status cs = aq_mesh2d_check(m, tp ? NULL : b, AQ_CHECK_ALLQUAD, &d);
    AQ_CHECK_MSG(cs == AQ_OK, "%s: check: %s", name, d.msg);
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
    AQ_CHECK_MSG(off == 0, "%s: %d boundary nodes off their segment", name, off);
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
    AQ_CHECK_MSG(all.sj_min > 0.0, "%s: sj_min %.3f", name, all.sj_min);
    if (getenv("AQ_QUAD_VERBOSE") && all.sj_min < 0.3)
      for (int32_t e = 0; e < m->nelems; e++) { /* where the worst corners are */
        const int32_t *q = m->conn + 4 * e;
        for (int j = 0; j < 4; j++) {
          const double *x = m->xy;
          const double *pa = x + 2 * q[(j + 3) & 3], *pb = x + 2 * q[j], *pc = x + 2 * q[(j + 1) & 3];
          double ux = pc[0] - pb[0], uy = pc[1] - pb[1], vx = pa[0] - pb[0], vy = pa[1] - pb[1];
          double cr = (ux * vy - uy * vx) / sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
          if (cr < 0.3) {
            int val = 0;
            for (int32_t f = 0; f < m->nelems; f++)
              for (int l = 0; l < 4; l++) val += m->conn[4 * f + l] == q[j];
            printf("  poor corner: quad %d node %d kind %d valence %d at (%.3f, %.3f) sj %.3f %s\n",
                   (int)e, (int)q[j], (int)m->node_kind[q[j]], val, pb[0], pb[1], cr,
                   ux * vx + uy * vy < 0 ? "obtuse" : "acute");
          }
        }
      }
    if (getenv("AQ_QUAD_VERBOSE"))
      printf("%-14s tri-nodes %6d quads %6d | sj min %.3f mean %.3f >=.5 %.4f maxang %.1f irr %.3f "
             "nodes %+.2f%%\n", name, nn0, all.quads, all.sj_min, all.sj_mean, all.sj_ge_0_5,
             all.max_angle_deg, all.irregular_share, 100.0 * grow);
  }
  free(st);
  aq_mesh2d_destroy(m);
  aq_boundary_destroy(b);
  aq_model_destroy(mod);
}

static void print_sum(const char *what, const pipe_sum *ps) {
  printf("%-22s runs %3d ok %3d quad-err %2d | sj min %.3f, worst mean %.3f, all mean %.3f, "
         "worst >=.5 %.4f, max angle %.1f, irr max %.3f (%d over 0.20), node growth max %.2f%% "
         "(%d over 2%%)\n",
         what, ps->runs, ps->ok, ps->quad_err, ps->sj_min, ps->sj_mean_min,
         ps->nq ? ps->sum_mean / ps->nq : 0.0, ps->ge05_min, ps->ang_max, ps->irr_max,
         ps->over_irr, 100.0 * ps->grow_max, ps->over_grow);
}

/* The project's quality targets, over every mesh of a set. */
static void check_targets(const char *what, const pipe_sum *ps) {
  const aq_quad_worst w = {ps->sj_min, ps->sj_mean_min, ps->ge05_min, ps->ang_max, ps->irr_max, ps->grow_max};
  aq_quad_test_targets(what, &w);
}

static void pipeline_tests(void) {
  pipe_sum ex = {0}, rnd = {0}, equi = {0}, nopar = {0};
  /* (three_reaches_width needs the CLI's filling of wide reaches) */
  const char *examples[] = {"basin.aqm", "two_domains.aqm", "three_reaches.aqm"};
  for (int i = 0; i < 3; i++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", AQ_EXAMPLES_DIR, examples[i]);
    char *t = aq_test_read_file(path);
    AQ_CHECK_MSG(t != NULL, "cannot read %s", path);
    if (!t) continue;
    run_model(examples[i], t, 1, 1, &ex);
    free(t);
  }
  print_sum("examples", &ex);
  /* 12 polar models (200 with AQ_QUAD_MANY), one graded model (large),
   * and 27 seeds of each of the seven small families: over 200 models */
  int npolar = getenv("AQ_QUAD_MANY") ? 200 : 12, nfam = 27;
  /* AQ_QUAD_SEED=N: another range of seeds (wider sweeps by hand) */
  uint64_t seed0 = getenv("AQ_QUAD_SEED") ? strtoull(getenv("AQ_QUAD_SEED"), NULL, 10) : 1000;
  double strip_grow = 0.0; /* thin strips, square points: the worst node growth */
  for (int i = 0; i < npolar + 1 + 7 * nfam; i++) {
    char name[64], *t;
    int fam = i < npolar ? -1 : i == npolar ? 7 : (i - npolar - 1) / nfam;
    uint64_t seed = seed0 + (uint64_t)(i < npolar ? i : i == npolar ? npolar + 5 : (i - npolar - 1) % nfam);
    t = aq_randmodel_family(fam, seed);
    snprintf(name, sizeof name, "rand%d", i);
    if (!t) continue;
    /* AQ_QUAD_ONLY=randN: that model alone (debugging) */
    if (getenv("AQ_QUAD_ONLY") && strcmp(getenv("AQ_QUAD_ONLY"), name) != 0) {
      free(t);
      continue;
    }
    /* the CLI's path (square points); every third model also from a
     * near-equilateral triangle mesh, with and without parity control
     * (graded: large, once) */
    rnd.last_grow = 0.0;
    run_model(name, t, 1, 1, &rnd);
    if (fam == 3 && rnd.last_grow > strip_grow) strip_grow = rnd.last_grow;
    if (i % 3 == 0 && fam != 7) {
      run_model(name, t, 1, 0, &equi);
      run_model(name, t, 0, 0, &nopar);
    }
    free(t);
  }
  /* the benchmark's model (bench/grid_model.py 3 1000 10): 3 x 3 square
   * domains, interior grid points where four domains meet */
  {
    char text[4096];
    int n = 3, len = snprintf(text, sizeof text, "aqmesh 1\n");
    for (int j = 0; j <= n; j++)
      for (int i = 0; i <= n; i++)
        len += snprintf(text + len, sizeof text - (size_t)len, "point %d %.6f %.6f 10\n",
                        1 + j * (n + 1) + i, 1000.0 * i / n, 1000.0 * j / n);
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        int p0 = 1 + j * (n + 1) + i;
        len += snprintf(text + len, sizeof text - (size_t)len, "domain d%d_%d material %d\nloop %d %d %d %d\n",
                        i, j, 1 + j * n + i, p0, p0 + 1, p0 + n + 2, p0 + n + 1);
      }
    run_model("bench-grid", text, 1, 1, &rnd);
    run_model("bench-grid-eq", text, 1, 0, &equi);
  }
  print_sum("random models", &rnd);
  print_sum("random, equilateral", &equi);
  print_sum("random, no parity", &nopar);
  printf("%-22s node growth max %.2f%%\n", "random, thin strips", 100.0 * strip_grow);
  /* with parity control every model must convert */
  AQ_CHECK_MSG(rnd.fail == 0, "%d of %d random models failed", rnd.fail, rnd.runs);
  AQ_CHECK_MSG(equi.fail == 0, "%d of %d random models failed from equilateral triangles",
               equi.fail, equi.runs);
  AQ_CHECK_MSG(rnd.runs >= 200, "only %d random models ran", rnd.runs);
  /* the quality targets over every random model on the aqmesh program's
   * path (square points) and every example */
  check_targets("random models", &rnd);
  check_targets("examples", &ex);
  /* on the thin strips the leftover triangles lie far apart (outer-edge
   * templates instead of long split paths) */
  AQ_CHECK_MSG(strip_grow <= AQ_QUAD_TARGET_NODE_GROWTH, "thin strips: node growth %.2f%% > 2%%", 100.0 * strip_grow);
  AQ_CHECK(ex.ok == ex.runs);
}

int main(void) {
  /* the project's quality targets (aq_quad_tuning.h), met on every fixture */
  targets loose = {AQ_QUAD_TARGET_SJ_MIN, AQ_QUAD_TARGET_SJ_MEAN, AQ_QUAD_TARGET_GOOD_SHARE,
                   AQ_QUAD_TARGET_IRREGULAR, AQ_QUAD_TARGET_MAX_ANGLE};
  /* a one-row strip has only the two interior nodes the template adds */
  targets strip = loose;
  strip.irr = 1.0;
  aq_trifix_opts o;

  o = aq_trifix_opts_default();
  o.nx = 24, o.ny = 24, o.w = 24, o.h = 24 * 0.8660254037844386, o.jitter = 0.15;
  run_fixture("equi", &o, loose);

  o = aq_trifix_opts_default();
  o.kind = AQ_TRIFIX_RIGHT, o.nx = 24, o.ny = 24, o.w = 24, o.h = 24, o.jitter = 0.1, o.seed = 7;
  run_fixture("right", &o, loose);

  o = aq_trifix_opts_default();
  o.nx = 36, o.ny = 36, o.w = 36, o.h = 36 * 0.8660254037844386, o.jitter = 0.15, o.seed = 3;
  o.ncx = 2, o.cx[0] = 12, o.cx[1] = 24, o.ncy = 2, o.cy[0] = 12, o.cy[1] = 24;
  run_fixture("multi9", &o, loose);

  o = aq_trifix_opts_default();
  o.kind = AQ_TRIFIX_RIGHT, o.nx = 30, o.ny = 20, o.w = 30, o.h = 20, o.jitter = 0.1, o.seed = 11;
  o.ncx = 1, o.cx[0] = 10, o.ncy = 1, o.cy[0] = 7, o.extra_bottom = 1;
  run_fixture("right-multi", &o, loose);

  o = aq_trifix_opts_default();
  o.nx = 15, o.ny = 15, o.w = 15, o.h = 15 * 0.8660254037844386, o.jitter = 0.1, o.seed = 5;
  run_fixture("odd", &o, loose);

  o = aq_trifix_opts_default();
  o.nx = 80, o.ny = 1, o.w = 80, o.h = 0.8660254037844386, o.jitter = 0.0;
  run_fixture("strip1", &o, strip);

  o = aq_trifix_opts_default();
  o.kind = AQ_TRIFIX_RIGHT, o.nx = 80, o.ny = 3, o.w = 80, o.h = 3, o.jitter = 0.1, o.seed = 9;
  run_fixture("strip3", &o, loose);

  o = aq_trifix_opts_default();
  o.nx = 40, o.ny = 20, o.w = 40, o.h = 20 * 0.8660254037844386, o.jitter = 0.1, o.grade = 1.5;
  o.ncy = 1, o.cy[0] = 9;
  run_fixture("graded", &o, loose);

  /* an inner domain with an odd triangle count cannot be converted */
  {
    aq_mesh2d *m = NULL;
    aq_boundary *b = NULL;
    o = aq_trifix_opts_default();
    o.nx = 24, o.ny = 23, o.w = 24, o.h = 23 * 0.8660254037844386, o.seed = 2;
    o.ncx = 2, o.cx[0] = 8, o.cx[1] = 16, o.ncy = 2, o.cy[0] = 8, o.cy[1] = 15;
    AQ_CHECK(aq_trifix_build(&o, &m, &b) == AQ_OK);
    int32_t odd = aq_mesh2d_count_tris(m, 4) % 2;
    AQ_CHECK(odd == 1);
    aq_diag d;
    aq_diag_clear(&d);
    aq_status s = aq_quad_convert(m, b, NULL, NULL, &d);
    AQ_CHECK(s == AQ_ERR_QUAD);
    AQ_CHECK_MSG(strstr(d.msg, "domain 4") != NULL, "message: %s", d.msg);
    aq_mesh2d_destroy(m);
    aq_trifix_boundary_free(b);
  }
  pipeline_tests();
  return aq_test_result("test_quad");
}
