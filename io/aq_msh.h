/* aq_msh.h -- the 2D and 3D meshes as gmsh MSH 4.1 files (binary or
 * ASCII), for gmsh, FEniCS/dolfinx (dolfinx.io.gmshio) and meshio.
 *
 * Every physical group is one entity of the same tag.  Node tags are the
 * node indices of mesh2d.vtu / mesh3d.vtu plus one; element tags of the
 * cells (3D) or elements (2D) are their .vtu indices plus one, and the
 * faces or lines of the boundary groups follow them.
 *
 * mesh3d.msh
 *   physical volumes   one per material, in ascending material id; its
 *                      tag is the material id when every id is positive
 *                      (the usual case), else 1, 2, ... in that order;
 *                      named "material_ID (domain D, layer L, ...)" after
 *                      the domains and layers that give the id
 *   physical surfaces  one per boundary set (extrude/aq_bsets.h), tags
 *                      1, 2, ... in its order: "top", "bottom",
 *                      "lateral_DOMAIN"; faces oriented out of the mesh
 * mesh2d.msh (z = 0)
 *   physical surfaces  one per domain, tag domain index + 1, named as it
 *   physical curves    one per river reach, tag reach index + 1, named
 *                      "reach_NAME": for each 1D element (i, j) of the
 *                      reach, the line between the overland nodes of i
 *                      and j in the same domain (rivers.json's "overland"
 *                      lists), once per distinct pair: the river's mesh
 *                      edges with shared nodes, each bank's edges with
 *                      split nodes, and for a reach with a width the bank
 *                      nodes the 1D nodes exchange with
 *                      then one per `boundary` chain of the model, tags
 *                      following on, named "boundary_NAME": the outline
 *                      edges of the mesh along the chain (aq_msh_chain.c)
 *
 * Cell node order.  gmsh numbers the nodes of each type as drawn in its
 * manual ("Node ordering"; gmsh's getElementProperties gives the reference
 * coordinates); from the VTK order of aq_extrude.h, gmsh node k is VTK
 * node ORDER[k]:
 *   type                gmsh  ORDER
 *   VTK_HEXAHEDRON 12   5     0 1 2 3 4 5 6 7   (same: bottom CCW, top)
 *   VTK_WEDGE 13        6     0 2 1 3 5 4       (gmsh's bottom triangle is
 *                                               CCW seen from its top, VTK's
 *                                               is CW)
 *   VTK_PYRAMID 14      7     0 1 2 3 4         (same: base towards apex)
 *   VTK_TETRA 10        4     0 1 2 3           (same: 0 1 2 towards 3)
 *   VTK_TRIANGLE 5      2     0 1 2
 *   VTK_QUAD 9          3     0 1 2 3
 * tests/cli/msh.py checks every cell's Jacobian determinant with gmsh.
 *
 * Both files are written whole or not at all (aq_atomic.h).
 */
#ifndef AQ_MSH_H
#define AQ_MSH_H

#include "aq_bsets.h"
#include "aq_extrude.h"
#include "aq_model.h"
#include "aq_river.h"
#include "aq_status.h"
#include "aq_types.h"

/* Write the 3D mesh m with its boundary sets b.  md: the model that was
 * meshed (domain, layer names and materials).  binary: 1 binary, 0 ASCII.
 * Errors: AQ_ERR_IO, AQ_ERR_NOMEM, AQ_ERR_ARG (NULL argument, a cell type
 * not in the table). */
aq_status aq_msh_write3d(const char *path, const aq_mesh3d *m, const aq_bsets *b,
                         const aq_model *md, int binary, aq_diag *d);

/* Write the 2D mesh m (the run's mesh, as mesh2d.vtu) with the rivers'
 * network net (NULL: none).  md: the model that was meshed (domain names,
 * boundary chains).
 * Errors as aq_msh_write3d. */
aq_status aq_msh_write2d(const char *path, const aq_mesh2d *m, const aq_river_net *net,
                         const aq_model *md, int binary, aq_diag *d);

#endif /* AQ_MSH_H */
