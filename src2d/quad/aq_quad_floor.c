/* aq_quad_floor.c -- joint max-min smoothing around the quads under the
 * quality floor (the last step before the final check).
 *
 * The smoother moves one node at a time and keeps a move only if the
 * worst quad at that node does not get worse.  In a thin wedge (tests:
 * test_quad_floors, tips of 1 to 7 degrees) that stops where the worst
 * corner can only be opened by moving two nodes at once: the interior
 * node beside the tip quad and the boundary nodes on either side of it,
 * or the boundary nodes of the two long sides that must slide until
 * they face each other.  There a quad kept sj 0.04 to 0.26 and corners
 * of 168 to 178 degrees at boundary nodes, although positions with every
 * such quad over 0.30 exist for the same connectivity.
 *
 * So the nodes within AQ_QUAD_FLOOR_RINGS rings of every poor quad (under
 * AQ_QUAD_FLOOR_SJ, or AQ_QUAD_FLOOR_LADDER_SJ in the early step after a
 * ladder's join) move together: a compass search on a soft minimum of the corner values
 * (sum of exp(-k s)), which unlike the hard minimum improves when the
 * second-worst corner does, so moving one node after another still
 * reaches positions that need several to move.  A corner that is the
 * model's own (a model point between two boundary edges of the quad: a
 * wedge's tip) is not counted, as no move changes it; an obtuse corner
 * at a boundary node is scaled so that AQ_QUAD_FLOOR_BND_DEG counts as
 * AQ_QUAD_FLOOR_SJ.  A quad is poor by that value or by its own corners
 * (under_floor): the scale counts a boundary corner of 162.5 to 165
 * degrees (sj 0.26 to 0.30) as meeting the floor, and such a quad was
 * left alone (tests/data/models/pinch_w03_feature_floor.aqm: a pinch's
 * ladder quad at sj 0.284, a 163.5-degree corner at the model point,
 * after the smoothing had slid the rung's interface node off the point's
 * foot to lift the other domain's quads and could not slide it back, the
 * rung then shorter than its edge floor).  The result is judged by the
 * hard minimum: if any
 * quad of the patch ends under min(its old value, AQ_QUAD_FLOOR_SJ), the
 * search runs again from the start with every move held to that (a move
 * that would make a quad not convex is never made).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_floor_internal.h"

typedef struct fl_ctx {
  aq_mesh2d *m;
  const aq_boundary *bnd;
  const aq_q_topo *t;
  int32_t *bn;      /* [2 nn] boundary neighbours (-1 none, -2 more than two) */
  uint8_t *onb;     /* [nn] node on a boundary or interface edge */
  uint8_t *mark;    /* [nn] bit 1: in the patch; bits 2 and 4: see sweep */
  double bnd_scale; /* sj of an obtuse boundary corner is multiplied by this */
  double poor;      /* a quad under this value is poor (the patch's seeds) */
  int guard;        /* moves may not add fragile corners (node_fragile) */
  const double *old; /* [nelems] quad values before the search (patch
                        only), NULL: moves are not held to them */
} fl_ctx;

static int is_bnd_edge(const fl_ctx *c, int32_t e, int j) {
  int32_t f = c->t->nbr[4 * e + j];
  return f < 0 || c->m->elem_domain[f] != c->m->elem_domain[e];
}

/* Value of corner j of quad e (2.0: the model's own corner, not counted;
 * an obtuse corner at a boundary node times scale). */
static double corner_scaled(const fl_ctx *c, int32_t e, int j, double scale) {
  const aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * e;
  int32_t v = q[j];
  if (m->node_kind[v] == AQ_NODE_FIXED && is_bnd_edge(c, e, j) && is_bnd_edge(c, e, (j + 3) & 3))
    return 2.0;
  const double *a = m->xy + 2 * q[(j + 3) & 3], *b = m->xy + 2 * v, *d = m->xy + 2 * q[(j + 1) & 3];
  double s = aq_q_corner_sj(a, b, d);
  if (c->onb[v] && s > 0.0 && (a[0] - b[0]) * (d[0] - b[0]) + (a[1] - b[1]) * (d[1] - b[1]) < 0.0)
    s *= scale;
  return s;
}

/* The search's value of corner j of quad e (corner_scaled by c->bnd_scale). */
static double corner_value(const fl_ctx *c, int32_t e, int j) {
  return corner_scaled(c, e, j, c->bnd_scale);
}

