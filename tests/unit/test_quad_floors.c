/* test_quad_floors.c -- quality floors of the quads on hard inputs
 * (issue 20, item 3).
 *
 * Required: every quad's scaled Jacobian >= min(0.30, sin theta), theta
 * the smallest input corner under 90 degrees at one of its nodes (none:
 * 0.30), and no quad corner over 165 degrees at a node on the domain's
 * boundary.  The models, through the program's own 2D pipeline:
 *   - a circle of 2,000 points (polygon loop) with spacing 0.5, its
 *     points 16 times closer than the spacing (once: sj 0.003, corners of
 *     179.8 degrees at boundary nodes): both floors asserted per quad;
 *   - wedges (triangles 100 long, spacing 5) with tips of 1 to 5, 7, 10
 *     and 20 degrees: both floors asserted per quad, and the worst quad
 *     >= min(0.30, sin theta) (the tip in one quad; at 3 to 5 degrees the
 *     ring split once left it in four, sj 0.012 to 0.020).  Before the
 *     quad stage's floor step (aq_quad_floor.c) the wedges of 1 to 7
 *     degrees had 2 to 5 quads under their floor (worst by 0.04 to 0.26)
 *     and corners of up to 177.9 degrees at boundary nodes.
 *   - thin wedges of 0.5 to 5 degrees turned by 17 and 33 degrees, and
 *     graded ones (spacing 0.2 at the tip), both floors asserted per quad
 *     (the ladder of aq_quad_strip.c).  The graded 0.5-degree wedge had 64
 *     quads under its floor (worst by 0.28, corners of 173 degrees at
 *     boundary nodes) while the smoothing counted the tip's own corner in
 *     the moves of the side nodes beside it (aq_quad_smooth.c);
 *   - graded thin wedges of 0.5 to 5 degrees in a square, a second domain
 *     beside them (the wedge's upper side an interface), both floors
 *     asserted per quad: 5 to 27 quads under the floor (worst by 0.03 to
 *     0.23) while the ladder needed both sides outer edges.
 *   - a pinch, tests/data/models/thin_strip_pinch.aqm (a model point
 *     2.6e-7 m from the edge across a 0.5 m strip), copies of it turned,
 *     moved and with its loops reversed, and twenty-five generated ones of
 *     other widths (0.3 to 1), gaps (2.6e-7 to 1e-2) and places of the
 *     pinch along its edge (0.2 to 0.935; one of them
 *     tests/data/models/pinch_far_end_net.aqm, whose far end went to the
 *     safety net without the feature-size limit; six of gap 1e-2, one of
 *     them tests/data/models/pinch_wide_gap_net.aqm, whose point had no
 *     partner across: the safety net, sj 0.015, or refused; and
 *     tests/data/models/pinch_w03_feature_floor.aqm, sj 0.284 with the
 *     feature-size limit until the floor step picked a quad by its own
 *     corners), with and without the
 *     feature-size limit (with it, nine of them went to the safety net or
 *     to sj 0.212 until the chain took slivers up to 0.1 high and the
 *     mismatch partners slivers up to 0.3, also at a pinch the limit
 *     grades down to, not split): both floors per quad, no safety net
 *     (aq_quad_stats.safety_net 0 in every domain), and the quad count at most
 *     AQ_PINCH_COUNT times half the triangle count of the same model in
 *     tri mode (the safety net's global split made 6,904 quads from 3,228
 *     triangles, sj 0.000; with --no-feature-size the stage failed).
 *   - river junctions, tests/data/models/basin_junction_spike.aqm and
 *     river_width_junction_sliver.aqm (reaches with a width; the spike's
 *     7.7-degree corner and the sliver's junction polygon of 0.85, 177.1
 *     and 2.0 degrees are corners the river stage makes from the banks,
 *     so the input corners are those of the model the pipeline meshed,
 *     aq_pipeline2d.model): both floors per quad (the spike's tip quad at
 *     sin 7.7 = 0.134) and no safety net (its global split made 14,858
 *     and 18,772 quads, the sliver's with 27 under the floor).
 * With model files as arguments (test_quad_floors FILE...) it prints the
 * figures of each, "below N net M", and asserts nothing: for counts
 * before and after a change over generated models (test_river_sweep
 * --keep DIR).
 * Figures are measured here from the mesh: sj from the corners, the
 * boundary nodes as the ends of edges in one element or between elements
 * of two domains (interface nodes), the input corners from the model's
 * own points (the nodes at their coordinates), with river widths those
 * of the model with the banks.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_pipeline2d.h"
#include "aq_quad_test.h"
#include "aq_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define SJ_CAP 0.30
#define MAX_BND_DEG 165.0
/* A pinch's quads at most this many times half its tri-mode triangles
 * (pairing makes one quad of two triangles; the net's split four to six). */
