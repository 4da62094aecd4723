/* test_quad_wells.c -- wells near corners mesh, in quad and tri mode
 * (issue 20, item 1).
 *
 * Wells a fraction of the spacing from a corner of a 100 x 100 square of
 * spacing 5 once ended in "quad K is not convex after smoothing".  Two
 * families, through the program's own 2D pipeline (aq_pipeline2d_run):
 *   - one well at (x, y) for x, y on a grid from 0.05 to 3 (the quick
 *     run: the positions that failed last, and a few others);
 *   - random clusters of 3..8 wells near a corner (seeded).
 * Every mesh is held to what the model file says, checked here without
 * the pipeline's own checks: all quads (quad mode) or all triangles, each
 * counter-clockwise and convex, conforming (every edge in two elements
 * in opposite directions, or in one on a side of the square), covering
 * the square's area, every well a node at its own coordinates.  The
 * quality figures (the scaled Jacobian's minimum, the largest corner at
 * a node on the square's sides) are printed per family; the worst scaled
 * Jacobian must reach min(0.30, sin 90 degrees) = 0.30, and in tri mode
 * the smallest angle 20 degrees (the square's corners are 90 degrees, so
 * no input corner excuses less; issue 20, item 3).
 *
 * With the feature size (the default) the quad stage's safety net must
 * never act on these models.  With --no-feature-size the spacing is not
 * limited to the local feature size (the upstream fix that made these
 * models mesh): the quad stage's own safety net (aq_quad.c, safety_net)
 * must then keep every quad convex by itself.  Only quad mode runs then,
 * and the scaled Jacobian's floor is convexity (every corner checked
 * above); the minimum and what the net did are printed.
 *
 * Switches: --sweep (the whole grid, 200 cluster seeds), --shard K N,
 * --no-feature-size.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_pipeline2d.h"
#include "aq_randmodel.h"
#include "aq_quad_test.h"
#include "aq_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define SIDE 100.0
#define SJ_FLOOR 0.30 /* min(0.30, sin theta), theta = 90 degrees here */
#define TRI_FLOOR_DEG 20.0 /* tri mode, away from input corners under 40 degrees */

typedef struct family {
  const char *name;
  int runs, fails;
  double sj_min, bnd_max_deg; /* quad mode, over the family */
  double tri_min_deg;         /* tri mode: smallest angle     */
  int net[3];                 /* quad runs by what the safety net did */
  double sj_min_net;          /* sj min over the runs it acted on     */
} family;

static int on_side(const double *p) {
  const double t = 1e-9 * SIDE;
  return fabs(p[0]) <= t || fabs(p[1]) <= t || fabs(p[0] - SIDE) <= t || fabs(p[1] - SIDE) <= t;
}

/* Angle at b of a-b-c in degrees (0..360, counter-clockwise interior). */
static double corner_deg(const double *a, const double *b, const double *c) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double ang = atan2(ux * vy - uy * vx, ux * vx + uy * vy) * 180.0 / M_PI;
  return ang < 0 ? ang + 360.0 : ang;
}

typedef struct edge { int32_t a, b; } edge;
static int cmp_edge(const void *p, const void *q) {
  const edge *x = p, *y = q;
  int32_t xa = x->a < x->b ? x->a : x->b, xb = x->a < x->b ? x->b : x->a;
  int32_t ya = y->a < y->b ? y->a : y->b, yb = y->a < y->b ? y->b : y->a;
  if (xa != ya) return xa < ya ? -1 : 1;
  return xb < yb ? -1 : xb > yb;
}

/* Conforming: every edge twice in opposite directions, or once on a side
 * of the square (both ends there).  Returns the faults. */
static int conform_faults(const aq_mesh2d *m) {
  size_t n = 0;
  edge *E = malloc(sizeof *E * (size_t)(4 * m->nelems + 1));
  AQ_CHECK(E != NULL);
  if (!E) return 1;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    int k = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < k; j++) E[n++] = (edge){q[j], q[(j + 1) % k]};
  }
  qsort(E, n, sizeof *E, cmp_edge);
  int faults = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && cmp_edge(&E[i], &E[j]) == 0) j++;
    if (j - i == 2) faults += !(E[i].a == E[i + 1].b && E[i].b == E[i + 1].a);
    else if (j - i == 1) faults += !(on_side(m->xy + 2 * E[i].a) && on_side(m->xy + 2 * E[i].b));
    else faults++;
    i = j;
  }
  free(E);
  return faults;
}

