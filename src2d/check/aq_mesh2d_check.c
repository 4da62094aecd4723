/* aq_mesh2d_check.c -- the 2D mesh validator (contract in aq_types.h).
 *
 * Checks run in this order and the first broken invariant is reported:
 *   1. array sizes, domains, node indices, repeated nodes, finite coordinates;
 *   2. orientation: every triangle and every quad corner strictly positive
 *      (aq_orient2d, whose sign is exact);
 *   3. conformity: each undirected edge in at most two elements, and in
 *      opposite directions when in two;
 *   4. with a boundary: the edges used once are exactly the outer edges of
 *      bnd (directed with their left domain to the left), every interface
 *      edge of bnd has edge_left's domain on a->b and edge_right's on b->a,
 *      and two elements of different domains meet only on an interface edge.
 *      An outer edge may be split by boundary nodes added after the
 *      boundary (numbered from nbnodes on, e.g. the quad stage's template
 *      nodes): then its pieces are used once, in its direction;
 *   5. flags: AQ_CHECK_ALLQUAD, AQ_CHECK_PARITY (all-triangle domains only;
 *      a domain holding quads is skipped), AQ_CHECK_DELAUNAY.
 *
 * The signs come from aq_orient2d / aq_incircle: their signs are exact (the
 * exact path runs whenever the filter cannot decide), and they are much
 * faster than the always-exact variants on ordinary input.  With a boundary,
 * the mesh must number its nodes as the aq_mesh2d contract says: nodes
 * [0, nbnodes) are the boundary's nodes, so bnd->nnodes == m->nbnodes.
 *
 * Edges are grouped in O(n): half-edges are bucketed by their smaller node
 * (counting sort), each bucket (a node's few edges) sorted by the larger.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "aq_alloc.h"
#include "aq_boundary.h"
#include "aq_predicates.h"
#include "aq_types.h"

/* ---------------------------------------------------------------------------
 * Half-edge buckets
 * ------------------------------------------------------------------------- */

/* Half-edges grouped by undirected edge.  Entry i of bucket lo (the
 * smaller node) is key[i] = (hi << 32) | (4 e + j): element e's edge j. */
typedef struct edge_index {
  int32_t *start;   /* [nnodes+1] bucket offsets, owned                  */
  uint64_t *key;    /* [nhalf], owned                                    */
  uint8_t *matched; /* [nhalf] set on entries matched by a bnd edge      */
} edge_index;

static int elem_nv(const aq_mesh2d *m, int32_t e) { return m->conn[4 * e + 3] >= 0 ? 4 : 3; }

/* Half-edge he = 4 e + j (he >= 0): element e's edge j, from node j to
 * the next (shifts and a compare: this runs per half-edge, twice). */
static inline void edge_nodes(const aq_mesh2d *m, int32_t he, int32_t *a, int32_t *b) {
  const int32_t *v = m->conn + (he & ~3);
  int j = he & 3, next = j + 1 < elem_nv(m, he >> 2) ? j + 1 : 0;
  *a = v[j];
  *b = v[next];
}

static int32_t key_hi(uint64_t k) { return (int32_t)(k >> 32); }
static int32_t key_he(uint64_t k) { return (int32_t)(k & 0xffffffffu); }

static void edge_index_free(edge_index *x) {
  free(x->start);
  free(x->key);
  free(x->matched);
}

