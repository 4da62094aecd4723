/* aq_quad_mixed.c -- the mixed-mesh stage of the quad conversion: the
 * quads built from the matching plus the triangles it could not pair.
 * An odd domain's last triangle gets the single-residual template on an
 * outer edge (a new boundary node); every other triangle is joined to
 * another one of its domain along a shortest path of quads, whose quads
 * are re-split with new nodes on the path's inner edges.  That costs a
 * node per quad, much when the two are far apart (a long thin strip), so
 * such a pair is converted one by one instead when that is cheaper and
 * good: each triangle by the template on an outer edge of its own, or by
 * the far template (a short path of quads to an outer edge, re-split the
 * same way, ending in a new node on that edge).  Quads with a straight
 * boundary corner are re-split with a neighbour.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_mixed_internal.h"

#include "aq_quad_hex_internal.h"

/* State of the mixed-mesh stage.  All arrays owned (freed at the end of
 * aq_quad_remove_triangles).  Elements are never renumbered during the
 * stage: removed ones become dead slots, new ones are appended, and nbr
 * is updated locally after each change. */
typedef struct aq_q_rm {
  aq_mesh2d *m;                 /* = ctx->m                               */
  const aq_boundary *bnd;       /* = ctx->bnd                             */
  const aq_q_bnd_index *bix;    /* = &ctx->bix                            */
  int32_t *nbr;                 /* [4 cap] element across edge j, -1 none  */
  int32_t *stamp, *prev, *queue; /* [cap] search work arrays            */
  int32_t cur, cap;
  aq_q_elem_index ix;           /* node -> elements (aq_q_nodes_joined)   */
  /* the change being made: old elements (rewritten or removed), their
   * neighbours, and the element count before it */
  int32_t *chg, nchg, capchg, nold, ne_before;
} aq_q_rm;

/* Edge j of element e may be crossed (same domain, not a boundary edge). */
static int rm_open(const aq_q_rm *r, int32_t e, int j) {
  return !aq_q_edge_closed(r->m, r->bix, e, j, r->nbr[4 * e + j]);
}

/* Outer edge: no neighbour and (with a boundary) an edge with no domain on
 * its right. Returns the boundary edge index, -2 without bnd, -1 if not. */
static int32_t rm_outer(const aq_q_rm *r, int32_t e, int j) {
  if (r->nbr[4 * e + j] >= 0) return -1;
  if (!r->bnd) return -2;
  int k = aq_q_nverts(r->m, e);
  int32_t be = aq_q_bnd_edge(r->bix, r->m->nbnodes,
                             r->m->conn[4 * e + j], r->m->conn[4 * e + (j + 1) % k]);
  return (be >= 0 && r->bnd->edge_right[be] < 0) ? be : -1;
}

/* Per-element arrays (nbr, search arrays) sized for m->nelems. */
static aq_status rm_grow(aq_q_rm *r) {
  int32_t ne = r->m->nelems;
  if (ne <= r->cap && r->stamp) return AQ_OK;
  int32_t cap = 2 * ne + 16, old = r->stamp ? r->cap : 0;
  int32_t *st = realloc(r->stamp, (size_t)cap * sizeof *st);
  if (!st) return AQ_ERR_NOMEM;
  r->stamp = st;
  int32_t *pv = realloc(r->prev, (size_t)cap * sizeof *pv);
  if (!pv) return AQ_ERR_NOMEM;
  r->prev = pv;
  int32_t *qu = realloc(r->queue, (size_t)cap * sizeof *qu);
  if (!qu) return AQ_ERR_NOMEM;
  r->queue = qu;
  int32_t *nb = realloc(r->nbr, 4 * (size_t)cap * sizeof *nb);
  if (!nb) return AQ_ERR_NOMEM;
  r->nbr = nb;
  for (int32_t e = old; e < cap; e++) st[e] = 0;
  for (int32_t i = 4 * ne; i < 4 * cap; i++) nb[i] = -1;
  r->cap = cap;
  return AQ_OK;
}

/* Full rebuild of the adjacency and the node -> element index. */
static aq_status rm_refresh(aq_q_rm *r) {
  free(r->nbr);
  r->nbr = NULL;
  aq_status s = aq_q_adjacency(r->m, &r->nbr);
  if (s != AQ_OK) return s;
  s = aq_q_elem_index_build(&r->ix, r->m);
  if (s != AQ_OK) return s;
  r->cap = 0; /* nbr is exactly 4 nelems long now */
  return rm_grow(r);
}

static int edge_key_cmp(const void *pa, const void *pb) {
  const int32_t *a = pa, *b = pb;
  if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
  if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
  return 0;
}

static aq_status chg_push(aq_q_rm *r, int32_t e) {
  if (r->nchg == r->capchg) {
    int32_t cap = 2 * r->capchg + 64;
    int32_t *c = realloc(r->chg, (size_t)cap * sizeof *c);
    if (!c) return AQ_ERR_NOMEM;
    r->chg = c;
    r->capchg = cap;
  }
  r->chg[r->nchg++] = e;
  return AQ_OK;
}

/* A local change starts: the n old elements (to be rewritten or removed)
 * and their neighbours are recorded, and the element count. */
