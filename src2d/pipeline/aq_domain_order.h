/* aq_domain_order.h -- meshing in an order that the file does not choose.
 *
 * Several stages visit the domains one after the other (parity control,
 * the quad stage's residual moves and clean-up run over elements grouped
 * by domain), so the order of the domains in the file changed the mesh:
 * on the random models of test_metamorphic, reordering the domain blocks
 * changed a domain's quad count by up to 19%.  The pipeline therefore
 * meshes the domains in a canonical order that depends on the geometry
 * alone, and gives every result back in the file's order.
 *
 * Canonical order: a domain's key is the list of its loop points' (x, y),
 * sorted lexicographically; domains are sorted by their keys, compared as
 * sequences.  Two distinct domains of a valid model never share a key (it
 * would take two domains with the same loops), and the order is the same
 * after a translation or a positive scaling of the model.
 *
 * The permute functions renumber domains in place: after the call, domain
 * k is the one that was domain order[k] (order: a permutation of
 * 0..ndomains-1).  Loops move with their domains; every domain reference
 * (loop lists, wells, boundary edges and segments, element domains)
 * follows.
 */
#ifndef AQ_DOMAIN_ORDER_H
#define AQ_DOMAIN_ORDER_H

#include <stddef.h>
#include <stdint.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_types.h"

/* Rotate every loop of m to start at its lexicographically smallest
 * point (x, y): where a loop starts in the file must not matter either
 * (the boundary nodes are numbered along the loops, and the quad stage
 * visits them in that order). */
void aq_model_canonical_loop_starts(aq_model *m);

/* Out: order[m->ndomains], the canonical order.  AQ_OK or AQ_ERR_NOMEM. */
aq_status aq_domain_canonical_order(const aq_model *m, int32_t *order);

aq_status aq_model_permute_domains(aq_model *m, const int32_t *order);
aq_status aq_boundary_permute_domains(aq_boundary *b, const int32_t *order);
aq_status aq_mesh2d_permute_domains(aq_mesh2d *m, const int32_t *order);

/* Per-domain values: base[k] becomes base[order[k]] (elements of `size`
 * bytes, nd of them). */
aq_status aq_domain_permute_values(void *base, size_t size, int32_t nd, const int32_t *order);

/* The inverse permutation: inv[order[k]] = k.  Out: inv[n]. */
void aq_domain_order_invert(const int32_t *order, int32_t n, int32_t *inv);

#endif /* AQ_DOMAIN_ORDER_H */
