/* aq_quad_swapseq.c -- short sequences of diagonal swaps that lower the
 * valence cost together where no single swap does (a late clean-up
 * step).
 *
 * Each swap of the clean-up has to lower the valence cost by itself (or
 * walk an extra quad towards the boundary).  On small graded meshes some
 * irregular nodes are left that two or three swaps in a row remove: the
 * first raises the cost, the next ones, each on a quad at a node whose
 * valence the one before changed, bring it below where it started.  This
 * step searches such sequences (depth first, up to AQ_QUAD_SEQ_MAX swaps)
 * from every irregular interior node, and makes the best one found from
 * each node (largest fall of the cost, then best quality) if the quads
 * stay sound once the interior nodes of the changed quads are moved to
 * the mean of their neighbours; those positions are kept.  Nothing is done next to a model point (narrow
 * wedges there have no room, as for the clean-up's walks).  Node and
 * element numbering do not change.
 *
 * The search works on the connectivity in place, undoing each tentative
 * swap: the topology lists are those of the start of the pass, and the
 * quads the tentative swaps changed are looked at besides them.  A pass
 * makes only moves whose quads no earlier move of the pass touched.
 *
 * Domains side by side (aq_par.h): a swap joins two quads of one domain,
 * and a search from a node reads and changes only quads and nodes a few
 * steps from it (AQ_QUAD_SEQ_REACH bounds them).  The searches from nodes
 * farther than that from every interface node are their domain's; two of
 * different domains then touch nothing in common, so they run for every
 * domain at once, and the others alone at their place in the order
 * (aq_par_seq_run): the result is the one of the plain order bit for bit,
 * whatever the thread count.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "aq_par.h"
#include "aq_quad_swapseq_internal.h"

/* (thresholds: aq_quad_tuning.h) */
#define AQ_QUAD_SEQ_NODES (8 * AQ_QUAD_SEQ_MAX) /* nodes of the changed quads */

typedef struct sp_ctx {
  aq_mesh2d *m;
  const aq_boundary *bnd;
  const aq_q_bnd_index *bix;
  const aq_q_topo *t;
  int32_t *val;     /* [nn] quads at the node, kept up to date */
  int8_t *dcost;    /* [2 nn] cost change of the node losing (2v) or gaining (2v + 1)
                     * a quad, kept with val (the searches ask it millions of times) */
  int8_t *ideal;    /* [nn] */
  uint8_t *touched; /* [ne] changed, or next to a change, in this pass */
  uint8_t *again;   /* [nn] nodes of those quads: visited in the next pass */
  uint8_t *changed; /* [ne] connectivity changed in this pass */
  int32_t ch[2 * AQ_QUAD_SEQ_MAX]; /* quads the tentative swaps changed */
  int nch;
  int max_len; /* swaps in a sequence, 1..AQ_QUAD_SEQ_MAX */
} sp_ctx;

static int has_node(const int32_t *q, int32_t v) {
  return q[0] == v || q[1] == v || q[2] == v || q[3] == v;
}

/* Append quad g to out[0..n-1] if it has node v and is not there yet;
 * the new count, -1 if that would pass cap. */
static int add_quad_at(const aq_mesh2d *m, int32_t v, int32_t g, int32_t *out, int n, int cap) {
  if (!has_node(m->conn + 4 * g, v)) return n;
  for (int k = 0; k < n; k++)
    if (out[k] == g) return n;
  if (n == cap) return -1;
  out[n] = g;
  return n + 1;
}

/* Quads at node v now (its list at the start of the pass, checked, plus
 * the changed quads); -1 if more than cap. */
static int quads_at(const sp_ctx *c, int32_t v, int32_t *out, int cap) {
  int n = 0;
  for (int32_t i = c->t->start[v]; i < c->t->end[v] && n >= 0; i++)
    n = add_quad_at(c->m, v, c->t->list[i] >> 2, out, n, cap);
  for (int k = 0; k < c->nch && n >= 0; k++) n = add_quad_at(c->m, v, c->ch[k], out, n, cap);
  return n;
}

static inline int cost(const sp_ctx *c, int32_t v) {
  return aq_q_valence_cost(c->m, v, c->val[v], c->ideal[v]);
}

/* 1 if quads_at(c, v, ...) cannot pass cap: v's list and the changed
 * quads hold at most cap quads together (then a scan of the two in
 * quads_at's order sees what quads_at would return, without building it). */
