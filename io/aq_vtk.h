/* aq_vtk.h -- VTK XML unstructured-grid (.vtu) writing and reading.
 *
 * The C interface of a small C++ adapter (aq_vtk_adapter.cpp): every VTK
 * call is made there, every exception is caught and turned into a status.
 * Built without VTK, each function returns AQ_ERR_UNAVAILABLE.
 *
 * Writing is atomic: the file is written under a temporary name in the
 * same folder and renamed over `path` only when complete; on failure
 * nothing is left behind.
 */
#ifndef AQ_VTK_H
#define AQ_VTK_H

#include <stdint.h>

#include "aq_status.h"

typedef enum aq_vtk_type {
  AQ_VTK_INT32 = 0,
  AQ_VTK_FLOAT64 = 1,
  AQ_VTK_UINT64 = 2 /* OpenGeoSys's bulk_*_ids (its std::size_t properties) */
} aq_vtk_type;
typedef enum aq_vtk_compress {
  AQ_VTK_LZ4 = 0,  /* default: fast; ParaView and VTK >= 8 read it */
  AQ_VTK_ZLIB = 1, /* slower; readable by meshio and older tools   */
  AQ_VTK_NONE = 2
} aq_vtk_compress;

/* A named data array (point or cell data).  Not owned: points to the
 * caller's memory, which must stay valid during the call. */
typedef struct aq_vtk_array {
  const char *name;
  aq_vtk_type type;
  int ncomp;          /* components per tuple (1 for scalars)     */
  const void *data;   /* [ntuples*ncomp] int32_t, double or uint64_t */
} aq_vtk_array;

/* An unstructured grid as flat arrays.  Not owned (caller's memory).
 * Cell c has nodes conn[offsets[c] .. offsets[c+1]), types[c] a VTK id. */
typedef struct aq_vtk_grid {
  int64_t npoints;
  const double *xyz;        /* [3*npoints]                 */
  int64_t ncells;
  const uint8_t *types;     /* [ncells]                    */
  const int32_t *offsets;   /* [ncells+1], offsets[0] = 0  */
  const int32_t *conn;      /* [offsets[ncells]]           */
  int ncell_arrays;
  const aq_vtk_array *cell_arrays;
  int npoint_arrays;
  const aq_vtk_array *point_arrays;
} aq_vtk_grid;

/* Write g to path as binary appended XML (.vtu) with the given
 * compression.  AQ_ERR_IO if the file cannot be written, AQ_ERR_EXTERNAL
 * if VTK fails, AQ_ERR_ARG for an inconsistent grid (bad counts, offsets
 * or node indices), AQ_ERR_UNAVAILABLE without VTK. */
aq_status aq_vtk_write(const char *path, const aq_vtk_grid *g,
                       aq_vtk_compress compress, aq_diag *d);

/* The same with field data "CRS" (one string: the coordinate reference
 * system, aq_crs.h) when crs is not NULL (not owned). */
aq_status aq_vtk_write_crs(const char *path, const aq_vtk_grid *g, const char *crs,
                           aq_vtk_compress compress, aq_diag *d);

/* A grid read back from a file: everything owned by it. */
typedef struct aq_vtk_read_grid {
  int64_t npoints, ncells;
  double *xyz;       /* [3*npoints] */
  uint8_t *types;    /* [ncells]    */
  int32_t *offsets;  /* [ncells+1]  */
  int32_t *conn;
  int narrays;       /* cell arrays then point arrays */
  char **array_name;
  int *array_is_point;   /* 1: point data, 0: cell data */
  int *array_ncomp;
  double **array_data;   /* values converted to double  */
} aq_vtk_read_grid;

/* Read a .vtu file (for tests and tools).  Out: *out, free with
 * aq_vtk_read_grid_destroy. */
aq_status aq_vtk_read(const char *path, aq_vtk_read_grid **out, aq_diag *d);
void aq_vtk_read_grid_destroy(aq_vtk_read_grid *g);
/* Index of the named array (point or cell data), or -1. */
int aq_vtk_read_grid_find(const aq_vtk_read_grid *g, const char *name, int is_point);

struct aq_mesh2d;

/* Write a 2D mesh (src2d/core/aq_types.h) as a .vtu: points at z = 0,
 * VTK_TRIANGLE / VTK_QUAD cells, cell data "DomainIDs" (Int32, the
 * element's domain) and, when domain_material is not NULL, "MaterialIDs"
 * (Int32, domain_material[domain]).  In: m, domain_material[m->ndomains]
 * (not owned).  Same errors as aq_vtk_write, AQ_ERR_ARG for a bad mesh. */
aq_status aq_mesh2d_write_vtu(const char *path, const struct aq_mesh2d *m,
                              const int32_t *domain_material, aq_vtk_compress c,
                              aq_diag *d);

/* The same with field data "CRS" = crs when crs is not NULL (not owned). */
aq_status aq_mesh2d_write_vtu_crs(const char *path, const struct aq_mesh2d *m,
                                  const int32_t *domain_material, const char *crs,
                                  aq_vtk_compress c, aq_diag *d);

struct aq_mesh3d;

/* Write a 3D mesh (extrude/aq_extrude.h) as a .vtu without copying its
 * arrays: cell data MaterialIDs, LayerIDs, SublayerIDs, DomainIDs (Int32),
 * point data Elevation (Float64), ReachIDs and WellIDs (Int32: the river
 * reach or the well whose column the node is in, -1 elsewhere; NULL gives
 * -1 everywhere).  In: m, reach_id[m->nnodes], well_id[m->nnodes] (not
 * owned).  Errors as aq_vtk_write, AQ_ERR_ARG for a NULL argument. */
aq_status aq_mesh3d_write_vtu(const char *path, const struct aq_mesh3d *m, const int32_t *reach_id,
                              const int32_t *well_id, aq_vtk_compress c, aq_diag *d);
/* The same with field data "CRS" = crs when crs is not NULL (not owned). */
aq_status aq_mesh3d_write_vtu_crs(const char *path, const struct aq_mesh3d *m,
                                  const int32_t *reach_id, const int32_t *well_id,
                                  const char *crs, aq_vtk_compress c, aq_diag *d);

struct aq_bset;

/* Write one boundary set of m (extrude/aq_bsets.h) as an OpenGeoSys
 * boundary mesh: its nodes and faces (VTK_TRIANGLE, VTK_QUAD), point data
 * bulk_node_ids, cell data bulk_element_ids and bulk_face_ids (UInt64, as
 * OpenGeoSys's own tools write them).  Errors as aq_vtk_write, AQ_ERR_NOMEM. */
/* File name (no folder) of boundary set t: mesh3d_top.vtu,
 * mesh3d_bottom.vtu, mesh3d_lateral_DOMAIN.vtu (domain names are
 * [A-Za-z0-9_.-]).  domain_name: the model's.  Caller frees; NULL on OOM. */
char *aq_bset_file_name(const struct aq_bset *t, char *const *domain_name);

aq_status aq_bset_write_vtu(const char *path, const struct aq_mesh3d *m, const struct aq_bset *t,
                            aq_vtk_compress c, aq_diag *d);
/* The same with field data "CRS" = crs when crs is not NULL (not owned). */
aq_status aq_bset_write_vtu_crs(const char *path, const struct aq_mesh3d *m, const struct aq_bset *t,
                                const char *crs, aq_vtk_compress c, aq_diag *d);

#endif /* AQ_VTK_H */