/* One model in one mode: the properties above, the figures into f. */
static void check_one(family *f, const char *what, const char *text, int quad, int feature_size) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_model *src = NULL;
  aq_pipeline2d p;
  aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
  o.elements = quad ? AQ_ELEM_QUAD : AQ_ELEM_TRI;
  o.feature_size = feature_size;
  aq_status s = aq_test_mesh_text_opts(what, text, &o, &src, &p, &d);
  f->runs++;
  AQ_CHECK_MSG(s == AQ_OK, "%s (%s): %s", what, quad ? "quad" : "tri", d.msg);
  if (s != AQ_OK) {
    f->fails++;
    aq_pipeline2d_free(&p);
    aq_model_destroy(src);
    return;
  }
  const aq_mesh2d *m = p.mesh;
  /* what the safety net left in the mesh (undone, < 0, is nothing) */
  int net = quad && p.qstats && p.qstats[0].safety_net > 0 && p.qstats[0].safety_net <= 2
                ? p.qstats[0].safety_net
                : 0;
  double area = 0.0;
  int wrong_kind = 0, not_convex = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    int k = q[3] < 0 ? 3 : 4;
    wrong_kind += (k == 4) != quad;
    double sj = 1.0;
    for (int j = 0; j < k; j++) {
      const double *a = m->xy + 2 * q[(j + k - 1) % k], *b = m->xy + 2 * q[j], *c = m->xy + 2 * q[(j + 1) % k];
      area += 0.5 * (b[0] * c[1] - c[0] * b[1]);
      double deg = corner_deg(a, b, c);
      not_convex += !(deg > 0.0 && deg < 180.0);
      if (k == 4) sj = fmin(sj, sin(deg * M_PI / 180.0));
      if (k == 4 && on_side(b) && deg > f->bnd_max_deg) f->bnd_max_deg = deg;
      if (k == 3 && deg < f->tri_min_deg) f->tri_min_deg = deg;
    }
    if (k == 4 && sj < f->sj_min) f->sj_min = sj;
    if (k == 4 && net > 0 && sj < f->sj_min_net) f->sj_min_net = sj;
  }
  if (quad) f->net[net]++;
  AQ_CHECK_MSG(wrong_kind == 0, "%s: %d elements are not %s", what, wrong_kind, quad ? "quads" : "triangles");
  AQ_CHECK_MSG(not_convex == 0, "%s (%s): %d corners not convex", what, quad ? "quad" : "tri", not_convex);
  AQ_CHECK_MSG(fabs(area - SIDE * SIDE) <= 1e-9 * SIDE * SIDE, "%s: area %.12g", what, area);
  int cf = conform_faults(m);
  AQ_CHECK_MSG(cf == 0, "%s (%s): %d edges not conforming", what, quad ? "quad" : "tri", cf);
  /* every well a node at its own coordinates */
  for (int32_t w = 0; w < src->nwells; w++) {
    const double *x = src->point_xy + 2 * src->well_pt[w];
    int found = 0;
    for (int32_t v = 0; v < m->nnodes && !found; v++) found = m->xy[2 * v] == x[0] && m->xy[2 * v + 1] == x[1];
    AQ_CHECK_MSG(found, "%s: well %d at (%g, %g) is not a node", what, (int)w, x[0], x[1]);
  }
  aq_pipeline2d_free(&p);
  aq_model_destroy(src);
}

static void print_family(const family *f) {
  printf("%-22s %4d runs, %d failed; quads: sj min %.4f, largest corner at a side node %.1f deg; "
         "triangles: smallest angle %.1f deg\n",
         f->name, f->runs, f->fails, f->sj_min, f->bnd_max_deg, f->tri_min_deg);
  printf("%-22s safety net: %d quad meshes without it, %d local repair, %d midpoint split "
         "(sj min over these %.4f)\n",
         "", f->net[0], f->net[1], f->net[2], f->net[1] + f->net[2] ? f->sj_min_net : 0.0);
}

