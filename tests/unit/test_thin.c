/* test_thin.c -- thin features keep their shape (issue 14, item 5).
 *
 * Strips narrower than the spacing along them (widths from the spacing
 * down to a tenth of it, spacing graded 0.3 -> 3 along the strip, the
 * whole model rotated by 30 degrees), in two layouts: a rectangle split
 * along its length into two strips, and one thin strip under a wide
 * domain (the example); and a ring 1 down to 0.1 wide on closed
 * curves around a disc (spacing 1 -> 2.8 around it).  On the program's path (boundary with
 * the feature-size limit on by default, triangles, quads):
 *   - `--elements tri` meshes: every triangle angle >= 20 degrees, except
 *     angles at input corners whose domain angle is under 40 degrees;
 *   - quad meshes: scaled Jacobian >= 0.30 in every domain.
 * The figures are printed per model.  With the limit off (the model's
 * `option feature-size no`) the same strips are meshed once more and
 * their figures printed, not asserted: that is the "before".  With the
 * limit the boundary also stays valid, its edges follow the limited
 * spacing (length / spacing in [0.5, 1.7]) and neighbouring edges differ
 * by at most a factor 2 (the grading); and the option parses. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_quad.h"
#include "aq_test.h"
#include "aq_tri.h"
#include "aq_types.h"

#define MIN_ANGLE_DEG 20.0
#define PI 3.14159265358979323846
#define CORNER_DEG 40.0
#define SJ_MIN 0.30

/* Model text of a strip of length L = 40 and width w along x, spacing
 * 0.3, 1.2, 2.1, 3 at x = 0, L/3, 2L/3, L, rotated by 30 degrees.
 * layout 0: a rectangle L x 2w split along its length into two strips
 * of width w; layout 1: a strip of width w under a domain 8 wide. */
static char *strip_text(int layout, double w, int limit) {
  const double L = 40.0, hs[4] = {0.3, 1.2, 2.1, 3.0};
  const double top = layout == 0 ? 2.0 * w : w + 8.0;
  const double c = cos(PI / 6.0), s = sin(PI / 6.0);
  size_t cap = 4096;
  char *t = malloc(cap);
  if (!t) return NULL;
  int n = snprintf(t, cap, "aqmesh 1\n%s", limit ? "" : "option feature-size no\n");
  const double ys[3] = {0.0, w, top};
  for (int row = 0; row < 3; row++)
    for (int k = 0; k < 4; k++) {
      double x = L * k / 3.0, y = ys[row];
      n += snprintf(t + n, cap - (size_t)n, "point %d %.17g %.17g %g\n", 4 * row + k + 1,
                    c * x - s * y, s * x + c * y, hs[k]);
    }
  n += snprintf(t + n, cap - (size_t)n,
                "domain thin material 1\nloop 1 2 3 4 8 7 6 5\n"
                "domain %s material 2\nloop 5 6 7 8 12 11 10 9\n",
                layout == 0 ? "thin2" : "wide");
  return t;
}

/* Model text of a ring of width w on closed curves (outer radius 10,
 * 12 points on each circle, spacing 1 -> 2.83 around it) around a disc
 * that fills its hole: the limit on curved edges. */
static char *ring_text(double w, int limit) {
  const double R = 10.0;
  size_t cap = 8192;
  char *t = malloc(cap);
  if (!t) return NULL;
  int n = snprintf(t, cap, "aqmesh 1\n%s", limit ? "" : "option feature-size no\n");
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < 12; k++) {
      double a = 2.0 * PI * k / 12.0 + PI / 6.0, r = c == 0 ? R : R - w;
      n += snprintf(t + n, cap - (size_t)n, "point %d %.17g %.17g %.17g\n", 12 * c + k + 1,
                    r * cos(a), r * sin(a), 1.0 + 2.0 * k / 12.0);
    }
  const char *kw[5] = {"curve", "curve", "domain ring material 1\nloop", "loop",
                       "domain disc material 2\nloop"};
  const int circle[5] = {0, 1, 0, 1, 1}, closed[5] = {1, 1, 0, 0, 0};
  for (int i = 0; i < 5; i++) {
    n += snprintf(t + n, cap - (size_t)n, "%s", kw[i]);
    for (int k = 0; k < 12 + closed[i]; k++)
      n += snprintf(t + n, cap - (size_t)n, " %d", 12 * circle[i] + k % 12 + 1);
    n += snprintf(t + n, cap - (size_t)n, "\n");
  }
  return t;
}

/* Smallest triangle angle (degrees) of mesh m, leaving out the angles
 * at boundary nodes that are model points where the domain's boundary
 * angle is under CORNER_DEG. */