#define AQ_PINCH_COUNT 1.5

/* Model text: a triangle wedge with tip angle deg, turned by rot
 * degrees, spacing h0 at the tip and 5 at the far end (graded when h0 is
 * not 5); square: a second domain around it (the wedge's upper side an
 * interface), as tests/data/models/wedge_1deg_in_square.aqm. */
static char *wedge_model(double deg, double rot, double h0, int square) {
  char *t = malloc(1024);
  if (!t) return NULL;
  double a = deg * M_PI / 180.0, r = rot * M_PI / 180.0, c = cos(r), sn = sin(r);
  double p[4][2] = {{100.0, 0.0}, {100.0 * cos(a), 100.0 * sin(a)}, {100.0, 100.0}, {0.0, 100.0}};
  int n = snprintf(t, 1024, "aqmesh 1\npoint 1 0 0 %.17g\n", h0);
  for (int i = 0; i < (square ? 4 : 2); i++)
    n += snprintf(t + n, 1024 - (size_t)n, "point %d %.17g %.17g 5\n", i + 2,
                  c * p[i][0] - sn * p[i][1], sn * p[i][0] + c * p[i][1]);
  snprintf(t + n, 1024 - (size_t)n, "domain d material 1\nloop 1 2 3\n%s",
           square ? "domain rest material 2\nloop 1 3 4 5\n" : "");
  return t;
}

static char *wedge_text(double deg) { return wedge_model(deg, 0.0, 5.0, 0); }

static char *circle_text(int n, double h) {
  size_t cap = (size_t)n * 64 + 256, len = 0;
  char *t = malloc(cap);
  if (!t) return NULL;
  double r = n * h / 16.0 / (2.0 * M_PI);
  len += (size_t)snprintf(t + len, cap - len, "aqmesh 1\n");
  for (int i = 0; i < n; i++)
    len += (size_t)snprintf(t + len, cap - len, "point %d %.17g %.17g %g\n", i + 1,
                            r * cos(2.0 * M_PI * i / n), r * sin(2.0 * M_PI * i / n), h);
  len += (size_t)snprintf(t + len, cap - len, "domain d material 1\nloop");
  for (int i = 0; i < n; i++) len += (size_t)snprintf(t + len, cap - len, " %d", i + 1);
  snprintf(t + len, cap - len, "\n");
  return t;
}

/* Angle at b of a-b-c, counter-clockwise, degrees in 0..360. */
static double corner_deg(const double *a, const double *b, const double *c) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double g = atan2(ux * vy - uy * vx, ux * vx + uy * vy) * 180.0 / M_PI;
  return g < 0 ? g + 360.0 : g;
}

typedef struct figs {
  double sj_min, worst_margin, bnd_max_deg, sj_rest, sj_sum; /* sj_rest: quads without a thin corner */
  int below, quads;
  int net; /* the quad stage's safety net in a domain (report.json's safety_net) */
} figs;

/* Per node: the input corner there (360: not a model point of a loop),
 * src the model the pipeline meshed (aq_pipeline2d.model: with river
 * widths the loops along the banks and the junction polygons the river
 * stage made, whose corners are not in the model file). */
