/* aq_quad_residual.c -- movement and recombination of residual triangles
 * (second quad stage, paper section 2.4.2).
 *
 * In matching terms a residual triangle "moves" when it is paired with a
 * neighbour n whose partner n' becomes the new residual (the quad n+n'
 * is destroyed and x+n rebuilt).  A chain of such moves ending next to
 * another residual is an augmenting path in the dual graph of the
 * domain.  Each residual first walks greedily towards the nearest other
 * residual, choosing the edge by the scaled-Jacobian rule (the edge whose
 * triangle with the target centre is the most negative); if the walk is
 * blocked, a breadth-first search of alternating paths finds a path.
 *
 * A plain breadth-first search misses alternating paths through odd
 * cycles of the dual graph; residuals still blocked then flip the
 * diagonal of a neighbouring quad (the paper's diagonal exchange) and
 * search again, and as a last resort pairs with a straight boundary
 * corner are allowed (repaired later).  A residual left far from every
 * other one of its domain moves next to an outer edge, where the
 * mixed-mesh stage can convert it alone.
 *
 * The mixed mesh that follows (quads and the triangles left) is handled
 * in aq_quad_mixed.c, with the hexagon plans of aq_quad_hex.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_par.h"
#include "aq_quad_residual_internal.h"

#include "aq_quad_hex_internal.h"


static void centroid(const aq_qt *c, int32_t t, double p[2]) {
  const int32_t *ct = c->m->conn + 4 * t;
  const double *x = c->m->xy;
  p[0] = (x[2 * ct[0]] + x[2 * ct[1]] + x[2 * ct[2]]) / 3.0;
  p[1] = (x[2 * ct[0] + 1] + x[2 * ct[1] + 1] + x[2 * ct[2] + 1]) / 3.0;
}

static void pair(aq_qt *c, int32_t t, int32_t n) {
  c->mate[t] = n;
  c->mate[n] = t;
}


/* CCW corners of the quad formed by t and its partner. */
static void pair_quad(const aq_qt *c, int32_t t, int32_t q[4]) {
  int32_t n = c->mate[t];
  const int32_t *ct = c->m->conn + 4 * t;
  int j = 0;
  for (int k = 0; k < 3; k++)
    if (c->nbr[3 * t + k] == n) j = k;
  int32_t a = ct[j], b = ct[(j + 1) % 3], d = -1;
  for (int k = 0; k < 3; k++) {
    int32_t v = c->m->conn[4 * n + k];
    if (v != a && v != b) d = v;
  }
  q[0] = a;
  q[1] = d;
  q[2] = b;
  q[3] = ct[(j + 2) % 3];
}

/* Quality of the single-residual template for residual x on its outer
 * edge j (best over its paired neighbours; -INFINITY if none works).
 * The trial node is written past the last node: the driver reserves
 * room for it before the pairing (if it did not, the template is
 * accepted untried rather than written past the arrays). */
static double template_quality(const aq_qt *c, int32_t x, int j) {
  aq_mesh2d *m = c->m;
  int32_t mv = m->nnodes + c->trial; /* (the worker's own slot) */
  if (mv >= m->cap_nodes) return 1.0;
  int32_t a = m->conn[4 * x + j], b = m->conn[4 * x + (j + 1) % 3];
  m->xy[2 * mv] = 0.5 * (m->xy[2 * a] + m->xy[2 * b]);
  m->xy[2 * mv + 1] = 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1]);
  int32_t pt[4];
  int ft[4] = {0, 0, 0, 0}, np = 0;
  for (int k = 0; k < 3; k++) {
    pt[np++] = m->conn[4 * x + k];
    if (k == j) {
      ft[np] = 1;
      pt[np++] = mv;
    }
  }
  double best = -INFINITY;
  for (int k = 0; k < 3; k++) {
    if (k == j || !c->open[3 * x + k]) continue;
    int32_t n = c->nbr[3 * x + k];
    if (c->mate[n] < 0) continue;
    int32_t q[4], p[8];
    int fq[4] = {0, 0, 0, 0}, fp[8];
    pair_quad(c, n, q);
    int nn = aq_q_merge_poly(pt, ft, 4, q, fq, 4, m->conn[4 * x + k], m->conn[4 * x + (k + 1) % 3], p, fp);
    if (nn != 6 || !aq_q_poly_simple(p, 6)) continue;
    int ch, fa, db;
    double v = aq_q_hex_plan(m, NULL, p, fp, &ch, &fa, &db);
    if (v > best) best = v;
  }
  return best;
}

