/* aq_quad_cleanup.c -- topological clean-up of an all-quad mesh (the
 * paper's Fig. 4 "topological optimisation").
 *
 * Passes of three local moves, each applied only where the result is
 * valid (every new quad convex) and stays inside one domain; boundary and
 * interface edges are never touched:
 *   - doublet removal: an interior node in exactly two quads is removed
 *     and the two quads merged;
 *   - diagonal swap: the shared edge of two quads of one domain is
 *     replaced by another diagonal of their hexagon when that lowers the
 *     total deviation of node valences from their ideal (interior 4;
 *     boundary nodes round(angle / 90 degrees)), or repairs a quad that
 *     is not convex.  One quad too many at a boundary or interface node
 *     counts half: it only narrows angles there (60 rather than 90
 *     degrees on a straight boundary), and the irregular nodes that
 *     matter are the interior ones, so a swap may move an interior
 *     node's extra edge onto the boundary.  After a smoothing (new_sj
 *     below AQ_QUAD_AFTER_SMOOTH_SJ) a swap may also keep the cost if it walks an extra quad
 *     of an interior node towards the boundary (excess_pot), and a swap
 *     that leaves a poor quad where the nodes are now is judged with the
 *     hexagon's interior nodes moved to the mean of their neighbours, and
 *     made with those moves;
 *   - quad collapse: a quad whose two opposite corners are interior nodes
 *     of valence 3 is removed by merging those two nodes.
 * The first pass visits every quad, later ones only the quads around the
 * nodes of quads the pass before changed; dead quads and nodes stay in
 * place until the end.  The adjacency is patched after a pass that
 * changed something (and shared with the smoothing when nothing did).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_cleanup_internal.h"

/* State of one clean-up.  m, bnd and bix are the context's; the arrays
 * are owned (cl_free). */
typedef struct cl_ctx {
  aq_mesh2d *m;
  const aq_boundary *bnd;
  const aq_q_bnd_index *bix;
  int32_t *nbr;      /* [4 ne] */
  int32_t *val;      /* [nn] quads at the node */
  int8_t *ideal;     /* [nn] ideal valence */
  uint8_t *touched;  /* [ne] changed in this pass */
  uint8_t *dead;     /* [nn] node removed */
  int32_t ndead;     /* nodes removed so far */
  int32_t *dist;     /* [nn] edges to the nearest boundary or interface node */
  double new_sj;     /* a swap may not make a quad worse than this */
  int shed_loss;     /* valence cost a shedding collapse may add */
  int32_t ne;        /* element slots (fixed during the clean-up) */
  uint8_t *wl;       /* [ne] visited in this pass (see cl_first_worklist) */
  double *eq;        /* [ne] quality, kept up to date for changed quads */
  int32_t *old;      /* [4 ne] connectivity at the start of the pass */
} cl_ctx;

static double qsj(const aq_mesh2d *m, const int32_t *q) {
  return aq_q_quad_sj(m->xy, q);
}

/* Quality of quad e from the cache eq (NAN: not measured yet). */
static double eq_of(const aq_mesh2d *m, double *eq, int32_t e) {
  if (isnan(eq[e])) eq[e] = qsj(m, m->conn + 4 * e);
  return eq[e];
}

/* 1 if every corner of q has a scaled Jacobian above AQ_QUAD_REPAIR_SJ, told without
 * square roots (0 may also mean "not sure": measure it then). */