static double *input_corners(const aq_model *src, const aq_mesh2d *m) {
  double *th = malloc(sizeof *th * (size_t)(m->nnodes + 1));
  if (!th) return NULL;
  for (int32_t v = 0; v < m->nnodes; v++) th[v] = 360.0;
  for (int32_t l = 0; l < src->nloops; l++) {
    int32_t s = src->loop_start[l], n = src->loop_start[l + 1] - s;
    for (int32_t i = 0; i < n; i++) {
      const double *a = src->point_xy + 2 * src->loop_pts[s + (i + n - 1) % n];
      const double *b = src->point_xy + 2 * src->loop_pts[s + i];
      const double *c = src->point_xy + 2 * src->loop_pts[s + (i + 1) % n];
      double g = corner_deg(a, b, c); /* the loop's inside is on its left */
      for (int32_t v = 0; v < m->nnodes; v++)
        if (m->xy[2 * v] == b[0] && m->xy[2 * v + 1] == b[1]) th[v] = fmin(th[v], g);
    }
  }
  return th;
}

/* Nodes on the mesh's boundary: ends of edges in one element, or in two
 * of different domains (an interface). */
typedef struct edge_use {
  int64_t key; /* the edge's nodes, lower first, 31 bits each */
  int32_t dom;
} edge_use;
static int cmp_use(const void *x, const void *y) {
  const edge_use *a = x, *b = y;
  return a->key < b->key ? -1 : a->key > b->key;
}
static uint8_t *boundary_nodes(const aq_mesh2d *m) {
  uint8_t *b = calloc((size_t)m->nnodes + 1, 1);
  edge_use *k = malloc(sizeof *k * (size_t)(4 * m->nelems + 1));
  size_t n = 0;
  for (int32_t e = 0; b && k && e < m->nelems; e++)
    for (int j = 0; j < 4; j++) {
      int64_t p = m->conn[4 * e + j], q = m->conn[4 * e + ((j + 1) & 3)];
      k[n].key = p < q ? p * 2147483648LL + q : q * 2147483648LL + p;
      k[n++].dom = m->elem_domain[e];
    }
  if (k) qsort(k, n, sizeof *k, cmp_use);
  for (size_t i = 0; b && k && i < n;) {
    size_t j = i + 1;
    while (j < n && k[j].key == k[i].key) j++;
    if (j - i == 1 || k[i].dom != k[i + 1].dom)
      b[k[i].key / 2147483648LL] = b[k[i].key % 2147483648LL] = 1;
    i = j;
  }
  free(k);
  return b;
}

/* Mesh text with the given elements and feature-size mode (a failure is
 * a failed check); src and p as aq_test_mesh_text_opts gives them. */
static aq_status mesh_as(const char *what, const char *text, int elements, int feature_size,
                         aq_model **src, aq_pipeline2d *p) {
  aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
  o.elements = elements;
  o.feature_size = feature_size;
  return aq_test_mesh_text_checked(what, text, &o, src, p);
}

static void measure_opts(const char *what, const char *text, int feature_size, figs *f) {
  memset(f, 0, sizeof *f);
  f->sj_min = 1.0;
  f->worst_margin = 1.0;
  f->sj_rest = 1.0;
  aq_model *src = NULL;
  aq_pipeline2d p;
  aq_status s = mesh_as(what, text, AQ_ELEM_QUAD, feature_size, &src, &p);
  const aq_mesh2d *m = s == AQ_OK ? p.mesh : NULL;
  /* the corners of the model meshed: with river widths, the banks' */
  double *th = m ? input_corners(p.model, m) : NULL;
  uint8_t *bn = m ? boundary_nodes(m) : NULL;
  for (int32_t e = 0; m && th && bn && e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    AQ_CHECK_MSG(q[3] >= 0, "%s: element %d is a triangle", what, (int)e);
    if (q[3] < 0) continue;
    double sj = 1.0, floor_ = SJ_CAP;
    for (int j = 0; j < 4; j++) {
      double g = corner_deg(m->xy + 2 * q[(j + 3) & 3], m->xy + 2 * q[j], m->xy + 2 * q[(j + 1) & 3]);
      sj = fmin(sj, sin(g * M_PI / 180.0) * (g < 180.0 ? 1.0 : -1.0));
      if (th[q[j]] < 90.0) floor_ = fmin(floor_, sin(th[q[j]] * M_PI / 180.0));
      if (bn[q[j]] && g > f->bnd_max_deg) f->bnd_max_deg = g;
    }
    f->quads++;
    f->sj_min = fmin(f->sj_min, sj);
    f->sj_sum += sj;
    if (floor_ >= SJ_CAP) f->sj_rest = fmin(f->sj_rest, sj);
    /* (relative slack: a tip in one quad is exactly at sin theta) */
    double margin = sj - floor_ * (1.0 - 1e-6);
    f->worst_margin = fmin(f->worst_margin, margin);
    f->below += margin < 0.0;
  }
  for (int32_t d = 0; m && p.qstats && d < m->ndomains; d++)
    if (p.qstats[d].safety_net != 0) f->net = 1;
  printf("%-34s %6d quads: sj min %.4f (%.4f without a thin corner, mean %.4f), %d under the "
         "floor (worst by %.4f), largest corner at a boundary node %.1f deg\n",
         what, f->quads, f->sj_min, f->sj_rest, f->quads ? f->sj_sum / f->quads : 0.0, f->below,
         f->worst_margin < 0 ? -f->worst_margin : 0.0, f->bnd_max_deg);
  free(th);
  free(bn);
  aq_pipeline2d_free(&p);
  aq_model_destroy(src);
}

