/* aq_tri_grade.c -- the interior spacing next to a feature-size limit.
 *
 * With the feature-size limit some boundary nodes carry a spacing below
 * the model's (a thin strip and its interfaces).  Interpolating that
 * small spacing across the first, domain-wide triangles would make the
 * whole neighbour fine (a disc inside a thin ring would take the ring's
 * spacing everywhere); interpolating only the model's spacing would put
 * large triangles next to the small ones.  So the spacing of a new
 * interior point p is
 *     min(model spacing interpolated at p,  min over limited nodes q of
 *         h(q) + grade * |p - q|),
 * the limited spacing spread into the interior at the boundary's grade
 * (aq_boundary.spacing_grade) until the model's spacing takes over.
 *
 * The limited nodes (boundary nodes and wells whose spacing is below the
 * model's) are bucketed in a uniform grid anchored at their bounding box,
 * about one node per cell.  A query searches rings of cells around p and
 * stops when the ring's distance times the grade exceeds the best value
 * so far, so it only looks within 1 / grade times the result; points far
 * from every limited node have a large spacing and are few, which keeps
 * the total work about linear in the number of points.  With no limited
 * node the grid is empty and nothing changes.
 */
#include <math.h>
#include <stdlib.h>

#include "aq_tri_internal.h"
#include "aq_tri_tuning.h"

static int32_t gcell(double v, double lo, double cs, int32_t n) {
  double c = (v - lo) / cs;
  if (!(c > 0.0)) return 0;
  if (c >= (double)n) return n - 1;
  return (int32_t)c;
}

void aq_hgrid_free(aq_hgrid *g) {
  free(g->cstart);
  free(g->node);
  g->cstart = NULL;
  g->node = NULL;
  g->n = 0;
}

aq_status aq_hgrid_build(aq_hgrid *g, const aq_cdt *c) {
  g->n = 0;
  g->cstart = NULL;
  g->node = NULL;
  if (!c->h0 || !(c->grade > 0.0)) return AQ_OK;
  double X0 = INFINITY, X1 = -INFINITY, Y0 = INFINITY, Y1 = -INFINITY;
  int32_t n = 0;
  for (int32_t v = 0; v < c->nfixed; v++) {
    if (!(c->h[v] < c->h0[v] * (1.0 - AQ_GRADE_LOWERED))) continue;
    n++;
    X0 = fmin(X0, c->xy[2 * v]); X1 = fmax(X1, c->xy[2 * v]);
    Y0 = fmin(Y0, c->xy[2 * v + 1]); Y1 = fmax(Y1, c->xy[2 * v + 1]);
  }
  if (n == 0) return AQ_OK;
  double W = X1 - X0, H = Y1 - Y0, ext = fmax(W, H);
  double cs = sqrt(W * H / n);
  if (!(cs > ext / n)) cs = ext / n; /* nodes along a line */
  if (!(cs > 0.0)) cs = 1.0;         /* a single node */
  double fx = W / cs + 1.0, fy = H / cs + 1.0, cap = 4.0 * n + 16.0;
  if (fx * fy > cap) cs *= sqrt(fx * fy / cap);
  /* the cells cover the whole box, so ring distances bound node distances */
  g->nx = (int32_t)(W / cs) + 1;
  g->ny = (int32_t)(H / cs) + 1;
  g->x0 = X0;
  g->y0 = Y0;
  g->cs = cs;
  size_t nc = (size_t)g->nx * (size_t)g->ny;
  g->cstart = calloc(nc + 1, sizeof(int32_t));
  g->node = malloc(sizeof(int32_t) * (size_t)n);
  if (!g->cstart || !g->node) { aq_hgrid_free(g); return AQ_ERR_NOMEM; }
  for (int pass = 0; pass < 2; pass++) {
    for (int32_t v = 0; v < c->nfixed; v++) {
      if (!(c->h[v] < c->h0[v] * (1.0 - AQ_GRADE_LOWERED))) continue;
      size_t k = (size_t)gcell(c->xy[2 * v + 1], Y0, cs, g->ny) * (size_t)g->nx +
                 (size_t)gcell(c->xy[2 * v], X0, cs, g->nx);
      if (pass == 0) g->cstart[k + 1]++;
      else g->node[g->cstart[k]++] = v;
    }
    if (pass == 0) for (size_t k = 0; k < nc; k++) g->cstart[k + 1] += g->cstart[k];
    else { for (size_t k = nc; k > 0; k--) g->cstart[k] = g->cstart[k - 1]; g->cstart[0] = 0; }
  }
  g->n = n;
  return AQ_OK;
}

double aq_hgrid_limit(const aq_hgrid *g, const aq_cdt *c, const double p[2], double h) {
  if (g->n == 0) return h;
  int32_t cx = gcell(p[0], g->x0, g->cs, g->nx), cy = gcell(p[1], g->y0, g->cs, g->ny);
  /* p may lie outside the grid: the first ring that can hold a node */
  double ox = fmax(0.0, fmax(g->x0 - p[0], p[0] - (g->x0 + g->nx * g->cs)));
  double oy = fmax(0.0, fmax(g->y0 - p[1], p[1] - (g->y0 + g->ny * g->cs)));
  double off = fmax(ox, oy);
  int32_t kmax = g->nx > g->ny ? g->nx : g->ny;
  for (int32_t k = 0; k <= kmax; k++) {
    /* cells of ring k are at least (k - 1) cells away from p */
    double dmin = fmax(off, k > 0 ? (double)(k - 1) * g->cs : 0.0);
    if (c->grade * dmin >= h) break;
    for (int32_t iy = cy - k; iy <= cy + k; iy++) {
      if (iy < 0 || iy >= g->ny) continue;
      int edge_row = iy == cy - k || iy == cy + k;
      for (int32_t ix = cx - k; ix <= cx + k; ix += edge_row ? 1 : 2 * k) {
        if (ix >= 0 && ix < g->nx) {
          size_t cell = (size_t)iy * (size_t)g->nx + (size_t)ix;
          for (int32_t j = g->cstart[cell]; j < g->cstart[cell + 1]; j++) {
            int32_t v = g->node[j];
            double hv = c->h[v] + c->grade * hypot(p[0] - c->xy[2 * v], p[1] - c->xy[2 * v + 1]);
            if (hv < h) h = hv;
          }
        }
        if (k == 0) break;
      }
    }
  }
  return h;
}
