/* aq_msh.c -- mesh3d.msh and mesh2d.msh (see aq_msh.h): the physical
 * groups, blocks and node orders of aqmesh's meshes, written through the
 * MSH 4.1 document of aq_msh_internal.h. */
#include "aq_msh.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_chain.h"
#include "aq_msh_internal.h"

/* VTK -> gmsh, per cell type: gmsh node k is VTK node order[k] (aq_msh.h). */
typedef struct cell_map {
  uint8_t vtk;
  int gmsh, n;
  int order[8];
} cell_map;
static const cell_map CELL_MAP[4] = {
    {AQ_VTK_HEXAHEDRON, AQ_MSH_HEX, 8, {0, 1, 2, 3, 4, 5, 6, 7}},
    {AQ_VTK_WEDGE, AQ_MSH_PRISM, 6, {0, 2, 1, 3, 5, 4}},
    {AQ_VTK_PYRAMID, AQ_MSH_PYRAMID, 5, {0, 1, 2, 3, 4}},
    {AQ_VTK_TETRA, AQ_MSH_TET, 4, {0, 1, 2, 3}},
};

static int cell_slot(uint8_t vtk) {
  for (int k = 0; k < 4; k++)
    if (CELL_MAP[k].vtk == vtk) return k;
  return -1;
}

/* Group items 0..n-1 by key[i] in [0, nkeys), stable: perm[start[k] ..
 * start[k+1]) are the items of key k in ascending order. */
static void group_by_key(const int32_t *key, int32_t n, int32_t nkeys, int32_t *perm, int32_t *start) {
  memset(start, 0, sizeof(int32_t) * ((size_t)nkeys + 1));
  for (int32_t i = 0; i < n; i++) start[key[i] + 1]++;
  for (int32_t k = 0; k < nkeys; k++) start[k + 1] += start[k];
  int32_t *next = start + nkeys + 1; /* caller gave 2*nkeys+1 slots */
  memcpy(next, start, sizeof(int32_t) * (size_t)nkeys);
  for (int32_t i = 0; i < n; i++) perm[next[key[i]]++] = i;
}

/* Scratch of one file, freed by scratch_free. */
typedef struct scratch {
  int32_t *key, *perm, *start, *node_entity, *lines, *items;
  int32_t *mat;            /* 3D: material ids, ascending */
  aq_msh_entity *ent;
  aq_msh_block *blk;
  char **names;
  int32_t nnames;
} scratch;

static void scratch_free(scratch *s) {
  for (int32_t i = 0; i < s->nnames; i++) free(s->names[i]);
  free(s->names);
  free(s->key); free(s->perm); free(s->start); free(s->node_entity);
  free(s->lines); free(s->items); free(s->mat); free(s->ent); free(s->blk);
}

/* A physical name kept in s (freed with it); NULL on OOM. */
static const char *keep_name(scratch *s, char *name) {
  if (!name) return NULL;
  s->names[s->nnames++] = name;
  return name;
}

static char *join3(const char *a, const char *b, const char *c) {
  size_t n = strlen(a) + strlen(b) + strlen(c) + 1;
  char *p = malloc(n);
  if (p) snprintf(p, n, "%s%s%s", a, b, c);
  return p;
}

/* "material_ID (domain D, layer L, ...)": the domains and layers that give
 * the id, as report.json's "names"/"materials" lists them. */
static char *material_name(const aq_model *md, int32_t id) {
  char head[32];
  snprintf(head, sizeof head, "material_%d", (int)id);
  char *p = join3(head, "", "");
  int any = 0;
  for (int pass = 0; pass < 2 && p; pass++) {
    int32_t n = pass ? md->nlayers : md->ndomains;
    for (int32_t i = 0; i < n && p; i++) {
      int gives = pass ? !md->layer_material_domain[i] && md->layer_material[i] == id
                       : md->domain_material[i] == id;
      if (!gives) continue;
      char *q = join3(p, any ? ", " : " (", pass ? "layer " : "domain ");
      free(p);
      p = q ? join3(q, pass ? md->layer_name[i] : md->domain_name[i], "") : NULL;
      free(q);
      any = 1;
    }
  }
  if (p && any) {
    char *q = join3(p, ")", "");
    free(p);
    p = q;
  }
  return p;
}

