/* aq_quad_cleanup_internal.h -- step 3 of the quad stage: topological clean-up of
 * an all-quad mesh (aq_quad*.c only). */
#ifndef AQ_QUAD_CLEANUP_INTERNAL_H
#define AQ_QUAD_CLEANUP_INTERNAL_H

#include "aq_quad_ctx_internal.h"

typedef struct aq_q_clean_opts {
  /* In: a swap (other than a repair) may not make a quad with a scaled
   * Jacobian below this at the current node positions
   * (AQ_QUAD_SCHED_FIRST_SJ before any smoothing; lower once smoothing
   * follows and has already settled the mesh) */
  double new_sj;
  /* In (0: no limit): while the mesh has more nodes, quads are also
   * collapsed where the valence cost rises by at most shed_loss half
   * units (aq_q_valence_cost) and the quads around stay at sj
   * AQ_QUAD_SHED_SJ or more, smallest rise first, then best quality (a
   * leftover triangle's template adds several nodes, a node split one:
   * this gives them back) */
  int32_t max_nodes;
  int shed_loss;
} aq_q_clean_opts;

/* Doublet removal, diagonal swaps and quad collapses on ctx->m.
 * ctx->topo: built here if not valid; left valid if the last pass changed
 * nothing (else invalid: the nodes are renumbered).  near (if not NULL):
 * In/Out, owned by the caller, a flag per node or NULL; on return NULL if
 * no move was made and none came in, else the flags that came in
 * (renumbered with the nodes) plus the nodes of the quads the moves
 * changed.  AQ_ERR_NOMEM. */
aq_status aq_quad_cleanup(aq_q_ctx *ctx, const aq_q_clean_opts *o, uint8_t **near);

#endif /* AQ_QUAD_CLEANUP_INTERNAL_H */
