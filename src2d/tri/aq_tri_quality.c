/* aq_tri_quality.c -- tri mode's last step: Delaunay refinement of the
 * triangles the front, the smoothing and the angle repair left with an
 * angle under AQ_TRI_QUALITY_DEG (issue 20 item 3).
 *
 * The frontal points follow the spacing field, which cannot follow a
 * boundary whose edges jump in length: beside a thin wedge's tip, the
 * neighbouring domain sees the tip edge (as long as the tip point's
 * spacing) next to edges 1 / sin(angle) times shorter (as wide as the
 * wedge), and the front left a fan of 10 to 16 degree triangles at the
 * node between them.  The tip edge cannot be split (the wedge's side of
 * it would need its other side split too, down to the tip), so Ruppert's
 * refinement (1995), which splits encroached boundary edges, is not at
 * hand; instead each bad triangle gets, in turn, candidates on the
 * bisectors of its edges (shortest first): the off-centre of Ungor 2004
 * (the apex of the isosceles triangle of angle AQ_TRI_QUALITY_APEX_DEG on
 * that edge, or the circumcentre when nearer), half of it, and the
 * circumcentre.  A candidate is inserted only if the triangles it makes
 * have a smallest angle above the cavity's it replaces (aq_cdt_insert_if),
 * so no insertion makes the mesh worse where it acts, and a point behind
 * a boundary edge, in another domain or nearer a boundary edge than
 * AQ_TRI_QUALITY_BND_DIST times its edge is refused.  Angles at model
 * points and wells do not count (they are the model's: a thin wedge's
 * tip); the driver (aq_tri.c) repairs the angles that do count between
 * AQ_TRI_QUALITY_ROUNDS rounds.  The insertions are capped
 * (AQ_TRI_QUALITY_MAX_PER_BAD per bad triangle at the start, plus a
 * constant), so a boundary that cannot be met ends the step. */
#include <math.h>
#include <stdlib.h>

#include "aq_predicates.h"
#include "aq_tri_internal.h"
#include "aq_tri_tuning.h"
#include "aq_types.h"

#define TRI_PI 3.14159265358979323846

typedef struct q_item {
  int32_t t;
  uint32_t stamp;
} q_item;

typedef struct q_queue {
  q_item *a;
  int64_t head, n, cap; /* FIFO: items a[head .. n) */
} q_queue;

static int q_push(q_queue *q, int32_t t, uint32_t stamp) {
  if (q->n == q->cap) {
    int64_t want = 2 * q->cap + 256;
    q_item *p = realloc(q->a, sizeof *p * (size_t)want);
    if (!p) return 0;
    q->a = p;
    q->cap = want;
  }
  q->a[q->n].t = t;
  q->a[q->n++].stamp = stamp;
  return 1;
}

/* 1 if point v is a model point or a well (never a line, curve or
 * interior node). */
static int fixed_point(const aq_cdt *c, const int8_t *kind, int32_t v) {
  if (v < c->nbnd) return !kind || kind[v] == AQ_NODE_FIXED;
  return v < c->nfixed;
}

/* Smallest angle (radians) of triangle (v0, v1, v2) at its vertices that
 * are no model point or well (their angle is the model's); pi when all
 * three are, 0 when the triangle is not positive. */
static double free_angle(const aq_cdt *c, const int8_t *kind, int32_t v0, int32_t v1, int32_t v2) {
  const int32_t v[3] = {v0, v1, v2};
  double best = TRI_PI;
  for (int i = 0; i < 3; i++) {
    const double *o = c->xy + 2 * v[i], *u = c->xy + 2 * v[(i + 1) % 3], *w = c->xy + 2 * v[(i + 2) % 3];
    double ux = u[0] - o[0], uy = u[1] - o[1], wx = w[0] - o[0], wy = w[1] - o[1];
    double cr = ux * wy - uy * wx;
    if (!(cr > 0.0)) return 0.0;
    if (!fixed_point(c, kind, v[i])) best = fmin(best, atan2(cr, ux * wx + uy * wy));
  }
  return best;
}

typedef struct q_ctx {
  const int8_t *kind;
  double lim; /* the bound, radians */
} q_ctx;

static int is_bad(const aq_cdt *c, const q_ctx *x, int32_t t) {
  if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) return 0;
  const int32_t *v = c->tv + 3 * t;
  return free_angle(c, x->kind, v[0], v[1], v[2]) < x->lim;
}

/* keep for aq_cdt_insert_if: the new triangles' smallest free angle must
 * beat the cavity's, so that no insertion makes the mesh worse there. */
static int improves(const aq_cdt *c, int32_t ip, void *user) {
  const q_ctx *x = user;
  double old = TRI_PI, now = TRI_PI;
  for (int32_t i = 0; i < c->ncav; i++) {
    const int32_t *v = c->tv + 3 * c->cav[i];
    old = fmin(old, free_angle(c, x->kind, v[0], v[1], v[2]));
  }
  for (int32_t k = 0; k < c->nce; k++)
    now = fmin(now, free_angle(c, x->kind, c->ce[k].a, c->ce[k].b, ip));
  return now > old + AQ_TRI_REPAIR_GAIN;
}

