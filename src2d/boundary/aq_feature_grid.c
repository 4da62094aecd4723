/* aq_feature_grid.c -- the feature-size limit's grid (aq_feature.c has
 * the rule and the costs): the boundary cut into sub-edges and the wells,
 * bucketed in a uniform grid, and the distance queries on them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_feature_internal.h"

/* ---- grid of sub-edges ----------------------------------------------------- */


static int sub_push(fs_grid *G, const double a[2], const double b[2], int32_t e) {
  if (G->nsub == G->capsub) {
    int32_t cap = 2 * G->capsub + 64;
    fs_sub *p = realloc(G->sub, sizeof *p * (size_t)cap);
    if (!p) return 0;
    G->sub = p;
    G->capsub = cap;
  }
  fs_sub *s = &G->sub[G->nsub++];
  s->a[0] = a[0]; s->a[1] = a[1]; s->b[0] = b[0]; s->b[1] = b[1];
  s->e = e;
  return 1;
}

static int32_t cell_ix(double v, double lo, double cs, int32_t n) {
  double c = (v - lo) / cs;
  if (!(c > 0.0)) return 0;
  if (c >= (double)n) return n - 1;
  return (int32_t)c;
}

/* Position and unit tangent at arc length sl of piece i (segment s). */
void aq_fs_piece_point(const aq_bgeom *g, const aq_bspline *sp, int32_t i, double u, double sl,
                        double x[2], double t[2]) {
  if (!sp) {
    double L = g->pt_s[i + 1] - g->pt_s[i];
    double dx = g->pt_xy[2 * i + 2] - g->pt_xy[2 * i], dy = g->pt_xy[2 * i + 3] - g->pt_xy[2 * i + 1];
    double f = L > 0.0 ? sl / L : 0.0;
    x[0] = g->pt_xy[2 * i] + f * dx;
    x[1] = g->pt_xy[2 * i + 1] + f * dy;
    double l = hypot(dx, dy);
    t[0] = l > 0.0 ? dx / l : 1.0;
    t[1] = l > 0.0 ? dy / l : 0.0;
    return;
  }
  aq_bspline_eval(sp, u, x);
  double d[2];
  aq_bspline_deriv(sp, u, 1, d);
  double l = hypot(d[0], d[1]);
  t[0] = l > 0.0 ? d[0] / l : 1.0;
  t[1] = l > 0.0 ? d[1] / l : 0.0;
}