static int clearly_sound(const double *xy, const int32_t *q) {
  for (int i = 0; i < 4; i++) {
    const double *a = xy + 2 * q[(i + 3) & 3], *b = xy + 2 * q[i], *d = xy + 2 * q[(i + 1) & 3];
    double ux = d[0] - b[0], uy = d[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
    double cr = ux * vy - uy * vx;
    if (!(cr > 0.0 && cr * cr > AQ_QUAD_SOUND_SJ2 * (ux * ux + uy * uy) * (vx * vx + vy * vy))) return 0;
  }
  return 1;
}

/* 0 if a corner of q at a node that cannot move freely is nearly
 * straight or reflex (smoothing could not repair it). */
static int corners_ok(const aq_mesh2d *m, const int32_t *q) {
  return aq_q_quad_flat_corner(m, q) < 0;
}

/* Edge j of e may change (neighbour in the same domain, not a boundary edge). */
static int cl_open(const cl_ctx *c, int32_t e, int j) {
  int32_t f = c->nbr[4 * e + j];
  if (f < 0 || c->m->elem_domain[f] != c->m->elem_domain[e]) return 0;
  int32_t a = c->m->conn[4 * e + j], b = c->m->conn[4 * e + ((j + 1) & 3)];
  return aq_q_bnd_edge(c->bix, c->m->nbnodes, a, b) < 0;
}

static int dev(const cl_ctx *c, int32_t v, int dv) {
  return aq_q_valence_cost(c->m, v, c->val[v] + dv, c->ideal[v]);
}

/* How far node v's extra quads are from where they cost half: an
 * interior node of five or more quads counts its edge distance to the
 * nearest boundary or interface node once per extra quad (0 for other
 * nodes).  A swap that keeps the valence cost but lowers the sum of this
 * over its four nodes walks an extra quad towards the boundary, where a
 * swap that lowers the cost can take it.  Only nodes at most
 * AQ_QUAD_WALK_MAX edges away walk (aq_quad_tuning.h). */
static int32_t excess_pot(const cl_ctx *c, int32_t v, int dv) {
  int32_t x = c->val[v] + dv - 4;
  if (x <= 0 || c->m->node_kind[v] != AQ_NODE_INTERIOR || c->dist[v] > AQ_QUAD_WALK_MAX) return 0;
  return x * c->dist[v];
}

/* c->dist: a breadth-first search over the quad edges (topology t) from
 * every boundary and interface node.  Computed once per clean-up, so the
 * walks of excess_pot cannot cycle, and only in those after a smoothing
 * (new_sj below AQ_QUAD_AFTER_SMOOTH_SJ), the only ones that walk (NULL in the others). */
static aq_status boundary_distance(cl_ctx *c, const aq_q_topo *t) {
  const aq_mesh2d *m = c->m;
  int32_t nn = m->nnodes, *queue = aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1));
  c->dist = aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1));
  if (!queue || !c->dist) {
    free(queue);
    return AQ_ERR_NOMEM;
  }
  int32_t head = 0, tail = 0;
  for (int32_t v = 0; v < nn; v++) {
    c->dist[v] = m->node_kind[v] == AQ_NODE_INTERIOR ? INT32_MAX : 0;
    if (!c->dist[v]) queue[tail++] = v;
  }
  while (head < tail) {
    int32_t v = queue[head++];
    for (int32_t i = t->start[v]; i < t->end[v]; i++) {
      const int32_t *q = m->conn + 4 * (t->list[i] >> 2);
      int j = t->list[i] & 3;
      int32_t w[2] = {q[(j + 1) & 3], q[(j + 3) & 3]};
      for (int k = 0; k < 2; k++)
        if (c->dist[w[k]] == INT32_MAX) {
          c->dist[w[k]] = c->dist[v] + 1;
          queue[tail++] = w[k];
        }
    }
  }
  for (int32_t v = 0; v < nn; v++)
    if (c->dist[v] == INT32_MAX) c->dist[v] = 0; /* (a node in no quad) */
  free(queue);
  return AQ_OK;
}

/* 1 if p and r are joined by an edge, or if that cannot be told safely
 * (a quad around them changed in this pass).  st/li: node -> elements
 * at the start of the pass. */
static int connected(const cl_ctx *c, int32_t p, int32_t r, const int32_t *st, const int32_t *en,
                     const int32_t *li) {
  const aq_mesh2d *m = c->m;
  int32_t vs[2] = {p, r};
  for (int s = 0; s < 2; s++)
    for (int32_t i = st[vs[s]]; i < en[vs[s]]; i++)
      if (c->touched[li[i] >> 2]) return 1;
  for (int32_t i = st[p]; i < en[p]; i++) {
    const int32_t *q = m->conn + 4 * (li[i] >> 2);
    int j = li[i] & 3; /* q[j] == p */
    if (q[(j + 1) & 3] == r || q[(j + 3) & 3] == r) return 1;
  }
  return 0;
}

/* Quality after the swap of e and f into q0 and q1 (hexagon h) once the
 * interior nodes of the hexagon sit at the mean of their edge neighbours
 * (three Jacobi sweeps): the worst sj over q0, q1 and every other quad at
 * those nodes, -INFINITY if one of those quads changed in this pass or a
 * corner at a fixed node goes flat.  apply: the new positions are kept
 * and the quads around them marked touched.
 * (The swap sequences have a kernel of their own, relaxed() in
 * aq_quad_swapseq.c, on purpose: there the swaps are already written into
 * the connectivity and the quads at a node come from the pass's lists
 * plus the changed quads, capped at AQ_QUAD_SEQ_MAXQ; here the two new
 * quads are not written yet, so a node's neighbours are its list minus
 * e and f plus q0/q1, with no cap.  The sweeps (3 against 5) and the
 * verdicts (worst sj against worst and mean) differ too, and each set of
 * values was tuned on its own: one kernel would change meshes.) */
