/* aq_mf6_chd.c -- the fixed-head cells of the MODFLOW 6 grid: the 2D
 * elements with an edge on a `boundary` chain, in every layer.
 *
 * A chain edge p-q of the model is a run of mesh outline edges (edges of
 * one element only) between the nodes at p and q, with no other model
 * point between them: so each chain edge is found by walking the outline
 * from p's node (and from q's) to the next model point's node.  Model
 * points are mesh nodes at exactly their coordinates (aq_frame.h). */
#include <stdlib.h>
#include <string.h>

#include "aq_mf6_priv.h"

int32_t aq_mf6_find_node_(const aq_mesh2d *b, double x, double y) {
  for (int32_t i = 0; i < b->nnodes; i++)
    if (b->xy[2 * (size_t)i] == x && b->xy[2 * (size_t)i + 1] == y) return i;
  return -1;
}

/* Directed element edges grouped by start node; outline[j]: no element
 * runs the edge the other way. */
typedef struct outl {
  int32_t *start, *to, *elem;
  uint8_t *outline;
  uint8_t *is_point; /* [nnodes] 1 at a model point */
  int32_t *point_node; /* [npoints] node at the model point, or -1 */
} outl;

static void outl_free(outl *o) {
  free(o->start);
  free(o->to);
  free(o->elem);
  free(o->outline);
  free(o->is_point);
  free(o->point_node);
}

static int has_edge(const outl *o, int32_t a, int32_t b) {
  for (int32_t j = o->start[a]; j < o->start[a + 1]; j++)
    if (o->to[j] == b) return 1;
  return 0;
}

static aq_status outl_edges(const aq_mesh2d *b, outl *o) {
  size_t ne = 4 * (size_t)b->nelems + 1;
  o->start = calloc((size_t)b->nnodes + 2, sizeof *o->start);
  o->to = malloc(ne * sizeof *o->to);
  o->elem = malloc(ne * sizeof *o->elem);
  o->outline = malloc(ne);
  if (!o->start || !o->to || !o->elem || !o->outline) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < b->nelems; e++)
    for (int j = 0; j < 4; j++)
      if (b->conn[4 * (size_t)e + j] >= 0) o->start[b->conn[4 * (size_t)e + j] + 2]++;
  for (int32_t i = 0; i < b->nnodes; i++) o->start[i + 2] += o->start[i + 1];
  for (int32_t e = 0; e < b->nelems; e++) {
    const int32_t *c = b->conn + 4 * (size_t)e;
    int n = c[3] < 0 ? 3 : 4;
    for (int j = 0; j < n; j++) {
      int32_t at = o->start[c[j] + 1]++;
      o->to[at] = c[(j + 1) % n];
      o->elem[at] = e;
    }
  }
  for (int32_t a = 0; a < b->nnodes; a++)
    for (int32_t j = o->start[a]; j < o->start[a + 1]; j++) o->outline[j] = !has_edge(o, o->to[j], a);
  return AQ_OK;
}

/* Mesh nodes at model points: nodes sorted by (x, y), each point looked up. */
typedef struct xyi {
  double x, y;
  int32_t i;
} xyi;

static int by_xy(const void *pa, const void *pb) {
  const xyi *a = pa, *b = pb;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  return (a->y > b->y) - (a->y < b->y);
}

static aq_status mark_points(const aq_model *m, const aq_mesh2d *b, outl *o) {
  xyi *ix = malloc(((size_t)b->nnodes + 1) * sizeof *ix);
  o->is_point = calloc((size_t)b->nnodes + 1, 1);
  o->point_node = malloc(((size_t)m->npoints + 1) * sizeof *o->point_node);
  if (!ix || !o->is_point || !o->point_node) {
    free(ix);
    return AQ_ERR_NOMEM;
  }
  for (int32_t i = 0; i < b->nnodes; i++) ix[i] = (xyi){b->xy[2 * (size_t)i], b->xy[2 * (size_t)i + 1], i};
  qsort(ix, (size_t)b->nnodes, sizeof *ix, by_xy);
  for (int32_t p = 0; p < m->npoints; p++) {
    xyi key = {m->point_xy[2 * (size_t)p], m->point_xy[2 * (size_t)p + 1], -1};
    const xyi *hit = bsearch(&key, ix, (size_t)b->nnodes, sizeof *ix, by_xy);
    o->point_node[p] = hit ? hit->i : -1;
    if (hit) o->is_point[hit->i] = 1;
  }
  free(ix);
  return AQ_OK;
}