static inline int few_at(const sp_ctx *c, int32_t v, int cap) {
  return c->t->end[v] - c->t->start[v] + c->nch <= cap;
}

/* The edge l of quad q from w to u (q[l] = w, q[l + 1] = u), -1 if none. */
static inline int directed_edge(const int32_t *q, int32_t w, int32_t u) {
  int lf = -1; /* (the last, as the scans always took) */
  for (int l = 0; l < 4; l++)
    if (q[l] == w && q[(l + 1) & 3] == u) lf = l;
  return lf;
}

/* The quad (not e) with the directed edge (w, u), jf its edge there;
 * -1 if none: the first such quad in quads_at(c, u, ...)'s order (the
 * list's quads, then the changed ones), and -1 too if that would pass
 * AQ_QUAD_SEQ_MAXQ quads. */
static int32_t quad_across(const sp_ctx *c, int32_t e, int32_t u, int32_t w, int *jf) {
  const int32_t *conn = c->m->conn;
  if (few_at(c, u, AQ_QUAD_SEQ_MAXQ)) {
    int32_t n = c->t->end[u] - c->t->start[u];
    for (int32_t k = 0; k < n + c->nch; k++) {
      int32_t g = k < n ? c->t->list[c->t->start[u] + k] >> 2 : c->ch[k - n];
      if (g != e && (*jf = directed_edge(conn + 4 * g, w, u)) >= 0) return g;
    }
    return -1;
  }
  int32_t qs[AQ_QUAD_SEQ_MAXQ];
  int n = quads_at(c, u, qs, AQ_QUAD_SEQ_MAXQ);
  for (int k = 0; k < n; k++)
    if (qs[k] != e && (*jf = directed_edge(conn + 4 * qs[k], w, u)) >= 0) return qs[k];
  return -1;
}

/* 1 if p and r are joined by an edge now (or if that cannot be told). */
static int joined(const sp_ctx *c, int32_t p, int32_t r) {
  if (few_at(c, p, AQ_QUAD_SEQ_MAXQ)) { /* (a quad without p matches nothing) */
    int32_t n = c->t->end[p] - c->t->start[p];
    for (int32_t k = 0; k < n + c->nch; k++) {
      const int32_t *q = c->m->conn + 4 * (k < n ? c->t->list[c->t->start[p] + k] >> 2 : c->ch[k - n]);
      for (int j = 0; j < 4; j++)
        if (q[j] == p && (q[(j + 1) & 3] == r || q[(j + 3) & 3] == r)) return 1;
    }
    return 0;
  }
  int32_t qs[AQ_QUAD_SEQ_MAXQ];
  int n = quads_at(c, p, qs, AQ_QUAD_SEQ_MAXQ);
  if (n < 0) return 1;
  for (int k = 0; k < n; k++) {
    const int32_t *q = c->m->conn + 4 * qs[k];
    for (int j = 0; j < 4; j++)
      if (q[j] == p && (q[(j + 1) & 3] == r || q[(j + 3) & 3] == r)) return 1;
  }
  return 0;
}

/* A tentative swap: quads e and f (saved as they were), the two nodes
 * that lost an edge and the two that gained one. */
typedef struct sp_swap {
  int32_t e, f, save[8], lose[2], gain[2];
} sp_swap;

/* cost change of node v gaining dv (-1 or 1) quads */
static inline int cost_dv(const sp_ctx *c, int32_t v, int dv) {
  return c->dcost[2 * v + (dv > 0)];
}

/* c->dcost of v from its valence now */
static inline void set_dcost(sp_ctx *c, int32_t v) {
  int now = cost(c, v);
  c->dcost[2 * v] = (int8_t)(aq_q_valence_cost(c->m, v, c->val[v] - 1, c->ideal[v]) - now);
  c->dcost[2 * v + 1] = (int8_t)(aq_q_valence_cost(c->m, v, c->val[v] + 1, c->ideal[v]) - now);
}

/* val of u and w one less, of p and r one more (dv = 1; dv = -1 the
 * other way), and their dcost */
static void val_change(sp_ctx *c, int32_t u, int32_t w, int32_t p, int32_t r, int dv) {
  c->val[u] -= dv;
  c->val[w] -= dv;
  c->val[p] += dv;
  c->val[r] += dv;
  set_dcost(c, u);
  set_dcost(c, w);
  set_dcost(c, p);
  set_dcost(c, r);
}

