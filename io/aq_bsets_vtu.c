/* aq_bsets_vtu.c -- one boundary set as an OpenGeoSys boundary mesh. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_bsets.h"
#include "aq_vtk.h"

aq_status aq_bset_write_vtu(const char *path, const struct aq_mesh3d *m, const struct aq_bset *t,
                            aq_vtk_compress c, aq_diag *d) {
  return aq_bset_write_vtu_crs(path, m, t, NULL, c, d);
}

aq_status aq_bset_write_vtu_crs(const char *path, const struct aq_mesh3d *m, const struct aq_bset *t,
                                const char *crs, aq_vtk_compress c, aq_diag *d) {
  if (!path || !m || !t) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "aq_bset_write_vtu: NULL argument");
  double *xyz = malloc(sizeof(double) * 3 * ((size_t)t->nnodes + 1));
  uint64_t *bn = malloc(sizeof(uint64_t) * ((size_t)t->nnodes + 1));
  uint64_t *be = malloc(sizeof(uint64_t) * ((size_t)t->nfaces + 1));
  uint64_t *bf = malloc(sizeof(uint64_t) * ((size_t)t->nfaces + 1));
  aq_status s;
  if (!xyz || !bn || !be || !bf) {
    s = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory (boundary mesh)");
    goto done;
  }
  for (int32_t i = 0; i < t->nnodes; i++) {
    const double *p = m->xyz + 3 * (size_t)t->bulk_node[i];
    xyz[3 * (size_t)i] = p[0];
    xyz[3 * (size_t)i + 1] = p[1];
    xyz[3 * (size_t)i + 2] = p[2];
    bn[i] = (uint64_t)t->bulk_node[i];
  }
  for (int32_t k = 0; k < t->nfaces; k++) {
    be[k] = (uint64_t)t->bulk_elem[k];
    bf[k] = t->bulk_face[k];
  }
  aq_vtk_array cells[2] = {{"bulk_element_ids", AQ_VTK_UINT64, 1, be},
                           {"bulk_face_ids", AQ_VTK_UINT64, 1, bf}};
  aq_vtk_array points[1] = {{"bulk_node_ids", AQ_VTK_UINT64, 1, bn}};
  aq_vtk_grid g = {0};
  g.npoints = t->nnodes;
  g.xyz = xyz;
  g.ncells = t->nfaces;
  g.types = t->types;
  g.offsets = t->offsets;
  g.conn = t->conn;
  g.ncell_arrays = 2;
  g.cell_arrays = cells;
  g.npoint_arrays = 1;
  g.point_arrays = points;
  s = aq_vtk_write_crs(path, &g, crs, c, d);
done:
  free(xyz);
  free(bn);
  free(be);
  free(bf);
  return s;
}

char *aq_bset_file_name(const struct aq_bset *t, char *const *domain_name) {
  const char *dn = t->kind == AQ_BSET_LATERAL ? domain_name[t->domain] : "";
  size_t n = strlen(dn) + 32;
  char *p = malloc(n);
  if (!p) return NULL;
  if (t->kind == AQ_BSET_TOP) snprintf(p, n, "mesh3d_top.vtu");
  else if (t->kind == AQ_BSET_BOTTOM) snprintf(p, n, "mesh3d_bottom.vtu");
  else snprintf(p, n, "mesh3d_lateral_%s.vtu", dn);
  return p;
}
