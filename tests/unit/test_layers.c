/* test_layers.c -- surfaces and the layer stack (layers/aq_layers.h), on
 * hand-made models and meshes (independent of the 2D pipeline). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_layers.h"
#include "aq_layer_fixture.h"
#include "aq_test.h"

/* ---- hand-made model: surfaces and layers only ------------------------- */


/* nx x ny quad grid over [0, w] x [0, h]. */
static aq_mesh2d *grid(int nx, int ny, double w, double h) {
  aq_mesh2d *m = aq_mesh2d_new(1, (nx + 1) * (ny + 1), nx * ny);
  m->nnodes = (nx + 1) * (ny + 1);
  for (int j = 0; j <= ny; j++)
    for (int i = 0; i <= nx; i++) {
      int k = j * (nx + 1) + i;
      m->xy[2 * k] = w * i / nx;
      m->xy[2 * k + 1] = h * j / ny;
    }
  m->nelems = nx * ny;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int e = j * nx + i, a = j * (nx + 1) + i;
      m->conn[4 * e] = a;
      m->conn[4 * e + 1] = a + 1;
      m->conn[4 * e + 2] = a + nx + 2;
      m->conn[4 * e + 3] = a + nx + 1;
      m->elem_domain[e] = 0;
    }
  return m;
}

static void test_surfaces(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int c = aq_lfx_surface(&F, "flat", AQ_SURF_CONSTANT, 7.5, 0, 0);
  int p = aq_lfx_surface(&F, "tilt", AQ_SURF_PLANE, 2.0, 0.25, -0.5);
  aq_mesh2d *g = grid(4, 3, 8.0, 3.0);
  double z[20];
  aq_diag d;
  AQ_CHECK(aq_surface_eval(&F.m, c, g, z, &d) == AQ_OK);
  for (int i = 0; i < g->nnodes; i++) AQ_CHECK(z[i] == 7.5);
  AQ_CHECK(aq_surface_eval(&F.m, p, g, z, &d) == AQ_OK);
  for (int i = 0; i < g->nnodes; i++)
    AQ_CHECK(fabs(z[i] - (2.0 + 0.25 * g->xy[2 * i] - 0.5 * g->xy[2 * i + 1])) < 1e-14);
  AQ_CHECK(aq_surface_eval(&F.m, 5, g, z, &d) == AQ_ERR_ARG);
  AQ_CHECK(aq_layers_any_raster(&F.m) == 0);
  aq_mesh2d_destroy(g);
}

static void test_stack_sublayers(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int top = aq_lfx_surface(&F, "top", AQ_SURF_PLANE, 20, 0.1, 0);
  int mid = aq_lfx_surface(&F, "mid", AQ_SURF_CONSTANT, 5, 0, 0);
  int base = aq_lfx_surface(&F, "base", AQ_SURF_CONSTANT, -10, 0, 0);
  aq_lfx_layer(&F, "upper", top, mid, 3, 1);
  aq_lfx_layer(&F, "lower", mid, base, 2, 7);
  aq_mesh2d *g = grid(5, 2, 10.0, 4.0);
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_OK);
  if (!st) { aq_mesh2d_destroy(g); return; }
  AQ_CHECK(aq_stack_check(st, &d) == AQ_OK);
  AQ_CHECK(st->nlevels == 6 && st->nlayers == 2 && st->nnodes == g->nnodes);
  AQ_CHECK(st->layer_level[0] == 0 && st->layer_level[1] == 3 && st->layer_level[2] == 5);
  int32_t el[5] = {0, 0, 0, 1, 1}, ei[5] = {0, 1, 2, 0, 1}, em[5] = {1, 1, 1, 7, 7};
  for (int s = 0; s < 5; s++)
    AQ_CHECK(st->sub_layer[s] == el[s] && st->sub_index[s] == ei[s] && st->sub_material[s] == em[s]);
  int n = g->nnodes;
  for (int i = 0; i < n; i++) {
    double zt = 20 + 0.1 * g->xy[2 * i];
    AQ_CHECK(fabs(st->z[i] - zt) < 1e-13);
    for (int j = 1; j < 3; j++)
      AQ_CHECK(fabs(st->z[j * n + i] - (zt + (5 - zt) * j / 3.0)) < 1e-12);
    AQ_CHECK(st->z[3 * n + i] == 5.0);
    AQ_CHECK(st->z[4 * n + i] == -2.5);
    AQ_CHECK(st->z[5 * n + i] == -10.0);
  }
  AQ_CHECK(st->npinched == 0 && st->has_coincident == 0 && st->any_raster == 0);
  aq_stack_destroy(st);
  aq_mesh2d_destroy(g);
}

