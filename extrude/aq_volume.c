/* aq_volume.c -- cell geometry (exact volumes, corner Jacobians)
 * and the TetGen comparison of material-region volumes (aq_extrude.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_extrude.h"
#include "aq_faces.h"
#include "aq_tetgen.h"

/* ------------------------------------------------------------------------ */
/* Local tables (VTK node order; the faces are in aq_cell.c)                 */
/* ------------------------------------------------------------------------ */

/* Corner c and its three neighbours a, b, e with (a-c) x (b-c) . (e-c) > 0. */
static const int hex_corners[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                      {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
static const int wedge_corners[6][4] = {{0, 2, 1, 3}, {1, 0, 2, 4}, {2, 1, 0, 5},
                                        {3, 4, 5, 0}, {4, 5, 3, 1}, {5, 3, 4, 2}};
static const int pyr_corners[4][4] = {{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}};
static const int tet_corners[1][4] = {{0, 1, 2, 3}};

/* ------------------------------------------------------------------------ */
/* Volume and Jacobians                                                      */
/* ------------------------------------------------------------------------ */

static double triple(const double a[3], const double b[3], const double c[3]) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/* Cell nodes relative to its first node (keeps large coordinates exact). */
static int load(int type, const int32_t *nodes, const double *xyz, double p[8][3]) {
  int n = aq_cell_nnodes(type);
  const double *o = xyz + 3 * (size_t)nodes[0];
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) p[i][k] = xyz[3 * (size_t)nodes[i] + k] - o[k];
  return n;
}

double aq_cell_volume(int type, const int32_t *nodes, const double *xyz) {
  double p[8][3];
  if (!load(type, nodes, xyz, p)) return 0.0;
  /* V = 1/3 sum over faces of the flux of x through the face */
  static const double g[2] = {0.21132486540518711775, 0.78867513459481288225};
  double flux = 0.0;
  int nf = aq_cell_nfaces(type), f4[4];
  for (int f = 0; f < nf; f++) {
    int n = aq_cell_face(type, f, f4);
    const double *a = p[f4[0]], *b = p[f4[1]], *c = p[f4[2]];
    if (n == 3) {
      flux += triple(a, b, c) / 2.0;
      continue;
    }
    const double *e = p[f4[3]];
    for (int iu = 0; iu < 2; iu++)
      for (int iv = 0; iv < 2; iv++) {
        double u = g[iu], v = g[iv], X[3], Xu[3], Xv[3];
        for (int k = 0; k < 3; k++) {
          X[k] = (1 - u) * (1 - v) * a[k] + u * (1 - v) * b[k] + u * v * c[k] + (1 - u) * v * e[k];
          Xu[k] = (1 - v) * (b[k] - a[k]) + v * (c[k] - e[k]);
          Xv[k] = (1 - u) * (e[k] - a[k]) + u * (c[k] - b[k]);
        }
        flux += 0.25 * triple(X, Xu, Xv);
      }
  }
  return flux / 3.0;
}

double aq_cell_min_jacobian(int type, const int32_t *nodes, const double *xyz) {
  double p[8][3];
  const int(*cor)[4];
  int nc;
  switch (type) {
  case AQ_VTK_HEXAHEDRON: cor = hex_corners; nc = 8; break;
  case AQ_VTK_WEDGE: cor = wedge_corners; nc = 6; break;
  case AQ_VTK_PYRAMID: cor = pyr_corners; nc = 4; break;
  case AQ_VTK_TETRA: cor = tet_corners; nc = 1; break;
  default: return -INFINITY;
  }
  load(type, nodes, xyz, p);
  double best = INFINITY;
  for (int i = 0; i < nc; i++) {
    double u[3], v[3], w[3];
    const double *c = p[cor[i][0]];
    for (int k = 0; k < 3; k++) {
      u[k] = p[cor[i][1]][k] - c[k];
      v[k] = p[cor[i][2]][k] - c[k];
      w[k] = p[cor[i][3]][k] - c[k];
    }
    double j = triple(u, v, w);
    if (j < best) best = j;
  }
  return best;
}

aq_status aq_mesh3d_volumes(const aq_mesh3d *m, double *vol, double *total) {
  if (!m) return AQ_ERR_ARG;
  double sum = 0.0;
  for (int32_t c = 0; c < m->ncells; c++) {
    double v = aq_cell_volume(m->types[c], m->conn + m->offsets[c], m->xyz);
    if (vol) vol[c] = v;
    sum += v;
  }
  if (total) *total = sum;
  return AQ_OK;
}

/* ------------------------------------------------------------------------ */
/* TetGen comparison                                                         */
/* ------------------------------------------------------------------------ */

void aq_volume_check_destroy(aq_volume_check *v) {
  if (!v) return;
  free(v->material);
  free(v->mesh_volume);
  free(v->tetgen_volume);
  free(v->tetgen_ntets);
  free(v->surface_volume);
  free(v->boundary_tris);
  free(v->rel_error);
  free(v);
}

static int cmp_i32(const void *a, const void *b) {
  int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
  return (x > y) - (x < y);
}

/* 1 if quad a, b, c, e is not planar to 1e-12 relative to its size. */
static int nonplanar(const double *a, const double *b, const double *c, const double *e) {
  double u[3], v[3], w[3], s = 0.0;
  for (int k = 0; k < 3; k++) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = e[k] - a[k];
    s = fmax(s, fmax(fabs(u[k]), fmax(fabs(v[k]), fabs(w[k]))));
  }
  return fabs(triple(u, v, w)) > 1e-12 * s * s * s;
}