static double min_angle(const aq_mesh2d *m, const aq_boundary *b) {
  int8_t *sharp = calloc((size_t)m->nnodes + 1, 1);
  for (int32_t l = 0; l < b->nloops; l++) {
    int32_t k0 = b->loop_start[l], k1 = b->loop_start[l + 1];
    for (int32_t k = k0; k < k1; k++) {
      int32_t v = b->loop_nodes[k];
      if (b->model_point[v] < 0) continue;
      int32_t p = b->loop_nodes[k > k0 ? k - 1 : k1 - 1], q = b->loop_nodes[k + 1 < k1 ? k + 1 : k0];
      const double *x = b->xy + 2 * v, *xp = b->xy + 2 * p, *xq = b->xy + 2 * q;
      /* domain on the left: the angle from (q - v) counter-clockwise to (p - v) */
      double a = atan2(xp[1] - x[1], xp[0] - x[0]) - atan2(xq[1] - x[1], xq[0] - x[0]);
      while (a < 0.0) a += 2.0 * PI;
      if (a * 180.0 / PI < CORNER_DEG) sharp[v] = 1;
    }
  }
  double amin = 180.0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[3] >= 0) continue;
    for (int i = 0; i < 3; i++) {
      int32_t v = q[i];
      if (v < b->nnodes && sharp[v]) continue;
      const double *x = m->xy + 2 * v, *y = m->xy + 2 * q[(i + 1) % 3], *z = m->xy + 2 * q[(i + 2) % 3];
      double ux = y[0] - x[0], uy = y[1] - x[1], wx = z[0] - x[0], wy = z[1] - x[1];
      double ang = atan2(fabs(ux * wy - uy * wx), ux * wx + uy * wy) * 180.0 / PI;
      if (ang < amin) amin = ang;
    }
  }
  free(sharp);
  return amin;
}

typedef struct figures {
  int ok;
  double tri_min_angle;
  double sj_min[2], sj_mean[2];
  double quad_aspect; /* largest longest / shortest edge of a quad */
  int32_t tri_nodes, quad_nodes;
} figures;

/* Largest ratio of a quad's longest edge to its shortest. */
static double max_aspect(const aq_mesh2d *m) {
  double worst = 1.0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[3] < 0) continue;
    double lo = INFINITY, hi = 0.0;
    for (int i = 0; i < 4; i++) {
      const double *x = m->xy + 2 * q[i], *y = m->xy + 2 * q[(i + 1) % 4];
      double l = hypot(y[0] - x[0], y[1] - x[1]);
      lo = fmin(lo, l);
      hi = fmax(hi, l);
    }
    worst = fmax(worst, hi / lo);
  }
  return worst;
}