static double relaxed_q(cl_ctx *c, int32_t e, int32_t f, const int32_t *h, const int32_t *q0,
                        const int32_t *q1, const int32_t *st, const int32_t *en,
                        const int32_t *li, int apply) {
  aq_mesh2d *m = c->m;
  int32_t mv[6];
  int nm = 0;
  for (int a = 0; a < 6; a++)
    if (m->node_kind[h[a]] == AQ_NODE_INTERIOR) mv[nm++] = h[a];
  if (!nm) return -INFINITY;
  for (int a = 0; a < nm; a++)
    for (int32_t i = st[mv[a]]; i < en[mv[a]]; i++) {
      int32_t g = li[i] >> 2;
      if (g != e && g != f && c->touched[g]) return -INFINITY;
    }
  double old[12], np[12];
  for (int a = 0; a < nm; a++) {
    old[2 * a] = m->xy[2 * mv[a]];
    old[2 * a + 1] = m->xy[2 * mv[a] + 1];
  }
  const int32_t *nq[2] = {q0, q1};
  for (int it = 0; it < AQ_QUAD_RELAXED_SWEEPS; it++) {
    for (int a = 0; a < nm; a++) {
      double sx = 0.0, sy = 0.0;
      int cnt = 0;
      for (int32_t i = st[mv[a]]; i < en[mv[a]]; i++) {
        int32_t g = li[i] >> 2;
        if (g == e || g == f) continue;
        const int32_t *q = m->conn + 4 * g;
        int jj = li[i] & 3;
        int32_t nb[2] = {q[(jj + 1) & 3], q[(jj + 3) & 3]};
        for (int b = 0; b < 2; b++, cnt++) {
          sx += m->xy[2 * nb[b]];
          sy += m->xy[2 * nb[b] + 1];
        }
      }
      for (int t = 0; t < 2; t++)
        for (int k = 0; k < 4; k++)
          if (nq[t][k] == mv[a]) {
            int32_t nb[2] = {nq[t][(k + 1) & 3], nq[t][(k + 3) & 3]};
            for (int b = 0; b < 2; b++, cnt++) {
              sx += m->xy[2 * nb[b]];
              sy += m->xy[2 * nb[b] + 1];
            }
          }
      np[2 * a] = sx / cnt;
      np[2 * a + 1] = sy / cnt;
    }
    for (int a = 0; a < nm; a++) {
      m->xy[2 * mv[a]] = np[2 * a];
      m->xy[2 * mv[a] + 1] = np[2 * a + 1];
    }
  }
  double worst = fmin(qsj(m, q0), qsj(m, q1));
  if (!corners_ok(m, q0) || !corners_ok(m, q1)) worst = -INFINITY;
  for (int a = 0; a < nm && worst > -INFINITY; a++)
    for (int32_t i = st[mv[a]]; i < en[mv[a]]; i++) {
      int32_t g = li[i] >> 2;
      if (g == e || g == f) continue;
      const int32_t *q = m->conn + 4 * g;
      if (!corners_ok(m, q)) worst = -INFINITY;
      else worst = fmin(worst, qsj(m, q));
    }
  if (!apply) {
    for (int a = 0; a < nm; a++) {
      m->xy[2 * mv[a]] = old[2 * a];
      m->xy[2 * mv[a] + 1] = old[2 * a + 1];
    }
  } else {
    for (int a = 0; a < nm; a++)
      for (int32_t i = st[mv[a]]; i < en[mv[a]]; i++) c->touched[li[i] >> 2] = 1;
  }
  return worst;
}

/* 1 if the chord (h[k], h[k+3]) of the (counter-clockwise) hexagon h
 * splits a narrow corner (under AQ_QUAD_TIP_MAX_ANGLE, which the tip
 * step keeps in one quad) that the hexagon holds whole at h[k], a model
 * point, and leaves a part of it under AQ_QUAD_FLOOR_ANGLE (no smoothing
 * moves a model point: a 37.1-degree corner of a width variant of
 * test_river_sweep went to 20.3 and 16.8 for a swap that repaired the
 * quad beside it, and stayed so). */
static int chord_under_floor(const cl_ctx *c, const int32_t *h, int k) {
  const aq_mesh2d *m = c->m;
  int32_t v = h[k], nx = h[(k + 1) % 6], pv = h[(k + 5) % 6];
  double lo, hi;
  return v < m->nbnodes && aq_q_bnd_edge(c->bix, m->nbnodes, v, nx) >= 0 &&
         aq_q_bnd_edge(c->bix, m->nbnodes, pv, v) >= 0 &&
         aq_q_narrow_split(m, v, nx, h[(k + 3) % 6], pv, &lo, &hi) && lo < AQ_QUAD_FLOOR_ANGLE;
}

