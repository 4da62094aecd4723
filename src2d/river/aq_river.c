/* aq_river.c -- river reaches on the discretised boundary, split river
 * nodes, and the 1D network with its overland mapping (see aq_river.h).
 *
 * A reach edge P-Q of a width-0 river is an interface edge; in the
 * boundary loop of either domain, the nodes between P's node and Q's node
 * (no other model point lies between them) are the river nodes of that
 * edge.  Walking loops instead of segments works for straight edges and
 * for runs of curved edges alike.  The quad stage may add nodes on those
 * edges (template points on outer edges; its safety net's split halves
 * every edge, interfaces too): the mesh's chains walk through them
 * (added_between), in the mesh as it was before any river-node split
 * (mesh_view).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"

/* ---------------------------------------------------------------------------
 * Small helpers
 * ------------------------------------------------------------------------- */

void aq_river_map_free(aq_river_map *mp) {
  if (!mp) return;
  for (int32_t r = 0; r < mp->nreaches; r++) free(mp->reach_name ? mp->reach_name[r] : NULL);
  free(mp->reach_name); free(mp->reach_width); free(mp->cl_xy);
  free(mp->point_new); free(mp->reach_new); free(mp->reach_start); free(mp->cl_point);
  free(mp->cl_junction); free(mp->left_a); free(mp->left_b); free(mp->right_a);
  free(mp->right_b); free(mp->cl_new); free(mp->left_dom); free(mp->right_dom); free(mp->corner_start);
  free(mp->corner_pt); free(mp->corner_dom); free(mp->strip_domain);
  free(mp->junction_domain); free(mp->junction_point);
  memset(mp, 0, sizeof *mp);
}

/* Where each boundary node sits in the loops: CSR node -> (loop, position). */
typedef struct loop_index {
  int32_t *pnode;  /* [npoints] boundary node of each model point, -1 if none */
  int32_t *start;  /* [nnodes+1]                                           */
  int32_t *slot;   /* index into b->loop_nodes                             */
  int32_t *loop_of;/* [len loop_nodes] loop of each slot                   */
} loop_index;

static void loop_index_free(loop_index *x) {
  free(x->pnode); free(x->start); free(x->slot); free(x->loop_of);
}

static aq_status loop_index_build(const aq_boundary *b, int32_t npoints, loop_index *x) {
  memset(x, 0, sizeof *x);
  int32_t nl = b->loop_start[b->nloops];
  x->pnode = malloc(((size_t)npoints + 1) * sizeof *x->pnode);
  x->start = calloc((size_t)b->nnodes + 2, sizeof *x->start);
  x->slot = malloc(((size_t)nl + 1) * sizeof *x->slot);
  x->loop_of = malloc(((size_t)nl + 1) * sizeof *x->loop_of);
  if (!x->pnode || !x->start || !x->slot || !x->loop_of) {
    loop_index_free(x);
    return AQ_ERR_NOMEM;
  }
  for (int32_t p = 0; p < npoints; p++) x->pnode[p] = -1;
  for (int32_t v = 0; v < b->nnodes; v++)
    if (b->model_point[v] >= 0 && b->model_point[v] < npoints) x->pnode[b->model_point[v]] = v;
  for (int32_t l = 0; l < b->nloops; l++)
    for (int32_t k = b->loop_start[l]; k < b->loop_start[l + 1]; k++) {
      x->loop_of[k] = l;
      x->start[b->loop_nodes[k] + 2]++;
    }
  for (int32_t v = 0; v < b->nnodes; v++) x->start[v + 2] += x->start[v + 1];
  for (int32_t k = 0; k < nl; k++) x->slot[x->start[b->loop_nodes[k] + 1]++] = k;
  return AQ_OK;
}

/* Append the nodes strictly after P's node up to and including Q's node
 * along a boundary loop where P and Q are consecutive model points.
 * Returns the number appended, or -1 if P-Q is no loop edge. */
static int32_t chain_between(const aq_boundary *b, const loop_index *x, int32_t P, int32_t Q,
                             int32_t *out) {
  int32_t np = x->pnode[P], nq = x->pnode[Q];
  if (np < 0 || nq < 0) return -1;
  for (int32_t t = x->start[np]; t < x->start[np + 1]; t++) {
    int32_t k = x->slot[t], l = x->loop_of[k];
    int32_t s0 = b->loop_start[l], len = b->loop_start[l + 1] - s0, i = k - s0;
    for (int dir = 1; dir >= -1; dir -= 2) {
      int32_t j = i, cnt = 0;
      do {
        j = ((j + dir) % len + len) % len;
        cnt++;
      } while (b->model_point[b->loop_nodes[s0 + j]] < 0 && cnt < len);
      if (b->loop_nodes[s0 + j] != nq) continue;
      for (int32_t c = 1; c <= cnt; c++) out[c - 1] = b->loop_nodes[s0 + ((i + dir * c) % len + len) % len];
      return cnt;
    }
  }
  return -1;
}

