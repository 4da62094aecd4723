/* test_layer_volume.c -- the volume oracle (extrude/aq_layer_volume.h) on
 * meshes made as the program makes them (aq_pipeline2d_run, then
 * aq_stack_build and aq_extrude):
 *   - closed forms: a 100 x 100 square with constant surfaces 0 / -10 /
 *     -30 holds exactly 1e5 and 2e5; a plane top over it the plane's
 *     integral; a square with a hole, translated far from the origin;
 *   - a pinch-out model (min-thickness, a surface crossing the top), in
 *     quad and tri mode: the total is top minus bottom exactly, the
 *     pinched layer's volume lies between the closed forms with and
 *     without the pinch, columns split and slots drop;
 *   - a raster surface (tests/data/rasters/plane.asc);
 *   - the bundled examples/basin.aqm (two layers), both modes;
 *   - mutations the oracle must refuse: a cell dropped (the last one or
 *     one in the middle), a node elevation moved (by 1 and by 1e-3), the
 *     layer ids of two cells or of two whole layers swapped (materials
 *     swapped along, so that only the volumes tell), a sublayer id moved.
 * Every figure is printed, and the worst relative error seen. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_extrude.h"
#include "aq_layer_volume.h"
#include "aq_layers.h"
#include "aq_pipeline2d.h"
#include "aq_test.h"

static double worst_rel = 0.0; /* over every mesh that must pass */

/* One model meshed to 3D, everything owned. */
typedef struct built {
  aq_model *src;
  aq_pipeline2d p;
  aq_mesh3d *m3;
} built;

static void built_free(built *b) {
  aq_mesh3d_destroy(b->m3);
  aq_pipeline2d_free(&b->p);
  aq_model_destroy(b->src);
  memset(b, 0, sizeof *b);
}

/* Mesh text (name: for messages and raster paths) in one element mode. */
static int build(const char *name, const char *text, int elements, built *b) {
  memset(b, 0, sizeof *b);
  aq_diag d;
  aq_stack *st = NULL;
  aq_status s = aq_model_parse(text, name, &b->src, &d);
  if (!s) {
    aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
    o.elements = elements;
    s = aq_pipeline2d_run(b->src, &o, &b->p, &d);
  }
  if (!s) s = aq_stack_build(b->p.model, b->p.mesh, &st, &d);
  if (!s) s = aq_extrude(b->p.mesh, st, &b->m3, &d);
  aq_stack_destroy(st);
  if (!s) s = aq_mesh3d_check(b->m3, b->p.mesh, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, d.msg);
  return s == AQ_OK;
}

