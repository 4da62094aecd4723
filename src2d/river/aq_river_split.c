/* aq_river_split.c -- `river-nodes split`: every bank of a width-0 reach
 * gets its own copy of each river node (aq_river_split_nodes), and the
 * check that no river edge joins two elements afterwards
 * (aq_river_check_split).  Both find the river edges in the mesh as the
 * quad stage left it (river_set, through aq_river_chain_internal.h).
 */
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_chain_internal.h"
#include "aq_river_keys_internal.h"

/* ---------------------------------------------------------------------------
 * River edges of all width-0 reaches (sorted undirected node pairs)
 * ------------------------------------------------------------------------- */

typedef struct river_set {
  uint64_t *edge;   /* sorted keys lo | hi << 32                          */
  int32_t nedge;
  uint8_t *is_node; /* [m->nnodes] 1 if a river node                       */
} river_set;

static int has_edge(const river_set *rs, int32_t a, int32_t b) {
  return rv_find_key(rs->edge, rs->nedge, rv_undirected_key(a, b)) >= 0;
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
  if (rv_loop_index_build(b, md->npoints, &x)) {
    river_set_free(rs);
    return AQ_ERR_NOMEM;
  }
  if (rv_view_build(m, origin, &v)) {
    rv_loop_index_free(&x);
    river_set_free(rs);
    return AQ_ERR_NOMEM;
  }
  aq_status s = AQ_OK;
  for (int32_t r = 0; r < md->nrivers && !s; r++) {
    if (md->river_width[r] > 0) continue;
    int32_t *ch = NULL, n = 0;
    if ((s = rv_mesh_chain_of_reach(b, &x, md, r, &v, &ch, &n, d))) break;
    for (int32_t i = 0; i < n; i++) rs->is_node[ch[i]] = 1;
    for (int32_t i = 0; i + 1 < n && !s; i++) {
      if ((size_t)rs->nedge == cap) {
        uint64_t *ne = realloc(rs->edge, 2 * cap * sizeof *ne);
        if (!ne) s = AQ_ERR_NOMEM;
        else { rs->edge = ne; cap *= 2; }
      }
      if (!s) rs->edge[rs->nedge++] = rv_undirected_key(ch[i], ch[i + 1]);
    }
    free(ch);
  }
  rv_loop_index_free(&x);
  rv_view_free(&v);
  if (s) {
    river_set_free(rs);
    return s;
  }
  qsort(rs->edge, (size_t)rs->nedge, sizeof *rs->edge, rv_cmp_key);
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
    int32_t e = inc[i], nv = rv_elem_nv(m, e);
    int jp = -1;
    for (int j = 0; j < nv; j++)
      if (orig[m->conn[4 * e + j]] == n) jp = j;
    if (jp < 0) continue;
    int32_t nb[2] = {orig[m->conn[4 * e + (jp + 1) % nv]], orig[m->conn[4 * e + (jp + nv - 1) % nv]]};
    for (int t = 0; t < 2; t++) {
      if (has_edge(rs, n, nb[t])) continue;
      for (int32_t i2 = 0; i2 < k; i2++) {
        if (i2 == i) continue;
        int32_t e2 = inc[i2], nv2 = rv_elem_nv(m, e2);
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

/* Pass 1: the copies the split adds, one per bank group beyond the
 * first of every river node below n0. */
static int32_t count_copies(const aq_mesh2d *m, const river_set *rs, const int32_t *orig, int32_t n0,
                            const int32_t *start, const int32_t *inc, int32_t *uf, int32_t *grp) {
  int32_t extra = 0;
  for (int32_t v = 0; v < n0; v++) {
    if (!rs->is_node[v]) continue;
    int32_t k = start[v + 1] - start[v];
    int32_t ng = bank_groups(m, rs, orig, v, inc + start[v], k, uf, grp);
    if (ng > 1) extra += ng - 1;
  }
  return extra;
}

/* A new node at v with v's attributes (room reserved); returns its id. */
static int32_t copy_node(aq_mesh2d *m, int32_t v) {
  int32_t c = m->nnodes++;
  m->xy[2 * c] = m->xy[2 * v];
  m->xy[2 * c + 1] = m->xy[2 * v + 1];
  m->spacing[c] = m->spacing[v];
  m->node_kind[c] = m->node_kind[v];
  m->node_seg[c] = m->node_seg[v];
  m->node_u[c] = m->node_u[v];
  return c;
}

/* Pass 2 for river node v (elements iv[0..k)): every bank group after
 * the first gets a copy of v, and its elements are renumbered to it.
 * Group membership uses original ids (orig), so the order in which the
 * nodes are split does not matter. */
static void split_node(aq_mesh2d *m, const river_set *rs, int32_t *orig, int32_t v,
                       const int32_t *iv, int32_t k, int32_t *uf, int32_t *grp, int32_t *copy) {
  int32_t ng = bank_groups(m, rs, orig, v, iv, k, uf, grp);
  copy[0] = v;
  for (int32_t g = 1; g < ng; g++) {
    int32_t c = copy_node(m, v);
    orig[c] = v;
    copy[g] = c;
  }
  for (int32_t i = 0; i < k && ng > 1; i++) {
    int pos = rv_elem_pos(m, iv[i], v);
    if (pos >= 0) m->conn[4 * iv[i] + pos] = copy[grp[i]];
  }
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
  if ((s = rv_incidence(m, rs.is_node, n0, &start, &inc))) goto done;
  int32_t maxk = 0;
  for (int32_t v = 0; v < n0; v++)
    if (start[v + 1] - start[v] > maxk) maxk = start[v + 1] - start[v];
  orig = malloc(((size_t)n0 + 1) * sizeof *orig);
  uf = malloc(((size_t)maxk + 1) * sizeof *uf);
  grp = malloc(((size_t)maxk + 1) * sizeof *grp);
  copy = malloc(((size_t)maxk + 1) * sizeof *copy);
  if (!orig || !uf || !grp || !copy) { s = AQ_ERR_NOMEM; goto done; }
  for (int32_t v = 0; v < n0; v++) orig[v] = v;
  int32_t extra = count_copies(m, &rs, orig, n0, start, inc, uf, grp);
  if ((s = aq_mesh2d_reserve(m, n0 + extra, m->nelems))) goto done;
  int32_t *o2 = realloc(orig, ((size_t)n0 + (size_t)extra + 1) * sizeof *o2);
  if (!o2) { s = AQ_ERR_NOMEM; goto done; }
  orig = o2;
  for (int32_t v = 0; v < n0; v++)
    if (rs.is_node[v]) split_node(m, &rs, orig, v, inc + start[v], start[v + 1] - start[v], uf, grp, copy);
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
  for (int32_t e = 0; e < m->nelems; e++) nh += (size_t)rv_elem_nv(m, e);
  uint64_t *keys = malloc((nh + 1) * sizeof *keys);
  if (!keys) {
    river_set_free(&rs);
    return AQ_ERR_NOMEM;
  }
  size_t nk = 0;
  for (int32_t e = 0; e < m->nelems && !s; e++)
    for (int j = 0, nv = rv_elem_nv(m, e); j < nv; j++) {
      int32_t a = m->conn[4 * e + j], c = m->conn[4 * e + (j + 1) % nv];
      if (has_edge(&rs, origin[a], origin[c]))
        keys[nk++] = rv_undirected_key(a, c);
    }
  qsort(keys, nk, sizeof *keys, rv_cmp_key);
  for (size_t i = 0; i + 1 < nk && !s; i++)
    if (keys[i] == keys[i + 1])
      s = aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                      "split: river edge %d-%d still joins two elements",
                      (int)(keys[i] & 0xffffffffu), (int)(keys[i] >> 32));
  free(keys);
  river_set_free(&rs);
  return s;
}