/* 1 if the new diagonal (q[i], q[i+2]) splits a narrow corner (under
 * AQ_QUAD_TIP_MAX_ANGLE) at q[i], a model point whose two quad edges are
 * closed (a tip triangle, as aq_quad_tip.c keeps in one quad), into one
 * part at AQ_QUAD_FLOOR_ANGLE and one under it.  No step moves a model
 * point, and no later step rejoins such a corner (its one quad is sound):
 * in a width variant of test_river_sweep, 32.7 degrees went to 19.4 and
 * 13.2 and stayed so.  A split leaving both parts under the floor is
 * allowed: later steps rejoin it (basin_width_step.aqm: 21.7 degrees to
 * 13.1 and 8.7), and refusing it changed that mesh. */
static int splits_sound_tip(const aq_mesh2d *m, const int32_t *q, int i) {
  double lo, hi;
  return aq_q_narrow_split(m, q[i], q[(i + 1) & 3], q[(i + 2) & 3], q[(i + 3) & 3], &lo, &hi) &&
         lo < AQ_QUAD_FLOOR_ANGLE && hi >= AQ_QUAD_FLOOR_ANGLE;
}

/* Flip the diagonal of the quad made of n and its partner (it must be
 * strictly convex); afterwards the two new triangles are each other's
 * partners.  Returns 1 if flipped.  Out (if not NULL): *split_tip, 1 if
 * the flip split a narrow model corner as splits_sound_tip says (the
 * caller undoes it). */
static int flip_pair(aq_qt *c, int32_t n, int *split_tip) {
  aq_mesh2d *m = c->m;
  int32_t np = c->mate[n], q[4];
  pair_quad(c, n, q);
  const double *x = m->xy;
  for (int i = 0; i < 4; i++)
    if (aq_q_corner_sj(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3]) <= AQ_QUAD_FLIP_CORNER_SJ)
      return 0;
  /* outside neighbour and open flag of each quad edge q[i] -> q[i+1] */
  int32_t onb[4];
  uint8_t oop[4];
  for (int i = 0; i < 4; i++) {
    int32_t a = q[i], b = q[(i + 1) & 3];
    onb[i] = -1;
    oop[i] = 0;
    for (int s = 0; s < 2; s++) {
      int32_t t = s ? np : n;
      for (int k = 0; k < 3; k++)
        if (m->conn[4 * t + k] == a && m->conn[4 * t + (k + 1) % 3] == b) {
          onb[i] = c->nbr[3 * t + k];
          oop[i] = c->open[3 * t + k];
        }
    }
  }
  if (split_tip) {
    *split_tip = 0;
    for (int i = 1; i < 4; i += 2) *split_tip |= !oop[i - 1] && !oop[i] && splits_sound_tip(m, q, i);
  }
  /* new triangles: n = (q1, q2, q3), np = (q3, q0, q1) */
  int32_t tri[2] = {n, np};
  int32_t nodes[2][3] = {{q[1], q[2], q[3]}, {q[3], q[0], q[1]}};
  int edges[2][2] = {{1, 2}, {3, 0}}; /* quad edges used as triangle edges 0, 1 */
  for (int s = 0; s < 2; s++) {
    int32_t t = tri[s];
    for (int k = 0; k < 3; k++) m->conn[4 * t + k] = nodes[s][k];
    aq_qt_mark_bnode(c, t);
    for (int k = 0; k < 2; k++) {
      int e = edges[s][k];
      c->nbr[3 * t + k] = onb[e];
      c->open[3 * t + k] = oop[e];
      int32_t o = onb[e];
      if (o >= 0 && (!c->par || m->elem_domain[o] == m->elem_domain[t])) {
        int32_t a = q[e], b = q[(e + 1) & 3];
        for (int l = 0; l < 3; l++)
          if (m->conn[4 * o + l] == b && m->conn[4 * o + (l + 1) % 3] == a) c->nbr[3 * o + l] = t;
      }
    }
    c->nbr[3 * t + 2] = tri[1 - s];
    c->open[3 * t + 2] = 1;
  }
  aq_qt_forget(c, n);
  aq_qt_forget(c, np);
  if (c->flipped) c->flipped[n] = c->flipped[np] = 1;
  return 1;
}

