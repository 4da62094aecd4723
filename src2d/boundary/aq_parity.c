/* aq_parity.c -- parity control: every loop gets an even number of edges
 * (paper section 3.3).
 *
 * Why loops: a domain's triangle count T = 2I + B - 2 + 2H has the parity
 * of its boundary edge count B, and B is the sum over the domain's loops.
 * If every loop is even, every domain is even, whatever the domains share.
 *
 * The rule.  One more node on a segment adds one edge to each loop that
 * contains the segment: to one loop for an outer segment, to two for an
 * interface segment.  Think of a graph whose vertices are the loops plus
 * one OUTSIDE vertex and whose edges are the segments (an interface
 * segment joins its two loops, an outer segment joins its loop to
 * OUTSIDE).  Choosing a set of segments that each get one more node flips
 * the parity of exactly the loops where an odd number of chosen segments
 * end; we need a set that flips exactly the odd loops (a T-join).
 *
 * Within one connected component of the graph take a spanning tree and
 * treat its vertices from the leaves towards the root: a vertex that is
 * odd when it is reached flips the tree segment to its parent, which makes
 * it even and passes the flip on to the parent.  Every non-root vertex
 * ends even.  The root is OUTSIDE when the component has outer segments,
 * and OUTSIDE has no parity to keep; otherwise the component has only
 * interface segments, each of which adds its count to two loops, so the
 * sum of the component's loop counts is even, and with all other loops
 * even the root is even too.  Hence the rule always succeeds, for any
 * number of domains meeting at characteristic points.
 *
 * The paper's preferences become the tree's edge costs: the tree is a
 * minimum spanning tree (Prim, started at OUTSIDE) where the cost of a
 * segment is the relative spacing error its best model edge would have with
 * one more boundary edge (|ln(I/(n+1))| for I the integral of 1/spacing,
 * our form of Eq. 9), halved for outer segments.  So outer segments and
 * long segments, where one more node disturbs the spacing least, carry the
 * flips, as the paper's rules (outer edges first, smallest density error)
 * intend.  Each chosen segment gets its one more edge on that best model
 * edge, which is then re-discretised with n+1 equal-integral steps.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary_internal.h"

/* Model edge of segment s that suffers least from one more boundary edge. */
static int32_t best_edge(const aq_ganalysis *a, const double *ideal, const int32_t *ne,
                         int32_t s, double *cost) {
  int32_t best = -1;
  double bc = INFINITY;
  for (int32_t k = a->seg_start[s]; k < a->seg_start[s + 1]; k++) {
    int32_t e = a->seg_edges[k];
    double c = fabs(log(ideal[e] / (double)(ne[e] + 1)));
    if (c < bc) { bc = c; best = e; }
  }
  *cost = bc;
  return best;
}

/* Heap entry: a tentative key of vertex v (stale once key[v] changed). */
typedef struct hentry { double key; int32_t v; } hentry;

static int hless(const hentry *a, const hentry *b) {
  return a->key < b->key || (a->key == b->key && a->v < b->v);
}

static void heap_up(hentry *h, int32_t i) {
  while (i > 0) {
    int32_t p = (i - 1) / 2;
    if (!hless(&h[i], &h[p])) break;
    hentry t = h[i]; h[i] = h[p]; h[p] = t;
    i = p;
  }
}

static void heap_down(hentry *h, int32_t n, int32_t i) {
  for (;;) {
    int32_t l = 2 * i + 1, r = l + 1, m = i;
    if (l < n && hless(&h[l], &h[m])) m = l;
    if (r < n && hless(&h[r], &h[m])) m = r;
    if (m == i) break;
    hentry t = h[i]; h[i] = h[m]; h[m] = t;
    i = m;
  }
}

