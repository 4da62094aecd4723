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
 * corner are allowed (repaired later).
 *
 * The second half of the file works on the mixed mesh: hexagon plans
 * (chord, centre fan, or two new nodes), the single-residual template on
 * an outer edge, the path split between two residuals, and the repair of
 * quads with a straight boundary corner.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_internal.h"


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

static int merge_poly(const int32_t *p, const int *fp, int np, const int32_t *q,
                      const int *fq, int nq, int32_t a, int32_t b, int32_t *out, int *fout);
struct rm_ctx;
static double hex_plan(const aq_mesh2d *m, const struct rm_ctx *r, const int32_t *p,
                       const int *flat_in, int *chord, int *fan, int *dbl);
static int poly_simple(const int32_t *p, int n);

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
 * The trial node is written past the last node (capacity reserved). */
static double template_quality(const aq_qt *c, int32_t x, int j) {
  aq_mesh2d *m = c->m;
  int32_t mv = m->nnodes;
  if (mv >= m->cap_nodes) return 1.0; /* cannot try: accept */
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
    int nn = merge_poly(pt, ft, 4, q, fq, 4, m->conn[4 * x + k], m->conn[4 * x + (k + 1) % 3], p, fp);
    if (nn != 6 || !poly_simple(p, 6)) continue;
    int ch, fa, db;
    double v = hex_plan(m, NULL, p, fp, &ch, &fa, &db);
    if (v > best) best = v;
  }
  return best;
}

/* Flip the diagonal of the quad made of n and its partner (it must be
 * strictly convex); afterwards the two new triangles are each other's
 * partners.  Returns 1 if flipped. */
static int flip_pair(aq_qt *c, int32_t n) {
  aq_mesh2d *m = c->m;
  int32_t np = c->mate[n], q[4];
  pair_quad(c, n, q);
  const double *x = m->xy;
  for (int i = 0; i < 4; i++)
    if (aq_q_corner_sj(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3]) <= 0.05)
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
  /* new triangles: n = (q1, q2, q3), np = (q3, q0, q1) */
  int32_t tri[2] = {n, np};
  int32_t nodes[2][3] = {{q[1], q[2], q[3]}, {q[3], q[0], q[1]}};
  int edges[2][2] = {{1, 2}, {3, 0}}; /* quad edges used as triangle edges 0, 1 */
  for (int s = 0; s < 2; s++) {
    int32_t t = tri[s];
    for (int k = 0; k < 3; k++) m->conn[4 * t + k] = nodes[s][k];
    for (int k = 0; k < 2; k++) {
      int e = edges[s][k];
      c->nbr[3 * t + k] = onb[e];
      c->open[3 * t + k] = oop[e];
      int32_t o = onb[e];
      if (o >= 0) {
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
  return 1;
}

/* 1 if pairing x across edge j would leave a nearly straight or reflex
 * corner at a boundary node (cheap: only such nodes are looked at). */
static int pair_invalid(const aq_qt *c, int32_t x, int j) {
  const int8_t *kind = c->m->node_kind;
  int32_t n = c->nbr[3 * x + j];
  int any = 0;
  for (int k = 0; k < 3; k++)
    if (kind[c->m->conn[4 * x + k]] != AQ_NODE_INTERIOR || kind[c->m->conn[4 * n + k]] != AQ_NODE_INTERIOR)
      any = 1;
  return any && aq_qt_pair_quality(c, x, j) <= AQ_QUAD_INVALID;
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
  int32_t limit = qmin > -1.5 ? 3000 : c->nt + 1;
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
            int32_t e = aq_q_bnd_edge(c->bnd, c->bstart, c->blist, m->nbnodes,
                                      m->conn[4 * x + j], m->conn[4 * x + (j + 1) % 3]);
            outer = e >= 0 && c->bnd->edge_right[e] < 0;
          }
        }
        if (outer && (goal == 2 || template_quality(c, x, j) > 0.2)) {
          *outer_j = j;
          return x;
        }
      }
    }
    for (int jj = 0; jj < 3; jj++) {
      int j = (jj + rot + (int)(x % 3) * (rot > 0)) % 3;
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

void aq_quad_residual_move(aq_qt *c) {
  aq_mesh2d *m = c->m;
  /* residuals per domain: a domain's last residual is not searched for a
   * partner (it goes to an outer edge) */
  int32_t *cnt = calloc((size_t)m->ndomains + 1, sizeof *cnt);
  if (!cnt) return;
  for (int32_t t = 0; t < c->nt; t++)
    if (c->mate[t] < 0) cnt[m->elem_domain[t]]++;
  for (int32_t r = 0; r < c->nt; r++) {
    if (c->mate[r] >= 0) continue;
    int32_t dom = m->elem_domain[r];
    if (cnt[dom] < 2) continue;
    int32_t *mv = &c->moves[dom];
    if (combine_here(c, r)) {
      cnt[dom] -= 2;
      continue;
    }
    int32_t target = nearest_residual(c, r, 4096);
    int32_t x = r;
    if (target >= 0 && greedy_walk(c, &x, target, 256, mv)) {
      cnt[dom] -= 2;
      continue;
    }
    /* systematic search from where the walk stopped */
    for (int pass = 0; pass < 2; pass++) {
      int32_t endn = -1;
      int dummy;
      int32_t y = alt_bfs(c, x, 0, pass == 0 ? AQ_QUAD_QMIN : -2.0, &endn, &dummy, 0);
      if (y < 0) continue;
      c->mate[y] = -1; /* y is re-paired below */
      *mv += apply_path(c, y);
      pair(c, y, endn);
      cnt[dom] -= 2;
      break;
    }
  }
  /* still unpaired: change the graph by flipping the diagonal of a
   * neighbouring quad (the paper's diagonal exchange), then search again */
  for (int32_t r = 0; r < c->nt; r++) {
    if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2) continue;
    int32_t x = r;
    for (int attempt = 0; attempt < 40 && x >= 0 && c->mate[x] < 0; attempt++) {
      int j = (attempt + (int)(x % 3)) % 3;
      if (!c->open[3 * x + j]) continue;
      int32_t n = c->nbr[3 * x + j];
      if (c->mate[n] < 0 || !flip_pair(c, n)) continue;
      /* the edge of x now belongs to one of the two new triangles */
      int32_t t1 = c->nbr[3 * x + j], t2 = c->mate[t1];
      if (aq_qt_pair_quality(c, x, j) <= AQ_QUAD_INVALID) {
        flip_pair(c, t1); /* undo */
        continue;
      }
      c->mate[t1] = x;
      c->mate[x] = t1;
      c->mate[t2] = -1;
      c->moves[m->elem_domain[r]]++;
      x = t2;
      if (combine_here(c, x)) {
        cnt[m->elem_domain[r]] -= 2;
        break;
      }
      int32_t endn = -1;
      int dummy;
      int32_t y = alt_bfs(c, x, 0, -2.0, &endn, &dummy, attempt);
      if (y < 0) continue;
      c->mate[y] = -1;
      c->moves[m->elem_domain[r]] += apply_path(c, y);
      pair(c, y, endn);
      cnt[m->elem_domain[r]] -= 2;
      break;
    }
  }
  /* residuals whose search failed (alternating paths through odd cycles
   * are missed by a plain BFS): retry from the others' new positions with
   * other neighbour orders */
  for (int round = 1; round < 6; round++) {
    int left = 0, fixed = 0;
    for (int32_t r = 0; r < c->nt; r++) {
      if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2) continue;
      left++;
      if (combine_here(c, r)) {
        cnt[m->elem_domain[r]] -= 2;
        fixed++;
        continue;
      }
      int32_t endn = -1;
      int dummy;
      int32_t y = alt_bfs(c, r, 0, round % 2 ? -2.0 : AQ_QUAD_QMIN, &endn, &dummy, round);
      if (y < 0) continue;
      c->mate[y] = -1;
      c->moves[m->elem_domain[r]] += apply_path(c, y);
      pair(c, y, endn);
      cnt[m->elem_domain[r]] -= 2;
      fixed++;
    }
    if (fixed == 0 || left == fixed) break;
  }
  /* last resort: allow quads with a straight corner at a boundary node
   * (the clean-up's diagonal swaps repair them) */
  for (int32_t r = 0; r < c->nt; r++) {
    if (c->mate[r] >= 0 || cnt[m->elem_domain[r]] < 2) continue;
    int32_t endn = -1;
    int dummy;
    int32_t y = alt_bfs(c, r, 0, -10.0, &endn, &dummy, 0);
    if (y < 0) continue;
    c->mate[y] = -1;
    c->moves[m->elem_domain[r]] += apply_path(c, y);
    pair(c, y, endn);
    cnt[m->elem_domain[r]] -= 2;
  }
  free(cnt);
}