static double quad_value(const fl_ctx *c, int32_t e) {
  double r = 1.0;
  for (int j = 0; j < 4; j++) r = fmin(r, corner_value(c, e, j));
  return r;
}

/* 1 if quad e is under the floor itself, its obtuse boundary corners
 * unscaled (corner_scaled by 1): c->bnd_scale counts a boundary corner of
 * 162.5 to 165 degrees, sj 0.26 to 0.30, as meeting AQ_QUAD_FLOOR_SJ. */
static int under_floor(const fl_ctx *c, int32_t e) {
  for (int j = 0; j < 4; j++)
    if (corner_scaled(c, e, j, 1.0) < AQ_QUAD_FLOOR_SJ) return 1;
  return 0;
}

/* Soft-minimum terms of the quads at v. */
static double node_terms(const fl_ctx *c, int32_t v) {
  double sum = 0.0;
  for (int32_t k = c->t->start[v]; k < c->t->end[v]; k++) {
    int32_t e = c->t->list[k] >> 2;
    for (int j = 0; j < 4; j++) {
      double s = corner_value(c, e, j);
      if (s < 1.5) sum += exp(-AQ_QUAD_FLOOR_SOFTMIN * s);
    }
  }
  return sum;
}


/* Corners of the quads at v that the frame's snapping could turn
 * (aq_q_corner_fragile: what sends a mesh to the safety net). */
static int node_fragile(const fl_ctx *c, int32_t v) {
  const aq_mesh2d *m = c->m;
  int n = 0;
  for (int32_t k = c->t->start[v]; k < c->t->end[v]; k++) {
    const int32_t *q = m->conn + 4 * (c->t->list[k] >> 2);
    for (int j = 0; j < 4; j++) {
      const double *a = m->xy + 2 * q[(j + 3) & 3], *b = m->xy + 2 * q[j], *d = m->xy + 2 * q[(j + 1) & 3];
      double ux = d[0] - b[0], uy = d[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
      n += aq_q_corner_fragile(m, q, j, ux * vy - uy * vx, hypot(ux, uy), hypot(vx, vy));
    }
  }
  return n;
}

/* 1 if every quad at v is convex and (with c->old) none is under the
 * smaller of its value before the search and AQ_QUAD_FLOOR_SJ. */
static int node_ok(const fl_ctx *c, int32_t v) {
  for (int32_t k = c->t->start[v]; k < c->t->end[v]; k++) {
    int32_t e = c->t->list[k] >> 2;
    if (aq_q_quad_sj(c->m->xy, c->m->conn + 4 * e) <= AQ_QUAD_CONVEX_SJ ||
        (c->old && quad_value(c, e) < fmin(c->old[e], AQ_QUAD_FLOOR_SJ) - AQ_QUAD_FLOOR_SLACK))
      return 0;
  }
  return 1;
}

static double shortest_edge(const fl_ctx *c, int32_t v) {
  const aq_mesh2d *m = c->m;
  double best = INFINITY;
  for (int32_t k = c->t->start[v]; k < c->t->end[v]; k++) {
    int32_t e = c->t->list[k] >> 2, i = c->t->list[k] & 3;
    int32_t w = m->conn[4 * e + ((i + 1) & 3)];
    best = fmin(best, hypot(m->xy[2 * w] - m->xy[2 * v], m->xy[2 * w + 1] - m->xy[2 * v + 1]));
  }
  return best;
}

/* Boundary neighbours (edges in one element or between two domains). */
static aq_status fl_init(fl_ctx *c, aq_q_ctx *ctx) {
  aq_mesh2d *m = ctx->m;
  memset(c, 0, sizeof *c);
  c->m = m;
  c->bnd = ctx->bnd;
  if (!ctx->topo.valid && aq_q_topo_build(&ctx->topo, m) != AQ_OK) return AQ_ERR_NOMEM;
  c->t = &ctx->topo;
  c->bnd_scale = AQ_QUAD_FLOOR_SJ / sin(AQ_QUAD_DEG(AQ_QUAD_FLOOR_BND_DEG));
  int32_t nn = m->nnodes;
  c->bn = malloc(((size_t)2 * nn + 2) * sizeof *c->bn);
  c->onb = calloc((size_t)nn + 1, 1);
  c->mark = calloc((size_t)nn + 1, 1);
  if (!c->bn || !c->onb || !c->mark) return AQ_ERR_NOMEM;
  for (int32_t v = 0; v < 2 * nn; v++) c->bn[v] = -1;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++) {
      if (!is_bnd_edge(c, e, j)) continue;
      int32_t ends[2] = {m->conn[4 * e + j], m->conn[4 * e + ((j + 1) & 3)]};
      for (int s = 0; s < 2; s++) {
        int32_t v = ends[s], w = ends[1 - s];
        c->onb[v] = 1;
        if (c->bn[2 * v] == w || c->bn[2 * v + 1] == w) continue;
        if (c->bn[2 * v] == -1) c->bn[2 * v] = w;
        else if (c->bn[2 * v + 1] == -1) c->bn[2 * v + 1] = w;
        else c->bn[2 * v] = -2;
      }
    }
  return AQ_OK;
}

