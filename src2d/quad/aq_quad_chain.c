/* aq_quad_chain.c -- the chain of slivers around a pinch, paired as a
 * ladder.
 *
 * Where a strip narrows to nothing away from a tip (a model point almost
 * on the edge across: tests/data/models/thin_strip_pinch.aqm, 2.6e-7 m
 * under a 0.5 m strip; aq_quad_pinch.c gives the point a node across),
 * the triangles there are slivers, each with one boundary or interface
 * edge, every node on the boundary, one after another across their other
 * edges.  Paired by the advancing front, such a zigzag becomes quads with
 * corners near 0 and 180 degrees (a pair's crossing edges slant by half
 * a spacing over a width far under it), which no smoothing opens, and the
 * residual steps join what is left across the strip (three nodes on one
 * side).  So each run of the chain whose neighbours pair into ladder
 * quads (their boundary edges on opposite sides) is paired in order,
 * beginning at the pinch, each rung made to face its partner (one end
 * slid along its straight segment to the foot of the other), and the
 * pairs are sealed against the residual movement's paths.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_chain_internal.h"

typedef struct walk {
  const aq_qt *c;
  const aq_mesh2d *m;
  const aq_boundary *bnd; /* may be NULL */
} walk;

/* The triangle across edge j of t, -1 if none. */
static int32_t nb(const walk *w, int32_t t, int j) { return w->c->nbr[3 * t + j]; }

/* 1 if edge j of triangle t is closed: a boundary or interface edge. */
static int closed(const walk *w, int32_t t, int j) {
  return aq_q_edge_closed(w->m, w->c->bix, t, j, nb(w, t, j));
}

/* 1 if triangle t is positive. */
static int positive(const aq_mesh2d *m, int32_t t) {
  const int32_t *q = m->conn + 4 * t;
  const double *a = m->xy + 2 * q[0], *b = m->xy + 2 * q[1], *d = m->xy + 2 * q[2];
  return (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]) > 0.0;
}


/* 1 if t is a strip triangle (aq_q_strip_tri), its two open edges in e. */
static int strip_tri(const walk *w, int32_t t, int e[2]) {
  return aq_q_strip_tri(w->m, w->c->bix, t, w->c->nbr + 3 * t, NULL, e);
}

/* The chain's neighbour of unpaired strip triangle t other than prev
 * (-1: t is no unpaired strip triangle, or prev is not beside it). */
static int32_t chain_next(const walk *w, int32_t t, int32_t prev) {
  int e[2];
  if (t < 0 || w->c->mate[t] >= 0 || !strip_tri(w, t, e)) return -1;
  int32_t a = nb(w, t, e[0]), b = nb(w, t, e[1]);
  return a == prev ? b : b == prev ? a : -1;
}

/* The chain of unpaired strip triangles through t, in order, into out
 * (room for c->nt); returns its length (0 if t is not in one). */
static int32_t chain_of(const walk *w, int32_t t, int32_t *out) {
  const aq_qt *c = w->c;
  int e[2];
  if (c->mate[t] >= 0 || !strip_tri(w, t, e)) return 0;
  int32_t cur = t, prev = nb(w, t, e[1]), n = 0;
  for (int32_t k = 0; k < c->nt; k++) { /* back to the first */
    int32_t nx = chain_next(w, cur, prev);
    if (nx < 0 || nx == t || chain_next(w, nx, cur) < 0) break;
    prev = cur;
    cur = nx;
  }
  strip_tri(w, cur, e); /* prev: the chain beyond cur, now the side outside it */
  prev = nb(w, cur, e[0]) == prev ? nb(w, cur, e[1]) : nb(w, cur, e[0]);
  for (int32_t nx; n < c->nt; prev = cur, cur = nx) {
    out[n++] = cur;
    nx = chain_next(w, cur, prev);
    if (nx < 0 || nx == out[0] || chain_next(w, nx, cur) < 0) break;
  }
  return n;
}

/* Height of t's apex over its closed edge, as a share of that edge. */
static double chain_flatness(const walk *w, int32_t t) {
  const int32_t *q = w->m->conn + 4 * t;
  int j = 0;
  while (j < 2 && !closed(w, t, j)) j++;
  const double *a = w->m->xy + 2 * q[j], *b = w->m->xy + 2 * q[(j + 1) % 3], *p = w->m->xy + 2 * q[(j + 2) % 3];
  double bx = b[0] - a[0], by = b[1] - a[1], l2 = bx * bx + by * by;
  return l2 > 0.0 ? fabs(bx * (p[1] - a[1]) - by * (p[0] - a[0])) / l2 : 0.0;
}

