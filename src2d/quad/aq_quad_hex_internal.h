/* aq_quad_hex_internal.h -- hexagon plans shared by the residual movement (which
 * judges outer-edge templates) and the mixed-mesh stage (which makes
 * them), aq_quad*.c only.
 *
 * A hexagon (six nodes, counter-clockwise; flat[i] = 1 for a node
 * inserted on an edge) is split into quads by a chord, a fan around a new
 * centre node, or two new inner nodes, whichever gives the best worst
 * scaled Jacobian.  A chord whose ends are already joined by an edge is
 * refused: the element index answers that without a scan of the mesh.
 */
#ifndef AQ_QUAD_HEX_INTERNAL_H
#define AQ_QUAD_HEX_INTERNAL_H

#include <stdint.h>

#include "aq_quad_mesh_internal.h"

/* Node -> elements when built (nn0 nodes, ne0 elements), plus linked
 * lists node -> elements written since (lhead[v] first entry, lnext,
 * lelem).  lfail: an allocation failed, look-ups scan the mesh instead
 * (same answers, slower).  Zero-initialise; owns its arrays. */
typedef struct aq_q_elem_index {
  int32_t *estart, *elist, nn0, ne0;
  int32_t *lhead, *lnext, *lelem, lcapn, lcap, nl, lfail;
} aq_q_elem_index;
/* (Re)build the index of m's current elements.  AQ_ERR_NOMEM. */
aq_status aq_q_elem_index_build(aq_q_elem_index *ix, const aq_mesh2d *m);
/* Element e was written (a new or a rewritten slot): add it to the
 * look-up of its nodes. */
void aq_q_elem_index_add(aq_q_elem_index *ix, const aq_mesh2d *m, int32_t e);
void aq_q_elem_index_free(aq_q_elem_index *ix);

/* 1 if a and b are joined by an edge of some element (ix may be NULL: a
 * full scan). */
int aq_q_nodes_joined(const aq_mesh2d *m, const aq_q_elem_index *ix, int32_t a, int32_t b);

/* Best plan for hexagon p (flat_in marks inserted nodes): a chord
 * (*chord), a centre fan (*fan) or two new nodes (*dbl), -1 when unused;
 * returns its worst scaled Jacobian (-INFINITY if none is valid).  ix:
 * as in aq_q_nodes_joined. */
double aq_q_hex_plan(const aq_mesh2d *m, const aq_q_elem_index *ix, const int32_t *p,
                     const int *flat_in, int *chord, int *fan, int *dbl);

/* Split hexagon p into quads of domain dom by its plan; the first quad
 * goes to slot `replace`; new nodes counted in *added; what is written
 * is added to ix (if not NULL).  AQ_ERR_NOMEM. */
aq_status aq_q_split_hex(aq_mesh2d *m, aq_q_elem_index *ix, int32_t dom, const int32_t *p,
                         const int *flat, int32_t replace, int32_t *added);

#endif /* AQ_QUAD_HEX_INTERNAL_H */