/* --- 3D ----------------------------------------------------------------- */

typedef struct ctx3 {
  const aq_mesh3d *m;
  const aq_bsets *b;
  const int32_t *face_base; /* [nsets] faces of the sets before */
} ctx3;

/* src 0: cell item; src 1 + s: face item of boundary set s. */
static int elem3(const void *ctx, int src, int32_t item, uint64_t *tag, int32_t nodes[8]) {
  const ctx3 *c = ctx;
  if (src == 0) {
    const cell_map *cm = &CELL_MAP[cell_slot(c->m->types[item])];
    const int32_t *cn = c->m->conn + c->m->offsets[item];
    for (int k = 0; k < cm->n; k++) nodes[k] = cn[cm->order[k]];
    *tag = (uint64_t)item + 1;
    return cm->n;
  }
  const aq_bset *t = &c->b->set[src - 1];
  int n = t->offsets[item + 1] - t->offsets[item];
  for (int k = 0; k < n; k++) nodes[k] = t->bulk_node[t->conn[t->offsets[item] + k]];
  *tag = (uint64_t)c->m->ncells + (uint64_t)c->face_base[src - 1] + (uint64_t)item + 1;
  return n;
}

/* The distinct material ids of m, ascending, into s->mat; *nmat. */
static aq_status collect_materials(const aq_mesh3d *m, scratch *s, int32_t *nmat, aq_diag *d) {
  int32_t n = 0, cap = 8;
  s->mat = malloc(sizeof(int32_t) * (size_t)cap);
  for (int32_t c = 0; c < m->ncells && s->mat; c++) {
    int32_t id = m->material[c], k = n;
    while (k > 0 && s->mat[k - 1] > id) k--;
    if (k > 0 && s->mat[k - 1] == id) continue;
    if (n == cap) {
      int32_t *p = realloc(s->mat, sizeof(int32_t) * (size_t)(cap *= 2));
      if (!p) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh materials)");
      s->mat = p;
    }
    memmove(s->mat + k + 1, s->mat + k, sizeof(int32_t) * (size_t)(n - k));
    s->mat[k] = id;
    n++;
  }
  if (!s->mat) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh materials)");
  *nmat = n;
  return AQ_OK;
}

static int32_t material_index(const scratch *s, int32_t nmat, int32_t id) {
  int32_t lo = 0, hi = nmat - 1;
  while (lo < hi) {
    int32_t mid = (lo + hi) / 2;
    if (s->mat[mid] < id) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/* Entities: the volumes (one per material), then the boundary sets. */
static aq_status entities3(const aq_bsets *b, const aq_model *md, scratch *s, int32_t nmat,
                           aq_diag *d) {
  int positive = 1;
  for (int32_t k = 0; k < nmat; k++) positive &= s->mat[k] > 0;
  for (int32_t k = 0; k < nmat; k++) {
    s->ent[k].dim = 3;
    s->ent[k].tag = positive ? s->mat[k] : k + 1;
    s->ent[k].name = keep_name(s, material_name(md, s->mat[k]));
    if (!s->ent[k].name) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh names)");
  }
  for (int32_t i = 0; i < b->nsets; i++) {
    const aq_bset *t = &b->set[i];
    aq_msh_entity *e = &s->ent[nmat + i];
    e->dim = 2;
    e->tag = i + 1;
    e->name = keep_name(s, t->kind == AQ_BSET_TOP ? join3("top", "", "")
                           : t->kind == AQ_BSET_BOTTOM ? join3("bottom", "", "")
                           : join3("lateral_", md->domain_name[t->domain], ""));
    if (!e->name) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh names)");
  }
  return AQ_OK;
}