/* 1 if quad g is one the tentative swaps changed */
static inline int is_changed(const sp_ctx *c, int32_t g) {
  for (int k = 0; k < c->nch; k++)
    if (c->ch[k] == g) return 1;
  return 0;
}

/* Swap the edge j of quad e (chord i = 1 or 2 of the hexagon, as in the
 * clean-up) if that is a valid move and its change of the valence cost
 * is below max_d; 1 if made, with *dc that change. */
static int swap_do(sp_ctx *c, int32_t e, int j, int i, int max_d, sp_swap *s, int *dc) {
  aq_mesh2d *m = c->m;
  int32_t *qe = m->conn + 4 * e;
  int32_t u = qe[j], w = qe[(j + 1) & 3];
  int32_t pe = qe[(j + 1 + i) & 3]; /* the end of the chord in e */
  /* the other end of the chord gains one edge too: at best 2 half units */
  int d3 = cost_dv(c, u, -1) + cost_dv(c, w, -1) + cost_dv(c, pe, 1);
  if (d3 - 2 >= max_d) return 0;
  if (aq_q_bnd_edge(c->bix, m->nbnodes, u, w) >= 0) return 0;
  int32_t f = -1;
  int jf = -1;
  int32_t fa = c->t->nbr[4 * e + j];
  if (!is_changed(c, e) && fa >= 0 && !is_changed(c, fa)) {
    /* neither changed: the neighbour of the start of the pass */
    if ((jf = directed_edge(m->conn + 4 * fa, w, u)) >= 0) f = fa;
  } else {
    f = quad_across(c, e, u, w, &jf);
  }
  if (f < 0 || m->elem_domain[f] != m->elem_domain[e]) return 0;
  int32_t *qf = m->conn + 4 * f;
  int32_t h[6];
  if (!aq_q_hexagon(qe, j, qf, jf, h)) return 0;
  int32_t p = h[i], r = h[i + 3];
  if (d3 + cost_dv(c, r, 1) >= max_d || joined(c, p, r)) return 0;
  int before = cost(c, u) + cost(c, w) + cost(c, p) + cost(c, r);
  s->e = e;
  s->f = f;
  memcpy(s->save, qe, 4 * sizeof(int32_t));
  memcpy(s->save + 4, qf, 4 * sizeof(int32_t));
  s->lose[0] = u;
  s->lose[1] = w;
  s->gain[0] = p;
  s->gain[1] = r;
  aq_q_hexagon_split(h, i, qe, qf);
  val_change(c, u, w, p, r, 1);
  *dc = cost(c, u) + cost(c, w) + cost(c, p) + cost(c, r) - before;
  return 1;
}

static void swap_undo(sp_ctx *c, const sp_swap *s) {
  memcpy(c->m->conn + 4 * s->e, s->save, 4 * sizeof(int32_t));
  memcpy(c->m->conn + 4 * s->f, s->save + 4, 4 * sizeof(int32_t));
  val_change(c, s->lose[0], s->lose[1], s->gain[0], s->gain[1], -1);
}

/* The changed quads c->ch judged with the interior nodes of their
 * corners at the mean of their neighbours: the worst sj over every quad
 * at those nodes and the changed quads, -INFINITY if one of them was
 * touched in this pass, a corner at a node that cannot move goes flat,
 * or a changed quad has a model point.  apply: the positions are kept
 * and the quads around marked touched (and their nodes in near).
 * (Not the clean-up's relaxed_q: see there why the two stay apart.) */