/* 1 if strip triangles a, b (neighbours) make a ladder quad, their
 * closed edges on opposite sides; q: the quad, r: its two rungs (node
 * pairs r[0]-r[1], r[2]-r[3]). */
static int ladder_pair(const walk *w, int32_t a, int32_t b, int32_t q[4], int32_t r[4]) {
  int k = 0, jb = 0;
  while (k < 3 && nb(w, a, k) != b) k++;
  while (jb < 3 && !closed(w, b, jb)) jb++;
  if (k == 3 || jb == 3) return 0;
  const int32_t *ca = w->m->conn + 4 * a, *cb = w->m->conn + 4 * b;
  int32_t u = ca[k], v = ca[(k + 1) % 3], p = ca[(k + 2) % 3], d = -1;
  for (int j = 0; j < 3; j++)
    if (cb[j] != u && cb[j] != v) d = cb[j];
  /* a's closed edge v-p and b's u-d (rungs p-u, d-v), or a's p-u and b's
   * d-v (rungs v-p, u-d) */
  int av = closed(w, a, (k + 1) % 3), bu = cb[jb] == u || cb[(jb + 1) % 3] == u;
  if (d < 0 || av != bu) return 0;
  q[0] = u, q[1] = d, q[2] = v, q[3] = p;
  if (av) r[0] = p, r[1] = u, r[2] = d, r[3] = v;
  else r[0] = v, r[1] = p, r[2] = u, r[3] = d;
  return 1;
}

/* How boundary node v may slide: 2 on a straight outer segment, 1 on a
 * straight interface (the other domain's triangles follow), else 0. */
static int chain_movable(const walk *w, int32_t v) {
  const aq_mesh2d *m = w->m;
  if (!w->bnd || m->node_kind[v] != AQ_NODE_LINE || m->node_seg[v] < 0) return 0;
  int32_t sg = m->node_seg[v];
  if (w->bnd->seg_curved[sg]) return 0;
  return w->bnd->seg_right[sg] >= 0 ? 1 : 2;
}

/* Rung x-y made to face: the more movable end slides to the foot of the
 * other on its segment (recorded in mv/old, *n of them). */
static void chain_face(const walk *w, aq_mesh2d *m, int32_t x, int32_t y, int32_t *mv, double *old,
                       int32_t *n) {
  if (chain_movable(w, y) > chain_movable(w, x)) {
    int32_t t = x;
    x = y;
    y = t;
  }
  if (!chain_movable(w, x)) return;
  int32_t sg = m->node_seg[x];
  double p0[2], p1[2], *px = m->xy + 2 * x;
  const double *py = m->xy + 2 * y;
  aq_boundary_eval(w->bnd, sg, 0.0, p0);
  aq_boundary_eval(w->bnd, sg, 1.0, p1);
  double dx = p1[0] - p0[0], dy = p1[1] - p0[1], l2 = dx * dx + dy * dy;
  double u = l2 > 0.0 ? ((py[0] - p0[0]) * dx + (py[1] - p0[1]) * dy) / l2 : NAN;
  if (!(u > 0.0 && u < 1.0)) return;
  mv[*n] = x;
  old[3 * *n] = px[0];
  old[3 * *n + 1] = px[1];
  old[3 * *n + 2] = m->node_u[x];
  (*n)++;
  m->node_u[x] = u;
  aq_boundary_eval(w->bnd, sg, u, px);
}

/* 1 if triangle t has node v. */
static int tri_has(const aq_mesh2d *m, int32_t t, int32_t v) {
  const int32_t *q = m->conn + 4 * t;
  return q[0] == v || q[1] == v || q[2] == v;
}

/* 1 if every triangle around node v (from triangle e0) is positive. */
static int fan_positive(const walk *w, int32_t v, int32_t e0) {
  const aq_mesh2d *m = w->m;
  for (int dir = 0; dir < 2; dir++)
    for (int32_t e = e0, steps = 0; e >= 0 && steps <= m->nelems; steps++) {
      const int32_t *q = m->conn + 4 * e;
      int k = 0;
      while (k < 3 && q[k] != v) k++;
      if (k == 3 || !positive(m, e)) return 0;
      e = nb(w, e, dir ? k : (k + 2) % 3);
      if (e == e0) break;
    }
  return 1;
}

