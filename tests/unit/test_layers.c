/* test_layers.c -- surfaces and the layer stack (layers/aq_layers.h), on
 * hand-made models and meshes (independent of the 2D pipeline).
 *
 * One function per property: constant and plane surfaces are evaluated
 * exactly, an unknown one is refused; the stack has one level more than
 * sublayers, which carry their layer and material and divide each layer
 * evenly; crossing surfaces are refused naming both and where, unless
 * min-thickness clips them and pinches out; a bottom above the top is
 * always refused; every layer is pinched out or at least T thick, levels
 * never rise within a layer and the top and bottom stay; zero thickness
 * without min-thickness gives coincident levels; bad layer lists are
 * refused; when every layer is thinner than T the thickest stays; a raster
 * plane is sampled exactly, a no-data cell or a mesh past the raster is
 * refused with the surface, node and extent named.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_layers.h"
#include "aq_layer_fixture.h"
#include "aq_test.h"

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

/* ---- surfaces ---------------------------------------------------------------- */

static void a_constant_surface_is_its_value_at_every_node(const aq_lfx *F, int c, const aq_mesh2d *g) {
  double z[20];
  aq_diag d;
  AQ_CHECK(aq_surface_eval(&F->m, c, g, z, &d) == AQ_OK);
  for (int i = 0; i < g->nnodes; i++) AQ_CHECK(z[i] == 7.5);
}

static void a_plane_surface_follows_its_slopes(const aq_lfx *F, int p, const aq_mesh2d *g) {
  double z[20];
  aq_diag d;
  AQ_CHECK(aq_surface_eval(&F->m, p, g, z, &d) == AQ_OK);
  for (int i = 0; i < g->nnodes; i++)
    AQ_CHECK(fabs(z[i] - (2.0 + 0.25 * g->xy[2 * i] - 0.5 * g->xy[2 * i + 1])) < 1e-14);
}

static void an_unknown_surface_is_refused(const aq_lfx *F, const aq_mesh2d *g) {
  double z[20];
  aq_diag d;
  AQ_CHECK(aq_surface_eval(&F->m, 5, g, z, &d) == AQ_ERR_ARG);
}

static void a_model_without_raster_surfaces_needs_no_raster(const aq_lfx *F) {
  AQ_CHECK(aq_layers_any_raster(&F->m) == 0);
}

/* ---- the stack: a tilted top, two layers of 3 and 2 sublayers -------------- */

typedef struct stk {
  aq_lfx F;
  aq_mesh2d *g;
  aq_stack *st;
} stk;

static int two_layer_stack(stk *k) {
  aq_lfx_init(&k->F);
  int top = aq_lfx_surface(&k->F, "top", AQ_SURF_PLANE, 20, 0.1, 0);
  int mid = aq_lfx_surface(&k->F, "mid", AQ_SURF_CONSTANT, 5, 0, 0);
  int base = aq_lfx_surface(&k->F, "base", AQ_SURF_CONSTANT, -10, 0, 0);
  aq_lfx_layer(&k->F, "upper", top, mid, 3, 1);
  aq_lfx_layer(&k->F, "lower", mid, base, 2, 7);
  k->g = grid(5, 2, 10.0, 4.0);
  k->st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&k->F.m, k->g, &k->st, &d) == AQ_OK);
  return k->st != NULL;
}

static void stk_free(stk *k) {
  aq_stack_destroy(k->st);
  aq_mesh2d_destroy(k->g);
}

static void the_stack_has_one_level_more_than_sublayers(const stk *k) {
  const aq_stack *st = k->st;
  aq_diag d;
  AQ_CHECK(aq_stack_check(st, &d) == AQ_OK);
  AQ_CHECK(st->nlevels == 6 && st->nlayers == 2 && st->nnodes == k->g->nnodes);
  AQ_CHECK(st->layer_level[0] == 0 && st->layer_level[1] == 3 && st->layer_level[2] == 5);
}

static void sublayers_carry_their_layer_index_and_material(const stk *k) {
  const aq_stack *st = k->st;
  int32_t el[5] = {0, 0, 0, 1, 1}, ei[5] = {0, 1, 2, 0, 1}, em[5] = {1, 1, 1, 7, 7};
  for (int s = 0; s < 5; s++)
    AQ_CHECK(st->sub_layer[s] == el[s] && st->sub_index[s] == ei[s] && st->sub_material[s] == em[s]);
}