/* Build the buckets (element nodes already validated). */
static aq_status edge_index_build(const aq_mesh2d *m, edge_index *x) {
  int32_t n = m->nnodes;
  size_t nhalf = 0;
  for (int32_t e = 0; e < m->nelems; e++) nhalf += (size_t)elem_nv(m, e);
  x->start = aq_big_calloc((size_t)n + 1, sizeof *x->start);
  x->key = aq_big_alloc((nhalf ? nhalf : 1) * sizeof *x->key);
  x->matched = aq_big_calloc(nhalf ? nhalf : 1, 1);
  if (!x->start || !x->key || !x->matched) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0, nv = elem_nv(m, e); j < nv; j++) {
      int32_t a, b;
      edge_nodes(m, 4 * e + j, &a, &b);
      x->start[(a < b ? a : b) + 1]++;
    }
  for (int32_t i = 0; i < n; i++) x->start[i + 1] += x->start[i];
  int32_t *fill = aq_big_alloc(((size_t)n + 1) * sizeof *fill);
  if (!fill) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i <= n; i++) fill[i] = x->start[i];
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0, nv = elem_nv(m, e); j < nv; j++) {
      int32_t a, b;
      edge_nodes(m, 4 * e + j, &a, &b);
      int32_t lo = a < b ? a : b, hi = a < b ? b : a;
      x->key[fill[lo]++] = ((uint64_t)(uint32_t)hi << 32) | (uint32_t)(4 * e + j);
    }
  free(fill);
  /* Insertion sort inside each bucket (a node has only a few edges). */
  for (int32_t v = 0; v < n; v++)
    for (int32_t i = x->start[v] + 1; i < x->start[v + 1]; i++) {
      uint64_t k = x->key[i];
      int32_t p = i - 1;
      while (p >= x->start[v] && x->key[p] > k) {
        x->key[p + 1] = x->key[p];
        p--;
      }
      x->key[p + 1] = k;
    }
  return AQ_OK;
}

/* Range [*first, *last) of the entries of edge {a, b}; empty if absent. */
static void edge_find(const edge_index *x, int32_t a, int32_t b, int32_t *first,
                      int32_t *last) {
  int32_t lo = a < b ? a : b, hi = a < b ? b : a;
  int32_t i = x->start[lo], end = x->start[lo + 1];
  while (i < end && key_hi(x->key[i]) < hi) i++;
  *first = i;
  while (i < end && key_hi(x->key[i]) == hi) i++;
  *last = i;
}

/* ---------------------------------------------------------------------------
 * 1-2. Elements: indices, repeated nodes, orientation
 * ------------------------------------------------------------------------- */

static aq_status check_elements(const aq_mesh2d *m, aq_diag *d) {
  for (int32_t v = 0; v < m->nnodes; v++)
    if (!isfinite(m->xy[2 * v]) || !isfinite(m->xy[2 * v + 1]))
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "node %d has a non-finite coordinate", v);
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    int32_t dom = m->elem_domain[e];
    if (dom < 0 || dom >= m->ndomains)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "element %d has domain %d, outside [0, %d)", e, dom, m->ndomains);
    if (c[3] < -1)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "element %d (domain %d): fourth node %d (must be -1 or a node)",
                         e, dom, c[3]);
    int nv = elem_nv(m, e);
    for (int j = 0; j < nv; j++) {
      if (c[j] < 0 || c[j] >= m->nnodes)
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "element %d (domain %d): node %d = %d outside [0, %d)", e, dom,
                           j, c[j], m->nnodes);
      for (int k = 0; k < j; k++)
        if (c[k] == c[j])
          return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                             "element %d (domain %d): node %d repeated", e, dom, c[j]);
    }
    for (int j = 0; j < (nv == 3 ? 1 : 4); j++) {
      /* triangle: one test; quad: the corner at node j */
      const double *p = m->xy + 2 * c[(j + nv - 1) % nv];
      const double *q = m->xy + 2 * c[j];
      const double *r = m->xy + 2 * c[(j + 1) % nv];
      if (aq_orient2d(p, q, r) <= 0.0) {
        if (nv == 3)
          return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                             "triangle %d (domain %d, nodes %d %d %d) is not positively "
                             "oriented", e, dom, c[0], c[1], c[2]);
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "quad %d (domain %d, nodes %d %d %d %d): corner at node %d is "
                           "not strictly convex", e, dom, c[0], c[1], c[2], c[3], c[j]);
      }
    }
  }
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * 3. Conformity
 * ------------------------------------------------------------------------- */

