/* aq_quad_resmooth.h -- the quad stage's smoothing on a finished all-quad
 * mesh, started at chosen nodes.
 *
 * For meshes put together from pieces converted apart
 * (src2d/pipeline/aq_domains_par.h): a node on an interface cannot slide
 * along its segment while each domain is converted alone (the domains
 * must agree on it), so once the pieces are merged the smoothing runs
 * again from those nodes, seeing both sides.  The same rules as inside
 * aq_quad_convert: interior nodes move freely, LINE/CURVE boundary nodes
 * along their segment, FIXED nodes never; no element is inverted or made
 * non-convex.
 */
#ifndef AQ_QUAD_RESMOOTH_H
#define AQ_QUAD_RESMOOTH_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_types.h"

/* Smooth m (all quads, built from bnd) for at most `passes` passes: the
 * first visits the nodes with seed[v] != 0 and the nodes of their quads,
 * later ones the nodes near those that moved.  seed: [m->nnodes].
 * AQ_ERR_NOMEM. */
aq_status aq_quad_resmooth(aq_mesh2d *m, const aq_boundary *bnd, int passes, const uint8_t *seed);

#endif /* AQ_QUAD_RESMOOTH_H */
