/* test_coverage.c -- every domain meshed whole (issue 14).
 *
 *  1. regression models of the lost-loop-point defect, through the
 *     program's own pipeline (aq_pipeline2d_run), in quad and tri mode,
 *     held to their closed-form areas: the nested square, the rotated
 *     thin strip, a triangle domain written after another loop, grids
 *     whose loops are chained (each starts where the one before ended);
 *  2. the coverage oracle is not fooled: a mesh with an element dropped,
 *     a boundary node pushed off its edge, an element in the wrong domain,
 *     or a model that differs from the mesh's, is refused;
 *  3. curved domains: a closed spline through points of a circle has
 *     nearly the circle's area, and the oracle's chord area is what the
 *     polygonal mesh leaves out.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_coverage.h"
#include "aq_meta.h"
#include "aq_pipeline2d.h"
#include "aq_randmodel.h"
#include "aq_quad_test.h"
#include "aq_test.h"

/* The regression models, in tests/data/models/. */
static char *model_text(const char *file) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/%s", AQ_TEST_DATA, file);
  char *t = aq_test_read_file(path);
  AQ_CHECK_MSG(t != NULL, "cannot read %s", path);
  return t;
}


/* Mesh `text` in both modes; every domain's mesh area against the
 * closed form want[dom] (relative tol). */
static void whole(const char *name, const char *text, const double *want, double tol) {
  for (int el = 0; el < 2; el++) {
    aq_model *src = NULL;
    aq_pipeline2d p;
    aq_diag d;
    aq_diag_clear(&d);
    aq_status s = aq_test_mesh_text(name, text, el ? AQ_ELEM_TRI : AQ_ELEM_QUAD, &src, &p, &d);
    AQ_CHECK_MSG(s == AQ_OK, "%s (%s): %s", name, el ? "tri" : "quad", d.msg);
    for (int32_t dom = 0; s == AQ_OK && dom < src->ndomains; dom++) {
      double a = p.coverage.mesh_area[dom] + p.coverage.chord_area[dom];
      AQ_CHECK_MSG(fabs(a - want[dom]) <= tol * want[dom], "%s (%s) domain %s: area %.12g, want %.12g",
                   name, el ? "tri" : "quad", src->domain_name[dom], a, want[dom]);
    }
    if (s == AQ_OK) printf("%-12s %s: %d elements, area error %.1e\n", name, el ? "tri " : "quad",
                           (int)p.mesh->nelems, p.coverage.max_rel_error);
    aq_pipeline2d_free(&p);
    aq_model_destroy(src);
  }
}

static void regression_models(void) {
  const double nest[2] = {240.0 - 24.0, 24.0}, strip[2] = {20.0, 300.0}, tri[2] = {100.0, 30.0};
  char *t_nest = model_text("nest.aqm"), *t_strip = model_text("thin_strip_rotated.aqm");
  char *t_tri = model_text("triangle_after_square.aqm");
  if (!t_nest || !t_strip || !t_tri) { free(t_nest); free(t_strip); free(t_tri); return; }
  whole("nest", t_nest, nest, 1e-12);
  whole("strip", t_strip, strip, 1e-5); /* the file's coordinates have 6 decimals */
  whole("triangle", t_tri, tri, 1e-12);
  char *chained = aq_meta_variant(t_nest, AQ_META_CHAIN, 1, 0, 0);
  AQ_CHECK(chained != NULL);
  if (chained) whole("nest-chain", chained, nest, 1e-12);
  free(chained);
  for (int k = 0; k < 6; k++) { /* grids, loops chained: 100 m2 a square */
    int nx = 2 + k % 3, ny = 2 + k / 3;
    char *g = aq_randmodel_grid(100 + (uint64_t)k, nx, ny);
    char *c = g ? aq_meta_variant(g, AQ_META_CHAIN, (uint64_t)k, 0, 0) : NULL;
    AQ_CHECK(c != NULL);
    double want[16];
    for (int i = 0; i < 16; i++) want[i] = 100.0;
    char name[32];
    snprintf(name, sizeof name, "grid-%dx%d", nx, ny);
    if (c) whole(name, c, want, 1e-12);
    free(g);
    free(c);
  }
  free(t_nest); free(t_strip); free(t_tri);
}

/* ---- the oracle refuses what is wrong ------------------------------------ */

static void expect_refused(const char *what, const aq_mesh2d *m, const aq_model *md, const char *needle) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_coverage_check(m, md, NULL, &d);
  AQ_CHECK_MSG(s == AQ_ERR_INTERNAL, "%s: accepted (status %d)", what, (int)s);
  AQ_CHECK_MSG(strstr(d.msg, needle) != NULL, "%s: message '%s' lacks '%s'", what, d.msg, needle);
  printf("refused (%s): %s\n", what, d.msg);
}

