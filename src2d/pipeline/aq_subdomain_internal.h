/* aq_subdomain_internal.h -- one domain's part of a discretised boundary, as
 * an aq_boundary of its own (ndomains 1), so that the triangle and quad
 * stages can mesh each domain apart (aq_domains_par.h).
 *
 * The sub-boundary holds the domain's loop nodes (in increasing global
 * order), its edges with the domain on their left, its loops and its
 * wells, all renumbered locally; the segments, their geometry and the
 * characteristic points are the whole boundary's (borrowed: segment
 * indices and parameters stay global, so aq_boundary_eval works on them).
 * Edge sides come in two versions that differ only in edge_right:
 *   - for the triangles every edge is an outer edge of the one domain
 *     (edge_right -1), so the flood fill of aq_tri never leaves it;
 *   - for the quads an interface edge keeps a right side (0): the quad
 *     stage adds template points only on outer edges, and an interface
 *     edge must stay one edge, shared with the neighbour's own mesh.
 * aq_subdomain_for_tri / _for_quad switch between them.
 */
#ifndef AQ_SUBDOMAIN_INTERNAL_H
#define AQ_SUBDOMAIN_INTERNAL_H

#include <stdint.h>

#include "aq_boundary.h"

typedef struct aq_subdomain {
  int32_t dom;            /* the domain in the whole boundary                */
  aq_boundary b;          /* the sub-boundary; its own arrays are owned here,
                             segment arrays, geometry and characteristic
                             points point into the whole (not owned)         */
  int32_t *node_global;   /* [b.nnodes] local -> global boundary node        */
  int32_t *well_global;   /* [b.nwells] local -> global well                 */
  int32_t *right_tri;     /* [b.nedges] edge_right for the triangles (-1)    */
  int32_t *right_quad;    /* [b.nedges] for the quads: 0 on an interface     */
  int8_t *interface_node; /* [b.nnodes] 1: a LINE/CURVE node inside an
                             interface segment (two domains share it)       */
} aq_subdomain;

/* Build domain dom's sub-boundary of g (g must outlive it).  Out: *s
 * (free with aq_subdomain_free in every case).  AQ_ERR_NOMEM. */
aq_status aq_subdomain_build(const aq_boundary *g, int32_t dom, aq_subdomain *s);
void aq_subdomain_free(aq_subdomain *s);

/* The sub-boundary with the edge sides for each stage (see above). */
const aq_boundary *aq_subdomain_for_tri(aq_subdomain *s);
const aq_boundary *aq_subdomain_for_quad(aq_subdomain *s);

#endif /* AQ_SUBDOMAIN_INTERNAL_H */
