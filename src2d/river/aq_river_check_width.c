/* aq_river_check_width.c -- the river oracle on reaches with a width
 * (rc_check_width, see aq_river_check_internal.h): every bank corner
 * rebuilt from the source model alone, as the file comment of
 * aq_river_width.c defines it, and every overland entry of a 1D node
 * between the reach's ends checked to lie on a bank (at W/2 from the
 * centreline, between the bank's corners), in the model's domain on that
 * side, and to be the bank node nearest to the 1D node.
 */
#include <float.h>
#include <math.h>

#include "aq_river_check_internal.h"

#define FAIL(...) aq_diag_set(c->d, AQ_ERR_INTERNAL, md->path, md->river_line[r], __VA_ARGS__)

/* Half width of the reach with a width along source edge p-q, 0 if none. */
static double edge_half_width(const aq_model *md, int32_t p, int32_t q) {
  for (int32_t r = 0; r < md->nrivers; r++) {
    if (!(md->river_width[r] > 0)) continue;
    for (int32_t k = md->river_start[r]; k + 1 < md->river_start[r + 1]; k++)
      if ((md->river_pts[k] == p && md->river_pts[k + 1] == q) ||
          (md->river_pts[k] == q && md->river_pts[k + 1] == p))
        return 0.5 * md->river_width[r];
  }
  return 0;
}

/* Where line a + s u meets line b + t w: 1 and x, or 0 when parallel. */
static int meet(const double *a, const double *u, const double *b, const double *w, double *x) {
  double cr = u[0] * w[1] - u[1] * w[0];
  if (fabs(cr) < AQ_RIVER_STRAIGHT_SIN) return 0;
  double s = ((b[0] - a[0]) * w[1] - (b[1] - a[1]) * w[0]) / cr;
  x[0] = a[0] + s * u[0];
  x[1] = a[1] + s * u[1];
  return 1;
}

/* The other edge P-O at an inner centreline point that is no junction:
 * the next piece (end 1) or the one before (end 0), offset by the same h.
 * Out: *O, *ho, no (its normal towards side sd). */
static void next_piece(const aq_model *md, int32_t k0, int32_t v, int end, int sd, double h,
                       int32_t *O, double *ho, double *no) {
  const double *pp = md->point_xy + 2 * md->river_pts[k0 + v];
  *O = md->river_pts[k0 + (end ? v + 1 : v - 1)];
  *ho = h;
  const double *po = md->point_xy + 2 * *O;
  double lo = hypot(po[0] - pp[0], po[1] - pp[1]);
  double w[2] = {end ? (po[0] - pp[0]) / lo : (pp[0] - po[0]) / lo,
                 end ? (po[1] - pp[1]) / lo : (pp[1] - po[1]) / lo}; /* forward */
  no[0] = -sd * w[1];
  no[1] = sd * w[0];
}

/* The other edge P-O elsewhere: the loop edge at P other than P-Q of the
 * domain on side sd of piece e, offset by its own half width.  Out: *O,
 * *ho, no (its normal into that domain); 0 when there is no such domain
 * or edge. */
static int side_edge(const ctx *c, int32_t r, int32_t e, int sd, int32_t P, int32_t Q,
                     int32_t *O, double *ho, double *no) {
  const aq_model *md = c->s->md;
  int32_t k0 = md->river_start[r];
  const double *pp = md->point_xy + 2 * P;
  int32_t pa_i = md->river_pts[k0 + e], pb_i = md->river_pts[k0 + e + 1];
  int32_t D = sd > 0 ? rc_src_left(c->s, pa_i, pb_i) : rc_src_left(c->s, pb_i, pa_i);
  if (D < 0) return 0;
  int into = 0; /* 1: the loop runs O -> P, else P -> O */
  for (int32_t l = md->domain_loop_start[D]; l < md->domain_loop_start[D + 1] && *O < 0; l++) {
    int32_t s0 = md->loop_start[l], len = md->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < len && *O < 0; k++) {
      if (md->loop_pts[s0 + k] != P) continue;
      int32_t prev = md->loop_pts[s0 + (k + len - 1) % len], next = md->loop_pts[s0 + (k + 1) % len];
      if (next == Q) { *O = prev; into = 1; }
      else if (prev == Q) { *O = next; into = 0; }
    }
  }
  if (*O < 0) return 0;
  *ho = edge_half_width(md, P, *O);
  const double *po = md->point_xy + 2 * *O;
  double lo = hypot(po[0] - pp[0], po[1] - pp[1]);
  double w[2] = {(po[0] - pp[0]) / lo, (po[1] - pp[1]) / lo}; /* P -> O */
  double sg = into ? -1 : 1; /* D is left of P->O when the loop runs P->O */
  no[0] = -sg * w[1];
  no[1] = sg * w[0];
  return 1;
}