int32_t aq_quad_residual_to_outer(aq_qt *c, int32_t r, int *edge) {
  for (int pass = 0; pass < 3; pass++) {
    int32_t endn;
    int j = -1;
    int32_t y = alt_bfs(c, r, pass == 2 ? 2 : 1, pass == 0 ? AQ_QUAD_QMIN : -2.0, &endn, &j, 0);
    if (y < 0) continue;
    c->mate[y] = -1;
    c->moves[c->m->elem_domain[r]] += apply_path(c, y);
    *edge = j;
    return y;
  }
  return -1;
}

/* ======================================================================
 * Mixed-mesh stage: removing the triangles that matching could not pair.
 * ==================================================================== */

typedef struct rm_ctx {
  aq_mesh2d *m;
  const aq_boundary *bnd;
  int32_t *bstart, *blist;
  int32_t *nbr;   /* [4 nelems] */
  int32_t *stamp, *prev, *queue;
  int32_t cur, cap;
  /* node -> elements at the last refresh (nn0 nodes, ne0 elements), and
   * the elements rewritten since (dirty); for edge look-ups */
  int32_t *estart, *elist, nn0, ne0;
  int32_t *dirty, ndirty, capdirty;
} rm_ctx;

static int nverts(const aq_mesh2d *m, int32_t e) { return m->conn[4 * e + 3] < 0 ? 3 : 4; }

/* Edge j of element e may be crossed (same domain, not a boundary edge). */
static int rm_open(const rm_ctx *r, int32_t e, int j) {
  int32_t n = r->nbr[4 * e + j];
  if (n < 0 || r->m->elem_domain[n] != r->m->elem_domain[e]) return 0;
  int k = nverts(r->m, e);
  int32_t a = r->m->conn[4 * e + j], b = r->m->conn[4 * e + (j + 1) % k];
  return aq_q_bnd_edge(r->bnd, r->bstart, r->blist, r->m->nbnodes, a, b) < 0;
}

/* Outer edge: no neighbour and (with a boundary) an edge with no domain on
 * its right. Returns the boundary edge index, -2 without bnd, -1 if not. */
static int32_t rm_outer(const rm_ctx *r, int32_t e, int j) {
  if (r->nbr[4 * e + j] >= 0) return -1;
  if (!r->bnd) return -2;
  int k = nverts(r->m, e);
  int32_t be = aq_q_bnd_edge(r->bnd, r->bstart, r->blist, r->m->nbnodes,
                             r->m->conn[4 * e + j], r->m->conn[4 * e + (j + 1) % k]);
  return (be >= 0 && r->bnd->edge_right[be] < 0) ? be : -1;
}