static aq_status rm_begin(aq_q_rm *r, const int32_t *olds, int32_t n) {
  r->nchg = 0;
  r->ne_before = r->m->nelems;
  int32_t mark = ++r->cur;
  for (int32_t i = 0; i < n; i++) {
    int32_t e = olds[i];
    if (e < 0 || r->stamp[e] == mark) continue;
    r->stamp[e] = mark;
    if (chg_push(r, e) != AQ_OK) return AQ_ERR_NOMEM;
  }
  r->nold = r->nchg;
  for (int32_t i = 0; i < r->nold; i++) {
    int32_t e = r->chg[i];
    for (int j = 0; j < 4; j++) {
      int32_t f = r->nbr[4 * e + j];
      if (f < 0 || r->stamp[f] == mark) continue;
      r->stamp[f] = mark;
      if (chg_push(r, f) != AQ_OK) return AQ_ERR_NOMEM;
    }
  }
  return AQ_OK;
}

/* The change is made: the adjacency of the old elements, the new ones
 * (appended since rm_begin) and the neighbours is rebuilt among them.
 * The neighbours keep their other edges; edges of old and new elements
 * with no partner in the set are on the boundary (-1). */
static aq_status rm_end(aq_q_rm *r) {
  aq_mesh2d *m = r->m;
  aq_status s = rm_grow(r);
  for (int32_t e = r->ne_before; e < m->nelems && s == AQ_OK; e++) s = chg_push(r, e);
  if (s != AQ_OK) return s;
  int32_t ne = 0;
  for (int32_t i = 0; i < r->nchg; i++) ne += aq_q_nverts(m, r->chg[i]);
  int32_t (*key)[3] = aq_big_alloc(((size_t)ne + 1) * sizeof *key);
  if (!key) return AQ_ERR_NOMEM;
  int32_t nk = 0;
  for (int32_t i = 0; i < r->nchg; i++) {
    int32_t e = r->chg[i];
    int k = aq_q_nverts(m, e);
    int fresh = i < r->nold || e >= r->ne_before;
    if (fresh)
      for (int j = 0; j < 4; j++) r->nbr[4 * e + j] = -1;
    for (int j = 0; j < k; j++) {
      int32_t a = m->conn[4 * e + j], b = m->conn[4 * e + (j + 1) % k];
      key[nk][0] = a < b ? a : b;
      key[nk][1] = a < b ? b : a;
      key[nk][2] = 4 * e + j;
      nk++;
    }
  }
  qsort(key, (size_t)nk, sizeof *key, edge_key_cmp);
  for (int32_t i = 0; i + 1 < nk; i++) {
    if (key[i][0] != key[i + 1][0] || key[i][1] != key[i + 1][1]) continue;
    int32_t h0 = key[i][2], h1 = key[i + 1][2];
    r->nbr[h0] = h1 >> 2;
    r->nbr[h1] = h0 >> 2;
    i++;
  }
  free(key);
  return AQ_OK;
}

/* Index j of the edge of element e whose neighbour is n. */
static int edge_to(const aq_q_rm *r, int32_t e, int32_t n) {
  for (int j = 0; j < aq_q_nverts(r->m, e); j++)
    if (r->nbr[4 * e + j] == n) return j;
  return -1;
}

/* Hexagon of triangle t (with node mv inserted on edge j) and its quad
 * neighbour across edge k; returns its node count (6) or 0. */
static int tmpl_hex(const aq_q_rm *r, int32_t t, int j, int32_t mv, int k, int32_t *p, int *fp) {
  const aq_mesh2d *m = r->m;
  if (k == j || !rm_open(r, t, k)) return 0;
  int32_t qn = r->nbr[4 * t + k];
  if (aq_q_nverts(m, qn) != 4) return 0;
  int32_t mids[4] = {-1, -1, -1, -1}, none[4] = {-1, -1, -1, -1}, pt[8], pq[8];
  int ft[8], fq[8];
  mids[j] = mv;
  int nt = aq_q_elem_poly(m, t, mids, pt, ft);
  aq_q_elem_poly(m, qn, none, pq, fq);
  int n = aq_q_merge_poly(pt, ft, nt, pq, fq, 4, m->conn[4 * t + k], m->conn[4 * t + (k + 1) % 3], p, fp);
  return aq_q_poly_simple(p, n) ? n : 0;
}

/* Quality of the template on triangle t, outer edge j; *kbest: the quad
 * neighbour to merge with (-1: none, lone triangle); *cost (may be NULL):
 * the nodes it adds.  The trial node is written just past the last node
 * (capacity must allow it). */
static double tmpl_eval(aq_q_rm *r, int32_t t, int j, int *kbest, int *cost) {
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
    double q = aq_q_hex_plan(m, &r->ix, p, fp, &ch, &fa, &db);
    if (q > best || *kbest < 0) {
      best = q;
      *kbest = k;
      /* the edge node, and the plan's centre or two inner nodes */
      if (cost) *cost = 1 + (db >= 0 ? 2 : ch < 0 && fa >= 0 ? 1 : 0);
    }
  }
  if (*kbest < 0) {
    int all_outer = 1;
    for (int k = 0; k < 3; k++)
      if (rm_outer(r, t, k) == -1) all_outer = 0;
    if (all_outer) best = 0.5;
    if (cost) *cost = 4; /* three edge nodes and perhaps a centre */
  }
  return best;
}

/* The best template placement on triangle t: outer edge *jb, quad
 * neighbour *kb, nodes added *cost; returns its quality (-INFINITY if
 * t has no outer edge).  Needs one spare node slot. */