static aq_status chain_of_reach(const aq_boundary *b, const loop_index *x, const aq_model *md,
                                int32_t r, int32_t **nodes, int32_t *n, aq_diag *d) {
  int32_t k0 = md->river_start[r], k1 = md->river_start[r + 1];
  int32_t cap = b->nnodes + 1, cnt = 0;
  int32_t *out = malloc((size_t)cap * sizeof *out);
  if (!out) return AQ_ERR_NOMEM;
  out[cnt++] = x->pnode[md->river_pts[k0]];
  for (int32_t k = k0; k + 1 < k1; k++) {
    int32_t got = chain_between(b, x, md->river_pts[k], md->river_pts[k + 1], out + cnt);
    if (got < 0 || cnt + got > cap || out[0] < 0) {
      free(out);
      return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->river_line[r],
                         "river '%s': edge %d-%d not found in the boundary loops",
                         md->river_name[r], (int)md->point_id[md->river_pts[k]],
                         (int)md->point_id[md->river_pts[k + 1]]);
    }
    cnt += got;
  }
  *nodes = out;
  *n = cnt;
  return AQ_OK;
}

aq_status aq_river_reach_nodes(const aq_boundary *b, const aq_model *md, int32_t r,
                               int32_t **nodes, int32_t *n, aq_diag *d) {
  if (!b || !md || !nodes || !n || r < 0 || r >= md->nrivers)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_reach_nodes: bad argument");
  loop_index x;
  if (loop_index_build(b, md->npoints, &x)) return AQ_ERR_NOMEM;
  aq_status s = chain_of_reach(b, &x, md, r, nodes, n, d);
  loop_index_free(&x);
  return s;
}

/* ---------------------------------------------------------------------------
 * Mesh nodes along boundary edges
 * ------------------------------------------------------------------------- */

static int elem_nv(const aq_mesh2d *m, int32_t e) { return m->conn[4 * e + 3] >= 0 ? 4 : 3; }

/* Position of node v in element e, or -1. */
static int elem_pos(const aq_mesh2d *m, int32_t e, int32_t v) {
  for (int j = 0; j < elem_nv(m, e); j++)
    if (m->conn[4 * e + j] == v) return j;
  return -1;
}

/* Elements around each river node (CSR over all mesh nodes). */
static aq_status incidence(const aq_mesh2d *m, const uint8_t *want, int32_t nwant,
                           int32_t **start_out, int32_t **list_out) {
  int32_t *start = calloc((size_t)m->nnodes + 2, sizeof *start);
  if (!start) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < elem_nv(m, e); j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < nwant && want[v]) start[v + 2]++;
    }
  for (int32_t v = 0; v < m->nnodes; v++) start[v + 2] += start[v + 1];
  int32_t *list = malloc(((size_t)start[m->nnodes + 1] + 1) * sizeof *list);
  if (!list) {
    free(start);
    return AQ_ERR_NOMEM;
  }
  for (int32_t e = 0; e < m->nelems; e++)
    for (int j = 0; j < elem_nv(m, e); j++) {
      int32_t v = m->conn[4 * e + j];
      if (v < nwant && want[v]) list[start[v + 1]++] = e;
    }
  *start_out = start;
  *list_out = list;
  return AQ_OK;
}

/* Elements around nodes (CSR, incidence()). */
typedef struct node_elems {
  const int32_t *start, *list;
} node_elems;

/* 1 if a-w is an edge of exactly one element (a mesh boundary edge) or
 * of two elements of different domains (an interface edge: a bank of a
 * filled strip, or an edge the quad stage's safety net split). */
static int boundary_edge(const aq_mesh2d *m, const node_elems *ne, int32_t a, int32_t w) {
  int n = 0;
  int32_t dom[2] = {-1, -1};
  for (int32_t k = ne->start[a]; k < ne->start[a + 1]; k++) {
    int32_t e = ne->list[k], nv = elem_nv(m, e), i = elem_pos(m, e, a);
    if (m->conn[4 * e + (i + 1) % nv] == w || m->conn[4 * e + (i + nv - 1) % nv] == w) {
      if (n < 2) dom[n] = m->elem_domain[e];
      n++;
    }
  }
  return n == 1 || (n == 2 && dom[0] != dom[1]);
}

/* From boundary node a towards boundary node b along the mesh boundary
 * or an interface through nodes the quad stage added on boundary edges
 * (numbered from nbnodes on: template points on outer edges, and the
 * middles of the safety net's split on any boundary edge).  Out: out[] the added nodes in
 * order, *n their count (0: a-b is a mesh edge itself).  0 when no such
 * path exists. */