static aq_status rm_refresh(rm_ctx *r) {
  free(r->nbr);
  r->nbr = NULL;
  aq_status s = aq_q_adjacency(r->m, &r->nbr);
  if (s != AQ_OK) return s;
  const aq_mesh2d *m = r->m;
  free(r->estart);
  free(r->elist);
  r->nn0 = m->nnodes;
  r->ne0 = m->nelems;
  r->ndirty = 0;
  r->estart = calloc((size_t)m->nnodes + 2, sizeof *r->estart);
  r->elist = malloc((4 * (size_t)m->nelems + 1) * sizeof *r->elist);
  if (!r->estart || !r->elist) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++)
      if (m->conn[4 * e + j] >= 0) r->estart[m->conn[4 * e + j] + 2]++;
  for (int32_t v = 0; v < m->nnodes; v++) r->estart[v + 2] += r->estart[v + 1];
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < 4; j++)
      if (m->conn[4 * e + j] >= 0) r->elist[r->estart[m->conn[4 * e + j] + 1]++] = e;
  if (r->m->nelems > r->cap) {
    int32_t cap = r->m->nelems * 2 + 16;
    free(r->stamp);
    free(r->prev);
    free(r->queue);
    r->stamp = calloc((size_t)cap, sizeof *r->stamp);
    r->prev = malloc((size_t)cap * sizeof *r->prev);
    r->queue = malloc((size_t)cap * sizeof *r->queue);
    if (!r->stamp || !r->prev || !r->queue) return AQ_ERR_NOMEM;
    r->cap = cap;
    r->cur = 0;
  }
  return AQ_OK;
}

static aq_status add_node(aq_mesh2d *m, const double xy[2], int kind, int32_t seg,
                          double u, double spacing, int32_t *out) {
  if (m->nnodes + 1 > m->cap_nodes) {
    aq_status s = aq_mesh2d_reserve(m, m->cap_nodes * 2 + 16, m->cap_elems);
    if (s != AQ_OK) return s;
  }
  int32_t v = m->nnodes++;
  m->xy[2 * v] = xy[0];
  m->xy[2 * v + 1] = xy[1];
  m->node_kind[v] = (int8_t)kind;
  m->node_seg[v] = seg;
  m->node_u[v] = u;
  m->spacing[v] = spacing;
  *out = v;
  return AQ_OK;
}

static aq_status add_elem(aq_mesh2d *m, int32_t dom, const int32_t q[4], int32_t replace) {
  int32_t e = replace;
  if (e < 0) {
    if (m->nelems + 1 > m->cap_elems) {
      aq_status s = aq_mesh2d_reserve(m, m->cap_nodes, m->cap_elems * 2 + 16);
      if (s != AQ_OK) return s;
    }
    e = m->nelems++;
  }
  memcpy(m->conn + 4 * e, q, 4 * sizeof *q);
  m->elem_domain[e] = dom;
  return AQ_OK;
}

/* Polygon of element e with new nodes mid[j] (-1: none) inserted on its
 * edges; flat[i] = 1 for an inserted node.  Returns the node count. */
static int elem_poly(const aq_mesh2d *m, int32_t e, const int32_t mid[4], int32_t *poly,
                     int *flat) {
  int k = nverts(m, e), np = 0;
  for (int j = 0; j < k; j++) {
    poly[np] = m->conn[4 * e + j];
    flat[np++] = 0;
    if (mid[j] >= 0) {
      poly[np] = mid[j];
      flat[np++] = 1;
    }
  }
  return np;
}

/* 1 if the n nodes of polygon p are all different. */
static int poly_simple(const int32_t *p, int n) {
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      if (p[a] == p[b]) return 0;
  return 1;
}

/* Union of two CCW polygons that share the edge a-b (a->b in P, b->a in
 * Q).  Returns the node count of out, 0 if the edge is not found. */
static int merge_poly(const int32_t *p, const int *fp, int np, const int32_t *q,
                      const int *fq, int nq, int32_t a, int32_t b, int32_t *out, int *fout) {
  int ia = -1, ib = -1, n = 0;
  for (int i = 0; i < np; i++)
    if (p[i] == a && p[(i + 1) % np] == b) ia = i;
  for (int i = 0; i < nq; i++)
    if (q[i] == b && q[(i + 1) % nq] == a) ib = i;
  if (ia < 0 || ib < 0) return 0;
  for (int i = 0; i < np; i++) { /* b ... a around P */
    int t = (ia + 1 + i) % np;
    out[n] = p[t];
    fout[n++] = fp[t];
  }
  for (int i = 2; i < nq; i++) { /* after a, before b around Q */
    int t = (ib + i) % nq;
    out[n] = q[t];
    fout[n++] = fq[t];
  }
  return n;
}

static double poly_quad_sj(const aq_mesh2d *m, int32_t a, int32_t b, int32_t c, int32_t d) {
  const double *x = m->xy;
  return aq_quad_scaled_jacobian(x + 2 * a, x + 2 * b, x + 2 * c, x + 2 * d);
}

/* 1 if nodes a and b are joined by an edge of some element (a scan of
 * the whole mesh: used only for the rare hexagon splits). */
static int elem_has_edge(const aq_mesh2d *m, int32_t e, int32_t a, int32_t b) {
  const int32_t *q = m->conn + 4 * e;
  int k = q[3] < 0 ? 3 : 4;
  if (q[0] < 0) return 0;
  for (int j = 0; j < k; j++) {
    int32_t u = q[j], v = q[(j + 1) % k];
    if ((u == a && v == b) || (u == b && v == a)) return 1;
  }
  return 0;
}

static int nodes_joined(const aq_mesh2d *m, const rm_ctx *r, int32_t a, int32_t b) {
  if (!r || !r->estart || r->ndirty < 0) {
    for (int32_t e = 0; e < m->nelems; e++)
      if (elem_has_edge(m, e, a, b)) return 1;
    return 0;
  }
  /* elements at a when the index was built, elements added or rewritten
   * since */
  if (a < r->nn0)
    for (int32_t i = r->estart[a]; i < r->estart[a + 1]; i++)
      if (elem_has_edge(m, r->elist[i], a, b)) return 1;
  for (int32_t e = r->ne0; e < m->nelems; e++)
    if (elem_has_edge(m, e, a, b)) return 1;
  for (int32_t i = 0; i < r->ndirty; i++)
    if (elem_has_edge(m, r->dirty[i], a, b)) return 1;
  return 0;
}