static double tmpl_best(aq_q_rm *r, int32_t t, int *jb, int *kb, int *cost) {
  double bq = -INFINITY;
  *jb = -1;
  for (int j = 0; j < 3; j++) {
    if (rm_outer(r, t, j) == -1) continue;
    int k, c = 0;
    double q = tmpl_eval(r, t, j, &k, &c);
    if (*jb < 0 || q > bq) {
      bq = q;
      *jb = j;
      *kb = k;
      *cost = c;
    }
  }
  return bq;
}

/* Where a template puts its node on outer edge j of element t (bnd edge
 * be, -2 without bnd): the middle of the edge's parameter interval on
 * its segment, or of the edge itself without one (aq_q_edge_mid_at). */
static void bnd_mid(const aq_q_rm *r, int32_t t, int j, int32_t be, double xy[2]) {
  const aq_mesh2d *m = r->m;
  int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % aq_q_nverts(m, t)], seg;
  double u;
  aq_q_edge_mid_at(m, r->bnd, a, b, be, AQ_NODE_FIXED, xy, &seg, &u);
}

/* New boundary node on outer edge j of element t (bnd edge be, -2
 * without bnd), placed as bnd_mid places it. */
static aq_status add_bnd_mid(aq_q_rm *r, int32_t t, int j, int32_t be, int32_t *mv) {
  aq_mesh2d *m = r->m;
  int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % aq_q_nverts(m, t)];
  return aq_q_add_mid(m, r->bnd, a, b, be, AQ_NODE_FIXED, mv);
}

/* 1 if the template node of outer edge j of element t lies near the
 * edge's middle (within a quarter of its length: a parameter mix-up
 * would put it elsewhere on its segment). */
static int bnd_mid_near(const aq_q_rm *r, int32_t t, int j) {
  const aq_mesh2d *m = r->m;
  int32_t a = m->conn[4 * t + j], b = m->conn[4 * t + (j + 1) % aq_q_nverts(m, t)];
  double xy[2];
  bnd_mid(r, t, j, rm_outer(r, t, j), xy);
  double mx = 0.5 * (m->xy[2 * a] + m->xy[2 * b]), my = 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1]);
  double len = hypot(m->xy[2 * b] - m->xy[2 * a], m->xy[2 * b + 1] - m->xy[2 * a + 1]);
  return hypot(xy[0] - mx, xy[1] - my) <= AQ_QUAD_MID_NEAR * len;
}

/* The single-residual template: triangle t with outer boundary edge j.
 * A node goes on that edge; the triangle and its quad neighbour across
 * edge k then form a hexagon split into quads (tmpl_eval chose k).  A
 * lone triangle (all edges outer) gets a node on each edge and a centre
 * node. */
static aq_status apply_template(aq_q_rm *r, int32_t t, int j, int k, int32_t *added) {
  aq_mesh2d *m = r->m;
  int32_t dom = m->elem_domain[t];
  int32_t olds[2] = {t, k < 0 ? -1 : r->nbr[4 * t + k]};
  aq_status s = rm_begin(r, olds, 2);
  if (s != AQ_OK) return s;
  if (k < 0) {
    int32_t mids[4] = {-1, -1, -1, -1}, pt[8];
    int ft[8];
    for (int jj = 0; jj < 3; jj++) {
      s = add_bnd_mid(r, t, jj, rm_outer(r, t, jj), &mids[jj]);
      if (s != AQ_OK) return s;
      (*added)++;
    }
    aq_q_elem_poly(m, t, mids, pt, ft);
    s = aq_q_split_hex(m, &r->ix, dom, pt, ft, t, added);
    return s == AQ_OK ? rm_end(r) : s;
  }
  int32_t mv, p[8];
  int fp[8];
  s = add_bnd_mid(r, t, j, rm_outer(r, t, j), &mv);
  if (s != AQ_OK) return s;
  (*added)++;
  if (tmpl_hex(r, t, j, mv, k, p, fp) != 6) return AQ_ERR_INTERNAL;
  s = aq_q_split_hex(m, &r->ix, dom, p, fp, r->nbr[4 * t + k], added);
  m->conn[4 * t] = -2;
  return s == AQ_OK ? rm_end(r) : s;
}

/* Corner index of quad e at a boundary node whose angle is nearly
 * straight or reflex (it cannot be repaired by smoothing), or -1. */
static int flat_corner(const aq_q_rm *r, int32_t e) {
  return aq_q_quad_flat_corner_bix(r->m, r->bix, r->m->conn + 4 * e);
}

/* Repair quad e with a flat boundary corner k: merged with a quad
 * neighbour into a hexagon (the flat node marked) and split again by the
 * hexagon plans (chord from the flat node, or new interior nodes).
 * *done = 1 if repaired; AQ_ERR_NOMEM on allocation failure. */