/* Cell blocks (material x type), node classification, face blocks. */
static aq_status blocks3(const aq_mesh3d *m, const aq_bsets *b, scratch *s, int32_t nmat,
                         int32_t *face_base, aq_diag *d) {
  for (int32_t c = 0; c < m->ncells; c++) {
    int slot = cell_slot(m->types[c]);
    if (slot < 0) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "msh: cell %d has VTK type %d", (int)c,
                                     (int)m->types[c]);
    s->key[c] = material_index(s, nmat, m->material[c]) * 4 + slot;
  }
  group_by_key(s->key, m->ncells, nmat * 4, s->perm, s->start);
  for (int32_t i = 0; i < m->nnodes; i++) s->node_entity[i] = -1;
  int32_t nb = 0;
  for (int32_t k = 0; k < nmat * 4; k++) {
    aq_msh_block bl = {k / 4, CELL_MAP[k % 4].gmsh, 0, s->start[k + 1] - s->start[k], s->perm + s->start[k]};
    s->blk[nb++] = bl;
  }
  for (int32_t c = 0; c < m->ncells; c++)
    for (int32_t j = m->offsets[c]; j < m->offsets[c + 1]; j++)
      if (s->node_entity[m->conn[j]] < 0) s->node_entity[m->conn[j]] = s->key[c] / 4;
  for (int32_t i = 0; i < m->nnodes; i++)
    if (s->node_entity[i] < 0) s->node_entity[i] = 0; /* a node no cell uses */
  int32_t *fp = s->items, base = 0;
  for (int32_t i = 0; i < b->nsets; i++) {
    const aq_bset *t = &b->set[i];
    face_base[i] = base;
    for (int q = 0; q < 2; q++) {
      aq_msh_block bl = {nmat + i, q ? AQ_MSH_QUAD : AQ_MSH_TRIANGLE, 1 + i, 0, fp};
      for (int32_t f = 0; f < t->nfaces; f++)
        if ((t->types[f] == AQ_VTK_QUAD) == q) fp[bl.n++] = f;
      fp += bl.n;
      s->blk[nb++] = bl;
    }
    base += t->nfaces;
  }
  return AQ_OK;
}

aq_status aq_msh_write3d(const char *path, const aq_mesh3d *m, const aq_bsets *b,
                         const aq_model *md, int binary, aq_diag *d) {
  if (!path || !m || !b || !md) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "aq_msh_write3d: NULL argument");
  scratch s = {0};
  int32_t nmat = 0, *face_base = malloc(sizeof(int32_t) * ((size_t)b->nsets + 1));
  aq_status st = face_base ? collect_materials(m, &s, &nmat, d)
                           : aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory (%s)", path);
  if (st) goto done;
  s.key = malloc(sizeof(int32_t) * ((size_t)m->ncells + 1));
  s.perm = malloc(sizeof(int32_t) * ((size_t)m->ncells + 1));
  s.start = malloc(sizeof(int32_t) * (2 * (size_t)nmat * 4 + 1));
  s.node_entity = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  s.items = malloc(sizeof(int32_t) * ((size_t)b->nfaces + 1));
  s.ent = calloc((size_t)(nmat + b->nsets), sizeof *s.ent);
  s.blk = calloc((size_t)(nmat * 4 + b->nsets * 2), sizeof *s.blk);
  s.names = calloc((size_t)(nmat + b->nsets), sizeof *s.names);
  if (!s.key || !s.perm || !s.start || !s.node_entity || !s.items || !s.ent || !s.blk || !s.names) {
    st = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory (%s)", path);
    goto done;
  }
  st = entities3(b, md, &s, nmat, d);
  if (!st) st = blocks3(m, b, &s, nmat, face_base, d);
  if (st) goto done;
  ctx3 c = {m, b, face_base};
  aq_msh_doc doc = {nmat + b->nsets, s.ent, m->nnodes, m->xyz, 3, s.node_entity,
                    nmat * 4 + b->nsets * 2, s.blk, elem3, &c};
  st = aq_msh_doc_write(path, &doc, binary, d);
done:
  free(face_base);
  scratch_free(&s);
  return st;
}

/* --- 2D ----------------------------------------------------------------- */

typedef struct ctx2 {
  const aq_mesh2d *m;
  const int32_t *lines; /* [2*nlines] node pairs */
} ctx2;

/* src 0: 2D element item; src 1: line item. */
static int elem2(const void *ctx, int src, int32_t item, uint64_t *tag, int32_t nodes[8]) {
  const ctx2 *c = ctx;
  if (src == 1) {
    nodes[0] = c->lines[2 * (size_t)item];
    nodes[1] = c->lines[2 * (size_t)item + 1];
    *tag = (uint64_t)c->m->nelems + (uint64_t)item + 1;
    return 2;
  }
  const int32_t *e = c->m->conn + 4 * (size_t)item;
  int n = e[3] < 0 ? 3 : 4;
  for (int k = 0; k < n; k++) nodes[k] = e[k];
  *tag = (uint64_t)item + 1;
  return n;
}