static void oracle_refuses(void) {
  char *t_nest = model_text("nest.aqm");
  if (!t_nest) return;
  aq_model *src = NULL;
  aq_pipeline2d p;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_test_mesh_text("nest", t_nest, AQ_ELEM_TRI, &src, &p, &d);
  AQ_CHECK_MSG(s == AQ_OK, "nest: %s", d.msg);
  if (s) { aq_pipeline2d_free(&p); aq_model_destroy(src); free(t_nest); return; }
  aq_mesh2d *m = p.mesh;
  AQ_CHECK(aq_coverage_check(m, src, NULL, &d) == AQ_OK);

  m->nelems--; /* one triangle missing */
  expect_refused("element dropped", m, src, "missing");
  m->nelems++;

  int32_t e = 0; /* one element in the other domain */
  m->elem_domain[e] = 1 - m->elem_domain[e];
  expect_refused("element in the wrong domain", m, src, "domain");
  m->elem_domain[e] = 1 - m->elem_domain[e];

  int32_t v = -1; /* a boundary node inside an edge, pushed off it */
  for (int32_t i = 0; i < m->nnodes && v < 0; i++)
    if (m->node_kind[i] == AQ_NODE_LINE && m->xy[2 * i + 1] == 0.0) v = i;
  AQ_CHECK(v >= 0);
  if (v >= 0) {
    m->xy[2 * v + 1] = 0.01;
    expect_refused("node off its edge", m, src, "does not follow");
    m->xy[2 * v + 1] = 0.0;
  }
  AQ_CHECK(aq_coverage_check(m, src, NULL, &d) == AQ_OK);

  /* the same mesh against another model: the hole made larger */
  char *other = strdup(t_nest);
  char *at = other ? strstr(other, "point 6 12 4") : NULL;
  if (at) memcpy(at, "point 6 13 4", 12);
  aq_model *md2 = NULL;
  AQ_CHECK(other && aq_model_parse(other, "other", &md2, &d) == AQ_OK);
  if (md2) expect_refused("another model", m, md2, "point 6");
  aq_model_destroy(md2);
  free(other);
  aq_pipeline2d_free(&p);
  aq_model_destroy(src);
  free(t_nest);
}

/* ---- curves ---------------------------------------------------------------- */

static void circle(void) {
  enum { N = 16 };
  const double R = 10.0, PI = 3.14159265358979323846;
  char text[4096];
  int w = snprintf(text, sizeof text, "aqmesh 1\n");
  for (int i = 0; i < N; i++)
    w += snprintf(text + w, sizeof text - (size_t)w, "point %d %.17g %.17g 0.8\n", i + 1,
                  R * cos(2 * PI * i / N), R * sin(2 * PI * i / N));
  w += snprintf(text + w, sizeof text - (size_t)w, "curve");
  for (int i = 0; i <= N; i++) w += snprintf(text + w, sizeof text - (size_t)w, " %d", i % N + 1);
  w += snprintf(text + w, sizeof text - (size_t)w, "\ndomain disc material 1\nloop");
  for (int i = 0; i < N; i++) w += snprintf(text + w, sizeof text - (size_t)w, " %d", i + 1);
  snprintf(text + w, sizeof text - (size_t)w, "\n");
  for (int el = 0; el < 2; el++) {
    aq_model *src = NULL;
    aq_pipeline2d p;
    aq_diag d;
    aq_diag_clear(&d);
    aq_status s = aq_test_mesh_text("circle", text, el ? AQ_ELEM_TRI : AQ_ELEM_QUAD, &src, &p, &d);
    AQ_CHECK_MSG(s == AQ_OK, "circle: %s", d.msg);
    if (s == AQ_OK) {
      const aq_coverage *c = &p.coverage;
      double model = c->model_area[0], disc = PI * R * R;
      /* a periodic cubic through 16 points of a circle: within 1e-4 of it */
      AQ_CHECK_MSG(fabs(model - disc) <= 1e-4 * disc, "spline area %.9g, circle %.9g", model, disc);
      AQ_CHECK_MSG(fabs(model - aq_model_domain_area(src, 0)) <= 1e-12 * disc, "area functions differ");
      /* the chords cut off a thin sliver: positive, under 1% of the disc */
      AQ_CHECK_MSG(c->chord_area[0] > 0 && c->chord_area[0] < 0.01 * disc, "chord area %.6g",
                   c->chord_area[0]);
      AQ_CHECK_MSG(c->rel_error[0] <= 1e-12, "rel error %.3g", c->rel_error[0]);
      printf("circle %s: spline area %.9f (circle %.9f), chord area %.3e, error %.1e\n",
             el ? "tri " : "quad", model, disc, c->chord_area[0], c->rel_error[0]);
    }
    aq_pipeline2d_free(&p);
    aq_model_destroy(src);
  }
}

int main(void) {
  regression_models();
  oracle_refuses();
  circle();
  return aq_test_result("test_coverage");
}