static aq_status repair_flat(aq_q_rm *r, int32_t e, int k, int *done, int32_t *added) {
  aq_mesh2d *m = r->m;
  *done = 0;
  double best = -INFINITY;
  int bj = -1;
  int32_t bp[8];
  int bf[8];
  for (int j = 0; j < 4; j++) {
    if (!rm_open(r, e, j)) continue;
    int32_t f = r->nbr[4 * e + j];
    if (aq_q_nverts(m, f) != 4) continue;
    int32_t pe[4], pf[4], p[8];
    int fe[4] = {0, 0, 0, 0}, ff[4] = {0, 0, 0, 0}, fp[8];
    for (int i = 0; i < 4; i++) {
      pe[i] = m->conn[4 * e + i];
      pf[i] = m->conn[4 * f + i];
    }
    fe[k] = 1;
    if (aq_q_merge_poly(pe, fe, 4, pf, ff, 4, pe[j], pe[(j + 1) & 3], p, fp) != 6 || !aq_q_poly_simple(p, 6))
      continue;
    int ch, fa, db;
    double q = aq_q_hex_plan(m, &r->ix, p, fp, &ch, &fa, &db);
    if (q > best) {
      best = q;
      bj = j;
      memcpy(bp, p, sizeof p);
      memcpy(bf, fp, sizeof fp);
    }
  }
  if (bj < 0 || best == -INFINITY) return AQ_OK;
  int32_t f = r->nbr[4 * e + bj], olds[2] = {e, f};
  aq_status s = rm_begin(r, olds, 2);
  if (s == AQ_OK) s = aq_q_split_hex(m, &r->ix, m->elem_domain[e], bp, bf, f, added);
  m->conn[4 * e] = -2;
  if (s == AQ_OK) s = rm_end(r);
  *done = 1;
  return s;
}

/* Polygon of path element path[i] (0 < i < np - 1) with its new nodes
 * mids[i], merged with the end triangle(s) it touches; p and fpv hold 12.
 * Returns the node count (0 if a merge fails). */
static int path_poly(const aq_q_rm *r, const int32_t *path, int32_t np, int32_t (*mids)[4],
                     int32_t i, int32_t *p, int *fpv) {
  const aq_mesh2d *m = r->m;
  int n = aq_q_elem_poly(m, path[i], mids[i], p, fpv);
  for (int side = 0; side < 2 && n; side++) {
    int32_t tri = side == 0 ? path[0] : path[np - 1];
    int32_t nb = side == 0 ? path[1] : path[np - 2];
    if (nb != path[i]) continue;
    int j = edge_to(r, tri, path[i]);
    int32_t none[4] = {-1, -1, -1, -1}, pa[8], pb[12];
    int fa[8], fb[12];
    int nt = aq_q_elem_poly(m, tri, none, pa, fa);
    memcpy(pb, p, sizeof(int32_t) * (size_t)n);
    memcpy(fb, fpv, sizeof(int) * (size_t)n);
    n = j < 0 ? 0
              : aq_q_merge_poly(pa, fa, nt, pb, fb, n, m->conn[4 * tri + j],
                                m->conn[4 * tri + (j + 1) % 3], p, fpv);
  }
  return n;
}

/* Shortest path of open edges from triangle t through quads to another
 * triangle of its domain.  The two triangles merge into the first and
 * last quads of the path, a new node goes on every edge between two
 * quads of the path, and each resulting hexagon is split into quads. */
/* Would the path (r->prev chain from end back to its start) give simple
 * hexagons?  Checked with placeholder ids for the new nodes.  Out: *bad,
 * the first element of the path that fails, or -1.  AQ_ERR_NOMEM. */
static aq_status path_bad_elem(aq_q_rm *r, int32_t end, int32_t *bad_out) {
  aq_mesh2d *m = r->m;
  int32_t np = 0;
  *bad_out = -1;
  for (int32_t y = end; y >= 0; y = r->prev[y]) np++;
  int32_t *path = aq_big_alloc((size_t)np * sizeof *path);
  int32_t (*mids)[4] = aq_big_alloc((size_t)np * sizeof *mids);
  if (!path || !mids) {
    free(path);
    free(mids);
    return AQ_ERR_NOMEM;
  }
  np = 0;
  for (int32_t y = end; y >= 0; y = r->prev[y]) path[np++] = y;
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
    int32_t p[12];
    int fpv[12];
    int n = path_poly(r, path, np, mids, i, p, fpv);
    int dup = n != 6;
    for (int a = 0; a < n && !dup; a++)
      for (int b = a + 1; b < n; b++)
        if (p[a] == p[b]) dup = 1;
    if (dup) bad = path[i];
  }
  free(path);
  free(mids);
  *bad_out = bad;
  return AQ_OK;
}

/* Shortest path of open edges from triangle t through quads to another
 * triangle of its domain, avoiding quads whose hexagon would not be
 * simple.  Out: *end_out, the triangle it ends at (-1 if none), the path
 * left in the r->prev chain from there back to t, and its element count
 * in *np (both triangles included).  AQ_ERR_NOMEM. */
static aq_status path_find(aq_q_rm *r, int32_t t, int32_t *end_out, int32_t *np) {
  aq_mesh2d *m = r->m;
  int32_t end = -1, nblocked = 0, blocked[16];
  aq_status s = AQ_OK;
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
      int k = aq_q_nverts(m, x);
      for (int j = 0; j < k && end < 0; j++) {
        if (!rm_open(r, x, j)) continue;
        int32_t n = r->nbr[4 * x + j];
        if (r->stamp[n] == r->cur) continue;
        if (aq_q_nverts(m, n) == 3 && x == t) continue; /* reached again through a quad */
        r->stamp[n] = r->cur;
        r->prev[n] = x;
        if (aq_q_nverts(m, n) == 3) end = n;
        else r->queue[tail++] = n;
      }
    }
    if (end < 0) break;
    int32_t bad;
    if ((s = path_bad_elem(r, end, &bad)) != AQ_OK) end = -1;
    if (s != AQ_OK || bad < 0) break;
    blocked[nblocked++] = bad;
    end = -1;
  }
  *np = 0;
  if (end >= 0)
    for (int32_t y = end; y >= 0; y = r->prev[y]) (*np)++;
  *end_out = end;
  return s;
}

