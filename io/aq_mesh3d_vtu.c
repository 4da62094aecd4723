/* aq_mesh3d_vtu.c -- a 3D mesh as a .vtu through aq_vtk_write (no copies:
 * the grid points at the mesh's own arrays). */
#include <stdlib.h>

#include "aq_extrude.h"
#include "aq_vtk.h"

aq_status aq_mesh3d_write_vtu(const char *path, const struct aq_mesh3d *m, const int32_t *reach_id,
                              const int32_t *well_id, aq_vtk_compress c, aq_diag *d) {
  return aq_mesh3d_write_vtu_crs(path, m, reach_id, well_id, NULL, c, d);
}

aq_status aq_mesh3d_write_vtu_crs(const char *path, const struct aq_mesh3d *m,
                                  const int32_t *reach_id, const int32_t *well_id,
                                  const char *crs, aq_vtk_compress c, aq_diag *d) {
  if (!path || !m)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_mesh3d_write_vtu: NULL argument");
  int32_t *none = NULL; /* -1 at every node: no river or no well */
  if (!reach_id || !well_id) {
    none = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
    if (!none) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory (%s)", path);
    for (int32_t i = 0; i < m->nnodes; i++) none[i] = -1;
  }
  aq_vtk_array cells[4] = {
      {"MaterialIDs", AQ_VTK_INT32, 1, m->material},
      {"LayerIDs", AQ_VTK_INT32, 1, m->layer},
      {"SublayerIDs", AQ_VTK_INT32, 1, m->sublayer},
      {"DomainIDs", AQ_VTK_INT32, 1, m->domain},
  };
  aq_vtk_array points[3] = {{"Elevation", AQ_VTK_FLOAT64, 1, m->elevation},
                            {"ReachIDs", AQ_VTK_INT32, 1, reach_id ? reach_id : none},
                            {"WellIDs", AQ_VTK_INT32, 1, well_id ? well_id : none}};
  aq_vtk_grid g = {0};
  g.npoints = m->nnodes;
  g.xyz = m->xyz;
  g.ncells = m->ncells;
  g.types = m->types;
  g.offsets = m->offsets;
  g.conn = m->conn;
  g.ncell_arrays = 4;
  g.cell_arrays = cells;
  g.npoint_arrays = 3;
  g.point_arrays = points;
  aq_status s = aq_vtk_write_crs(path, &g, crs, c, d);
  free(none);
  return s;
}