static int added_between(const aq_mesh2d *m, const node_elems *ne, int32_t a, int32_t b,
                         int32_t *out, int32_t cap, int32_t *n) {
  for (int32_t k = ne->start[a]; k < ne->start[a + 1]; k++) {
    int32_t e = ne->list[k], nv = elem_nv(m, e), i = elem_pos(m, e, a);
    for (int side = 0; side < 2; side++) {
      int32_t w = m->conn[4 * e + (side ? (i + 1) % nv : (i + nv - 1) % nv)];
      if (!boundary_edge(m, ne, a, w)) continue;
      if (w == b) { *n = 0; return 1; }
      int32_t prev = a, cur = w, cnt = 0;
      while (cur >= m->nbnodes && cnt < cap) { /* an added node: two boundary edges */
        out[cnt++] = cur;
        int32_t next = -1;
        for (int32_t t = ne->start[cur]; t < ne->start[cur + 1] && next < 0; t++) {
          int32_t f = ne->list[t], fv = elem_nv(m, f), j = elem_pos(m, f, cur);
          for (int sd = 0; sd < 2 && next < 0; sd++) {
            int32_t u = m->conn[4 * f + (sd ? (j + 1) % fv : (j + fv - 1) % fv)];
            if (u != prev && boundary_edge(m, ne, cur, u)) next = u;
          }
        }
        if (next < 0) break;
        prev = cur;
        cur = next;
      }
      if (cur == b && cnt > 0) { *n = cnt; return 1; }
    }
  }
  return 0;
}

/* A bank chain c[0..n] from the boundary with the nodes the quad stage
 * added on its edges (template points) put in between.  Out: out[], the
 * new length - 1 in *n_out. */
static void chain_with_added(const aq_mesh2d *m, const node_elems *ne, const int32_t *c, int32_t n,
                             int32_t *out, int32_t cap, int32_t *n_out) {
  int32_t k = 0;
  out[k++] = c[0];
  for (int32_t i = 0; i < n; i++) {
    int32_t na = 0;
    if (k < cap && !added_between(m, ne, c[i], c[i + 1], out + k, cap - k - 1, &na)) na = 0;
    k += na;
    out[k++] = c[i + 1];
  }
  *n_out = k - 1;
}

/* The mesh as the quad stage left it, before any river-node split: conn
 * mapped through origin (NULL: m itself), with the elements around every
 * node.  m's arrays are borrowed; conn, start and list are owned. */
typedef struct mesh_view {
  aq_mesh2d m;
  int32_t *conn;
  node_elems ne;
  int32_t *start, *list;
} mesh_view;

static void view_free(mesh_view *v) { free(v->conn); free(v->start); free(v->list); }

static aq_status view_build(const aq_mesh2d *m, const int32_t *origin, mesh_view *v) {
  memset(v, 0, sizeof *v);
  v->m = *m;
  uint8_t *all = malloc((size_t)m->nnodes + 1);
  if (origin) v->conn = malloc(((size_t)4 * m->nelems + 1) * sizeof *v->conn);
  if (!all || (origin && !v->conn)) {
    free(all);
    view_free(v);
    return AQ_ERR_NOMEM;
  }
  memset(all, 1, (size_t)m->nnodes + 1);
  if (origin) {
    for (int32_t i = 0; i < 4 * m->nelems; i++) v->conn[i] = m->conn[i] < 0 ? -1 : origin[m->conn[i]];
    v->m.conn = v->conn;
  }
  aq_status s = incidence(&v->m, all, m->nnodes, &v->start, &v->list);
  free(all);
  v->ne.start = v->start;
  v->ne.list = v->list;
  if (s) view_free(v);
  return s;
}

/* The mesh nodes of width-0 reach r: the boundary nodes of its chain with
 * the nodes the quad stage added on its edges in between (the safety
 * net's middles, on interface edges).  v: the unsplit view.  Out: *nodes
 * (caller frees), *n. */
static aq_status mesh_chain_of_reach(const aq_boundary *b, const loop_index *x, const aq_model *md,
                                     int32_t r, const mesh_view *v, int32_t **nodes, int32_t *n,
                                     aq_diag *d) {
  int32_t *ch = NULL, nc = 0;
  aq_status s = chain_of_reach(b, x, md, r, &ch, &nc, d);
  if (s) return s;
  int32_t cap = nc + (v->m.nnodes - v->m.nbnodes) + 2;
  int32_t *out = malloc((size_t)cap * sizeof *out);
  if (!out) {
    free(ch);
    return AQ_ERR_NOMEM;
  }
  int32_t k = 0;
  if (nc > 0) chain_with_added(&v->m, &v->ne, ch, nc - 1, out, cap, &k);
  free(ch);
  *nodes = out;
  *n = nc > 0 ? k + 1 : 0;
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * River edges of all width-0 reaches (sorted undirected node pairs)
 * ------------------------------------------------------------------------- */

typedef struct river_set {
  uint64_t *edge;   /* sorted keys lo | hi << 32                          */
  int32_t nedge;
  uint8_t *is_node; /* [m->nnodes] 1 if a river node                       */
} river_set;

static uint64_t ekey(int32_t a, int32_t b) {
  uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
  return ((uint64_t)hi << 32) | lo;
}

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}