static aq_status check_conformity(const aq_mesh2d *m, const edge_index *x, aq_diag *d) {
  for (int32_t v = 0; v < m->nnodes; v++) {
    int32_t i = x->start[v], end = x->start[v + 1];
    while (i < end) {
      int32_t g = i;
      while (g < end && key_hi(x->key[g]) == key_hi(x->key[i])) g++;
      int32_t he0 = key_he(x->key[i]);
      if (g - i > 2)
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "edge (%d, %d) is used by %d elements (%d, %d, %d, ...)", v,
                           key_hi(x->key[i]), g - i, he0 / 4, key_he(x->key[i + 1]) / 4,
                           key_he(x->key[i + 2]) / 4);
      if (g - i == 2) {
        int32_t he1 = key_he(x->key[i + 1]), a0, b0, a1, b1;
        edge_nodes(m, he0, &a0, &b0);
        edge_nodes(m, he1, &a1, &b1);
        if (a0 == a1)
          return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                             "edge %d->%d is used in the same direction by element %d "
                             "(domain %d) and element %d (domain %d): overlap or duplicate",
                             a0, b0, he0 / 4, m->elem_domain[he0 / 4], he1 / 4,
                             m->elem_domain[he1 / 4]);
      }
      i = g;
    }
  }
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * 4. Agreement with the boundary
 * ------------------------------------------------------------------------- */

static aq_status check_bnd_arrays(const aq_mesh2d *m, const aq_boundary *b, aq_diag *d) {
  if (b->ndomains != m->ndomains)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "boundary has %d domains, mesh %d",
                       b->ndomains, m->ndomains);
  if (b->nnodes != m->nbnodes || b->nnodes > m->nnodes)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                       "boundary has %d nodes but the mesh has %d boundary nodes (%d in all)",
                       b->nnodes, m->nbnodes, m->nnodes);
  for (int32_t k = 0; k < b->nedges; k++) {
    int32_t p = b->edge[2 * k], q = b->edge[2 * k + 1];
    if (p < 0 || p >= b->nnodes || q < 0 || q >= b->nnodes || p == q ||
        b->edge_left[k] < 0 || b->edge_left[k] >= b->ndomains || b->edge_right[k] < -1 ||
        b->edge_right[k] >= b->ndomains)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "boundary edge %d (%d, %d, left %d, right %d) is malformed", k, p, q,
                         b->edge_left[k], b->edge_right[k]);
  }
  if (b->domain_loop_start[0] != 0 || b->domain_loop_start[b->ndomains] != b->nloops ||
      b->loop_start[0] != 0)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "boundary loop offsets are malformed");
  for (int32_t l = 0; l < b->nloops; l++)
    for (int32_t i = b->loop_start[l]; i < b->loop_start[l + 1]; i++)
      if (b->loop_nodes[i] < 0 || b->loop_nodes[i] >= b->nnodes)
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "boundary loop %d has node %d outside [0, %d)", l,
                           b->loop_nodes[i], b->nnodes);
  return AQ_OK;
}

/* Entry in [first, last) of the element edge p->q, or -1. */
static int32_t find_directed(const aq_mesh2d *m, const edge_index *x, int32_t first,
                             int32_t last, int32_t p) {
  for (int32_t i = first; i < last; i++) {
    int32_t a, b;
    edge_nodes(m, key_he(x->key[i]), &a, &b);
    if (a == p) return i;
  }
  return -1;
}

/* The entry of the edge a->b if it is used once, by an element of domain
 * L, and not matched yet; else -1. */
static int32_t once_directed(const aq_mesh2d *m, const edge_index *x, int32_t a, int32_t b,
                             int32_t L) {
  int32_t first, last;
  edge_find(x, a, b, &first, &last);
  if (last - first != 1 || x->matched[first]) return -1;
  int32_t i = find_directed(m, x, first, last, a);
  return i >= 0 && m->elem_domain[key_he(x->key[i]) / 4] == L ? i : -1;
}