static void sublayer_levels_divide_each_layer_evenly(const stk *k) {
  const aq_stack *st = k->st;
  int n = k->g->nnodes;
  for (int i = 0; i < n; i++) {
    double zt = 20 + 0.1 * k->g->xy[2 * i];
    AQ_CHECK(fabs(st->z[i] - zt) < 1e-13);
    for (int j = 1; j < 3; j++)
      AQ_CHECK(fabs(st->z[j * n + i] - (zt + (5 - zt) * j / 3.0)) < 1e-12);
    AQ_CHECK(st->z[3 * n + i] == 5.0);
    AQ_CHECK(st->z[4 * n + i] == -2.5);
    AQ_CHECK(st->z[5 * n + i] == -10.0);
  }
}

static void separate_surfaces_give_no_pinch_and_no_coincident_levels(const stk *k) {
  AQ_CHECK(k->st->npinched == 0 && k->st->has_coincident == 0 && k->st->any_raster == 0);
}

/* ---- crossing surfaces: clay_top rises above the ground for x > 6 --------- */

typedef struct crossing {
  aq_lfx F;
  aq_mesh2d *g;
  int base;
} crossing;

static void crossing_surfaces(crossing *c) {
  aq_lfx_init(&c->F);
  int top = aq_lfx_surface(&c->F, "ground", AQ_SURF_CONSTANT, 10, 0, 0);
  int mid = aq_lfx_surface(&c->F, "clay_top", AQ_SURF_PLANE, 4, 1.0, 0);
  c->base = aq_lfx_surface(&c->F, "bedrock", AQ_SURF_CONSTANT, 0, 0, 0);
  aq_lfx_layer(&c->F, "sand", top, mid, 2, 1);
  aq_lfx_layer(&c->F, "clay", mid, c->base, 1, 2);
  c->g = grid(4, 2, 8.0, 2.0);
}

static void crossing_surfaces_are_refused_naming_both_and_where(const crossing *c) {
  aq_stack *st = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&c->F.m, c->g, &st, &d);
  AQ_CHECK(s == AQ_ERR_LAYERS && st == NULL);
  AQ_CHECK_MSG(strstr(d.msg, "ground") && strstr(d.msg, "clay_top"), "%s", d.msg);
  AQ_CHECK_MSG(strstr(d.msg, "(x, y) = (8, 0)"), "%s", d.msg);
  AQ_CHECK(strcmp(d.file, "hand.aqm") == 0 && d.line == 20);
}

/* Clipped to the top, and the sand pinched out where thinner than T. */
static void min_thickness_clips_crossing_surfaces_and_pinches_out(crossing *c) {
  c->F.m.has_min_thickness = 1;
  c->F.m.min_thickness = 0.5;
  aq_stack *st = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&c->F.m, c->g, &st, &d);
  AQ_CHECK(s == AQ_OK);
  if (!st) return;
  AQ_CHECK(aq_stack_check(st, &d) == AQ_OK);
  int n = c->g->nnodes;
  for (int i = 0; i < n; i++) {
    double x = c->g->xy[2 * i], want = fmin(4 + x, 10);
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
}

static void a_model_bottom_above_its_top_is_refused_even_with_min_thickness(crossing *c) {
  c->F.param[3 * c->base] = 30;
  aq_stack *st = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&c->F.m, c->g, &st, &d);
  AQ_CHECK_MSG(s == AQ_ERR_LAYERS && strstr(d.msg, "bedrock") && strstr(d.msg, "ground"),
               "%s", d.msg);
}

/* ---- pinch rules: intermediate surfaces crossing each other, T = 0.75 ------ */

static const double PINCH_T = 0.75;

static int crossing_intermediate_surfaces(stk *k) {
  aq_lfx_init(&k->F);
  int s0 = aq_lfx_surface(&k->F, "s0", AQ_SURF_CONSTANT, 10, 0, 0);
  int s1 = aq_lfx_surface(&k->F, "s1", AQ_SURF_PLANE, 9, -0.1, 0);
  int s2 = aq_lfx_surface(&k->F, "s2", AQ_SURF_PLANE, 8, 0.15, 0.05);
  int s3 = aq_lfx_surface(&k->F, "s3", AQ_SURF_PLANE, -2, 0.5, 0.3);
  int s4 = aq_lfx_surface(&k->F, "s4", AQ_SURF_CONSTANT, 0, 0, 0);
  aq_lfx_layer(&k->F, "a", s0, s1, 2, 1);
  aq_lfx_layer(&k->F, "b", s1, s2, 3, 2);
  aq_lfx_layer(&k->F, "c", s2, s3, 1, 3);
  aq_lfx_layer(&k->F, "d", s3, s4, 2, 4);
  k->g = grid(20, 10, 20.0, 10.0);
  k->F.m.has_min_thickness = 1;
  k->F.m.min_thickness = PINCH_T;
  k->st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&k->F.m, k->g, &k->st, &d) == AQ_OK);
  return k->st != NULL;
}