static int has_edge(const river_set *rs, int32_t a, int32_t b) {
  uint64_t k = ekey(a, b);
  int32_t lo = 0, hi = rs->nedge;
  while (lo < hi) {
    int32_t mid = (lo + hi) / 2;
    if (rs->edge[mid] < k) lo = mid + 1;
    else hi = mid;
  }
  return lo < rs->nedge && rs->edge[lo] == k;
}

static void river_set_free(river_set *rs) { free(rs->edge); free(rs->is_node); }

/* The river nodes and edges of mesh m (origin: of its split, or NULL),
 * in the ids of the unsplit mesh, with the nodes the quad stage added on
 * river edges. */
static aq_status river_set_build(const aq_boundary *b, const aq_model *md, const aq_mesh2d *m,
                                 const int32_t *origin, river_set *rs, aq_diag *d) {
  memset(rs, 0, sizeof *rs);
  rs->is_node = calloc((size_t)m->nnodes + 1, 1);
  size_t cap = 16;
  rs->edge = malloc(cap * sizeof *rs->edge);
  if (!rs->is_node || !rs->edge) {
    river_set_free(rs);
    return AQ_ERR_NOMEM;
  }
  loop_index x;
  mesh_view v;
  if (loop_index_build(b, md->npoints, &x)) {
    river_set_free(rs);
    return AQ_ERR_NOMEM;
  }
  if (view_build(m, origin, &v)) {
    loop_index_free(&x);
    river_set_free(rs);
    return AQ_ERR_NOMEM;
  }
  aq_status s = AQ_OK;
  for (int32_t r = 0; r < md->nrivers && !s; r++) {
    if (md->river_width[r] > 0) continue;
    int32_t *ch = NULL, n = 0;
    if ((s = mesh_chain_of_reach(b, &x, md, r, &v, &ch, &n, d))) break;
    for (int32_t i = 0; i < n; i++) rs->is_node[ch[i]] = 1;
    for (int32_t i = 0; i + 1 < n && !s; i++) {
      if ((size_t)rs->nedge == cap) {
        uint64_t *ne = realloc(rs->edge, 2 * cap * sizeof *ne);
        if (!ne) s = AQ_ERR_NOMEM;
        else { rs->edge = ne; cap *= 2; }
      }
      if (!s) rs->edge[rs->nedge++] = ekey(ch[i], ch[i + 1]);
    }
    free(ch);
  }
  loop_index_free(&x);
  view_free(&v);
  if (s) {
    river_set_free(rs);
    return s;
  }
  qsort(rs->edge, (size_t)rs->nedge, sizeof *rs->edge, cmp_u64);
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * Split river nodes
 * ------------------------------------------------------------------------- */

static int32_t uf_find(int32_t *p, int32_t i) {
  while (p[i] != i) i = p[i] = p[p[i]];
  return i;
}

/* Group the elements around river node n (list inc[0..k)) into banks:
 * group[i] in [0, ngroups), groups ordered by their lowest domain. */
static int32_t bank_groups(const aq_mesh2d *m, const river_set *rs, const int32_t *orig,
                           int32_t n, const int32_t *inc, int32_t k, int32_t *uf, int32_t *group) {
  for (int32_t i = 0; i < k; i++) uf[i] = i;
  for (int32_t i = 0; i < k; i++) {
    int32_t e = inc[i], nv = elem_nv(m, e);
    int jp = -1;
    for (int j = 0; j < nv; j++)
      if (orig[m->conn[4 * e + j]] == n) jp = j;
    if (jp < 0) continue;
    int32_t nb[2] = {orig[m->conn[4 * e + (jp + 1) % nv]], orig[m->conn[4 * e + (jp + nv - 1) % nv]]};
    for (int t = 0; t < 2; t++) {
      if (has_edge(rs, n, nb[t])) continue;
      for (int32_t i2 = 0; i2 < k; i2++) {
        if (i2 == i) continue;
        int32_t e2 = inc[i2], nv2 = elem_nv(m, e2);
        for (int j = 0; j < nv2; j++)
          if (orig[m->conn[4 * e2 + j]] == nb[t] &&
              (orig[m->conn[4 * e2 + (j + 1) % nv2]] == n ||
               orig[m->conn[4 * e2 + (j + nv2 - 1) % nv2]] == n)) {
            int32_t a = uf_find(uf, i), c = uf_find(uf, i2);
            if (a != c) uf[a] = c;
          }
      }
    }
  }
  /* lowest domain of each root; order roots by it */
  int32_t ng = 0;
  for (int32_t i = 0; i < k; i++) group[i] = -1;
  for (;;) {
    int32_t best = -1, bestdom = 0;
    for (int32_t i = 0; i < k; i++) {
      if (group[i] >= 0) continue;
      int32_t dom = m->elem_domain[inc[i]];
      if (best < 0 || dom < bestdom) { best = i; bestdom = dom; }
    }
    if (best < 0) break;
    int32_t root = uf_find(uf, best);
    for (int32_t i = 0; i < k; i++)
      if (group[i] < 0 && uf_find(uf, i) == root) group[i] = ng;
    ng++;
  }
  return ng;
}

aq_status aq_river_split_nodes(aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                               int32_t **origin, aq_diag *d) {
  if (origin) *origin = NULL;
  if (!m || !b || !md || m->nbnodes < b->nnodes)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_split_nodes: bad argument");
  river_set rs;
  aq_status s = river_set_build(b, md, m, NULL, &rs, d);
  if (s) return s;
  int32_t *start = NULL, *inc = NULL, *orig = NULL, *uf = NULL, *grp = NULL, *copy = NULL;
  int32_t n0 = m->nnodes;
  if ((s = incidence(m, rs.is_node, n0, &start, &inc))) goto done;
  int32_t maxk = 0;
  for (int32_t v = 0; v < n0; v++)
    if (start[v + 1] - start[v] > maxk) maxk = start[v + 1] - start[v];
  orig = malloc(((size_t)n0 + 1) * sizeof *orig);
  uf = malloc(((size_t)maxk + 1) * sizeof *uf);
  grp = malloc(((size_t)maxk + 1) * sizeof *grp);
  copy = malloc(((size_t)maxk + 1) * sizeof *copy);
  if (!orig || !uf || !grp || !copy) { s = AQ_ERR_NOMEM; goto done; }
  for (int32_t v = 0; v < n0; v++) orig[v] = v;
  /* pass 1: count the copies */
  int32_t extra = 0;
  for (int32_t v = 0; v < n0; v++) {
    if (!rs.is_node[v]) continue;
    int32_t k = start[v + 1] - start[v];
    int32_t ng = bank_groups(m, &rs, orig, v, inc + start[v], k, uf, grp);
    if (ng > 1) extra += ng - 1;
  }
  if ((s = aq_mesh2d_reserve(m, n0 + extra, m->nelems))) goto done;
  int32_t *o2 = realloc(orig, ((size_t)n0 + (size_t)extra + 1) * sizeof *o2);
  if (!o2) { s = AQ_ERR_NOMEM; goto done; }
  orig = o2;
  /* pass 2: renumber (group membership uses original ids, so the order of
   * processing does not matter) */
  for (int32_t v = 0; v < n0; v++) {
    if (!rs.is_node[v]) continue;
    const int32_t *iv = inc + start[v];
    int32_t k = start[v + 1] - start[v];
    int32_t ng = bank_groups(m, &rs, orig, v, iv, k, uf, grp);
    copy[0] = v;
    for (int32_t g = 1; g < ng; g++) {
      int32_t c = m->nnodes++;
      m->xy[2 * c] = m->xy[2 * v];
      m->xy[2 * c + 1] = m->xy[2 * v + 1];
      m->spacing[c] = m->spacing[v];
      m->node_kind[c] = m->node_kind[v];
      m->node_seg[c] = m->node_seg[v];
      m->node_u[c] = m->node_u[v];
      orig[c] = v;
      copy[g] = c;
    }
    for (int32_t i = 0; i < k && ng > 1; i++) {
      int pos = elem_pos(m, iv[i], v);
      if (pos >= 0) m->conn[4 * iv[i] + pos] = copy[grp[i]];
    }
  }
done:
  river_set_free(&rs);
  free(start); free(inc); free(uf); free(grp); free(copy);
  if (!s && origin) *origin = orig;
  else free(orig);
  if (s == AQ_ERR_NOMEM) aq_diag_set(d, s, NULL, 0, "out of memory splitting river nodes");
  return s;
}

aq_status aq_river_check_split(const aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                               const int32_t *origin, aq_diag *d) {
  aq_status s = aq_mesh2d_check(m, NULL, 0, d);
  if (s) return s;
  if (!origin) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_check_split: no origin");
  for (int32_t v = 0; v < m->nnodes; v++) {
    int32_t o = origin[v];
    if (o < 0 || o > v || origin[o] != o || m->xy[2 * v] != m->xy[2 * o] ||
        m->xy[2 * v + 1] != m->xy[2 * o + 1])
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "split: node %d is a bad copy of %d", (int)v, (int)o);
  }
  river_set rs;
  if ((s = river_set_build(b, md, m, origin, &rs, d))) return s;
  size_t nh = 0;
  for (int32_t e = 0; e < m->nelems; e++) nh += (size_t)elem_nv(m, e);
  uint64_t *keys = malloc((nh + 1) * sizeof *keys);
  if (!keys) {
    river_set_free(&rs);
    return AQ_ERR_NOMEM;
  }
  size_t nk = 0;
  for (int32_t e = 0; e < m->nelems && !s; e++)
    for (int j = 0, nv = elem_nv(m, e); j < nv; j++) {
      int32_t a = m->conn[4 * e + j], c = m->conn[4 * e + (j + 1) % nv];
      if (has_edge(&rs, origin[a], origin[c]))
        keys[nk++] = ekey(a, c);
    }
  qsort(keys, nk, sizeof *keys, cmp_u64);
  for (size_t i = 0; i + 1 < nk && !s; i++)
    if (keys[i] == keys[i + 1])
      s = aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                      "split: river edge %d-%d still joins two elements",
                      (int)(keys[i] & 0xffffffffu), (int)(keys[i] >> 32));
  free(keys);
  river_set_free(&rs);
  return s;
}