static void measure(const char *what, const char *text, figs *f) { measure_opts(what, text, 1, f); }

/* Measure the model text (taken: freed here) and assert both floors:
 * no quad under its sj floor, no boundary-node corner over MAX_BND_DEG. */
static void check_floors(const char *what, char *text, figs *f) {
  AQ_CHECK(text != NULL);
  if (text) measure(what, text, f);
  free(text);
  AQ_CHECK_MSG(f->below == 0, "%s: %d quads under the floor (worst by %.4f)", what, f->below,
               -f->worst_margin);
  AQ_CHECK_MSG(f->bnd_max_deg <= MAX_BND_DEG, "%s: boundary corner %.1f", what, f->bnd_max_deg);
}

/* Triangles of text meshed in tri mode (-1 if it fails). */
static int32_t tri_count(const char *what, const char *text, int feature_size) {
  aq_model *src = NULL;
  aq_pipeline2d p;
  aq_status s = mesh_as(what, text, AQ_ELEM_TRI, feature_size, &src, &p);
  int32_t n = s == AQ_OK ? p.mesh->nelems : -1;
  aq_pipeline2d_free(&p);
  aq_model_destroy(src);
  return n;
}

/* A copy of model text with every point turned by rot degrees about the
 * origin and moved by (tx, ty), and (rev) every loop reversed.  Owned by
 * the caller; NULL without memory. */
static char *pinch_copy(const char *text, double rot, double tx, double ty, int rev) {
  size_t cap = strlen(text) * 2 + 4096, n = 0;
  char *out = malloc(cap);
  double c = cos(rot * M_PI / 180.0), sn = sin(rot * M_PI / 180.0);
  for (const char *l = text; out && *l;) {
    const char *e = strchr(l, '\n');
    size_t len = e ? (size_t)(e - l) : strlen(l);
    char line[512], tok[64][32];
    snprintf(line, sizeof line, "%.*s", (int)(len < 511 ? len : 511), l);
    int id, nt = 0;
    double x, y, h;
    if (sscanf(line, "point %d %lf %lf %lf", &id, &x, &y, &h) == 4)
      n += (size_t)snprintf(out + n, cap - n, "point %d %.9f %.9f %g\n", id, tx + c * x - sn * y,
                            ty + sn * x + c * y, h);
    else if (rev && strncmp(line, "loop ", 5) == 0) {
      for (char *t = strtok(line + 5, " \t"); t && nt < 64; t = strtok(NULL, " \t"))
        snprintf(tok[nt++], sizeof tok[0], "%s", t);
      n += (size_t)snprintf(out + n, cap - n, "loop");
      for (int i = nt - 1; i >= 0; i--) n += (size_t)snprintf(out + n, cap - n, " %s", tok[i]);
      n += (size_t)snprintf(out + n, cap - n, "\n");
    } else
      n += (size_t)snprintf(out + n, cap - n, "%s\n", line);
    l = e ? e + 1 : l + len;
  }
  return out;
}