/* The lines of every reach (aq_msh.h): s->lines pairs, start[nreaches+1]. */
static aq_status river_lines(const aq_river_net *n, scratch *s, int32_t *start, aq_diag *d) {
  size_t cap = 1;
  for (int32_t r = 0; r < n->nreaches; r++)
    for (int32_t e = n->elem_start[r]; e < n->elem_start[r + 1]; e++) {
      int32_t i = n->node_start[r] + n->elem[2 * (size_t)e];
      cap += (size_t)(n->ov_start[i + 1] - n->ov_start[i]);
    }
  s->lines = malloc(sizeof(int32_t) * 2 * cap);
  if (!s->lines) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh river lines)");
  int32_t nl = 0;
  for (int32_t r = 0; r < n->nreaches; r++) {
    start[r] = nl;
    for (int32_t e = n->elem_start[r]; e < n->elem_start[r + 1]; e++) {
      int32_t i = n->node_start[r] + n->elem[2 * (size_t)e], j = n->node_start[r] + n->elem[2 * (size_t)e + 1];
      int32_t first = nl;
      for (int32_t t = n->ov_start[i]; t < n->ov_start[i + 1]; t++)
        for (int32_t u = n->ov_start[j]; u < n->ov_start[j + 1]; u++) {
          int32_t a = n->ov_node[t], b = n->ov_node[u], seen = 0;
          if (n->ov_domain[t] != n->ov_domain[u] || a == b) continue;
          for (int32_t k = first; k < nl && !seen; k++) seen = s->lines[2 * k] == a && s->lines[2 * k + 1] == b;
          if (seen) continue;
          s->lines[2 * nl] = a;
          s->lines[2 * nl + 1] = b;
          nl++;
        }
    }
  }
  start[n->nreaches] = nl;
  return AQ_OK;
}

/* Entities, blocks and node classification of the 2D file; the first
 * 4*ndomains+1 slots of s->start group the elements, the next nreaches+1
 * the lines. */
static aq_status blocks2(const aq_mesh2d *m, const aq_model *md, scratch *s, aq_diag *d) {
  int32_t nd = m->ndomains;
  for (int32_t e = 0; e < m->nelems; e++) {
    if (m->elem_domain[e] < 0 || m->elem_domain[e] >= nd)
      return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "msh: element %d in domain %d of %d", (int)e,
                         (int)m->elem_domain[e], (int)nd);
    s->key[e] = m->elem_domain[e] * 2 + (m->conn[4 * (size_t)e + 3] >= 0);
  }
  group_by_key(s->key, m->nelems, nd * 2, s->perm, s->start);
  for (int32_t k = 0; k < nd * 2; k++) {
    aq_msh_block bl = {k / 2, k % 2 ? AQ_MSH_QUAD : AQ_MSH_TRIANGLE, 0, s->start[k + 1] - s->start[k],
                       s->perm + s->start[k]};
    s->blk[k] = bl;
  }
  for (int32_t dom = 0; dom < nd; dom++) s->ent[dom] = (aq_msh_entity){2, dom + 1, md->domain_name[dom], {0}};
  for (int32_t i = 0; i < m->nnodes; i++) s->node_entity[i] = -1;
  for (int32_t e = 0; e < m->nelems; e++)
    for (int k = 0; k < 4 && m->conn[4 * (size_t)e + k] >= 0; k++)
      if (s->node_entity[m->conn[4 * (size_t)e + k]] < 0) s->node_entity[m->conn[4 * (size_t)e + k]] = m->elem_domain[e];
  for (int32_t i = 0; i < m->nnodes; i++)
    if (s->node_entity[i] < 0) s->node_entity[i] = 0;
  return AQ_OK;
}

/* s->lines = the river lines then the boundary lines (chain lines
 * appended); ls[nr + nb + 1] their starts. */