/* 1 if pairing x across edge j would leave a nearly straight or reflex
 * corner at a boundary node (cheap: only triangles flagged in c->bnode
 * are looked at). */
static int pair_invalid(const aq_qt *c, int32_t x, int j) {
  int32_t n = c->nbr[3 * x + j];
  return (c->bnode[x] || c->bnode[n]) && aq_qt_pair_quality(c, x, j) <= AQ_QUAD_INVALID;
}

/* Nearest other residual of t's domain, by a breadth-first search of the
 * dual graph limited to `limit` triangles; -1 if none found. */
static int32_t nearest_residual(aq_qt *c, int32_t r, int32_t limit) {
  c->cur++;
  int32_t head = 0, tail = 0;
  c->queue[tail++] = r;
  c->stamp[r] = c->cur;
  while (head < tail && tail < limit) {
    int32_t x = c->queue[head++];
    for (int j = 0; j < 3; j++) {
      if (!c->open[3 * x + j]) continue;
      int32_t n = c->nbr[3 * x + j];
      if (c->stamp[n] == c->cur) continue;
      c->stamp[n] = c->cur;
      if (c->mate[n] < 0) return n;
      c->queue[tail++] = n;
    }
  }
  return -1;
}

/* 1 if another residual of r's domain lies within `hops` steps of r
 * across open edges. */
static int residual_within(aq_qt *c, int32_t r, int hops) {
  c->cur++;
  int32_t head = 0, tail = 0;
  c->queue[tail++] = r;
  c->stamp[r] = c->cur;
  for (int h = 0; h < hops && head < tail; h++) {
    int32_t end = tail;
    for (; head < end; head++) {
      int32_t x = c->queue[head];
      for (int j = 0; j < 3; j++) {
        if (!c->open[3 * x + j]) continue;
        int32_t n = c->nbr[3 * x + j];
        if (c->stamp[n] == c->cur) continue;
        if (c->mate[n] < 0) return 1;
        c->stamp[n] = c->cur;
        c->queue[tail++] = n;
      }
    }
  }
  return 0;
}

/* Pair residual x with an open unpaired neighbour if it has one. */
static int combine_here(aq_qt *c, int32_t x) {
  int best = -1;
  double bq = -10.0;
  for (int j = 0; j < 3; j++) {
    if (!c->open[3 * x + j]) continue;
    int32_t n = c->nbr[3 * x + j];
    if (c->mate[n] >= 0) continue;
    double q = aq_qt_pair_quality(c, x, j);
    if (q > bq) {
      bq = q;
      best = j;
    }
  }
  if (best < 0 || bq <= AQ_QUAD_INVALID) return 0;
  pair(c, x, c->nbr[3 * x + best]);
  return 1;
}

/* Greedy walk of residual *pr towards the centre of triangle target
 * (Eqs. 7-8 of the paper).  Returns 1 if it combined with a residual;
 * on 0, *pr is where the residual stands now (still a valid matching). */
static int greedy_walk(aq_qt *c, int32_t *pr, int32_t target, int32_t maxsteps,
                       int32_t *moves) {
  int32_t x = *pr;
  double pm[2];
  centroid(c, target, pm);
  c->cur++;
  c->stamp[x] = c->cur;
  const double *xy = c->m->xy;
  for (int32_t step = 0; step < maxsteps; step++) {
    if (combine_here(c, x)) {
      *pr = -1;
      return 1;
    }
    /* rank the edges by the scaled Jacobian at pm of (edge, pm) */
    double val[3];
    for (int j = 0; j < 3; j++) {
      const double *p0 = xy + 2 * c->m->conn[4 * x + j];
      const double *p1 = xy + 2 * c->m->conn[4 * x + (j + 1) % 3];
      double ax = pm[0] - p1[0], ay = pm[1] - p1[1];
      double bx = p0[0] - pm[0], by = p0[1] - pm[1];
      double la = sqrt(ax * ax + ay * ay), lb = sqrt(bx * bx + by * by);
      val[j] = (la > 0 && lb > 0) ? (ax * by - ay * bx) / (la * lb) : 0.0;
    }
    int moved = 0;
    for (int pass = 0; pass < 3 && !moved; pass++) {
      int j = -1;
      double bv = 0.0;
      for (int k = 0; k < 3; k++)
        if (val[k] < bv) {
          bv = val[k];
          j = k;
        }
      if (j < 0) break; /* pm lies inside x: no edge points towards it */
      val[j] = 0.0;
      if (!c->open[3 * x + j]) continue;
      int32_t n = c->nbr[3 * x + j];
      int32_t np = c->mate[n];
      if (np < 0 || c->stamp[np] == c->cur) continue;
      if (aq_qt_pair_quality(c, x, j) <= AQ_QUAD_QMIN) continue;
      pair(c, x, n);
      c->mate[np] = -1;
      c->stamp[np] = c->cur;
      x = np;
      (*moves)++;
      moved = 1;
    }
    if (!moved) break;
  }
  *pr = x;
  return 0;
}