/* A growable surface: points and triangles of one region. */
typedef struct surf {
  double *xyz;
  int32_t *tri;
  int32_t np, nt, cap_p, cap_t;
} surf;

/* Append point x; *index gets its number.  AQ_ERR_NOMEM. */
static aq_status surf_point(surf *S, const double *x, int32_t *index) {
  if (S->np == S->cap_p) {
    int32_t cap = S->cap_p ? 2 * S->cap_p : 1024;
    double *q = realloc(S->xyz, sizeof(double) * 3 * (size_t)cap);
    if (!q) return AQ_ERR_NOMEM;
    S->xyz = q;
    S->cap_p = cap;
  }
  memcpy(S->xyz + 3 * (size_t)S->np, x, 3 * sizeof(double));
  *index = S->np++;
  return AQ_OK;
}

/* Append triangle (a, b, c).  AQ_ERR_NOMEM. */
static aq_status surf_tri(surf *S, int32_t a, int32_t b, int32_t c) {
  if (S->nt == S->cap_t) {
    int32_t cap = S->cap_t ? 2 * S->cap_t : 1024;
    int32_t *q = realloc(S->tri, sizeof(int32_t) * 3 * (size_t)cap);
    if (!q) return AQ_ERR_NOMEM;
    S->tri = q;
    S->cap_t = cap;
  }
  S->tri[3 * (size_t)S->nt] = a;
  S->tri[3 * (size_t)S->nt + 1] = b;
  S->tri[3 * (size_t)S->nt + 2] = c;
  S->nt++;
  return AQ_OK;
}

/* Growable list of face slots on region boundaries (both sides). */
typedef struct bfaces {
  const aq_mesh3d *m;
  int64_t *slot;
  int64_t n, cap;
  int nomem;
} bfaces;

/* Append slot s.  AQ_ERR_NOMEM. */
static aq_status bf_push(bfaces *B, int64_t s) {
  if (B->n == B->cap) {
    int64_t cap = B->cap ? 2 * B->cap : 4096;
    int64_t *q = realloc(B->slot, sizeof(int64_t) * (size_t)cap);
    if (!q) return AQ_ERR_NOMEM;
    B->slot = q;
    B->cap = cap;
  }
  B->slot[B->n++] = s;
  return AQ_OK;
}