aq_status aq_parity_control(const aq_model *m, const aq_ganalysis *a, const double *ideal,
                            int32_t *ne, int32_t *seg_added) {
  int32_t nl = m->nloops, nv = nl + 1, ns = a->nsegs, out = nl;
  aq_status st = AQ_ERR_NOMEM;
  int32_t *adj_start = calloc((size_t)nv + 1, sizeof(int32_t));
  int32_t *adj = malloc(sizeof(int32_t) * (2 * (size_t)ns + 1));
  double *cost = malloc(sizeof(double) * ((size_t)ns + 1));
  int32_t *bedge = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  double *key = malloc(sizeof(double) * (size_t)nv);
  int32_t *par = malloc(sizeof(int32_t) * (size_t)nv);
  int32_t *order = malloc(sizeof(int32_t) * (size_t)nv);
  int8_t *intree = calloc((size_t)nv, 1);
  int8_t *odd = calloc((size_t)nv, 1);
  int8_t *root = calloc((size_t)nv, 1);
  hentry *heap = malloc(sizeof(hentry) * (2 * (size_t)ns + 1)); /* one push per segment side */
  if (!adj_start || !adj || !cost || !bedge || !key || !par || !order || !intree || !odd ||
      !root || !heap)
    goto done;
  memset(seg_added, 0, sizeof(int32_t) * (size_t)ns);
  for (int32_t s = 0; s < ns; s++) {
    int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : out;
    adj_start[l + 1]++;
    adj_start[r + 1]++;
    bedge[s] = best_edge(a, ideal, ne, s, &cost[s]);
    if (r == out) cost[s] *= 0.5;
  }
  for (int32_t v = 0; v < nv; v++) adj_start[v + 1] += adj_start[v];
  {
    int32_t *fill = malloc(sizeof(int32_t) * (size_t)nv);
    if (!fill) goto done;
    memcpy(fill, adj_start, sizeof(int32_t) * (size_t)nv);
    for (int32_t s = 0; s < ns; s++) {
      int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : out;
      adj[fill[l]++] = s;
      adj[fill[r]++] = s;
    }
    free(fill);
  }
  /* loop parities from the current counts */
  for (int32_t l = 0; l < nl; l++) {
    int64_t c = 0;
    for (int32_t i = m->loop_start[l]; i < m->loop_start[l + 1]; i++) c += ne[a->loop_edge[i]];
    odd[l] = (int8_t)(c & 1);
  }
  /* Prim's minimum spanning forest, OUTSIDE first, O(E log E): a binary
   * heap of (key, vertex) entries with lazy deletion picks the vertex of
   * least key, ties to the lowest index (as a linear scan would). */
  for (int32_t v = 0; v < nv; v++) { key[v] = INFINITY; par[v] = -1; }
  int32_t norder = 0, hn = 0, scan = 0;
  for (;;) {
    int32_t v = -1;
    while (hn > 0 && v < 0) {
      hentry top = heap[0];
      heap[0] = heap[--hn];
      heap_down(heap, hn, 0);
      if (!intree[top.v] && top.key == key[top.v]) v = top.v;
    }
    if (v < 0) { /* start a new component: OUTSIDE, else the first loop left */
      if (!intree[out]) v = out;
      else {
        while (scan < nv && intree[scan]) scan++;
        if (scan < nv) v = scan;
      }
      if (v < 0) break;
      root[v] = 1;
    }
    intree[v] = 1;
    order[norder++] = v;
    for (int32_t k = adj_start[v]; k < adj_start[v + 1]; k++) {
      int32_t s = adj[k];
      int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : out;
      int32_t w = l == v ? r : l;
      if (!intree[w] && cost[s] < key[w]) {
        key[w] = cost[s];
        par[w] = s;
        heap[hn].key = cost[s];
        heap[hn].v = w;
        heap_up(heap, hn++);
      }
    }
  }
  /* leaves first: an odd vertex flips the segment to its parent */
  for (int32_t i = norder - 1; i >= 0; i--) {
    int32_t v = order[i];
    if (root[v]) {
      if (v != out && odd[v]) { st = AQ_ERR_INTERNAL; goto done; }
      continue;
    }
    if (!odd[v]) continue;
    int32_t s = par[v];
    int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : out;
    int32_t w = l == v ? r : l;
    seg_added[s] = 1;
    ne[bedge[s]] += 1;
    odd[v] = 0;
    odd[w] ^= 1;
  }
  st = AQ_OK;
done:
  free(adj_start); free(adj); free(cost); free(bedge); free(key); free(par);
  free(order); free(intree); free(odd); free(root); free(heap);
  return st;
}