/* Intermediate surfaces are clipped between the model's top and bottom. */
static void the_top_and_bottom_levels_stay_where_they_are(const stk *k) {
  aq_diag d;
  AQ_CHECK(aq_stack_check(k->st, &d) == AQ_OK);
  int n = k->g->nnodes;
  for (int i = 0; i < n; i++) AQ_CHECK(k->st->z[i] == 10.0 && k->st->z[(k->st->nlevels - 1) * n + i] == 0.0);
}

/* Non-pinched layers are never thinner than T; the stack counts the
 * pinched ones. */
static void every_layer_is_pinched_out_or_at_least_t_thick(const stk *k) {
  const aq_stack *st = k->st;
  int n = k->g->nnodes, pinched = 0;
  for (int i = 0; i < n; i++)
    for (int l = 0; l < 4; l++) {
      double t = st->z[st->layer_level[l] * n + i] - st->z[st->layer_level[l + 1] * n + i];
      AQ_CHECK(t == 0.0 || t >= PINCH_T);
      pinched += t == 0.0;
    }
  AQ_CHECK(pinched > 0 && pinched == st->npinched);
}

static void levels_never_rise_within_a_layer(const stk *k) {
  const aq_stack *st = k->st;
  int n = k->g->nnodes;
  for (int i = 0; i < n; i++)
    for (int l = 0; l < 4; l++)
      for (int q = st->layer_level[l] + 1; q < st->layer_level[l + 1]; q++)
        AQ_CHECK(st->z[q * n + i] <= st->z[(q - 1) * n + i]);
}

/* t1 touches t0 at x = 5 only: accepted, levels coincide there. */
static void zero_thickness_without_min_thickness_gives_coincident_levels(void) {
  aq_lfx G;
  aq_lfx_init(&G);
  int t0 = aq_lfx_surface(&G, "t0", AQ_SURF_CONSTANT, 5, 0, 0);
  int t1 = aq_lfx_surface(&G, "t1", AQ_SURF_PLANE, 0, 1.0, 0);
  int t2 = aq_lfx_surface(&G, "t2", AQ_SURF_CONSTANT, -5, 0, 0);
  aq_lfx_layer(&G, "x", t0, t1, 1, 1);
  aq_lfx_layer(&G, "y", t1, t2, 1, 2);
  aq_mesh2d *h = grid(5, 1, 5.0, 1.0);
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&G.m, h, &st, &d) == AQ_OK);
  if (st) {
    AQ_CHECK(st->has_coincident == 1);
    aq_stack_destroy(st);
  }
  aq_mesh2d_destroy(h);
}

/* Layer "mid" lies between two surfaces at z = 2 everywhere: without
 * min-thickness it is refused at its line (it gave exit 0 and a 3D mesh
 * without the layer, or an empty one, with no word); with min-thickness it
 * pinches out, but a model whose top and bottom coincide is refused. */
static void a_layer_of_zero_thickness_everywhere_is_refused_at_its_line(void) {
  for (int with_t = 0; with_t < 2; with_t++) {
    aq_lfx F;
    aq_lfx_init(&F);
    int a = aq_lfx_surface(&F, "a", AQ_SURF_CONSTANT, 3, 0, 0);
    int b = aq_lfx_surface(&F, "b", AQ_SURF_CONSTANT, 2, 0, 0);
    int c = aq_lfx_surface(&F, "c", AQ_SURF_PLANE, 2, 0, 0);
    int e = aq_lfx_surface(&F, "e", AQ_SURF_CONSTANT, 0, 0, 0);
    aq_lfx_layer(&F, "top", a, b, 1, 1);
    aq_lfx_layer(&F, "mid", b, c, 1, 1);
    aq_lfx_layer(&F, "low", c, e, 1, 1);
    F.m.has_min_thickness = with_t;
    F.m.min_thickness = 0.5;
    aq_mesh2d *g = grid(3, 2, 3, 2);
    aq_stack *st = NULL;
    aq_diag d;
    aq_status s = aq_stack_build(&F.m, g, &st, &d);
    if (with_t) {
      AQ_CHECK_MSG(s == AQ_OK, "with min-thickness: %s", d.msg);
    } else {
      AQ_CHECK_MSG(s == AQ_ERR_LAYERS && d.line == F.m.layer_line[1] && strstr(d.msg, "'mid' has zero thickness everywhere"),
                   "zero layer: %d line %d: %s", (int)s, d.line, d.msg);
      AQ_CHECK(st == NULL);
    }
    aq_stack_destroy(st);
    /* a one-layer model of zero thickness: empty with or without T */
    aq_lfx G;
    aq_lfx_init(&G);
    int p = aq_lfx_surface(&G, "p", AQ_SURF_CONSTANT, 1, 0, 0);
    int q = aq_lfx_surface(&G, "q", AQ_SURF_CONSTANT, 1, 0, 0);
    aq_lfx_layer(&G, "only", p, q, 2, 1);
    G.m.has_min_thickness = with_t;
    G.m.min_thickness = 0.5;
    st = NULL;
    s = aq_stack_build(&G.m, g, &st, &d);
    AQ_CHECK_MSG(s == AQ_ERR_LAYERS && d.line == G.m.layer_line[0], "empty model (T %d): %d: %s", with_t, (int)s, d.msg);
    AQ_CHECK(st == NULL);
    aq_mesh2d_destroy(g);
  }
}