static double relaxed(sp_ctx *c, int apply, uint8_t *near) {
  aq_mesh2d *m = c->m;
  int32_t mv[AQ_QUAD_SEQ_NODES];
  int nm = 0;
  for (int k = 0; k < c->nch; k++)
    for (int j = 0; j < 4; j++) {
      int32_t v = m->conn[4 * c->ch[k] + j];
      if (m->node_kind[v] == AQ_NODE_FIXED) return -INFINITY;
      if (m->node_kind[v] != AQ_NODE_INTERIOR) {
        int32_t qs[AQ_QUAD_SEQ_MAXQ]; /* (marked touched if it is made) */
        if (quads_at(c, v, qs, AQ_QUAD_SEQ_MAXQ) < 0) return -INFINITY;
        continue;
      }
      int seen = 0;
      for (int a = 0; a < nm; a++) seen |= mv[a] == v;
      if (!seen) mv[nm++] = v;
    }
  int32_t around[AQ_QUAD_SEQ_NODES][AQ_QUAD_SEQ_MAXQ];
  int na[AQ_QUAD_SEQ_NODES];
  for (int a = 0; a < nm; a++) {
    na[a] = quads_at(c, mv[a], around[a], AQ_QUAD_SEQ_MAXQ);
    if (na[a] < 0) return -INFINITY;
    for (int k = 0; k < na[a]; k++)
      if (c->touched[around[a][k]]) return -INFINITY;
  }
  for (int k = 0; k < c->nch; k++)
    if (c->touched[c->ch[k]]) return -INFINITY;
  double old[2 * AQ_QUAD_SEQ_NODES], np[2 * AQ_QUAD_SEQ_NODES];
  for (int a = 0; a < nm; a++) {
    old[2 * a] = m->xy[2 * mv[a]];
    old[2 * a + 1] = m->xy[2 * mv[a] + 1];
  }
  /* each moved node's edge neighbours, in the order the sweeps add them
   * (the connectivity does not change while they run) */
  int32_t nbv[AQ_QUAD_SEQ_NODES * 8 * AQ_QUAD_SEQ_MAXQ];
  int nb0[AQ_QUAD_SEQ_NODES + 1];
  nb0[0] = 0;
  for (int a = 0; a < nm; a++) {
    int cnt = nb0[a];
    for (int k = 0; k < na[a]; k++) {
      const int32_t *q = m->conn + 4 * around[a][k];
      for (int j = 0; j < 4; j++)
        if (q[j] == mv[a]) {
          nbv[cnt++] = q[(j + 1) & 3];
          nbv[cnt++] = q[(j + 3) & 3];
        }
    }
    nb0[a + 1] = cnt;
  }
  for (int it = 0; it < AQ_QUAD_SEQ_SWEEPS; it++) {
    for (int a = 0; a < nm; a++) {
      double sx = 0.0, sy = 0.0;
      int cnt = nb0[a + 1] - nb0[a];
      for (int b = nb0[a]; b < nb0[a + 1]; b++) {
        sx += m->xy[2 * nbv[b]];
        sy += m->xy[2 * nbv[b] + 1];
      }
      np[2 * a] = cnt ? sx / cnt : old[2 * a];
      np[2 * a + 1] = cnt ? sy / cnt : old[2 * a + 1];
    }
    for (int a = 0; a < nm; a++) {
      m->xy[2 * mv[a]] = np[2 * a];
      m->xy[2 * mv[a] + 1] = np[2 * a + 1];
    }
  }
  double worst = INFINITY, sum = 0.0;
  int nsum = 0;
  for (int k = 0; k < c->nch && worst > -INFINITY; k++) {
    const int32_t *q = m->conn + 4 * c->ch[k];
    double qq = aq_q_quad_sj(m->xy, q);
    worst = aq_q_quad_flat_corner(m, q) >= 0 ? -INFINITY : fmin(worst, qq);
    sum += qq;
    nsum++;
  }
  for (int a = 0; a < nm && worst > -INFINITY; a++)
    for (int k = 0; k < na[a] && worst > -INFINITY; k++) {
      const int32_t *q = m->conn + 4 * around[a][k];
      double qq = aq_q_quad_sj(m->xy, q);
      worst = aq_q_quad_flat_corner(m, q) >= 0 ? -INFINITY : fmin(worst, qq);
      sum += qq;
      nsum++;
    }
  if (nsum && sum < AQ_QUAD_SEQ_MEAN * nsum) worst = -INFINITY;
  if (!apply) {
    for (int a = 0; a < nm; a++) {
      m->xy[2 * mv[a]] = old[2 * a];
      m->xy[2 * mv[a] + 1] = old[2 * a + 1];
    }
    return worst;
  }
  /* touched: every quad at a node of a changed quad (the lists of the
   * start of the pass no longer hold for those nodes, so no later move
   * of this pass may use them), and every quad at a moved node */
  for (int k = 0; k < c->nch; k++)
    for (int j = 0; j < 4; j++) {
      int32_t qs[AQ_QUAD_SEQ_MAXQ];
      int n = quads_at(c, m->conn[4 * c->ch[k] + j], qs, AQ_QUAD_SEQ_MAXQ);
      for (int l = 0; l < n; l++) c->touched[qs[l]] = 1;
      near[m->conn[4 * c->ch[k] + j]] = 1;
    }
  for (int a = 0; a < nm; a++)
    for (int k = 0; k < na[a]; k++) {
      const int32_t *q = m->conn + 4 * around[a][k];
      c->touched[around[a][k]] = 1;
      for (int j = 0; j < 4; j++) near[q[j]] = c->again[q[j]] = 1;
    }
  for (int k = 0; k < c->nch; k++) c->touched[c->ch[k]] = c->changed[c->ch[k]] = 1;
  return worst;
}