/* Diagonal swap across edge j of e; returns 1 if applied. */
static int try_swap(cl_ctx *c, int32_t e, int j, const int32_t *st, const int32_t *en,
                    const int32_t *li, double *eq) {
  aq_mesh2d *m = c->m;
  int32_t f = c->nbr[4 * e + j];
  if (c->touched[e] || c->touched[f]) return 0;
  const int32_t *qe = m->conn + 4 * e, *qf = m->conn + 4 * f;
  int32_t u = qe[j], w = qe[(j + 1) & 3];
  int jf = -1;
  for (int k = 0; k < 4; k++)
    if (qf[k] == w && qf[(k + 1) & 3] == u) jf = k;
  if (jf < 0) return 0;
  int32_t h[6]; /* h[0] = w, h[3] = u */
  if (!aq_q_hexagon(qe, j, qf, jf, h)) return 0;
  /* valence gains first (cheap): a swap of two sound quads needs one */
  int old_cost = dev(c, u, 0) + dev(c, w, 0), vgain[3] = {0, 0, 0};
  int walk[3] = {0, 0, 0}; /* equal cost, an extra quad nearer the boundary */
  int at_point = 0;        /* a hexagon node is a model point */
  for (int a = 0; a < 6; a++) at_point |= m->node_kind[h[a]] == AQ_NODE_FIXED;
  int walks = c->dist != NULL && !at_point; /* (distances: after a smoothing) */
  int32_t old_pot = walks ? excess_pot(c, u, 0) + excess_pot(c, w, 0) : 0;
  for (int i = 1; i < 3; i++) {
    vgain[i] = old_cost + dev(c, h[i], 0) + dev(c, h[i + 3], 0) -
               (dev(c, u, -1) + dev(c, w, -1) + dev(c, h[i], 1) + dev(c, h[i + 3], 1));
    if (vgain[i] == 0 && walks)
      walk[i] = old_pot + excess_pot(c, h[i], 0) + excess_pot(c, h[i + 3], 0) >
                excess_pot(c, u, -1) + excess_pot(c, w, -1) + excess_pot(c, h[i], 1) +
                    excess_pot(c, h[i + 3], 1);
  }
  /* (eq: qualities at the start of the pass, valid for untouched quads) */
  double old_q = fmin(eq_of(m, eq, e), eq_of(m, eq, f));
  /* a narrow wedge (under AQ_QUAD_WEDGE_ANGLE) at a node that cannot move, shared
   * by e and f: removing the edge between them gives it one corner
   * instead of two halves, whatever the valences say */
  int wedge = 0;
  if (old_q < AQ_QUAD_WEDGE_OLD_Q) {
    const int32_t xs[2] = {u, w}, pa[2] = {h[2], h[1]}, pb[2] = {h[4], h[5]};
    for (int k = 0; k < 2; k++) {
      if (m->node_kind[xs[k]] == AQ_NODE_INTERIOR) continue;
      const double *x = m->xy + 2 * xs[k], *y = m->xy + 2 * (k ? u : w);
      const double *a1 = m->xy + 2 * pa[k], *b1 = m->xy + 2 * pb[k];
      double ang = 0.0;
      const double *ends[2] = {a1, b1};
      for (int l = 0; l < 2; l++) {
        double ux = y[0] - x[0], uy = y[1] - x[1], vx = ends[l][0] - x[0], vy = ends[l][1] - x[1];
        ang += fabs(atan2(ux * vy - uy * vx, ux * vx + uy * vy));
      }
      if (ang < AQ_QUAD_WEDGE_ANGLE) wedge = 1;
    }
  }
  if (!wedge && vgain[1] <= 0 && vgain[2] <= 0 && !walk[1] && !walk[2] && old_q > AQ_QUAD_POOR_SJ && corners_ok(m, qe) &&
      corners_ok(m, qf))
    return 0;
  int bad_old = !corners_ok(m, qe) || !corners_ok(m, qf);
  if (bad_old) old_q = fmin(old_q, 0.0);
  int best = -1;
  double best_gain = 0.0, best_q = 0.0;
  int best_relax = 0;
  for (int i = 1; i < 3; i++) { /* chord (h[i], h[i+3]) */
    if (vgain[i] <= 0 && !walk[i] && old_q > AQ_QUAD_POOR_SJ && !wedge) continue; /* could only be a repair */
    if (chord_under_floor(c, h, i) || chord_under_floor(c, h, i + 3)) continue;
    int32_t q0[4], q1[4];
    aq_q_hexagon_split(h, i, q0, q1);
    double nq = fmin(qsj(m, q0), qsj(m, q1));
    if (!corners_ok(m, q0) || !corners_ok(m, q1)) continue;
    if (bad_old && nq > AQ_QUAD_REPAIR_FROM_SJ) nq = fmax(nq, AQ_QUAD_REPAIR_SJ); /* repair: smoothing fixes the rest */
    /* after a smoothing, a swap that lowers the valence cost (or walks)
     * but leaves a poor quad at the current positions is judged once the
     * hexagon's interior nodes are relaxed (relaxed_q); neither near a
     * model point (a corner or a junction of domains: narrow wedges
     * there, such as a polar model's centre, have no room for the quads
     * a walk brings or the relaxation squeezes) */
    int relax = 0;
    if ((vgain[i] > 0 || walk[i]) && nq < c->new_sj && !bad_old && !at_point && old_q > AQ_QUAD_POOR_SJ && c->new_sj < AQ_QUAD_AFTER_SMOOTH_SJ) {
      double rq = relaxed_q(c, e, f, h, q0, q1, st, en, li, 0);
      if (rq >= AQ_QUAD_RELAXED_SJ) {
        relax = 1;
        nq = rq;
      }
    }
    if (nq <= AQ_QUAD_POOR_SJ && !(old_q <= AQ_QUAD_POOR_SJ && nq > old_q + AQ_QUAD_REPAIR_GAIN)) continue;
    int32_t p = h[i], r = h[i + 3];
    if (connected(c, p, r, st, en, li)) continue;
    int cost_old = old_cost + dev(c, p, 0) + dev(c, r, 0);
    int cost_new = dev(c, u, -1) + dev(c, w, -1) + dev(c, p, 1) + dev(c, r, 1);
    double gain = (double)(cost_old - cost_new);
    if (walk[i]) gain += AQ_QUAD_WALK_GAIN;
    if (old_q <= AQ_QUAD_POOR_SJ && nq > old_q + AQ_QUAD_REPAIR_GAIN) gain += AQ_QUAD_FORCED_GAIN; /* repairs a bad quad */
    else if (wedge && nq >= AQ_QUAD_WEDGE_NEW_Q && nq > old_q + AQ_QUAD_WEDGE_IMPROVE) gain += AQ_QUAD_FORCED_GAIN; /* joins a narrow wedge */
    else if (nq < c->new_sj) continue; /* do not create poor quads */
    if (gain > best_gain || (gain == best_gain && gain > 0 && nq > best_q)) {
      best_gain = gain;
      best = i;
      best_q = nq;
      best_relax = relax;
    }
  }
  if (best < 0 || best_gain <= 0) return 0;
  int i = best;
  int32_t q0[4], q1[4];
  aq_q_hexagon_split(h, i, q0, q1);
  if (best_relax) relaxed_q(c, e, f, h, q0, q1, st, en, li, 1);
  c->val[u]--;
  c->val[w]--;
  c->val[h[i]]++;
  c->val[h[i + 3]]++;
  memcpy(m->conn + 4 * e, q0, sizeof q0);
  memcpy(m->conn + 4 * f, q1, sizeof q1);
  c->touched[e] = c->touched[f] = 1;
  return 1;
}