/* The outline edge out of node u (a node between model points has one). */
static int32_t next_outline(const outl *o, int32_t u) {
  for (int32_t q = o->start[u]; q < o->start[u + 1]; q++)
    if (o->outline[q]) return q;
  return -1;
}

/* Walk the outline from outline edge j to the next model point's node;
 * if that is node `end`, the elements on the way go to boundary bi (an
 * element some other chain has already stays with it, counted in
 * *shared).  nmax bounds the walk. */
static void walk(const outl *o, int32_t j, int32_t end, int32_t bi, int32_t *owner, int32_t nmax,
                 int32_t *shared) {
  int32_t u = o->to[j], q = j, steps = 0;
  while (!o->is_point[u] && q >= 0 && steps++ < nmax) {
    q = next_outline(o, u);
    if (q >= 0) u = o->to[q];
  }
  if (u != end || q < 0) return;
  for (q = j;; q = next_outline(o, u)) {
    int32_t e = o->elem[q];
    if (owner[e] < 0) owner[e] = bi;
    else if (owner[e] != bi) (*shared)++;
    u = o->to[q];
    if (o->is_point[u]) break;
  }
}

/* owner[e]: the first chain with an edge of element e, or -1. */
static void chain_owners(const aq_model *m, const outl *o, int32_t nnodes, int32_t *owner,
                         int32_t *shared) {
  for (int32_t bi = 0; bi < m->nboundaries; bi++)
    for (int32_t k = m->boundary_start[bi]; k + 1 < m->boundary_start[bi + 1]; k++) {
      int32_t a = o->point_node[m->boundary_pts[k]], b = o->point_node[m->boundary_pts[k + 1]];
      if (a < 0 || b < 0) continue;
      for (int dir = 0; dir < 2; dir++) {
        int32_t from = dir ? b : a, to = dir ? a : b;
        for (int32_t j = o->start[from]; j < o->start[from + 1]; j++)
          if (o->outline[j]) walk(o, j, to, bi, owner, nnodes, shared);
      }
    }
}

/* The fixed-head cells: every active cell of an owned element. */
static aq_status chd_list(const aq_model *m, const int32_t *owner, aq_mf6 *g) {
  size_t n = 0;
  g->boundary_cells2d = calloc((size_t)m->nboundaries + 1, sizeof *g->boundary_cells2d);
  if (!g->boundary_cells2d) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < g->ncpl; e++)
    if (owner[e] >= 0) g->boundary_cells2d[owner[e]]++;
  for (int32_t e = 0; e < g->ncpl; e++) n += owner[e] >= 0;
  n *= (size_t)g->nlay;
  g->chd_cell = malloc((n + 1) * sizeof *g->chd_cell);
  g->chd_boundary = malloc((n + 1) * sizeof *g->chd_boundary);
  if (!g->chd_cell || !g->chd_boundary) return AQ_ERR_NOMEM;
  for (int32_t k = 0; k < g->nlay; k++)
    for (int32_t e = 0; e < g->ncpl; e++) {
      int32_t c = k * g->ncpl + e;
      if (owner[e] < 0 || g->idomain[c] < 1) continue;
      g->chd_cell[g->nchd] = c;
      g->chd_boundary[g->nchd++] = owner[e];
    }
  return AQ_OK;
}

aq_status aq_mf6_chd_cells_(const aq_model *m, const aq_mesh2d *b, aq_mf6 *g) {
  outl o;
  memset(&o, 0, sizeof o);
  int32_t *owner = malloc(((size_t)b->nelems + 1) * sizeof *owner);
  aq_status s = owner ? outl_edges(b, &o) : AQ_ERR_NOMEM;
  if (!s) s = mark_points(m, b, &o);
  if (!s) {
    for (int32_t e = 0; e < b->nelems; e++) owner[e] = -1;
    chain_owners(m, &o, b->nnodes, owner, &g->nchd_shared);
    s = chd_list(m, owner, g);
  }
  outl_free(&o);
  free(owner);
  return s;
}