/* A sequence of swaps: quad, edge and chord of each (in the order made),
 * the fall of the valence cost and the relaxed quality. */
typedef struct sp_move {
  int n;
  int32_t e[AQ_QUAD_SEQ_MAX];
  int j[AQ_QUAD_SEQ_MAX], i[AQ_QUAD_SEQ_MAX];
  int gain;
  double q;
} sp_move;

/* cur (just made, its cost change dsum < 0) against the best so far */
static void consider(sp_ctx *c, sp_move *best, const sp_move *cur, int gain) {
  if (gain < best->gain) return;
  double q = relaxed(c, 0, NULL);
  if (q < AQ_QUAD_SEQ_SJ) return;
  if (gain > best->gain || q > best->q) {
    *best = *cur;
    best->gain = gain;
    best->q = q;
  }
}

static void add_changed(sp_ctx *c, const sp_swap *s) {
  int32_t g[2] = {s->e, s->f};
  for (int k = 0; k < 2; k++) {
    int seen = 0;
    for (int l = 0; l < c->nch; l++) seen |= c->ch[l] == g[k];
    if (!seen) c->ch[c->nch++] = g[k];
  }
}

/* Depth-first over sequences: the next swap is on a quad at one of the
 * need nodes (the nodes whose valence the swap before changed, or the
 * irregular node the search starts from) and changes the valence of one
 * of them; a sequence is a candidate as soon as its cost has fallen, and
 * goes on while it has not (and one more swap could still win: a swap
 * changes four valences by one, at most 8 half units). */
static void search(sp_ctx *c, sp_move *cur, int dsum, const int32_t *need, int nneed,
                   sp_move *best) {
  /* the swaps that change a need node's valence, each once: on a quad g
   * with need node x at corner k, x ends the edge k (j = k) or the edge
   * before it (j = k - 1), or gains the chord (j = k - 2 with chord 1, k
   * - 3 with chord 2) -- the chord's other end is in the quad across,
   * whose own turn covers it; done[]: the (edge, chord) pairs of each
   * quad already tried */
  int32_t quads[4 * AQ_QUAD_SEQ_MAXQ];
  uint8_t done[4 * AQ_QUAD_SEQ_MAXQ];
  int nq = 0, depth = cur->n, nch = c->nch;
  for (int k = 0; k < nneed; k++) {
    int32_t qs[AQ_QUAD_SEQ_MAXQ];
    int n = quads_at(c, need[k], qs, AQ_QUAD_SEQ_MAXQ);
    for (int l = 0; l < n; l++) {
      int32_t g = qs[l];
      const int32_t *q = c->m->conn + 4 * g;
      int kx = q[0] == need[k] ? 0 : q[1] == need[k] ? 1 : q[2] == need[k] ? 2 : 3;
      int o = 0;
      while (o < nq && quads[o] != g) o++;
      if (o == nq) {
        if (nq == 4 * AQ_QUAD_SEQ_MAXQ) continue;
        quads[nq] = g;
        done[nq++] = 0;
      }
      static const int js[6] = {0, 0, 3, 3, 2, 1}, is[6] = {1, 2, 1, 2, 1, 2};
      /* the cost changes of g's corners losing (dm) or gaining (dp) a
       * quad, for swap_do's first test made here: most swaps fail it,
       * and the valences stay as they are while g's swaps are tried
       * (each is undone before the next) */
      int dm[4], dp[4];
      for (int l4 = 0; l4 < 4; l4++) {
        dm[l4] = cost_dv(c, q[l4], -1);
        dp[l4] = cost_dv(c, q[l4], 1);
      }
      /* worth making: a fall to at least the best's gain, or, with
       * swaps to come, a rise small enough to go on from */
      int rest = c->max_len - depth - 1;
      for (int t = 0; t < 6; t++) {
        int j = (kx + js[t]) & 3, i = is[t];
        uint8_t bit = (uint8_t)(1u << (2 * j + i - 1));
        if (done[o] & bit) continue;
        done[o] |= bit;
        int max_d = rest > 0 ? AQ_QUAD_SEQ_RISE - dsum : 1 - best->gain - dsum;
        if (dm[j] + dm[(j + 1) & 3] + dp[(j + 1 + i) & 3] - 2 >= max_d) continue; /* (as swap_do) */
        sp_swap sw;
        int d;
        if (!swap_do(c, g, j, i, max_d, &sw, &d)) continue;
        add_changed(c, &sw);
        cur->e[depth] = g;
        cur->j[depth] = j;
        cur->i[depth] = i;
        cur->n = depth + 1;
        int tot = dsum + d;
        if (tot < 0) {
          consider(c, best, cur, -tot);
        } else if (depth + 1 < c->max_len && tot < AQ_QUAD_SEQ_RISE) {
          const int32_t next[4] = {sw.lose[0], sw.lose[1], sw.gain[0], sw.gain[1]};
          search(c, cur, tot, next, 4, best);
        }
        cur->n = depth;
        c->nch = nch;
        swap_undo(c, &sw);
      }
    }
  }
}