/* Model text: a strip of width w and 40 long under a domain 8 wide
 * (spacing graded 0.3 -> 3 as in thin_strip_pinch.aqm), its lower side's
 * third point lifted to gap g under the upper side at share t of the
 * upper side's middle edge, turned by rot degrees, loops reversed if rev.
 * Owned by the caller. */
static char *pinch_model(double w, double t, double g, double rot, int rev) {
  static const double L[4] = {0.0, 40.0 / 3.0, 80.0 / 3.0, 40.0}, H[4] = {0.3, 1.2, 2.1, 3.0};
  char *out = malloc(4096);
  size_t n = 0;
  double c = cos(rot * M_PI / 180.0), sn = sin(rot * M_PI / 180.0);
  if (!out) return NULL;
  n += (size_t)snprintf(out + n, 4096 - n, "aqmesh 1\n");
  for (int k = 0; k < 12; k++) {
    double x = L[k % 4], y = k < 4 ? 0.0 : k < 8 ? w : 8.0;
    if (k == 2) {
      x = L[1] + t * (L[2] - L[1]);
      y = w - g;
    }
    n += (size_t)snprintf(out + n, 4096 - n, "point %d %.9f %.9f %g\n", k + 1, c * x - sn * y, sn * x + c * y,
                          H[k % 4]);
  }
  snprintf(out + n, 4096 - n, "domain thin material 1\nloop %s\ndomain wide material 2\nloop %s\n",
           rev ? "5 6 7 8 4 3 2 1" : "1 2 3 4 8 7 6 5", rev ? "9 10 11 12 8 7 6 5" : "5 6 7 8 12 11 10 9");
  return out;
}

/* The pinch: both floors and the quad count against half the tri-mode
 * triangles, in both feature-size modes, for copies of text. */
