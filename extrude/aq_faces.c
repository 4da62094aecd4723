/* aq_faces.c -- face matching through a hash table keyed on sorted nodes. */
#include <stdlib.h>
#include <string.h>

#include "aq_faces.h"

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

static uint64_t key_hash(const int32_t k[4]) {
  uint64_t h = 1469598103934665603ull;
  for (int j = 0; j < 4; j++) {
    h ^= (uint32_t)k[j];
    h *= 1099511628211ull;
    h ^= h >> 29;
  }
  return h;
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

aq_status aq_faces_match(const aq_mesh3d *m, int64_t **partner, aq_diag *d) {
  *partner = NULL;
  int64_t nslots = 6 * (int64_t)m->ncells, nfaces = 0;
  for (int32_t c = 0; c < m->ncells; c++) nfaces += aq_cell_nfaces(m->types[c]);
  size_t cap = 16;
  while (cap < 2 * (size_t)nfaces) cap <<= 1;
  int64_t *P = malloc(sizeof(int64_t) * (size_t)(nslots > 0 ? nslots : 1));
  int64_t *T = malloc(sizeof(int64_t) * cap);
  if (!P || !T) {
    free(P);
    free(T);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (face matching)");
  }
  for (int64_t s = 0; s < nslots; s++) P[s] = -1;
  for (size_t h = 0; h < cap; h++) T[h] = -1;
  for (int64_t s = 0; s < nslots; s++) {
    int32_t v[4], key[4], w[4], k2[4];
    int n = aq_faces_nodes(m, s, v);
    if (!n) continue;
    face_key(v, n, key);
    size_t h = (size_t)key_hash(key) & (cap - 1);
    for (;; h = (h + 1) & (cap - 1)) {
      if (T[h] < 0) {
        T[h] = s;
        break;
      }
      int n2 = aq_faces_nodes(m, T[h], w);
      if (n2 != n) continue;
      face_key(w, n2, k2);
      if (memcmp(key, k2, sizeof key) != 0) continue;
      int64_t o = T[h];
      if (P[o] >= 0 || !opposite(v, w, n)) {
        int three = P[o] >= 0;
        free(P);
        free(T);
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "3D mesh not conforming: face %d of cell %d %s", (int)(s % 6),
                           (int)(s / 6),
                           three ? "is shared by three or more cells"
                                 : "has the same orientation in its neighbour");
      }
      P[o] = s;
      P[s] = o;
      break;
    }
  }
  free(T);
  *partner = P;
  return AQ_OK;
}