/* ---- layer lists ------------------------------------------------------------- */

static void a_model_without_layers_is_refused(const aq_lfx *F, const aq_mesh2d *g) {
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F->m, g, &st, &d) == AQ_ERR_MODEL);
}

/* Layer "two" starts at a, not at the bottom of "one" above it. */
static void a_layer_not_starting_at_the_bottom_above_is_refused_at_its_line(aq_lfx *F, const aq_mesh2d *g) {
  int a = aq_lfx_surface(F, "a", AQ_SURF_CONSTANT, 3, 0, 0);
  int b = aq_lfx_surface(F, "b", AQ_SURF_CONSTANT, 2, 0, 0);
  int c = aq_lfx_surface(F, "c", AQ_SURF_CONSTANT, 1, 0, 0);
  aq_lfx_layer(F, "one", a, b, 1, 1);
  aq_lfx_layer(F, "two", a, c, 1, 1);
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F->m, g, &st, &d) == AQ_ERR_MODEL && d.line == 21);
}

/* Every layer thinner than T = 5 while top > bottom: the thickest stays. */
static void when_every_layer_is_thinner_than_t_the_thickest_stays(void) {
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

/* ---- raster surfaces ------------------------------------------------------------ */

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

/* dem: the plane z = 3 + 0.5 x - 0.25 y; holey: the same with a no-data
 * cell; g: nodes inside the hull of the cell centres. */
typedef struct rasters {
  char dir[32], p1[256], p2[256];
  aq_lfx F;
  int dem, holey;
  aq_mesh2d *g;
} rasters;

static int raster_surfaces(rasters *R) {
  snprintf(R->dir, sizeof R->dir, "/tmp/aq_test_layers_XXXXXX");
  if (!mkdtemp(R->dir)) { AQ_CHECK(!"mkdtemp"); return 0; }
  snprintf(R->p1, sizeof R->p1, "%s/plane.asc", R->dir);
  snprintf(R->p2, sizeof R->p2, "%s/hole.asc", R->dir);
  AQ_CHECK(write_asc(R->p1, 0) && write_asc(R->p2, 1));
  aq_lfx_init(&R->F);
  R->dem = aq_lfx_surface(&R->F, "dem", AQ_SURF_RASTER, 0, 0, 0);
  R->F.spath[R->dem] = R->p1;
  R->holey = aq_lfx_surface(&R->F, "holey", AQ_SURF_RASTER, 0, 0, 0);
  R->F.spath[R->holey] = R->p2;
  int base = aq_lfx_surface(&R->F, "base", AQ_SURF_CONSTANT, -20, 0, 0);
  aq_lfx_layer(&R->F, "aquifer", R->dem, base, 2, 1);
  R->g = grid(5, 4, 10.0, 8.0);
  for (int i = 0; i < R->g->nnodes; i++) { R->g->xy[2 * i] += 1.0; R->g->xy[2 * i + 1] += 1.0; }
  return 1;
}

static void rasters_free(rasters *R) {
  aq_mesh2d_destroy(R->g);
  remove(R->p1);
  remove(R->p2);
  rmdir(R->dir);
}

static void a_model_with_a_raster_surface_says_so(const rasters *R) {
  AQ_CHECK(aq_layers_any_raster(&R->F.m) == 1);
}

/* Inside the hull of the cell centres a plane is sampled exactly, and the
 * stack on it is valid.  0 when built without GDAL (checks skipped). */
static int a_raster_plane_is_sampled_exactly_inside_the_cell_centres(const rasters *R) {
  double z[64];
  aq_diag d;
  aq_status s = aq_surface_eval(&R->F.m, R->dem, R->g, z, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    fprintf(stderr, "test_layers: raster checks skipped (built without GDAL)\n");
    return 0;
  }
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  for (int i = 0; i < R->g->nnodes; i++)
    AQ_CHECK(fabs(z[i] - (3 + 0.5 * R->g->xy[2 * i] - 0.25 * R->g->xy[2 * i + 1])) < 1e-12);
  aq_stack *st = NULL;
  AQ_CHECK(aq_stack_build(&R->F.m, R->g, &st, &d) == AQ_OK);
  if (st) {
    AQ_CHECK(st->any_raster == 1 && aq_stack_check(st, &d) == AQ_OK);
    aq_stack_destroy(st);
  }
  return 1;
}

static void a_no_data_cell_under_the_mesh_is_refused_naming_the_surface(const rasters *R) {
  double z[64];
  aq_diag d;
  aq_status s = aq_surface_eval(&R->F.m, R->holey, R->g, z, &d);
  AQ_CHECK_MSG(s == AQ_ERR_LAYERS && strstr(d.msg, "holey") && strstr(d.msg, "no-data"),
               "%s", d.msg);
}

static void a_mesh_past_the_raster_is_refused_naming_the_node_and_the_extent(const rasters *R) {
  aq_mesh2d *w = grid(7, 4, 14.0, 8.0);
  aq_stack *st = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&R->F.m, w, &st, &d);
  AQ_CHECK_MSG(s == AQ_ERR_LAYERS && st == NULL && strstr(d.msg, "dem") &&
                   strstr(d.msg, "(x, y) = (14, 0)") && strstr(d.msg, "outside") &&
                   strstr(d.msg, "extent x 0 .. 12, y 0 .. 10"),
               "%s", d.msg);
  AQ_CHECK(strcmp(d.file, "hand.aqm") == 0 && d.line == 10);
  aq_mesh2d_destroy(w);
}

