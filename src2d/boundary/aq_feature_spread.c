/* aq_feature_spread.c -- thin tips (tri mode): the boundary's limited
 * spacing spread in the plane, as the tri stage spreads it into the
 * interior (aq_tri_grade.c).
 *
 * The grading of aq_feature.c runs along the boundary: a sample's
 * spacing grows by AQ_FS_GRADE per unit length of the boundary from the
 * limited samples.  The tri stage then spreads the boundary's limited
 * spacing into the interior by the same grade per unit of straight-line
 * distance.  Where the boundary turns back near a limited part, the two
 * disagree: beside a thin tip, the other edges at the tip point are a
 * tip's length away from the tip's graded side in the plane but, along
 * the boundary, the tip's length plus their own distance to the point.
 * In a river junction's 2-degree corner (tests/data/models/
 * river_width_junction_sliver.aqm) a bank node 6.4 from the tip side's
 * first 0.28 edge got a spacing of 6.9 (13.3 along the boundary), the
 * interior beside it 2.9, and the front's point for the interior's short
 * edges made a triangle of 19.6 degrees on the bank's 9.2 edge.  So, with
 * thin tips, every sample that is not frozen and every model point gets
 *     h(p) = min(h(p), min over limited samples and points q of
 *                h(q) + grade * |p - q|),
 * the interior's rule; it keeps the boundary grading (a grade in the
 * plane is one along the boundary too, which is never shorter).  Frozen
 * tip samples keep their spacing.
 *
 * Cost: the limited entries bucketed in a uniform grid about one entry
 * per cell; a query searches rings of cells and stops when the ring's
 * distance times the grade exceeds the best value, so it looks within
 * 1 / grade times its result: a few cells per sample. */
#include <math.h>
#include <stdlib.h>

#include "aq_feature_internal.h"

typedef struct sp_grid {
  double x0, y0, cs;
  int32_t nx, ny;
  int32_t *cstart, *node;
} sp_grid;

static int32_t sp_cell(double v, double lo, double cs, int32_t n) {
  double c = (v - lo) / cs;
  if (!(c > 0.0)) return 0;
  if (c >= (double)n) return n - 1;
  return (int32_t)c;
}

static int limited(const double *h, const double *h0, int32_t v) {
  return h[v] < h0[v] * (1.0 - AQ_FS_CHANGED);
}

/* Bucket the limited entries; 0 on OOM (*nlim: how many, 0: no grid). */
static int sp_build(sp_grid *g, int32_t n, const double *xy, const double *h, const double *h0,
                    int32_t *nlim) {
  double X0 = INFINITY, X1 = -INFINITY, Y0 = INFINITY, Y1 = -INFINITY;
  int32_t m = 0;
  for (int32_t v = 0; v < n; v++) {
    if (!limited(h, h0, v)) continue;
    m++;
    X0 = fmin(X0, xy[2 * v]); X1 = fmax(X1, xy[2 * v]);
    Y0 = fmin(Y0, xy[2 * v + 1]); Y1 = fmax(Y1, xy[2 * v + 1]);
  }
  *nlim = m;
  if (m == 0) return 1;
  double W = X1 - X0, H = Y1 - Y0, ext = fmax(W, H), cs = sqrt(W * H / m);
  if (!(cs > ext / m)) cs = ext / m; /* entries along a line */
  if (!(cs > 0.0)) cs = 1.0;         /* a single place */
  double fx = W / cs + 1.0, fy = H / cs + 1.0, cap = 4.0 * m + 16.0;
  if (fx * fy > cap) cs *= sqrt(fx * fy / cap);
  g->nx = (int32_t)(W / cs) + 1;
  g->ny = (int32_t)(H / cs) + 1;
  g->x0 = X0;
  g->y0 = Y0;
  g->cs = cs;
  size_t nc = (size_t)g->nx * (size_t)g->ny;
  g->cstart = calloc(nc + 1, sizeof(int32_t));
  g->node = malloc(sizeof(int32_t) * (size_t)m);
  if (!g->cstart || !g->node) return 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int32_t v = 0; v < n; v++) {
      if (!limited(h, h0, v)) continue;
      size_t k = (size_t)sp_cell(xy[2 * v + 1], Y0, cs, g->ny) * (size_t)g->nx +
                 (size_t)sp_cell(xy[2 * v], X0, cs, g->nx);
      if (pass == 0) g->cstart[k + 1]++;
      else g->node[g->cstart[k]++] = v;
    }
    if (pass == 0) for (size_t k = 0; k < nc; k++) g->cstart[k + 1] += g->cstart[k];
    else { for (size_t k = nc; k > 0; k--) g->cstart[k] = g->cstart[k - 1]; g->cstart[0] = 0; }
  }
  return 1;
}

/* min(hp, min over limited q of hq[q] + grade |p - q|), rings of cells
 * around p until their distance alone makes the bound. */
static double sp_query(const sp_grid *g, const double *xy, const double *hq, const double p[2],
                       double hp, double grade) {
  int32_t cx = sp_cell(p[0], g->x0, g->cs, g->nx), cy = sp_cell(p[1], g->y0, g->cs, g->ny);
  double ox = fmax(0.0, fmax(g->x0 - p[0], p[0] - (g->x0 + g->nx * g->cs)));
  double oy = fmax(0.0, fmax(g->y0 - p[1], p[1] - (g->y0 + g->ny * g->cs)));
  double off = fmax(ox, oy);
  int32_t kmax = g->nx > g->ny ? g->nx : g->ny;
  for (int32_t k = 0; k <= kmax; k++) {
    double dmin = fmax(off, k > 0 ? (double)(k - 1) * g->cs : 0.0);
    if (grade * dmin >= hp) break;
    for (int32_t iy = cy - k; iy <= cy + k; iy++) {
      if (iy < 0 || iy >= g->ny) continue;
      int edge_row = iy == cy - k || iy == cy + k;
      for (int32_t ix = cx - k; ix <= cx + k; ix += edge_row ? 1 : 2 * k) {
        if (ix >= 0 && ix < g->nx) {
          size_t cell = (size_t)iy * (size_t)g->nx + (size_t)ix;
          for (int32_t j = g->cstart[cell]; j < g->cstart[cell + 1]; j++) {
            int32_t v = g->node[j];
            double hv = hq[v] + grade * hypot(p[0] - xy[2 * v], p[1] - xy[2 * v + 1]);
            if (hv < hp) hp = hv;
          }
        }
        if (k == 0) break;
      }
    }
  }
  return hp;
}

int aq_fs_spread(int32_t n, const double *xy, double *h, const double *h0, const int8_t *fz,
                 double grade) {
  sp_grid g = {0};
  int32_t nlim = 0;
  /* the sources' values as the grading left them: one pass, since a
   * value spread in the plane is graded in the plane already */
  double *hq = malloc(sizeof(double) * ((size_t)n + 1));
  int ok = hq && sp_build(&g, n, xy, h, h0, &nlim);
  if (ok && nlim > 0) {
    for (int32_t v = 0; v < n; v++) hq[v] = h[v];
    for (int32_t v = 0; v < n; v++) {
      if (fz[v]) continue;
      double hp = fmin(h[v], h0[v]), hn = sp_query(&g, xy, hq, xy + 2 * v, hp, grade);
      if (hn < hp) h[v] = hn;
    }
  }
  free(hq);
  free(g.cstart);
  free(g.node);
  return ok;
}