/* Doublet: interior node v = corner k of e, in exactly two quads. */
static int try_doublet(cl_ctx *c, int32_t e, int k) {
  aq_mesh2d *m = c->m;
  const int32_t *q = m->conn + 4 * e;
  int32_t v = q[k];
  int32_t f = c->nbr[4 * e + k]; /* across edge v -> q[k+1] */
  if (f < 0 || c->touched[e] || c->touched[f] || f == e) return 0;
  if (m->elem_domain[f] != m->elem_domain[e]) return 0;
  int32_t a = q[(k + 1) & 3], x = q[(k + 2) & 3], b = q[(k + 3) & 3];
  const int32_t *r = m->conn + 4 * f;
  int kv = -1;
  for (int i = 0; i < 4; i++)
    if (r[i] == v) kv = i;
  if (kv < 0 || r[(kv + 1) & 3] != b || r[(kv + 3) & 3] != a) return 0;
  int32_t y = r[(kv + 2) & 3];
  if (y == x) return 0;
  int32_t nq[4] = {a, x, b, y};
  /* a valence-2 interior node can never be valid (its two angles sum to
   * 360 degrees), so it goes whenever the merged quad has sound boundary
   * corners; smoothing repairs interior corners */
  if (!corners_ok(m, nq)) return 0;
  memcpy(m->conn + 4 * e, nq, sizeof nq);
  m->conn[4 * f] = -2; /* dead element */
  c->touched[e] = c->touched[f] = 1;
  c->dead[v] = 1;
  c->ndead++;
  c->val[a]--;
  c->val[b]--;
  return 1;
}

/* Quad collapse of quad e across its corners k and k+2 (v1, v2, both
 * interior): the two merge at their midpoint and e disappears.  The usual
 * rule: both of valence 3 and the valence cost falls.  shed != 0: any two
 * interior nodes, and the cost may also stay as it is or rise by up to
 * c->shed_loss (the clean-up is giving back nodes, see aq_q_clean_opts).  Needs the
 * node -> element lists st/li.  Returns the worst scaled Jacobian of the
 * quads around the merged node (-INFINITY: not allowed) and the fall of
 * the valence cost in *gain; apply != 0 makes the collapse if the quads
 * stay above AQ_QUAD_COLLAPSE_SJ. */