/* Breadth-first search of alternating paths from residual r.  goal 0:
 * stop at an unpaired open neighbour (augment); goal 1: stop at a
 * position with an outer edge where the template works, goal 2: any
 * position with an outer edge (move the residual there).  qmin: pairs of
 * lower quality are not formed.  Returns the end position (goal 1) or the
 * position next to the partner (goal 0), -1 if none; *endn = partner. */
static int32_t alt_bfs(aq_qt *c, int32_t r, int goal, double qmin, int32_t *endn,
                       int *outer_j, int rot) {
  /* a search with the quality floor stops early: the fallback without
   * it follows */
  int32_t limit = qmin > -1.5 ? AQ_QUAD_BFS_LIMIT : c->nt + 1;
  c->cur++;
  int32_t head = 0, tail = 0;
  c->queue[tail++] = r;
  c->stamp[r] = c->cur;
  c->prev[r] = -1;
  const aq_mesh2d *m = c->m;
  while (head < tail && head < limit) {
    int32_t x = c->queue[head++];
    if (goal >= 1) {
      for (int j = 0; j < 3; j++) {
        int32_t n = c->nbr[3 * x + j];
        int outer = 0;
        if (n < 0) {
          if (!c->bnd) outer = 1;
          else {
            int32_t e = aq_q_bnd_edge(c->bix, m->nbnodes,
                                      m->conn[4 * x + j], m->conn[4 * x + (j + 1) % 3]);
            outer = e >= 0 && c->bnd->edge_right[e] < 0;
          }
        }
        if (outer && (goal == 2 || template_quality(c, x, j) > AQ_QUAD_OUTER_TMPL_Q)) {
          *outer_j = j;
          return x;
        }
      }
    }
    /* the neighbour order: from (rot + x % 3 if rot > 0) % 3 on, the
     * remainders taken once per position, not once per neighbour */
    int j0 = (rot % 3 + (rot > 0 ? (int)(x % 3) : 0)) % 3;
    for (int jj = 0; jj < 3; jj++) {
      int j = j0 + jj < 3 ? j0 + jj : j0 + jj - 3;
      if (!c->open[3 * x + j]) continue;
      int32_t n = c->nbr[3 * x + j];
      if (c->stamp[n] == c->cur) continue;
      if (qmin > -1.5) {
        if (aq_qt_pair_quality(c, x, j) <= qmin) continue;
      } else if (qmin > -9.0 && pair_invalid(c, x, j)) {
        continue;
      }
      int32_t np = c->mate[n];
      if (np < 0) {
        if (goal == 0) {
          *endn = n;
          return x;
        }
        continue;
      }
      if (c->stamp[np] == c->cur) continue;
      c->stamp[n] = c->cur;
      c->stamp[np] = c->cur;
      c->prev[np] = x;
      c->via[np] = n;
      c->queue[tail++] = np;
    }
  }
  return -1;
}

/* Re-pair along the BFS tree from position x back to the start. */
static int32_t apply_path(aq_qt *c, int32_t x) {
  int32_t steps = 0;
  for (int32_t y = x; c->prev[y] >= 0; y = c->prev[y]) {
    pair(c, c->prev[y], c->via[y]);
    steps++;
  }
  return steps;
}

/* Residual r of domain dom paired after a BFS found the alternating path
 * to y (y's new partner endn): the path re-paired, moves counted. */
static void pair_along(aq_qt *c, int32_t *cnt, int32_t dom, int32_t y, int32_t endn) {
  c->mate[y] = -1; /* y is re-paired below */
  c->moves[dom] += apply_path(c, y);
  pair(c, y, endn);
  cnt[dom] -= 2;
}

/* Round 1: each residual with others in its domain combines where it
 * is, walks towards the nearest one, or is paired by a systematic search
 * from where the walk stopped (first with the quality floor). */