/* Face visitor: keep faces with no neighbour or a neighbour of another
 * material (one entry per side). */
static int collect_boundary(void *ctx, int64_t s, int64_t other) {
  bfaces *B = ctx;
  const int32_t *mat = B->m->material;
  if (other >= 0 && mat[s / 6] == mat[other / 6]) return 0;
  if (bf_push(B, s) != AQ_OK || (other >= 0 && bf_push(B, other) != AQ_OK)) {
    B->nomem = 1;
    return 1;
  }
  return 0;
}

/* Boundary surface of the region of material `mat` from the boundary
 * face list (quads as 4 triangles around their centre).  local[] maps mesh
 * nodes to surface points (-1 = none; reset on return). */
static aq_status region_surface(const aq_mesh3d *m, const bfaces *B, int32_t mat,
                                int32_t *local, surf *S, int64_t *nonplanar_count) {
  S->np = S->nt = 0;
  aq_status st = AQ_OK;
  for (int64_t k = 0; k < B->n && st == AQ_OK; k++) {
    int64_t slot = B->slot[k];
    if (m->material[slot / 6] != mat) continue;
    int32_t v[4], q[4];
    int n = aq_faces_nodes(m, slot, v);
    for (int j = 0; j < n; j++) {
      if (local[v[j]] < 0) st = surf_point(S, m->xyz + 3 * (size_t)v[j], &local[v[j]]);
      if (st != AQ_OK) break;
      q[j] = local[v[j]];
    }
    if (st != AQ_OK) break;
    if (n == 3) {
      st = surf_tri(S, q[0], q[1], q[2]);
      continue;
    }
    const double *a = m->xyz + 3 * (size_t)v[0], *b = m->xyz + 3 * (size_t)v[1];
    const double *cc = m->xyz + 3 * (size_t)v[2], *e = m->xyz + 3 * (size_t)v[3];
    if (!nonplanar(a, b, cc, e)) { /* planar: two triangles are exact */
      st = surf_tri(S, q[0], q[1], q[2]);
      if (st == AQ_OK) st = surf_tri(S, q[0], q[2], q[3]);
      continue;
    }
    (*nonplanar_count)++;
    /* The fan around the vertex average bounds exactly the volume of the
     * bilinear face: with the origin at a, A = b-a, B = e-a, C = a-b+c-e,
     * both fluxes of x equal -det(A, B, C)/4. */
    double mid[3];
    for (int c = 0; c < 3; c++) mid[c] = 0.25 * (a[c] + b[c] + cc[c] + e[c]);
    int32_t ic = -1;
    st = surf_point(S, mid, &ic);
    for (int j = 0; j < 4 && st == AQ_OK; j++) st = surf_tri(S, q[j], q[(j + 1) & 3], ic);
  }
  for (int64_t k = 0; k < B->n; k++) { /* reset the map */
    int64_t slot = B->slot[k];
    if (m->material[slot / 6] != mat) continue;
    int32_t v[4];
    int n = aq_faces_nodes(m, slot, v);
    for (int j = 0; j < n; j++) local[v[j]] = -1;
  }
  return st;
}