/* Candidate k of triangle t: the point on the bisector of its edge of
 * rank k / 2 by length (0: shortest) at the off-centre's distance from
 * the edge (the circumcentre's when nearer), halved for odd k; for
 * k == 6 the circumcentre.  *len: that edge's length. */
static void candidate(const aq_cdt *c, int32_t t, int k, double x[2], double *len) {
  const int32_t *v = c->tv + 3 * t;
  double l2[3];
  for (int i = 0; i < 3; i++) {
    const double *a = c->xy + 2 * v[i], *b = c->xy + 2 * v[(i + 1) % 3];
    l2[i] = (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]);
  }
  int order[3] = {0, 1, 2};
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++)
      if (l2[order[j]] < l2[order[i]]) {
        int tmp = order[i];
        order[i] = order[j];
        order[j] = tmp;
      }
  int e = order[k < 6 ? k / 2 : 0];
  const double *a = c->xy + 2 * v[e], *b = c->xy + 2 * v[(e + 1) % 3], *p = c->xy + 2 * v[(e + 2) % 3];
  double l = sqrt(l2[e]);
  /* the circumcentre's distance q from the edge's midpoint along the
   * inward normal (towards p, t being CCW) */
  double bx = b[0] - a[0], by = b[1] - a[1], cx = p[0] - a[0], cy = p[1] - a[1];
  double dd = 2.0 * (bx * cy - by * cx);
  double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  double ccx = a[0] + (cy * b2 - by * c2) / dd, ccy = a[1] + (bx * c2 - cx * b2) / dd;
  double nx = -by / l, ny = bx / l, mx = 0.5 * (a[0] + b[0]), my = 0.5 * (a[1] + b[1]);
  double q = (ccx - mx) * nx + (ccy - my) * ny;
  double d = 0.5 * l / tan(0.5 * AQ_TRI_QUALITY_APEX_DEG * TRI_PI / 180.0);
  if (q < d || k == 6) d = q;
  if (k < 6 && (k & 1)) d *= 0.5;
  x[0] = mx + d * nx;
  x[1] = my + d * ny;
  *len = l;
}

/* Insert point x into t's domain if it improves: 1 inserted, 0 refused,
 * -1 OOM. */
static int try_point(aq_cdt *c, q_ctx *qx, int32_t t, const double x[2], double min_dist) {
  int32_t tl = aq_cdt_locate(c, x, t, 1);
  if (tl < 0 || c->tdom[tl] != c->tdom[t]) return 0;
  const int32_t *v = c->tv + 3 * t;
  double h = (c->h[v[0]] + c->h[v[1]] + c->h[v[2]]) * (1.0 / 3.0);
  if (aq_cdt_reserve_points(c, c->np + 1) != AQ_OK) return -1;
  int32_t ip = aq_cdt_add_point(c, x[0], x[1], h);
  if (ip < 0) return -1;
  if (c->h0) c->h0[ip] = h;
  int r = aq_cdt_insert_if(c, ip, tl, min_dist, improves, qx);
  if (r < 0) return -1;
  if (r == AQ_INS_REJECT) c->np--;
  return r == AQ_INS_OK;
}

/* The candidates of bad triangle t in turn until one is inserted: 1, 0
 * (all refused) or -1 (OOM). */
static int split_bad(aq_cdt *c, q_ctx *qx, int32_t t) {
  for (int k = 0; k < 7; k++) {
    double x[2], len;
    candidate(c, t, k, x, &len);
    int r = try_point(c, qx, t, x, AQ_TRI_QUALITY_BND_DIST * len);
    if (r) return r;
  }
  return 0;
}

aq_status aq_tri_refine_quality(aq_cdt *c, const int8_t *kind) {
  q_ctx qx = {kind, AQ_TRI_QUALITY_DEG * TRI_PI / 180.0};
  q_queue q = {NULL, 0, 0, 0};
  for (int32_t t = 0; t < c->nt; t++)
    if (is_bad(c, &qx, t) && !q_push(&q, t, c->tstamp[t])) goto nomem;
  int64_t cap = AQ_TRI_QUALITY_MAX_PER_BAD * q.n + AQ_TRI_QUALITY_MAX_EXTRA, added = 0;
  while (q.head < q.n && added < cap) {
    q_item it = q.a[q.head++];
    if (c->tstamp[it.t] != it.stamp || !is_bad(c, &qx, it.t)) continue;
    int r = split_bad(c, &qx, it.t);
    if (r < 0) goto nomem;
    if (r == 0) continue;
    added++;
    for (int32_t k = 0; k < c->nnew; k++) {
      int32_t s = c->newt[k];
      if (is_bad(c, &qx, s) && !q_push(&q, s, c->tstamp[s])) goto nomem;
    }
  }
  free(q.a);
  return AQ_OK;
nomem:
  free(q.a);
  return AQ_ERR_NOMEM;
}