/* A node added on boundary segment seg (-1: any) after the boundary. */
static int added_bnd_node(const aq_mesh2d *m, int32_t v, int32_t seg) {
  if (v < m->nbnodes || !m->node_kind || m->node_kind[v] == AQ_NODE_INTERIOR) return 0;
  return seg < 0 || !m->node_seg || m->node_seg[v] < 0 || m->node_seg[v] == seg;
}

/* Outer edge k (p->q, left domain L) unused by the elements: *ok = 1 if
 * it is split instead, p -> v1 -> ... -> q with added boundary nodes vi
 * (added_bnd_node) and every piece used once in that direction by an
 * element of L; the pieces are then marked matched.  *next: per added
 * node v, the far end of its one once-used edge leaving v (-2: several),
 * built on the first call (one pass over the edges).  AQ_ERR_NOMEM. */
static aq_status split_outer_edge(const aq_mesh2d *m, const aq_boundary *b, edge_index *x,
                                  int32_t k, int32_t **next, int *ok) {
  int32_t p = b->edge[2 * k], q = b->edge[2 * k + 1], L = b->edge_left[k];
  int32_t seg = b->edge_seg ? b->edge_seg[k] : -1, nb = m->nbnodes, na = m->nnodes - nb;
  *ok = 0;
  if (na <= 0) return AQ_OK;
  if (!*next) {
    *next = malloc((size_t)na * sizeof **next);
    if (!*next) return AQ_ERR_NOMEM;
    for (int32_t i = 0; i < na; i++) (*next)[i] = -1;
    for (int32_t v = 0; v < m->nnodes; v++)
      for (int32_t i = x->start[v], g = i; i < x->start[v + 1]; i = g) {
        while (g < x->start[v + 1] && key_hi(x->key[g]) == key_hi(x->key[i])) g++;
        if (g - i != 1) continue;
        int32_t a, c;
        edge_nodes(m, key_he(x->key[i]), &a, &c);
        if (a >= nb) (*next)[a - nb] = (*next)[a - nb] == -1 ? c : -2;
      }
  }
  /* the first piece p -> v1 lies in p's bucket (v1 >= nb > p) */
  for (int32_t i = x->start[p]; i < x->start[p + 1]; i++) {
    int32_t v = key_hi(x->key[i]), u = p, n = 0;
    /* walk u -> v along the once-used edges while v is an added node */
    while (n++ < na && added_bnd_node(m, v, seg) && once_directed(m, x, u, v, L) >= 0) {
      if (once_directed(m, x, v, q, L) >= 0) {
        for (int32_t a = p, c = key_hi(x->key[i]);; a = c, c = a == v ? q : (*next)[a - nb]) {
          int32_t e = once_directed(m, x, a, c, L);
          if (e < 0) return AQ_OK; /* (not reached: the walk has no repeats) */
          x->matched[e] = 1;
          if (c == q) break;
        }
        *ok = 1;
        return AQ_OK;
      }
      u = v;
      v = (*next)[v - nb];
      if (v < 0) break;
    }
  }
  return AQ_OK;
}

/* The entry of a->b if edge {a, b} is used twice and unmatched, a->b by
 * an element of L and b->a by one of R; else -1. */
static int32_t pair_directed(const aq_mesh2d *m, const edge_index *x, int32_t a, int32_t b,
                             int32_t L, int32_t R) {
  int32_t first, last;
  edge_find(x, a, b, &first, &last);
  if (last - first != 2 || x->matched[first] || x->matched[first + 1]) return -1;
  int32_t f = find_directed(m, x, first, last, a), r = find_directed(m, x, first, last, b);
  if (f < 0 || r < 0 || m->elem_domain[key_he(x->key[f]) / 4] != L ||
      m->elem_domain[key_he(x->key[r]) / 4] != R)
    return -1;
  return f;
}

/* Interface edge k (p->q, left L, right R) unused by the elements: *ok = 1
 * if it is split at one added boundary node v on its segment instead (the
 * quad stage's safety net splits every edge at its middle), p->v and
 * v->q each used by L that way and by R the other way; both pieces are
 * then marked matched. */