/* Where the bank line o1 + s u (half width h) meets the edge P-O offset by
 * ho along no, by the rules of bank_corner().  x holds the foot point o1
 * and keeps it where the rules say so. */
static void corner_at(const double *pp, const double *po, const double *o1, const double *u,
                      double h, double ho, const double *no, int end, double *x) {
  double o2[2] = {pp[0] + ho * no[0], pp[1] + ho * no[1]};
  double w2[2] = {po[0] - pp[0], po[1] - pp[1]};
  double lw = hypot(w2[0], w2[1]);
  w2[0] /= lw;
  w2[1] /= lw;
  double y[2];
  if (!meet(o1, u, o2, w2, y)) { /* straight through: the foot point, or the feet's midpoint */
    if (fabs(h - ho) <= AQ_RIVER_EQUAL_HALF_WIDTH * (h + ho)) {
      x[0] = 0.5 * (o1[0] + o2[0]);
      x[1] = 0.5 * (o1[1] + o2[1]);
    }
    return;
  }
  /* two widths meeting nearly straight (an obtuse sector) whose mitre
   * lies far out: the step at the feet (AQ_RIVER_MITRE_LIMIT) */
  double dt = (end ? -1 : 1) * (u[0] * w2[0] + u[1] * w2[1]);
  if (h > 0 && ho > 0 && dt < 0 && hypot(y[0] - pp[0], y[1] - pp[1]) > AQ_RIVER_MITRE_LIMIT * fmax(h, ho))
    return;
  x[0] = y[0];
  x[1] = y[1];
}

/* The bank corner of piece e of width reach r at its end `end` (0: point
 * e, 1: point e+1) on side sd (+1 left, -1 right of the reach), from the
 * source alone, as the file comment of aq_river_width.c defines it: where
 * the bank line (the piece offset by h) meets the next edge around the
 * point on that side offset by its own half width (0 for an interface or
 * outline edge, h' for an edge of a reach with width W' = 2h'); at an
 * inner centreline point that edge is the next piece (a mitre).  A turn
 * under AQ_RIVER_STRAIGHT_SIN has no mitre: the banks join at the two
 * offset foot points, which become one, their midpoint, when the half
 * widths are equal (AQ_RIVER_EQUAL_HALF_WIDTH); the piece's corner is then
 * that midpoint (up to h (1 - cos turn) / 2 off the bank line), else its
 * own foot point.  So is a mitre of two different widths at an obtuse
 * sector lying farther than AQ_RIVER_MITRE_LIMIT times the larger half
 * width from the point: the banks step at their feet.  Out: x; returns 0
 * when the side's domain has no such edge (x is then the foot point). */
static int bank_corner(const ctx *c, int32_t r, int32_t e, int end, int sd, double *x) {
  const aq_model *md = c->s->md;
  int32_t k0 = md->river_start[r], n = md->river_start[r + 1] - k0;
  double h = 0.5 * md->river_width[r];
  int32_t v = e + end, P = md->river_pts[k0 + v], Q = md->river_pts[k0 + e + 1 - end];
  const double *pp = md->point_xy + 2 * P, *pa = md->point_xy + 2 * md->river_pts[k0 + e];
  const double *pb = md->point_xy + 2 * md->river_pts[k0 + e + 1];
  double L = hypot(pb[0] - pa[0], pb[1] - pa[1]);
  double u[2] = {(pb[0] - pa[0]) / L, (pb[1] - pa[1]) / L};
  double o1[2] = {pp[0] - sd * h * u[1], pp[1] + sd * h * u[0]};
  x[0] = o1[0];
  x[1] = o1[1];
  int32_t O = -1;
  double ho = 0, no[2] = {0, 0};
  if (v > 0 && v < n - 1 && !rc_src_junction(c->s, P)) next_piece(md, k0, v, end, sd, h, &O, &ho, no);
  else if (!side_edge(c, r, e, sd, P, Q, &O, &ho, no)) return 0;
  corner_at(pp, md->point_xy + 2 * O, o1, u, h, ho, no, end, x);
  return 1;
}

/* One centreline piece's banks: corners a (at point e) and b, per side
 * (0 right, 1 left); ok[side] 0 when a corner could not be placed;
 * off[side] how far the farther corner is off the bank line (the piece
 * offset by h): a bank is straight from corner to corner, so none of its
 * nodes is farther off than that (a joint at a straight turn, else 0 up
 * to rounding). */
typedef struct piece_banks { double a[2][2], b[2][2], off[2]; int ok[2]; } piece_banks;

