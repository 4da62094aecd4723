/* aq_quad_smooth_corner_internal.h -- the smoothing's context and its
 * corner tests, for aq_quad_smooth.c only (its one includer): the worst
 * corner that moves with a node, the pattern search's kept edges
 * (sm_fixed), and the tests that tell a corner's side of a threshold
 * without a root or division.  They are the smoothing's inner loop, so
 * they are static here, to be inlined into it: each keeps the storage
 * class it had in aq_quad_smooth.c ("inline" added to the plain static
 * ones changed gcc's inlining and the instruction count; as they are,
 * aq_quad_smooth.c.o's machine code is the same instruction for
 * instruction). */
#ifndef AQ_QUAD_SMOOTH_CORNER_INTERNAL_H
#define AQ_QUAD_SMOOTH_CORNER_INTERNAL_H

#include <math.h>

#include "aq_quad_ctx_internal.h"

/* Quads around a node whose fixed parts the pattern search keeps (a node
 * with more is evaluated the plain way). */
#define SM_FIXED_MAXQ 16

/* What the pattern search on one node v does not move, per quad of v's
 * list (a, b, d: the corners after, opposite and before v): a and d,
 * the edges b - a and b - d and their squared lengths.  The moving
 * corners are then computed from these as corner_fast computes them, so
 * the values are the same bit for bit. */
typedef struct sm_fixed {
  int n; /* quads kept; 0: none (the plain evaluation) */
  double a[SM_FIXED_MAXQ][2], d[SM_FIXED_MAXQ][2];
  double ab[SM_FIXED_MAXQ][2], db[SM_FIXED_MAXQ][2];
  double lab[SM_FIXED_MAXQ], ldb[SM_FIXED_MAXQ];
} sm_fixed;

typedef struct sm_ctx {
  aq_mesh2d *m;
  const aq_boundary *bnd;
  const int32_t *start, *end, *list; /* node -> (element*4 + corner), shared */
  int32_t *bn;             /* [2 nnodes] boundary neighbours on the same segment (-1) */
  uint8_t *movable;        /* 0 fixed, 1 interior, 2 on a segment */
  uint8_t *tip;            /* [nnodes] or NULL (no ladder tip in one quad):
                              TIP_CORNER, TIP_SIDE (see thin_tips) */
  double dir[8][2];        /* the pattern search's directions, 45 degrees apart */
  sm_fixed fx;             /* the node the pattern search is on (per thread) */
  /* the domains side by side (file comment); owned by the first context,
   * shared by its per-thread copies */
  int32_t *cls;            /* [nnodes] the domain of all of v's quads, or
                              -1: the shared group (several domains);
                              NULL with one thread (nothing to group)  */
  int32_t nd;              /* domains                                    */
  int threads;             /* threads for the domains (>= 1; 1 with one
                              domain)                                   */
} sm_ctx;

/* c->tip bits: a ladder tip's model point, in one quad (its corner there
 * is not counted in its side nodes' moves: file comment); a side node of
 * such a quad sliding on a straight segment from the tip. */
#define TIP_CORNER 1
#define TIP_SIDE 2

static double quad_sj(const aq_mesh2d *m, int32_t e) {
  return aq_q_quad_sj(m->xy, m->conn + 4 * e);
}

/* The corner measure of this file ("corner_fast" below): at corner b of
 * a-b-c, with u = c - b and v = a - b, the normalised cross product
 * (u.x v.y - u.y v.x) / sqrt(|u|^2 |v|^2), one square root, -1 for a
 * zero edge.  The functions below compute it from shared edges, with
 * these operations in this order, so the values are the same bit for bit. */

/* Worst of the three corners of a quad that move with its corner node
 * (with tip_side, side_corners_sa below):
 * corner entry li (4 * element + corner) of the node's list.  The four
 * edges are computed once (corner_fast's operations, so the values are
 * its values bit for bit: v - a = -(a - v) exactly). */