/* The best sequence that starts on a quad at node v, made with its
 * relaxed positions; 1 if one was found. */
static int improve_at(sp_ctx *c, int32_t v, uint8_t *near) {
  sp_move cur, best;
  memset(&cur, 0, sizeof cur);
  memset(&best, 0, sizeof best);
  best.gain = 1; /* (a fall of at least one half unit) */
  best.q = -INFINITY;
  c->nch = 0;
  search(c, &cur, 0, &v, 1, &best);
  c->nch = 0;
  if (best.n == 0) return 0;
  /* make it again, then keep the relaxed positions */
  for (int k = 0; k < best.n; k++) {
    sp_swap sw;
    int d;
    swap_do(c, best.e[k], best.j[k], best.i[k], INT32_MAX, &sw, &d);
    add_changed(c, &sw);
  }
  relaxed(c, 1, near);
  c->nch = 0;
  return 1;
}

/* One pass's searches by domains side by side (file comment): per-thread
 * copies of the context (their own tentative swaps). */
typedef struct sp_job {
  sp_ctx *ctx;     /* [threads] */
  int32_t *made;   /* [threads] sequences made */
  uint8_t *near;
} sp_job;

static void search_unit(void *arg, int32_t v, int worker) {
  sp_job *j = arg;
  sp_ctx *c = &j->ctx[worker];
  if (c->val[v] == 4 || c->val[v] == 0) return;
  j->made[worker] += improve_at(c, v, j->near);
}

/* The pass's units (the interior nodes to visit, ascending) and their
 * groups: a node within AQ_QUAD_SEQ_REACH steps of an interface node is
 * in the shared group; band: scratch.  AQ_ERR_NOMEM. */
static aq_status pass_units(const sp_ctx *c, const uint8_t *visit, const int32_t *cls, uint8_t *band,
                            int threads, int32_t *units, int32_t *grp, int32_t *n) {
  const aq_mesh2d *m = c->m;
  if (threads > 1 && aq_q_near_shared(c->t, m, cls, AQ_QUAD_SEQ_REACH, band) != AQ_OK) return AQ_ERR_NOMEM;
  *n = 0;
  for (int32_t v = 0; v < m->nnodes; v++) {
    if (!visit[v] || m->node_kind[v] != AQ_NODE_INTERIOR) continue;
    units[*n] = v;
    grp[(*n)++] = threads > 1 && !band[v] ? cls[v] : -1;
  }
  return AQ_OK;
}

