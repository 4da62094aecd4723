/* aq_subdomain_internal.h -- one domain's part of a discretised boundary, as
 * an aq_boundary of its own (ndomains 1), so that the triangle stage can
 * mesh each domain apart (aq_tri_domains.h).
 *
 * The sub-boundary holds the domain's loop nodes (in increasing global
 * order), its edges with the domain on their left, its loops and its
 * wells, all renumbered locally; the segments, their geometry and the
 * characteristic points are the whole boundary's (borrowed: segment
 * indices and parameters stay global, so aq_boundary_eval works on them).
 * Every edge is an outer edge of the one domain (edge_right -1), so the
 * flood fill of aq_tri never leaves it, except a line inside the domain
 * (the domain on both sides).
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
} aq_subdomain;

/* Build domain dom's sub-boundary of g (g must outlive it).  Out: *s
 * (free with aq_subdomain_free in every case).  AQ_ERR_NOMEM. */
aq_status aq_subdomain_build(const aq_boundary *g, int32_t dom, aq_subdomain *s);
void aq_subdomain_free(aq_subdomain *s);

#endif /* AQ_SUBDOMAIN_INTERNAL_H */
