/* aq_extrude.h -- a 2D mesh times a layer stack -> a 3D mesh of columns.
 *
 * Every 2D element becomes a column of cells, one per sublayer (the layer
 * stack of layers/aq_layers.h, levels numbered from the top down):
 * quadrilaterals give hexahedra, triangles give wedges.  Cell c of a
 * column in sublayer s takes its bottom nodes from level s+1 and its top
 * nodes from level s.  Vertical edges are vertical (x, y of a column are
 * its 2D element's).
 *
 * 3D node numbering.  Without coincident levels (no pinch-out, no zero
 * thickness), node (level k, 2D node i) has index k*nnodes2d + i.  Where
 * consecutive levels coincide at a 2D node (pinch-out), their nodes merge
 * into one: indices are then assigned in the same order (level-major, 2D
 * node inner), skipping every (k, i) whose level k coincides with level
 * k-1 at node i; such a (k, i) uses the node of (k-1, i).  node_level[] of
 * a merged node is the topmost level of its run.  2D nodes shared by
 * several domains stay shared: one column of nodes.
 *
 * Cell node order is VTK's (checked against vtkCellValidator: every cell
 * is valid and has positive volume in VTK's own convention):
 *   VTK_HEXAHEDRON  bottom 0,1,2,3 = 2D nodes 0,1,2,3 (CCW from +z), top
 *                   4..7 above them (as in src2d/core/aq_types.h).
 *   VTK_WEDGE       bottom 0,1,2 = 2D nodes 0,2,1, top 3,4,5 above them.
 *                   NOTE: VTK wants the triangle 0,1,2 to face *away* from
 *                   3,4,5, i.e. clockwise from +z when 3,4,5 lie above; the
 *                   CCW bottom drawn in src2d/core/aq_types.h is an inverted
 *                   wedge for VTK (negative volume), so the extrusion
 *                   reverses the triangle.
 *   VTK_PYRAMID     base 0,1,2,3 with its normal (right-hand rule) towards
 *                   the apex 4.
 *   VTK_TETRA       0,1,2 with its normal towards 3.
 * Cells are listed layer by layer from the top.  Without pinch-out, each
 * layer sublayer by sublayer, each sublayer in the 2D element order; with
 * pinch-out, a layer's cells are grouped by type (hexahedra, wedges,
 * pyramids, tetrahedra), each group in that same order.
 *
 * Pinch-out.  Vertical edge j of a cell collapses where its bottom and top
 * nodes merged.  Triangle columns: 0 collapsed edges -> wedge, 1 ->
 * pyramid (base: the lateral face opposite the collapsed edge), 2 ->
 * tetrahedron, 3 -> no cell.  Quadrilateral columns: 0 -> hexahedron, 2
 * adjacent -> wedge lying on its side (its triangles are the two lateral
 * faces that touch the collapsed edges), 4 -> no cell.  Any other pattern
 * (1, 2 opposite, 3) in any sublayer splits the whole column, through all
 * its sublayers, into two triangle columns along its shorter diagonal
 * (0-2 on a tie), so that faces still match above, below and beside it.
 * With vertical edges of positive height, a convex 2D element gives
 * positive corner Jacobians in every case.
 */
#ifndef AQ_EXTRUDE_H
#define AQ_EXTRUDE_H

#include <stdint.h>

#include "aq_layers.h"
#include "aq_status.h"
#include "aq_types.h"

/* A 3D mesh, flat struct-of-arrays; everything owned by the mesh
 * (aq_mesh3d_destroy).  Sizes stay below 2^31 (int32 VTK connectivity). */
typedef struct aq_mesh3d {
  int32_t nnodes2d;     /* nodes of the 2D mesh                             */
  int32_t nlevels;      /* levels of the stack (sublayers + 1)              */
  int32_t nnodes;
  double *xyz;          /* [3*nnodes] x, y, z                               */
  double *elevation;    /* [nnodes] z (VTK point data "Elevation")          */
  int32_t *node2d;      /* [nnodes] 2D node under the node                  */
  int32_t *node_level;  /* [nnodes] level (topmost of a merged run)         */
  int32_t ncells;
  uint8_t *types;       /* [ncells] VTK cell ids (src2d/core/aq_types.h)         */
  int32_t *offsets;     /* [ncells+1] offsets[0] = 0                        */
  int32_t *conn;        /* [offsets[ncells]] node indices, VTK order        */
  int32_t *material;    /* [ncells] "MaterialIDs": the layer's material     */
  int32_t *layer;       /* [ncells] "LayerIDs": 0-based layer, top down     */
  int32_t *sublayer;    /* [ncells] "SublayerIDs": 0-based index of the
                           sublayer WITHIN its layer (0 = topmost)          */
  int32_t *domain;      /* [ncells] "DomainIDs": 2D element's domain        */
  int32_t nsplit_columns; /* quad columns split into two triangle columns   */
  int32_t ndropped;     /* (sublayer, element) slots with no volume left    */
} aq_mesh3d;

/* Extrude 2D mesh m2 through stack st (built over m2).  Out: *out owned
 * by the caller (aq_mesh3d_destroy), NULL on error.  Errors: AQ_ERR_ARG
 * (stack not built over this mesh, sizes over 2^31), AQ_ERR_NOMEM. */
aq_status aq_extrude(const aq_mesh2d *m2, const aq_stack *st, aq_mesh3d **out,
                     aq_diag *d);

/* aq_extrude on up to nthreads threads (< 1: one).  Without pinch-out the
 * nodes and cells are filled by level ranges in parallel; the mesh is the
 * same, byte for byte, for every nthreads (with pinch-out the fill stays
 * serial: the cells of a column depend on the columns before). */