/* Positions of the two new nodes of the double template (flats at
 * polygon positions i and i+1). */
static void dbl_nodes(const double *x, const int32_t *p, int i, double g1[2], double g2[2]) {
  const double *a = x + 2 * p[i], *b = x + 2 * p[(i + 1) % 6];
  const double *c = x + 2 * p[(i + 3) % 6], *d = x + 2 * p[(i + 4) % 6];
  for (int l = 0; l < 2; l++) {
    g1[l] = 0.5 * a[l] + 0.25 * (c[l] + d[l]);
    g2[l] = 0.5 * b[l] + 0.25 * (c[l] + d[l]);
  }
}

/* Plan for splitting hexagon p: *chord = i for the chord (i, i+3), or
 * -1 and *fan = parity of the spoke ends for a centre fan.  A node marked
 * flat, or whose polygon angle is nearly straight, must end the chord or
 * a spoke.  Returns the worst scaled Jacobian of the result (-INFINITY
 * if no plan exists). */
static double hex_plan(const aq_mesh2d *m, const rm_ctx *r, const int32_t *p,
                       const int *flat_in, int *chord, int *fan, int *dbl) {
  const double *x = m->xy;
  int flat[6];
  for (int k = 0; k < 6; k++) {
    const double *a = x + 2 * p[(k + 5) % 6], *b = x + 2 * p[k], *c = x + 2 * p[(k + 1) % 6];
    double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
    double ang = atan2(ux * vy - uy * vx, ux * vx + uy * vy); /* interior angle */
    if (ang < 0) ang += 6.283185307179586;
    flat[k] = flat_in[k] || ang > 2.96; /* about 170 degrees */
  }
  double bq = -INFINITY;
  *chord = -1;
  *fan = -1;
  *dbl = -1;
  for (int i = 0; i < 3; i++) {
    int ok = 1;
    for (int k = 0; k < 6; k++)
      if (flat[k] && k != i && k != i + 3) ok = 0;
    if (!ok || nodes_joined(m, r, p[i], p[i + 3])) continue;
    double q0 = poly_quad_sj(m, p[i], p[i + 1], p[i + 2], p[i + 3]);
    double q1 = poly_quad_sj(m, p[i + 3], p[(i + 4) % 6], p[(i + 5) % 6], p[i]);
    double q = q0 < q1 ? q0 : q1;
    if (q > bq) {
      bq = q;
      *chord = i;
    }
  }
  double g[2] = {0, 0};
  for (int i = 0; i < 6; i++) {
    g[0] += x[2 * p[i]] / 6.0;
    g[1] += x[2 * p[i] + 1] / 6.0;
  }
  for (int st = 0; st < 2; st++) {
    int ok = 1;
    for (int k = 0; k < 6; k++)
      if (flat[k] && (k % 2) != st) ok = 0;
    if (!ok) continue;
    double q = INFINITY;
    for (int i = 0; i < 6; i += 2) {
      double v = aq_quad_scaled_jacobian(g, x + 2 * p[(st + i) % 6], x + 2 * p[(st + i + 1) % 6],
                                         x + 2 * p[(st + i + 2) % 6]);
      if (v < q) q = v;
    }
    /* a fan adds a node: prefer a chord unless it is much worse */
    if (q - 0.1 > bq) {
      bq = q - 0.1;
      *chord = -1;
      *fan = st;
    }
  }
  /* two new nodes: flats at i, i+1 (and nowhere else) */
  for (int i = 0; i < 6; i++) {
    int ok = 1;
    for (int k = 0; k < 6; k++)
      if (flat[k] && k != i && k != (i + 1) % 6) ok = 0;
    if (!ok) continue;
    double g1[2], g2[2];
    dbl_nodes(x, p, i, g1, g2);
    const double *P[6];
    for (int k = 0; k < 6; k++) P[k] = x + 2 * p[(i + k) % 6];
    /* P[0] = first flat; quads (P5,P0,g1,P4) (P0,P1,g2,g1) (P1,P2,P3,g2) (g1,g2,P3,P4) */
    double q = aq_quad_scaled_jacobian(P[5], P[0], g1, P[4]);
    double v = aq_quad_scaled_jacobian(P[0], P[1], g2, g1);
    if (v < q) q = v;
    v = aq_quad_scaled_jacobian(P[1], P[2], P[3], g2);
    if (v < q) q = v;
    v = aq_quad_scaled_jacobian(g1, g2, P[3], P[4]);
    if (v < q) q = v;
    if (q - 0.2 > bq) {
      bq = q - 0.2;
      *chord = -1;
      *fan = -1;
      *dbl = i;
    }
  }
  return bq;
}

/* Split hexagon p into quads of domain dom by its plan (hex_plan); the
 * first quad goes to element `replace`. */
/* Element e (an old slot) is rewritten: the edge index must look at it
 * (on allocation failure the index is dropped: full scans). */
static void mark_dirty(rm_ctx *r, int32_t e) {
  if (!r || r->ndirty < 0 || e < 0 || e >= r->ne0) return;
  if (r->ndirty == r->capdirty) {
    int32_t cap = 2 * r->capdirty + 64;
    int32_t *d = realloc(r->dirty, (size_t)cap * sizeof *d);
    if (!d) {
      r->ndirty = -1;
      return;
    }
    r->dirty = d;
    r->capdirty = cap;
  }
  r->dirty[r->ndirty++] = e;
}

