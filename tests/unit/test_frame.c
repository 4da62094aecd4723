/* test_frame.c -- the model's own frame (src2d/pipeline/aq_frame.h).
 *
 * 1. Canonical bits: for random polar models and for each transform of
 *    issue 14 (translations by (1e6, -5e6) and (-3e5, 2.7e6), scales 1e-3
 *    and 1e3 of coordinates and spacings) the snapped frame of the
 *    transformed model has the same coordinates and spacings, bit for bit,
 *    as the original's.  A value that lies within a few ulps of a rounding
 *    boundary may legitimately differ; the test counts such models and
 *    allows at most 1 in 100 (it sees none today).
 * 2. The way back: meshed in the frame (boundary, triangles in square mode)
 *    and restored, every model point and well is a mesh node at exactly its
 *    world coordinates, every straight-segment node lies on its world
 *    segment to round-off (8 ulps of the largest coordinate), and the mesh
 *    passes aq_mesh2d_check.
 * 3. Fallback: a model whose points are closer than the snapping grid keeps
 *    a valid frame (scaled, not snapped).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_frame.h"
#include "aq_model.h"
#include "aq_randmodel.h"
#include "aq_test.h"
#include "aq_tri.h"

#define NMODELS 120
#define NMESHED 8

static const double T[4][3] = {{1.0, 1e6, -5e6}, {1.0, -3e5, 2.7e6}, {1e-3, 0.0, 0.0}, {1e3, 0.0, 0.0}};

static void transform(aq_model *m, const double t[3]) {
  for (int32_t i = 0; i < m->npoints; i++) {
    m->point_xy[2 * i] = t[0] * m->point_xy[2 * i] + t[1];
    m->point_xy[2 * i + 1] = t[0] * m->point_xy[2 * i + 1] + t[2];
    m->point_spacing[i] *= t[0];
  }
  for (int32_t r = 0; r < m->nrivers; r++) m->river_width[r] *= t[0];
}

static int same_view(const aq_frame *a, const aq_frame *b, int32_t n) {
  return !memcmp(a->view.point_xy, b->view.point_xy, sizeof(double) * 2 * (size_t)n) &&
         !memcmp(a->view.point_spacing, b->view.point_spacing, sizeof(double) * (size_t)n);
}

/* Mesh m in its frame, restore, and check the way back. */
static void check_restore(aq_model *m, const char *what) {
  aq_frame f;
  aq_diag d;
  aq_diag_clear(&d);
  AQ_CHECK(aq_frame_begin(m, 1, &f, &d) == AQ_OK);
  AQ_CHECK_MSG(f.kind == AQ_FRAME_SNAPPED, "%s: frame %s", what, aq_frame_kind_name(f.kind));
  aq_boundary *b = NULL;
  aq_mesh2d *mesh = NULL;
  aq_status st = aq_boundary_build(&f.view, NULL, &b, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: boundary: %s", what, d.msg);
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = 1;
  if (!st) st = aq_tri_mesh(b, &to, &mesh, &d);
  AQ_CHECK_MSG(st == AQ_OK, "%s: triangles: %s", what, d.msg);
  if (!st) {
    aq_frame_restore(&f, m, b, mesh);
    st = aq_mesh2d_check(mesh, b, AQ_CHECK_PARITY, &d);
    AQ_CHECK_MSG(st == AQ_OK, "%s: check after restore: %s", what, d.msg);
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int32_t i = 0; i < m->npoints; i++)
      for (int k = 0; k < 2; k++) {
        lo[k] = fmin(lo[k], m->point_xy[2 * i + k]);
        hi[k] = fmax(hi[k], m->point_xy[2 * i + k]);
      }
    /* round-off of a world position is relative to its magnitude */
    double L = fmax(hi[0] - lo[0], hi[1] - lo[1]), worst_line = 0.0;
    double M = fmax(fmax(fabs(lo[0]), fabs(hi[0])), fmax(fabs(lo[1]), fabs(hi[1]))) + L;
    int exact = 1;
    for (int32_t v = 0; v < b->nnodes; v++) {
      int32_t p = b->model_point[v];
      if (p >= 0) {
        exact &= mesh->xy[2 * v] == m->point_xy[2 * p] && mesh->xy[2 * v + 1] == m->point_xy[2 * p + 1];
        continue;
      }
      int32_t s = b->seg[v];
      if (s < 0 || b->seg_curved[s]) continue;
      const double *a = m->point_xy + 2 * b->seg_p0[s], *c = m->point_xy + 2 * b->seg_p1[s];
      const double *x = mesh->xy + 2 * v;
      double ex = c[0] - a[0], ey = c[1] - a[1];
      double dist = fabs(ex * (x[1] - a[1]) - ey * (x[0] - a[0])) / hypot(ex, ey);
      worst_line = fmax(worst_line, dist / (M * DBL_EPSILON));
    }
    for (int32_t w = 0; w < m->nwells; w++) {
      int32_t v = mesh->nbnodes + w, p = m->well_pt[w];
      exact &= mesh->xy[2 * v] == m->point_xy[2 * p] && mesh->xy[2 * v + 1] == m->point_xy[2 * p + 1];
    }
    AQ_CHECK_MSG(exact, "%s: a model point or well is not at its world coordinates", what);
    AQ_CHECK_MSG(worst_line <= 8.0, "%s: a straight-segment node is %.3g ulps off its segment", what,
                 worst_line);
  }
  aq_mesh2d_destroy(mesh);
  aq_boundary_destroy(b);
  aq_frame_free(&f);
}

