/* aq_extrude.c -- 2D mesh x layer stack -> columns of 3D cells
 * (aq_extrude.h describes the numbering and the pinch-out cases). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "aq_alloc.h"
#include "aq_extrude.h"

void aq_mesh3d_destroy(aq_mesh3d *m) {
  if (!m) return;
  free(m->xyz);
  free(m->elevation);
  free(m->node2d);
  free(m->node_level);
  free(m->types);
  free(m->offsets);
  free(m->conn);
  free(m->material);
  free(m->layer);
  free(m->sublayer);
  free(m->domain);
  free(m);
}

int32_t aq_mesh3d_count_type(const aq_mesh3d *m, int type) {
  if (!m) return 0;
  if (type == 0) return m->ncells;
  int32_t n = 0;
  for (int32_t c = 0; c < m->ncells; c++) n += m->types[c] == type;
  return n;
}

/* ------------------------------------------------------------------------ */
/* Cell emission: one pass counts, a second pass fills.                      */
/* ------------------------------------------------------------------------ */

typedef struct emitter {
  int counting;       /* 1: only count cells and connectivity      */
  int64_t nc, nconn;  /* cells and connectivity entries so far     */
  int64_t ndropped;
  aq_mesh3d *m;       /* filled when !counting                     */
  int32_t mat, lay, sub, dom; /* cell data of the current slot     */
  int mat_domain;     /* 1: material from domain_material[dom]     */
  const int32_t *domain_material; /* the stack's                   */
  uint8_t only_type;  /* 0: every cell; else only cells of this type */
  int count_dropped;  /* 1: this pass counts the dropped slots     */
} emitter;

static void put(emitter *E, uint8_t type, const int32_t *v, int n) {
  if (E->only_type && type != E->only_type) return;
  if (!E->counting) {
    aq_mesh3d *m = E->m;
    int32_t c = (int32_t)E->nc;
    m->types[c] = type;
    memcpy(m->conn + E->nconn, v, sizeof(int32_t) * (size_t)n);
    m->offsets[c + 1] = (int32_t)(E->nconn + n);
    m->material[c] = E->mat_domain ? E->domain_material[E->dom] : E->mat;
    m->layer[c] = E->lay;
    m->sublayer[c] = E->sub;
    m->domain[c] = E->dom;
  }
  E->nc++;
  E->nconn += n;
}

/* One triangle column slot: bottom nodes b[], top nodes t[] over a CCW
 * 2D triangle.  b[j] == t[j] where vertical edge j collapsed. */
static void emit_tri(emitter *E, const int32_t b[3], const int32_t t[3]) {
  int mask = (b[0] == t[0]) | (b[1] == t[1]) << 1 | (b[2] == t[2]) << 2;
  int32_t v[6];
  switch (mask) {
  case 0:
    v[0] = b[0]; v[1] = b[2]; v[2] = b[1];
    v[3] = t[0]; v[4] = t[2]; v[5] = t[1];
    put(E, AQ_VTK_WEDGE, v, 6);
    return;
  case 1: case 2: case 4: { /* one collapsed edge j: pyramid on the opposite face */
    int j = mask == 1 ? 0 : mask == 2 ? 1 : 2, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    v[0] = b[j2]; v[1] = b[j1]; v[2] = t[j1]; v[3] = t[j2]; v[4] = b[j];
    put(E, AQ_VTK_PYRAMID, v, 5);
    return;
  }
  case 3: case 5: case 6: { /* only edge j left: tetrahedron */
    int j = mask == 6 ? 0 : mask == 5 ? 1 : 2, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    v[0] = b[j]; v[1] = b[j1]; v[2] = b[j2]; v[3] = t[j];
    put(E, AQ_VTK_TETRA, v, 4);
    return;
  }
  default:
    E->ndropped += E->count_dropped;
    return;
  }
}

/* Collapse mask of a quad slot: bit j set where vertical edge j collapsed. */
static int quad_mask(const int32_t b[4], const int32_t t[4]) {
  return (b[0] == t[0]) | (b[1] == t[1]) << 1 | (b[2] == t[2]) << 2 | (b[3] == t[3]) << 3;
}

/* 1 if a quad collapse pattern has no single standard cell. */
static int mask_needs_split(int mask) {
  return !(mask == 0 || mask == 15 || mask == 3 || mask == 6 || mask == 12 || mask == 9);
}

