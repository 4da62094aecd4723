/* aq_mesh2d_vtu.c -- write a 2D triangle/quad mesh through aq_vtk_write.
 *
 * The mesh's 4-slot connectivity becomes compact VTK offsets/conn; the
 * domain array is passed to VTK as is (no copy), points get z = 0.  The
 * copies are big arrays (aq_alloc.h): their first touch is most of the
 * cost of making them.
 */
#include <stdlib.h>

#include "aq_alloc.h"
#include "aq_types.h"
#include "aq_vtk.h"

aq_status aq_mesh2d_write_vtu(const char *path, const struct aq_mesh2d *m,
                              const int32_t *domain_material, aq_vtk_compress c,
                              aq_diag *d) {
  return aq_mesh2d_write_vtu_crs(path, m, domain_material, NULL, c, d);
}

aq_status aq_mesh2d_write_vtu_crs(const char *path, const struct aq_mesh2d *m,
                                  const int32_t *domain_material, const char *crs,
                                  aq_vtk_compress c, aq_diag *d) {
  if (!path || !m || m->nnodes < 0 || m->nelems < 0)
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "no path or mesh");
  int32_t nn = m->nnodes, ne = m->nelems;
  for (int32_t e = 0; e < ne; e++) {
    int32_t dom = m->elem_domain[e];
    if (dom < 0 || dom >= m->ndomains)
      return aq_diag_set(d, AQ_ERR_ARG, path, 0, "element %d has domain %d", (int)e, (int)dom);
    for (int k = 0; k < 4; k++) {
      int32_t v = m->conn[4 * e + k];
      if (v >= nn || (v < 0 && k < 3))
        return aq_diag_set(d, AQ_ERR_ARG, path, 0, "element %d has node %d", (int)e, (int)v);
    }
  }

  aq_status s = AQ_ERR_NOMEM;
  double *xyz = aq_big_alloc(((size_t)3 * nn + 1) * sizeof *xyz);
  uint8_t *types = aq_big_alloc((size_t)ne + 1);
  int32_t *offsets = aq_big_alloc(((size_t)ne + 1) * sizeof *offsets);
  int32_t *conn = aq_big_alloc(((size_t)4 * ne + 1) * sizeof *conn);
  int32_t *mat = domain_material ? aq_big_alloc(((size_t)ne + 1) * sizeof *mat) : NULL;
  if (!xyz || !types || !offsets || !conn || (domain_material && !mat)) {
    aq_diag_set(d, s, path, 0, "out of memory writing the 2D mesh");
    goto done;
  }

  for (int32_t i = 0; i < nn; i++) {
    xyz[3 * i] = m->xy[2 * i];
    xyz[3 * i + 1] = m->xy[2 * i + 1];
    xyz[3 * i + 2] = 0.0;
  }
  offsets[0] = 0;
  for (int32_t e = 0; e < ne; e++) {
    int nv = m->conn[4 * e + 3] < 0 ? 3 : 4;
    types[e] = nv == 3 ? AQ_VTK_TRIANGLE : AQ_VTK_QUAD;
    for (int k = 0; k < nv; k++) conn[offsets[e] + k] = m->conn[4 * e + k];
    offsets[e + 1] = offsets[e] + nv;
    if (mat) mat[e] = domain_material[m->elem_domain[e]];
  }

  aq_vtk_array arrays[2] = {
      {"DomainIDs", AQ_VTK_INT32, 1, m->elem_domain},
      {"MaterialIDs", AQ_VTK_INT32, 1, mat},
  };
  aq_vtk_grid g = {nn, xyz, ne, types, offsets, conn, mat ? 2 : 1, arrays, 0, NULL};
  s = aq_vtk_write_crs(path, &g, crs, c, d);

done:
  free(xyz);
  free(types);
  free(offsets);
  free(conn);
  free(mat);
  return s;
}