/* Cut every model edge into sub-edges and bucket them. */
int aq_fs_grid_build(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g) {
  for (int32_t s = 0; s < a->nsegs; s++) {
    const aq_bspline *sp = a->seg_curve[s] >= 0 ? g->spline[a->seg_curve[s]] : NULL;
    for (int32_t k = a->seg_start[s]; k < a->seg_start[s + 1]; k++) {
      int32_t e = a->seg_edges[k], i = g->pt_start[s] + (k - a->seg_start[s]);
      double I = aq_bgeom_piece_integral(g, s, k - a->seg_start[s]);
      double nk = ceil(I);
      if (sp && nk < 16.0) nk = 16.0;
      if (nk < 1.0) nk = 1.0;
      if (nk > 1e6) nk = 1e6;
      int32_t n = (int32_t)nk;
      int fwd = a->seg_efwd[k];
      double prev[2], t[2];
      /* parameter steps on a curve (chord error is what the crossing
       * check also accepts); equal lengths on a straight edge */
      double u0 = g->pt_u[i], u1 = g->pt_u[i + 1], L = g->pt_s[i + 1] - g->pt_s[i];
      aq_fs_piece_point(g, sp, i, u0, 0.0, prev, t);
      for (int32_t j = 1; j <= n; j++) {
        double f = (double)j / (double)n, x[2];
        aq_fs_piece_point(g, sp, i, u0 + f * (u1 - u0), f * L, x, t);
        if (!(fwd ? sub_push(G, prev, x, e) : sub_push(G, x, prev, e))) return 0;
        prev[0] = x[0];
        prev[1] = x[1];
      }
    }
  }
  double X0 = INFINITY, X1 = -INFINITY, Y0 = INFINITY, Y1 = -INFINITY, ext = 0.0;
  for (int32_t j = 0; j < G->nsub; j++) {
    const fs_sub *s = &G->sub[j];
    X0 = fmin(X0, fmin(s->a[0], s->b[0])); X1 = fmax(X1, fmax(s->a[0], s->b[0]));
    Y0 = fmin(Y0, fmin(s->a[1], s->b[1])); Y1 = fmax(Y1, fmax(s->a[1], s->b[1]));
    ext += hypot(s->b[0] - s->a[0], s->b[1] - s->a[1]);
  }
  double W = X1 - X0, H = Y1 - Y0, n = (double)G->nsub;
  double cs = fmax(ext / n, sqrt(W * H / n));
  if (!(cs > 0.0)) cs = fmax(W, H) > 0.0 ? fmax(W, H) / n : 1.0;
  double fx = W / cs + 1.0, fy = H / cs + 1.0, cap = 4.0 * n + 16.0;
  if (fx * fy > cap) { double r = sqrt(fx * fy / cap); fx /= r; fy /= r; cs *= r; }
  G->nx = fx < 1.0 ? 1 : (int32_t)fx;
  G->ny = fy < 1.0 ? 1 : (int32_t)fy;
  G->x0 = X0;
  G->y0 = Y0;
  G->cs = cs;
  size_t nc = (size_t)G->nx * (size_t)G->ny;
  G->cstart = calloc(nc + 1, sizeof(int32_t));
  G->mark = calloc((size_t)G->nsub + 1, sizeof(uint32_t));
  if (!G->cstart || !G->mark) return 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int32_t j = 0; j < G->nsub; j++) {
      const fs_sub *s = &G->sub[j];
      int32_t ix0 = cell_ix(fmin(s->a[0], s->b[0]), X0, cs, G->nx), ix1 = cell_ix(fmax(s->a[0], s->b[0]), X0, cs, G->nx);
      int32_t iy0 = cell_ix(fmin(s->a[1], s->b[1]), Y0, cs, G->ny), iy1 = cell_ix(fmax(s->a[1], s->b[1]), Y0, cs, G->ny);
      for (int32_t iy = iy0; iy <= iy1; iy++)
        for (int32_t ix = ix0; ix <= ix1; ix++) {
          size_t c = (size_t)iy * (size_t)G->nx + (size_t)ix;
          if (pass == 0) G->cstart[c + 1]++;
          else G->cl[G->cstart[c]++] = j;
        }
    }
    if (pass == 0) {
      for (size_t c = 0; c < nc; c++) G->cstart[c + 1] += G->cstart[c];
      G->cl = malloc(sizeof(int32_t) * ((size_t)G->cstart[nc] + 1));
      if (!G->cl) return 0;
    } else { /* the fill moved every start to the next cell's: shift back */
      for (size_t c = nc; c > 0; c--) G->cstart[c] = G->cstart[c - 1];
      G->cstart[0] = 0;
    }
  }
  return 1;
}

/* Bucket the model's wells in the cells of the sub-edge grid (wells
 * outside its box go to the nearest cell: cell_ix clamps). */
int aq_fs_wells_build(fs_grid *G, const aq_model *m) {
  size_t nc = (size_t)G->nx * (size_t)G->ny;
  G->nw = m->nwells;
  G->wxy = m->point_xy;
  G->wstart = calloc(nc + 2, sizeof(int32_t));
  G->wl = malloc(sizeof(int32_t) * ((size_t)m->nwells + 1));
  if (!G->wstart || !G->wl) return 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int32_t w = 0; w < m->nwells; w++) {
      const double *x = m->point_xy + 2 * m->well_pt[w];
      size_t c = (size_t)cell_ix(x[1], G->y0, G->cs, G->ny) * (size_t)G->nx +
                 (size_t)cell_ix(x[0], G->x0, G->cs, G->nx);
      if (pass == 0) G->wstart[c + 1]++;
      else G->wl[G->wstart[c]++] = m->well_pt[w];
    }
    if (pass == 0) {
      for (size_t c = 0; c < nc; c++) G->wstart[c + 1] += G->wstart[c];
    } else {
      for (size_t c = nc; c > 0; c--) G->wstart[c] = G->wstart[c - 1];
      G->wstart[0] = 0;
    }
  }
  return 1;
}