static double collapse(cl_ctx *c, int32_t e, int k, const int32_t *st, const int32_t *en,
                       const int32_t *li, int shed, int apply, int *gain) {
  aq_mesh2d *m = c->m;
  int32_t *q = m->conn + 4 * e;
  int32_t v1 = q[k], v2 = q[k + 2], a = q[k + 1], b = q[(k + 3) & 3];
  if (m->node_kind[v1] != AQ_NODE_INTERIOR || m->node_kind[v2] != AQ_NODE_INTERIOR) return -INFINITY;
  if (c->dead[v1] || c->dead[v2] || c->val[a] <= 2 || c->val[b] <= 2) return -INFINITY;
  if (!shed && (c->val[v1] != 3 || c->val[v2] != 3)) return -INFINITY;
  /* valence cost: v1 takes the quads of both but e, v2 goes, a and b
   * lose one quad */
  int merged = c->val[v1] + c->val[v2] - 2;
  int before = dev(c, v1, 0) + dev(c, v2, 0) + dev(c, a, 0) + dev(c, b, 0);
  int after = dev(c, v1, merged - c->val[v1]) + dev(c, a, -1) + dev(c, b, -1);
  *gain = before - after;
  if (shed ? *gain < -c->shed_loss : *gain <= 0) return -INFINITY;
  int32_t vs[2] = {v1, v2};
  for (int s = 0; s < 2; s++)
    for (int32_t i = st[vs[s]]; i < en[vs[s]]; i++)
      if (c->touched[li[i] >> 2]) return -INFINITY;
  /* the merged node must not get the same neighbour twice; a node of
   * more than AQ_QUAD_COLLAPSE_MAX_QUADS quads is not merged (its list would not
   * fit, and such a node is far from regular anyway) */
  if (en[v1] - st[v1] > AQ_QUAD_COLLAPSE_MAX_QUADS) return -INFINITY;
  int32_t nb1[2 * AQ_QUAD_COLLAPSE_MAX_QUADS];
  int n1 = 0;
  for (int32_t i = st[v1]; i < en[v1]; i++) {
    const int32_t *r = m->conn + 4 * (li[i] >> 2);
    int j = li[i] & 3; /* r[j] == v1 */
    nb1[n1++] = r[(j + 1) & 3];
    nb1[n1++] = r[(j + 3) & 3];
  }
  for (int32_t i = st[v2]; i < en[v2]; i++) {
    const int32_t *r = m->conn + 4 * (li[i] >> 2);
    int j = li[i] & 3; /* r[j] == v2 */
    int32_t w[3] = {r[(j + 1) & 3], r[(j + 3) & 3], r[(j + 2) & 3]};
    for (int t = 0; t < 3; t++) {
      if (w[t] == a || w[t] == b) continue;
      for (int l = 0; l < n1; l++)
        if (nb1[l] == w[t]) return -INFINITY;
    }
  }
  double ox = m->xy[2 * v1], oy = m->xy[2 * v1 + 1], worst = INFINITY;
  m->xy[2 * v1] = 0.5 * (ox + m->xy[2 * v2]);
  m->xy[2 * v1 + 1] = 0.5 * (oy + m->xy[2 * v2 + 1]);
  for (int s = 0; s < 2 && worst > -INFINITY; s++)
    for (int32_t i = st[vs[s]]; i < en[vs[s]] && worst > -INFINITY; i++) {
      int32_t f = li[i] >> 2;
      if (f == e) continue;
      int32_t nq[4];
      int has1 = 0, has2 = 0;
      for (int j = 0; j < 4; j++) {
        nq[j] = m->conn[4 * f + j] == v2 ? v1 : m->conn[4 * f + j];
        has1 |= m->conn[4 * f + j] == v1;
        has2 |= m->conn[4 * f + j] == v2;
      }
      if ((has1 && has2) || !corners_ok(m, nq)) worst = -INFINITY;
      else worst = fmin(worst, qsj(m, nq));
    }
  if (!apply || worst <= AQ_QUAD_COLLAPSE_SJ) {
    m->xy[2 * v1] = ox;
    m->xy[2 * v1 + 1] = oy;
    return worst;
  }
  for (int32_t i = st[v2]; i < en[v2]; i++) m->conn[li[i]] = v1; /* corner li[i] */
  for (int s = 0; s < 2; s++)
    for (int32_t i = st[vs[s]]; i < en[vs[s]]; i++) c->touched[li[i] >> 2] = 1;
  q[0] = -2; /* e is dead */
  c->dead[v2] = 1;
  c->ndead++;
  c->val[v1] = merged;
  c->val[a]--;
  c->val[b]--;
  return worst;
}

/* Drop dead elements and dead nodes (renumbering the rest, and the node
 * flags carry if not NULL). */
static aq_status compact_mesh(cl_ctx *c, uint8_t *carry) {
  aq_q_compact_elems(c->m);
  aq_status s = aq_q_drop_nodes(c->m, c->dead, c->m->nnodes, carry);
  memset(c->dead, 0, (size_t)c->m->nnodes);
  c->ndead = 0;
  return s;
}

/* A collapse the shedding may make: fall of the valence cost, quality. */
typedef struct shed_cand {
  int gain;
  double q;
  int32_t e;
  int k;
} shed_cand;

static int shed_cmp(const void *pa, const void *pb) {
  const shed_cand *a = pa, *b = pb;
  if (a->gain != b->gain) return a->gain > b->gain ? -1 : 1;
  if (a->q != b->q) return a->q > b->q ? -1 : 1;
  return a->e != b->e ? (a->e < b->e ? -1 : 1) : a->k - b->k;
}