static void split_interface_edge(const aq_mesh2d *m, const aq_boundary *b, edge_index *x,
                                 int32_t k, int *ok) {
  int32_t p = b->edge[2 * k], q = b->edge[2 * k + 1], L = b->edge_left[k], R = b->edge_right[k];
  int32_t seg = b->edge_seg ? b->edge_seg[k] : -1;
  *ok = 0;
  /* p -> v lies in p's bucket (v >= nbnodes > p) */
  for (int32_t i = x->start[p]; i < x->start[p + 1]; i++) {
    int32_t v = key_hi(x->key[i]);
    if (!added_bnd_node(m, v, seg) || pair_directed(m, x, p, v, L, R) < 0 ||
        pair_directed(m, x, v, q, L, R) < 0)
      continue;
    int32_t f, l;
    edge_find(x, p, v, &f, &l);
    x->matched[f] = x->matched[f + 1] = 1;
    edge_find(x, v, q, &f, &l);
    x->matched[f] = x->matched[f + 1] = 1;
    *ok = 1;
    return;
  }
}

static aq_status check_boundary_edges(const aq_mesh2d *m, const aq_boundary *b, edge_index *x,
                                     int32_t **next, aq_diag *d) {
  for (int32_t k = 0; k < b->nedges; k++) {
    int32_t p = b->edge[2 * k], q = b->edge[2 * k + 1];
    int32_t L = b->edge_left[k], R = b->edge_right[k], first, last;
    edge_find(x, p, q, &first, &last);
    int32_t want = R < 0 ? 1 : 2;
    if (R < 0 && last == first) { /* perhaps split by added nodes */
      int ok = 0;
      if (split_outer_edge(m, b, x, k, next, &ok) != AQ_OK)
        return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory in the mesh checker");
      if (ok) continue;
    }
    if (R >= 0 && last == first) { /* perhaps split at its middle */
      int ok = 0;
      split_interface_edge(m, b, x, k, &ok);
      if (ok) continue;
    }
    if (last - first != want)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "%s boundary edge %d (%d->%d, left domain %d, right %d) is used by "
                         "%d elements, expected %d",
                         R < 0 ? "outer" : "interface", k, p, q, L, R, last - first, want);
    if (x->matched[first])
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "boundary edge %d (%d, %d) is listed twice in the boundary", k, p, q);
    int32_t fwd = find_directed(m, x, first, last, p);
    if (fwd < 0 || m->elem_domain[key_he(x->key[fwd]) / 4] != L)
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "boundary edge %d (%d->%d) has no element of its left domain %d "
                         "going %d->%d", k, p, q, L, p, q);
    if (R >= 0) {
      int32_t bwd = find_directed(m, x, first, last, q);
      if (bwd < 0 || m->elem_domain[key_he(x->key[bwd]) / 4] != R)
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "interface edge %d (%d->%d) has no element of its right domain "
                           "%d going %d->%d", k, p, q, R, q, p);
    }
    for (int32_t i = first; i < last; i++) x->matched[i] = 1;
  }
  /* Unmatched edges: used once = a gap, or two domains meeting off an interface. */
  for (int32_t v = 0; v < m->nnodes; v++) {
    int32_t i = x->start[v], end = x->start[v + 1];
    while (i < end) {
      int32_t g = i;
      while (g < end && key_hi(x->key[g]) == key_hi(x->key[i])) g++;
      int32_t e0 = key_he(x->key[i]) / 4;
      if (!x->matched[i] && g - i == 1)
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "edge (%d, %d) of element %d (domain %d) is used once but is "
                           "not a boundary edge (gap or missing element)",
                           v, key_hi(x->key[i]), e0, m->elem_domain[e0]);
      if (!x->matched[i] && g - i == 2) {
        int32_t e1 = key_he(x->key[i + 1]) / 4;
        if (m->elem_domain[e0] != m->elem_domain[e1])
          return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                             "edge (%d, %d) joins element %d (domain %d) and element %d "
                             "(domain %d) but is not an interface edge",
                             v, key_hi(x->key[i]), e0, m->elem_domain[e0], e1,
                             m->elem_domain[e1]);
      }
      i = g;
    }
  }
  return AQ_OK;
}