/* Mesh a model text in tri mode and in quad mode (the program's path). */
static figures mesh_text(const char *name, const char *text, int limit) {
  figures f;
  memset(&f, 0, sizeof f);
  aq_diag d;
  aq_diag_clear(&d);
  aq_model *mod = NULL;
  aq_status s = aq_model_parse(text, name, &mod, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: parse: %s", name, d.msg);
  if (s != AQ_OK) return f;
  aq_boundary *b = NULL;
  aq_boundary_opts bo = aq_boundary_opts_default();
  bo.feature_size = mod->feature_size;
  s = aq_boundary_build(mod, &bo, &b, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: boundary: %s", name, d.msg);
  if (s == AQ_OK && mod->feature_size) {
    aq_status cs = aq_boundary_check(b, 1, &d);
    AQ_CHECK_MSG(cs == AQ_OK, "%s: boundary check: %s", name, d.msg);
    /* the edges follow the (limited) spacing field, and the field is
     * graded: consecutive edges of a loop differ by at most a factor 2 */
    aq_spacing_stats ss = aq_boundary_spacing_stats(b);
    AQ_CHECK_MSG(ss.min >= 0.5 && ss.max <= 1.7, "%s (limit %d): edge / spacing in [%.3f, %.3f]", name, mod->feature_size,
                 ss.min, ss.max);
    double jump = 1.0;
    for (int32_t l = 0; l < b->nloops; l++) {
      int32_t k0 = b->loop_start[l], k1 = b->loop_start[l + 1];
      for (int32_t k = k0; k < k1; k++) {
        const double *x0 = b->xy + 2 * b->loop_nodes[k];
        const double *x1 = b->xy + 2 * b->loop_nodes[k + 1 < k1 ? k + 1 : k0];
        const double *x2 = b->xy + 2 * b->loop_nodes[k + 2 < k1 ? k + 2 : k0 + (k + 2 - k1)];
        double l0 = hypot(x1[0] - x0[0], x1[1] - x0[1]), l1 = hypot(x2[0] - x1[0], x2[1] - x1[1]);
        jump = fmax(jump, fmax(l0 / l1, l1 / l0));
      }
    }
    AQ_CHECK_MSG(jump <= 2.0, "%s: neighbouring boundary edges differ by %.2f", name, jump);
  }
  for (int square = 0; square < 2 && s == AQ_OK; square++) {
    aq_mesh2d *m = NULL;
    aq_tri_opts to = aq_tri_opts_default();
    to.square_points = square;
    s = aq_tri_mesh(b, &to, &m, &d);
    AQ_CHECK_MSG(s == AQ_OK || !limit, "%s: triangles: %s", name, d.msg);
    if (s != AQ_OK) break;
    if (!square) {
      f.tri_min_angle = min_angle(m, b);
      f.tri_nodes = m->nnodes;
    } else {
      aq_quad_stats *st = calloc((size_t)m->ndomains, sizeof *st);
      s = aq_quad_convert(m, b, NULL, st, &d);
      AQ_CHECK_MSG(s == AQ_OK || !limit, "%s: quads: %s", name, d.msg);
      if (s != AQ_OK && !limit) printf("%s without the limit: %s\n", name, d.msg);
      if (s == AQ_OK) {
        for (int32_t dm = 0; dm < 2 && dm < m->ndomains; dm++) {
          aq_quad_stats q;
          aq_quad_quality(m, dm, &q);
          f.sj_min[dm] = q.sj_min;
          f.sj_mean[dm] = q.sj_mean;
        }
        f.quad_nodes = m->nnodes;
        f.quad_aspect = max_aspect(m);
        f.ok = 1;
      }
      free(st);
    }
    aq_mesh2d_destroy(m);
  }
  aq_boundary_destroy(b);
  aq_model_destroy(mod);
  return f;
}

/* `option feature-size`: default on, yes/no, anything else refused. */
static void option_parse(void) {
  const char *base = "aqmesh 1\npoint 1 0 0 1\npoint 2 4 0 1\npoint 3 4 4 1\n"
                     "domain a material 1\nloop 1 2 3\n";
  const char *opt[3] = {"", "option feature-size no\n", "option feature-size maybe\n"};
  for (int i = 0; i < 3; i++) {
    char text[512];
    snprintf(text, sizeof text, "%s%s", base, opt[i]);
    aq_model *m = NULL;
    aq_diag d;
    aq_diag_clear(&d);
    aq_status s = aq_model_parse(text, "<option>", &m, &d);
    if (i < 2) {
      AQ_CHECK_MSG(s == AQ_OK, "option %d: %s", i, d.msg);
      AQ_CHECK(m && m->feature_size == (i == 0));
    } else {
      AQ_CHECK(s == AQ_ERR_SYNTAX && strstr(d.msg, "feature-size") != NULL);
    }
    aq_model_destroy(m);
  }
}

int main(void) {
  option_parse();
  /* widths as fractions of the coarsest spacing along the strip (3) and
   * the 0.5; the last is a tenth of the finest spacing */
  const double widths[] = {3.0, 1.5, 0.6, 0.5, 0.3, 0.03};
  const int nw = (int)(sizeof widths / sizeof widths[0]);
  printf("%-22s %5s | %8s %7s %7s %7s %7s %7s %6s %6s\n", "model", "limit", "tri min", "sj min",
         "sj mean", "sj min", "sj mean", "quad", "nodes", "nodes");
  printf("%-22s %5s | %8s %7s %7s %7s %7s %7s %6s %6s\n", "", "", "angle", "thin", "thin", "other",
         "other", "aspect", "tri", "quad");
  const double ring_widths[] = {1.0, 0.3, 0.1};
  for (int layout = 0; layout < 3; layout++)
    for (int i = 0; i < (layout < 2 ? nw : 3); i++)
      for (int limit = 1; limit >= 0; limit--) {
        char name[64];
        static const char *lname[3] = {"split", "thin+wide", "ring"};
        double w = layout < 2 ? widths[i] : ring_widths[i];
        snprintf(name, sizeof name, "%s w=%g", lname[layout], w);
        char *text = layout < 2 ? strip_text(layout, w, limit) : ring_text(w, limit);
        AQ_CHECK(text != NULL);
        if (!text) continue;
        figures f = mesh_text(name, text, limit);
        free(text);
        printf("%-22s %5s | %8.2f %7.3f %7.3f %7.3f %7.3f %7.1f %6d %6d\n", name,
               limit ? "on" : "off", f.tri_min_angle, f.sj_min[0], f.sj_mean[0], f.sj_min[1],
               f.sj_mean[1], f.quad_aspect, (int)f.tri_nodes, (int)f.quad_nodes);
        if (!limit) continue; /* the "before": printed, not asserted */
        AQ_CHECK_MSG(f.ok, "%s: not meshed", name);
        AQ_CHECK_MSG(f.tri_min_angle >= MIN_ANGLE_DEG, "%s: min triangle angle %.2f < %.0f", name,
                     f.tri_min_angle, MIN_ANGLE_DEG);
        for (int dm = 0; dm < 2; dm++)
          AQ_CHECK_MSG(f.sj_min[dm] >= SJ_MIN, "%s: domain %d scaled Jacobian %.3f < %.2f", name,
                       dm, f.sj_min[dm], SJ_MIN);
      }
  return aq_test_result("test_thin");
}