static inline double corners_sa(const sm_ctx *c, int32_t li, double *sa_out, int tip_side) {
  const double *x = c->m->xy;
  const int32_t *e = c->m->conn + 4 * (li >> 2);
  int i = li & 3;
  const double *p = x + 2 * e[i], *pa = x + 2 * e[(i + 1) & 3];
  const double *pb = x + 2 * e[(i + 2) & 3], *pd = x + 2 * e[(i + 3) & 3];
  double ax = pa[0] - p[0], ay = pa[1] - p[1], dx = pd[0] - p[0], dy = pd[1] - p[1];
  double abx = pb[0] - pa[0], aby = pb[1] - pa[1], dbx = pb[0] - pd[0], dby = pb[1] - pd[1];
  double sa = ax * ax + ay * ay, sd = dx * dx + dy * dy;
  double l0 = sa * sd, l1 = (abx * abx + aby * aby) * sa, l3 = sd * (dbx * dbx + dby * dby);
  double s = l0 > 0.0 ? (ax * dy - ay * dx) / sqrt(l0) : -1.0;
  double s1 = l1 > 0.0 ? (aby * ax - abx * ay) / sqrt(l1) : -1.0;
  double s3 = l3 > 0.0 ? (dy * dbx - dx * dby) / sqrt(l3) : -1.0;
  *sa_out = sa;
  if (tip_side && (c->tip[e[(i + 1) & 3]] & TIP_CORNER)) s1 = 1.0;
  if (tip_side && (c->tip[e[(i + 3) & 3]] & TIP_CORNER)) s3 = 1.0;
  if (s1 < s) s = s1;
  return s3 < s ? s3 : s;
}

static inline double moving_corners_sa(const sm_ctx *c, int32_t li, double *sa_out) {
  return corners_sa(c, li, sa_out, 0);
}

/* moving_corners_sa of a TIP_SIDE node: a corner beside it at a
 * TIP_CORNER node counts as 1 (its value does not change as the node
 * slides). */
static double side_corners_sa(const sm_ctx *c, int32_t li, double *sa_out) {
  return corners_sa(c, li, sa_out, 1);
}

/* The corners that move with node v in its list entry li (moving_corners_sa,
 * or side_corners_sa for a TIP_SIDE node). */
static inline double corners_of(const sm_ctx *c, int32_t v, int32_t li, double *sa) {
  return c->tip && (c->tip[v] & TIP_SIDE) ? side_corners_sa(c, li, sa) : moving_corners_sa(c, li, sa);
}

/* Worst scaled Jacobian over the corners that move with v: in each quad
 * around v, the corner at v and the two beside it (the opposite corner
 * does not depend on v, so a move is judged the same way). */
static double local_min(const sm_ctx *c, int32_t v) {
  double q = 1.0, sa;
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    double s = corners_of(c, v, c->list[k], &sa);
    if (s < q) q = s;
  }
  return q;
}

/* local_min, and *lmin = shortest_edge(c, v) from the same pass (the
 * squared length of the edge to the next corner is the one
 * moving_corners_sa takes, bit for bit). */
static double local_min_edge(const sm_ctx *c, int32_t v, double *lmin) {
  double q = 1.0, best = INFINITY;
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    double sa, s = corners_of(c, v, c->list[k], &sa);
    if (s < q) q = s;
    if (sa < best) best = sa;
  }
  *lmin = sqrt(best);
  return q;
}

/* c->fx for node v (its quads' other corners stay where they are while
 * the pattern search moves v). */
static void fixed_init(sm_ctx *c, int32_t v) {
  const double *x = c->m->xy;
  int32_t k0 = c->start[v], nk = c->end[v] - k0;
  sm_fixed *f = &c->fx;
  f->n = 0;
  if (nk > SM_FIXED_MAXQ || (c->tip && (c->tip[v] & TIP_SIDE))) return; /* (plain: corners_of) */
  for (int32_t r = 0; r < nk; r++) {
    int32_t li = c->list[k0 + r];
    const int32_t *e = c->m->conn + 4 * (li >> 2);
    int i = li & 3;
    const double *pa = x + 2 * e[(i + 1) & 3], *pb = x + 2 * e[(i + 2) & 3], *pd = x + 2 * e[(i + 3) & 3];
    for (int l = 0; l < 2; l++) {
      f->a[r][l] = pa[l];
      f->d[r][l] = pd[l];
      f->ab[r][l] = pb[l] - pa[l];
      f->db[r][l] = pb[l] - pd[l];
    }
    f->lab[r] = f->ab[r][0] * f->ab[r][0] + f->ab[r][1] * f->ab[r][1];
    f->ldb[r] = f->db[r][0] * f->db[r][0] + f->db[r][1] * f->db[r][1];
  }
  f->n = nk;
}

/* A corner's side of a threshold t > 0 without its square root and
 * division: corner_fast's value is s = cr / sqrt(l) from the computed
 * cross product cr and product of squared lengths l.  If cr * cr >=
 * t^2 (1 + SM_SURE) l, the computed s is above t; if cr <= 0 or cr * cr
 * <= t^2 (1 - SM_SURE) l, it is at or below t: the rounding of the two
 * products, of t^2 (1 +- SM_SURE), of the root and of the quotient moves
 * the ratio by under 1e-15 relative, far below SM_SURE, so these say
 * what the exact evaluation would for certain (in between, the caller
 * evaluates it).  l is kept between SM_L_MIN and SM_L_MAX (edges of
 * 1e-50 to 1e50) so that no product under- or overflows, and t above
 * SM_T_MIN so that t^2 l stays a normal number. */
