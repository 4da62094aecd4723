/* aq_chain.c -- the 2D mesh's outline edges along the model's `boundary`
 * chains (aq_chain.h): mesh2d.msh's physical curves, MODFLOW 6's
 * fixed-head cells.
 *
 * A chain edge p-q is a loop edge of one domain, so in the mesh it is a
 * run of outline edges (used by one element only) from the node at p to
 * the node at q with no other model point between: walking the outline
 * forward (element direction) from p's node, or from q's, to the next
 * model point finds it.  Model points are mesh nodes at exactly their
 * coordinates; with split river nodes a point may have several nodes,
 * so every node at p is tried. */
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_chain.h"
#include "aq_types.h"

typedef struct xyi {
  double x, y;
  int32_t i;
} xyi;

static int by_xy(const void *pa, const void *pb) {
  const xyi *a = pa, *b = pb;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  return (a->y > b->y) - (a->y < b->y);
}

/* The outline of m as a successor per node (-1: none; a node between
 * model points has one), the nodes sorted by position, the nodes at
 * model points.  Owned arrays, freed by outline_free. */
typedef struct outline {
  int32_t *next;     /* [nnodes] the node after it along the outline, -1    */
  int32_t *elem;     /* [nnodes] the element of that outline edge           */
  xyi *sorted;       /* [nnodes] nodes by (x, y)                            */
  uint8_t *at_point; /* [nnodes] 1: at a model point                        */
} outline;

static void outline_free(outline *o) {
  free(o->next);
  free(o->elem);
  free(o->sorted);
  free(o->at_point);
}

/* next[a] = b for every element edge a->b that no element runs b->a. */
static aq_status outline_edges(const aq_mesh2d *m, outline *o) {
  int32_t *start = calloc((size_t)m->nnodes + 2, sizeof *start);
  int32_t *to = malloc((4 * (size_t)m->nelems + 1) * sizeof *to);
  int32_t *by = malloc((4 * (size_t)m->nelems + 1) * sizeof *by);
  o->next = malloc(((size_t)m->nnodes + 1) * sizeof *o->next);
  o->elem = malloc(((size_t)m->nnodes + 1) * sizeof *o->elem);
  aq_status s = start && to && by && o->next && o->elem ? AQ_OK : AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems && !s; e++)
    for (int j = 0; j < 4 && m->conn[4 * (size_t)e + j] >= 0; j++) start[m->conn[4 * (size_t)e + j] + 2]++;
  for (int32_t i = 0; i < m->nnodes && !s; i++) start[i + 2] += start[i + 1];
  for (int32_t e = 0; e < m->nelems && !s; e++) {
    const int32_t *c = m->conn + 4 * (size_t)e;
    int n = c[3] < 0 ? 3 : 4;
    for (int j = 0; j < n; j++) {
      by[start[c[j] + 1]] = e;
      to[start[c[j] + 1]++] = c[(j + 1) % n];
    }
  }
  for (int32_t a = 0; a < m->nnodes && !s; a++) {
    o->next[a] = -1;
    for (int32_t j = start[a]; j < start[a + 1]; j++) {
      int32_t b = to[j], back = 0;
      for (int32_t k = start[b]; k < start[b + 1] && !back; k++) back = to[k] == a;
      if (!back) {
        o->next[a] = b;
        o->elem[a] = by[j];
      }
    }
  }
  free(start);
  free(to);
  free(by);
  return s;
}

/* First index in o->sorted at (x, y) and the count there. */
static int32_t nodes_at(const outline *o, int32_t n, double x, double y, int32_t *count) {
  xyi key = {x, y, -1};
  int32_t lo = 0, hi = n;
  while (lo < hi) {
    int32_t mid = (lo + hi) / 2;
    if (by_xy(&o->sorted[mid], &key) < 0) lo = mid + 1;
    else hi = mid;
  }
  int32_t k = lo;
  while (k < n && by_xy(&o->sorted[k], &key) == 0) k++;
  *count = k - lo;
  return lo;
}