/* Distance from p to the nearest well other than model point `self`
 * (-1: none excluded), looked for below rmax (rmax returned if none). */
double aq_fs_grid_well_dist(const fs_grid *G, const double p[2], int32_t self, double rmax) {
  if (G->nw == 0) return rmax;
  int32_t ix0 = cell_ix(p[0] - rmax, G->x0, G->cs, G->nx), ix1 = cell_ix(p[0] + rmax, G->x0, G->cs, G->nx);
  int32_t iy0 = cell_ix(p[1] - rmax, G->y0, G->cs, G->ny), iy1 = cell_ix(p[1] + rmax, G->y0, G->cs, G->ny);
  double best = rmax;
  for (int32_t iy = iy0; iy <= iy1; iy++)
    for (int32_t ix = ix0; ix <= ix1; ix++) {
      size_t c = (size_t)iy * (size_t)G->nx + (size_t)ix;
      for (int32_t k = G->wstart[c]; k < G->wstart[c + 1]; k++) {
        int32_t q = G->wl[k];
        double d = hypot(G->wxy[2 * q] - p[0], G->wxy[2 * q + 1] - p[1]);
        /* (a well at the same place is the same node) */
        if (q != self && d > 0.0 && d < best) best = d;
      }
    }
  return best;
}

/* Smallest |q - p| over q on segment [a, b] outside the double cone
 * |d.t| > AQ_FS_CONE |d| around p's tangent t; INFINITY if none. */
static double seg_dist_outside_cone(const double p[2], const double t[2], const double a[2],
                                    const double b[2]) {
  double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
  double best = INFINITY;
  /* the unconstrained nearest point, then the ends, then the segment's
   * crossings with the cone's two boundary lines: the distance is convex
   * along the segment, so its minimum over the allowed part is one of
   * these */
  double cand[5];
  int nc = 0;
  double f = l2 > 0.0 ? ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / l2 : 0.0;
  cand[nc++] = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
  cand[nc++] = 0.0;
  cand[nc++] = 1.0;
  const double sn = AQ_FS_CONE_SIN;
  for (int k = -1; k <= 1; k += 2) {
    /* line through p along t rotated by +-40 degrees: cross(r, a + f e - p) = 0 */
    double rx = AQ_FS_CONE * t[0] - k * sn * t[1], ry = k * sn * t[0] + AQ_FS_CONE * t[1];
    double den = rx * ey - ry * ex;
    if (fabs(den) <= 1e-14 * sqrt(l2)) continue;
    double g = -(rx * (a[1] - p[1]) - ry * (a[0] - p[0])) / den;
    if (g >= 0.0 && g <= 1.0) cand[nc++] = g;
  }
  for (int i = 0; i < nc; i++) {
    double qx = a[0] + cand[i] * ex - p[0], qy = a[1] + cand[i] * ey - p[1];
    double d = sqrt(qx * qx + qy * qy);
    /* allowed (with a little slack so the crossings themselves count) */
    if (fabs(qx * t[0] + qy * t[1]) <= (AQ_FS_CONE + AQ_FS_CONE_SLACK) * d && d < best) best = d;
  }
  return best;
}

/* Clip segment [a, b] to the half-plane (x - p).nrm >= 0; 0 if nothing is left. */
static int clip_half(const double p[2], const double nrm[2], double a[2], double b[2]) {
  double da = (a[0] - p[0]) * nrm[0] + (a[1] - p[1]) * nrm[1];
  double db = (b[0] - p[0]) * nrm[0] + (b[1] - p[1]) * nrm[1];
  if (da < 0.0 && db < 0.0) return 0;
  if (da >= 0.0 && db >= 0.0) return 1;
  double f = da / (da - db), x = a[0] + f * (b[0] - a[0]), y = a[1] + f * (b[1] - a[1]);
  if (da < 0.0) { a[0] = x; a[1] = y; } else { b[0] = x; b[1] = y; }
  return 1;
}

static int edges_adjacent(const aq_ganalysis *a, int32_t e, int32_t f) {
  return e == f || a->ea[e] == a->ea[f] || a->ea[e] == a->eb[f] || a->eb[e] == a->ea[f] ||
         a->eb[e] == a->eb[f];
}

