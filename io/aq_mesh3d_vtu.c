/* aq_mesh3d_vtu.c -- a 3D mesh as a .vtu through aq_vtk_write (no copies:
 * the grid points at the mesh's own arrays). */
#include "aq_extrude.h"
#include "aq_vtk.h"

aq_status aq_mesh3d_write_vtu(const char *path, const struct aq_mesh3d *m, aq_vtk_compress c,
                              aq_diag *d) {
  if (!path || !m)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_mesh3d_write_vtu: NULL argument");
  aq_vtk_array cells[4] = {
      {"MaterialIDs", AQ_VTK_INT32, 1, m->material},
      {"LayerIDs", AQ_VTK_INT32, 1, m->layer},
      {"SublayerIDs", AQ_VTK_INT32, 1, m->sublayer},
      {"DomainIDs", AQ_VTK_INT32, 1, m->domain},
  };
  aq_vtk_array points[1] = {{"Elevation", AQ_VTK_FLOAT64, 1, m->elevation}};
  aq_vtk_grid g = {0};
  g.npoints = m->nnodes;
  g.xyz = m->xyz;
  g.ncells = m->ncells;
  g.types = m->types;
  g.offsets = m->offsets;
  g.conn = m->conn;
  g.ncell_arrays = 4;
  g.cell_arrays = cells;
  g.npoint_arrays = 1;
  g.point_arrays = points;
  return aq_vtk_write(path, &g, c, d);
}