static void check_pinch(const char *text) {
  static const double cp[][4] = {{0, 0, 0, 0}, {0, 0, 0, 1}, {90, 0, 0, 0},     {-63, 5000, -2000, 0},
                                 {180, 0, 0, 1}, {12.5, 1e5, 3e5, 0}, {45, -7, 3, 1}};
  /* generated ones: width, share, gap, turn, reversed */
  static const double gen[][5] = {{0.5, 0.935, 2.6e-7, 30, 0}, {0.3, 0.935, 2.6e-7, 30, 0},
                                  {1.0, 0.935, 2.6e-7, 30, 0}, {0.7, 0.6, 1e-6, -40, 1},
                                  {0.5, 0.5, 2.6e-7, 30, 0},   {1.0, 0.3, 2.6e-7, 30, 0},
                                  {1.0, 0.3, 1e-4, 30, 0},
                                  /* the feature-size limit grading the strip down
                                   * to gaps of 1e-4 or 5e-5 (their slivers 0.06 to
                                   * 0.08 high, no split), and feet near a node: the
                                   * safety net (sj 0.000 to 0.092) or sj 0.212 */
                                  {0.3, 0.3, 1e-4, 30, 0},     {0.3, 0.5, 2.6e-7, 30, 0},
                                  {0.3, 0.5, 1e-4, 30, 0},     {0.5, 0.3, 2.6e-7, 30, 0},
                                  {0.5, 0.3, 1e-4, 30, 0},     {0.5, 0.5, 1e-4, 30, 0},
                                  {0.5, 0.935, 1e-4, 30, 0},   {1.0, 0.5, 1e-4, 30, 0},
                                  {0.4, 0.2, 5e-5, 150, 0},
                                  /* a run refused whole for one quad far along
                                   * (without the limit: the safety net, sj 0.000) */
                                  {0.3, 0.8, 1e-5, 30, 0},
                                  /* tests/data/models/pinch_far_end_net.aqm: the
                                   * far end's side node without a partner (without
                                   * the limit: the safety net, sj 0.0001) */
                                  {0.4, 0.4, 1e-4, 30, 0},
                                  /* gaps of 1e-2 (0.005 of the edge across, not
                                   * split until AQ_QUAD_PINCH_WIDE; without the
                                   * limit the safety net, sj 0.015 to 0.09, or
                                   * refused); the first is
                                   * tests/data/models/pinch_wide_gap_net.aqm */
                                  {0.4, 0.935, 1e-2, 30, 0},   {0.3, 0.4, 1e-2, 150, 0},
                                  {0.5, 0.8, 1e-2, 30, 0},     {0.5, 0.8, 1e-2, -40, 0},
                                  {0.7, 0.6, 1e-2, 150, 0},    {1.0, 0.4, 1e-2, -40, 1},
                                  /* tests/data/models/pinch_w03_feature_floor.aqm:
                                   * with the limit, a ladder quad at the point at
                                   * sj 0.284 (a corner of 163.5 degrees) that the
                                   * floor step did not pick (aq_quad_floor.c) */
                                  {0.3, 0.4, 1e-4, 150, 0}};
  int ncp = (int)(sizeof cp / sizeof cp[0]), ngen = (int)(sizeof gen / sizeof gen[0]);
  for (int i = 0; i < ncp + ngen; i++)
    for (int fs = 1; fs >= 0; fs--) {
      char what[128];
      const double *g = gen[i < ncp ? 0 : i - ncp];
      if (i < ncp)
        snprintf(what, sizeof what, "pinch turned %g, moved (%g, %g)%s%s", cp[i][0], cp[i][1], cp[i][2],
                 cp[i][3] ? ", reversed" : "", fs ? "" : ", no feature size");
      else
        snprintf(what, sizeof what, "pinch %g wide, at %g, gap %g, turned %g%s%s", g[0], g[1], g[2], g[3],
                 g[4] ? ", reversed" : "", fs ? "" : ", no feature size");
      char *t = i < ncp ? pinch_copy(text, cp[i][0], cp[i][1], cp[i][2], (int)cp[i][3])
                        : pinch_model(g[0], g[1], g[2], g[3], (int)g[4]);
      AQ_CHECK(t != NULL);
      if (!t) continue;
      figs f;
      measure_opts(what, t, fs, &f);
      int32_t ntri = tri_count(what, t, fs);
      free(t);
      AQ_CHECK_MSG(f.below == 0, "%s: %d quads under the floor (worst by %.4f)", what, f.below,
                   -f.worst_margin);
      AQ_CHECK_MSG(f.bnd_max_deg <= MAX_BND_DEG, "%s: boundary corner %.1f", what, f.bnd_max_deg);
      AQ_CHECK_MSG(!f.net, "%s: the quad stage's safety net ran", what);
      AQ_CHECK_MSG(f.quads > 0 && ntri > 0 && f.quads <= AQ_PINCH_COUNT * 0.5 * ntri,
                   "%s: %d quads from %d triangles in tri mode", what, f.quads, (int)ntri);
    }
}