static aq_status split_hex(aq_mesh2d *m, rm_ctx *r, int32_t dom, const int32_t *p,
                           const int *flat, int32_t replace, int32_t *added) {
  int best, fan, dbl;
  aq_status s;
  mark_dirty(r, replace);
  double bq = hex_plan(m, r, p, flat, &best, &fan, &dbl);
  if (dbl >= 0) {
    double g1[2], g2[2];
    int32_t v1, v2;
    dbl_nodes(m->xy, p, dbl, g1, g2);
    double sp = m->spacing[p[dbl]];
    s = add_node(m, g1, AQ_NODE_INTERIOR, -1, 0.0, sp, &v1);
    if (s == AQ_OK) s = add_node(m, g2, AQ_NODE_INTERIOR, -1, 0.0, sp, &v2);
    if (s != AQ_OK) return s;
    *added += 2;
    int32_t P[6];
    for (int k = 0; k < 6; k++) P[k] = p[(dbl + k) % 6];
    int32_t q0[4] = {P[5], P[0], v1, P[4]}, q1[4] = {P[0], P[1], v2, v1};
    int32_t q2[4] = {P[1], P[2], P[3], v2}, q3[4] = {v1, v2, P[3], P[4]};
    s = add_elem(m, dom, q0, replace);
    if (s == AQ_OK) s = add_elem(m, dom, q1, -1);
    if (s == AQ_OK) s = add_elem(m, dom, q2, -1);
    if (s == AQ_OK) s = add_elem(m, dom, q3, -1);
    return s;
  }
  if (best < 0 && fan < 0) {
    /* no clean plan: the chord through the first marked node (smoothing
     * has to repair it) */
    best = 0;
    for (int k = 0; k < 6; k++)
      if (flat[k]) best = k % 3;
  }
  (void)bq;
  if (best >= 0) {
    int32_t q0[4] = {p[best], p[best + 1], p[best + 2], p[best + 3]};
    int32_t q1[4] = {p[best + 3], p[(best + 4) % 6], p[(best + 5) % 6], p[best]};
    s = add_elem(m, dom, q0, replace);
    if (s == AQ_OK) s = add_elem(m, dom, q1, -1);
    return s;
  }
  double g[2] = {0, 0}, sp = 0;
  for (int i = 0; i < 6; i++) {
    g[0] += m->xy[2 * p[i]] / 6.0;
    g[1] += m->xy[2 * p[i] + 1] / 6.0;
    sp += m->spacing[p[i]] / 6.0;
  }
  int32_t gv;
  s = add_node(m, g, AQ_NODE_INTERIOR, -1, 0.0, sp, &gv);
  if (s != AQ_OK) return s;
  (*added)++;
  for (int i = 0; i < 6; i += 2) {
    int32_t q[4] = {gv, p[(fan + i) % 6], p[(fan + i + 1) % 6], p[(fan + i + 2) % 6]};
    s = add_elem(m, dom, q, i == 0 ? replace : -1);
    if (s != AQ_OK) return s;
  }
  return AQ_OK;
}

/* Drop elements marked dead (conn[4e] == -2) (aq_quad_internal.h). */
void aq_q_compact_elems(aq_mesh2d *m) {
  int32_t ne = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (m->conn[4 * e] == -2) continue;
    if (ne != e) {
      memcpy(m->conn + 4 * ne, m->conn + 4 * e, 4 * sizeof *m->conn);
      m->elem_domain[ne] = m->elem_domain[e];
    }
    ne++;
  }
  m->nelems = ne;
}

double aq_q_node_u_on_seg(const aq_mesh2d *m, const aq_boundary *bnd, int32_t v,
                          int32_t s) {
  if ((m->node_kind[v] == AQ_NODE_LINE || m->node_kind[v] == AQ_NODE_CURVE) &&
      m->node_seg[v] == s)
    return m->node_u[v];
  /* an end node of the segment: try the usual parameter conventions */
  double cand[4] = {0.0, 1.0, 0.0, 0.0};
  int nc = 2;
  if (bnd->seg_node_start && bnd->seg_nodes) {
    double len = 0.0;
    for (int32_t k = bnd->seg_node_start[s]; k + 1 < bnd->seg_node_start[s + 1]; k++) {
      int32_t a = bnd->seg_nodes[k], b = bnd->seg_nodes[k + 1];
      len += hypot(bnd->xy[2 * b] - bnd->xy[2 * a], bnd->xy[2 * b + 1] - bnd->xy[2 * a + 1]);
    }
    cand[nc++] = len;
  }
  double best = cand[0], bd = INFINITY;
  for (int i = 0; i < nc; i++) {
    double p[2];
    aq_boundary_eval(bnd, s, cand[i], p);
    double dd = hypot(p[0] - m->xy[2 * v], p[1] - m->xy[2 * v + 1]);
    if (dd < bd) {
      bd = dd;
      best = cand[i];
    }
  }
  return best;
}

/* Index j of the edge of element e whose neighbour is n. */
static int edge_to(const rm_ctx *r, int32_t e, int32_t n) {
  for (int j = 0; j < nverts(r->m, e); j++)
    if (r->nbr[4 * e + j] == n) return j;
  return -1;
}

/* Hexagon of triangle t (with node mv inserted on edge j) and its quad
 * neighbour across edge k; returns its node count (6) or 0. */
static int tmpl_hex(const rm_ctx *r, int32_t t, int j, int32_t mv, int k, int32_t *p, int *fp) {
  const aq_mesh2d *m = r->m;
  if (k == j || !rm_open(r, t, k)) return 0;
  int32_t qn = r->nbr[4 * t + k];
  if (nverts(m, qn) != 4) return 0;
  int32_t mids[4] = {-1, -1, -1, -1}, none[4] = {-1, -1, -1, -1}, pt[8], pq[8];
  int ft[8], fq[8];
  mids[j] = mv;
  int nt = elem_poly(m, t, mids, pt, ft);
  elem_poly(m, qn, none, pq, fq);
  int n = merge_poly(pt, ft, nt, pq, fq, 4, m->conn[4 * t + k], m->conn[4 * t + (k + 1) % 3], p, fp);
  return poly_simple(p, n) ? n : 0;
}

