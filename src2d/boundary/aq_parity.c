/* aq_parity.c -- parity control: every loop gets an even number of edges
 * (paper section 3.3).
 *
 * Why loops: a domain's triangle count T = 2I + B - 2 + 2H - 2S (S loop
 * points shared by two of its loops) has the parity of its boundary edge
 * count B, and B is the sum over the domain's loops.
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

/* The loop graph: vertices are the loops and OUTSIDE (index nl), edges
 * the segments; the spanning forest over it. */
typedef struct pgraph {
  int32_t nv, ns, out;
  int32_t *adj_start, *adj; /* segments at each vertex                  */
  double *cost;             /* [ns] cost of a parity point on a segment */
  int32_t *bedge;           /* [ns] model edge that would take it        */
  double *key;              /* Prim's keys                               */
  int32_t *par, *order;     /* tree segment to the parent; visit order   */
  int8_t *intree, *odd, *root;
  hentry *heap;
  int32_t norder;
} pgraph;

static void pgraph_free(pgraph *g) {
  free(g->adj_start); free(g->adj); free(g->cost); free(g->bedge); free(g->key); free(g->par);
  free(g->order); free(g->intree); free(g->odd); free(g->root); free(g->heap);
}

/* The vertex across segment s from v. */
static int32_t other_side(const aq_ganalysis *a, const pgraph *g, int32_t s, int32_t v) {
  int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : g->out;
  return l == v ? r : l;
}

static int pgraph_alloc(pgraph *g, int32_t nl, int32_t ns) {
  size_t nv = (size_t)nl + 1;
  g->nv = nl + 1;
  g->ns = ns;
  g->out = nl;
  g->adj_start = calloc(nv + 1, sizeof(int32_t));
  g->adj = malloc(sizeof(int32_t) * (2 * (size_t)ns + 1));
  g->cost = malloc(sizeof(double) * ((size_t)ns + 1));
  g->bedge = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  g->key = malloc(sizeof(double) * nv);
  g->par = malloc(sizeof(int32_t) * nv);
  g->order = malloc(sizeof(int32_t) * nv);
  g->intree = calloc(nv, 1);
  g->odd = calloc(nv, 1);
  g->root = calloc(nv, 1);
  g->heap = malloc(sizeof(hentry) * (2 * (size_t)ns + 1)); /* one push per segment side */
  return g->adj_start && g->adj && g->cost && g->bedge && g->key && g->par && g->order && g->intree &&
         g->odd && g->root && g->heap;
}

/* Adjacency, each segment's cheapest edge (half the cost on the outline),
 * and the loops' parities from the current counts. */
static int pgraph_fill(pgraph *g, const aq_model *m, const aq_ganalysis *a, const double *ideal,
                       const int32_t *ne) {
  for (int32_t s = 0; s < g->ns; s++) {
    int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : g->out;
    g->adj_start[l + 1]++;
    g->adj_start[r + 1]++;
    g->bedge[s] = best_edge(a, ideal, ne, s, &g->cost[s]);
    if (r == g->out) g->cost[s] *= 0.5;
  }
  for (int32_t v = 0; v < g->nv; v++) g->adj_start[v + 1] += g->adj_start[v];
  int32_t *fill = malloc(sizeof(int32_t) * (size_t)g->nv);
  if (!fill) return 0;
  memcpy(fill, g->adj_start, sizeof(int32_t) * (size_t)g->nv);
  for (int32_t s = 0; s < g->ns; s++) {
    int32_t l = a->seg_loop_l[s], r = a->seg_loop_r[s] >= 0 ? a->seg_loop_r[s] : g->out;
    g->adj[fill[l]++] = s;
    g->adj[fill[r]++] = s;
  }
  free(fill);
  for (int32_t l = 0; l < m->nloops; l++) {
    int64_t c = 0;
    for (int32_t i = m->loop_start[l]; i < m->loop_start[l + 1]; i++) c += ne[a->loop_edge[i]];
    g->odd[l] = (int8_t)(c & 1);
  }
  return 1;
}

/* The next vertex for the tree: least key from the heap (stale entries
 * dropped), else the root of a new component: OUTSIDE, else the first
 * loop left; -1 when all are in. */
static int32_t next_vertex(pgraph *g, int32_t *hn, int32_t *scan) {
  while (*hn > 0) {
    hentry top = g->heap[0];
    g->heap[0] = g->heap[--*hn];
    heap_down(g->heap, *hn, 0);
    if (!g->intree[top.v] && top.key == g->key[top.v]) return top.v;
  }
  int32_t v = -1;
  if (!g->intree[g->out]) v = g->out;
  else {
    while (*scan < g->nv && g->intree[*scan]) (*scan)++;
    if (*scan < g->nv) v = *scan;
  }
  if (v >= 0) g->root[v] = 1;
  return v;
}

/* Prim's minimum spanning forest, OUTSIDE first, O(E log E): a binary
 * heap of (key, vertex) entries with lazy deletion picks the vertex of
 * least key, ties to the lowest index (as a linear scan would). */
static void spanning_forest(pgraph *g, const aq_ganalysis *a) {
  for (int32_t v = 0; v < g->nv; v++) { g->key[v] = INFINITY; g->par[v] = -1; }
  int32_t hn = 0, scan = 0;
  g->norder = 0;
  for (int32_t v; (v = next_vertex(g, &hn, &scan)) >= 0;) {
    g->intree[v] = 1;
    g->order[g->norder++] = v;
    for (int32_t k = g->adj_start[v]; k < g->adj_start[v + 1]; k++) {
      int32_t s = g->adj[k], w = other_side(a, g, s, v);
      if (!g->intree[w] && g->cost[s] < g->key[w]) {
        g->key[w] = g->cost[s];
        g->par[w] = s;
        g->heap[hn].key = g->cost[s];
        g->heap[hn].v = w;
        heap_up(g->heap, hn++);
      }
    }
  }
}

/* Leaves first: an odd vertex flips the segment to its parent.  A root
 * other than OUTSIDE left odd is an internal error. */
static aq_status flip_to_parents(pgraph *g, const aq_ganalysis *a, int32_t *ne, int32_t *seg_added) {
  for (int32_t i = g->norder - 1; i >= 0; i--) {
    int32_t v = g->order[i];
    if (g->root[v]) {
      if (v != g->out && g->odd[v]) return AQ_ERR_INTERNAL;
      continue;
    }
    if (!g->odd[v]) continue;
    int32_t s = g->par[v], w = other_side(a, g, s, v);
    seg_added[s] = 1;
    ne[g->bedge[s]] += 1;
    g->odd[v] = 0;
    g->odd[w] ^= 1;
  }
  return AQ_OK;
}

aq_status aq_parity_control(const aq_model *m, const aq_ganalysis *a, const double *ideal,
                            int32_t *ne, int32_t *seg_added) {
  pgraph g;
  memset(&g, 0, sizeof g);
  aq_status st = AQ_ERR_NOMEM;
  if (pgraph_alloc(&g, m->nloops, a->nsegs)) {
    memset(seg_added, 0, sizeof(int32_t) * (size_t)a->nsegs);
    if (pgraph_fill(&g, m, a, ideal, ne)) {
      spanning_forest(&g, a);
      st = flip_to_parents(&g, a, ne, seg_added);
    }
  }
  pgraph_free(&g);
  return st;
}