/* ---------------------------------------------------------------------------
 * The 1D network
 * ------------------------------------------------------------------------- */

void aq_river_net_destroy(aq_river_net *net) {
  if (!net) return;
  for (int32_t r = 0; r < net->nreaches; r++) free(net->name ? net->name[r] : NULL);
  for (int32_t i = 0; i < net->ndomains; i++) free(net->domain_name ? net->domain_name[i] : NULL);
  free(net->name); free(net->width); free(net->node_start); free(net->xy); free(net->junction);
  free(net->ov_start); free(net->ov_node); free(net->ov_domain); free(net->elem_start);
  free(net->elem); free(net->domain_name);
  free(net);
}

/* Growable arrays of the network under construction. */
typedef struct netbuf {
  aq_river_net *n;
  int32_t cap_nodes, cap_ov;
} netbuf;

static aq_status nb_node(netbuf *nb, double x, double y, int8_t junction) {
  aq_river_net *n = nb->n;
  if (n->nnodes + 1 >= nb->cap_nodes) {
    int32_t c = nb->cap_nodes * 2 + 16;
    double *xy = realloc(n->xy, 2 * (size_t)c * sizeof *xy);
    if (xy) n->xy = xy;
    int8_t *j = realloc(n->junction, (size_t)c);
    if (j) n->junction = j;
    int32_t *os = realloc(n->ov_start, ((size_t)c + 1) * sizeof *os);
    if (os) n->ov_start = os;
    if (!xy || !j || !os) return AQ_ERR_NOMEM;
    nb->cap_nodes = c;
  }
  int32_t i = n->nnodes++;
  n->xy[2 * i] = x;
  n->xy[2 * i + 1] = y;
  n->junction[i] = junction;
  n->ov_start[i + 1] = n->ov_start[i];
  return AQ_OK;
}

