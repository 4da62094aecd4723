/* aq_vtk_stub.c -- the plain-C part of io/aq_vtk.h.
 *
 * Always compiled: aq_vtk_read_grid_destroy and aq_vtk_read_grid_find.
 * Without VTK (AQ_HAVE_VTK undefined) it also provides aq_vtk_write and
 * aq_vtk_read, which only report AQ_ERR_UNAVAILABLE; with VTK they live
 * in aq_vtk_adapter.cpp.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_vtk.h"

void aq_vtk_read_grid_destroy(aq_vtk_read_grid *g) {
  if (!g) return;
  free(g->xyz);
  free(g->types);
  free(g->offsets);
  free(g->conn);
  for (int i = 0; i < g->narrays; i++) {
    if (g->array_name) free(g->array_name[i]);
    if (g->array_data) free(g->array_data[i]);
  }
  free(g->array_name);
  free(g->array_is_point);
  free(g->array_ncomp);
  free(g->array_data);
  free(g);
}

int aq_vtk_read_grid_find(const aq_vtk_read_grid *g, const char *name, int is_point) {
  if (!g || !name) return -1;
  for (int i = 0; i < g->narrays; i++)
    if (g->array_is_point[i] == (is_point != 0) && strcmp(g->array_name[i], name) == 0)
      return i;
  return -1;
}

#ifndef AQ_HAVE_VTK
aq_status aq_vtk_write(const char *path, const aq_vtk_grid *g, aq_vtk_compress compress,
                       aq_diag *d) {
  (void)g;
  (void)compress;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, path, 0, "aqmesh was built without VTK");
}

aq_status aq_vtk_write_crs(const char *path, const aq_vtk_grid *g, const char *crs,
                           aq_vtk_compress compress, aq_diag *d) {
  (void)crs;
  return aq_vtk_write(path, g, compress, d);
}

aq_status aq_vtk_read(const char *path, aq_vtk_read_grid **out, aq_diag *d) {
  if (out) *out = NULL;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, path, 0, "aqmesh was built without VTK");
}
#endif
