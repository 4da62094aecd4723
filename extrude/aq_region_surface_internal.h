/* aq_region_surface_internal.h -- internal to extrude/: the boundary surface of one
 * material region of a 3D mesh as closed manifold pieces, the input of the
 * TetGen volume check (aq_volume.c).
 *
 * The surface is rebuilt from positions, not from the mesh's node
 * numbering, so that TetGen measures the solid the cells occupy in space:
 *   1. Weld: nodes at the same position (exactly equal x, y, z) become one
 *      point.  Meshes may hold distinct nodes at one position (split river
 *      nodes, one column per domain); unwelded, the walls between such
 *      columns are two coincident boundary faces, which TetGen rightly
 *      calls a self-intersection.
 *   2. Cancel: two boundary faces of the region over the same welded
 *      points with opposite orientations bound cells of the region on both
 *      sides: they are interior and dropped.
 *   3. Triangulate: planar faces as 2 triangles, twisted quads as 4
 *      triangles around their vertex average (exactly the bilinear face's
 *      volume, see aq_volume.c).
 *   4. Split into closed manifold pieces.  Where the region touches itself
 *      (a layer that pinches to zero along a line with thickness on both
 *      sides, two layers of one material glued where the layer between
 *      them vanished), an edge carries 4, 6, ... triangles.  Around such an
 *      edge the triangles are sorted by angle; the region fills the
 *      sectors from each triangle that runs the edge backwards to the next
 *      one (counter-clockwise about the edge) that runs it forwards, and
 *      these two are paired.  Edge-connected components over the pairs are
 *      the pieces; each gets its own copy of the points it uses, so pieces
 *      that touch along an edge or at a vertex are measured separately.
 * Each piece's orientation (outward, or inward for a cavity enclosed by
 * the region) is the sign of the volume it bounds; TetGen's (unsigned)
 * volume of the piece is counted with that sign.  Before TetGen sees a
 * piece, aq_volume.c stretches it in z by the power of two that makes it
 * about as tall as it is wide (exact in floating point, and so is
 * dividing the volume back), so that thin layers are not degenerate for
 * TetGen's coplanarity tests.
 *
 * Why this stays an independent measurement: nothing here uses the
 * cells' volumes or the layer stack; TetGen receives only triangles by
 * position and fills them with its own tetrahedra, whose volumes the
 * adapter sums.  Welding and cancelling only remove what has no volume
 * (coincident walls), and the split into pieces only tells TetGen where
 * one solid ends and the next begins.
 */
#ifndef AQ_REGION_SURFACE_H
#define AQ_REGION_SURFACE_H

#include <stdint.h>

#include "aq_extrude.h"

/* Boundary faces of a mesh and its welded nodes, shared by the regions. */
typedef struct aq_region_faces {
  const aq_mesh3d *m;  /* not owned                                        */
  int32_t *weld;       /* [nnodes] the lowest node at the same position     */
  int64_t *slot;       /* [n] face slots on a region boundary (both sides)  */
  int64_t n;
  int32_t nwelded;     /* nodes welded onto another one                     */
} aq_region_faces;

/* The closed pieces of one region: piece p has points
 * xyz[3*pt_start[p] .. 3*pt_start[p+1]) and triangles
 * tri[3*tri_start[p] .. 3*tri_start[p+1]) numbered from 0 within the
 * piece; sign[p] = +1 outward (a solid), -1 inward (a cavity). */
typedef struct aq_region_pieces {
  int32_t npieces;
  double *xyz;
  int32_t *tri;
  int32_t *pt_start, *tri_start; /* [npieces+1] */
  int8_t *sign;                  /* [npieces]   */
  double signed_volume;          /* sum over the pieces (divergence theorem) */
  int64_t nonplanar;             /* twisted quads given as 4-triangle fans   */
  int32_t nonmanifold_edges;     /* edges with more than two triangles       */
} aq_region_pieces;

/* Weld m's nodes and collect its region boundary faces.  Out: *f (free
 * with aq_region_faces_free).  AQ_ERR_NOMEM, or aq_faces_scan's errors. */
aq_status aq_region_faces_build(const aq_mesh3d *m, aq_region_faces *f, aq_diag *d);
void aq_region_faces_free(aq_region_faces *f);

/* The pieces of the region of material `mat`.  Out: *p, replaced (its
 * arrays reused; free with aq_region_pieces_free).  AQ_ERR_NOMEM;
 * AQ_ERR_EXTERNAL when an edge's triangles do not alternate in direction
 * around it (the faces overlap: no solid has that boundary). */
aq_status aq_region_pieces_build(const aq_region_faces *f, int32_t mat, aq_region_pieces *p,
                                 aq_diag *d);
void aq_region_pieces_free(aq_region_pieces *p);

#endif /* AQ_REGION_SURFACE_H */