/* Quality of the template on triangle t, outer edge j; *kbest: the quad
 * neighbour to merge with (-1: none, lone triangle).  The trial node is
 * written just past the last node (capacity must allow it). */
static double tmpl_eval(rm_ctx *r, int32_t t, int j, int *kbest) {
  aq_mesh2d *m = r->m;
  int32_t mv = m->nnodes;
  int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % 3];
  m->xy[2 * mv] = 0.5 * (m->xy[2 * a] + m->xy[2 * b]);
  m->xy[2 * mv + 1] = 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1]);
  double best = -INFINITY;
  *kbest = -1;
  for (int k = 0; k < 3; k++) {
    int32_t p[8];
    int fp[8], ch, fa, db;
    if (tmpl_hex(r, t, j, mv, k, p, fp) != 6) continue;
    double q = hex_plan(m, r, p, fp, &ch, &fa, &db);
    if (q > best || *kbest < 0) {
      best = q;
      *kbest = k;
    }
  }
  if (*kbest < 0) {
    int all_outer = 1;
    for (int k = 0; k < 3; k++)
      if (rm_outer(r, t, k) == -1) all_outer = 0;
    if (all_outer) best = 0.5;
  }
  return best;
}

/* New boundary node on outer edge j of t (bnd edge be, -2 without bnd),
 * at the middle of the edge's parameter interval. */
static aq_status add_bnd_mid(rm_ctx *r, int32_t t, int j, int32_t be, int32_t *mv) {
  aq_mesh2d *m = r->m;
  int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % 3];
  double xy[2] = {0.5 * (m->xy[2 * a] + m->xy[2 * b]), 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1])};
  int kind = AQ_NODE_FIXED;
  int32_t seg = -1;
  double u = 0.0;
  if (be >= 0 && r->bnd->edge_seg && r->bnd->edge_seg[be] >= 0) {
    seg = r->bnd->edge_seg[be];
    u = 0.5 * (aq_q_node_u_on_seg(m, r->bnd, a, seg) + aq_q_node_u_on_seg(m, r->bnd, b, seg));
    aq_boundary_eval(r->bnd, seg, u, xy);
    kind = (r->bnd->seg_curved && r->bnd->seg_curved[seg]) ? AQ_NODE_CURVE : AQ_NODE_LINE;
  }
  return add_node(m, xy, kind, seg, u, 0.5 * (m->spacing[a] + m->spacing[b]), mv);
}

/* The single-residual template: triangle t with outer boundary edge j.
 * A node goes on that edge; the triangle and its quad neighbour across
 * edge k then form a hexagon split into quads (tmpl_eval chose k).  A
 * lone triangle (all edges outer) gets a node on each edge and a centre
 * node. */
static aq_status apply_template(rm_ctx *r, int32_t t, int j, int k, int32_t *added) {
  aq_mesh2d *m = r->m;
  int32_t dom = m->elem_domain[t];
  aq_status s;
  if (k < 0) {
    int32_t mids[4] = {-1, -1, -1, -1}, pt[8];
    int ft[8];
    for (int jj = 0; jj < 3; jj++) {
      s = add_bnd_mid(r, t, jj, rm_outer(r, t, jj), &mids[jj]);
      if (s != AQ_OK) return s;
      (*added)++;
    }
    elem_poly(m, t, mids, pt, ft);
    return split_hex(m, r, dom, pt, ft, t, added);
  }
  int32_t mv, p[8];
  int fp[8];
  s = add_bnd_mid(r, t, j, rm_outer(r, t, j), &mv);
  if (s != AQ_OK) return s;
  (*added)++;
  if (tmpl_hex(r, t, j, mv, k, p, fp) != 6) return AQ_ERR_INTERNAL;
  s = split_hex(m, r, dom, p, fp, r->nbr[4 * t + k], added);
  m->conn[4 * t] = -2;
  aq_q_compact_elems(m);
  return s;
}

/* Corner index of quad e at a boundary node whose angle is nearly
 * straight or reflex (it cannot be repaired by smoothing), or -1. */
static int flat_corner(const aq_mesh2d *m, int32_t e) {
  const int32_t *q = m->conn + 4 * e;
  const double *x = m->xy;
  for (int i = 0; i < 4; i++)
    if (m->node_kind[q[i]] != AQ_NODE_INTERIOR &&
        aq_q_corner_sj(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3]) <= 0.1)
      return i;
  return -1;
}

/* Repair quad e with a flat boundary corner k: merged with a quad
 * neighbour into a hexagon (the flat node marked) and split again by the
 * hexagon plans (chord from the flat node, or new interior nodes).
 * *done = 1 if repaired; AQ_ERR_NOMEM on allocation failure. */
static aq_status repair_flat(rm_ctx *r, int32_t e, int k, int *done, int32_t *added) {
  aq_mesh2d *m = r->m;
  *done = 0;
  double best = -INFINITY;
  int bj = -1;
  int32_t bp[8];
  int bf[8];
  for (int j = 0; j < 4; j++) {
    if (!rm_open(r, e, j)) continue;
    int32_t f = r->nbr[4 * e + j];
    if (nverts(m, f) != 4) continue;
    int32_t pe[4], pf[4], p[8];
    int fe[4] = {0, 0, 0, 0}, ff[4] = {0, 0, 0, 0}, fp[8];
    for (int i = 0; i < 4; i++) {
      pe[i] = m->conn[4 * e + i];
      pf[i] = m->conn[4 * f + i];
    }
    fe[k] = 1;
    if (merge_poly(pe, fe, 4, pf, ff, 4, pe[j], pe[(j + 1) & 3], p, fp) != 6 || !poly_simple(p, 6))
      continue;
    int ch, fa, db;
    double q = hex_plan(m, r, p, fp, &ch, &fa, &db);
    if (q > best) {
      best = q;
      bj = j;
      memcpy(bp, p, sizeof p);
      memcpy(bf, fp, sizeof fp);
    }
  }
  if (bj < 0 || best == -INFINITY) return AQ_OK;
  int32_t f = r->nbr[4 * e + bj];
  aq_status s = split_hex(m, r, m->elem_domain[e], bp, bf, f, added);
  m->conn[4 * e] = -2;
  aq_q_compact_elems(m);
  *done = 1;
  return s;
}