int main(void) {
  aq_lfx S;
  aq_lfx_init(&S);
  int flat = aq_lfx_surface(&S, "flat", AQ_SURF_CONSTANT, 7.5, 0, 0);
  int tilt = aq_lfx_surface(&S, "tilt", AQ_SURF_PLANE, 2.0, 0.25, -0.5);
  aq_mesh2d *g = grid(4, 3, 8.0, 3.0);
  a_constant_surface_is_its_value_at_every_node(&S, flat, g);
  a_plane_surface_follows_its_slopes(&S, tilt, g);
  an_unknown_surface_is_refused(&S, g);
  a_model_without_raster_surfaces_needs_no_raster(&S);
  aq_mesh2d_destroy(g);

  stk k;
  if (two_layer_stack(&k)) {
    the_stack_has_one_level_more_than_sublayers(&k);
    sublayers_carry_their_layer_index_and_material(&k);
    sublayer_levels_divide_each_layer_evenly(&k);
    separate_surfaces_give_no_pinch_and_no_coincident_levels(&k);
  }
  stk_free(&k);

  crossing c;
  crossing_surfaces(&c);
  crossing_surfaces_are_refused_naming_both_and_where(&c);
  min_thickness_clips_crossing_surfaces_and_pinches_out(&c);
  a_model_bottom_above_its_top_is_refused_even_with_min_thickness(&c);
  aq_mesh2d_destroy(c.g);

  if (crossing_intermediate_surfaces(&k)) {
    the_top_and_bottom_levels_stay_where_they_are(&k);
    every_layer_is_pinched_out_or_at_least_t_thick(&k);
    levels_never_rise_within_a_layer(&k);
    zero_thickness_without_min_thickness_gives_coincident_levels();
  a_layer_of_zero_thickness_everywhere_is_refused_at_its_line();
  }
  stk_free(&k);

  aq_lfx L;
  aq_lfx_init(&L);
  g = grid(2, 2, 1, 1);
  a_model_without_layers_is_refused(&L, g);
  a_layer_not_starting_at_the_bottom_above_is_refused_at_its_line(&L, g);
  aq_mesh2d_destroy(g);
  when_every_layer_is_thinner_than_t_the_thickest_stays();

  rasters R;
  if (raster_surfaces(&R)) {
    a_model_with_a_raster_surface_says_so(&R);
    if (a_raster_plane_is_sampled_exactly_inside_the_cell_centres(&R)) {
      a_no_data_cell_under_the_mesh_is_refused_naming_the_surface(&R);
      a_mesh_past_the_raster_is_refused_naming_the_node_and_the_extent(&R);
    }
    rasters_free(&R);
  }
  return aq_test_result("test_layers");
}