/* Chain run (n triangles, every neighbour pair a ladder quad) paired from
 * its first (ph 0) or second (ph 1), each rung made to face (mv/old: the
 * moved nodes); 1 if then every quad is at least AQ_QUAD_CHAIN_SJ and
 * every triangle at a moved node positive, else 0 with every move
 * undone (the last first: a node may have moved twice). */
static int chain_try(const walk *w, aq_mesh2d *m, const int32_t *run, int32_t n, int ph, int32_t *mv,
                     double *old) {
  int32_t nmv = 0, q[4], r[4];
  for (int32_t i = ph; i + 1 < n; i += 2)
    if (ladder_pair(w, run[i], run[i + 1], q, r))
      for (int s = 0; s < 2; s++) chain_face(w, m, r[2 * s], r[2 * s + 1], mv, old, &nmv);
  int ok = 1;
  for (int32_t i = ph; ok && i + 1 < n; i += 2) {
    ok = ladder_pair(w, run[i], run[i + 1], q, r) && aq_q_quad_sj(m->xy, q) >= AQ_QUAD_CHAIN_SJ;
  }
  for (int32_t i = 0; ok && i < nmv; i++)
    for (int32_t j = 0; j < n; j++)
      if (tri_has(m, run[j], mv[i])) {
        ok = fan_positive(w, mv[i], run[j]);
        break;
      }
  for (int32_t i = nmv - 1; !ok && i >= 0; i--) {
    m->xy[2 * mv[i]] = old[3 * i];
    m->xy[2 * mv[i] + 1] = old[3 * i + 1];
    m->node_u[mv[i]] = old[3 * i + 2];
  }
  return ok;
}

/* A run [*lo, *hi] that chain_try refused as a whole, its pinch f at
 * one end: the longest part from that end (halved until it passes, at
 * least AQ_QUAD_CHAIN_MIN) paired instead, *lo, *hi, *ph set to it; 1 if
 * one passed.  (One quad under AQ_QUAD_CHAIN_SJ far along the strip, at
 * a model corner, left the whole run to the front.) */
static int chain_part(const walk *w, aq_mesh2d *m, const int32_t *chain, int32_t *lo, int32_t *hi, int32_t f,
                      int *ph, int32_t *mv, double *old) {
  if (f != *lo && f != *hi) return 0;
  for (int32_t len = (*hi - *lo + 1) / 2 / 2 * 2; len >= AQ_QUAD_CHAIN_MIN && len >= 2; len = len / 2 / 2 * 2) {
    int32_t a = f == *lo ? *lo : *hi - len + 1;
    if (chain_try(w, m, chain + a, len, 0, mv, old)) {
      *lo = a;
      *hi = a + len - 1;
      *ph = 0;
      return 1;
    }
  }
  return 0;
}

/* Every edge of paired triangle t but the one to its mate closed (both
 * sides): the residual movement's paths, which re-pair what they cross,
 * do not enter the ladder (a path through it put the pinch's rung back
 * in the middle of a quad). */
static void seal(aq_qt *c, int32_t t, int32_t mate) {
  for (int j = 0; j < 3; j++) {
    int32_t n = c->nbr[3 * t + j];
    if (n == mate) continue;
    c->open[3 * t + j] = 0;
    for (int k = 0; n >= 0 && k < 3; k++)
      if (c->nbr[3 * n + k] == t) c->open[3 * n + k] = 0;
  }
}

/* The run of chain (n) from position lo whose neighbours all make ladder
 * quads: [lo, *hi]. */
static void ladder_run(const walk *w, const int32_t *chain, int32_t n, int32_t lo, int32_t *hi) {
  int32_t q[4], r[4];
  *hi = lo;
  while (*hi + 1 < n && ladder_pair(w, chain[*hi], chain[*hi + 1], q, r)) (*hi)++;
}

/* The corner node of t if t is an unpaired corner triangle (its nodes
 * the loops', two closed edges: a strip's end and a side), else -1. */
