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
 * The sides of a wider corner, under AQ_FS_WEDGE_DEG, limit each other
 * the same way beyond half the tip's length, without a frozen tip.
 * A tip is its corner's, as long on every side: where another feature
 * limits a tip below its spacing the tip is shortened (on every side),
 * and a frozen tip still grades its point from the spacing beyond it.
 * With thin tips the graded spacing is also spread in the plane, the tri
 * stage's rule for the interior (aq_feature_spread.c: the grading along
 * the boundary goes around a thin tip, and the bank beside it stayed
 * coarser than the interior next to it).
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
 * about twice the number of boundary nodes.  With thin tips a round that
 * shortened a tip is followed by another, which walks only the pieces at
 * the points whose tips changed (sample_all), and the spread in the plane
 * is a k-d tree query per sample (aq_feature_spread.c).  Nothing depends
 * on absolute sizes: every length is relative to the spacing or the
 * model's box.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_feature_internal.h"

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
  double *xs;          /* [2 ns] position (thin tips: the spread in the plane) */
  int32_t ns, cap;
  int32_t *nb_start, *nb; /* graph: samples, then model points        */
  double *nbl;         /* link lengths                                */
  int8_t *fz;          /* [ns + npoints] 1: frozen (a thin tip), not graded */
} fs_samples;

/* Room for n more samples; 0 on OOM. */
static int reserve_samples(fs_samples *S, int32_t n) {
  if (S->ns + n >= S->cap) {
    int32_t nc = 2 * S->cap + 1024;
    if (nc <= S->ns + n) nc = S->ns + n + 1;
    double *s2 = realloc(S->ss, sizeof(double) * (size_t)nc);
    if (s2) S->ss = s2;
    double *h2 = realloc(S->hs, sizeof(double) * (size_t)nc);
    if (h2) S->hs = h2;
    double *h3 = realloc(S->h0, sizeof(double) * (size_t)nc);
    if (h3) S->h0 = h3;
    int8_t *f4 = realloc(S->fz, (size_t)nc);
    if (f4) S->fz = f4;
    double *x5 = realloc(S->xs, sizeof(double) * 2 * (size_t)nc);
    if (x5) S->xs = x5;
    if (!s2 || !h2 || !h3 || !f4 || !x5) return 0;
    S->cap = nc;
  }
  return 1;
}

static int push_sample(fs_samples *S, const double x[2], double sl, double hs, double h0, int frozen) {
  if (!reserve_samples(S, 1)) return 0;
  S->ss[S->ns] = sl;
  S->hs[S->ns] = hs;
  S->h0[S->ns] = h0;
  S->fz[S->ns] = (int8_t)frozen;
  S->xs[2 * S->ns] = x[0];
  S->xs[2 * S->ns + 1] = x[1];
  S->ns++;
  return 1;
}

/* Position and tangent (along the model edge's a->b) at arc length sl of
 * piece i, its parameter in *u (curves; in: the parameter at *sl0). */
static void piece_xt(const aq_bgeom *g, const aq_bspline *sp, int32_t i, int up, double sgn, double sl,
                     double u, double x[2], double t[2]) {
  aq_fs_piece_point(g, sp, i, u, sl, x, t);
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
  double d = aq_fs_grid_lfs(G, x, t, e, AQ_FS_THIN_SIN * r);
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
  double r0 = aq_fs_tip_length(G, P0), r1 = aq_fs_tip_length(G, P1);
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
 * non-adjacent edge, a well) lowers a sample of a frozen start (end) zone
 * below the tip's own spacing (a limit above it the tip meets), hmin[0]
 * (hmin[1]) the lowest such limit. */