#define SM_SURE 1e-9
#define SM_L_MIN 1e-200
#define SM_L_MAX 1e200
#define SM_T_MIN 1e-20

/* t^2 (1 + SM_SURE) for sure_above (t > 0) */
static inline double k_above(double t) { return t * t * (1.0 + SM_SURE); }

/* t^2 (1 - SM_SURE) for sure_at_or_below, 0 if t is too small for it */
static inline double k_below(double t) { return t > SM_T_MIN ? t * t * (1.0 - SM_SURE) : 0.0; }

/* 1 if cr / sqrt(l), as corner_fast computes it, is above t for certain
 * (k = k_above(t)).  (Bitwise &, |: no branch per test.) */
static inline int sure_above(double cr, double l, double k) {
  return (cr > 0.0) & (l > SM_L_MIN) & (l < SM_L_MAX) & (cr * cr >= k * l);
}

/* 1 if it is at or below t for certain (k = k_below(t) > 0, so t > 0:
 * cr <= 0 gives a value of at most 0, or corner_fast's -1 if l is 0). */
static inline int sure_at_or_below(double cr, double l, double k) {
  return (cr <= 0.0) | ((l > SM_L_MIN) & (l < SM_L_MAX) & (cr * cr <= k * l));
}

/* moving_corners_sa of quad r of c->fx with v at p: corner_fast's three
 * values, from the kept edges (v - a = -(a - v) exactly, so the cross
 * products and squared lengths are corner_fast's); it may stop at the
 * first corner at or below thr (then returned). */
static inline double fixed_corners(const sm_fixed *f, int r, const double *p, double thr) {
  double ax = f->a[r][0] - p[0], ay = f->a[r][1] - p[1];
  double dx = f->d[r][0] - p[0], dy = f->d[r][1] - p[1];
  double sa = ax * ax + ay * ay, sd = dx * dx + dy * dy;
  double l0 = sa * sd;
  double s = l0 > 0.0 ? (ax * dy - ay * dx) / sqrt(l0) : -1.0;
  if (s <= thr) return s;
  double l1 = f->lab[r] * sa;
  double s1 = l1 > 0.0 ? (f->ab[r][1] * ax - f->ab[r][0] * ay) / sqrt(l1) : -1.0;
  if (s1 <= thr) return s1;
  double l3 = sd * f->ldb[r];
  double s3 = l3 > 0.0 ? (dy * f->db[r][0] - dx * f->db[r][1]) / sqrt(l3) : -1.0;
  if (s1 < s) s = s1;
  return s3 < s ? s3 : s;
}

/* 1 if a corner fixed_corners computes in one of c->fx's quads with v
 * at p is at or below thr for certain (kb = k_below(thr) > 0), without a
 * root or division; *first: the quad of that corner (where the next
 * search starts).  Most steps of the pattern search are refused, most
 * of them at a corner this tells (on the 50,000-quad basin about 93% of
 * 3.0 M steps, found on average about 3.5 quads into the node's list,
 * after the exact values of the quads before). */
static int fixed_sure_below(const sm_fixed *f, const double *p, double kb, int32_t *first) {
  int32_t nk = f->n, r = *first;
  for (int32_t n = 0; n < nk; n++, r = r + 1 == nk ? 0 : r + 1) {
    double ax = f->a[r][0] - p[0], ay = f->a[r][1] - p[1];
    double dx = f->d[r][0] - p[0], dy = f->d[r][1] - p[1];
    double sa = ax * ax + ay * ay, sd = dx * dx + dy * dy;
    if (sure_at_or_below(ax * dy - ay * dx, sa * sd, kb) ||
        sure_at_or_below(f->ab[r][1] * ax - f->ab[r][0] * ay, f->lab[r] * sa, kb) ||
        sure_at_or_below(dy * f->db[r][0] - dx * f->db[r][1], sd * f->ldb[r], kb)) {
      *first = r;
      return 1;
    }
  }
  return 0;
}

/* local_min_above from c->fx's quads f with v at p, exact values only
 * (fixed_corners). */
static inline double fixed_min_above(const sm_fixed *f, const double *p, double thr, int32_t *first) {
  int32_t nk = f->n, worst = *first, r = *first;
  double q = 1.0;
  for (int32_t n = 0; n < nk; n++, r = r + 1 == nk ? 0 : r + 1) {
    double s = fixed_corners(f, (int)r, p, thr);
    if (s < q) {
      q = s;
      worst = r;
      if (q <= thr) break;
    }
  }
  *first = worst;
  return q;
}