static void test_crossing(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int top = aq_lfx_surface(&F, "ground", AQ_SURF_CONSTANT, 10, 0, 0);
  int mid = aq_lfx_surface(&F, "clay_top", AQ_SURF_PLANE, 4, 1.0, 0); /* above 10 for x > 6 */
  int base = aq_lfx_surface(&F, "bedrock", AQ_SURF_CONSTANT, 0, 0, 0);
  aq_lfx_layer(&F, "sand", top, mid, 2, 1);
  aq_lfx_layer(&F, "clay", mid, base, 1, 2);
  aq_mesh2d *g = grid(4, 2, 8.0, 2.0);
  aq_stack *st = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&F.m, g, &st, &d);
  AQ_CHECK(s == AQ_ERR_LAYERS && st == NULL);
  AQ_CHECK_MSG(strstr(d.msg, "ground") && strstr(d.msg, "clay_top"), "%s", d.msg);
  AQ_CHECK_MSG(strstr(d.msg, "(x, y) = (8, 0)"), "%s", d.msg);
  AQ_CHECK(strcmp(d.file, "hand.aqm") == 0 && d.line == 20);

  /* min-thickness allows it: clipped to the top, pinched out */
  F.m.has_min_thickness = 1;
  F.m.min_thickness = 0.5;
  s = aq_stack_build(&F.m, g, &st, &d);
  AQ_CHECK(s == AQ_OK);
  if (st) {
    AQ_CHECK(aq_stack_check(st, &d) == AQ_OK);
    int n = g->nnodes;
    for (int i = 0; i < n; i++) {
      double x = g->xy[2 * i], want = fmin(4 + x, 10);
      AQ_CHECK(st->z[i] == 10.0 && st->z[3 * n + i] == 0.0); /* top, bottom fixed */
      double t = 10 - want;                                  /* sand thickness */
      if (t < 0.5) {
        AQ_CHECK(st->z[n + i] == 10.0 && st->z[2 * n + i] == 10.0);
      } else {
        AQ_CHECK(st->z[2 * n + i] == want);
      }
    }
    AQ_CHECK(st->npinched > 0 && st->has_coincident == 1);
    aq_stack_destroy(st);
    st = NULL;
  }

  /* model bottom above its top: refused even with min-thickness */
  F.param[3 * base] = 30;
  s = aq_stack_build(&F.m, g, &st, &d);
  AQ_CHECK_MSG(s == AQ_ERR_LAYERS && strstr(d.msg, "bedrock") && strstr(d.msg, "ground"),
               "%s", d.msg);
  aq_mesh2d_destroy(g);
}

/* Intermediate surfaces: clipping between top and bottom, runs of pinched
 * layers, non-pinched layers never thinner than T. */
