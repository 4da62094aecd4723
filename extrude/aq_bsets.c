/* aq_bsets.c -- the top, bottom and lateral boundary sets of a 3D mesh
 * (aq_bsets.h). */
#include "aq_bsets.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


double aq_face_area(const double *xyz, const int32_t *v, int n) {
  const double *p0 = xyz + 3 * (size_t)v[0], *p1 = xyz + 3 * (size_t)v[1], *p2 = xyz + 3 * (size_t)v[2];
  if (n == 3) {
    double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double b[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
  /* bilinear x(u,w) over [-1,1]^2; area = integral of |x_u x x_w| (2x2 Gauss) */
  const double *p3 = xyz + 3 * (size_t)v[3], g = 1.0 / sqrt(3.0);
  double area = 0.0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      double u = i ? g : -g, w = j ? g : -g, xu[3], xw[3];
      for (int k = 0; k < 3; k++) {
        xu[k] = 0.25 * ((1 - w) * (p1[k] - p0[k]) + (1 + w) * (p2[k] - p3[k]));
        xw[k] = 0.25 * ((1 - u) * (p3[k] - p0[k]) + (1 + u) * (p2[k] - p1[k]));
      }
      double c[3] = {xu[1] * xw[2] - xu[2] * xw[1], xu[2] * xw[0] - xu[0] * xw[2],
                     xu[0] * xw[1] - xu[1] * xw[0]};
      area += sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
  return area;
}

void aq_bsets_free(aq_bsets *b) {
  if (!b) return;
  for (int32_t i = 0; i < b->nsets; i++) {
    aq_bset *t = &b->set[i];
    free(t->bulk_node);
    free(t->types);
    free(t->offsets);
    free(t->conn);
    free(t->bulk_elem);
    free(t->bulk_face);
  }
  free(b->set);
  memset(b, 0, sizeof *b);
}

/* Allocate set t for nf faces (node arrays sized for 4 nodes a face). */
static int bset_alloc(aq_bset *t, int32_t nf) {
  size_t n = (size_t)nf + 1;
  t->types = malloc(n);
  t->offsets = malloc(sizeof(int32_t) * (n + 1));
  t->conn = malloc(sizeof(int32_t) * 4 * n);
  t->bulk_elem = malloc(sizeof(int32_t) * n);
  t->bulk_face = malloc(n);
  t->bulk_node = malloc(sizeof(int32_t) * 4 * n);
  if (!t->types || !t->offsets || !t->conn || !t->bulk_elem || !t->bulk_face || !t->bulk_node)
    return 0;
  t->offsets[0] = 0;
  return 1;
}

/* Add outer face (cell c, OpenGeoSys face g with 3D nodes v[n]) to t,
 * with 3D node ids in conn (number_nodes makes them local). */
static void bset_add(aq_bset *t, const aq_mesh3d *m, int32_t c, int g, const int32_t *v, int n) {
  int32_t k = t->nfaces++, at = t->offsets[k];
  for (int j = 0; j < n; j++) t->conn[at + j] = v[j];
  t->offsets[k + 1] = at + n;
  t->types[k] = n == 3 ? AQ_VTK_TRIANGLE : AQ_VTK_QUAD;
  t->bulk_elem[k] = c;
  t->bulk_face[k] = (uint8_t)g;
  t->area += aq_face_area(m->xyz, v, n);
}

/* Reorder t's faces: quads first, then triangles, each in their order
 * (readers that keep one block per cell type get two).  AQ_ERR_NOMEM. */
static aq_status group_by_type(aq_bset *t) {
  int32_t nf = t->nfaces, nq = 0;
  for (int32_t k = 0; k < nf; k++) nq += t->types[k] == AQ_VTK_QUAD;
  if (nq == 0 || nq == nf) return AQ_OK;
  int32_t *conn = malloc(sizeof(int32_t) * ((size_t)t->offsets[nf] + 1));
  int32_t *off = malloc(sizeof(int32_t) * ((size_t)nf + 1)), *elem = malloc(sizeof(int32_t) * ((size_t)nf + 1));
  uint8_t *face = malloc((size_t)nf + 1);
  if (!conn || !off || !elem || !face) {
    free(conn); free(off); free(elem); free(face);
    return AQ_ERR_NOMEM;
  }
  int32_t j = 0;
  off[0] = 0;
  for (int pass = 0; pass < 2; pass++)
    for (int32_t k = 0; k < nf; k++) {
      if ((t->types[k] == AQ_VTK_QUAD) != (pass == 0)) continue;
      int32_t n = t->offsets[k + 1] - t->offsets[k];
      memcpy(conn + off[j], t->conn + t->offsets[k], sizeof(int32_t) * (size_t)n);
      off[j + 1] = off[j] + n;
      elem[j] = t->bulk_elem[k];
      face[j] = t->bulk_face[k];
      j++;
    }
  for (int32_t k = 0; k < nf; k++) t->types[k] = k < nq ? AQ_VTK_QUAD : AQ_VTK_TRIANGLE;
  free(t->conn); free(t->offsets); free(t->bulk_elem); free(t->bulk_face);
  t->conn = conn; t->offsets = off; t->bulk_elem = elem; t->bulk_face = face;
  return AQ_OK;
}

/* Number t's nodes in the order its faces first use them.  local[]: -1
 * for every 3D node on entry and on return. */
static void number_nodes(aq_bset *t, int32_t *local) {
  for (int32_t i = 0; i < t->offsets[t->nfaces]; i++) {
    int32_t v = t->conn[i];
    if (local[v] < 0) {
      local[v] = t->nnodes;
      t->bulk_node[t->nnodes++] = v;
    }
    t->conn[i] = local[v];
  }
  for (int32_t j = 0; j < t->nnodes; j++) local[t->bulk_node[j]] = -1;
}

/* What the build knows about the mesh: the outline edges of the base
 * mesh (an open-addressing set of node pairs) and the bottom node of each
 * node column. */
typedef struct bs_ctx {
  const aq_mesh3d *m;
  uint64_t *edge;     /* [cap] (min << 32 | max) + 1 of outline edges, 0 empty */
  size_t cap;
  int32_t *bottom;    /* [base nnodes] the 3D node at the bottom of the column */
  uint8_t *on_outline; /* [base nnodes] 1: an end of an outline edge          */
} bs_ctx;

static size_t edge_slot(const bs_ctx *X, uint64_t key) {
  uint64_t z = key + 0x9E3779B97F4A7C15ull; /* splitmix64's finaliser: every key bit counts */
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  size_t h = (size_t)(z ^ (z >> 31)) & (X->cap - 1);
  while (X->edge[h] && X->edge[h] != key) h = (h + 1) & (X->cap - 1);
  return h;
}

static uint64_t edge_key(int32_t a, int32_t b) {
  return a < b ? ((uint64_t)a << 32 | (uint32_t)b) + 1 : ((uint64_t)b << 32 | (uint32_t)a) + 1;
}

/* The outline edges of base: element edges that one element uses. */
static int build_outline(bs_ctx *X, const aq_mesh2d *base) {
  size_t need = 8 * (size_t)base->nelems + 16;
  X->cap = 16;
  while (X->cap < need) X->cap <<= 1;
  X->edge = calloc(X->cap, sizeof *X->edge);
  uint8_t *used = calloc(X->cap, 1);
  if (!X->edge || !used) { free(used); return 0; }
  for (int32_t e = 0; e < base->nelems; e++) {
    const int32_t *q = base->conn + 4 * (size_t)e;
    int nv = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < nv; j++) {
      uint64_t k = edge_key(q[j], q[(j + 1) % nv]);
      size_t h = edge_slot(X, k);
      X->edge[h] = k;
      if (used[h] < 2) used[h]++;
    }
  }
  X->on_outline = calloc((size_t)base->nnodes + 1, 1);
  if (!X->on_outline) { free(used); return 0; }
  for (size_t h = 0; h < X->cap; h++) { /* keep the edges one element uses */
    if (!X->edge[h]) continue;
    if (used[h] != 1) {
      X->edge[h] = UINT64_MAX; /* a tombstone, never a key */
    } else {
      uint64_t k = X->edge[h] - 1;
      X->on_outline[k >> 32] = X->on_outline[(uint32_t)k] = 1;
    }
  }
  free(used);
  return 1;
}

static int is_outline(const bs_ctx *X, int32_t a, int32_t b) {
  if (!X->on_outline[a] || !X->on_outline[b]) return 0;
  uint64_t k = edge_key(a, b);
  return X->edge[edge_slot(X, k)] == k;
}

/* The set of face v[n] of cell c: 0 top, 1 bottom, 2 + domain lateral,
 * -1 an inner face.  A vertical face (over two 2D nodes) is outer when
 * its 2D edge is an outline edge; another face when all its nodes are on
 * the top (level 0) or all at the bottom of their columns: no cell can
 * lie above the top or below the bottom. */
static int32_t face_set(const bs_ctx *X, int32_t c, const int32_t *v, int n) {
  const aq_mesh3d *m = X->m;
  int32_t a = m->node2d[v[0]], b = -1;
  int distinct = 1, top = 1, bottom = 1;
  for (int j = 0; j < n; j++) {
    int32_t i2 = m->node2d[v[j]];
    top &= m->node_level[v[j]] == 0;
    bottom &= X->bottom[i2] == v[j];
    if (i2 == a || i2 == b) continue;
    if (b < 0) b = i2;
    distinct++;
  }
  if (distinct <= 2) return b >= 0 && is_outline(X, a, b) ? 2 + m->domain[c] : -1;
  return top ? 0 : bottom ? 1 : -1;
}

/* 1 if a face of cell c may be outer: one of its nodes is on the top, at
 * the bottom of its column or over an outline node (most cells of a deep
 * mesh are none of these, and are passed over after reading their nodes
 * once). */
static int may_touch_outside(const bs_ctx *X, int32_t c) {
  const aq_mesh3d *m = X->m;
  for (int32_t k = m->offsets[c]; k < m->offsets[c + 1]; k++) {
    int32_t v = m->conn[k], i2 = m->node2d[v];
    if (m->node_level[v] == 0 || X->bottom[i2] == v || X->on_outline[i2]) return 1;
  }
  return 0;
}

/* One pass over every face of every cell: count (fill 0) or fill the
 * sets (fill 1; slot_set[k]: the set of kind k, -1 none). */
static void visit_faces(const bs_ctx *X, int fill, int32_t *count, const int32_t *slot_set,
                        aq_bsets *out) {
  const aq_mesh3d *m = X->m;
  for (int32_t c = 0; c < m->ncells; c++) {
    if (!may_touch_outside(X, c)) continue;
    for (int g = 0; g < aq_cell_nfaces(m->types[c]); g++) {
      int loc[4], n = aq_cell_face_ogs(m->types[c], g, loc);
      int32_t v[4];
      for (int j = 0; j < n; j++) v[j] = m->conn[m->offsets[c] + loc[j]];
      int32_t k = face_set(X, c, v, n);
      if (k < 0) continue;
      if (!fill) count[k]++;
      else bset_add(&out->set[slot_set[k]], m, c, g, v, n);
    }
  }
}

/* The bottom node of every column: its node of the highest level. */
static int build_bottom(bs_ctx *X, int32_t nbase) {
  const aq_mesh3d *m = X->m;
  X->bottom = malloc(sizeof(int32_t) * ((size_t)nbase + 1));
  if (!X->bottom) return 0;
  for (int32_t i = 0; i < nbase; i++) X->bottom[i] = -1;
  for (int32_t v = 0; v < m->nnodes; v++) {
    int32_t i2 = m->node2d[v], w = X->bottom[i2];
    if (w < 0 || m->node_level[v] > m->node_level[w]) X->bottom[i2] = v;
  }
  return 1;
}

aq_status aq_bsets_build(const aq_mesh3d *m, const aq_mesh2d *base, aq_bsets *out, aq_diag *d) {
  memset(out, 0, sizeof *out);
  if (!m || !base || m->nnodes2d != base->nnodes)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_bsets_build: no mesh, or not extruded over base");
  bs_ctx X = {m, NULL, 0, NULL, NULL};
  int32_t nk = 2 + base->ndomains;
  int32_t *count = calloc((size_t)nk, sizeof *count), *slot_set = malloc(sizeof(int32_t) * (size_t)nk);
  int32_t *local = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  out->set = calloc((size_t)nk, sizeof *out->set);
  aq_status s = AQ_OK;
  if (!count || !slot_set || !local || !out->set || !build_outline(&X, base) ||
      !build_bottom(&X, base->nnodes)) {
    s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (boundary sets)");
    goto done;
  }
  visit_faces(&X, 0, count, NULL, out);
  for (int32_t k = 0; k < nk; k++) {
    slot_set[k] = -1;
    if (k >= 2 && count[k] == 0) continue;
    aq_bset *t = &out->set[out->nsets];
    t->kind = k == 0 ? AQ_BSET_TOP : k == 1 ? AQ_BSET_BOTTOM : AQ_BSET_LATERAL;
    t->domain = k >= 2 ? k - 2 : -1;
    slot_set[k] = out->nsets++;
    out->nfaces += count[k];
    if (!bset_alloc(t, count[k])) {
      s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (boundary sets)");
      goto done;
    }
  }
  visit_faces(&X, 1, count, slot_set, out);
  for (int32_t v = 0; v < m->nnodes; v++) local[v] = -1;
  for (int32_t i = 0; i < out->nsets && !s; i++) {
    if (group_by_type(&out->set[i]))
      s = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (boundary sets)");
    else
      number_nodes(&out->set[i], local);
  }
done:
  free(X.edge);
  free(X.bottom);
  free(X.on_outline);
  free(count);
  free(slot_set);
  free(local);
  return s;
}