static void pair_nearby(aq_qt *c, int32_t *cnt, const int32_t *tl, int32_t nl) {
  aq_mesh2d *m = c->m;
  for (int32_t i = 0; i < nl; i++) {
    int32_t r = tl[i];
    if (c->mate[r] >= 0) continue;
    int32_t dom = m->elem_domain[r];
    if (cnt[dom] < 2) continue;
    int32_t *mv = &c->moves[dom];
    if (combine_here(c, r)) {
      cnt[dom] -= 2;
      continue;
    }
    int32_t target = nearest_residual(c, r, AQ_QUAD_NEAREST_LIMIT);
    int32_t x = r;
    if (target >= 0 && greedy_walk(c, &x, target, AQ_QUAD_WALK_STEPS, mv)) {
      cnt[dom] -= 2;
      continue;
    }
    for (int pass = 0; pass < 2; pass++) {
      int32_t endn = -1;
      int dummy;
      int32_t y = alt_bfs(c, x, 0, pass == 0 ? AQ_QUAD_QMIN : AQ_QUAD_QMIN_VALID, &endn, &dummy, 0);
      if (y < 0) continue;
      pair_along(c, cnt, dom, y, endn);
      break;
    }
  }
}

/* Round 2: still unpaired: change the graph by flipping the diagonal of
 * a neighbouring quad (the paper's diagonal exchange), then search
 * again, up to AQ_QUAD_FLIP_ATTEMPTS times per residual. */
static void pair_by_flips(aq_qt *c, int32_t *cnt, const int32_t *tl, int32_t nl) {
  aq_mesh2d *m = c->m;
  for (int32_t i = 0; i < nl; i++) {
    int32_t r = tl[i];
    if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2) continue;
    int32_t x = r, dom = m->elem_domain[r];
    for (int attempt = 0; attempt < AQ_QUAD_FLIP_ATTEMPTS && x >= 0 && c->mate[x] < 0; attempt++) {
      int j = (attempt + (int)(x % 3)) % 3;
      if (!c->open[3 * x + j]) continue;
      int32_t n = c->nbr[3 * x + j];
      int split_tip = 0;
      if (c->mate[n] < 0 || !flip_pair(c, n, &split_tip)) continue;
      /* the edge of x now belongs to one of the two new triangles */
      int32_t t1 = c->nbr[3 * x + j], t2 = c->mate[t1];
      /* undone rather than refused: the flip and its undo leave the same
       * marks as main's undone flips, so no other mesh changes */
      if (split_tip || aq_qt_pair_quality(c, x, j) <= AQ_QUAD_INVALID) {
        flip_pair(c, t1, NULL); /* undo */
        continue;
      }
      c->mate[t1] = x;
      c->mate[x] = t1;
      c->mate[t2] = -1;
      c->moves[dom]++;
      x = t2;
      if (combine_here(c, x)) {
        cnt[dom] -= 2;
        break;
      }
      int32_t endn = -1;
      int dummy;
      int32_t y = alt_bfs(c, x, 0, AQ_QUAD_QMIN_VALID, &endn, &dummy, attempt);
      if (y < 0) continue;
      pair_along(c, cnt, dom, y, endn);
      break;
    }
  }
}

/* Round 3: residuals whose search failed (alternating paths through odd
 * cycles are missed by a plain BFS): retry from the others' new
 * positions with other neighbour orders, up to AQ_QUAD_RETRY_ROUNDS
 * (the driver's loop; this is one round in one domain: the residuals
 * tried counted in *left, those paired in *fixed). */
static void pair_retry(aq_qt *c, int32_t *cnt, const int32_t *tl, int32_t nl, int round, int32_t *left,
                       int32_t *fixed) {
  aq_mesh2d *m = c->m;
  for (int32_t i = 0; i < nl; i++) {
    int32_t r = tl[i];
    if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2) continue;
    (*left)++;
    if (combine_here(c, r)) {
      cnt[m->elem_domain[r]] -= 2;
      (*fixed)++;
      continue;
    }
    int32_t endn = -1;
    int dummy;
    int32_t y = alt_bfs(c, r, 0, round % 2 ? AQ_QUAD_QMIN_VALID : AQ_QUAD_QMIN, &endn, &dummy, round);
    if (y < 0) continue;
    pair_along(c, cnt, m->elem_domain[r], y, endn);
    (*fixed)++;
  }
}