/* Add overland entry (node, domain) to the last 1D node, once. */
static aq_status nb_ov(netbuf *nb, int32_t node, int32_t dom) {
  aq_river_net *n = nb->n;
  int32_t i = n->nnodes - 1;
  for (int32_t t = n->ov_start[i]; t < n->ov_start[i + 1]; t++)
    if (n->ov_node[t] == node && n->ov_domain[t] == dom) return AQ_OK;
  if (n->ov_start[i + 1] + 1 >= nb->cap_ov) {
    int32_t c = nb->cap_ov * 2 + 16;
    int32_t *a = realloc(n->ov_node, (size_t)c * sizeof *a);
    if (a) n->ov_node = a;
    int32_t *b = realloc(n->ov_domain, (size_t)c * sizeof *b);
    if (b) n->ov_domain = b;
    if (!a || !b) return AQ_ERR_NOMEM;
    nb->cap_ov = c;
  }
  int32_t t = n->ov_start[i + 1]++;
  n->ov_node[t] = node;
  n->ov_domain[t] = dom;
  return AQ_OK;
}

/* Entries of a shared/split river node v: every copy, every domain around it. */
static aq_status ov_of_node(netbuf *nb, const aq_mesh2d *m, const int32_t *cstart,
                            const int32_t *clist, const int32_t *istart, const int32_t *ilist,
                            int32_t v, int32_t ndom_overland) {
  aq_status s = AQ_OK;
  int32_t ncand = 1 + (cstart ? cstart[v + 1] - cstart[v] : 0);
  for (int32_t c = 0; c < ncand && !s; c++) {
    int32_t u = c == 0 ? v : clist[cstart[v] + c - 1];
    for (int32_t dom = 0; dom < ndom_overland && !s; dom++)
      for (int32_t t = istart[u]; t < istart[u + 1]; t++)
        if (m->elem_domain[ilist[t]] == dom) {
          s = nb_ov(nb, u, dom);
          break;
        }
  }
  return s;
}

/* Index of slot k0..k1 (a width-0 reach) standing for new point p, or -1. */
static int32_t slot_of(const aq_river_map *mp, int32_t k0, int32_t k1, int32_t p) {
  for (int32_t k = k0; k < k1; k++)
    if (mp->cl_new[k] == p) return k;
  return -1;
}

static double chain_len(const aq_mesh2d *m, const int32_t *c, int32_t n, double *s) {
  s[0] = 0;
  for (int32_t i = 1; i < n; i++)
    s[i] = s[i - 1] + hypot(m->xy[2 * c[i]] - m->xy[2 * c[i - 1]], m->xy[2 * c[i] + 1] - m->xy[2 * c[i - 1] + 1]);
  return s[n - 1];
}

