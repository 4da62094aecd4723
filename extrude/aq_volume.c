/* aq_volume.c -- cell geometry (exact volumes, corner Jacobians)
 * and the TetGen comparison of material-region volumes (aq_extrude.h):
 * each region's closed pieces (aq_region_surface_internal.h) measured by TetGen
 * (aq_tetgen.h) against the sum of the exact volumes of its cells. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_extrude.h"
#include "aq_region_surface_internal.h"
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
  free(v->pieces);
  free(v);
}

static int cmp_i32(const void *a, const void *b) {
  int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
  return (x > y) - (x < y);
}

/* The power of two that stretches z of points xyz[3*n] to about their
 * horizontal extent (1 if they are not flatter than that): scaling z by a
 * power of two is exact, and so is dividing the volume back. */
static double flat_scale(const double *xyz, int32_t n) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int32_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], xyz[3 * (size_t)i + k]);
      hi[k] = fmax(hi[k], xyz[3 * (size_t)i + k]);
    }
  double h = fmax(hi[0] - lo[0], hi[1] - lo[1]), dz = hi[2] - lo[2];
  if (!(dz > 0) || !(h > 2 * dz)) return 1.0;
  int e;
  frexp(h / dz, &e);
  return ldexp(1.0, e - 1);
}

/* TetGen could not tetrahedralise piece k of a material's region: the
 * check cannot conclude, which says nothing against the mesh (the layer
 * volume oracle, run on every 3D mesh, has passed by then).  Say where,
 * and what the modeller can do, after TetGen's own reason. */
static aq_status explain_tetgen_failure(int32_t material, const aq_region_pieces *P, int32_t k,
                                        double zscale, aq_diag *d) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int32_t i = P->pt_start[k]; i < P->pt_start[k + 1]; i++)
    for (int j = 0; j < 3; j++) {
      double c = P->xyz[3 * (size_t)i + j] / (j == 2 ? zscale : 1.0); /* z was stretched */
      lo[j] = fmin(lo[j], c);
      hi[j] = fmax(hi[j], c);
    }
  char reason[sizeof d->msg];
  snprintf(reason, sizeof reason, "%s", d ? d->msg : "TetGen failed");
  return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0,
                     "volume check (--check-volume): TetGen could not tetrahedralise the "
                     "surface of material %d (piece %d of %d, %d triangles, x %.6g..%.6g, "
                     "y %.6g..%.6g, z %.6g..%.6g): %s. This is a limit of TetGen's "
                     "tolerances on thin or nearly touching layers, not a fault found in the "
                     "mesh, whose layer volumes were already checked against the model's "
                     "surfaces; run again without --check-volume to write the mesh, and "
                     "thicken the layer or set a larger `option min-thickness` there if the "
                     "check is needed",
                     (int)material, (int)k + 1, (int)P->npieces,
                     (int)(P->tri_start[k + 1] - P->tri_start[k]), lo[0], hi[0], lo[1], hi[1],
                     lo[2], hi[2], reason);
}

/* TetGen's volume of region r, piece by piece (aq_region_surface_internal.h). */
static aq_status measure_region(const aq_region_faces *F, aq_volume_check *v, int32_t r,
                                aq_region_pieces *P, aq_diag *d) {
  aq_status st = aq_region_pieces_build(F, v->material[r], P, d);
  if (st != AQ_OK) return st;
  v->nonplanar_faces += P->nonplanar;
  v->nonmanifold_edges += P->nonmanifold_edges;
  v->pieces[r] = P->npieces;
  v->surface_volume[r] = P->signed_volume;
  v->boundary_tris[r] = P->tri_start[P->npieces];
  for (int32_t k = 0; k < P->npieces; k++) {
    double vol = 0;
    int64_t nt = 0;
    int32_t p0 = P->pt_start[k], t0 = P->tri_start[k], np = P->pt_start[k + 1] - p0;
    double scale = flat_scale(P->xyz + 3 * (size_t)p0, np);
    for (int32_t i = p0; i < p0 + np; i++) P->xyz[3 * (size_t)i + 2] *= scale;
    st = aq_tetgen_volume(np, P->xyz + 3 * (size_t)p0, P->tri_start[k + 1] - t0,
                          P->tri + 3 * (size_t)t0, &vol, &nt, d);
    if (st == AQ_ERR_EXTERNAL) return explain_tetgen_failure(v->material[r], P, k, scale, d);
    if (st != AQ_OK) return st;
    vol /= scale;
    v->tetgen_volume[r] += P->sign[k] * vol; /* a cavity's volume counts against */
    v->ncavities += P->sign[k] < 0;
    v->tetgen_ntets[r] += nt;
  }
  return AQ_OK;
}

aq_status aq_volume_check_run(const aq_mesh3d *m, aq_volume_check **out, aq_diag *d) {
  if (!out || !m) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_volume_check_run: NULL");
  *out = NULL;
  aq_status st = AQ_OK;
  aq_region_faces F;
  aq_region_pieces P;
  int32_t *mats = NULL;
  memset(&F, 0, sizeof F);
  memset(&P, 0, sizeof P);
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
  v->pieces = calloc(nmz, sizeof(int32_t));
  if (!v->pieces || !v->material || !v->mesh_volume || !v->tetgen_volume || !v->tetgen_ntets ||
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

  st = aq_region_faces_build(m, &F, d);
  if (st != AQ_OK) goto fail;
  v->nwelded = F.nwelded;
  for (int32_t r = 0; r < nm; r++) {
    st = measure_region(&F, v, r, &P, d);
    if (st != AQ_OK) goto fail;
    v->total_tetgen += v->tetgen_volume[r];
    double mv = v->mesh_volume[r];
    v->rel_error[r] = mv != 0.0 ? fabs(mv - v->tetgen_volume[r]) / fabs(mv)
                                : fabs(v->tetgen_volume[r]);
  }
  v->total_rel_error = v->total_mesh != 0.0
                           ? fabs(v->total_mesh - v->total_tetgen) / fabs(v->total_mesh)
                           : fabs(v->total_tetgen);
  aq_region_faces_free(&F);
  aq_region_pieces_free(&P);
  free(mats);
  *out = v;
  return AQ_OK;
nomem:
  st = aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (volume check)");
fail:
  aq_region_faces_free(&F);
  aq_region_pieces_free(&P);
  free(mats);
  aq_volume_check_destroy(v);
  return st;
}