static void test_pinch_rules(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int s0 = aq_lfx_surface(&F, "s0", AQ_SURF_CONSTANT, 10, 0, 0);
  int s1 = aq_lfx_surface(&F, "s1", AQ_SURF_PLANE, 9, -0.1, 0);
  int s2 = aq_lfx_surface(&F, "s2", AQ_SURF_PLANE, 8, 0.15, 0.05);
  int s3 = aq_lfx_surface(&F, "s3", AQ_SURF_PLANE, -2, 0.5, 0.3);
  int s4 = aq_lfx_surface(&F, "s4", AQ_SURF_CONSTANT, 0, 0, 0);
  aq_lfx_layer(&F, "a", s0, s1, 2, 1);
  aq_lfx_layer(&F, "b", s1, s2, 3, 2);
  aq_lfx_layer(&F, "c", s2, s3, 1, 3);
  aq_lfx_layer(&F, "d", s3, s4, 2, 4);
  aq_mesh2d *g = grid(20, 10, 20.0, 10.0);
  double T = 0.75;
  F.m.has_min_thickness = 1;
  F.m.min_thickness = T;
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_OK);
  if (!st) { aq_mesh2d_destroy(g); return; }
  AQ_CHECK(aq_stack_check(st, &d) == AQ_OK);
  int n = g->nnodes, pinched = 0;
  for (int i = 0; i < n; i++) {
    AQ_CHECK(st->z[i] == 10.0 && st->z[(st->nlevels - 1) * n + i] == 0.0);
    for (int l = 0; l < 4; l++) {
      int a = st->layer_level[l], b = st->layer_level[l + 1];
      double t = st->z[a * n + i] - st->z[b * n + i];
      AQ_CHECK(t == 0.0 || t >= T); /* pinched out, or at least T */
      pinched += t == 0.0;
      for (int k = a + 1; k < b; k++)
        AQ_CHECK(st->z[k * n + i] <= st->z[(k - 1) * n + i]);
    }
  }
  AQ_CHECK(pinched > 0 && pinched == st->npinched);
  aq_stack_destroy(st);

  /* zero thickness without min-thickness: accepted, levels coincide */
  aq_lfx G;
  aq_lfx_init(&G);
  int t0 = aq_lfx_surface(&G, "t0", AQ_SURF_CONSTANT, 5, 0, 0);
  int t1 = aq_lfx_surface(&G, "t1", AQ_SURF_PLANE, 0, 1.0, 0); /* touches t0 at x = 5 only */
  int t2 = aq_lfx_surface(&G, "t2", AQ_SURF_CONSTANT, -5, 0, 0);
  aq_lfx_layer(&G, "x", t0, t1, 1, 1);
  aq_lfx_layer(&G, "y", t1, t2, 1, 2);
  aq_mesh2d *h = grid(5, 1, 5.0, 1.0);
  AQ_CHECK(aq_stack_build(&G.m, h, &st, &d) == AQ_OK);
  if (st) {
    AQ_CHECK(st->has_coincident == 1);
    aq_stack_destroy(st);
  }
  aq_mesh2d_destroy(h);
  aq_mesh2d_destroy(g);
}


/* Write an ESRI ASCII grid of z = 3 + 0.5 x - 0.25 y sampled at the cell
 * centres of a 6 x 5 grid of 2 x 2 cells from (0, 0); cell (col 2, row 1)
 * holds no-data when `hole`. */
static int write_asc(const char *path, int hole) {
  FILE *f = fopen(path, "w");
  if (!f) return 0;
  fprintf(f, "ncols 6\nnrows 5\nxllcorner 0\nyllcorner 0\ncellsize 2\nNODATA_value -9999\n");
  for (int r = 0; r < 5; r++) {
    double y = 9.0 - 2.0 * r;
    for (int c = 0; c < 6; c++) {
      double x = 1.0 + 2.0 * c;
      fprintf(f, "%s%.17g", c ? " " : "", hole && r == 1 && c == 2 ? -9999.0 : 3 + 0.5 * x - 0.25 * y);
    }
    fprintf(f, "\n");
  }
  return fclose(f) == 0;
}