/* Length of the tip of the corner at model point P on edge e: the first
 * boundary edge from a thin tip spans it (one triangle, the tip's own,
 * as thin as the corner), capped so a short edge keeps a graded part. */
double aq_fs_tip_length(const fs_grid *G, int32_t P) {
  return G->ptip[P];
}

/* Does sub-edge [sa, sb] of edge f (adjacent to e), at distance d from p
 * on e, come from a thin corner between them: f nearer than
 * sin(AQ_FS_THIN_DEG) times p's distance r to a shared point P, the
 * sub-edge reaching AQ_FS_THIN_REACH r from P (f runs beside p, not a
 * short edge that turns away), and r past P's tip length (a curved
 * side's chord is shorter than its arc: half of it)? */
static int thin_side(const fs_grid *G, const double p[2], int32_t e, const fs_sub *sub, double d) {
  const aq_ganalysis *a = G->a;
  int32_t ends[2] = {a->ea[e], a->eb[e]}, f = sub->e;
  for (int k = 0; k < 2; k++) {
    int32_t P = ends[k];
    if ((P != a->ea[f] && P != a->eb[f]) || (G->probe >= 0 && P != G->probe)) continue;
    const double *x = G->pxy + 2 * P;
    double r = hypot(p[0] - x[0], p[1] - x[1]);
    double reach = fmax(hypot(sub->a[0] - x[0], sub->a[1] - x[1]), hypot(sub->b[0] - x[0], sub->b[1] - x[1]));
    double sine = G->probe >= 0 ? AQ_FS_THIN_SIN : AQ_FS_WEDGE_SIN; /* a tip only at a thin corner */
    if (d < sine * r && reach >= AQ_FS_THIN_REACH * r && r >= 0.5 * aq_fs_tip_length(G, P)) return 1;
  }
  return 0;
}

/* Local feature size at p on model edge e (tangent t along e's a->b), or
 * with e < 0 the plain distance to the boundary (wells); only distances
 * below rmax are looked for (rmax returned if none). */
double aq_fs_grid_lfs(fs_grid *G, const double p[2], const double t[2], int32_t e, double rmax) {
  if (++G->stamp == 0) { memset(G->mark, 0, sizeof(uint32_t) * (size_t)G->nsub); G->stamp = 1; }
  int32_t ix0 = cell_ix(p[0] - rmax, G->x0, G->cs, G->nx), ix1 = cell_ix(p[0] + rmax, G->x0, G->cs, G->nx);
  int32_t iy0 = cell_ix(p[1] - rmax, G->y0, G->cs, G->ny), iy1 = cell_ix(p[1] + rmax, G->y0, G->cs, G->ny);
  double best = rmax;
  double nrm[2] = {-t[1], t[0]}; /* inward: the domain is left of a->b */
  int outer = e >= 0 && G->outer[e];
  for (int32_t iy = iy0; iy <= iy1; iy++)
    for (int32_t ix = ix0; ix <= ix1; ix++) {
      size_t c = (size_t)iy * (size_t)G->nx + (size_t)ix;
      for (int32_t k = G->cstart[c]; k < G->cstart[c + 1]; k++) {
        int32_t j = G->cl[k];
        if (G->mark[j] == G->stamp) continue;
        G->mark[j] = G->stamp;
        const fs_sub *s = &G->sub[j];
        double a[2] = {s->a[0], s->a[1]}, b[2] = {s->b[0], s->b[1]}, d;
        if (e < 0) {
          double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
          double f = l2 > 0.0 ? ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / l2 : 0.0;
          f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
          d = hypot(a[0] + f * ex - p[0], a[1] + f * ey - p[1]);
        } else {
          int adj = edges_adjacent(G->a, e, s->e);
          if (adj ? !(G->thin && G->allow_thin && s->e != e) : G->probe >= 0) continue;
          if (outer && !clip_half(p, nrm, a, b)) continue;
          d = seg_dist_outside_cone(p, t, a, b);
          /* the other side of a thin corner, beyond the corner's tip */
          if (adj && !thin_side(G, p, e, s, d)) continue;
        }
        if (d < best) best = d;
      }
    }
  return best;
}