static int walk_piece(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, const aq_bspline *sp,
                      int32_t k, int32_t i, double z0, double z1, int frz, fs_samples *S, int *mixed,
                      double hmin[2]) {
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
    if (sl == z0 && (frz & 1) && z0 > 0.0 && !push_sample(S, x, z0 * (1.0 - AQ_FS_TIP_GAP), AQ_FS_TIP_STRETCH * z0, AQ_FS_TIP_STRETCH * z0, 1))
      return 0;
    G->allow_thin = !tip;
    double lfs = aq_fs_grid_lfs(G, x, t, e, hl / AQ_FS_FACTOR);
    G->allow_thin = 0;
    lfs = aq_fs_grid_well_dist(G, x, -1, lfs);
    double hlim = fmax(fmin(hl, AQ_FS_FACTOR * lfs), AQ_FS_FLOOR * hl);
    /* only what the feature size lowered is graded: the model's own
     * spacing stays as given where no thin feature asks for less */
    int lowered = hlim < hl * (1.0 - AQ_FS_CHANGED);
    /* a limit no lower than the frozen tip's own spacing is met by it */
    double tip_h = AQ_FS_TIP_STRETCH * (sl < z0 ? z0 : L - z1);
    if (frozen && lowered && hlim < tip_h) {
      *mixed |= sl < z0 ? 1 : 2;
      hmin[sl < z0 ? 0 : 1] = fmin(hmin[sl < z0 ? 0 : 1], hlim);
    }
    if (frozen && (!lowered || hlim >= tip_h)) {
      if (!push_sample(S, x, sl, tip_h, tip_h, 1)) return 0;
    } else if (!push_sample(S, x, sl, lowered ? hlim : INFINITY, hl, 0)) {
      return 0;
    }
    if (sl == z1 && (frz & 2) && z1 < L && !push_sample(S, x, z1 + AQ_FS_TIP_GAP * (L - z1), AQ_FS_TIP_STRETCH * (L - z1), AQ_FS_TIP_STRETCH * (L - z1), 1))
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

/* Shorten the tip at model point P so that its spacing stays under the
 * limit h another feature sets in it (the tip is the corner's: every side
 * at P is sampled again, G->tip_changed). */
static void shorten_tip(fs_grid *G, int32_t P, double h) {
  double t = h / AQ_FS_TIP_STRETCH * (1.0 - AQ_FS_TIP_SHORTEN_MARGIN);
  if (t < G->ptip[P]) {
    G->ptip[P] = t;
    G->tip_changed = 1;
  }
}

/* Sample piece i.  A frozen tip zone that something else limits below the
 * tip's spacing is shortened until its spacing meets that limit, on every
 * side of its corner (before, only that side's zone was not frozen: in a
 * river junction's 2-degree corner the other side, whose neighbour an
 * edge at the tip point hides, kept a frozen 17 m tip edge beside edges
 * graded from 7 m, triangles of 1.5 degrees,
 * tests/data/models/river_width_junction_sliver.aqm); a zone that would
 * have to shrink below AQ_FS_TIP_SHORTEN_MAX of its length is not frozen
 * (a frozen tip beside a lowered sample would make boundary edges far
 * shorter than the spacing between them), and the piece walked again. */
static int sample_piece(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, const aq_bspline *sp,
                        int32_t k, int32_t i, fs_samples *S) {
  double z0, z1;
  int up = g->pt_u[i + 1] >= g->pt_u[i];
  int32_t first = S->ns, ends[2] = {g->pt_point[i], g->pt_point[i + 1]};
  int frz = 3;
  for (int pass = 0; pass < AQ_FS_TIP_PASSES; pass++) {
    int mixed = 0;
    double hmin[2] = {INFINITY, INFINITY};
    tip_zones(G, a, g, sp, k, i, up, a->seg_efwd[k] ? 1.0 : -1.0, &z0, &z1);
    S->ns = first;
    S->ps_start[i] = first;
    if (!walk_piece(G, a, g, sp, k, i, z0, z1, frz, S, &mixed, hmin)) return 0;
    if (!mixed) break;
    for (int e = 0; e < 2; e++) {
      if (!(mixed & (1 << e))) continue;
      double len = e ? g->pt_s[i + 1] - g->pt_s[i] - z1 : z0;
      if (pass + 1 < AQ_FS_TIP_PASSES && hmin[e] >= AQ_FS_TIP_SHORTEN_MAX * AQ_FS_TIP_STRETCH * len)
        shorten_tip(G, ends[e], hmin[e]);
      else
        frz &= ~(1 << e);
    }
  }
  return 1;
}

/* Append the n samples of P from j0 to S; 0 on OOM. */
static int copy_samples(fs_samples *S, const fs_samples *P, int32_t j0, int32_t n) {
  if (!reserve_samples(S, n)) return 0;
  memcpy(S->ss + S->ns, P->ss + j0, sizeof(double) * (size_t)n);
  memcpy(S->hs + S->ns, P->hs + j0, sizeof(double) * (size_t)n);
  memcpy(S->h0 + S->ns, P->h0 + j0, sizeof(double) * (size_t)n);
  memcpy(S->fz + S->ns, P->fz + j0, (size_t)n);
  memcpy(S->xs + 2 * (size_t)S->ns, P->xs + 2 * (size_t)j0, sizeof(double) * 2 * (size_t)n);
  S->ns += n;
  return 1;
}

/* Swap the sample arrays of S and P (the round before's). */
static void swap_samples(fs_samples *S, fs_samples *P) {
  fs_samples t = *P;
  P->ss = S->ss; P->hs = S->hs; P->h0 = S->h0; P->fz = S->fz; P->xs = S->xs; P->cap = S->cap;
  S->ss = t.ss; S->hs = t.hs; S->h0 = t.h0; S->fz = t.fz; S->xs = t.xs; S->cap = t.cap;
}

/* Piece i of segment s in this round: walked again if a tip at one of its
 * ends changed since it was walked (tip[2i..2i+1]: the tips then), else
 * its samples copied from the round before (at st[i], cnt[i] of P). */
static int sample_or_copy(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, int32_t s, int32_t k,
                          int round, fs_samples *S, const fs_samples *P, double *tip, int32_t *st,
                          int32_t *cnt) {
  int32_t i = g->pt_start[s] + (k - a->seg_start[s]), P0 = g->pt_point[i], P1 = g->pt_point[i + 1];
  int32_t first = S->ns;
  if (round > 0 && tip[2 * i] == G->ptip[P0] && tip[2 * i + 1] == G->ptip[P1]) {
    if (!copy_samples(S, P, st[i], cnt[i])) return 0;
    S->ps_start[i] = first;
  } else {
    if (G->thin) {
      tip[2 * i] = G->ptip[P0];
      tip[2 * i + 1] = G->ptip[P1];
    }
    const aq_bspline *sp = a->seg_curve[s] >= 0 ? g->spline[a->seg_curve[s]] : NULL;
    if (!sample_piece(G, a, g, sp, k, i, S)) return 0;
  }
  st[i] = first;
  cnt[i] = S->ns - first;
  return 1;
}

/* Every piece, then again while a tip got shorter (its corner's other
 * sides may have been sampled with the longer one; tips only shorten).
 * A piece's samples depend on the tips at its two ends only (tip_zones,
 * and thin_side in the grid's queries), so a later round walks only the
 * pieces at points whose tips changed since they were walked, and copies
 * the others' samples (the same ones, in the same order: the same bits).
 * A piece copied has made no tip shorter when it was walked, or its tip
 * would differ now, so the rounds end as when every piece is walked. */
static int sample_all(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g, fs_samples *S) {
  int32_t npt = g->pt_start[g->nsegs];
  fs_samples P;
  memset(&P, 0, sizeof P);
  double *tip = malloc(sizeof(double) * 2 * ((size_t)npt + 1));
  int32_t *st = malloc(sizeof(int32_t) * ((size_t)npt + 1)), *cnt = malloc(sizeof(int32_t) * ((size_t)npt + 1));
  int ok = tip && st && cnt;
  for (int round = 0; ok && round < AQ_FS_TIP_ROUNDS; round++) {
    G->tip_changed = 0;
    if (round > 0) swap_samples(S, &P);
    S->ns = 0;
    for (int32_t s = 0; ok && s < a->nsegs; s++)
      for (int32_t k = a->seg_start[s]; ok && k < a->seg_start[s + 1]; k++)
        ok = sample_or_copy(G, a, g, s, k, round, S, &P, tip, st, cnt);
    if (!G->tip_changed) break;
  }
  free(P.ss); free(P.hs); free(P.h0); free(P.fz); free(P.xs);
  free(tip); free(st); free(cnt);
  return ok;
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
        /* a frozen tip: its point is graded from the spacing beyond it too
         * (the other edges at the point then meet the interior's grading
         * from there, not the tip's long edge) */
        int32_t j = ends[k], step = k ? -1 : 1;
        while (S->fz[j] && j + step >= j0 && j + step < jend) j += step;
        if (j != ends[k] && !S->fz[j]) {
          double l = fabs(S->ss[j] - S->ss[ends[k]]);
          link(S, pass, j, pts[k], l);
          link(S, pass, pts[k], j, l);
        }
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

/* Thin tips: the graded spacing spread in the plane as well, the tri
 * stage's rule for the interior (aq_feature_spread.c); samples, then the
 * model points, as in the graph. */
static int spread_thin(const aq_model *m, fs_samples *S) {
  int32_t n = S->ns + m->npoints;
  double *xy = malloc(sizeof(double) * 2 * ((size_t)n + 1)), *h0 = malloc(sizeof(double) * ((size_t)n + 1));
  int ok = xy && h0;
  if (ok) {
    memcpy(xy, S->xs, sizeof(double) * 2 * (size_t)S->ns);
    memcpy(xy + 2 * (size_t)S->ns, m->point_xy, sizeof(double) * 2 * (size_t)m->npoints);
    memcpy(h0, S->h0, sizeof(double) * (size_t)S->ns);
    memcpy(h0 + S->ns, m->point_spacing, sizeof(double) * (size_t)m->npoints);
    ok = aq_fs_spread(n, xy, S->hs, h0, S->fz, AQ_FS_GRADE);
  }
  free(xy);
  free(h0);
  return ok;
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

/* The shortest model edge at each of the npoints points, which caps the
 * tip's length there: a thin corner's tip is then as long on both sides
 * (capped by each side's own length, the spike of a river junction in
 * tests/data/models/basin_junction_spike.aqm had its first nodes 6.4 and
 * 9.8 from the tip, and slivers between them). */
static double *point_edge_min(const aq_ganalysis *a, const double *elen, int32_t npoints) {
  double *l = malloc(sizeof(double) * ((size_t)npoints + 1));
  if (!l) return NULL;
  for (int32_t p = 0; p < npoints; p++) l[p] = INFINITY;
  for (int32_t e = 0; e < a->nedges; e++) {
    l[a->ea[e]] = fmin(l[a->ea[e]], elen[e]);
    l[a->eb[e]] = fmin(l[a->eb[e]], elen[e]);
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
  if (thin_tips && (!(G.elen = edge_lengths(a, g)) || !(G.ptip = point_edge_min(a, G.elen, m->npoints)))) {
    free(G.elen);
    return AQ_ERR_NOMEM;
  }
  for (int32_t p = 0; thin_tips && p < m->npoints; p++)
    G.ptip[p] = fmin(AQ_FS_TIP * G.ph[p], AQ_FS_TIP_MAX * G.ptip[p]);
  fs_samples S;
  memset(&S, 0, sizeof S);
  int32_t npt = g->pt_start[g->nsegs]; /* entries of the pt_* arrays */
  int8_t *outer = malloc((size_t)a->nedges + 1);
  S.ps_start = malloc(sizeof(int32_t) * ((size_t)npt + 1));
  if (!outer || !S.ps_start) goto done;
  for (int32_t e = 0; e < a->nedges; e++) outer[e] = a->eloop_r[e] < 0;
  G.outer = outer;
  if (!aq_fs_grid_build(&G, a, g) || !aq_fs_wells_build(&G, m) || !sample_all(&G, a, g, &S) || !build_graph(m, a, g, &S) ||
      !grade(S.ns + m->npoints, S.hs, S.nb_start, S.nb, S.nbl, S.fz, AQ_FS_GRADE) ||
      (thin_tips && !spread_thin(m, &S)) || !keep_limited(m, a, g, &S))
    goto done;
  /* wells: limited by their distance to the boundary */
  for (int32_t w = 0; w < m->nwells && well_spacing; w++) {
    const double *x = m->point_xy + 2 * m->well_pt[w], t[2] = {1.0, 0.0};
    double h = well_spacing[w];
    double d = aq_fs_grid_lfs(&G, x, t, -1, h / AQ_FS_FACTOR);
    d = aq_fs_grid_well_dist(&G, x, m->well_pt[w], d);
    well_spacing[w] = fmax(fmin(h, AQ_FS_FACTOR * d), AQ_FS_FLOOR * h);
  }
  st = AQ_OK;
done:
  free(G.sub); free(G.cstart); free(G.cl); free(G.mark); free(G.wstart); free(G.wl);
  free(outer); free(S.ps_start); free(S.ss); free(S.hs); free(S.h0); free(S.fz); free(S.xs); free(G.elen); free(G.ptip);
  free(S.nb_start); free(S.nb); free(S.nbl);
  return st;
}