/* Run the oracle; it must pass.  Out: *v (caller frees). */
static int passes(const char *name, const built *b, aq_layer_volume *v) {
  aq_diag d;
  aq_status s = aq_mesh3d_check_layers(b->m3, b->p.mesh, b->p.model, v, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: the oracle refuses a good mesh: %s", name, d.msg);
  if (s != AQ_OK) return 0;
  printf("%-28s %8d cells %5d split:", name, (int)b->m3->ncells, (int)v->nsplit_columns);
  for (int32_t l = 0; l < v->nlayers; l++)
    printf(" L%d %.10g (rel %.1e)", (int)l, v->mesh[l], v->rel_error[l]);
  printf(" total %.10g (rel %.1e)\n", v->total_mesh, v->total_rel_error);
  if (v->max_rel_error > worst_rel) worst_rel = v->max_rel_error;
  for (int32_t l = 0; l < v->nlayers; l++) {
    AQ_CHECK_MSG(v->mesh[l] >= 0 && v->expected[l] >= 0, "%s layer %d", name, (int)l);
    AQ_CHECK(v->expected_cells[l] == v->mesh_cells[l]);
  }
  return 1;
}

/* The oracle must refuse; its message must contain `want`. */
static void refuses(const char *what, const built *b, const char *want) {
  aq_diag d;
  aq_layer_volume v;
  aq_status s = aq_mesh3d_check_layers(b->m3, b->p.mesh, b->p.model, &v, &d);
  AQ_CHECK_MSG(s == AQ_ERR_INTERNAL, "%s: the oracle accepts it (status %d)", what, (int)s);
  if (s != AQ_OK) {
    AQ_CHECK_MSG(strstr(d.msg, want) != NULL, "%s: message '%s' lacks '%s'", what, d.msg, want);
    printf("mutation %-30s refused: %s\n", what, d.msg);
  }
  aq_layer_volume_free(&v);
}

static int close_rel(double a, double b, double tol) {
  return fabs(a - b) <= tol * fabs(b);
}

/* ---- closed forms ------------------------------------------------------- */

static const char *square_head =
    "aqmesh 1\n"
    "point 1 0 0 7\npoint 2 100 0 7\npoint 3 100 100 7\npoint 4 0 100 7\n"
    "domain sq material 1\nloop 1 2 3 4\n";

static char *with(const char *head, const char *tail) {
  size_t n = strlen(head) + strlen(tail) + 1;
  char *t = malloc(n);
  snprintf(t, n, "%s%s", head, tail);
  return t;
}

static void test_constant(void) {
  char *t = with(square_head,
                 "surface top constant 0\nsurface mid constant -10\nsurface bot constant -30\n"
                 "layer upper top mid sublayers 2 material 7\n"
                 "layer lower mid bot sublayers 3 material 8\n");
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    if (!build("square constant", t, el, &b)) continue;
    if (passes(el ? "square constant (tri)" : "square constant (quad)", &b, &v)) {
      AQ_CHECK_MSG(close_rel(v.expected[0], 1e5, 1e-12), "%.17g", v.expected[0]);
      AQ_CHECK_MSG(close_rel(v.expected[1], 2e5, 1e-12), "%.17g", v.expected[1]);
      AQ_CHECK_MSG(close_rel(v.mesh[0], 1e5, 1e-12), "%.17g", v.mesh[0]);
      AQ_CHECK_MSG(close_rel(v.mesh[1], 2e5, 1e-12), "%.17g", v.mesh[1]);
      AQ_CHECK(close_rel(v.total_expected, 3e5, 1e-12));
      AQ_CHECK(v.expected_cells[0] == 2 * b.p.mesh->nelems);
      AQ_CHECK(v.expected_cells[1] == 3 * b.p.mesh->nelems);
      AQ_CHECK(v.nsplit_columns == 0);
    }
    aq_layer_volume_free(&v);
    built_free(&b);
  }
  free(t);
}

/* A plane top z = 50 + 0.1 x + 0.2 y over a plane middle z = 5 - 0.05 x
 * and a constant bottom -20: over [0, 100]^2 the layers hold exactly
 * (45 + 0.15*50 + 0.2*50) 1e4 = 6.25e5 and (25 - 0.05*50) 1e4 = 2.25e5
 * (nodal interpolation of a linear function is exact). */
static void test_plane(void) {
  char *t = with(square_head,
                 "surface top plane 50 0.1 0.2\nsurface mid plane 5 -0.05 0\n"
                 "surface bot constant -20\n"
                 "layer a top mid sublayers 3 material 1\n"
                 "layer b mid bot sublayers 1 material 2\n");
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    if (!build("square plane", t, el, &b)) continue;
    if (passes(el ? "square plane (tri)" : "square plane (quad)", &b, &v)) {
      AQ_CHECK_MSG(close_rel(v.expected[0], 6.25e5, 1e-12), "%.17g", v.expected[0]);
      AQ_CHECK_MSG(close_rel(v.expected[1], 2.25e5, 1e-12), "%.17g", v.expected[1]);
      AQ_CHECK(close_rel(v.mesh[0], 6.25e5, 1e-12) && close_rel(v.mesh[1], 2.25e5, 1e-12));
    }
    aq_layer_volume_free(&v);
    built_free(&b);
  }
  free(t);
}