static void fl_free(fl_ctx *c) {
  free(c->bn);
  free(c->onb);
  free(c->mark);
}

/* 1 if v may move: interior, or on a segment between two boundary
 * neighbours. */
static int movable(const fl_ctx *c, int32_t v) {
  const aq_mesh2d *m = c->m;
  if (c->t->end[v] == c->t->start[v]) return 0;
  if (m->node_kind[v] == AQ_NODE_INTERIOR) return !c->onb[v];
  return (m->node_kind[v] == AQ_NODE_LINE || m->node_kind[v] == AQ_NODE_CURVE) && c->bnd &&
         m->node_seg[v] >= 0 && c->bn[2 * v] >= 0 && c->bn[2 * v + 1] >= 0;
}

/* Room of segment node v: the parameters of its boundary neighbours. */
static void u_room(const fl_ctx *c, int32_t v, double *lo, double *hi) {
  int32_t s = c->m->node_seg[v];
  double uv = c->m->node_u[v];
  double u0 = aq_q_node_u_on_seg(c->m, c->bnd, c->bn[2 * v], s, uv);
  double u1 = aq_q_node_u_on_seg(c->m, c->bnd, c->bn[2 * v + 1], s, uv);
  *lo = fmin(u0, u1);
  *hi = fmax(u0, u1);
}

/* The patch: nodes within AQ_QUAD_FLOOR_RINGS rings of the poor quads
 * (vars, *nvars); -1 if there are more poor quads than
 * AQ_QUAD_FLOOR_MAX_POOR. */
static int32_t collect(fl_ctx *c, int32_t *vars, int32_t *nvars) {
  const aq_mesh2d *m = c->m;
  int32_t npoor = 0, n = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (quad_value(c, e) >= c->poor && !under_floor(c, e)) continue;
    if (++npoor > AQ_QUAD_FLOOR_MAX_POOR) return -1;
    for (int j = 0; j < 4; j++)
      if (!c->mark[q[j]]) {
        c->mark[q[j]] = 1;
        vars[n++] = q[j];
      }
  }
  for (int r = 0, from = 0; r < AQ_QUAD_FLOOR_RINGS; r++) {
    int32_t to = n;
    for (int32_t i = from; i < to; i++)
      for (int32_t k = c->t->start[vars[i]]; k < c->t->end[vars[i]]; k++) {
        const int32_t *q = m->conn + 4 * (c->t->list[k] >> 2);
        for (int j = 0; j < 4; j++)
          if (!c->mark[q[j]]) {
            c->mark[q[j]] = 1;
            vars[n++] = q[j];
          }
      }
    from = to;
  }
  int32_t k = 0;
  for (int32_t i = 0; i < n; i++)
    if (movable(c, vars[i])) vars[k++] = vars[i];
  *nvars = k;
  return npoor;
}

/* Try v at xy (interior) or parameter u (segment node): kept if every
 * quad at v stays convex, its shortest edge above emin, the soft minimum
 * drops and (c->guard) no more corners there are fragile (node_fragile:
 * in test_quad_floors' graded 0.5-degree wedge in a square, the early
 * step moved a spine node to 1e-6 of a side node, 1/17 of the strip's
 * width, and the mesh went to the safety net).  1 if kept. */