static int32_t corner_left(const walk *w, int32_t t) {
  if (t < 0 || w->c->mate[t] >= 0) return -1;
  return aq_q_corner_tri(w->m, w->c->bix, t, w->c->nbr + 3 * t, NULL);
}

/* The corner triangles beside the pairs of run [lo, hi] (from lo + ph):
 * their one open edge is a paired triangle's, so they are left over;
 * their corner nodes set in *ends (allocated [m->nbnodes] on the first
 * one; ends NULL: not asked). */
static aq_status mark_ends(const walk *w, const int32_t *chain, int32_t lo, int32_t hi, uint8_t **ends) {
  for (int32_t i = lo; ends && i <= hi; i++)
    for (int j = 0; w->c->mate[chain[i]] >= 0 && j < 3; j++) { /* (an odd run's last is not paired) */
      int32_t v = closed(w, chain[i], j) ? -1 : corner_left(w, nb(w, chain[i], j));
      if (v < 0) continue;
      if (!*ends && !(*ends = calloc((size_t)w->m->nbnodes + 1, 1))) return AQ_ERR_NOMEM;
      (*ends)[v] = 1;
    }
  return AQ_OK;
}

aq_status aq_quad_chain_pair(aq_qt *c, int pinch, int32_t *paired, uint8_t **ends) {
  *paired = 0;
  double flat = pinch ? AQ_QUAD_CHAIN_PINCH_NEAR : AQ_QUAD_CHAIN_PINCH;
  walk w = {c, c->m, c->bnd};
  int32_t *chain = NULL, *mv = NULL;
  double *old = NULL;
  uint8_t *seen = NULL; /* triangles of a chain looked at */
  int moved = 0;
  for (int32_t t = 0; t < c->nt; t++) {
    int e[2];
    if ((seen && seen[t]) || c->mate[t] >= 0 || !strip_tri(&w, t, e) ||
        chain_flatness(&w, t) >= flat)
      continue;
    if (!chain) {
      chain = malloc(((size_t)c->nt + 1) * sizeof *chain);
      mv = malloc(((size_t)c->nt + 1) * sizeof *mv);
      old = malloc(((size_t)3 * c->nt + 3) * sizeof *old);
      seen = calloc((size_t)c->nt + 1, 1);
      if (!chain || !mv || !old || !seen) {
        free(chain);
        free(mv);
        free(old);
        free(seen);
        return AQ_ERR_NOMEM;
      }
    }
    int32_t n = chain_of(&w, t, chain);
    for (int32_t i = 0; i < n; i++) seen[chain[i]] = 1;
    for (int32_t lo = 0, hi; lo < n; lo = hi + 1) { /* each run with a sliver */
      ladder_run(&w, chain, n, lo, &hi);
      int32_t f = lo; /* the flattest: the pinch */
      for (int32_t i = lo + 1; i <= hi; i++)
        if (chain_flatness(&w, chain[i]) < chain_flatness(&w, chain[f])) f = i;
      if (chain_flatness(&w, chain[f]) >= flat || hi - lo + 1 < AQ_QUAD_CHAIN_MIN) continue;
      /* an odd run leaves its end away from the pinch to the front: at
       * the pinch's end the pairing must begin, or the rung there (to the
       * node across the pinch) is a quad's diagonal */
      int ph = (hi - lo) % 2 == 0 && f - lo > hi - f;
      if (!chain_try(&w, c->m, chain + lo, hi - lo + 1, ph, mv, old) &&
          !chain_part(&w, c->m, chain, &lo, &hi, f, &ph, mv, old))
        continue;
      for (int32_t i = lo + ph; i + 1 <= hi; i += 2) {
        c->mate[chain[i]] = chain[i + 1];
        c->mate[chain[i + 1]] = chain[i];
        seal(c, chain[i], chain[i + 1]);
        seal(c, chain[i + 1], chain[i]);
        (*paired)++;
      }
      if (mark_ends(&w, chain, lo + ph, hi, ends) != AQ_OK) {
        free(chain);
        free(mv);
        free(old);
        free(seen);
        return AQ_ERR_NOMEM;
      }
      moved = 1;
    }
  }
  if (moved) /* (the pair qualities cached so far saw the old positions) */
    for (size_t i = 0; i < (size_t)3 * c->nt; i++) c->pq[i] = NAN;
  free(chain);
  free(mv);
  free(old);
  free(seen);
  return AQ_OK;
}