aq_status aq_volume_check_run(const aq_mesh3d *m, aq_volume_check **out, aq_diag *d) {
  if (!out || !m) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_volume_check_run: NULL");
  *out = NULL;
  aq_status st = AQ_OK;
  bfaces B = {m, NULL, 0, 0, 0};
  int32_t *local = NULL, *mats = NULL;
  surf S = {0};
  aq_volume_check *v = calloc(1, sizeof *v);
  if (!v) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (volume check)");

  /* distinct materials, ascending */
  mats = malloc(sizeof(int32_t) * (size_t)(m->ncells > 0 ? m->ncells : 1));
  if (!mats) goto nomem;
  memcpy(mats, m->material, sizeof(int32_t) * (size_t)m->ncells);
  qsort(mats, (size_t)m->ncells, sizeof(int32_t), cmp_i32);
  int32_t nm = 0;
  for (int32_t c = 0; c < m->ncells; c++)
    if (c == 0 || mats[c] != mats[c - 1]) mats[nm++] = mats[c];
  size_t nmz = nm > 0 ? (size_t)nm : 1;
  v->nmaterials = nm;
  v->material = malloc(sizeof(int32_t) * nmz);
  v->mesh_volume = calloc(nmz, sizeof(double));
  v->tetgen_volume = calloc(nmz, sizeof(double));
  v->tetgen_ntets = calloc(nmz, sizeof(int64_t));
  v->surface_volume = calloc(nmz, sizeof(double));
  v->boundary_tris = calloc(nmz, sizeof(int32_t));
  v->rel_error = calloc(nmz, sizeof(double));
  if (!v->material || !v->mesh_volume || !v->tetgen_volume || !v->tetgen_ntets ||
      !v->surface_volume || !v->boundary_tris || !v->rel_error)
    goto nomem;
  memcpy(v->material, mats, sizeof(int32_t) * (size_t)nm);

  /* exact cell volumes per material */
  for (int32_t c = 0; c < m->ncells; c++) {
    int32_t *hit = bsearch(&m->material[c], v->material, (size_t)nm, sizeof(int32_t), cmp_i32);
    double cv = aq_cell_volume(m->types[c], m->conn + m->offsets[c], m->xyz);
    v->mesh_volume[hit - v->material] += cv;
    v->total_mesh += cv;
  }

  st = aq_faces_scan(m, collect_boundary, &B, d);
  if (B.nomem) goto nomem;
  if (st != AQ_OK) goto fail;
  local = malloc(sizeof(int32_t) * (size_t)(m->nnodes > 0 ? m->nnodes : 1));
  if (!local) goto nomem;
  for (int32_t i = 0; i < m->nnodes; i++) local[i] = -1;
  for (int32_t r = 0; r < nm; r++) {
    st = region_surface(m, &B, v->material[r], local, &S, &v->nonplanar_faces);
    if (st == AQ_ERR_NOMEM) goto nomem;
    v->boundary_tris[r] = S.nt;
    for (int32_t t = 0; t < S.nt; t++) {
      const int32_t *q = S.tri + 3 * (size_t)t;
      const double *o = S.xyz; /* relative to the first point */
      double p0[3], p1[3], p2[3];
      for (int k = 0; k < 3; k++) {
        p0[k] = S.xyz[3 * (size_t)q[0] + k] - o[k];
        p1[k] = S.xyz[3 * (size_t)q[1] + k] - o[k];
        p2[k] = S.xyz[3 * (size_t)q[2] + k] - o[k];
      }
      v->surface_volume[r] += triple(p0, p1, p2) / 6.0;
    }
    st = aq_tetgen_volume(S.np, S.xyz, S.nt, S.tri, &v->tetgen_volume[r],
                          &v->tetgen_ntets[r], d);
    if (st != AQ_OK) goto fail;
    v->total_tetgen += v->tetgen_volume[r];
    double mv = v->mesh_volume[r];
    v->rel_error[r] = mv != 0.0 ? fabs(mv - v->tetgen_volume[r]) / fabs(mv)
                                : fabs(v->tetgen_volume[r]);
  }
  v->total_rel_error = v->total_mesh != 0.0
                           ? fabs(v->total_mesh - v->total_tetgen) / fabs(v->total_mesh)
                           : fabs(v->total_tetgen);
  free(B.slot);
  free(local);
  free(mats);
  free(S.xyz);
  free(S.tri);
  *out = v;
  return AQ_OK;
nomem:
  st = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (volume check)");
fail:
  free(B.slot);
  free(local);
  free(mats);
  free(S.xyz);
  free(S.tri);
  aq_volume_check_destroy(v);
  return st;
}