static void test_raster(void) {
  char dir[] = "/tmp/aq_test_layers_XXXXXX";
  if (!mkdtemp(dir)) { AQ_CHECK(!"mkdtemp"); return; }
  char p1[256], p2[256];
  snprintf(p1, sizeof p1, "%s/plane.asc", dir);
  snprintf(p2, sizeof p2, "%s/hole.asc", dir);
  AQ_CHECK(write_asc(p1, 0) && write_asc(p2, 1));
  aq_lfx F;
  aq_lfx_init(&F);
  int r = aq_lfx_surface(&F, "dem", AQ_SURF_RASTER, 0, 0, 0);
  F.spath[r] = p1;
  int h = aq_lfx_surface(&F, "holey", AQ_SURF_RASTER, 0, 0, 0);
  F.spath[h] = p2;
  int base = aq_lfx_surface(&F, "base", AQ_SURF_CONSTANT, -20, 0, 0);
  aq_lfx_layer(&F, "aquifer", r, base, 2, 1);
  AQ_CHECK(aq_layers_any_raster(&F.m) == 1);
  aq_diag d;
  /* nodes inside the hull of the cell centres: a plane is sampled exactly */
  aq_mesh2d *g = grid(5, 4, 10.0, 8.0);
  for (int i = 0; i < g->nnodes; i++) { g->xy[2 * i] += 1.0; g->xy[2 * i + 1] += 1.0; }
  double z[64];
  aq_status s = aq_surface_eval(&F.m, r, g, z, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    fprintf(stderr, "test_layers: raster checks skipped (built without GDAL)\n");
  } else {
    AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
    for (int i = 0; i < g->nnodes; i++)
      AQ_CHECK(fabs(z[i] - (3 + 0.5 * g->xy[2 * i] - 0.25 * g->xy[2 * i + 1])) < 1e-12);
    aq_stack *st = NULL;
    AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_OK);
    if (st) {
      AQ_CHECK(st->any_raster == 1 && aq_stack_check(st, &d) == AQ_OK);
      aq_stack_destroy(st);
    }
    /* a no-data cell under the mesh */
    s = aq_surface_eval(&F.m, h, g, z, &d);
    AQ_CHECK_MSG(s == AQ_ERR_LAYERS && strstr(d.msg, "holey") && strstr(d.msg, "no-data"),
                 "%s", d.msg);
    /* a mesh reaching past the raster: error naming the node and the extent */
    aq_mesh2d *w = grid(7, 4, 14.0, 8.0);
    s = aq_stack_build(&F.m, w, &st, &d);
    AQ_CHECK_MSG(s == AQ_ERR_LAYERS && st == NULL && strstr(d.msg, "dem") &&
                     strstr(d.msg, "(x, y) = (14, 0)") && strstr(d.msg, "outside") &&
                     strstr(d.msg, "extent x 0 .. 12, y 0 .. 10"),
                 "%s", d.msg);
    AQ_CHECK(strcmp(d.file, "hand.aqm") == 0 && d.line == 10);
    aq_mesh2d_destroy(w);
  }
  aq_mesh2d_destroy(g);
  remove(p1);
  remove(p2);
  rmdir(dir);
}

/* Every layer thinner than T while top > bottom: the thickest stays. */
static void test_keep_thickest(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = aq_lfx_surface(&F, "a", AQ_SURF_CONSTANT, 3, 0, 0);
  int b = aq_lfx_surface(&F, "b", AQ_SURF_CONSTANT, 2, 0, 0);
  int c = aq_lfx_surface(&F, "c", AQ_SURF_CONSTANT, 1.2, 0, 0);
  int e = aq_lfx_surface(&F, "e", AQ_SURF_CONSTANT, 0, 0, 0);
  aq_lfx_layer(&F, "l0", a, b, 1, 1);
  aq_lfx_layer(&F, "l1", b, c, 2, 1);
  aq_lfx_layer(&F, "l2", c, e, 2, 1);
  F.m.has_min_thickness = 1;
  F.m.min_thickness = 5;
  aq_mesh2d *g = grid(2, 2, 1, 1);
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_OK);
  if (st) {
    int n = g->nnodes;
    double want[6] = {3, 3, 3, 3, 1.5, 0};
    for (int k = 0; k < 6; k++) AQ_CHECK_MSG(st->z[k * n] == want[k], "level %d: %g", k, st->z[k * n]);
    AQ_CHECK(st->npinched == 2 * n);
    aq_stack_destroy(st);
  }
  aq_mesh2d_destroy(g);
}

static void test_bad_lists(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  aq_mesh2d *g = grid(2, 2, 1, 1);
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_ERR_MODEL); /* no layers */
  int a = aq_lfx_surface(&F, "a", AQ_SURF_CONSTANT, 3, 0, 0);
  int b = aq_lfx_surface(&F, "b", AQ_SURF_CONSTANT, 2, 0, 0);
  int c = aq_lfx_surface(&F, "c", AQ_SURF_CONSTANT, 1, 0, 0);
  aq_lfx_layer(&F, "one", a, b, 1, 1);
  aq_lfx_layer(&F, "two", a, c, 1, 1); /* top is not the bottom above */
  AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_ERR_MODEL && d.line == 21);
  aq_mesh2d_destroy(g);
}

int main(void) {
  test_surfaces();
  test_stack_sublayers();
  test_crossing();
  test_pinch_rules();
  test_bad_lists();
  test_keep_thickest();
  test_raster();
  return aq_test_result("test_layers");
}