/* local_min, but it may stop as soon as it finds a corner at or below
 * thr (the value returned is then one at or below thr, not the
 * minimum), from c->fx with v at p when c->fx holds v's quads (else
 * with v where it is).  The search starts at
 * the quad *first of v's list and leaves there the one it stopped at or,
 * if it did not stop, the worst one: likely the one to fail the next
 * step (the order changes only the cost, not the result). */
static double local_min_above(const sm_ctx *c, int32_t v, const double *p, double thr,
                              int32_t *first) {
  int32_t k0 = c->start[v], nk = c->end[v] - k0, worst = *first, r = *first;
  double q = 1.0, sa, kb = k_below(thr);
  /* a refusal told without exact values first (then the exact values,
   * each corner tested once) */
  if (c->fx.n && kb > 0.0 && fixed_sure_below(&c->fx, p, kb, first)) return -1.0;
  for (int32_t n = 0; n < nk; n++, r = r + 1 == nk ? 0 : r + 1) {
    double s = c->fx.n ? fixed_corners(&c->fx, (int)r, p, thr) : corners_of(c, v, c->list[k0 + r], &sa);
    if (s < q) {
      q = s;
      worst = r;
      if (q <= thr) {
        *first = worst;
        return q;
      }
    }
  }
  *first = worst;
  return q;
}

/* 1 if every corner local_min counts at v is above floor_q for certain
 * (ka = k_above(floor_q), sure_above), and then *lmin =
 * shortest_edge(c, v) (from the same squared lengths corners_sa takes,
 * bit for bit); 0 if that is not certain (*lmin not set).  The common
 * case of a smoothing move, without corners_sa's roots and divisions. */
static int clears_floor(const sm_ctx *c, int32_t v, double ka, double *lmin) {
  const double *x = c->m->xy;
  int tip_side = c->tip && (c->tip[v] & TIP_SIDE);
  double best = INFINITY;
  for (int32_t k = c->start[v]; k < c->end[v]; k++) {
    int32_t li = c->list[k];
    const int32_t *e = c->m->conn + 4 * (li >> 2);
    int i = li & 3;
    const double *p = x + 2 * e[i], *pa = x + 2 * e[(i + 1) & 3];
    const double *pb = x + 2 * e[(i + 2) & 3], *pd = x + 2 * e[(i + 3) & 3];
    double ax = pa[0] - p[0], ay = pa[1] - p[1], dx = pd[0] - p[0], dy = pd[1] - p[1];
    double abx = pb[0] - pa[0], aby = pb[1] - pa[1], dbx = pb[0] - pd[0], dby = pb[1] - pd[1];
    double sa = ax * ax + ay * ay, sd = dx * dx + dy * dy;
    if (!sure_above(ax * dy - ay * dx, sa * sd, ka)) return 0;
    if (!(tip_side && (c->tip[e[(i + 1) & 3]] & TIP_CORNER)) &&
        !sure_above(aby * ax - abx * ay, (abx * abx + aby * aby) * sa, ka))
      return 0;
    if (!(tip_side && (c->tip[e[(i + 3) & 3]] & TIP_CORNER)) &&
        !sure_above(dy * dbx - dx * dby, sd * (dbx * dbx + dby * dby), ka))
      return 0;
    if (sa < best) best = sa;
  }
  *lmin = sqrt(best);
  return 1;
}

/* 1 if every corner of quad q is above t for certain (k = k_above(t)):
 * aq_q_corner_sj's value cr / (sqrt(su) sqrt(sv)) has two more
 * roundings than corner_fast's, still far below SM_SURE.  Most quads
 * are not poor: the search for poor quads skips them without their four
 * roots and divisions. */
static int quad_clears(const double *xy, const int32_t *q, double k) {
  for (int i = 0; i < 4; i++) {
    const double *a = xy + 2 * q[(i + 3) & 3], *b = xy + 2 * q[i], *cc = xy + 2 * q[(i + 1) & 3];
    double ux = cc[0] - b[0], uy = cc[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
    if (!sure_above(ux * vy - uy * vx, (ux * ux + uy * uy) * (vx * vx + vy * vy), k)) return 0;
  }
  return 1;
}

/* 1 if quad e is not poor (sj at least AQ_SMOOTH_POOR). */
static int not_poor(const aq_mesh2d *m, int32_t e) {
  return quad_clears(m->xy, m->conn + 4 * e, k_above(AQ_SMOOTH_POOR)) || quad_sj(m, e) >= AQ_SMOOTH_POOR;
}

#endif /* AQ_QUAD_SMOOTH_CORNER_INTERNAL_H */