/* Distance of x from the line of piece e of reach r, and its side (+1
 * left, -1 right). */
static double piece_dist(const ctx *c, int32_t r, int32_t e, const double *x, int *side) {
  const aq_model *md = c->s->md;
  int32_t k0 = md->river_start[r];
  const double *a = md->point_xy + 2 * md->river_pts[k0 + e];
  const double *b = md->point_xy + 2 * md->river_pts[k0 + e + 1];
  double L = hypot(b[0] - a[0], b[1] - a[1]);
  double cr = ((b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0])) / L;
  *side = cr > 0 ? 1 : -1;
  return fabs(cr);
}

static void piece_banks_make(const ctx *c, int32_t r, int32_t e, piece_banks *pb) {
  double h = 0.5 * c->s->md->river_width[r];
  for (int s = 0; s < 2; s++) {
    int sd = s ? 1 : -1, side;
    pb->ok[s] = bank_corner(c, r, e, 0, sd, pb->a[s]) & bank_corner(c, r, e, 1, sd, pb->b[s]);
    pb->off[s] = fmax(fabs(piece_dist(c, r, e, pb->a[s], &side) - h),
                      fabs(piece_dist(c, r, e, pb->b[s], &side) - h));
  }
}

/* x on the bank of piece e: distance from the piece's line (*dist), side
 * (+1 left, -1 right) and fraction along the bank from corner a to b. */
static void on_bank(const ctx *c, int32_t r, int32_t e, const piece_banks *pb, const double *x,
                    double *dist, int *side, double *F) {
  *dist = piece_dist(c, r, e, x, side);
  int s = *side > 0;
  const double *A = pb->a[s], *B = pb->b[s];
  double bx = B[0] - A[0], by = B[1] - A[1], l2 = bx * bx + by * by;
  *F = pb->ok[s] && l2 > 0 ? ((x[0] - A[0]) * bx + (x[1] - A[1]) * by) / l2 : 0.5;
}

/* A width reach under check: its half width and bank tolerance, and for
 * the 1D node at hand the pieces it may lie on with their banks (kept
 * from node to node: consecutive nodes share their pieces). */
typedef struct wcheck {
  double W, h, tol0;  /* width, half width, tolerance off the bank line     */
  int32_t cand[2];    /* pieces: the one the node is on, or both at a point */
  double fr[2];       /* the node's fraction along each                     */
  int nc;             /* candidates                                        */
  piece_banks pbs[2]; /* the banks of piece pbe[q]                          */
  int32_t pbe[2];     /* -1: none yet                                       */
} wcheck;

/* Bank node v of domain dom (fraction F along the bank of candidate q on
 * side `side`) is the one nearest to 1D node i's place along the bank: no
 * neighbour on the same bank is nearer in fraction. */
static aq_status nearest_on_bank(ctx *c, int32_t r, int32_t i, const wcheck *w, int q, int32_t v,
                                 int32_t dom, int side, double F, double tol, double tolF) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  const aq_mesh2d *m = c->m;
  int32_t k0 = md->river_start[r], i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
  int32_t g = i0 + i, e = w->cand[q];
  int32_t p0 = md->river_pts[k0 + e], p1 = md->river_pts[k0 + e + 1];
  double dv = fabs(F - w->fr[q]);
  for (int32_t k = c->ne.start[v]; k < c->ne.start[v + 1]; k++) {
    int32_t el = c->ne.list[k];
    if (m->elem_domain[el] != dom) continue;
    for (int jj = 0; jj < 4; jj++) {
      int32_t u = m->conn[4 * el + jj];
      if (u < 0 || u == v) continue;
      double du, Fu;
      int su;
      on_bank(c, r, e, &w->pbs[q], m->xy + 2 * u, &du, &su, &Fu);
      if (su != side || fabs(du - w->h) > tol || Fu < -tolF || Fu > 1 + tolF) continue;
      if (fabs(Fu - w->fr[q]) < dv - AQ_RIVER_CHECK_BANK)
        return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g), at %.6f along edge %d-%d, maps "
                    "to bank node %d at %.6f along its bank, but bank node %d at %.6f is nearer",
                    md->river_name[r], (int)i, (int)nn, net->xy[2 * g], net->xy[2 * g + 1],
                    w->fr[q], (int)md->point_id[p0], (int)md->point_id[p1], (int)v, F, (int)u, Fu);
    }
  }
  return AQ_OK;
}

/* Entry (node v, domain dom) of 1D node i lies on a bank of one of its
 * candidate pieces, in the model's domain on that side, and is the bank
 * node nearest to the 1D node.  Out: *side_out, the bank (+1 left, -1
 * right). */