/* Shortest path of open edges from triangle t through quads to another
 * triangle of its domain.  The two triangles merge into the first and
 * last quads of the path, a new node goes on every edge between two
 * quads of the path, and each resulting hexagon is split into quads. */
/* Would the path (r->prev chain from end back to t) give simple
 * hexagons?  Checked with placeholder ids for the new nodes; returns the
 * first element of the path that fails, or -1. */
static int32_t path_bad_elem(rm_ctx *r, int32_t t, int32_t end) {
  aq_mesh2d *m = r->m;
  int32_t path[4096], np = 0;
  for (int32_t y = end; y >= 0 && np < 4096; y = r->prev[y]) path[np++] = y;
  if (np >= 4096) return -1;
  int32_t (*mids)[4] = malloc((size_t)np * sizeof *mids);
  if (!mids) return -1;
  for (int32_t i = 0; i < np; i++)
    for (int j = 0; j < 4; j++) mids[i][j] = -1;
  for (int32_t i = 1; i + 2 < np; i++) {
    int j0 = edge_to(r, path[i], path[i + 1]), j1 = -1;
    if (j0 < 0) continue;
    int32_t a = m->conn[4 * path[i] + j0], b = m->conn[4 * path[i] + (j0 + 1) % 4];
    for (int k = 0; k < 4; k++)
      if (m->conn[4 * path[i + 1] + k] == b && m->conn[4 * path[i + 1] + (k + 1) % 4] == a) j1 = k;
    mids[i][j0] = m->nnodes + (int32_t)i;
    if (j1 >= 0) mids[i + 1][j1] = m->nnodes + (int32_t)i;
  }
  int32_t bad = -1;
  for (int32_t i = 1; i + 1 < np && bad < 0; i++) {
    int32_t p[12], pa[8], pb[12];
    int fpv[12], fa[8], fb[12];
    int n = elem_poly(m, path[i], mids[i], p, fpv);
    for (int side = 0; side < 2 && n; side++) {
      int32_t tri = side == 0 ? path[0] : path[np - 1];
      int32_t nb = side == 0 ? path[1] : path[np - 2];
      if (nb != path[i]) continue;
      int j = edge_to(r, tri, path[i]);
      int32_t none[4] = {-1, -1, -1, -1};
      int nt = elem_poly(m, tri, none, pa, fa);
      memcpy(pb, p, sizeof(int32_t) * (size_t)n);
      memcpy(fb, fpv, sizeof(int) * (size_t)n);
      n = j < 0 ? 0 : merge_poly(pa, fa, nt, pb, fb, n, m->conn[4 * tri + j], m->conn[4 * tri + (j + 1) % 3], p, fpv);
    }
    int dup = n != 6;
    for (int a = 0; a < n && !dup; a++)
      for (int b = a + 1; b < n; b++)
        if (p[a] == p[b]) dup = 1;
    if (dup) bad = path[i];
  }
  free(mids);
  return bad;
}

/* Shortest path of open edges from triangle t through quads to another
 * triangle of its domain, avoiding quads whose hexagon would not be
 * simple.  The two triangles merge into the first and last quads of the
 * path, a new node goes on every edge between two quads of the path, and
 * each resulting hexagon is split into quads. */
