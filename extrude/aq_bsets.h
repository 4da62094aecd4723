/* aq_bsets.h -- the boundary sets of a 3D mesh, for boundary conditions:
 * its closed outer surface split into the top surface, the bottom surface
 * and the lateral boundary, the lateral part once per 2D domain.
 *
 * Every face of the 3D mesh that belongs to one cell only is in exactly
 * one set, found from the structure of the extrusion (no face matching,
 * so the sets cost a pass over the cells):
 *   lateral  a vertical face (its nodes stand over two 2D nodes) over an
 *            outline edge of the 2D mesh; the set of its cell's domain;
 *   top      a face all of whose nodes are on the top surface (level 0);
 *   bottom   a face all of whose nodes are at the bottom of their node
 *            columns.
 * No cell lies beyond the top, the bottom or the outline, so these faces
 * are outer; every other face has a cell on both sides (aq_mesh3d_check
 * holds the mesh to that; test_aquifer and tests/cli/boundary_sets.py
 * compare the sets with the faces that one cell uses).
 * Each set is a surface mesh in the OpenGeoSys convention: its own nodes,
 * each with the 3D node it is (bulk_node), and its faces (VTK_TRIANGLE or
 * VTK_QUAD, nodes in the order of OpenGeoSys's face tables, normal out of
 * the 3D mesh), each with its 3D cell (bulk_elem) and that cell's local
 * face in OpenGeoSys's numbering (bulk_face, aq_cell_face_ogs).  Within a
 * set the quadrilaterals come first, then the triangles.
 */
#ifndef AQ_BSETS_H
#define AQ_BSETS_H

#include <stdint.h>

#include "aq_extrude.h"

typedef enum aq_bset_kind { AQ_BSET_TOP = 0, AQ_BSET_BOTTOM = 1, AQ_BSET_LATERAL = 2 } aq_bset_kind;

/* One surface mesh; arrays owned by the set. */
typedef struct aq_bset {
  aq_bset_kind kind;
  int32_t domain;      /* lateral: the 2D domain; -1 for top and bottom   */
  int32_t nnodes;
  int32_t *bulk_node;  /* [nnodes] the 3D node                            */
  int32_t nfaces;
  uint8_t *types;      /* [nfaces] VTK_TRIANGLE or VTK_QUAD               */
  int32_t *offsets;    /* [nfaces+1]                                       */
  int32_t *conn;       /* [offsets[nfaces]] indices into bulk_node         */
  int32_t *bulk_elem;  /* [nfaces] the 3D cell                             */
  uint8_t *bulk_face;  /* [nfaces] its local face (OpenGeoSys numbering)   */
  double area;         /* sum of the face areas (bilinear quads exactly)   */
} aq_bset;

/* All sets: top, bottom, then one lateral set per 2D domain that has
 * lateral faces, in domain order.  Owned (aq_bsets_free). */
typedef struct aq_bsets {
  int32_t nsets;
  aq_bset *set;
  int64_t nfaces;      /* faces of all sets: the 3D mesh's outer faces     */
} aq_bsets;

/* Build the boundary sets of m (extruded over base, whose element domains
 * the cells carry).  Out: *out (free with aq_bsets_free in every case).
 * Errors: AQ_ERR_NOMEM, AQ_ERR_ARG (m not extruded over base). */
aq_status aq_bsets_build(const aq_mesh3d *m, const aq_mesh2d *base, aq_bsets *out, aq_diag *d);
void aq_bsets_free(aq_bsets *b);

/* Area of a face with n = 3 or 4 nodes (bilinear quad: 2x2 Gauss). */
double aq_face_area(const double *xyz, const int32_t *nodes, int n);

#endif /* AQ_BSETS_H */