/* Round 4, last resort: allow quads with a straight corner at a boundary
 * node (the clean-up's diagonal swaps repair them). */
static void pair_any(aq_qt *c, int32_t *cnt, const int32_t *tl, int32_t nl) {
  aq_mesh2d *m = c->m;
  for (int32_t i = 0; i < nl; i++) {
    int32_t r = tl[i];
    if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2) continue;
    int32_t endn = -1;
    int dummy;
    int32_t y = alt_bfs(c, r, 0, AQ_QUAD_QMIN_ANY, &endn, &dummy, 0);
    if (y < 0) continue;
    pair_along(c, cnt, m->elem_domain[r], y, endn);
  }
}

/* Round 5: still unpaired, with other residuals in the domain: the
 * mixed-mesh stage joins two by a path of quads (a node per quad), or,
 * when they are far apart, converts each alone with a template on an
 * outer edge.  A residual with no other within AQ_QUAD_FAR_HOPS moves
 * next to an outer edge where the template works (if it can without poor
 * pairs). */
static void move_far_to_outer(aq_qt *c, const int32_t *cnt, const int32_t *tl, int32_t nl) {
  aq_mesh2d *m = c->m;
  for (int32_t i = 0; i < nl; i++) {
    int32_t r = tl[i];
    if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2 || residual_within(c, r, AQ_QUAD_FAR_HOPS))
      continue;
    int32_t endn = -1;
    int j = -1;
    int32_t y = alt_bfs(c, r, 1, AQ_QUAD_QMIN, &endn, &j, 0);
    if (y < 0 || y == r) continue;
    c->mate[y] = -1;
    c->moves[m->elem_domain[r]] += apply_path(c, y);
  }
}

/* The domains side by side (aq_par.h): every round looks at a domain's
 * residuals in their order, and a residual's searches, walks and flips
 * follow open edges only, which never leave its domain; so a domain's
 * rounds read and change only its own triangles' pairs, stamps, BFS
 * links and cached qualities, and the rounds of the domains can run at
 * once.  What they share has a copy per worker (the BFS queue, the stamp
 * counter, synchronised between rounds, and the trial node past the
 * last node); the one change a domain makes to another's triangles, a
 * flip's link across an interface edge and the cached quality there, is
 * left to aq_qt_relink_interfaces after the run (aq_qt.par).  The result
 * is the one of the plain order bit for bit, whatever the thread count.
 * The stages: 0 rounds 1 and 2, 1 one round of round 3, 2 rounds 4
 * and 5. */
typedef struct rs_job {
  aq_qt *w;              /* [workers] copies of the pairing state       */
  int32_t *cnt;          /* [domains + 1] residuals per domain          */
  const int32_t *tl;     /* triangles by domain: tl[ts[d] .. ts[d + 1]) */
  const int32_t *ts;
  int stage, round;
  int32_t *left, *fixed; /* [domains] stage 1's counts                  */
} rs_job;

static void rs_unit(void *arg, int32_t d, int worker) {
  rs_job *j = arg;
  aq_qt *c = &j->w[worker];
  const int32_t *tl = j->tl + j->ts[d];
  int32_t nl = j->ts[d + 1] - j->ts[d];
  if (j->stage == 0) {
    pair_nearby(c, j->cnt, tl, nl);
    pair_by_flips(c, j->cnt, tl, nl);
  } else if (j->stage == 1) {
    pair_retry(c, j->cnt, tl, nl, j->round, &j->left[d], &j->fixed[d]);
  } else {
    pair_any(c, j->cnt, tl, nl);
    move_far_to_outer(c, j->cnt, tl, nl);
  }
}

/* One stage for every domain (order: the domains, largest first), the
 * workers' stamp counters starting from c's and c's the largest after. */
static void rs_stage(rs_job *j, aq_qt *c, int workers, int32_t nd, const int32_t *order) {
  for (int w = 0; w < workers; w++) j->w[w].cur = c->cur;
  aq_par_for(workers, nd, order, rs_unit, j);
  for (int w = 0; w < workers; w++)
    if (j->w[w].cur > c->cur) c->cur = j->w[w].cur;
}

/* Triangles by domain (ascending in each) into tl and ts[0 .. nd], and
 * the domains by size, largest first, into order. */