static aq_status bank_entry(ctx *c, int32_t r, int32_t i, const wcheck *w, int32_t v, int32_t dom,
                            int *side_out) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  int32_t k0 = md->river_start[r], i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
  int32_t g = i0 + i;
  const double *x = c->m->xy + 2 * v;
  int ok = 0, side = 0, why = 0; /* why: 1 off W/2, 2 beyond the corners */
  for (int q = 0; q < w->nc && !ok; q++) {
    int32_t e = w->cand[q];
    double dist, F;
    on_bank(c, r, e, &w->pbs[q], x, &dist, &side, &F);
    double tol = w->tol0 + w->pbs[q].off[side > 0];
    double err = fabs(dist - w->h);
    if (err > tol) { why = why ? why : 1; continue; }
    double lb = hypot(w->pbs[q].b[side > 0][0] - w->pbs[q].a[side > 0][0],
                      w->pbs[q].b[side > 0][1] - w->pbs[q].a[side > 0][1]);
    double tolF = lb > 0 ? tol / lb : 0;
    if (F < -tolF || F > 1 + tolF) { why = 2; continue; }
    int32_t p0 = md->river_pts[k0 + e], p1 = md->river_pts[k0 + e + 1];
    int32_t want = side > 0 ? rc_src_left(c->s, p0, p1) : rc_src_left(c->s, p1, p0);
    if (want >= 0 && dom != want)
      return FAIL("river '%s': 1D node %d of %d: the entry (node %d) on the %s bank of edge %d-%d "
                  "is in domain '%s', the model has '%s' there", md->river_name[r], (int)i,
                  (int)nn, (int)v, side > 0 ? "left" : "right", (int)md->point_id[p0],
                  (int)md->point_id[p1], md->domain_name[dom], md->domain_name[want]);
    aq_status st = nearest_on_bank(c, r, i, w, q, v, dom, side, F, tol, tolF);
    if (st) return st;
    ok = 1;
    c->out->max_bank = fmax(c->out->max_bank, err / w->W);
  }
  if (!ok)
    return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g): the entry (node %d at %.10g, %.10g) "
                "is not on a bank: %s", md->river_name[r], (int)i, (int)nn, net->xy[2 * g],
                net->xy[2 * g + 1], (int)v, x[0], x[1],
                why == 2 ? "beyond the bank's corners" : "not at W/2 from the centreline");
  c->out->nbank++;
  *side_out = side;
  return AQ_OK;
}

aq_status rc_check_width(ctx *c, int32_t r, const int32_t *edge, const int32_t *pt,
                         const double *par) {
  const aq_model *md = c->s->md;
  const aq_river_net *net = c->net;
  int32_t i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
  wcheck w;
  w.W = md->river_width[r];
  w.h = 0.5 * w.W;
  w.tol0 = AQ_RIVER_CHECK_BANK * w.W + 64.0 * DBL_EPSILON * c->s->rmax;
  w.pbe[0] = w.pbe[1] = -1;
  int32_t j = 0; /* model point index of the last point passed */
  for (int32_t i = 0; i < nn; i++) {
    int32_t g = i0 + i;
    aq_status st = rc_entries_basic(c, r, i, pt[i]);
    if (st) return st;
    if (pt[i] >= 0 && i > 0) j++;
    if (i == 0 || i == nn - 1 || (pt[i] >= 0 && rc_src_junction(c->s, pt[i]))) continue;
    if (pt[i] >= 0) { w.cand[0] = j - 1; w.fr[0] = 1; w.cand[1] = j; w.fr[1] = 0; w.nc = 2; }
    else { w.cand[0] = edge[i]; w.fr[0] = par[i]; w.nc = 1; }
    for (int q = 0; q < w.nc; q++)
      if (w.pbe[q] != w.cand[q]) { piece_banks_make(c, r, w.cand[q], &w.pbs[q]); w.pbe[q] = w.cand[q]; }
    int has[2] = {0, 0};
    for (int32_t t = net->ov_start[g]; t < net->ov_start[g + 1]; t++) {
      int side = 0;
      if ((st = bank_entry(c, r, i, &w, net->ov_node[t], net->ov_domain[t], &side))) return st;
      has[side > 0] = 1;
    }
    if (!has[0] || !has[1])
      return FAIL("river '%s': 1D node %d of %d (%.10g, %.10g) has no overland entry on its %s bank",
                  md->river_name[r], (int)i, (int)nn, net->xy[2 * g], net->xy[2 * g + 1],
                  has[1] ? "right" : "left");
  }
  return AQ_OK;
}

#undef FAIL