/* Triangle t and the other triangle path_find reaches are joined: the
 * two merge into the first and last quads of the path, a new node goes
 * on every edge between two quads of the path, and each resulting
 * hexagon is split into quads.  *found = 0 if there is no such path. */
static aq_status split_path(aq_q_rm *r, int32_t t, int *found, int32_t *added) {
  aq_mesh2d *m = r->m;
  int32_t np = 0, end = -1;
  aq_status s = path_find(r, t, &end, &np);
  *found = end >= 0;
  if (s != AQ_OK || end < 0) return s;
  np = 0;
  for (int32_t y = end; y >= 0; y = r->prev[y]) r->queue[np++] = y;
  int32_t *path = r->queue; /* path[0] = end triangle, path[np-1] = t */
  int32_t dom = m->elem_domain[t];
  s = rm_begin(r, path, np);
  if (s != AQ_OK) return s;
  int32_t (*mids)[4] = aq_big_alloc((size_t)np * sizeof *mids);
  if (!mids) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < np; i++)
    for (int j = 0; j < 4; j++) mids[i][j] = -1;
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
    s = aq_q_add_node(m, xy, AQ_NODE_INTERIOR, -1, 0.0, 0.5 * (m->spacing[a] + m->spacing[b]), &v);
    (*added)++;
    mids[i][j0] = v;
    mids[i + 1][j1] = v;
  }
  /* polygons: the first and last quads absorb their triangles */
  for (int32_t i = 1; i + 1 < np && s == AQ_OK; i++) {
    int32_t p[12];
    int fpv[12];
    int n = path_poly(r, path, np, mids, i, p, fpv);
    if (n != 6) {
      s = AQ_ERR_INTERNAL;
      break;
    }
    s = aq_q_split_hex(m, &r->ix, dom, p, fpv, path[i], added);
  }
  if (s == AQ_OK) {
    m->conn[4 * path[0]] = -2;
    m->conn[4 * path[np - 1]] = -2;
  }
  free(mids);
  return s == AQ_OK ? rm_end(r) : s;
}

/* Edge of element f that is edge j of element e, or -1. */
static int twin_edge(const aq_mesh2d *m, int32_t e, int j, int32_t f) {
  int ke = aq_q_nverts(m, e), kf = aq_q_nverts(m, f);
  int32_t a = m->conn[4 * e + j], b = m->conn[4 * e + (j + 1) % ke];
  for (int k = 0; k < kf; k++)
    if (m->conn[4 * f + k] == b && m->conn[4 * f + (k + 1) % kf] == a) return k;
  return -1;
}

/* The far template: a triangle path[0] without a good outer edge of its
 * own, a path of quads path[1..n-1] to one with outer edge jo, a new node
 * on each edge between two quads of the path and one on the outer edge
 * (ids[i], 1 <= i < n: on the edge path[i] -> path[i+1], ids[n-1] on
 * jo).  The triangle merges into path[1]; every quad of the path becomes
 * a hexagon.  Fills polys[i] / flats[i] (1 <= i < n); 0 if one is not a
 * simple hexagon. */
static int far_polys(const aq_q_rm *r, const int32_t *path, int n, int jo, const int32_t *ids,
                     int32_t (*polys)[12], int (*flats)[12]) {
  const aq_mesh2d *m = r->m;
  for (int i = 1; i < n; i++) {
    int32_t e = path[i], mids[4] = {-1, -1, -1, -1}, pq[12];
    int fq[12], nq;
    int j0 = i + 1 < n ? edge_to(r, e, path[i + 1]) : jo;
    if (j0 < 0) return 0;
    mids[j0] = ids[i];
    if (i > 1) {
      int jp = edge_to(r, path[i - 1], e), j1 = jp < 0 ? -1 : twin_edge(m, path[i - 1], jp, e);
      if (j1 < 0 || j1 == j0) return 0;
      mids[j1] = ids[i - 1];
    }
    nq = aq_q_elem_poly(m, e, mids, pq, fq);
    if (i == 1) {
      int32_t t = path[0], none[4] = {-1, -1, -1, -1}, pt[8];
      int ft[8], jt = edge_to(r, t, e);
      if (jt < 0) return 0;
      int nt = aq_q_elem_poly(m, t, none, pt, ft);
      nq = aq_q_merge_poly(pt, ft, nt, pq, fq, nq, m->conn[4 * t + jt], m->conn[4 * t + (jt + 1) % 3],
                           polys[i], flats[i]);
    } else {
      memcpy(polys[i], pq, sizeof pq);
      memcpy(flats[i], fq, sizeof fq);
    }
    if (nq != 6 || !aq_q_poly_simple(polys[i], 6)) return 0;
  }
  return 1;
}

/* Quality of the far template on path / jo (the worst over its hexagon
 * plans), its node cost in *cost; trial nodes are written past the last
 * node (capacity for n more needed).  -INFINITY if it cannot be made. */