static void family_init(family *f, const char *name) {
  memset(f, 0, sizeof *f);
  f->name = name;
  f->sj_min = 1.0;
  f->tri_min_deg = 180.0;
  f->sj_min_net = 1.0;
}

int main(int argc, char **argv) {
  int sweep = 0, shard = 0, nshard = 1, feature_size = 1;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--sweep")) sweep = 1;
    else if (!strcmp(argv[i], "--no-feature-size")) feature_size = 0;
    else if (!strcmp(argv[i], "--shard") && i + 2 < argc) {
      shard = atoi(argv[i + 1]);
      nshard = atoi(argv[i + 2]);
      i += 2;
    }
  }
  /* the grid of the sweep; the quick run: the four last failures and
   * the grid's extremes */
  static const double grid[] = {0.05, 0.1, 0.15, 0.2, 0.28, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0};
  static const double quick[][2] = {{0.28, 0.28}, {0.5, 0.1}, {0.5, 0.2}, {0.5, 0.28},
                                    {0.05, 0.05}, {3.0, 0.05}, {0.4, 0.4}};
  int ng = (int)(sizeof grid / sizeof grid[0]);
  int npos = sweep ? ng * ng : (int)(sizeof quick / sizeof quick[0]);
  family fw, fc;
  family_init(&fw, "well near a corner");
  family_init(&fc, "well clusters");
  for (int i = 0; i < npos; i++) {
    if (i % nshard != shard) continue;
    double x = sweep ? grid[i % ng] : quick[i][0], y = sweep ? grid[i / ng] : quick[i][1];
    char *t = aq_randmodel_well_near_corner(x, y), what[64];
    AQ_CHECK(t != NULL);
    snprintf(what, sizeof what, "well at (%g, %g)", x, y);
    for (int quad = 1; t && quad >= !feature_size; quad--) check_one(&fw, what, t, quad, feature_size);
    free(t);
  }
  int nseed = sweep ? 200 : 8;
  for (int i = 0; i < nseed; i++) {
    if (i % nshard != shard) continue;
    char *t = aq_randmodel_well_cluster((uint64_t)i), what[64];
    AQ_CHECK(t != NULL);
    snprintf(what, sizeof what, "well cluster seed %d", i);
    for (int quad = 1; t && quad >= !feature_size; quad--) check_one(&fc, what, t, quad, feature_size);
    free(t);
  }
  print_family(&fw);
  print_family(&fc);
  /* with the feature size these models mesh without the safety net,
   * which acts only where a fold is left (their meshes are the same as
   * before it existed) */
  if (feature_size) {
    AQ_CHECK_MSG(fw.net[1] + fw.net[2] == 0, "wells near a corner: the safety net acted %d times", fw.net[1] + fw.net[2]);
    AQ_CHECK_MSG(fc.net[1] + fc.net[2] == 0, "well clusters: the safety net acted %d times", fc.net[1] + fc.net[2]);
  }
  /* without the feature size the floor is convexity (strictly > 0) */
  double floor = feature_size ? SJ_FLOOR : 0.0;
  AQ_CHECK_MSG(fw.sj_min >= floor && fw.sj_min > 0.0, "wells near a corner: sj min %.3f", fw.sj_min);
  AQ_CHECK_MSG(fc.sj_min >= floor && fc.sj_min > 0.0, "well clusters: sj min %.3f", fc.sj_min);
  /* tri mode (runs only with the feature size) */
  AQ_CHECK_MSG(fw.tri_min_deg >= TRI_FLOOR_DEG, "wells near a corner: smallest angle %.2f", fw.tri_min_deg);
  AQ_CHECK_MSG(fc.tri_min_deg >= TRI_FLOOR_DEG, "well clusters: smallest angle %.2f", fc.tri_min_deg);
  return aq_test_result("test_quad_wells");
}