static aq_status outline_build(const aq_model *md, const aq_mesh2d *m, outline *o) {
  aq_status s = outline_edges(m, o);
  o->sorted = malloc(((size_t)m->nnodes + 1) * sizeof *o->sorted);
  o->at_point = calloc((size_t)m->nnodes + 1, 1);
  if (s || !o->sorted || !o->at_point) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < m->nnodes; i++) o->sorted[i] = (xyi){m->xy[2 * (size_t)i], m->xy[2 * (size_t)i + 1], i};
  qsort(o->sorted, (size_t)m->nnodes, sizeof *o->sorted, by_xy);
  for (int32_t p = 0; p < md->npoints; p++) {
    int32_t n, k = nodes_at(o, m->nnodes, md->point_xy[2 * (size_t)p], md->point_xy[2 * (size_t)p + 1], &n);
    for (int32_t j = 0; j < n; j++) o->at_point[o->sorted[k + j].i] = 1;
  }
  return AQ_OK;
}

/* Walk forward from node u to the next model point; if it is at (x, y)
 * and the edges on the way fit in cap, append them to lines and elems
 * (from *nl) and return 1. */
static int walk(const aq_mesh2d *m, const outline *o, int32_t u, double x, double y, int32_t *lines,
                int32_t *elems, int32_t *nl, int32_t cap) {
  int32_t v = u, steps = 1;
  for (v = o->next[v]; v >= 0 && !o->at_point[v] && steps <= m->nnodes; v = o->next[v]) steps++;
  if (v < 0 || m->xy[2 * (size_t)v] != x || m->xy[2 * (size_t)v + 1] != y || *nl + steps > cap) return 0;
  for (v = u; v == u || !o->at_point[v]; v = o->next[v]) {
    lines[2 * (*nl)] = v;
    lines[2 * (*nl) + 1] = o->next[v];
    elems[*nl] = o->elem[v];
    (*nl)++;
  }
  return 1;
}

/* The outline edges of chain edge p-q (model point indices), appended. */
static void chain_edge(const aq_model *md, const aq_mesh2d *m, const outline *o, int32_t p, int32_t q,
                       int32_t *lines, int32_t *elems, int32_t *nl, int32_t cap) {
  for (int dir = 0; dir < 2; dir++) {
    int32_t a = dir ? q : p, b = dir ? p : q, n;
    int32_t k = nodes_at(o, m->nnodes, md->point_xy[2 * (size_t)a], md->point_xy[2 * (size_t)a + 1], &n);
    for (int32_t j = 0; j < n; j++)
      if (walk(m, o, o->sorted[k + j].i, md->point_xy[2 * (size_t)b], md->point_xy[2 * (size_t)b + 1], lines,
               elems, nl, cap))
        return;
  }
}

aq_status aq_chain_edges(const aq_model *md, const aq_mesh2d *m, int32_t **lines, int32_t **elems,
                         int32_t *start, aq_diag *d) {
  outline o;
  memset(&o, 0, sizeof o);
  /* every outline edge is in one chain edge at most (the model's rule),
   * and each node starts one outline edge in o.next */
  int32_t cap = m->nnodes;
  *lines = malloc((2 * (size_t)cap + 2) * sizeof **lines);
  *elems = malloc(((size_t)cap + 1) * sizeof **elems);
  aq_status s = *lines && *elems ? outline_build(md, m, &o) : AQ_ERR_NOMEM;
  int32_t nl = 0;
  for (int32_t bi = 0; bi < md->nboundaries && !s; bi++) {
    start[bi] = nl;
    for (int32_t k = md->boundary_start[bi]; k + 1 < md->boundary_start[bi + 1]; k++)
      chain_edge(md, m, &o, md->boundary_pts[k], md->boundary_pts[k + 1], *lines, *elems, &nl, cap);
  }
  start[md->nboundaries] = nl;
  outline_free(&o);
  if (s) {
    free(*lines);
    free(*elems);
    *lines = *elems = NULL;
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (boundary chains)");
  }
  return AQ_OK;
}