/* One unsplit quad column slot (mask: none, 2 adjacent or all collapsed). */
static void emit_quad(emitter *E, const int32_t b[4], const int32_t t[4]) {
  int mask = quad_mask(b, t);
  int32_t v[8];
  if (mask == 0) {
    memcpy(v, b, 4 * sizeof(int32_t));
    memcpy(v + 4, t, 4 * sizeof(int32_t));
    put(E, AQ_VTK_HEXAHEDRON, v, 8);
    return;
  }
  if (mask == 15) {
    E->ndropped += E->count_dropped;
    return;
  }
  /* edges j and j+1 collapsed: wedge on its side; its triangles are the
   * lateral faces over 2D edges (j+1, j+2) and (j+3, j). */
  int j = mask == 3 ? 0 : mask == 6 ? 1 : mask == 12 ? 2 : 3;
  int j1 = (j + 1) & 3, j2 = (j + 2) & 3, j3 = (j + 3) & 3;
  v[0] = b[j1]; v[1] = b[j2]; v[2] = t[j2];
  v[3] = b[j];  v[4] = b[j3]; v[5] = t[j3];
  put(E, AQ_VTK_WEDGE, v, 6);
}

/* ------------------------------------------------------------------------ */
/* Driver                                                                    */
/* ------------------------------------------------------------------------ */

typedef struct ctx {
  const aq_mesh2d *m2;
  const aq_stack *st;
  const int32_t *map;    /* [nlevels*nnodes2d] or NULL: identity   */
  const uint8_t *split;  /* [nelems] 0, 1 (0-2) or 2 (1-3); NULL: none */
  int nthreads;          /* threads for the fill without a merge map  */
} ctx;

static inline int32_t node_at(const ctx *X, int32_t k, int32_t i) {
  size_t id = (size_t)k * (size_t)X->m2->nnodes + (size_t)i;
  return X->map ? X->map[id] : (int32_t)id;
}

/* Emit the cells of type E->only_type of sublayer s, element by element. */
static void emit_sublayer(emitter *E, const ctx *X, int32_t s) {
  const aq_mesh2d *m2 = X->m2;
  const aq_stack *st = X->st;
  E->mat = st->sub_material[s];
  E->mat_domain = st->sub_material_domain[s];
  E->domain_material = st->domain_material;
  E->lay = st->sub_layer[s];
  E->sub = st->sub_index[s];
  for (int32_t e = 0; e < m2->nelems; e++) {
    const int32_t *q = m2->conn + 4 * (size_t)e;
    int nv = q[3] < 0 ? 3 : 4;
    int32_t b[4], t[4];
    for (int j = 0; j < nv; j++) {
      b[j] = node_at(X, s + 1, q[j]);
      t[j] = node_at(X, s, q[j]);
    }
    E->dom = m2->elem_domain[e];
    if (nv == 3) {
      emit_tri(E, b, t);
    } else if (!X->split || !X->split[e]) {
      emit_quad(E, b, t);
    } else {
      int a0 = X->split[e] == 1 ? 0 : 1, a1 = a0 + 1, a2 = a0 + 2, a3 = (a0 + 3) & 3;
      int32_t tb[3] = {b[a0], b[a1], b[a2]}, tt[3] = {t[a0], t[a1], t[a2]};
      emit_tri(E, tb, tt);
      int32_t ub[3] = {b[a0], b[a2], b[a3]}, ut[3] = {t[a0], t[a2], t[a3]};
      emit_tri(E, ub, ut);
    }
  }
}

/* Emit every cell: layer by layer from the top, and inside a layer one
 * cell type after the other (hexahedra, wedges, pyramids, tetrahedra),
 * each sublayer by sublayer and element by element: readers that keep one
 * block per cell type (meshio) then get a few blocks, not one per change
 * of type. */
static void emit_all(emitter *E, const ctx *X) {
  static const uint8_t order[4] = {AQ_VTK_HEXAHEDRON, AQ_VTK_WEDGE, AQ_VTK_PYRAMID, AQ_VTK_TETRA};
  const aq_stack *st = X->st;
  for (int32_t l = 0; l < st->nlayers; l++)
    for (int k = 0; k < 4; k++) {
      E->only_type = order[k];
      E->count_dropped = k == 0;
      for (int32_t s = st->layer_level[l]; s < st->layer_level[l + 1]; s++) emit_sublayer(E, X, s);
    }
  E->only_type = 0;
}

/* emit_all without collapses (no merge map), sublayers s0 .. s1-1: every
 * slot is one cell, so sublayer s starts at cell s * ne and connectivity
 * entry s * per_sub, and ranges can be filled independently. */