static aq_status all_lines(const aq_mesh2d *m, const aq_river_net *net, const aq_model *md, scratch *s,
                           int32_t *ls, aq_diag *d) {
  int32_t nr = net ? net->nreaches : 0, nb = md->nboundaries, *chain = NULL, *chain_elem = NULL;
  ls[0] = 0;
  aq_status st = nr ? river_lines(net, s, ls, d) : AQ_OK;
  int32_t nriv = ls[nr]; /* the chains' starts overwrite it with their 0 */
  if (!st && nb) st = aq_chain_edges(md, m, &chain, &chain_elem, ls + nr, d);
  free(chain_elem);
  if (st) return st;
  for (int32_t k = 0; k <= nb && nb; k++) ls[nr + k] += nriv;
  int32_t nall = ls[nr + nb];
  int32_t *all = realloc(s->lines, sizeof(int32_t) * (2 * (size_t)nall + 2));
  if (!all) st = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh lines)");
  else {
    s->lines = all;
    if (nall > nriv) memcpy(all + 2 * (size_t)nriv, chain, sizeof(int32_t) * 2 * (size_t)(nall - nriv));
  }
  free(chain);
  return st;
}

/* The curve entities and line blocks: one per reach ("reach_NAME"), then
 * one per boundary chain ("boundary_NAME"), tags 1, 2, ... in that order. */
static aq_status curves2(const aq_mesh2d *m, const aq_river_net *net, const aq_model *md, scratch *s,
                         aq_diag *d) {
  int32_t nd = m->ndomains, nr = net ? net->nreaches : 0, nb = md->nboundaries;
  if (!nr && !nb) return AQ_OK;
  int32_t *ls = s->start + 4 * nd + 1;
  aq_status st = all_lines(m, net, md, s, ls, d);
  if (st) return st;
  s->items = malloc(sizeof(int32_t) * ((size_t)ls[nr + nb] + 1));
  if (!s->items) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh lines)");
  for (int32_t k = 0; k < ls[nr + nb]; k++) s->items[k] = k;
  for (int32_t r = 0; r < nr + nb; r++) {
    const char *name = keep_name(s, r < nr ? join3("reach_", net->name[r], "")
                                           : join3("boundary_", md->boundary_name[r - nr], ""));
    if (!name) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (msh names)");
    s->ent[nd + r] = (aq_msh_entity){1, r + 1, name, {0}};
    s->blk[2 * nd + r] = (aq_msh_block){nd + r, AQ_MSH_LINE, 1, ls[r + 1] - ls[r], s->items + ls[r]};
  }
  return AQ_OK;
}

aq_status aq_msh_write2d(const char *path, const aq_mesh2d *m, const aq_river_net *net,
                         const aq_model *md, int binary, aq_diag *d) {
  if (!path || !m || !md || md->ndomains != m->ndomains)
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "aq_msh_write2d: bad argument");
  int32_t nd = m->ndomains, nc = (net ? net->nreaches : 0) + md->nboundaries; /* curves */
  scratch s = {0};
  aq_status st = AQ_OK;
  s.key = malloc(sizeof(int32_t) * ((size_t)m->nelems + 1));
  s.perm = malloc(sizeof(int32_t) * ((size_t)m->nelems + 1));
  s.start = malloc(sizeof(int32_t) * (4 * (size_t)nd + 1 + (size_t)nc + 1));
  s.node_entity = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  s.ent = calloc((size_t)(nd + nc), sizeof *s.ent);
  s.blk = calloc((size_t)(2 * nd + nc), sizeof *s.blk);
  s.names = calloc((size_t)nc + 1, sizeof *s.names);
  if (!s.key || !s.perm || !s.start || !s.node_entity || !s.ent || !s.blk || !s.names)
    st = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory (%s)", path);
  if (!st) st = blocks2(m, md, &s, d);
  if (!st) st = curves2(m, net, md, &s, d);
  if (!st) {
    ctx2 c = {m, s.lines};
    aq_msh_doc doc = {nd + nc, s.ent, m->nnodes, m->xy, 2, s.node_entity, 2 * nd + nc, s.blk, elem2, &c};
    st = aq_msh_doc_write(path, &doc, binary, d);
  }
  scratch_free(&s);
  return st;
}