/* Collapses (shed mode, see collapse) of the best candidates among the
 * untouched quads, up to n of them; returns how many were made, or -1
 * without memory. */
static int32_t shed_nodes(cl_ctx *c, int32_t n, const int32_t *st, const int32_t *en,
                          const int32_t *li) {
  aq_mesh2d *m = c->m;
  int32_t nc = 0, cap = 64, made = 0;
  shed_cand *cd = malloc((size_t)cap * sizeof *cd);
  if (!cd) return -1;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (m->conn[4 * e] < 0 || c->touched[e]) continue;
    for (int k = 0; k < 2; k++) {
      int gain;
      double q = collapse(c, e, k, st, en, li, 1, 0, &gain);
      if (q < AQ_QUAD_SHED_SJ) continue;
      if (nc == cap) {
        shed_cand *g = realloc(cd, (size_t)(cap *= 2) * sizeof *cd);
        if (!g) {
          free(cd);
          return -1;
        }
        cd = g;
      }
      cd[nc++] = (shed_cand){gain, q, e, k};
    }
  }
  qsort(cd, (size_t)nc, sizeof *cd, shed_cmp);
  for (int32_t i = 0; i < nc && made < n; i++) {
    int gain;
    if (m->conn[4 * cd[i].e] < 0) continue;
    if (collapse(c, cd[i].e, cd[i].k, st, en, li, 1, 1, &gain) > AQ_QUAD_COLLAPSE_SJ) made++;
  }
  free(cd);
  return made;
}

static void cl_free(cl_ctx *c) {
  free(c->wl);
  free(c->eq);
  free(c->old);
  free(c->val);
  free(c->ideal);
  free(c->dead);
  free(c->dist);
  free(c->touched);
}

static aq_status cl_alloc(cl_ctx *c) {
  size_t nn = (size_t)c->m->nnodes + 1, ne = (size_t)c->ne + 1;
  c->val = aq_big_alloc(sizeof(int32_t) * nn);
  c->ideal = aq_big_alloc(nn);
  c->dead = aq_big_calloc(nn, 1);
  c->touched = aq_big_alloc(ne);
  c->wl = aq_big_alloc(ne);
  c->eq = aq_big_alloc(sizeof(double) * ne);
  c->old = aq_big_alloc(sizeof(int32_t) * (4 * (size_t)c->ne + 1));
  if (!c->val || !c->ideal || !c->dead || !c->touched || !c->wl || !c->eq || !c->old)
    return AQ_ERR_NOMEM;
  return AQ_OK;
}

/* Valences (kept up to date by the moves; ideal valences depend on angle
 * sums, which the moves do not change) and the first pass's quads: those
 * where a move can apply, a node off its ideal valence (every move needs
 * one), a poor quad or a flat corner (repairs).  eq: NAN (measured when
 * needed), -1 for a dead slot. */
static aq_status cl_first_worklist(cl_ctx *c) {
  aq_mesh2d *m = c->m;
  aq_status s = aq_q_valences(m, c->val, c->ideal);
  if (s != AQ_OK) return s;
  for (int32_t e = 0; e < c->ne; e++) {
    const int32_t *q = m->conn + 4 * e;
    c->wl[e] = 0;
    if (q[0] < 0) {
      c->eq[e] = -1.0;
      continue;
    }
    c->eq[e] = NAN;
    for (int j = 0; j < 4; j++)
      if (c->val[q[j]] != c->ideal[q[j]]) c->wl[e] = 1;
    if (!c->wl[e] && !clearly_sound(m->xy, q) && eq_of(m, c->eq, e) <= AQ_QUAD_POOR_SJ) c->wl[e] = 1;
    if (!corners_ok(m, q)) c->wl[e] = 1;
  }
  return AQ_OK;
}

/* The first pass also visits the neighbours of its quads: each edge is
 * tried from the same side as when every quad is visited. */
static void cl_add_neighbours(cl_ctx *c) {
  for (int32_t e = 0; e < c->ne; e++)
    for (int j = 0; j < 4 && c->wl[e] == 1; j++) {
      int32_t f = c->nbr[4 * e + j];
      if (f >= 0 && !c->wl[f]) c->wl[f] = 2;
    }
}

/* The moves of one pass over the visited quads (topology t as at the
 * start of the pass): doublets first, then diagonal swaps (an edge
 * between two visited quads is tried once, unless one side is bad),
 * quad collapses, and with max_nodes > 0 the shedding collapses while
 * the mesh has more live nodes.  Returns the moves made (*s: AQ_ERR_NOMEM
 * from the shedding). */