static void emit_plain_range(const ctx *X, aq_mesh3d *m, int32_t s0, int32_t s1, int64_t per_sub) {
  const aq_mesh2d *m2 = X->m2;
  const aq_stack *st = X->st;
  int32_t n2 = m2->nnodes, ne = m2->nelems;
  int32_t *conn = m->conn, *off = m->offsets;
  int64_t c = (int64_t)s0 * ne, k = (int64_t)s0 * per_sub;
  for (int32_t s = s0; s < s1; s++) {
    int32_t top = s * n2, bot = (s + 1) * n2;
    int32_t lay = st->sub_layer[s], sub = st->sub_index[s];
    for (int32_t e = 0; e < ne; e++, c++) {
      const int32_t *q = m2->conn + 4 * (size_t)e;
      if (q[3] >= 0) {
        conn[k] = bot + q[0]; conn[k + 1] = bot + q[1];
        conn[k + 2] = bot + q[2]; conn[k + 3] = bot + q[3];
        conn[k + 4] = top + q[0]; conn[k + 5] = top + q[1];
        conn[k + 6] = top + q[2]; conn[k + 7] = top + q[3];
        k += 8;
        m->types[c] = AQ_VTK_HEXAHEDRON;
      } else {
        conn[k] = bot + q[0]; conn[k + 1] = bot + q[2]; conn[k + 2] = bot + q[1];
        conn[k + 3] = top + q[0]; conn[k + 4] = top + q[2]; conn[k + 5] = top + q[1];
        k += 6;
        m->types[c] = AQ_VTK_WEDGE;
      }
      off[c + 1] = (int32_t)k;
      m->material[c] = aq_stack_material(st, s, m2->elem_domain[e]);
      m->layer[c] = lay;
      m->sublayer[c] = sub;
      m->domain[c] = m2->elem_domain[e];
    }
  }
}

/* 3D node n: 2D node i at level k. */
static void put_node(const ctx *X, aq_mesh3d *m, size_t n, size_t i, size_t k) {
  double z = X->st->z[k * (size_t)X->m2->nnodes + i];
  m->xyz[3 * n] = X->m2->xy[2 * i];
  m->xyz[3 * n + 1] = X->m2->xy[2 * i + 1];
  m->xyz[3 * n + 2] = z;
  m->elevation[n] = z;
  m->node2d[n] = (int32_t)i;
  m->node_level[n] = (int32_t)k;
}

/* Nodes of levels k0 .. k1-1 without a merge map: node k * n2 + i. */
static void nodes_plain_range(const ctx *X, aq_mesh3d *m, int32_t k0, int32_t k1) {
  size_t n2 = (size_t)X->m2->nnodes;
  for (size_t k = (size_t)k0; k < (size_t)k1; k++)
    for (size_t i = 0; i < n2; i++) put_node(X, m, k * n2 + i, i, k);
}

/* One share of the plain fill: levels [k0, k1) of nodes, sublayers
 * [s0, s1) of cells.  Shares write disjoint slots, so the mesh is the
 * same byte for byte whatever the number of threads. */
typedef struct plain_share {
  const ctx *X;
  aq_mesh3d *m;
  int32_t s0, s1;
  int64_t per_sub;
  int nodes; /* 1: fill nodes, 0: fill cells */
} plain_share;

static void *plain_share_run(void *arg) {
  plain_share *w = arg;
  if (w->nodes) nodes_plain_range(w->X, w->m, w->s0, w->s1);
  else emit_plain_range(w->X, w->m, w->s0, w->s1, w->per_sub);
  return NULL;
}

/* Run the plain fill of `count` levels or sublayers on up to nthreads
 * threads (the calling one included); a thread that cannot start leaves
 * its share to the calling thread. */
static void plain_parallel(const ctx *X, aq_mesh3d *m, int32_t count, int64_t per_sub,
                           int nodes, int nthreads) {
  enum { MAX_THREADS = 64 };
  int nt = nthreads < 1 ? 1 : (nthreads > MAX_THREADS ? MAX_THREADS : nthreads);
  if (nt > count) nt = count > 0 ? count : 1;
  plain_share w[MAX_THREADS];
  pthread_t th[MAX_THREADS];
  int started[MAX_THREADS] = {0};
  for (int t = 0; t < nt; t++)
    w[t] = (plain_share){X, m, (int32_t)((int64_t)count * t / nt),
                         (int32_t)((int64_t)count * (t + 1) / nt), per_sub, nodes};
  for (int t = 1; t < nt; t++) started[t] = pthread_create(&th[t], NULL, plain_share_run, &w[t]) == 0;
  plain_share_run(&w[0]);
  for (int t = 1; t < nt; t++) {
    if (started[t]) pthread_join(th[t], NULL);
    else plain_share_run(&w[t]);
  }
}