/* The 1D nodes of one piece of a width reach (excluding its first point). */
static aq_status width_piece(netbuf *nb, const aq_boundary *b, const loop_index *x,
                             const aq_model *tm, const aq_river_map *mp, const aq_mesh2d *m,
                             const node_elems *ne, int32_t k, const double *ca, const double *cb,
                             aq_diag *d) {
  /* (room for the nodes the quad stage added on the banks) */
  int32_t cap = b->nnodes + (m->nnodes - m->nbnodes) + 2;
  int32_t *L = malloc((size_t)cap * sizeof *L), *R = malloc((size_t)cap * sizeof *R);
  double *sl = malloc((size_t)cap * sizeof *sl), *sr = malloc((size_t)cap * sizeof *sr);
  aq_status s = AQ_OK;
  if (!L || !R || !sl || !sr) { s = AQ_ERR_NOMEM; goto done; }
  L[0] = x->pnode[mp->left_a[k]];
  R[0] = x->pnode[mp->right_a[k]];
  int32_t nl = chain_between(b, x, mp->left_a[k], mp->left_b[k], L + 1);
  int32_t nr = chain_between(b, x, mp->right_a[k], mp->right_b[k], R + 1);
  if (nl < 0 || nr < 0 || L[0] < 0 || R[0] < 0) {
    s = aq_diag_set(d, AQ_ERR_INTERNAL, tm->path, 0, "river bank of piece %d not found in the boundary", (int)k);
    goto done;
  }
  /* the template points the quad stage put on a bank are bank nodes too */
  memcpy(sl, L, ((size_t)nl + 1) * sizeof *L); /* (sl, sr: scratch until chain_len) */
  chain_with_added(m, ne, (const int32_t *)sl, nl, L, cap, &nl);
  memcpy(sr, R, ((size_t)nr + 1) * sizeof *R);
  chain_with_added(m, ne, (const int32_t *)sr, nr, R, cap, &nr);
  double tl = chain_len(m, L, nl + 1, sl), tr = chain_len(m, R, nr + 1, sr);
  int left_primary = nl >= nr;
  int32_t np = left_primary ? nl : nr;
  const double *sp = left_primary ? sl : sr, *so = left_primary ? sr : sl;
  double tp = left_primary ? tl : tr, to = left_primary ? tr : tl;
  int32_t no = left_primary ? nr : nl;
  for (int32_t j = 1; j < np && !s; j++) { /* interior nodes; the end is the next centreline point */
    double f = sp[j] / tp;
    int32_t best = 0;
    for (int32_t i = 1; i <= no; i++)
      if (fabs(so[i] / to - f) < fabs(so[best] / to - f)) best = i;
    int32_t lp = left_primary ? L[j] : L[best], rp = left_primary ? R[best] : R[j];
    if ((s = nb_node(nb, ca[0] + f * (cb[0] - ca[0]), ca[1] + f * (cb[1] - ca[1]), 0))) break;
    if ((s = nb_ov(nb, lp, mp->left_dom[k]))) break;
    s = nb_ov(nb, rp, mp->right_dom[k]);
  }
done:
  free(L); free(R); free(sl); free(sr);
  return s;
}

/* 1D node at centreline slot k of a width reach: its corners. */
static aq_status width_point(netbuf *nb, const loop_index *x, const aq_river_map *mp,
                             const double *c, int32_t k) {
  aq_status s = nb_node(nb, c[0], c[1], mp->cl_junction[k]);
  for (int32_t t = mp->corner_start[k]; t < mp->corner_start[k + 1] && !s; t++)
    s = nb_ov(nb, x->pnode[mp->corner_pt[t]], mp->corner_dom[t]);
  return s;
}

