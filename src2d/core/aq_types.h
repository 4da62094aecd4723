/* aq_types.h -- mesh data types shared by all stages, and the local
 * numbering of every element kind.
 *
 * All meshes are flat, 0-based struct-of-arrays.  Elements are listed by
 * node index; orientation is counter-clockwise seen from +z.
 *
 *   triangle (VTK_TRIANGLE = 5)        quadrilateral (VTK_QUAD = 9)
 *
 *        2                               3 ----- 2
 *        | \                             |       |
 *        |   \     edge i joins          |       |     edge i joins
 *        0 --- 1   node i, node i+1      0 ----- 1     node i, node i+1 (mod 4)
 *
 *   In a mixed 2D mesh every element has 4 slots; a triangle has
 *   conn[4*e+3] == -1.  Neighbour j of element e lies across edge j.
 *
 *   wedge / prism (VTK_WEDGE = 13)     hexahedron (VTK_HEXAHEDRON = 12)
 *
 *        4                                 7 ------ 6
 *       /|\          top    3,4,5         /|       /|      top    4,5,6,7
 *      3 --- 5                          4 ------ 5 |
 *      | 1   |       bottom 0,1,2       |  3 ----|- 2      bottom 0,1,2,3
 *      |/  \ |       CLOCKWISE seen     | /      | /       (CCW seen from +z)
 *      0 --- 2       from +z (VTK: its  0 ------ 1         node i+4 above i
 *                    normal points away
 *                    from the top); node i+3 above node i.  A CCW 2D
 *                    triangle (a,b,c) gives the wedge (a,c,b, a',c',b').
 *
 *   pyramid (VTK_PYRAMID = 14): base 0,1,2,3 whose right-hand normal points
 *   towards the apex 4.   tetra (VTK_TETRA = 10): 0,1,2 with its normal
 *   towards 3.
 *
 *   Extruded cells take bottom nodes from the lower level and top nodes
 *   from the upper level; with the orders above a positive 2D orientation
 *   gives a positive Jacobian at every corner (extrude/aq_extrude.h).
 */
#ifndef AQ_TYPES_H
#define AQ_TYPES_H

#include <stdint.h>

#include "aq_status.h"

/* VTK cell type ids, used in every cell-type array of aqmesh. */
enum {
  AQ_VTK_TETRA = 10,
  AQ_VTK_TRIANGLE = 5,
  AQ_VTK_QUAD = 9,
  AQ_VTK_HEXAHEDRON = 12,
  AQ_VTK_WEDGE = 13,
  AQ_VTK_PYRAMID = 14
};

/* What a 2D node is tied to.  Boundary nodes keep their geometry during
 * smoothing: fixed nodes never move; segment nodes move only along their
 * segment (aq_boundary_eval of src2d/boundary/aq_boundary.h). */
typedef enum aq_node_kind {
  AQ_NODE_FIXED = 0,    /* a model point (corner, characteristic point) or a well */
  AQ_NODE_LINE = 1,     /* inside a straight segment                    */
  AQ_NODE_CURVE = 2,    /* inside a curved (B-spline) segment           */
  AQ_NODE_INTERIOR = 3  /* free interior node                           */
} aq_node_kind;

/* A 2D mesh of triangles and/or quadrilaterals over all domains.
 * Nodes [0, nbnodes) are the boundary nodes, in the order of the
 * aq_boundary the mesh was built from; wells and interior nodes follow.
 * Nodes on interfaces appear once and are shared by both domains.
 * Everything is owned by the mesh (aq_mesh2d_destroy). */
typedef struct aq_mesh2d {
  int32_t ndomains;      /* number of domains (model order)              */
  int32_t nnodes;
  int32_t nbnodes;       /* boundary nodes come first                    */
  double *xy;            /* [2*nnodes]                                   */
  double *spacing;       /* [nnodes] required spacing at the node        */
  int8_t *node_kind;     /* [nnodes] aq_node_kind                        */
  int32_t *node_seg;     /* [nnodes] boundary segment, -1 if none        */
  double *node_u;        /* [nnodes] parameter on that segment           */
  int32_t nelems;
  int32_t *conn;         /* [4*nelems] CCW; conn[4e+3] = -1: triangle    */
  int32_t *elem_domain;  /* [nelems] 0-based domain index                */
  int32_t cap_nodes, cap_elems; /* allocated capacity (internal)       */
} aq_mesh2d;

/* Allocate an empty mesh with room for the given counts.  NULL on OOM. */
aq_mesh2d *aq_mesh2d_new(int32_t ndomains, int32_t cap_nodes, int32_t cap_elems);
/* Grow capacity (keeps contents).  AQ_ERR_NOMEM on failure. */
aq_status aq_mesh2d_reserve(aq_mesh2d *m, int32_t cap_nodes, int32_t cap_elems);
void aq_mesh2d_destroy(aq_mesh2d *m);

/* Counts of one domain (or all with domain < 0). */
int32_t aq_mesh2d_count_tris(const aq_mesh2d *m, int32_t domain);
int32_t aq_mesh2d_count_quads(const aq_mesh2d *m, int32_t domain);

/* The node of m at exactly each of n positions xy[2n] (model points are
 * mesh nodes at their own coordinates): node[k], -1 where there is none,
 * the lowest index where there are several.  O((nnodes + n) log n).
 * Out: node[n] (caller's memory).  AQ_ERR_NOMEM. */
aq_status aq_mesh2d_nodes_at(const aq_mesh2d *m, const double *xy, int32_t n, int32_t *node);

/* Flags for aq_mesh2d_check(). */
enum {
  AQ_CHECK_DELAUNAY = 1, /* triangles: constrained Delaunay away from constraints */
  AQ_CHECK_ALLQUAD = 2,  /* no triangle may be left                             */
  AQ_CHECK_PARITY = 4    /* T = 2I + B - 2 + 2H - 2S per domain, T even         */
};

struct aq_boundary;

/* Validate a 2D mesh: node indices in range, no repeated node in an
 * element, positive orientation (exact predicate) of every triangle and
 * of every corner of every quad, each edge in at most two elements with
 * opposite directions (conformity, adjacency symmetry), edges used once
 * are exactly the boundary edges of `bnd` (when bnd is not NULL; an outer
 * edge may instead be split by boundary nodes added after the boundary,
 * numbered from nbnodes on, its pieces used once in its direction), and the
 * two sides of every interface edge in the right domains.  Plus the
 * checks selected by `flags`.  AQ_OK or AQ_ERR_INTERNAL with d filled. */
aq_status aq_mesh2d_check(const aq_mesh2d *m, const struct aq_boundary *bnd,
                          int flags, aq_diag *d);

#endif /* AQ_TYPES_H */