static int try_move(fl_ctx *c, int32_t v, double x, double y, double u, double emin,
                    double before) {
  aq_mesh2d *m = c->m;
  double ox = m->xy[2 * v], oy = m->xy[2 * v + 1], ou = m->node_u ? m->node_u[v] : 0.0;
  int fragile = c->guard ? node_fragile(c, v) : 0;
  if (m->node_kind[v] != AQ_NODE_INTERIOR) {
    double p[2];
    aq_boundary_eval(c->bnd, m->node_seg[v], u, p);
    x = p[0];
    y = p[1];
    m->node_u[v] = u;
  }
  m->xy[2 * v] = x;
  m->xy[2 * v + 1] = y;
  if (node_ok(c, v) && shortest_edge(c, v) > emin && node_terms(c, v) < before &&
      (!c->guard || node_fragile(c, v) <= fragile))
    return 1;
  m->xy[2 * v] = ox;
  m->xy[2 * v + 1] = oy;
  if (m->node_kind[v] != AQ_NODE_INTERIOR) m->node_u[v] = ou;
  return 0;
}

/* 1 if v or a node of a quad at v moved in the sweep before (c->mark 2). */
static int near_moved(const fl_ctx *c, int32_t v) {
  for (int32_t k = c->t->start[v]; k < c->t->end[v]; k++) {
    const int32_t *q = c->m->conn + 4 * (c->t->list[k] >> 2);
    for (int j = 0; j < 4; j++)
      if (c->mark[q[j]] & 2) return 1;
  }
  return 0;
}

/* One sweep over the patch at the given step share (all: every node,
 * else those near a node that moved in the sweep before); 1 if a node
 * moved.  c->mark bit 2: moved in the sweep before, bit 4: in this. */
static int sweep(fl_ctx *c, const int32_t *vars, int32_t nv, const double *scale, const double *emin,
                 double step, int all) {
  static const double dir[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                   {0.7071, 0.7071}, {-0.7071, -0.7071}, {0.7071, -0.7071}, {-0.7071, 0.7071}};
  aq_mesh2d *m = c->m;
  int any = 0;
  for (int32_t i = 0; i < nv; i++) {
    int32_t v = vars[i];
    if (!all && !near_moved(c, v)) continue;
    double before = node_terms(c, v);
    int kept = 0;
    if (m->node_kind[v] == AQ_NODE_INTERIOR) {
      double h = step * scale[i];
      for (int d = 0; d < 8 && !kept; d++)
        kept = try_move(c, v, m->xy[2 * v] + h * dir[d][0], m->xy[2 * v + 1] + h * dir[d][1], 0.0,
                        emin[i], before);
    } else {
      double lo, hi;
      u_room(c, v, &lo, &hi);
      double h = step * AQ_QUAD_FLOOR_STEP * (hi - lo), u = m->node_u[v];
      double mg = AQ_QUAD_FLOOR_SEG_MARGIN * (hi - lo);
      for (int d = 0; d < 2 && !kept; d++) {
        double un = u + (d ? -h : h);
        if (un > lo + mg && un < hi - mg) kept = try_move(c, v, 0.0, 0.0, un, emin[i], before);
      }
    }
    if (kept) c->mark[v] |= 4;
    any |= kept;
  }
  for (int32_t i = 0; i < nv; i++) /* this sweep's moves become the sweep before's */
    c->mark[vars[i]] = (uint8_t)(1 | ((c->mark[vars[i]] & 4) ? 2 : 0));
  return any;
}

/* Values of the quads at the patch's nodes, before the search. */
static void patch_store(const fl_ctx *c, const int32_t *vars, int32_t nv, double *old) {
  for (int32_t i = 0; i < nv; i++)
    for (int32_t k = c->t->start[vars[i]]; k < c->t->end[vars[i]]; k++)
      old[c->t->list[k] >> 2] = quad_value(c, c->t->list[k] >> 2);
}

/* 1 if no quad at the patch's nodes ends under min(old, AQ_QUAD_FLOOR_SJ)
 * or not convex. */
static int patch_ok(const fl_ctx *c, const int32_t *vars, int32_t nv, const double *old) {
  for (int32_t i = 0; i < nv; i++)
    for (int32_t k = c->t->start[vars[i]]; k < c->t->end[vars[i]]; k++) {
      int32_t e = c->t->list[k] >> 2;
      if (quad_value(c, e) < fmin(old[e], AQ_QUAD_FLOOR_SJ) - AQ_QUAD_FLOOR_SLACK ||
          aq_q_quad_sj(c->m->xy, c->m->conn + 4 * e) <= AQ_QUAD_CONVEX_SJ)
        return 0;
    }
  return 1;
}