static double far_eval(aq_q_rm *r, const int32_t *path, int n, int jo, int *cost) {
  aq_mesh2d *m = r->m;
  int32_t ids[AQ_QUAD_FAR_MAX + 2], polys[AQ_QUAD_FAR_MAX + 2][12];
  int flats[AQ_QUAD_FAR_MAX + 2][12];
  for (int i = 1; i < n; i++) {
    int32_t e = path[i], v = ids[i] = m->nnodes + i - 1;
    int j = i + 1 < n ? edge_to(r, e, path[i + 1]) : -1;
    if (i + 1 == n) {
      bnd_mid(r, e, jo, rm_outer(r, e, jo), m->xy + 2 * v);
    } else if (j >= 0) {
      int32_t a = m->conn[4 * e + j], b = m->conn[4 * e + (j + 1) % 4];
      m->xy[2 * v] = 0.5 * (m->xy[2 * a] + m->xy[2 * b]);
      m->xy[2 * v + 1] = 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1]);
    }
  }
  if (!far_polys(r, path, n, jo, ids, polys, flats)) return -INFINITY;
  double q = INFINITY;
  *cost = n - 1;
  for (int i = 1; i < n; i++) {
    int ch, fa, db;
    double v = aq_q_hex_plan(m, &r->ix, polys[i], flats[i], &ch, &fa, &db);
    if (v < q) q = v;
    *cost += db >= 0 ? 2 : ch < 0 && fa >= 0 ? 1 : 0;
  }
  return q;
}

/* How one leftover triangle t is converted without a partner: the
 * template on its own outer edge j with quad neighbour k (n = 0), or the
 * far template along path[0..n-1] to outer edge j of path[n-1]. */
typedef struct lplan {
  int32_t path[AQ_QUAD_FAR_MAX + 2];
  int n, j, k, cost;
  double q;
} lplan;

/* The cheapest far template of t: a breadth-first search through quads,
 * level by level, up to AQ_QUAD_FAR_MAX quads; at the first level with a good
 * one (quality AQ_QUAD_TMPL_PAIR_QMIN or more, its node near its edge's middle)
 * the best of that level.  0 if none. */
static int far_best(aq_q_rm *r, int32_t t, lplan *pl) {
  aq_mesh2d *m = r->m;
  int found = 0;
  r->cur++;
  int32_t head = 0, tail = 0;
  r->queue[tail++] = t;
  r->stamp[t] = r->cur;
  r->prev[t] = -1;
  for (int level = 1; level <= AQ_QUAD_FAR_MAX && head < tail && !found; level++) {
    int32_t end = tail;
    for (; head < end; head++) {
      int32_t x = r->queue[head];
      for (int j = 0; j < aq_q_nverts(m, x); j++) {
        if (!rm_open(r, x, j)) continue;
        int32_t y = r->nbr[4 * x + j];
        if (r->stamp[y] == r->cur || aq_q_nverts(m, y) != 4) continue;
        r->stamp[y] = r->cur;
        r->prev[y] = x;
        r->queue[tail++] = y;
      }
    }
    /* the quads of this level with an outer edge */
    for (int32_t i = end; i < tail; i++) {
      int32_t y = r->queue[i], path[AQ_QUAD_FAR_MAX + 2];
      for (int jo = 0; jo < 4; jo++) {
        if (rm_outer(r, y, jo) == -1 || !bnd_mid_near(r, y, jo)) continue;
        int n = level + 1;
        for (int32_t z = y, l = n - 1; z >= 0 && l >= 0; z = r->prev[z], l--) path[l] = z;
        int c = 0;
        double q = far_eval(r, path, n, jo, &c);
        if (q < AQ_QUAD_TMPL_PAIR_QMIN || (found && (c > pl->cost || (c == pl->cost && q <= pl->q))))
          continue;
        found = 1;
        memcpy(pl->path, path, sizeof path);
        pl->n = n;
        pl->j = jo;
        pl->k = -1;
        pl->cost = c;
        pl->q = q;
      }
    }
  }
  return found;
}

/* Room for the trial nodes the template evaluations write past the last
 * node (a far template's path adds up to AQ_QUAD_FAR_MAX + 2).
 * AQ_ERR_NOMEM. */
static aq_status reserve_trial_nodes(aq_mesh2d *m) {
  if (m->nnodes + AQ_QUAD_FAR_MAX + 2 > m->cap_nodes)
    return aq_mesh2d_reserve(m, m->nnodes + AQ_QUAD_FAR_MAX + 64, m->cap_elems);
  return AQ_OK;
}

/* The plan for leftover t (the trial nodes' room reserved,
 * reserve_trial_nodes): its own template if good (quality
 * AQ_QUAD_TMPL_PAIR_QMIN or more, merged with a quad, its node near its edge's
 * middle), else the far template.  0 if neither. */
static int leftover_plan(aq_q_rm *r, int32_t t, lplan *pl) {
  int j, k = -1, c = 0;
  double q = tmpl_best(r, t, &j, &k, &c);
  if (j >= 0 && k >= 0 && q >= AQ_QUAD_TMPL_PAIR_QMIN && bnd_mid_near(r, t, j)) {
    pl->n = 0;
    pl->path[0] = t;
    pl->j = j;
    pl->k = k;
    pl->cost = c;
    pl->q = q;
    return 1;
  }
  return far_best(r, t, pl);
}

