/* aq_feature.c -- the spacing limited to the local feature size.
 *
 * A domain narrower than its spacing (a strip of width w with spacing
 * h > w along it) would get boundary edges much longer than the strip is
 * wide, and triangles across it with angles of a few degrees.  So the
 * spacing along the boundary is limited to the local feature size (LFS):
 * at a boundary point p on model edge E, the distance to the nearest
 * boundary point q that is not adjacent to p.  Adjacent are
 *   - the points of E and of the model edges sharing an end point with E
 *     (so the two sides of a corner never limit each other, whatever its
 *     angle: no refinement towards sharp input corners);
 *   - points q that lie within AQ_FS_CONE of p's tangent line (a chain
 *     of short collinear or gently turning model edges is one feature);
 *   - for an outer edge (no domain on the right), points behind it: the
 *     outside is not meshed.
 * A well nearer than that counts as such a point too (issue 20: a well a
 * tenth of the spacing from an edge left triangles of a few degrees
 * between them, and the quads made of them folded), and a well's own
 * spacing is limited by its distance to the boundary and to the nearest
 * other well (a cluster of wells closer than the spacing).
 * Thin tips (tri mode only, aq_boundary_opts.thin_tips): the quad stage
 * is tuned on the rule above, but triangles along a thin wedge then span
 * it with angles of the wedge's own size.  With thin tips the other side
 * of a corner under AQ_FS_THIN_DEG does limit a point p on one side (at
 * distance r from the corner point P) where it runs beside p (nearer than
 * r sin AQ_FS_THIN_DEG, reaching AQ_FS_THIN_REACH r from P) and r is past
 * the tip's length (AQ_FS_TIP times P's spacing): the spacing follows the
 * width out of the tip, geometrically, and the tip is one boundary edge
 * whose samples are frozen at AQ_FS_TIP_STRETCH times its length (the
 * grading does not lower them; a probe at each piece end finds the tip).
 * The spacing becomes h' = min(h, AQ_FS_FACTOR * lfs), never below
 * AQ_FS_FLOOR * h, and what it lowered is then graded: h'(p) <= h'(q) +
 * AQ_FS_GRADE * (distance along the boundary) for every limited q, so
 * the spacing grows out of a thin part by at most a factor 1 + AQ_FS_GRADE
 * per spacing (the model's own spacing is not graded where no thin
 * feature lowers it).  The tri stage spreads the limited spacing into
 * the interior at the same grade (aq_tri_grade.c), which keeps the
 * transition into a wide neighbour smooth.
 *
 * Cost: the boundary is cut into about one sub-edge per spacing (16 per
 * curved model edge at least) and bucketed in a uniform grid anchored at
 * their bounding box (cells about one sub-edge long, at most 4 per
 * sub-edge).  Each model edge is walked in steps of half the limited
 * spacing; a sample asks the grid for the nearest non-adjacent sub-edge
 * within the radius where it could still limit the spacing (h / factor),
 * which visits a few cells.  The grading is Dijkstra's algorithm over the
 * samples (a binary heap): O(n log n) in the number of samples, which is
 * about twice the number of boundary nodes.  Nothing depends on absolute
 * sizes: every length is relative to the spacing or the model's box.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary_internal.h"

/* ---- grid of sub-edges ----------------------------------------------------- */

typedef struct fs_sub {
  double a[2], b[2]; /* ends, in the model edge's a->b direction */
  int32_t e;         /* model edge (aq_ganalysis index) */
} fs_sub;