/* A 200 x 100 rectangle with a 50 x 40 hole, translated to (5e5, 2.7e6),
 * plane top: area 18000, top mean over the domain from its centroid. */
static void test_far_hole(void) {
  const char *t =
      "aqmesh 1\n"
      "point 1 500000 2700000 9\npoint 2 500200 2700000 9\npoint 3 500200 2700100 9\n"
      "point 4 500000 2700100 9\npoint 5 500020 2700030 6\npoint 6 500070 2700030 6\n"
      "point 7 500070 2700070 6\npoint 8 500020 2700070 6\n"
      "domain ring material 1\nloop 1 2 3 4\nloop 5 6 7 8\n"
      "surface top plane -4999 0.01 0.002\nsurface bot constant 300\n"
      "layer only top bot sublayers 2 material 3\n";
  /* centroid: (20000*(100,50) - 2000*(45,50)) / 18000 relative to point 1 */
  double cx = 500000 + (20000.0 * 100 - 2000.0 * 45) / 18000.0, cy = 2700000 + 50.0;
  double want = 18000.0 * (-4999 + 0.01 * cx + 0.002 * cy - 300);
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    if (!build("far hole", t, el, &b)) continue;
    if (passes(el ? "far hole (tri)" : "far hole (quad)", &b, &v)) {
      AQ_CHECK_MSG(close_rel(v.expected[0], want, 1e-11), "%.17g vs %.17g", v.expected[0], want);
      AQ_CHECK_MSG(close_rel(v.mesh[0], want, 1e-11), "%.17g vs %.17g", v.mesh[0], want);
    }
    aq_layer_volume_free(&v);
    built_free(&b);
  }
}

/* ---- pinch-out ------------------------------------------------------------- */

/* Middle surface z = -5 + 0.07 x + 0.03 y crosses the top z = 0 along a
 * slanted line; min-thickness 1.  Layer "upper" is 5 - 0.07x - 0.03y
 * thick where that is >= 1, pinched (0) where it is thinner; the total
 * stays 20 x 1e4.  Continuous closed forms bracket its volume. */
static void test_pinch(void) {
  char *t = with(square_head,
                 "surface top constant 0\nsurface mid plane -5 0.07 0.03\n"
                 "surface bot constant -20\n"
                 "layer upper top mid sublayers 2 material 1\n"
                 "layer lower mid bot sublayers 2 material 2\n"
                 "option min-thickness 1\n");
  /* Volume of max(0, 5 - 0.07x - 0.03y) over the square (the part with
   * thickness >= 0) and of the part with thickness >= 1, by midpoint sums. */
  double v0 = 0, v1 = 0, h = 0.01;
  for (double x = h / 2; x < 100; x += h)
    for (double y = h / 2; y < 100; y += h) {
      double th = 5 - 0.07 * x - 0.03 * y;
      if (th > 0) v0 += th * h * h;
      if (th >= 1) v1 += th * h * h;
    }
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    if (!build("pinch", t, el, &b)) continue;
    if (passes(el ? "pinch (tri)" : "pinch (quad)", &b, &v)) {
      AQ_CHECK_MSG(close_rel(v.total_expected, 2e5, 1e-12), "%.17g", v.total_expected);
      AQ_CHECK_MSG(close_rel(v.total_mesh, 2e5, 1e-12), "%.17g", v.total_mesh);
      AQ_CHECK_MSG(v.mesh[0] > 0.9 * v1 && v.mesh[0] < 1.1 * v0, "upper %.9g, bracket %.9g %.9g",
                   v.mesh[0], v1, v0);
      AQ_CHECK(b.m3->ndropped > 0);
      AQ_CHECK(v.expected_cells[0] < 2 * b.p.mesh->nelems + 2 * v.nsplit_columns);
      if (el == 0) AQ_CHECK(v.nsplit_columns > 0);
      printf("  pinch: upper %.6g (continuous %.6g .. %.6g), %d slots dropped\n", v.mesh[0], v1,
             v0, (int)b.m3->ndropped);
    }
    aq_layer_volume_free(&v);
    built_free(&b);
  }
  free(t);
}

