/* aq_river_chain_internal.h -- private to the width-0 river files: the
 * chain of nodes a reach runs through, on the boundary (aq_river_chain.c)
 * and in the mesh with the nodes the quad stage added on its edges
 * (aq_river_added.c), as the split (aq_river_split.c) and the 1D network
 * (aq_river_net.c) both walk it.  Not part of the public API.
 */
#ifndef AQ_RIVER_CHAIN_INTERNAL_H
#define AQ_RIVER_CHAIN_INTERNAL_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* ---------------------------------------------------------------------------
 * Boundary chains (aq_river_chain.c)
 * ------------------------------------------------------------------------- */

/* Where each boundary node sits in the loops: CSR node -> (loop, position).
 * All arrays owned (rv_loop_index_free). */
typedef struct loop_index {
  int32_t *pnode;  /* [npoints] boundary node of each model point, -1 if none */
  int32_t *start;  /* [nnodes+1]                                           */
  int32_t *slot;   /* index into b->loop_nodes                             */
  int32_t *loop_of;/* [len loop_nodes] loop of each slot                   */
} loop_index;

/* Build *x for b and a model of npoints points (AQ_ERR_NOMEM leaves
 * nothing to free).  rv_loop_index_free zeroes *x: calling it again, or
 * after a failed build, is safe. */
aq_status rv_loop_index_build(const aq_boundary *b, int32_t npoints, loop_index *x);
void rv_loop_index_free(loop_index *x);

/* Append the nodes strictly after P's node up to and including Q's node
 * along a boundary loop where P and Q are consecutive model points.
 * Returns the number appended, or -1 if P-Q is no loop edge. */
int32_t rv_chain_between(const aq_boundary *b, const loop_index *x, int32_t P, int32_t Q,
                         int32_t *out);

/* The boundary nodes of reach r of md in reach order.  Out: *nodes
 * (caller frees), *n. */
aq_status rv_chain_of_reach(const aq_boundary *b, const loop_index *x, const aq_model *md,
                            int32_t r, int32_t **nodes, int32_t *n, aq_diag *d);

/* ---------------------------------------------------------------------------
 * Mesh nodes along boundary edges (aq_river_added.c)
 * ------------------------------------------------------------------------- */

static inline int rv_elem_nv(const aq_mesh2d *m, int32_t e) { return m->conn[4 * e + 3] >= 0 ? 4 : 3; }

/* Position of node v in element e, or -1. */
int rv_elem_pos(const aq_mesh2d *m, int32_t e, int32_t v);

/* Elements around each node v < nwant with want[v] (CSR over all mesh
 * nodes).  Out: *start_out [nnodes+2], *list_out (caller frees both). */
aq_status rv_incidence(const aq_mesh2d *m, const uint8_t *want, int32_t nwant,
                       int32_t **start_out, int32_t **list_out);

/* Elements around nodes (CSR, rv_incidence()); not owned. */
typedef struct node_elems {
  const int32_t *start, *list;
} node_elems;

/* A bank chain c[0..n] from the boundary with the nodes the quad stage
 * added on its edges (template points) put in between.  Out: out[], the
 * new length - 1 in *n_out. */
void rv_chain_with_added(const aq_mesh2d *m, const node_elems *ne, const int32_t *c, int32_t n,
                         int32_t *out, int32_t cap, int32_t *n_out);

/* The mesh as the quad stage left it, before any river-node split: conn
 * mapped through origin (NULL: m itself), with the elements around every
 * node.  m's arrays are borrowed; conn, start and list are owned. */
typedef struct mesh_view {
  aq_mesh2d m;
  int32_t *conn;
  node_elems ne;
  int32_t *start, *list;
} mesh_view;

/* Build *v (AQ_ERR_NOMEM leaves nothing to free).  rv_view_free zeroes
 * *v: calling it again, or after a failed build, is safe. */
aq_status rv_view_build(const aq_mesh2d *m, const int32_t *origin, mesh_view *v);
void rv_view_free(mesh_view *v);

/* The mesh nodes of width-0 reach r: the boundary nodes of its chain with
 * the nodes the quad stage added on its edges in between (the safety
 * net's middles, on interface edges).  v: the unsplit view.  Out: *nodes
 * (caller frees), *n. */
aq_status rv_mesh_chain_of_reach(const aq_boundary *b, const loop_index *x, const aq_model *md,
                                 int32_t r, const mesh_view *v, int32_t **nodes, int32_t *n,
                                 aq_diag *d);

#endif /* AQ_RIVER_CHAIN_INTERNAL_H */