aq_status aq_quad_swap_sequences(aq_q_ctx *ctx, int max_len, uint8_t **near, int32_t *made) {
  aq_mesh2d *m = ctx->m;
  aq_q_topo *t = &ctx->topo;
  *made = 0;
  int32_t nn = m->nnodes, ne = m->nelems;
  if (ne <= 0 || nn <= 0) return AQ_OK;
  sp_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.bnd = ctx->bnd;
  c.bix = &ctx->bix;
  c.t = t;
  c.max_len = max_len < 1 ? 1 : max_len > AQ_QUAD_SEQ_MAX ? AQ_QUAD_SEQ_MAX : max_len;
  aq_status s = AQ_OK;
  c.val = aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1));
  c.dcost = aq_big_alloc(2 * (size_t)nn + 2);
  c.ideal = aq_big_alloc((size_t)nn + 1);
  c.touched = aq_big_alloc((size_t)ne + 1);
  c.again = aq_big_calloc((size_t)nn + 1, 1);
  c.changed = aq_big_alloc((size_t)ne + 1);
  /* connectivity at the start of the pass (to patch the topology) */
  int32_t *old = aq_big_alloc(sizeof(int32_t) * (4 * (size_t)ne + 1));
  uint8_t *visit = aq_big_alloc((size_t)nn + 1);
  uint8_t *nf = *near;
  if (s == AQ_OK && (!c.val || !c.dcost || !c.ideal || !c.touched || !c.again || !c.changed || !old || !visit)) s = AQ_ERR_NOMEM;
  int any = 0; /* an irregular interior node */
  if (s == AQ_OK) s = aq_q_valences(m, c.val, c.ideal);
  for (int32_t v = 0; s == AQ_OK && v < nn; v++) set_dcost(&c, v);
  if (s == AQ_OK) {
    for (int32_t v = 0; v < nn && !any; v++) any = m->node_kind[v] == AQ_NODE_INTERIOR && c.val[v] != 4;
    if (any && !nf && !(nf = aq_big_calloc((size_t)nn + 1, 1))) s = AQ_ERR_NOMEM;
  }
  /* the domains side by side (file comment) */
  int threads = ctx->threads > 1 && m->ndomains > 1 ? ctx->threads : 1;
  sp_ctx *copies = s == AQ_OK && any ? malloc(sizeof(sp_ctx) * (size_t)threads) : NULL;
  int32_t *madeby = s == AQ_OK && any ? calloc((size_t)threads, sizeof(int32_t)) : NULL;
  int32_t *units = s == AQ_OK && any ? aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1)) : NULL;
  int32_t *grp = s == AQ_OK && any ? aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1)) : NULL;
  int32_t *cls = s == AQ_OK && any && threads > 1 ? aq_big_alloc(sizeof(int32_t) * ((size_t)nn + 1)) : NULL;
  uint8_t *band = s == AQ_OK && any && threads > 1 ? aq_big_alloc((size_t)nn + 1) : NULL;
  aq_par_seq seq;
  int seq_ok = aq_par_seq_init(&seq, threads > 1 ? nn : 0, m->ndomains);
  if (s == AQ_OK && any && (!copies || !madeby || !units || !grp || (threads > 1 && (!cls || !band)) || !seq_ok))
    s = AQ_ERR_NOMEM;
  for (int pass = 0; pass < AQ_QUAD_SEQ_PASSES && s == AQ_OK && any; pass++) {
    if (!t->valid) s = aq_q_topo_build(t, m);
    if (s != AQ_OK) break;
    if (pass == 0) {
      for (int w = 0; w < threads; w++) copies[w] = c;
      if (threads > 1) aq_q_node_domains(t, m, cls);
    }
    memset(c.touched, 0, (size_t)ne);
    memset(c.changed, 0, (size_t)ne);
    memcpy(old, m->conn, sizeof(int32_t) * 4 * (size_t)ne);
    /* the first pass visits every node, later ones those near a change */
    if (pass == 0) memset(visit, 1, (size_t)nn);
    else memcpy(visit, c.again, (size_t)nn);
    memset(c.again, 0, (size_t)nn);
    int32_t nu = 0, n = 0;
    s = pass_units(&c, visit, cls, band, threads, units, grp, &nu);
    if (s != AQ_OK) break;
    memset(madeby, 0, sizeof(int32_t) * (size_t)threads);
    sp_job job = {copies, madeby, nf};
    aq_par_seq_run(&seq, threads, nu, units, grp, AQ_QUAD_SEQ_PAR_MIN_UNITS, search_unit, &job);
    for (int w = 0; w < threads; w++) n += madeby[w];
    if (!n) break;
    *made += n;
    s = aq_q_topo_update(t, m, c.changed, old);
  }
  if (*made == 0 && !*near) {
    free(nf);
    nf = NULL;
  }
  *near = nf;
  free(c.val);
  free(c.dcost);
  free(c.ideal);
  free(c.touched);
  free(c.again);
  free(c.changed);
  free(old);
  free(visit);
  free(copies);
  free(madeby);
  free(units);
  free(grp);
  free(cls);
  free(band);
  aq_par_seq_free(&seq);
  return s;
}