typedef struct fs_grid {
  fs_sub *sub;
  int32_t nsub, capsub;
  double x0, y0, cs;   /* anchor (box low corner) and cell size */
  int32_t nx, ny;
  int32_t *cstart;     /* [nx*ny+1] */
  int32_t *cl;         /* sub-edges per cell */
  uint32_t *mark;      /* [nsub] query stamps */
  uint32_t stamp;
  const aq_ganalysis *a;
  const int8_t *outer; /* [nedges] 1 if no domain on the right */
  /* wells bucketed in the same cells (a well closer to the boundary
   * than the spacing limits it there, as a near edge does) */
  const double *wxy;   /* [2 nw] well positions (borrowed)       */
  int32_t nw;
  int32_t *wstart;     /* [nx*ny+1] */
  int32_t *wl;         /* wells per cell */
  /* thin tips (tri mode, aq_feature_tip.c): the sides of a corner under
   * AQ_FS_THIN_DEG limit each other beyond the tip's length */
  int thin;            /* 1: on */
  int allow_thin;      /* the current sample is outside every tip zone */
  int32_t probe;       /* >= 0: only the corner at this model point counts */
  const double *pxy;   /* [2 npoints] model points (borrowed)     */
  const double *ph;    /* [npoints] model spacing (borrowed)      */
  double *elen;        /* [nedges] model edge lengths (owned)     */
} fs_grid;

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
static void piece_point(const aq_bgeom *g, const aq_bspline *sp, int32_t i, double u, double sl,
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
static int grid_build(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g) {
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
      piece_point(g, sp, i, u0, 0.0, prev, t);
      for (int32_t j = 1; j <= n; j++) {
        double f = (double)j / (double)n, x[2];
        piece_point(g, sp, i, u0 + f * (u1 - u0), f * L, x, t);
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
static int wells_build(fs_grid *G, const aq_model *m) {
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
static double grid_well_dist(const fs_grid *G, const double p[2], int32_t self, double rmax) {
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
static double tip_length(const fs_grid *G, int32_t P, int32_t e) {
  return fmin(AQ_FS_TIP * G->ph[P], AQ_FS_TIP_MAX * G->elen[e]);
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
    if (d < AQ_FS_THIN_SIN * r && reach >= AQ_FS_THIN_REACH * r && r >= 0.5 * tip_length(G, P, e)) return 1;
  }
  return 0;
}

/* Local feature size at p on model edge e (tangent t along e's a->b), or
 * with e < 0 the plain distance to the boundary (wells); only distances
 * below rmax are looked for (rmax returned if none). */
static double grid_lfs(fs_grid *G, const double p[2], const double t[2], int32_t e, double rmax) {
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

/* ---- samples and grading ----------------------------------------------------- */

typedef struct fs_heap { int32_t *a; int32_t n; const double *key; } fs_heap;

static void heap_up(fs_heap *H, int32_t i, int32_t *pos) {
  int32_t v = H->a[i];
  while (i > 0) {
    int32_t p = (i - 1) / 2;
    if (H->key[H->a[p]] <= H->key[v]) break;
    H->a[i] = H->a[p];
    pos[H->a[i]] = i;
    i = p;
  }
  H->a[i] = v;
  pos[v] = i;
}

static int32_t heap_pop(fs_heap *H, int32_t *pos) {
  int32_t top = H->a[0], v = H->a[--H->n], i = 0;
  pos[top] = -2;
  if (H->n == 0) return top;
  for (;;) {
    int32_t c = 2 * i + 1;
    if (c >= H->n) break;
    if (c + 1 < H->n && H->key[H->a[c + 1]] < H->key[H->a[c]]) c++;
    if (H->key[H->a[c]] >= H->key[v]) break;
    H->a[i] = H->a[c];
    pos[H->a[i]] = i;
    i = c;
  }
  H->a[i] = v;
  pos[v] = i;
  return top;
}

/* Grade h over a graph of samples: consecutive samples of a piece are
 * linked (length ds), and a piece's end samples are linked to their model
 * point's node (length 0).  Dijkstra from the smallest values. */
static int grade(int32_t nv, double *h, const int32_t *nb_start, const int32_t *nb,
                 const double *nbl, const int8_t *frozen, double grade_per_len) {
  int32_t *pos = malloc(sizeof(int32_t) * ((size_t)nv + 1));
  fs_heap H = {malloc(sizeof(int32_t) * ((size_t)nv + 1)), 0, h};
  if (!pos || !H.a) { free(pos); free(H.a); return 0; }
  for (int32_t v = 0; v < nv; v++) { H.a[H.n] = v; heap_up(&H, H.n++, pos); }
  while (H.n > 0) {
    int32_t v = heap_pop(&H, pos);
    for (int32_t k = nb_start[v]; k < nb_start[v + 1]; k++) {
      int32_t w = nb[k];
      double hv = h[v] + grade_per_len * nbl[k];
      if (pos[w] >= 0 && !frozen[w] && hv < h[w]) { h[w] = hv; heap_up(&H, pos[w], pos); }
    }
  }
  free(pos);
  free(H.a);
  return 1;
}

/* Samples along the boundary pieces and the graph that grades them. */
typedef struct fs_samples {
  int32_t *ps_start;   /* [npt] first sample of each piece            */
  double *ss, *hs, *h0;/* [ns] arc length in the piece, limited spacing (INFINITY: not lowered), model spacing */
  int32_t ns, cap;
  int32_t *nb_start, *nb; /* graph: samples, then model points        */
  double *nbl;         /* link lengths                                */
  int8_t *fz;          /* [ns + npoints] 1: frozen (a thin tip), not graded */
} fs_samples;

static int push_sample(fs_samples *S, double sl, double hs, double h0, int frozen) {
  if (S->ns + 1 >= S->cap) {
    int32_t nc = 2 * S->cap + 1024;
    double *s2 = realloc(S->ss, sizeof(double) * (size_t)nc);
    if (s2) S->ss = s2;
    double *h2 = realloc(S->hs, sizeof(double) * (size_t)nc);
    if (h2) S->hs = h2;
    double *h3 = realloc(S->h0, sizeof(double) * (size_t)nc);
    if (h3) S->h0 = h3;
    int8_t *f4 = realloc(S->fz, (size_t)nc);
    if (f4) S->fz = f4;
    if (!s2 || !h2 || !h3 || !f4) return 0;
    S->cap = nc;
  }
  S->ss[S->ns] = sl;
  S->hs[S->ns] = hs;
  S->h0[S->ns] = h0;
  S->fz[S->ns] = (int8_t)frozen;
  S->ns++;
  return 1;
}

/* Position and tangent (along the model edge's a->b) at arc length sl of
 * piece i, its parameter in *u (curves; in: the parameter at *sl0). */
static void piece_xt(const aq_bgeom *g, const aq_bspline *sp, int32_t i, int up, double sgn, double sl,
                     double u, double x[2], double t[2]) {
  piece_point(g, sp, i, u, sl, x, t);
  if (sp && !up) { t[0] = -t[0]; t[1] = -t[1]; } /* along the piece */
  t[0] *= sgn;
  t[1] *= sgn;
}

/* Parameter at arc length sl from piece i's start (straight: unused). */
static double piece_u(const aq_bgeom *g, const aq_bspline *sp, int32_t i, int up, double sl) {
  if (!sp) return 0.0;
  double u = up ? aq_bspline_param_at_length(sp, g->pt_u[i], sl) : aq_bspline_param_before_length(sp, g->pt_u[i], sl);
  return (up ? u > g->pt_u[i + 1] : u < g->pt_u[i + 1]) ? g->pt_u[i + 1] : u;
}

/* Is the corner at model point P (an end of e) thin, seen from x on e
 * at the tip's end: an edge sharing P nearer than sin(AQ_FS_THIN_DEG)
 * times x's distance to P (outside the cone, in front of an outer edge)? */
static int thin_probe(fs_grid *G, const double x[2], const double t[2], int32_t e, int32_t P) {
  double r = hypot(x[0] - G->pxy[2 * P], x[1] - G->pxy[2 * P + 1]);
  G->allow_thin = 1;
  G->probe = P;
  double d = grid_lfs(G, x, t, e, AQ_FS_THIN_SIN * r);
  G->allow_thin = 0;
  G->probe = -1;
  return d < AQ_FS_THIN_SIN * r;
}

/* The tip zones of piece i: [0, *z0) and (*z1, L] (none: 0 and L). */
static void tip_zones(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, const aq_bspline *sp, int32_t k,
                      int32_t i, int up, double sgn, double *z0, double *z1) {
  int32_t e = a->seg_edges[k];
  double L = g->pt_s[i + 1] - g->pt_s[i], x[2], t[2];
  *z0 = 0.0;
  *z1 = L;
  if (!G->thin || !(L > 0.0)) return;
  int32_t P0 = g->pt_point[i], P1 = g->pt_point[i + 1];
  double r0 = tip_length(G, P0, e), r1 = tip_length(G, P1, e);
  piece_xt(g, sp, i, up, sgn, r0, piece_u(g, sp, i, up, r0), x, t);
  if (thin_probe(G, x, t, e, P0)) *z0 = r0;
  piece_xt(g, sp, i, up, sgn, L - r1, piece_u(g, sp, i, up, L - r1), x, t);
  if (thin_probe(G, x, t, e, P1)) *z1 = L - r1;
}

/* Walk piece i (edge k of segment s) in steps of half the limited spacing.
 * Thin tips: the samples of a tip zone [0, z0) or (z1, L] keep a spacing
 * of AQ_FS_TIP_STRETCH times its length, frozen (not graded from the
 * width beyond it), and the zone's end is sampled on both sides of the
 * jump, unless frz says otherwise (bit 1: the start zone is frozen, bit 2:
 * the end zone); a zone not frozen only keeps the corner's other side
 * from limiting it.  *mixed: bit 1 (2) when something else (a
 * non-adjacent edge, a well) lowers a sample of a frozen start (end) zone. */
static int walk_piece(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, const aq_bspline *sp,
                      int32_t k, int32_t i, double z0, double z1, int frz, fs_samples *S, int *mixed) {
  int32_t e = a->seg_edges[k];
  double L = g->pt_s[i + 1] - g->pt_s[i], hP = g->pt_h[i], hQ = g->pt_h[i + 1];
  double u = g->pt_u[i], sl = 0.0;
  int up = g->pt_u[i + 1] >= g->pt_u[i];
  /* tangent along the model edge's a->b: the piece runs it a->b when fwd */
  double sgn = a->seg_efwd[k] ? 1.0 : -1.0;
  S->ps_start[i] = S->ns;
  for (;;) {
    double x[2], t[2];
    piece_xt(g, sp, i, up, sgn, sl, u, x, t);
    double hl = L > 0.0 ? hP + (hQ - hP) * sl / L : hP;
    int tip = sl < z0 || sl > z1, frozen = (sl < z0 && (frz & 1)) || (sl > z1 && (frz & 2));
    if (sl == z0 && (frz & 1) && z0 > 0.0 && !push_sample(S, z0 * (1.0 - AQ_FS_TIP_GAP), INFINITY, AQ_FS_TIP_STRETCH * z0, 1))
      return 0;
    G->allow_thin = !tip;
    double lfs = grid_lfs(G, x, t, e, hl / AQ_FS_FACTOR);
    G->allow_thin = 0;
    lfs = grid_well_dist(G, x, -1, lfs);
    double hlim = fmax(fmin(hl, AQ_FS_FACTOR * lfs), AQ_FS_FLOOR * hl);
    /* only what the feature size lowered is graded: the model's own
     * spacing stays as given where no thin feature asks for less */
    int lowered = hlim < hl * (1.0 - AQ_FS_CHANGED);
    if (frozen && lowered) *mixed |= sl < z0 ? 1 : 2;
    if (frozen && !lowered) {
      if (!push_sample(S, sl, INFINITY, AQ_FS_TIP_STRETCH * (sl < z0 ? z0 : L - z1), 1)) return 0;
    } else if (!push_sample(S, sl, lowered ? hlim : INFINITY, hl, 0)) {
      return 0;
    }
    if (sl == z1 && (frz & 2) && z1 < L && !push_sample(S, z1 + AQ_FS_TIP_GAP * (L - z1), INFINITY, AQ_FS_TIP_STRETCH * (L - z1), 1))
      return 0;
    if (sl >= L) break;
    double step = 0.5 * hlim;
    if (sl + step > L - 0.25 * step) step = L - sl;
    /* a tip zone's end is a sample */
    double stop = sl < z0 ? z0 : sl < z1 ? z1 : L;
    if (stop < L && sl + step >= stop) step = stop - sl;
    /* along the piece, which may run against the curve's parameter */
    double u1 = !sp ? 0.0 : up ? aq_bspline_param_at_length(sp, u, step)
                               : aq_bspline_param_before_length(sp, u, step);
    if (sp) {
      /* the parameter must stay inside the piece */
      if (up ? u1 > g->pt_u[i + 1] : u1 < g->pt_u[i + 1]) u1 = g->pt_u[i + 1];
      u = u1;
    }
    if (stop < L && step == stop - sl) sl = stop;
    else sl = sl + step >= L ? L : sl + step;
    if (sl >= L && sp) u = g->pt_u[i + 1];
  }
  return 1;
}

/* Sample piece i; a tip zone that something else limits too is not
 * frozen (a frozen tip beside a lowered sample would make boundary edges
 * far shorter than the spacing between them), and the piece walked again. */
static int sample_piece(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, const aq_bspline *sp,
                        int32_t k, int32_t i, fs_samples *S) {
  double z0, z1;
  int up = g->pt_u[i + 1] >= g->pt_u[i];
  tip_zones(G, a, g, sp, k, i, up, a->seg_efwd[k] ? 1.0 : -1.0, &z0, &z1);
  int32_t first = S->ns;
  int frz = 3;
  for (int pass = 0; pass < 3; pass++) {
    int mixed = 0;
    S->ns = first;
    S->ps_start[i] = first;
    if (!walk_piece(G, a, g, sp, k, i, z0, z1, frz, S, &mixed)) return 0;
    if (!mixed) break;
    frz &= ~mixed;
  }
  return 1;
}

static int sample_all(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, fs_samples *S) {
  for (int32_t s = 0; s < a->nsegs; s++) {
    const aq_bspline *sp = a->seg_curve[s] >= 0 ? g->spline[a->seg_curve[s]] : NULL;
    for (int32_t k = a->seg_start[s]; k < a->seg_start[s + 1]; k++)
      if (!sample_piece(G, a, g, sp, k, g->pt_start[s] + (k - a->seg_start[s]), S)) return 0;
  }
  return 1;
}

/* End (exclusive) of piece i's samples, in segment s: where the next
 * piece's start, or at the segment's last sample. */
static int32_t piece_end(const aq_ganalysis *a, const aq_bgeom *g, const fs_samples *S, int32_t s, int32_t i) {
  if (i + 1 < g->pt_start[s + 1] - 1) return S->ps_start[i + 1];
  return s + 1 < a->nsegs ? S->ps_start[g->pt_start[s + 1]] : S->ns;
}

/* Link v -> w of length l: counted in pass 0, filled in pass 1. */
static void link(fs_samples *S, int pass, int32_t v, int32_t w, double l) {
  if (pass == 0) {
    S->nb_start[v + 1]++;
  } else {
    S->nb[S->nb_start[v]] = w;
    S->nbl[S->nb_start[v]++] = l;
  }
}

/* Consecutive samples of a piece are linked (their distance), and a
 * piece's end samples to their model point's node (length 0). */
static void link_pass(const aq_ganalysis *a, const aq_bgeom *g, fs_samples *S, int pass) {
  int32_t ns = S->ns;
  for (int32_t s = 0; s < a->nsegs; s++)
    for (int32_t i = g->pt_start[s]; i < g->pt_start[s + 1] - 1; i++) {
      int32_t j0 = S->ps_start[i], jend = piece_end(a, g, S, s, i);
      for (int32_t j = j0; j + 1 < jend; j++) {
        link(S, pass, j, j + 1, S->ss[j + 1] - S->ss[j]);
        link(S, pass, j + 1, j, S->ss[j + 1] - S->ss[j]);
      }
      int32_t ends[2] = {j0, jend - 1}, pts[2] = {ns + a->seg_pts[i], ns + a->seg_pts[i + 1]};
      for (int k = 0; k < 2; k++) {
        link(S, pass, ends[k], pts[k], 0.0);
        link(S, pass, pts[k], ends[k], 0.0);
      }
    }
}

/* The graph: samples 0..ns-1 and model points ns..ns+npoints-1. */
static int build_graph(const aq_model *m, const aq_ganalysis *a, const aq_bgeom *g, fs_samples *S) {
  int32_t nv = S->ns + m->npoints;
  S->nb_start = calloc((size_t)nv + 2, sizeof(int32_t));
  double *hv = realloc(S->hs, sizeof(double) * ((size_t)nv + 1));
  if (hv) S->hs = hv;
  int8_t *fz = realloc(S->fz, (size_t)nv + 1);
  if (fz) S->fz = fz;
  if (!S->nb_start || !hv || !fz) return 0;
  for (int32_t p = 0; p < m->npoints; p++) S->hs[S->ns + p] = INFINITY;
  for (int32_t p = 0; p < m->npoints; p++) S->fz[S->ns + p] = 0;
  link_pass(a, g, S, 0);
  for (int32_t v = 0; v < nv; v++) S->nb_start[v + 1] += S->nb_start[v];
  S->nb = malloc(sizeof(int32_t) * ((size_t)S->nb_start[nv] + 1));
  S->nbl = malloc(sizeof(double) * ((size_t)S->nb_start[nv] + 1));
  if (!S->nb || !S->nbl) return 0;
  link_pass(a, g, S, 1);
  for (int32_t v = nv; v > 0; v--) S->nb_start[v] = S->nb_start[v - 1];
  S->nb_start[0] = 0;
  return 1;
}

/* Keep the tables of the pieces the limit changed, and the model points'
 * limited spacing. */
static int keep_limited(const aq_model *m, const aq_ganalysis *a, aq_bgeom *g, const fs_samples *S) {
  int32_t npt = g->pt_start[g->nsegs], ns = S->ns;
  g->lim_start = malloc(sizeof(int32_t) * ((size_t)npt + 1));
  g->point_h = malloc(sizeof(double) * ((size_t)m->npoints + 1));
  g->lim_s = malloc(sizeof(double) * ((size_t)ns + 1));
  g->lim_h = malloc(sizeof(double) * ((size_t)ns + 1));
  if (!g->lim_start || !g->point_h || !g->lim_s || !g->lim_h) return 0;
  for (int32_t p = 0; p < m->npoints; p++)
    g->point_h[p] = fmin(S->hs[ns + p], m->point_spacing[p]);
  int32_t nl = 0;
  for (int32_t s = 0; s < a->nsegs; s++) {
    for (int32_t i = g->pt_start[s]; i < g->pt_start[s + 1]; i++) {
      g->lim_start[i] = nl;
      if (i == g->pt_start[s + 1] - 1) continue; /* no piece */
      int32_t j0 = S->ps_start[i], jend = piece_end(a, g, S, s, i);
      int changed = 0;
      for (int32_t j = j0; j < jend; j++) changed |= S->hs[j] < S->h0[j] * (1.0 - AQ_FS_CHANGED);
      if (!changed) continue;
      for (int32_t j = j0; j < jend; j++) {
        g->lim_s[nl] = S->ss[j];
        g->lim_h[nl] = fmin(S->hs[j], S->h0[j]);
        nl++;
      }
    }
  }
  g->lim_start[npt] = nl;
  return 1;
}

/* Length of every model edge (its piece's arc length), for the tips. */
static double *edge_lengths(const aq_ganalysis *a, const aq_bgeom *g) {
  double *l = calloc((size_t)a->nedges + 1, sizeof(double));
  if (!l) return NULL;
  for (int32_t s = 0; s < a->nsegs; s++)
    for (int32_t k = a->seg_start[s]; k < a->seg_start[s + 1]; k++) {
      int32_t i = g->pt_start[s] + (k - a->seg_start[s]);
      l[a->seg_edges[k]] = g->pt_s[i + 1] - g->pt_s[i];
    }
  return l;
}

aq_status aq_feature_limit(const aq_model *m, const aq_ganalysis *a, aq_bgeom *g,
                           double *well_spacing, int thin_tips) {
  aq_status st = AQ_ERR_NOMEM;
  fs_grid G;
  memset(&G, 0, sizeof G);
  G.a = a;
  G.thin = thin_tips;
  G.probe = -1;
  G.pxy = m->point_xy;
  G.ph = m->point_spacing;
  if (thin_tips && !(G.elen = edge_lengths(a, g))) return AQ_ERR_NOMEM;
  fs_samples S;
  memset(&S, 0, sizeof S);
  int32_t npt = g->pt_start[g->nsegs]; /* entries of the pt_* arrays */
  int8_t *outer = malloc((size_t)a->nedges + 1);
  S.ps_start = malloc(sizeof(int32_t) * ((size_t)npt + 1));
  if (!outer || !S.ps_start) goto done;
  for (int32_t e = 0; e < a->nedges; e++) outer[e] = a->eloop_r[e] < 0;
  G.outer = outer;
  if (!grid_build(&G, a, g) || !wells_build(&G, m) || !sample_all(&G, a, g, &S) || !build_graph(m, a, g, &S) ||
      !grade(S.ns + m->npoints, S.hs, S.nb_start, S.nb, S.nbl, S.fz, AQ_FS_GRADE) || !keep_limited(m, a, g, &S))
    goto done;
  /* wells: limited by their distance to the boundary */
  for (int32_t w = 0; w < m->nwells && well_spacing; w++) {
    const double *x = m->point_xy + 2 * m->well_pt[w], t[2] = {1.0, 0.0};
    double h = well_spacing[w];
    double d = grid_lfs(&G, x, t, -1, h / AQ_FS_FACTOR);
    d = grid_well_dist(&G, x, m->well_pt[w], d);
    well_spacing[w] = fmax(fmin(h, AQ_FS_FACTOR * d), AQ_FS_FLOOR * h);
  }
  st = AQ_OK;
done:
  free(G.sub); free(G.cstart); free(G.cl); free(G.mark); free(G.wstart); free(G.wl);
  free(outer); free(S.ps_start); free(S.ss); free(S.hs); free(S.h0); free(S.fz); free(G.elen);
  free(S.nb_start); free(S.nb); free(S.nbl);
  return st;
}