/* The elements a plan rewrites (at most AQ_QUAD_FAR_MAX + 2). */
static int plan_elems(const aq_q_rm *r, const lplan *pl, int32_t *el) {
  if (pl->n == 0) {
    el[0] = pl->path[0];
    el[1] = r->nbr[4 * pl->path[0] + pl->k];
    return 2;
  }
  memcpy(el, pl->path, sizeof(int32_t) * (size_t)pl->n);
  return pl->n;
}

/* 1 if no node of an element plan a rewrites is a node of an element
 * plan b rewrites: a's change then leaves b valid as it was. */
static int plans_apart(const aq_q_rm *r, const lplan *a, const lplan *b) {
  const aq_mesh2d *m = r->m;
  int32_t ea[AQ_QUAD_FAR_MAX + 2], eb[AQ_QUAD_FAR_MAX + 2];
  int na = plan_elems(r, a, ea), nb = plan_elems(r, b, eb);
  for (int i = 0; i < na; i++)
    for (int ii = 0; ii < aq_q_nverts(m, ea[i]); ii++)
      for (int k = 0; k < nb; k++)
        for (int kk = 0; kk < aq_q_nverts(m, eb[k]); kk++)
          if (m->conn[4 * ea[i] + ii] == m->conn[4 * eb[k] + kk]) return 0;
  return 1;
}

/* Make the far template of pl (see far_polys). */
static aq_status apply_far(aq_q_rm *r, const lplan *pl, int32_t *added) {
  aq_mesh2d *m = r->m;
  const int32_t *path = pl->path;
  int n = pl->n;
  int32_t dom = m->elem_domain[path[0]], ids[AQ_QUAD_FAR_MAX + 2], polys[AQ_QUAD_FAR_MAX + 2][12];
  int flats[AQ_QUAD_FAR_MAX + 2][12];
  aq_status s = rm_begin(r, path, n);
  for (int i = 1; i < n && s == AQ_OK; i++) {
    int32_t e = path[i];
    if (i + 1 == n) {
      s = add_bnd_mid(r, e, pl->j, rm_outer(r, e, pl->j), &ids[i]);
    } else {
      int j = edge_to(r, e, path[i + 1]);
      if (j < 0) return AQ_ERR_INTERNAL;
      int32_t a = m->conn[4 * e + j], b = m->conn[4 * e + (j + 1) % 4];
      double xy[2] = {0.5 * (m->xy[2 * a] + m->xy[2 * b]), 0.5 * (m->xy[2 * a + 1] + m->xy[2 * b + 1])};
      s = aq_q_add_node(m, xy, AQ_NODE_INTERIOR, -1, 0.0, 0.5 * (m->spacing[a] + m->spacing[b]), &ids[i]);
    }
    (*added)++;
  }
  if (s != AQ_OK) return s;
  /* all polygons first: the splits rewrite the path's slots */
  if (!far_polys(r, path, n, pl->j, ids, polys, flats)) return AQ_ERR_INTERNAL;
  for (int i = 1; i < n && s == AQ_OK; i++) s = aq_q_split_hex(m, &r->ix, dom, polys[i], flats[i], path[i], added);
  if (s != AQ_OK) return s;
  m->conn[4 * path[0]] = -2;
  return rm_end(r);
}

static aq_status apply_plan(aq_q_rm *r, const lplan *pl, int32_t *added) {
  return pl->n == 0 ? apply_template(r, pl->path[0], pl->j, pl->k, added) : apply_far(r, pl, added);
}

/* Leftover triangles t and u of one domain, which a split path of np
 * elements would join (one new node per inner edge of the path, np - 3,
 * or more): if each can be converted alone (leftover_plan) with fewer
 * nodes in all (half as many with a far template), and the two plans
 * touch no common node, they are.  The second is judged again once the
 * first is made (its first plan stays valid: the two are apart).
 * *done = 1 if both were made.  AQ_ERR_NOMEM. */
static aq_status pair_by_templates(aq_q_rm *r, int32_t t, int32_t u, int32_t np,
                                   int32_t *added, int *done) {
  *done = 0;
  if (np - 3 <= 2) return AQ_OK; /* two templates add at least two nodes */
  lplan pa, pb, pc;
  aq_status s = reserve_trial_nodes(r->m);
  if (s != AQ_OK) return s;
  if (!leftover_plan(r, t, &pa) || !leftover_plan(r, u, &pb)) return AQ_OK;
  /* a far template re-splits more quads: only for a clearly longer path */
  if ((pa.n || pb.n ? 2 : 1) * (pa.cost + pb.cost) >= np - 3) return AQ_OK;
  if (pb.q > pa.q) { /* the better one first */
    pc = pa;
    pa = pb;
    pb = pc;
  }
  if (!plans_apart(r, &pa, &pb)) return AQ_OK;
  s = apply_plan(r, &pa, added);
  if (s == AQ_OK) s = reserve_trial_nodes(r->m);
  if (s != AQ_OK) return s;
  if (leftover_plan(r, pb.path[0], &pc)) pb = pc;
  *done = 1;
  return apply_plan(r, &pb, added);
}

/* The odd domain dom's last triangle (moved next to an outer edge by the
 * pairing) gets the best template placement.  AQ_ERR_QUAD if none of its
 * triangles has an outer edge. */