/* ---- raster ------------------------------------------------------------------ */

static void test_raster(void) {
  char name[1024];
  snprintf(name, sizeof name, "%s/rasters/raster_volume.aqm", AQ_TEST_DATA);
  const char *t =
      "aqmesh 1\n"
      "point 1 101 201 3\npoint 2 139 201 3\npoint 3 139 229 3\npoint 4 101 229 3\n"
      "domain r material 1\nloop 1 2 3 4\n"
      "surface dem raster plane.asc\nsurface base constant -5\n"
      "layer top dem base sublayers 3 material 1\n";
  aq_model *probe = NULL;
  aq_diag d;
  if (aq_model_parse(t, name, &probe, &d) != AQ_OK) {
    AQ_CHECK_MSG(0, "raster model: %s", d.msg);
    return;
  }
  aq_stack *st = NULL;
  aq_mesh2d *tiny = aq_mesh2d_new(1, 1, 1);
  tiny->nnodes = 1;
  tiny->xy[0] = 110, tiny->xy[1] = 210;
  aq_status s = aq_stack_build(probe, tiny, &st, &d);
  aq_stack_destroy(st);
  aq_mesh2d_destroy(tiny);
  aq_model_destroy(probe);
  if (s == AQ_ERR_UNAVAILABLE) {
    fprintf(stderr, "test_layer_volume: raster check skipped (built without GDAL)\n");
    return;
  }
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    if (!build(name, t, el, &b)) continue;
    passes(el ? "raster (tri)" : "raster (quad)", &b, &v);
    aq_layer_volume_free(&v);
    built_free(&b);
  }
}

/* ---- the bundled example ------------------------------------------------------ */

static void test_basin(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/basin.aqm", AQ_EXAMPLES_DIR);
  char *t = aq_test_read_file(path);
  AQ_CHECK_MSG(t != NULL, "cannot read %s", path);
  if (!t) return;
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    if (!build(path, t, el, &b)) continue;
    if (passes(el ? "basin.aqm (tri)" : "basin.aqm (quad)", &b, &v)) {
      AQ_CHECK(v.nlayers == 2);
      /* aquitard: 40 down to -60 under the whole basin: 100 x area */
      double area = 0;
      for (int32_t e = 0; e < b.p.mesh->nelems; e++) {
        const int32_t *q = b.p.mesh->conn + 4 * (size_t)e;
        int nv = q[3] < 0 ? 3 : 4;
        for (int k = 0; k < nv; k++) {
          const double *p0 = b.p.mesh->xy + 2 * (size_t)q[k];
          const double *p1 = b.p.mesh->xy + 2 * (size_t)q[(k + 1) % nv];
          area += 0.5 * (p0[0] * p1[1] - p1[0] * p0[1]);
        }
      }
      AQ_CHECK_MSG(close_rel(v.expected[1], 100.0 * area, 1e-9), "%.17g vs %.17g",
                   v.expected[1], 100.0 * area);
    }
    aq_layer_volume_free(&v);
    built_free(&b);
  }
  free(t);
}

/* ---- mutations ------------------------------------------------------------------ */

/* Remove cell c from m (in place). */
static void drop_cell(aq_mesh3d *m, int32_t c) {
  int32_t a = m->offsets[c], n = m->offsets[c + 1] - a, tot = m->offsets[m->ncells];
  memmove(m->conn + a, m->conn + a + n, sizeof(int32_t) * (size_t)(tot - a - n));
  for (int32_t k = c; k + 1 < m->ncells; k++) {
    m->offsets[k + 1] = m->offsets[k + 2] - n;
    m->types[k] = m->types[k + 1];
    m->material[k] = m->material[k + 1];
    m->layer[k] = m->layer[k + 1];
    m->sublayer[k] = m->sublayer[k + 1];
    m->domain[k] = m->domain[k + 1];
  }
  m->ncells--;
}