static aq_status check_boundary(const aq_mesh2d *m, const aq_boundary *b, edge_index *x,
                                aq_diag *d) {
  int32_t *next = NULL;
  aq_status st = check_boundary_edges(m, b, x, &next, d);
  free(next);
  return st;
}

/* ---------------------------------------------------------------------------
 * 5. Optional checks
 * ------------------------------------------------------------------------- */

static aq_status check_allquad(const aq_mesh2d *m, aq_diag *d) {
  for (int32_t e = 0; e < m->nelems; e++)
    if (m->conn[4 * e + 3] < 0) {
      int32_t dom = m->elem_domain[e];
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "domain %d still has %d triangle(s) (first: element %d)", dom,
                         aq_mesh2d_count_tris(m, dom), e);
    }
  return AQ_OK;
}

/* Boundary edges of domain dom counted from its loops (a loop of n nodes
 * has n edges; a repeated closing node is not counted twice). */
static int32_t loop_edges(const aq_boundary *b, int32_t l) {
  int32_t s = b->loop_start[l], n = b->loop_start[l + 1] - s;
  if (n > 1 && b->loop_nodes[s] == b->loop_nodes[s + n - 1]) n--;
  return n;
}

/* T_d = 2 I_d + B_d - 2 + 2 H_d - 2 S_d and T_d even, for every
 * all-triangle domain: Euler's formula with H_d holes, I_d interior nodes
 * and B_d boundary edges, where the B_d - S_d boundary nodes are fewer
 * than the edges when loops touch at a vertex (S_d repeated visits: the
 * boundary is then one closed walk through that vertex). */
static aq_status check_parity(const aq_mesh2d *m, const aq_boundary *b, aq_diag *d) {
  int32_t nd = m->ndomains;
  int32_t *start = calloc((size_t)nd + 1, sizeof *start);
  int32_t *order = aq_big_alloc(((size_t)m->nelems + 1) * sizeof *order);
  int32_t *stamp = aq_big_alloc(((size_t)m->nnodes + 1) * sizeof *stamp);
  aq_status st = AQ_OK;
  if (!start || !order || !stamp) {
    st = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory in the parity check");
    goto done;
  }
  for (int32_t v = 0; v < m->nnodes; v++) stamp[v] = -1;
  for (int32_t e = 0; e < m->nelems; e++) start[m->elem_domain[e] + 1]++;
  for (int32_t k = 0; k < nd; k++) start[k + 1] += start[k];
  for (int32_t e = 0; e < m->nelems; e++) order[start[m->elem_domain[e]]++] = e;
  for (int32_t k = nd; k > 0; k--) start[k] = start[k - 1];
  start[0] = 0;
  for (int32_t dom = 0; dom < nd && st == AQ_OK; dom++) {
    int32_t T = 0, Q = 0, I = 0, B = 0, V = 0;
    int32_t nl = b->domain_loop_start[dom + 1] - b->domain_loop_start[dom];
    for (int32_t l = b->domain_loop_start[dom]; l < b->domain_loop_start[dom + 1]; l++) {
      B += loop_edges(b, l);
      for (int32_t i = b->loop_start[l]; i < b->loop_start[l + 1]; i++) {
        V += stamp[b->loop_nodes[i]] != 2 * dom;
        stamp[b->loop_nodes[i]] = 2 * dom;     /* on d's boundary */
      }
    }
    for (int32_t i = start[dom]; i < start[dom + 1]; i++) {
      int32_t e = order[i];
      if (m->conn[4 * e + 3] >= 0) { Q++; continue; }
      T++;
      for (int j = 0; j < 3; j++) {
        int32_t v = m->conn[4 * e + j];
        if (stamp[v] != 2 * dom && stamp[v] != 2 * dom + 1) {
          stamp[v] = 2 * dom + 1;              /* interior node of d, counted */
          I++;
        }
      }
    }
    if (Q > 0 || nl == 0) continue;            /* the relation is for triangle meshes */
    int32_t H = nl - 1, S = B - V, want = 2 * I + B - 2 + 2 * H - 2 * S;
    if (T != want)
      st = aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                       "domain %d has %d triangles, but 2I + B - 2 + 2H - 2S = %d "
                       "(I = %d interior nodes, B = %d boundary edges, H = %d holes, "
                       "S = %d shared loop vertices)",
                       dom, T, want, I, B, H, S);
    else if (T % 2 != 0)
      st = aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                       "domain %d has an odd number of triangles (%d; B = %d boundary edges)",
                       dom, T, B);
  }