int main(int argc, char **argv) {
  figs f;
  /* test_quad_floors FILE...: the figures of each model file, printed
   * (with "net" when the safety net made its quads), nothing asserted;
   * for before/after counts over generated models */
  if (argc > 1) {
    for (int i = 1; i < argc; i++) {
      char *text = aq_test_read_file(argv[i]);
      if (text) measure(argv[i], text, &f);
      printf("%s: below %d net %d\n", argv[i], text ? f.below : -1, text ? f.net : -1);
      free(text);
    }
    return 0;
  }
  check_floors("circle of 2000 points", circle_text(2000, 0.5), &f);
  static const double held[] = {1, 2, 3, 4, 5, 7, 10, 20};
  for (int i = 0; i < (int)(sizeof held / sizeof held[0]); i++) {
    char what[48];
    snprintf(what, sizeof what, "wedge of %g degrees", held[i]);
    check_floors(what, wedge_text(held[i]), &f);
    double want = fmin(SJ_CAP, sin(held[i] * M_PI / 180.0));
    AQ_CHECK_MSG(f.quads > 0 && f.sj_min >= want * (1.0 - 1e-6), "%s: sj min %.4f, want %.4f", what,
                 f.sj_min, want);
  }
  /* thin tips in every direction and graded (spacing 0.2 at the tip, 5
   * at the far end): the strip near the tip is paired as a ladder
   * (aq_quad_strip.c).  Before it, straight wedges turned by 17 or 33
   * degrees had 1 to 39 quads under their floor and graded ones 3 to 50
   * (boundary corners up to 174 degrees). */
  static const double thin[] = {0.5, 1, 1.5, 2, 3, 5};
  /* (and the graded 0.5-degree wedges: the tip's corner counted in the
   * smoothing of its side nodes left 64 quads under the floor, turned 0) */
  static const double turn[] = {0, 17, 33};
  for (int i = 0; i < (int)(sizeof thin / sizeof thin[0]); i++)
    for (int k = 0; k < 6; k++) {
      double rot = turn[k % 3], h0 = k < 3 ? 5.0 : 0.2;
      if (k == 0 && thin[i] >= 1.0) continue; /* (the straight wedge, above) */
      char what[64];
      snprintf(what, sizeof what, "%s wedge of %g deg, turned %g", h0 < 5.0 ? "graded" : "straight",
               thin[i], rot);
      check_floors(what, wedge_model(thin[i], rot, h0, 0), &f);
    }
  /* thin tips between two domains (the wedge's upper side an interface,
   * its lower one outer): the ladder slides the outer side's nodes to
   * face the interface's */
  for (int i = 0; i < (int)(sizeof thin / sizeof thin[0]); i++) {
    char what[64];
    snprintf(what, sizeof what, "graded wedge of %g deg in a square", thin[i]);
    check_floors(what, wedge_model(thin[i], 0.0, 0.2, 1), &f);
  }
  /* a pinch (aq_quad_pinch.c, aq_quad_chain.c) */
  /* river junctions: basin_junction_spike's 7.7-degree spike (a corner
   * the river stage makes from the banks: its quad at sin 7.7 = 0.134)
   * and river_width_junction_sliver's junction polygon, a triangle of
   * 0.85, 177.1 and 2.0 degrees; both tips' sides are interfaces.  Both
   * floors per quad and no safety net: the junction polygon's tips are
   * paired as ladders, whose interface nodes slide to face each other
   * (before: the net's global split, 14,858 and 18,772 quads, and on the
   * sliver 27 quads under the floor, worst by 0.207, and boundary corners
   * of up to 168.8 degrees; with the ladders but no sliding, 7 under the
   * floor, worst by 0.234, and 169.5 degrees) */
  /* and three width variants of test_river_sweep whose narrow model
   * corners were split under the floor: basin_width_corner_swap's 37.1
   * degrees by a clean-up swap (then 12.4 in three quads: 3 under the
   * floor, worst by 0.086) and three_reaches_width_junction_ring's 27.3,
   * in a junction polygon, by the ring split of a quad with a straight
   * bank corner (2 under the floor, worst by 0.064); and
   * basin_width_tip_flip_sweep83's 32.7, held by a tip triangle, by the
   * residual movement's flip into 19.4 and 13.2 (2 under the floor,
   * worst by 0.019) */
  static const char *const junctions[] = {"basin_junction_spike.aqm", "river_width_junction_sliver.aqm",
                                          "basin_width_corner_swap.aqm",
                                          "three_reaches_width_junction_ring.aqm",
                                          "basin_width_tip_flip_sweep83.aqm"};
  for (int i = 0; i < (int)(sizeof junctions / sizeof junctions[0]); i++) {
    char path[256];
    snprintf(path, sizeof path, "%s/models/%s", AQ_TEST_DATA, junctions[i]);
    check_floors(junctions[i], aq_test_read_file(path), &f);
    AQ_CHECK_MSG(!f.net, "%s: the quad stage's safety net made the quads", junctions[i]);
  }
  char *pinch = aq_test_read_file(AQ_TEST_DATA "/models/thin_strip_pinch.aqm");
  AQ_CHECK_MSG(pinch != NULL, "cannot read thin_strip_pinch.aqm");
  if (pinch) check_pinch(pinch);
  free(pinch);
  return aq_test_result("test_quad_floors");
}