/* Merge map of coincident levels (see aq_extrude.h).  Out: *out (caller
 * frees), *nnodes the number of distinct 3D nodes.  AQ_ERR_NOMEM. */
static aq_status build_map(const aq_stack *st, int32_t **out, int64_t *nnodes, aq_diag *d) {
  size_t n2 = (size_t)st->nnodes, L = (size_t)st->nlevels;
  int32_t *map = *out = aq_big_alloc(sizeof(int32_t) * L * n2);
  if (!map) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (3D mesh)");
  int64_t next = 0;
  for (size_t k = 0; k < L; k++) {
    const double *z = st->z + k * n2;
    for (size_t i = 0; i < n2; i++) {
      if (k > 0 && z[i] == st->z[(k - 1) * n2 + i]) {
        map[k * n2 + i] = map[(k - 1) * n2 + i];
      } else {
        map[k * n2 + i] = next > INT32_MAX ? -1 : (int32_t)next;
        next++;
      }
    }
  }
  *nnodes = next;
  return AQ_OK;
}

/* Decide which quad columns split and along which diagonal. */
static void choose_splits(const ctx *X, uint8_t *split, int32_t *nsplit) {
  const aq_mesh2d *m2 = X->m2;
  *nsplit = 0;
  for (int32_t e = 0; e < m2->nelems; e++) {
    const int32_t *q = m2->conn + 4 * (size_t)e;
    split[e] = 0;
    if (q[3] < 0) continue;
    int need = 0;
    for (int32_t s = 0; s + 1 < X->st->nlevels && !need; s++) {
      int32_t b[4], t[4];
      for (int j = 0; j < 4; j++) {
        b[j] = node_at(X, s + 1, q[j]);
        t[j] = node_at(X, s, q[j]);
      }
      need = mask_needs_split(quad_mask(b, t));
    }
    if (!need) continue;
    const double *p0 = m2->xy + 2 * (size_t)q[0], *p1 = m2->xy + 2 * (size_t)q[1];
    const double *p2 = m2->xy + 2 * (size_t)q[2], *p3 = m2->xy + 2 * (size_t)q[3];
    double d02 = (p2[0] - p0[0]) * (p2[0] - p0[0]) + (p2[1] - p0[1]) * (p2[1] - p0[1]);
    double d13 = (p3[0] - p1[0]) * (p3[0] - p1[0]) + (p3[1] - p1[1]) * (p3[1] - p1[1]);
    split[e] = d02 <= d13 ? 1 : 2;
    (*nsplit)++;
  }
}

/* The stack over this 2D mesh, every element's node indices in range. */
static aq_status check_input(const aq_mesh2d *m2, const aq_stack *st, aq_diag *d) {
  if (!m2 || !st || st->nnodes != m2->nnodes || st->nlevels < 2)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                       "aq_extrude: the stack was not built over this 2D mesh");
  for (int64_t k = 0; k < 4 * (int64_t)m2->nelems; k++) {
    int32_t v = m2->conn[k];
    if (v >= m2->nnodes || (v < 0 && !(k % 4 == 3 && v == -1)))
      return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                         "aq_extrude: element %d has a bad node index %d", (int)(k / 4), (int)v);
  }
  return AQ_OK;
}

/* Cells and connectivity entries the mesh will have: a counting pass over
 * the columns with pinch-out, a formula without.  AQ_ERR_ARG when they
 * exceed int32 connectivity. */
static aq_status count_cells(const ctx *X, emitter *E, aq_diag *d) {
  const aq_mesh2d *m2 = X->m2;
  if (X->map) {
    emit_all(E, X);
  } else { /* no collapse anywhere: one hexahedron or wedge per slot */
    int64_t nt = 0, ns = X->st->nlevels - 1;
    for (int32_t e = 0; e < m2->nelems; e++) nt += m2->conn[4 * (size_t)e + 3] < 0;
    E->nc = ns * m2->nelems;
    E->nconn = ns * (8 * (m2->nelems - nt) + 6 * nt);
  }
  if (E->nc > INT32_MAX - 1 || E->nconn > INT32_MAX)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                       "3D mesh too large: %lld cells, %lld connectivity entries",
                       (long long)E->nc, (long long)E->nconn);
  return AQ_OK;
}

/* The nn nodes of m: level-major, 2D node inner, merged nodes skipped
 * (aq_extrude.h).  AQ_ERR_NOMEM. */