done:
  free(start);
  free(order);
  free(stamp);
  return st;
}

/* Every pair of triangles across a non-boundary edge is locally Delaunay. */
static aq_status check_delaunay(const aq_mesh2d *m, const edge_index *x, aq_diag *d) {
  for (int32_t v = 0; v < m->nnodes; v++) {
    int32_t i = x->start[v], end = x->start[v + 1];
    while (i < end) {
      int32_t g = i;
      while (g < end && key_hi(x->key[g]) == key_hi(x->key[i])) g++;
      if (g - i == 2 && !x->matched[i]) {
        int32_t he0 = key_he(x->key[i]), he1 = key_he(x->key[i + 1]);
        int32_t e0 = he0 / 4, e1 = he1 / 4;
        if (m->conn[4 * e0 + 3] < 0 && m->conn[4 * e1 + 3] < 0) {
          const int32_t *c = m->conn + 4 * e0;
          int32_t opp = m->conn[4 * e1 + (he1 % 4 + 2) % 3];
          if (aq_incircle(m->xy + 2 * c[0], m->xy + 2 * c[1], m->xy + 2 * c[2],
                          m->xy + 2 * opp) > 0.0)
            return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                               "edge (%d, %d) is not Delaunay: node %d of triangle %d lies "
                               "inside the circumcircle of triangle %d (domain %d)",
                               v, key_hi(x->key[i]), opp, e1, e0, m->elem_domain[e0]);
        }
      }
      i = g;
    }
  }
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * Entry point
 * ------------------------------------------------------------------------- */

aq_status aq_mesh2d_check(const aq_mesh2d *m, const struct aq_boundary *bnd, int flags,
                          aq_diag *d) {
  aq_diag_clear(d);
  if (!m || m->nnodes < 0 || m->nelems < 0 || m->ndomains < 1 || m->nbnodes < 0 ||
      m->nbnodes > m->nnodes || (m->nnodes > 0 && !m->xy) ||
      (m->nelems > 0 && (!m->conn || !m->elem_domain)))
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "mesh header is malformed");
  if (m->nelems > INT32_MAX / 4)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "too many elements for the checker (%d)",
                       m->nelems);
  if ((flags & AQ_CHECK_PARITY) && !bnd)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "the parity check needs the boundary");
  aq_status st = check_elements(m, d);
  if (st != AQ_OK) return st;
  if (bnd && (st = check_bnd_arrays(m, bnd, d)) != AQ_OK) return st;
  edge_index x = {0};
  st = edge_index_build(m, &x);
  if (st != AQ_OK) {
    edge_index_free(&x);
    return aq_diag_set(d, st, NULL, 0, "out of memory in the mesh checker");
  }
  st = check_conformity(m, &x, d);
  if (st == AQ_OK && bnd) st = check_boundary(m, bnd, &x, d);
  if (st == AQ_OK && (flags & AQ_CHECK_ALLQUAD)) st = check_allquad(m, d);
  if (st == AQ_OK && (flags & AQ_CHECK_PARITY)) st = check_parity(m, bnd, d);
  if (st == AQ_OK && (flags & AQ_CHECK_DELAUNAY)) st = check_delaunay(m, &x, d);
  edge_index_free(&x);
  return st;
}