static void by_domain(const aq_qt *c, int32_t nd, int32_t *tl, int32_t *ts, int32_t *order) {
  const int32_t *dom = c->m->elem_domain;
  memset(ts, 0, sizeof(int32_t) * ((size_t)nd + 1));
  for (int32_t t = 0; t < c->nt; t++) ts[dom[t] + 1]++;
  for (int32_t d = 0; d < nd; d++) {
    int32_t k = d;
    for (; k > 0 && ts[order[k - 1] + 1] < ts[d + 1]; k--) order[k] = order[k - 1];
    order[k] = d;
  }
  for (int32_t d = 0; d < nd; d++) ts[d + 1] += ts[d];
  for (int32_t t = 0; t < c->nt; t++) tl[ts[dom[t]]++] = t;
  for (int32_t d = nd; d > 0; d--) ts[d] = ts[d - 1];
  ts[0] = 0;
}

aq_status aq_quad_residual_move(aq_qt *c) {
  aq_mesh2d *m = c->m;
  int32_t nd = m->ndomains > 0 ? m->ndomains : 1;
  for (int32_t t = 0; t < c->nt; t++)
    if (m->elem_domain[t] >= nd) nd = m->elem_domain[t] + 1;
  int workers = c->threads < nd ? c->threads : (int)nd;
  if (workers < 1 || m->nnodes + workers > m->cap_nodes) workers = 1; /* (a trial node each) */
  /* residuals per domain: a domain's last residual is not searched for a
   * partner (it goes to an outer edge) */
  int32_t *cnt = calloc((size_t)nd + 1, sizeof *cnt);
  int32_t *ts = calloc((size_t)nd + 1, sizeof *ts), *order = calloc((size_t)nd, sizeof *order);
  int32_t *left = calloc((size_t)nd, sizeof *left), *fixed = calloc((size_t)nd, sizeof *fixed);
  int32_t *tl = aq_big_alloc(sizeof(int32_t) * ((size_t)c->nt + 1));
  uint8_t *flipped = aq_big_calloc((size_t)c->nt + 1, 1);
  aq_qt *w = calloc((size_t)workers, sizeof *w);
  aq_status s = cnt && ts && order && left && fixed && tl && flipped && w ? AQ_OK : AQ_ERR_NOMEM;
  for (int k = 0; s == AQ_OK && k < workers; k++) {
    w[k] = *c;
    w[k].par = 1;
    w[k].trial = k;
    w[k].flipped = flipped;
    if (k > 0 && !(w[k].queue = aq_big_alloc(sizeof(int32_t) * ((size_t)c->nt + 1)))) s = AQ_ERR_NOMEM;
  }
  if (s == AQ_OK) {
    for (int32_t t = 0; t < c->nt; t++)
      if (c->mate[t] < 0) cnt[m->elem_domain[t]]++;
    by_domain(c, nd, tl, ts, order);
    rs_job j = {w, cnt, tl, ts, 0, 0, left, fixed};
    rs_stage(&j, c, workers, nd, order);
    j.stage = 1;
    for (j.round = 1; j.round < AQ_QUAD_RETRY_ROUNDS; j.round++) {
      memset(left, 0, sizeof(int32_t) * (size_t)nd);
      memset(fixed, 0, sizeof(int32_t) * (size_t)nd);
      rs_stage(&j, c, workers, nd, order);
      int32_t nleft = 0, nfixed = 0;
      for (int32_t d = 0; d < nd; d++) {
        nleft += left[d];
        nfixed += fixed[d];
      }
      if (nfixed == 0 || nleft == nfixed) break;
    }
    j.stage = 2;
    rs_stage(&j, c, workers, nd, order);
    c->flipped = flipped;
    s = aq_qt_relink_interfaces(c);
    c->flipped = NULL;
  }
  for (int k = 1; w && k < workers; k++) free(w[k].queue);
  free(w);
  free(flipped);
  free(tl);
  free(fixed);
  free(left);
  free(order);
  free(ts);
  free(cnt);
  return s;
}

int32_t aq_quad_residual_to_outer(aq_qt *c, int32_t r, int *edge) {
  for (int pass = 0; pass < 3; pass++) {
    int32_t endn;
    int j = -1;
    int32_t y = alt_bfs(c, r, pass == 2 ? 2 : 1, pass == 0 ? AQ_QUAD_QMIN : AQ_QUAD_QMIN_VALID, &endn, &j, 0);
    if (y < 0) continue;
    c->mate[y] = -1;
    c->moves[c->m->elem_domain[r]] += apply_path(c, y);
    *edge = j;
    return y;
  }
  return -1;
}
