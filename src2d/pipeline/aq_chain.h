/* aq_chain.h -- the outline edges of a 2D mesh along the model's
 * `boundary` chains (the fixed-head boundaries of the exports).
 *
 * A chain edge p-q is a loop edge of one domain, so in the mesh it is a
 * run of outline edges (used by one element only) between the node at p
 * and the node at q, with no other model point between.  Model points are
 * mesh nodes at exactly their coordinates; with split river nodes a point
 * may have several nodes, and every one is tried. */
#ifndef AQ_CHAIN_H
#define AQ_CHAIN_H

#include <stdint.h>

#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* The outline edges of m along each boundary chain of md (the model that
 * was meshed).  Out (caller frees *lines and *elems): (*lines)[2k],
 * (*lines)[2k+1] the nodes of edge k in element direction, (*elems)[k] its
 * element; chain bi's edges are k in [start[bi], start[bi+1]) (start:
 * caller's, [md->nboundaries+1]).  A chain edge whose points are not mesh
 * nodes gives no edge.  AQ_ERR_NOMEM. */
aq_status aq_chain_edges(const aq_model *md, const aq_mesh2d *m, int32_t **lines, int32_t **elems,
                         int32_t *start, aq_diag *d);

#endif /* AQ_CHAIN_H */
