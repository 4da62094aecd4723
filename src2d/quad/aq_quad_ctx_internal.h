/* aq_quad_ctx_internal.h -- the state every step of the quad stage shares
 * (aq_quad*.c only).
 *
 * One context per conversion, built by the driver before the first step:
 * the mesh, its boundary, the boundary-edge index (built once: it depends
 * only on the boundary, see aq_q_bnd_index), the mixed-mesh topology
 * (built when first needed, patched by the steps that change the
 * connectivity in place, invalidated by those that renumber) and the
 * per-domain count of points the templates and repairs add.  Steps keep
 * their own work arrays in private structures and depend only on this
 * context and the primitives (aq_quad_mesh_internal.h, aq_quad_topo_internal.h,
 * aq_quad_hex_internal.h), never on another step.
 */
#ifndef AQ_QUAD_CTX_INTERNAL_H
#define AQ_QUAD_CTX_INTERNAL_H

#include "aq_quad_mesh_internal.h"
#include "aq_quad_topo_internal.h"

typedef struct aq_q_ctx {
  aq_mesh2d *m;           /* In/Out: the mesh being converted (borrowed) */
  const aq_boundary *bnd; /* In: the boundary m was built from, may be NULL
                           * (borrowed)                                   */
  aq_q_bnd_index bix;     /* owned: boundary node -> boundary edges       */
  aq_q_topo topo;         /* owned: see aq_q_topo                          */
  int32_t *tpts;          /* In/Out: [ndomains] points added, or NULL
                           * (borrowed)                                   */
  int threads;            /* In: threads a step may use for the domains
                           * side by side (1 after aq_q_ctx_init; the
                           * result is the same for any count)            */
  uint8_t *ladder_tip;    /* owned: [m->nbnodes] 1 at the model point of a
                           * tip joined along its ladder
                           * (aq_quad_strip_join; boundary nodes are never
                           * renumbered), or NULL: none                   */
  uint8_t *end_req;       /* owned: [m->nbnodes] 1 at the corner node of a
                           * strip's end whose corner triangle a ladder of
                           * the chain left over (aq_quad_chain_pair), for
                           * the pinch step of the pairing's second try
                           * (aq_quad_pinch_split), or NULL: none         */
} aq_q_ctx;

/* Zero c, borrow m, bnd and tpts, build the boundary-edge index.
 * AQ_ERR_NOMEM (c can then still be freed). */
aq_status aq_q_ctx_init(aq_q_ctx *c, aq_mesh2d *m, const aq_boundary *bnd, int32_t *tpts);
void aq_q_ctx_free(aq_q_ctx *c);

/* Where the middle node of edge a-b of m goes, be being its boundary
 * edge in bnd (< 0: none, and bnd may then be NULL): on be's segment if
 * it has one, at the mean of the ends' parameters there (LINE or CURVE,
 * Out *seg, *u), else at the edge's midpoint with kind `plain` (*seg -1,
 * *u 0).  Out xy; returns the kind. */
int aq_q_edge_mid_at(const aq_mesh2d *m, const aq_boundary *bnd, int32_t a, int32_t b, int32_t be, int plain,
                     double xy[2], int32_t *seg, double *u);

/* That node added to m (*out), its spacing the ends' mean.  AQ_ERR_NOMEM. */
aq_status aq_q_add_mid(aq_mesh2d *m, const aq_boundary *bnd, int32_t a, int32_t b, int32_t be, int plain,
                       int32_t *out);

/* The middle node of edge a-b into ctx->m (*out, aq_q_add_mid): on its
 * boundary segment if it is a boundary edge with one, its midpoint
 * (FIXED) on one without, else the edge's midpoint (INTERIOR).
 * AQ_ERR_NOMEM. */
aq_status aq_q_add_edge_mid(aq_q_ctx *ctx, int32_t a, int32_t b, int32_t *out);

/* Boundary edge joining mesh nodes a, b, or -1. */
static inline int32_t aq_q_ctx_bnd_edge(const aq_q_ctx *c, int32_t a, int32_t b) {
  return aq_q_bnd_edge(&c->bix, c->m->nbnodes, a, b);
}

#endif /* AQ_QUAD_CTX_INTERNAL_H */