static aq_status split_path(rm_ctx *r, int32_t t, int *found, int32_t *added) {
  aq_mesh2d *m = r->m;
  int32_t end = -1, nblocked = 0, blocked[16];
  for (int attempt = 0; attempt < 16; attempt++) {
    r->cur++;
    int32_t head = 0, tail = 0;
    end = -1;
    for (int32_t b = 0; b < nblocked; b++) r->stamp[blocked[b]] = r->cur;
    r->queue[tail++] = t;
    r->stamp[t] = r->cur;
    r->prev[t] = -1;
    while (head < tail && end < 0) {
      int32_t x = r->queue[head++];
      int k = nverts(m, x);
      for (int j = 0; j < k && end < 0; j++) {
        if (!rm_open(r, x, j)) continue;
        int32_t n = r->nbr[4 * x + j];
        if (r->stamp[n] == r->cur) continue;
        if (nverts(m, n) == 3 && x == t) continue; /* reached again through a quad */
        r->stamp[n] = r->cur;
        r->prev[n] = x;
        if (nverts(m, n) == 3) end = n;
        else r->queue[tail++] = n;
      }
    }
    if (end < 0) break;
    int32_t bad = path_bad_elem(r, t, end);
    if (bad < 0) break;
    blocked[nblocked++] = bad;
    end = -1;
  }
  *found = end >= 0;
  if (end < 0) return AQ_OK;
  int32_t np = 0;
  for (int32_t y = end; y >= 0; y = r->prev[y]) r->queue[np++] = y;
  int32_t *path = r->queue; /* path[0] = end triangle, path[np-1] = t */
  int32_t dom = m->elem_domain[t];
  int32_t (*mids)[4] = malloc((size_t)np * sizeof *mids);
  if (!mids) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < np; i++)
    for (int j = 0; j < 4; j++) mids[i][j] = -1;
  aq_status s = AQ_OK;
  /* new nodes on the edges between consecutive quads */
  for (int32_t i = 1; i + 2 < np && s == AQ_OK; i++) {
    int32_t e0 = path[i], e1 = path[i + 1];
    int j0 = edge_to(r, e0, e1), j1 = -1;
    int32_t a = j0 < 0 ? -1 : m->conn[4 * e0 + j0], b = j0 < 0 ? -1 : m->conn[4 * e0 + (j0 + 1) % 4];
    for (int k = 0; k < 4; k++) /* the same edge seen from e1 (two quads may share two edges) */
      if (m->conn[4 * e1 + k] == b && m->conn[4 * e1 + (k + 1) % 4] == a) j1 = k;
    if (j0 < 0 || j1 < 0) {
      s = AQ_ERR_INTERNAL;
      break;
    }
    double xy[2] = {0.5 * (m->xy[2 * a] + m->xy[2 * b]), 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1])};
    int32_t v;
    s = add_node(m, xy, AQ_NODE_INTERIOR, -1, 0.0, 0.5 * (m->spacing[a] + m->spacing[b]), &v);
    (*added)++;
    mids[i][j0] = v;
    mids[i + 1][j1] = v;
  }
  /* polygons: the first and last quads absorb their triangles */
  for (int32_t i = 1; i + 1 < np && s == AQ_OK; i++) {
    int32_t p[12], pa[8], pb[8], pc[12];
    int fpv[12], fa[8], fb[8], fc[12];
    int n = elem_poly(m, path[i], mids[i], p, fpv);
    for (int side = 0; side < 2 && s == AQ_OK; side++) {
      int32_t tri = side == 0 ? path[0] : path[np - 1];
      int32_t nb = side == 0 ? path[1] : path[np - 2];
      if (nb != path[i]) continue;
      int j = edge_to(r, tri, path[i]);
      int32_t none[4] = {-1, -1, -1, -1};
      int nt = elem_poly(m, tri, none, pa, fa);
      memcpy(pb, p, sizeof(int32_t) * (size_t)n);
      memcpy(fb, fpv, sizeof(int) * (size_t)n);
      (void)pc;
      (void)fc;
      n = merge_poly(pa, fa, nt, pb, fb, n, m->conn[4 * tri + j], m->conn[4 * tri + (j + 1) % 3], p, fpv);
      if (n == 0) s = AQ_ERR_INTERNAL;
    }
    if (s != AQ_OK) break;
    if (n != 6) {
      s = AQ_ERR_INTERNAL;
      break;
    }
    s = split_hex(m, r, dom, p, fpv, path[i], added);
  }
  if (s == AQ_OK) {
    m->conn[4 * path[0]] = -2;
    m->conn[4 * path[np - 1]] = -2;
    aq_q_compact_elems(m);
  }
  free(mids);
  return s;
}

aq_status aq_quad_remove_triangles(aq_mesh2d *m, const aq_boundary *bnd, int32_t *tpts,
                                   aq_diag *d) {
  rm_ctx r;
  memset(&r, 0, sizeof r);
  r.m = m;
  r.bnd = bnd;
  aq_status s = aq_q_bnd_csr(bnd, &r.bstart, &r.blist);
  if (s == AQ_OK) s = rm_refresh(&r);
  for (int32_t dom = 0; dom < m->ndomains && s == AQ_OK; dom++) {
    int32_t ntri = aq_mesh2d_count_tris(m, dom);
    if (ntri == 0) continue;
    if (ntri % 2) {
      /* odd: one triangle must sit on an outer edge (moved there before);
       * take the best template placement */
      int32_t tt = -1;
      int jj = -1, kk = -1;
      double bq = -INFINITY;
      if (m->nnodes + 1 > m->cap_nodes) s = aq_mesh2d_reserve(m, m->nnodes + 16, m->cap_elems);
      if (s != AQ_OK) break;
      for (int32_t e = 0; e < m->nelems; e++) {
        if (m->elem_domain[e] != dom || nverts(m, e) != 3) continue;
        for (int j = 0; j < 3; j++) {
          if (rm_outer(&r, e, j) == -1) continue;
          int k;
          double q = tmpl_eval(&r, e, j, &k);
          if (tt < 0 || q > bq) {
            bq = q;
            tt = e;
            jj = j;
            kk = k;
          }
        }
      }
      if (tt < 0) {
        s = aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                        "domain %d: an odd number of triangles remains and none "
                        "can reach an outer boundary edge (all its edges are "
                        "interfaces; parity control must make it even)", (int)dom);
        break;
      }
      s = apply_template(&r, tt, jj, kk, &tpts[dom]);
      if (s == AQ_OK) s = rm_refresh(&r);
    }
    for (int32_t e = 0; e < m->nelems && s == AQ_OK; e++) {
      if (m->elem_domain[e] != dom || nverts(m, e) != 3) continue;
      int found = 0;
      s = split_path(&r, e, &found, &tpts[dom]);
      if (s != AQ_OK) break;
      if (!found) {
        s = aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                        "domain %d: a residual triangle is not connected to any "
                        "other residual triangle of its domain", (int)dom);
        break;
      }
      s = rm_refresh(&r);
    }
  }
  /* quads with a straight corner at a boundary node (a last-resort
   * pairing made them): re-split with a neighbour */
  for (int round = 0; round < 3 && s == AQ_OK; round++) {
    int any = 0;
    for (int32_t e = 0; e < m->nelems && s == AQ_OK; e++) {
      if (nverts(m, e) != 4) continue;
      int k = flat_corner(m, e);
      if (k < 0) continue;
      int done = 0;
      int32_t dummy = 0;
      s = repair_flat(&r, e, k, &done, tpts ? &tpts[m->elem_domain[e]] : &dummy);
      if (done) {
        any = 1;
        if (s == AQ_OK) s = rm_refresh(&r);
      }
    }
    if (!any) break;
  }
  free(r.bstart);
  free(r.blist);
  free(r.nbr);
  free(r.stamp);
  free(r.prev);
  free(r.queue);
  free(r.estart);
  free(r.elist);
  free(r.dirty);
  return s;
}
