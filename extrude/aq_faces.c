/* aq_faces.c -- face matching, faces bucketed by their smallest node. */
#include <stdlib.h>
#include <string.h>

#include "aq_faces_internal.h"

int aq_faces_nodes(const aq_mesh3d *m, int64_t slot, int32_t out[4]) {
  int32_t c = (int32_t)(slot / 6);
  int f = (int)(slot % 6), loc[4];
  if (f >= aq_cell_nfaces(m->types[c])) return 0;
  int n = aq_cell_face(m->types[c], f, loc);
  const int32_t *v = m->conn + m->offsets[c];
  for (int j = 0; j < n; j++) out[j] = v[loc[j]];
  return n;
}

/* Sorted face nodes, padded with -1 for triangles. */
static void face_key(const int32_t *v, int n, int32_t key[4]) {
  key[3] = -1;
  memcpy(key, v, sizeof(int32_t) * (size_t)n);
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && key[j - 1] > key[j]; j--) {
      int32_t t = key[j];
      key[j] = key[j - 1];
      key[j - 1] = t;
    }
}

/* 1 if face b lists the nodes of face a in the opposite cyclic order. */
static int opposite(const int32_t *a, const int32_t *b, int n) {
  int p = -1;
  for (int j = 0; j < n; j++)
    if (b[j] == a[0]) p = j;
  if (p < 0) return 0;
  for (int j = 0; j < n; j++)
    if (b[((p - j) % n + n) % n] != a[j]) return 0;
  return 1;
}

static int32_t min_node(const int32_t *v, int n) {
  int32_t k = v[0];
  for (int j = 1; j < n; j++)
    if (v[j] < k) k = v[j];
  return k;
}

aq_status aq_faces_scan(const aq_mesh3d *m, aq_face_visit visit, void *ctx, aq_diag *d) {
  int64_t nslots = 6 * (int64_t)m->ncells;
  size_t nn = (size_t)(m->nnodes > 0 ? m->nnodes : 0);
  int64_t *start = calloc(nn + 1, sizeof(int64_t));
  if (!start) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (face matching)");
  int32_t v[4];
  for (int64_t s = 0; s < nslots; s++) {
    int n = aq_faces_nodes(m, s, v);
    if (n) start[min_node(v, n) + 1]++;
  }
  for (size_t i = 0; i < nn; i++) start[i + 1] += start[i];
  int64_t nfaces = start[nn], maxb = 0;
  for (size_t i = 0; i < nn; i++)
    if (start[i + 1] - start[i] > maxb) maxb = start[i + 1] - start[i];
  uint32_t *item = malloc(sizeof(uint32_t) * (size_t)(nfaces > 0 ? nfaces : 1));
  int64_t *fill = malloc(sizeof(int64_t) * (nn > 0 ? nn : 1));
  unsigned char *used = malloc((size_t)(maxb > 0 ? maxb : 1));
  int32_t(*nodes)[4] = malloc(sizeof *nodes * (size_t)(maxb > 0 ? maxb : 1));
  int32_t(*keys)[4] = malloc(sizeof *keys * (size_t)(maxb > 0 ? maxb : 1));
  unsigned char *nv = malloc((size_t)(maxb > 0 ? maxb : 1));
  if (!item || !fill || !used || !nodes || !keys || !nv) {
    free(start);
    free(item);
    free(fill);
    free(used);
    free(nodes);
    free(keys);
    free(nv);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (face matching)");
  }
  memcpy(fill, start, sizeof(int64_t) * nn);
  for (int64_t s = 0; s < nslots; s++) {
    int n = aq_faces_nodes(m, s, v);
    if (n) item[fill[min_node(v, n)]++] = (uint32_t)s;
  }
  free(fill);
  aq_status st = AQ_OK;
  for (size_t b = 0; b < nn && st == AQ_OK; b++) {
    int64_t b0 = start[b], nb = start[b + 1] - b0;
    for (int64_t i = 0; i < nb; i++) {
      nv[i] = (unsigned char)aq_faces_nodes(m, item[b0 + i], nodes[i]);
      face_key(nodes[i], nv[i], keys[i]);
      used[i] = 0;
    }
    for (int64_t i = 0; i < nb && st == AQ_OK; i++) {
      if (used[i]) continue;
      int64_t si = item[b0 + i], other = -1;
      for (int64_t j = i + 1; j < nb; j++) {
        if (nv[j] != nv[i] || memcmp(keys[i], keys[j], sizeof keys[i]) != 0) continue;
        if (other >= 0 || !opposite(nodes[i], nodes[j], nv[i])) {
          st = aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "3D mesh not conforming: face %d of cell %d %s", (int)(si % 6),
                           (int)(si / 6),
                           other >= 0 ? "is shared by three or more cells"
                                      : "has the same orientation in its neighbour");
          break;
        }
        other = item[b0 + j];
        used[j] = 1;
      }
      if (st == AQ_OK && visit(ctx, si, other) != 0)
        st = AQ_ERR_INTERNAL; /* the visitor filled d */
    }
  }
  free(nodes);
  free(keys);
  free(nv);
  free(start);
  free(item);
  free(used);
  return st;
}

static int set_partner(void *ctx, int64_t slot, int64_t other) {
  int64_t *P = ctx;
  P[slot] = other;
  if (other >= 0) P[other] = slot;
  return 0;
}

aq_status aq_faces_match(const aq_mesh3d *m, int64_t **partner, aq_diag *d) {
  *partner = NULL;
  int64_t nslots = 6 * (int64_t)m->ncells;
  int64_t *P = malloc(sizeof(int64_t) * (size_t)(nslots > 0 ? nslots : 1));
  if (!P) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (face matching)");
  for (int64_t s = 0; s < nslots; s++) P[s] = -1;
  aq_status st = aq_faces_scan(m, set_partner, P, d);
  if (st != AQ_OK) {
    free(P);
    return st;
  }
  *partner = P;
  return AQ_OK;
}