/* The compass search over the patch (see the file comment). */
static void search(fl_ctx *c, const int32_t *vars, int32_t nv, const double *scale, const double *emin) {
  double step = 1.0;
  int all = 1;
  for (int k = 0; k < AQ_QUAD_FLOOR_SWEEPS && step >= AQ_QUAD_FLOOR_MIN_STEP; k++) {
    all = !sweep(c, vars, nv, scale, emin, step, all);
    if (all) step *= 0.5; /* (then every node again) */
  }
}

static void restore(aq_mesh2d *m, const int32_t *vars, int32_t nv, const double *save) {
  for (int32_t i = 0; i < nv; i++) {
    m->xy[2 * vars[i]] = save[3 * i];
    m->xy[2 * vars[i] + 1] = save[3 * i + 1];
    if (m->node_kind[vars[i]] != AQ_NODE_INTERIOR) m->node_u[vars[i]] = save[3 * i + 2];
  }
}

/* The search, first free (moves held only to convexity: on the graded
 * wedge of tests/data/models it ends with 11 quads under the floor, held
 * per move 15), then, if that left a quad worse under the floor, again
 * from the start with every move held to the quads' old values; what
 * that leaves always passes. */
static void run(fl_ctx *c, const int32_t *vars, int32_t nv, const double *scale, const double *emin,
                const double *save, const double *old) {
  c->old = NULL;
  search(c, vars, nv, scale, emin);
  if (patch_ok(c, vars, nv, old)) return;
  restore(c->m, vars, nv, save);
  c->old = old;
  search(c, vars, nv, scale, emin);
  if (!patch_ok(c, vars, nv, old)) restore(c->m, vars, nv, save); /* (rounding) */
}

aq_status aq_quad_floor(aq_q_ctx *ctx, int early, int32_t *moved) {
  *moved = 0;
  aq_mesh2d *m = ctx->m;
  for (int32_t e = 0; e < m->nelems; e++) /* (all quads, none dead: else nothing to do here) */
    if (m->conn[4 * e] < 0 || m->conn[4 * e + 3] < 0) return AQ_OK;
  fl_ctx c;
  aq_status s = fl_init(&c, ctx);
  c.poor = early ? AQ_QUAD_FLOOR_LADDER_SJ : AQ_QUAD_FLOOR_SJ;
  c.guard = early;
  int32_t nn = m->nnodes, nv = 0;
  int32_t *vars = s == AQ_OK ? malloc(((size_t)nn + 1) * sizeof *vars) : NULL;
  if (s == AQ_OK && !vars) s = AQ_ERR_NOMEM;
  int32_t npoor = s == AQ_OK ? collect(&c, vars, &nv) : 0;
  if (npoor < 0 && c.poor > AQ_QUAD_FLOOR_SJ) { /* too many: the floor's own quads only */
    memset(c.mark, 0, (size_t)nn + 1);
    c.poor = AQ_QUAD_FLOOR_SJ;
    npoor = collect(&c, vars, &nv);
  }
  double *scale = NULL, *emin = NULL, *save = NULL, *old = NULL;
  if (s == AQ_OK && npoor > 0 && nv > 0) {
    scale = malloc(((size_t)nv + 1) * sizeof *scale);
    emin = malloc(((size_t)nv + 1) * sizeof *emin);
    save = malloc(((size_t)3 * nv + 1) * sizeof *save);
    old = malloc(((size_t)m->nelems + 1) * sizeof *old);
    if (!scale || !emin || !save || !old) s = AQ_ERR_NOMEM;
  }
  if (s == AQ_OK && npoor > 0 && nv > 0) {
    for (int32_t i = 0; i < nv; i++) {
      int32_t v = vars[i];
      double e = shortest_edge(&c, v);
      scale[i] = AQ_QUAD_FLOOR_STEP * e;
      emin[i] = AQ_QUAD_FLOOR_EDGE * e;
      save[3 * i] = m->xy[2 * v];
      save[3 * i + 1] = m->xy[2 * v + 1];
      save[3 * i + 2] = m->node_u ? m->node_u[v] : 0.0;
    }
    patch_store(&c, vars, nv, old);
    run(&c, vars, nv, scale, emin, save, old);
    for (int32_t i = 0; i < nv; i++)
      *moved += m->xy[2 * vars[i]] != save[3 * i] || m->xy[2 * vars[i] + 1] != save[3 * i + 1];
  }
  free(scale);
  free(emin);
  free(save);
  free(old);
  free(vars);
  fl_free(&c);
  return s;
}