static aq_status convert_odd_residual(aq_q_rm *r, int32_t dom, int32_t *tpts, aq_diag *d) {
  aq_mesh2d *m = r->m;
  int32_t tt = -1;
  int jj = -1, kk = -1;
  double bq = -INFINITY;
  aq_status s = AQ_OK;
  if (m->nnodes + 1 > m->cap_nodes) s = aq_mesh2d_reserve(m, m->nnodes + 16, m->cap_elems);
  if (s != AQ_OK) return s;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (m->elem_domain[e] != dom || aq_q_nverts(m, e) != 3) continue;
    for (int j = 0; j < 3; j++) {
      if (rm_outer(r, e, j) == -1) continue;
      int k;
      double q = tmpl_eval(r, e, j, &k, NULL);
      if (tt < 0 || q > bq) {
        bq = q;
        tt = e;
        jj = j;
        kk = k;
      }
    }
  }
  if (tt < 0)
    return aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                       "domain %d: an odd number of triangles remains and none "
                       "can reach an outer boundary edge (all its edges are "
                       "interfaces; parity control must make it even)", (int)dom);
  return apply_template(r, tt, jj, kk, tpts);
}

/* The other triangles of domain dom, in pairs: by templates of their
 * own where that is cheaper and good, else along a split path.
 * AQ_ERR_QUAD if a triangle has no partner (*stranded = 1). */
static aq_status convert_pairs(aq_q_rm *r, int32_t dom, int32_t *tpts, int *stranded, aq_diag *d) {
  aq_mesh2d *m = r->m;
  aq_status s = AQ_OK;
  for (int32_t e = 0; e < m->nelems && s == AQ_OK; e++) {
    if (m->elem_domain[e] != dom || aq_q_nverts(m, e) != 3) continue;
    int found = 0, done = 0;
    int32_t np = 0, u = -1;
    s = path_find(r, e, &u, &np);
    if (s == AQ_OK && u >= 0) s = pair_by_templates(r, e, u, np, tpts, &done);
    if (s != AQ_OK) break;
    if (done) continue;
    s = split_path(r, e, &found, tpts);
    if (s != AQ_OK) break;
    if (!found) {
      *stranded = 1;
      return aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                         "domain %d: a residual triangle is not connected to any "
                         "other residual triangle of its domain", (int)dom);
    }
  }
  return s;
}

/* Quads with a straight corner at a boundary node (a last-resort
 * pairing made them): re-split with a neighbour, in up to
 * AQ_QUAD_FLAT_REPAIR_ROUNDS rounds (each over the quads that exist at
 * its start: a repair's new quads wait for the next round). */
static aq_status repair_flat_corners(aq_q_rm *r, int32_t *tpts) {
  aq_mesh2d *m = r->m;
  aq_status s = AQ_OK;
  for (int round = 0; round < AQ_QUAD_FLAT_REPAIR_ROUNDS && s == AQ_OK; round++) {
    int any = 0;
    int32_t ne_round = m->nelems;
    for (int32_t e = 0; e < ne_round && s == AQ_OK; e++) {
      if (aq_q_nverts(m, e) != 4) continue;
      int k = flat_corner(r, e);
      if (k < 0) continue;
      int done = 0;
      int32_t dummy = 0;
      s = repair_flat(r, e, k, &done, tpts ? &tpts[m->elem_domain[e]] : &dummy);
      if (done) any = 1;
    }
    if (!any) break;
  }
  return s;
}

static void rm_free(aq_q_rm *r) {
  free(r->chg);
  free(r->nbr);
  free(r->stamp);
  free(r->prev);
  free(r->queue);
  aq_q_elem_index_free(&r->ix);
}

aq_status aq_quad_remove_triangles(aq_q_ctx *ctx, int *stranded, aq_diag *d) {
  aq_mesh2d *m = ctx->m;
  int dummy = 0;
  if (!stranded) stranded = &dummy;
  *stranded = 0;
  int32_t *tpts = ctx->tpts;
  /* triangles per domain, and whether any quad has a flat boundary
   * corner: with neither there is nothing to do (the usual case after
   * the pairing), and the adjacency is not built */
  int32_t *ntri = calloc((size_t)m->ndomains + 1, sizeof *ntri);
  if (!ntri) return AQ_ERR_NOMEM;
  int work = 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (aq_q_nverts(m, e) == 3) {
      ntri[m->elem_domain[e]]++;
      work = 1;
    } else if (!work && aq_q_quad_flat_corner_bix(m, &ctx->bix, m->conn + 4 * e) >= 0) {
      work = 1;
    }
  }
  if (!work) {
    free(ntri);
    return AQ_OK;
  }
  aq_q_rm r;
  memset(&r, 0, sizeof r);
  r.m = m;
  r.bnd = ctx->bnd;
  r.bix = &ctx->bix;
  aq_status s = rm_refresh(&r);
  for (int32_t dom = 0; dom < m->ndomains && s == AQ_OK; dom++) {
    if (ntri[dom] == 0) continue;
    if (ntri[dom] % 2) s = convert_odd_residual(&r, dom, &tpts[dom], d);
    if (s == AQ_OK) s = convert_pairs(&r, dom, &tpts[dom], stranded, d);
  }
  if (s == AQ_OK) s = repair_flat_corners(&r, tpts);
  aq_q_compact_elems(m); /* the removed elements' slots */
  free(ntri);
  rm_free(&r);
  return s;
}