aq_status aq_river_build_net(const aq_model *tm, const aq_river_map *mp, const aq_boundary *b,
                             const aq_mesh2d *m, const int32_t *origin, aq_river_net **out,
                             aq_diag *d) {
  if (out) *out = NULL;
  if (!tm || !mp || !b || !m || !out)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_build_net: bad argument");
  aq_river_net *net = calloc(1, sizeof *net);
  netbuf nb = {net, 0, 0};
  loop_index x;
  mesh_view view; /* the unsplit mesh, for the reaches' chains */
  memset(&x, 0, sizeof x);
  memset(&view, 0, sizeof view);
  int32_t *cstart = NULL, *clist = NULL, *istart = NULL, *ilist = NULL, *ch = NULL;
  uint8_t *want = NULL;
  aq_status s = AQ_OK;
  if (!net) return AQ_ERR_NOMEM;
  net->split = tm->river_nodes == AQ_RIVER_SPLIT && origin != NULL;
  net->nreaches = mp->nreaches;
  net->ndomains = tm->ndomains;
  net->name = calloc((size_t)mp->nreaches + 1, sizeof *net->name);
  net->width = calloc((size_t)mp->nreaches + 1, sizeof *net->width);
  net->node_start = calloc((size_t)mp->nreaches + 1, sizeof *net->node_start);
  net->elem_start = calloc((size_t)mp->nreaches + 1, sizeof *net->elem_start);
  net->domain_name = calloc((size_t)tm->ndomains + 1, sizeof *net->domain_name);
  net->ov_start = calloc(1, sizeof *net->ov_start);
  want = calloc((size_t)m->nnodes + 1, 1);
  if (!net->name || !net->width || !net->node_start || !net->elem_start || !net->domain_name ||
      !net->ov_start || !want || loop_index_build(b, tm->npoints, &x)) {
    s = AQ_ERR_NOMEM;
    goto done;
  }
  nb.cap_nodes = 1;
  for (int32_t i = 0; i < tm->ndomains && !s; i++)
    if (!(net->domain_name[i] = strdup(tm->domain_name[i]))) s = AQ_ERR_NOMEM;
  /* copies of every node (CSR over origin) and elements around nodes
   * (the unsplit view's when m is not split: the same) */
  if (!s && view_build(m, origin, &view)) s = AQ_ERR_NOMEM;
  for (int32_t v = 0; v < m->nnodes && origin; v++) want[v] = 1;
  if (!s && origin) s = incidence(m, want, m->nnodes, &istart, &ilist);
  const int32_t *ist = origin ? istart : view.start, *ili = origin ? ilist : view.list;
  if (!s && origin) {
    cstart = calloc((size_t)m->nnodes + 2, sizeof *cstart);
    clist = malloc(((size_t)m->nnodes + 1) * sizeof *clist);
    if (!cstart || !clist) s = AQ_ERR_NOMEM;
    for (int32_t v = 0; v < m->nnodes && !s; v++)
      if (origin[v] != v) cstart[origin[v] + 2]++;
    for (int32_t v = 0; v < m->nnodes && !s; v++) cstart[v + 2] += cstart[v + 1];
    for (int32_t v = 0; v < m->nnodes && !s; v++)
      if (origin[v] != v) clist[cstart[origin[v] + 1]++] = v;
  }
  int32_t nover = mp->ndomains_in > 0 ? mp->ndomains_in : tm->ndomains;
  node_elems ne = {ist, ili};
  int32_t cap_el = 0, nel = 0;
  for (int32_t r = 0; r < mp->nreaches && !s; r++) {
    int32_t k0 = mp->reach_start[r], k1 = mp->reach_start[r + 1];
    int32_t first = net->nnodes;
    int32_t rn = mp->reach_new[r];
    if (!(net->name[r] = strdup(mp->reach_name[r]))) { s = AQ_ERR_NOMEM; break; }
    net->width[r] = mp->reach_width[r];
    if (rn >= 0) {
      int32_t n = 0;
      if ((s = mesh_chain_of_reach(b, &x, tm, rn, &view, &ch, &n, d))) break;
      for (int32_t i = 0; i < n && !s; i++) {
        int32_t v = ch[i], p = v < b->nnodes ? b->model_point[v] : -1;
        int32_t k = p >= 0 ? slot_of(mp, k0, k1, p) : -1;
        if ((s = nb_node(&nb, m->xy[2 * v], m->xy[2 * v + 1], k >= 0 ? mp->cl_junction[k] : 0))) break;
        s = ov_of_node(&nb, m, cstart, clist, ist, ili, v, nover);
      }
      free(ch);
      ch = NULL;
    } else {
      for (int32_t k = k0; k < k1 && !s; k++) {
        if ((s = width_point(&nb, &x, mp, mp->cl_xy + 2 * k, k))) break;
        if (k + 1 < k1)
          s = width_piece(&nb, b, &x, tm, mp, m, &ne, k, mp->cl_xy + 2 * k, mp->cl_xy + 2 * k + 2, d);
      }
    }
    net->node_start[r + 1] = net->nnodes;
    int32_t nn = net->nnodes - first;
    if (!s && nel + nn + 1 >= cap_el) {
      int32_t c = 2 * (nel + nn) + 16;
      int32_t *e = realloc(net->elem, 2 * (size_t)c * sizeof *e);
      if (!e) s = AQ_ERR_NOMEM;
      else { net->elem = e; cap_el = c; }
    }
    for (int32_t i = 0; i + 1 < nn && !s; i++) {
      net->elem[2 * nel] = i;
      net->elem[2 * nel + 1] = i + 1;
      nel++;
    }
    net->elem_start[r + 1] = nel;
  }
done:
  loop_index_free(&x);
  view_free(&view);
  free(cstart); free(clist); free(istart); free(ilist); free(want); free(ch);
  if (s == AQ_ERR_NOMEM) aq_diag_set(d, s, NULL, 0, "out of memory building the river network");
  if (s) {
    aq_river_net_destroy(net);
    return s;
  }
  *out = net;
  return AQ_OK;
}
