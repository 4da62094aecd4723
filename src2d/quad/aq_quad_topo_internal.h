/* aq_quad_topo_internal.h -- topology of a mixed mesh (quads and triangles):
 * node -> corner lists and element adjacency, built once and patched
 * after local changes (aq_quad*.c only). */
#ifndef AQ_QUAD_TOPO_INTERNAL_H
#define AQ_QUAD_TOPO_INTERNAL_H

#include <stdint.h>

#include "aq_quad_mesh_internal.h"

/* Element adjacency of a mixed mesh: nbr[4e+j] element across edge j
 * (edge j joins corner j and j+1 mod k), -1 none; the neighbours of an
 * aq_q_topo.  nbr allocated here (caller frees).  AQ_ERR_NOMEM. */
aq_status aq_q_adjacency(const aq_mesh2d *m, int32_t **nbr);

/* Topology shared by the clean-up, the node splits, the swap sequences
 * and the smoothing.  Zero-initialise; aq_q_topo_build fills it (reusing
 * the arrays' capacity) and sets valid; whoever changes the connectivity
 * or the node numbering sets valid = 0 or patches it
 * (aq_q_topo_update).  Owns its arrays. */
typedef struct aq_q_topo {
  int valid;      /* Out: 1 while it matches m->conn                      */
  int32_t *start; /* Out: [nnodes + 1] node v's corners are list[start[v]] */
  int32_t *end;   /*      .. list[end[v] - 1] (end[v] <= start[v + 1])    */
  int32_t *list;  /* Out: corners at a node, as 4 * element + corner      */
  int32_t *nbr;   /* Out: [4 nelems] element across edge j, -1 none       */
  size_t cap_start, cap_end, cap_list, cap_nbr; /* internal               */
} aq_q_topo;
aq_status aq_q_topo_build(aq_q_topo *t, const aq_mesh2d *m);
/* After the elements with changed[e] set got new connectivity (old_conn:
 * the whole connectivity before, 4 per element; dead: conn[4e] < 0), with
 * the same node and element numbering: patch t (the flags are scanned,
 * only the changed elements' lists and neighbours are touched; a full
 * rebuild when a node's list runs out of room). */
aq_status aq_q_topo_update(aq_q_topo *t, const aq_mesh2d *m, const uint8_t *changed,
                           const int32_t *old_conn);
/* Validate t against m: every corner of every live element exactly once
 * in its node's list and nothing else there; neighbours symmetric, across
 * the same edge in opposite directions, -1 only on an edge no other
 * element has.  AQ_OK or AQ_ERR_INTERNAL. */
aq_status aq_q_topo_check(const aq_q_topo *t, const aq_mesh2d *m);
void aq_q_topo_free(aq_q_topo *t);

/* Closed edges and strip triangles, the question the strip pairing
 * (aq_quad_strip.c), the pinch's chain (aq_quad_chain.c), the pinch
 * splits (aq_quad_pinch.c) and the mixed-mesh paths (aq_quad_mixed.c)
 * ask of the mesh.  Each walks its own adjacency (the pairing's three
 * neighbours a triangle, aq_q_adjacency's four, or one masked where the
 * ladder joins changed the mesh), so the elements across are the
 * caller's. */

/* 1 if edge j of live element t (3 or 4 corners) is closed, n being the
 * element across it (-1 none): nothing of t's domain across (an outer or
 * interface edge), or an edge of the boundary (ix). */
int aq_q_edge_closed(const aq_mesh2d *m, const aq_q_bnd_index *ix, int32_t t, int j, int32_t n);

/* 1 if triangle t is a strip triangle: no interior node and exactly one
 * closed edge (aq_q_edge_closed, nb[j] the element across edge j).  Out
 * when 1 (each may be NULL): *jc that edge, open[0], open[1] the other
 * two in order. */
int aq_q_strip_tri(const aq_mesh2d *m, const aq_q_bnd_index *ix, int32_t t, const int32_t nb[3], int *jc,
                   int open[2]);

/* The corner node of triangle t if t is a corner triangle: its nodes the
 * loops' (below m->nbnodes: no interior node, no well) and two closed
 * edges (a strip's end and a side, meeting at that node), else -1.  Out
 * when found (may be NULL): *jo the open edge (the corner is its far
 * node, q[(jo + 2) % 3]). */
int32_t aq_q_corner_tri(const aq_mesh2d *m, const aq_q_bnd_index *ix, int32_t t, const int32_t nb[3], int *jo);

/* The domain of each node for steps that work on domains side by side:
 * cls[v] (Out, [nnodes], caller's) the domain of all the elements at v,
 * or -1 where they lie in several domains (interface nodes), where v has
 * none, or where it is not a domain of m (0 .. ndomains - 1). */
void aq_q_node_domains(const aq_q_topo *t, const aq_mesh2d *m, int32_t *cls);

/* near[v] (Out, [nnodes], caller's) = 1 for every node within `reach`
 * steps of a node with cls[v] = -1 (a step: to another corner of an
 * element at the node), else 0.  AQ_ERR_NOMEM. */
aq_status aq_q_near_shared(const aq_q_topo *t, const aq_mesh2d *m, const int32_t *cls, int reach,
                           uint8_t *near);

#endif /* AQ_QUAD_TOPO_INTERNAL_H */