/* An interior node of level `level`: over the 2D node nearest (50, 50). */
static int32_t node_near_centre(const aq_mesh3d *m, const aq_mesh2d *m2, int32_t level) {
  int32_t best = -1;
  double bd = INFINITY;
  for (int32_t n = 0; n < m->nnodes; n++) {
    if (m->node_level[n] != level) continue;
    const double *p = m2->xy + 2 * (size_t)m->node2d[n];
    double dd = (p[0] - 50) * (p[0] - 50) + (p[1] - 50) * (p[1] - 50);
    if (dd < bd) bd = dd, best = n;
  }
  return best;
}

static void test_mutations(void) {
  char *t = with(square_head,
                 "surface top plane 0 0.01 0\nsurface mid constant -10\nsurface bot constant -30\n"
                 "layer upper top mid sublayers 2 material 7\n"
                 "layer lower mid bot sublayers 3 material 8\n");
  char *tp = with(square_head,
                  "surface top constant 0\nsurface mid plane -5 0.07 0.03\n"
                  "surface bot constant -20\n"
                  "layer upper top mid sublayers 2 material 1\n"
                  "layer lower mid bot sublayers 2 material 2\n"
                  "option min-thickness 1\n");
  for (int el = 0; el < 2; el++) {
    built b;
    aq_layer_volume v;
    /* the unmutated mesh passes */
    if (!build("mutations", t, el, &b)) continue;
    passes("mutation base", &b, &v);
    aq_layer_volume_free(&v);
    built_free(&b);

    if (build("mutations", t, el, &b)) { /* the last cell dropped */
      b.m3->ncells--;
      refuses("last cell dropped", &b, "layer 'lower'");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* a cell in the middle of layer 0 */
      int32_t c = 0;
      while (c < b.m3->ncells && !(b.m3->layer[c] == 0 && b.m3->sublayer[c] == 1)) c++;
      drop_cell(b.m3, c + 7);
      refuses("middle cell dropped", &b, "layer 'upper'");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* top node raised by 1 */
      int32_t n = node_near_centre(b.m3, b.p.mesh, 0);
      b.m3->xyz[3 * (size_t)n + 2] += 1.0;
      refuses("top elevation +1", &b, "layer 'upper'");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* interface node lowered by 1e-3 */
      int32_t n = node_near_centre(b.m3, b.p.mesh, 2);
      b.m3->xyz[3 * (size_t)n + 2] -= 1e-3;
      refuses("interface elevation -1e-3", &b, "layer '");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* two cells swap layer (and material) */
      int32_t c0 = 5, c1 = b.m3->ncells - 5;
      AQ_CHECK(b.m3->layer[c0] == 0 && b.m3->layer[c1] == 1);
      b.m3->layer[c0] = 1, b.m3->material[c0] = 8, b.m3->sublayer[c0] = 0;
      b.m3->layer[c1] = 0, b.m3->material[c1] = 7, b.m3->sublayer[c1] = 0;
      refuses("two cells swap layers", &b, "layer 'upper'");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* whole layers swap ids (and materials) */
      for (int32_t c = 0; c < b.m3->ncells; c++) {
        int32_t l = b.m3->layer[c];
        b.m3->layer[c] = 1 - l;
        b.m3->material[c] = l == 0 ? 8 : 7;
        b.m3->sublayer[c] = 0;
      }
      refuses("layer ids swapped", &b, "layer 'upper'");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* a cell moved to another sublayer */
      b.m3->sublayer[3] = 1;
      refuses("sublayer id moved", &b, "sublayer");
      built_free(&b);
    }
    if (build("mutations", t, el, &b)) { /* a cell claims another domain */
      b.m3->domain[3] = 1;
      refuses("domain id changed", &b, "domain");
      built_free(&b);
    }
    /* the mesh of one model against another: a surface 1e-6 lower, a
     * larger min-thickness (so the oracle reads the model, not the stack) */
    if (build("mutations", t, el, &b)) {
      const char *subs[2][2] = {{"surface mid constant -10\n", "surface mid constant -10.000001\n"},
                                {"layer lower mid bot sublayers 3 material 8\n",
                                 "layer lower mid bot sublayers 3 material 8\n"
                                 "option min-thickness 0\n"}};
      for (int k = 0; k < 2; k++) {
        char *other = malloc(strlen(t) + 64);
        const char *at = strstr(t, subs[k][0]);
        size_t pre = (size_t)(at - t);
        memcpy(other, t, pre);
        strcpy(other + pre, subs[k][1]);
        strcat(other, at + strlen(subs[k][0]));
        aq_model *md = NULL;
        aq_diag d;
        AQ_CHECK(aq_model_parse(other, "other", &md, &d) == AQ_OK);
        aq_status s = md ? aq_mesh3d_check_layers(b.m3, b.p.mesh, md, NULL, &d) : AQ_OK;
        /* min-thickness 0 changes nothing here: both must agree */
        if (k == 0) {
          AQ_CHECK_MSG(s == AQ_ERR_INTERNAL && strstr(d.msg, "layer 'upper'"),
                       "a surface 1e-6 lower: status %d", (int)s);
          if (s) printf("mutation %-30s refused: %s\n", "model surface -1e-6", d.msg);
        } else {
          AQ_CHECK_MSG(s == AQ_OK, "min-thickness 0: %s", d.msg);
        }
        aq_model_destroy(md);
        free(other);
      }
      built_free(&b);
    }
    if (build("mutations pinch", tp, el, &b)) { /* min-thickness 1 -> 1.5 */
      char *other = with(tp, "option min-thickness 1.5\n");
      char *dup = strstr(other, "option min-thickness 1\n");
      memcpy(dup, "#", 1); /* the first option line becomes a comment */
      aq_model *md = NULL;
      aq_diag d;
      AQ_CHECK(aq_model_parse(other, "other", &md, &d) == AQ_OK);
      aq_status s = md ? aq_mesh3d_check_layers(b.m3, b.p.mesh, md, NULL, &d) : AQ_OK;
      AQ_CHECK_MSG(s == AQ_ERR_INTERNAL, "min-thickness 1.5: status %d", (int)s);
      if (s) printf("mutation %-30s refused: %s\n", "model min-thickness 1.5", d.msg);
      aq_model_destroy(md);
      free(other);
      built_free(&b);
    }
    /* the pinch-out mesh: a pinched (merged) node raised, a cell dropped */
    if (build("mutations pinch", tp, el, &b)) {
      passes("mutation pinch base", &b, &v);
      aq_layer_volume_free(&v);
      int32_t n = node_near_centre(b.m3, b.p.mesh, 2);
      b.m3->xyz[3 * (size_t)n + 2] += 0.5;
      refuses("pinch: interface +0.5", &b, "layer '");
      built_free(&b);
    }
    if (build("mutations pinch", tp, el, &b)) {
      drop_cell(b.m3, b.m3->ncells / 3);
      refuses("pinch: cell dropped", &b, "layer '");
      built_free(&b);
    }
  }
  free(t);
  free(tp);
}

int main(void) {
  test_constant();
  test_plane();
  test_far_hole();
  test_pinch();
  test_raster();
  test_basin();
  test_mutations();
  printf("worst relative volume error over the meshes that pass: %.2e\n", worst_rel);
  AQ_CHECK(worst_rel < 1e-9);
  return aq_test_result("test_layer_volume");
}