static aq_status fill_nodes(const ctx *X, aq_mesh3d *m, int64_t nn, aq_diag *d) {
  const aq_mesh2d *m2 = X->m2;
  const aq_stack *st = X->st;
  m->nnodes = (int32_t)nn;
  size_t nnz = nn > 0 ? (size_t)nn : 1;
  m->xyz = aq_big_alloc(sizeof(double) * 3 * nnz);
  m->elevation = aq_big_alloc(sizeof(double) * nnz);
  m->node2d = aq_big_alloc(sizeof(int32_t) * nnz);
  m->node_level = aq_big_alloc(sizeof(int32_t) * nnz);
  if (!m->xyz || !m->elevation || !m->node2d || !m->node_level)
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (3D mesh)");
  if (!X->map) {
    plain_parallel(X, m, st->nlevels, 0, 1, X->nthreads);
    return AQ_OK;
  }
  size_t n2 = (size_t)m2->nnodes, next = 0;
  for (size_t k = 0; k < (size_t)st->nlevels; k++)
    for (size_t i = 0; i < n2; i++) {
      if ((size_t)X->map[k * n2 + i] != next) continue; /* merged */
      put_node(X, m, next++, i, k);
    }
  return AQ_OK;
}

/* The cells of m, counted by count_cells (ncells cells, nconn entries).
 * AQ_ERR_NOMEM. */
static aq_status fill_cells(const ctx *X, aq_mesh3d *m, int64_t ncells, int64_t nconn,
                            aq_diag *d) {
  size_t nc = ncells > 0 ? (size_t)ncells : 1;
  m->types = aq_big_alloc(nc);
  m->offsets = aq_big_alloc(sizeof(int32_t) * (nc + 1));
  m->conn = aq_big_alloc(sizeof(int32_t) * (nconn > 0 ? (size_t)nconn : 1));
  m->material = aq_big_alloc(sizeof(int32_t) * nc);
  m->layer = aq_big_alloc(sizeof(int32_t) * nc);
  m->sublayer = aq_big_alloc(sizeof(int32_t) * nc);
  m->domain = aq_big_alloc(sizeof(int32_t) * nc);
  if (!m->types || !m->offsets || !m->conn || !m->material || !m->layer || !m->sublayer ||
      !m->domain)
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (3D mesh)");
  m->offsets[0] = 0;
  emitter F = {0, 0, 0, 0, m, 0, 0, 0, 0, 0, NULL, 0, 1};
  if (X->map) {
    emit_all(&F, X);
  } else { /* every sublayer has the same cells: count_cells' total over them */
    int32_t nsub = X->st->nlevels - 1;
    plain_parallel(X, m, nsub, nconn / nsub, 0, X->nthreads);
    F.nc = ncells;
  }
  m->ncells = (int32_t)F.nc;
  m->ndropped = (int32_t)F.ndropped;
  return AQ_OK;
}

aq_status aq_extrude(const aq_mesh2d *m2, const aq_stack *st, aq_mesh3d **out,
                     aq_diag *d) {
  return aq_extrude_threads(m2, st, 1, out, d);
}

aq_status aq_extrude_threads(const aq_mesh2d *m2, const aq_stack *st, int nthreads,
                             aq_mesh3d **out, aq_diag *d) {
  if (!out) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_extrude: out is NULL");
  *out = NULL;
  aq_status status = check_input(m2, st, d);
  if (status != AQ_OK) return status;
  ctx X = {m2, st, NULL, NULL, nthreads};
  int32_t *map = NULL;
  uint8_t *split = NULL;
  aq_mesh3d *m = calloc(1, sizeof *m);
  if (!m) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (3D mesh)");
  m->nnodes2d = m2->nnodes;
  m->nlevels = st->nlevels;

  int64_t nn = (int64_t)st->nlevels * m2->nnodes;
  if (st->has_coincident) {
    status = build_map(st, &map, &nn, d);
    if (status != AQ_OK) goto done;
    split = malloc(m2->nelems > 0 ? (size_t)m2->nelems : 1);
    if (!split) {
      status = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (3D mesh)");
      goto done;
    }
    X.map = map;
    X.split = split;
  }
  if (nn > INT32_MAX) {
    status = aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                         "3D mesh too large: %lld nodes (limit 2^31-1)", (long long)nn);
    goto done;
  }
  if (split) choose_splits(&X, split, &m->nsplit_columns);
  emitter E = {1, 0, 0, 0, m, 0, 0, 0, 0, 0, NULL, 0, 1};
  status = count_cells(&X, &E, d);
  if (status == AQ_OK) status = fill_nodes(&X, m, nn, d);
  if (status == AQ_OK) status = fill_cells(&X, m, E.nc, E.nconn, d);
done:
  free(map);
  free(split);
  if (status == AQ_OK)
    *out = m;
  else
    aq_mesh3d_destroy(m);
  return status;
}