static int32_t cl_moves(cl_ctx *c, const aq_q_topo *t, int32_t max_nodes, aq_status *s) {
  aq_mesh2d *m = c->m;
  const int32_t *st = t->start, *en = t->end, *li = t->list;
  const uint8_t *wl = c->wl;
  int32_t changed = 0, ne = c->ne;
  for (int32_t e = 0; e < ne; e++) {
    if (!wl[e]) continue;
    for (int k = 0; k < 4; k++) {
      int32_t v = m->conn[4 * e + k];
      if (v < 0 || m->node_kind[v] != AQ_NODE_INTERIOR || c->val[v] != 2 || c->dead[v]) continue;
      changed += try_doublet(c, e, k);
      if (m->conn[4 * e] < 0) break;
    }
  }
  for (int32_t e = 0; e < ne; e++) {
    if (!wl[e] || m->conn[4 * e] < 0) continue;
    for (int j = 0; j < 4; j++) {
      if (c->touched[e]) break;
      if (!cl_open(c, e, j)) continue;
      int32_t f = c->nbr[4 * e + j];
      if (m->conn[4 * f] < 0) continue;
      if (f < e && wl[f] && !c->touched[f] && eq_of(m, c->eq, e) > AQ_QUAD_POOR_SJ &&
          eq_of(m, c->eq, f) > AQ_QUAD_POOR_SJ)
        continue;
      changed += try_swap(c, e, j, st, en, li, c->eq);
    }
  }
  for (int32_t e = 0; e < ne; e++) {
    if (!wl[e] || m->conn[4 * e] < 0 || c->touched[e]) continue;
    for (int k = 0; k < 2; k++) {
      int gain;
      if (collapse(c, e, k, st, en, li, 0, 1, &gain) > AQ_QUAD_COLLAPSE_SJ) {
        changed++;
        break;
      }
    }
  }
  if (max_nodes > 0) {
    int32_t live = m->nnodes - c->ndead;
    if (live > max_nodes) {
      int32_t made = shed_nodes(c, live - max_nodes, st, en, li);
      if (made < 0) *s = AQ_ERR_NOMEM;
      else changed += made;
    }
  }
  return changed;
}

/* After a pass that changed something: t patched, and the next pass
 * visits the quads around the nodes of changed ones; their nodes are
 * flagged in *nf (allocated here if want_near and still NULL). */
static aq_status cl_next_worklist(cl_ctx *c, aq_q_topo *t, int want_near, uint8_t **nf) {
  aq_mesh2d *m = c->m;
  aq_status s = aq_q_topo_update(t, m, c->touched, c->old);
  if (s != AQ_OK) return s;
  memset(c->wl, 0, (size_t)c->ne);
  if (want_near && !*nf && !(*nf = aq_big_calloc((size_t)m->nnodes + 1, 1))) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < c->ne; e++) {
    if (!c->touched[e] || m->conn[4 * e] < 0) continue;
    c->eq[e] = qsj(m, m->conn + 4 * e);
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * e + j];
      if (*nf) (*nf)[v] = 1;
      for (int32_t i = t->start[v]; i < t->end[v]; i++) c->wl[t->list[i] >> 2] = 1;
    }
  }
  return AQ_OK;
}

aq_status aq_quad_cleanup(aq_q_ctx *ctx, const aq_q_clean_opts *o, uint8_t **near) {
  aq_mesh2d *m = ctx->m;
  aq_q_topo *t = &ctx->topo;
  cl_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.bnd = ctx->bnd;
  c.bix = &ctx->bix;
  c.new_sj = o->new_sj;
  c.shed_loss = o->shed_loss;
  int32_t ne = m->nelems;
  if (ne <= 0) return AQ_OK;
  c.ne = ne;
  aq_status s = cl_alloc(&c);
  int any_change = 0;
  uint8_t *nf = near ? *near : NULL; /* nodes of changed quads (for *near) */
  if (s == AQ_OK) s = cl_first_worklist(&c);
  for (int pass = 0; pass < AQ_QUAD_CLEAN_PASSES && s == AQ_OK; pass++) {
    /* adjacency and node -> corner lists at the start of the pass (dead
     * slots are left in place until the end) */
    if (!t->valid) s = aq_q_topo_build(t, m);
    if (s == AQ_OK && pass == 0 && c.new_sj < AQ_QUAD_AFTER_SMOOTH_SJ)
      s = boundary_distance(&c, t); /* (walks) */
    if (s != AQ_OK) break;
    c.nbr = t->nbr;
    if (pass == 0) cl_add_neighbours(&c);
    memset(c.touched, 0, (size_t)ne);
    memcpy(c.old, m->conn, sizeof(int32_t) * 4 * (size_t)ne);
    int32_t changed = cl_moves(&c, t, o->max_nodes, &s);
    if (!changed || s != AQ_OK) break;
    any_change = 1;
    s = cl_next_worklist(&c, t, near != NULL, &nf);
  }
  /* dead quads and nodes dropped once, at the end (renumbers) */
  if (s == AQ_OK && any_change) {
    t->valid = 0;
    s = compact_mesh(&c, nf);
  }
  if (near) *near = nf; /* (on an error too: the caller owns it) */
  cl_free(&c);
  return s;
}