aq_status aq_extrude_threads(const aq_mesh2d *m2, const aq_stack *st, int nthreads,
                             aq_mesh3d **out, aq_diag *d);

/* Free a 3D mesh and everything it owns.  NULL is allowed. */
void aq_mesh3d_destroy(aq_mesh3d *m);

/* Number of cells of one VTK type (type 0: all cells). */
int32_t aq_mesh3d_count_type(const aq_mesh3d *m, int type);

/* Validate a 3D mesh: indices in range, supported types with the right
 * node counts, no repeated node in a cell, positive corner Jacobian at
 * every corner of every cell, conformity (every face is shared by at most
 * two cells, with the same nodes in opposite order, and every unshared
 * face lies on the top, the bottom or a lateral boundary face of the
 * model).  AQ_OK or AQ_ERR_INTERNAL with d naming the first bad cell.
 * m2: the 2D mesh it was extruded from (for the lateral boundary).
 * It does not compare the mesh with the model's layers: the volume
 * oracle aq_mesh3d_check_layers (aq_layer_volume.h) does. */
aq_status aq_mesh3d_check(const aq_mesh3d *m, const aq_mesh2d *m2, aq_diag *d);

/* --- cell topology (aq_cell.c) and geometry (aq_volume.c) ---------------- */

/* Number of nodes of a supported 3D VTK type, 0 otherwise. */
int aq_cell_nnodes(int type);
/* Number of faces of a supported 3D VTK type, 0 otherwise. */
int aq_cell_nfaces(int type);
/* Face f of a cell type: local node indices in out[0..n), ordered so that
 * the right-hand normal points out of the cell; returns n (3 or 4). */
int aq_cell_face(int type, int f, int out[4]);
/* Number of faces and face f in OpenGeoSys's numbering (its MeshLib face
 * tables, whose prism nodes 0-2 are VTK's wedge nodes 3-5): local VTK node
 * indices in out[0..n), normal out of the cell; returns n (0: bad type or
 * face).  The bulk_face_ids of OpenGeoSys boundary meshes count this way. */
int aq_cell_face_ogs(int type, int f, int out[4]);

/* Exact volume of one cell whose faces are planar triangles or bilinear
 * quadrilaterals (divergence theorem, 2x2 Gauss per quadrilateral face).
 * In: nodes[aq_cell_nnodes(type)] indices into xyz[3*n] (not owned). */
double aq_cell_volume(int type, const int32_t *nodes, const double *xyz);

/* Smallest corner Jacobian (triple product of the three edges leaving a
 * corner, right-handed in the VTK convention) over the cell's corners;
 * > 0 for a valid cell. */
double aq_cell_min_jacobian(int type, const int32_t *nodes, const double *xyz);

/* Volume of every cell, summed per material.  Out: vol[ncells] (caller's
 * memory, may be NULL), *total.  AQ_ERR_ARG for bad input. */
aq_status aq_mesh3d_volumes(const aq_mesh3d *m, double *vol, double *total);

/* --- TetGen comparison (aq_volume.c) ------------------------------------- */

/* Mesh volume against TetGen, per material and in total.  All arrays
 * owned by the struct (aq_volume_check_destroy). */
typedef struct aq_volume_check {
  int32_t nmaterials;
  int32_t *material;       /* [nmaterials] material ids, ascending             */
  double *mesh_volume;     /* [nmaterials] sum of exact cell volumes           */
  double *tetgen_volume;   /* [nmaterials] TetGen's volume of the region        */
  int64_t *tetgen_ntets;   /* [nmaterials] tetrahedra TetGen made               */
  double *surface_volume;  /* [nmaterials] volume inside the triangulated region
                              surface given to TetGen (divergence theorem):
                              tells a surface fault from a TetGen fault      */
  int32_t *boundary_tris;  /* [nmaterials] triangles of the region's surface    */
  double *rel_error;       /* [nmaterials] |mesh - tetgen| / mesh               */
  double total_mesh, total_tetgen, total_rel_error;
  int64_t nonplanar_faces; /* twisted boundary quads (not planar to 1e-12
                              relative), given to TetGen as 4-triangle fans */
  int32_t *pieces;         /* [nmaterials] closed manifold pieces TetGen measured */
  int32_t nwelded;         /* nodes welded onto another at the same position   */
  int32_t nonmanifold_edges; /* region edges with more than two triangles     */
  int32_t ncavities;       /* pieces that bound a cavity (inward, counted
                              negative)                                       */
} aq_volume_check;

/* Build the closed boundary surface of every material region (faces whose
 * neighbour has another material or none, over nodes welded by position;
 * planar quads as 2 triangles, twisted quads as 4 triangles around their
 * vertex average, which bound exactly the same volume as the bilinear
 * face), split it into closed manifold pieces where the region touches
 * itself (pinch-outs), have TetGen (extrude/aq_tetgen.h) measure each
 * piece (a cavity's volume counted negative), and compare with the sum of
 * cell volumes (extrude/aq_region_surface_internal.h tells how and why).  The check
 * stays independent of the mesh's volumes: TetGen sees only the region's
 * boundary triangles, by position, and fills them with its own
 * tetrahedra.  surface_volume[] is the volume inside the surface handed
 * to TetGen, so any difference beyond round-off is TetGen's.  The caller
 * judges the errors (aq_layers_any_raster() tells planar from raster
 * models).  Out: *out owned by the caller.  Errors: AQ_ERR_NOMEM,
 * AQ_ERR_UNAVAILABLE (no TetGen), AQ_ERR_EXTERNAL (TetGen failed, or a
 * region boundary that bounds no solid). */
aq_status aq_volume_check_run(const aq_mesh3d *m, aq_volume_check **out, aq_diag *d);
void aq_volume_check_destroy(aq_volume_check *v);

#endif /* AQ_EXTRUDE_H */