int main(void) {
  int nmodels = 0, differ = 0;
  for (uint64_t seed = 1; seed <= NMODELS; seed++) {
    aq_model *m = NULL;
    char *text = NULL;
    aq_diag d;
    aq_diag_clear(&d);
    if (aq_randmodel_polar_model(seed, &m, &text, NULL, &d) != AQ_OK) {
      AQ_CHECK_MSG(0, "seed %llu: no valid model: %s", (unsigned long long)seed, d.msg);
      continue;
    }
    aq_frame f0;
    AQ_CHECK(aq_frame_begin(m, 1, &f0, &d) == AQ_OK);
    AQ_CHECK_MSG(f0.kind == AQ_FRAME_SNAPPED, "seed %llu: frame %s", (unsigned long long)seed,
                 aq_frame_kind_name(f0.kind));
    for (int t = 0; t < 4; t++) {
      aq_model *mt = NULL;
      if (aq_randmodel_parse(text, &mt, &d) != AQ_OK) {
        AQ_CHECK_MSG(0, "seed %llu: reparse: %s", (unsigned long long)seed, d.msg);
        continue;
      }
      transform(mt, T[t]);
      aq_frame ft;
      AQ_CHECK(aq_frame_begin(mt, 1, &ft, &d) == AQ_OK);
      nmodels++;
      if (ft.kind != AQ_FRAME_SNAPPED || !same_view(&f0, &ft, m->npoints)) {
        differ++;
        printf("seed %llu transform %d: frame %s, %s bits\n", (unsigned long long)seed, t,
               aq_frame_kind_name(ft.kind), same_view(&f0, &ft, m->npoints) ? "same" : "other");
      }
      if (seed <= NMESHED) {
        char what[64];
        snprintf(what, sizeof what, "seed %llu transform %d", (unsigned long long)seed, t);
        check_restore(mt, what);
      }
      aq_frame_free(&ft);
      aq_model_destroy(mt);
    }
    if (seed <= NMESHED) check_restore(m, "original");
    aq_frame_free(&f0);
    aq_model_destroy(m);
    free(text);
  }
  printf("%d transformed models, %d with other frame bits than their original\n", nmodels, differ);
  AQ_CHECK_MSG(differ * 100 <= nmodels, "%d of %d transformed models have other frame bits", differ,
               nmodels);

  /* 3. two points 1e-9 of the model's size apart: snapping would merge
   * them, so the frame must fall back to unsnapped coordinates */
  const char *close =
      "aqmesh 1\n"
      "point 1 0 0 1\npoint 2 10 0 1\npoint 3 10 10 1\npoint 4 5 10.000000001 1\n"
      "point 5 5 10 1\npoint 6 0 10 1\n"
      "domain a material 1\nloop 1 2 3 4 5 6\n";
  aq_model *mc = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status st = aq_model_parse(close, "close", &mc, &d);
  AQ_CHECK_MSG(st == AQ_OK, "close model: %s", d.msg);
  if (!st) {
    aq_frame f;
    AQ_CHECK(aq_frame_begin(mc, 1, &f, &d) == AQ_OK);
    AQ_CHECK_MSG(f.kind == AQ_FRAME_SCALED, "close model: frame %s", aq_frame_kind_name(f.kind));
    aq_frame_free(&f);
    aq_model_destroy(mc);
  }
  return aq_test_result("test_frame");
}
