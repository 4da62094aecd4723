/* aq_quad_mesh_internal.h -- mesh primitives of the quad stage (aq_quad*.c only;
 * not part of the public contract): element corners, new nodes and
 * elements, dropping dead elements and nodes, the boundary-edge index,
 * polygons of elements, a boundary node's parameter on a segment, and
 * the geometry of corners, quads and hexagons.
 *
 * Every step of the stage uses these; none of them knows about a step.
 * Elements are stored 4 per slot in m->conn: a triangle has conn[4e+3]
 * < 0, a dead slot conn[4e] == -2.
 */
#ifndef AQ_QUAD_MESH_INTERNAL_H
#define AQ_QUAD_MESH_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "aq_alloc.h"
#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_quad_tuning.h"
#include "aq_types.h"

/* Corners of element e: 3 or 4, 0 for a dead slot (conn[4e] == -2). */
static inline int aq_q_nverts(const aq_mesh2d *m, int32_t e) {
  return m->conn[4 * e] < 0 ? 0 : m->conn[4 * e + 3] < 0 ? 3 : 4;
}

/* New node (Out *out: its index) / element (replace >= 0: rewrite that
 * slot, else appended); the mesh grows its capacity.  AQ_ERR_NOMEM. */
aq_status aq_q_add_node(aq_mesh2d *m, const double xy[2], int kind, int32_t seg,
                        double u, double spacing, int32_t *out);
aq_status aq_q_add_elem(aq_mesh2d *m, int32_t dom, const int32_t q[4], int32_t replace);

/* Drop the elements marked dead (conn[4e] == -2), keeping the order of
 * the others; nodes are untouched. */
void aq_q_compact_elems(aq_mesh2d *m);

/* Drop the nodes v < n with gone[v] set (boundary nodes, v < nbnodes,
 * always stay), renumbering the others and the connectivity; no element
 * may still use a dropped node.  carry: NULL, or a byte per node that is
 * renumbered the same way.  AQ_ERR_NOMEM. */
aq_status aq_q_drop_nodes(aq_mesh2d *m, const uint8_t *gone, int32_t n, uint8_t *carry);

/* Boundary-edge index: boundary node -> edges of the boundary (CSR).  It
 * depends only on the boundary, which the quad stage never changes (new
 * boundary nodes get numbers from m->nbnodes up and are never ends of a
 * boundary edge of bnd; boundary nodes are never renumbered), so one
 * build serves a whole conversion.  Owns start and list. */
typedef struct aq_q_bnd_index {
  const aq_boundary *bnd; /* In: may be NULL (no index)                 */
  int32_t *start, *list;  /* Out: both NULL if bnd is NULL or edgeless  */
} aq_q_bnd_index;
/* Build ix for bnd (ix zeroed first).  AQ_ERR_NOMEM. */
aq_status aq_q_bnd_index_build(aq_q_bnd_index *ix, const aq_boundary *bnd);
void aq_q_bnd_index_free(aq_q_bnd_index *ix);
/* Index of the boundary edge joining mesh nodes a, b (nbnodes: the
 * mesh's boundary node count), or -1. */
int32_t aq_q_bnd_edge(const aq_q_bnd_index *ix, int32_t nbnodes, int32_t a, int32_t b);

/* Polygon of element e with node mid[j] (-1 none) inserted on edge j;
 * flat[i] = 1 for an inserted node.  Returns the node count. */
int aq_q_elem_poly(const aq_mesh2d *m, int32_t e, const int32_t mid[4], int32_t *poly, int *flat);
/* 1 if the n nodes of p are all different. */
int aq_q_poly_simple(const int32_t *p, int n);
/* Union of CCW polygons p, q sharing edge a-b (a->b in p); node count
 * (0 if they do not share it). */
int aq_q_merge_poly(const int32_t *p, const int *fp, int np, const int32_t *q, const int *fq,
                    int nq, int32_t a, int32_t b, int32_t *out, int *fout);

/* Parameter of boundary node v on segment s: its u if it lies inside s.
 * Else, uref being the parameter of a node beside v on s (NAN if none):
 * on a curved s, the parameter next to uref at which the curve passes
 * through v (a closed spline passes through its seam at two); otherwise
 * the end's parameter (aq_boundary_seg_end_u) if v is an end node of s
 * (on a closed segment the end nearer uref), else that of the end
 * nearer v. */
double aq_q_node_u_on_seg(const aq_mesh2d *m, const aq_boundary *bnd,
                          int32_t v, int32_t s, double uref);

/* Valences: quads at each node (val, [nnodes]) and the ideal count
 * (ideal: interior 4, other nodes the angle sum of their quads in units
 * of 90 degrees, rounded, 1..6).  Dead element slots are skipped.
 * AQ_ERR_NOMEM (its angle sums). */
aq_status aq_q_valences(const aq_mesh2d *m, int32_t *val, int8_t *ideal);

/* Cost of node v having val quads where ideal is best, in half units: 2
 * per quad off the ideal, but 1 for a single extra quad at a boundary or
 * interface node (only interior nodes count as irregular, and the extra
 * quad there only narrows angles: 60 rather than 90 degrees on a
 * straight boundary). */
static inline int aq_q_valence_cost(const aq_mesh2d *m, int32_t v, int32_t val, int ideal) {
  int d = (int)(val - ideal);
  if (d == 1 && m->node_kind[v] != AQ_NODE_INTERIOR) return 1;
  return 2 * (d < 0 ? -d : d);
}

/* --- geometry (inline: the smoothing and the searches call them millions
 * of times) ------------------------------------------------------------ */

/* Cross product of the unit edge vectors at corner b of a-b-c (edges to
 * c, next, and a, previous); -1 for a zero-length edge. */
static inline double aq_q_corner_sj(const double *a, const double *b, const double *c) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double lu = sqrt(ux * ux + uy * uy), lv = sqrt(vx * vx + vy * vy);
  if (lu <= 0.0 || lv <= 0.0) return -1.0;
  return (ux * vy - uy * vx) / (lu * lv);
}

/* 1 if the turn of corner j of quad q (cr: its cross product, lu, lv:
 * its edges to the next and the previous corner) is one a move of its
 * model points and boundary nodes by AQ_QUAD_NET_SNAP could undo (those
 * go back to their exact coordinates after the stage; a move of d at one
 * end of an edge of length l turns it by d / l, and only an edge between
 * an interior node and another one turns: an edge between two is the
 * model's own there). */
static inline int aq_q_corner_fragile(const aq_mesh2d *m, const int32_t *q, int j, double cr, double lu,
                                      double lv) {
  int ma = m->node_kind[q[(j + 3) & 3]] != AQ_NODE_INTERIOR, mb = m->node_kind[q[j]] != AQ_NODE_INTERIOR;
  int mc = m->node_kind[q[(j + 1) & 3]] != AQ_NODE_INTERIOR;
  return cr <= AQ_QUAD_NET_SNAP * ((mb != mc) * lv + (mb != ma) * lu);
}

/* 1 if corner b of a-b-c must not be formed at a boundary node: reflex,
 * nearly straight (obtuse with sj below AQ_QUAD_FLAT_SJ), or a sliver
 * (sj at most AQ_QUAD_SLIVER_SJ). */
static inline int aq_q_corner_flat(const double *a, const double *b, const double *c) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double lu = sqrt(ux * ux + uy * uy), lv = sqrt(vx * vx + vy * vy);
  if (lu <= 0.0 || lv <= 0.0) return 1;
  double cr = (ux * vy - uy * vx) / (lu * lv), dt = ux * vx + uy * vy;
  return cr <= AQ_QUAD_SLIVER_SJ || (cr < AQ_QUAD_FLAT_SJ && dt < 0.0);
}

/* First corner of quad q (node ids) at a node that is not interior and
 * must not be formed there (aq_q_corner_flat); -1 if none. */
static inline int aq_q_quad_flat_corner(const aq_mesh2d *m, const int32_t *q) {
  const double *x = m->xy;
  for (int i = 0; i < 4; i++)
    if (m->node_kind[q[i]] != AQ_NODE_INTERIOR &&
        aq_q_corner_flat(x + 2 * q[(i + 3) & 3], x + 2 * q[i], x + 2 * q[(i + 1) & 3]))
      return i;
  return -1;
}

/* As aq_q_quad_flat_corner, but an acute corner (a sliver) at a model
 * point (a fixed node) between two boundary or interface edges of q is
 * not counted: it is the model's own corner, which no re-split opens (a
 * split with a neighbour only halves it) and no smoothing moves.  Thin
 * tips under 5.7 degrees (AQ_QUAD_SLIVER_SJ) kept whole in one quad were
 * re-split each repair round (test_quad_floors).  ix may be NULL (then
 * as aq_q_quad_flat_corner). */
int aq_q_quad_flat_corner_bix(const aq_mesh2d *m, const aq_q_bnd_index *ix, const int32_t *q);

/* Scaled Jacobian of quad q (node ids into xy). */
static inline double aq_q_quad_sj(const double *xy, const int32_t *q) {
  double r = 1.0;
  for (int i = 0; i < 4; i++) {
    double v = aq_q_corner_sj(xy + 2 * q[(i + 3) & 3], xy + 2 * q[i], xy + 2 * q[(i + 1) & 3]);
    if (v < r) r = v;
  }
  return r;
}

/* Diagonal swap of two quads: the hexagon of quad qe and quad qf that
 * share qe's edge j = (u, w) as qf's edge jf = (w, u), counter-clockwise
 * from w: h = (w, qe's two corners after w, u, qf's two corners after u).
 * Returns 0 if a node repeats (the quads share more than that edge). */
static inline int aq_q_hexagon(const int32_t *qe, int j, const int32_t *qf, int jf, int32_t h[6]) {
  h[0] = qe[(j + 1) & 3];
  h[1] = qe[(j + 2) & 3];
  h[2] = qe[(j + 3) & 3];
  h[3] = qe[j];
  h[4] = qf[(jf + 2) & 3];
  h[5] = qf[(jf + 3) & 3];
  for (int a = 0; a < 6; a++)
    for (int b = a + 1; b < 6; b++)
      if (h[a] == h[b]) return 0;
  return 1;
}

/* The two quads of hexagon h split by its chord (h[i], h[i + 3]), both
 * counter-clockwise, i in 0..5. */
static inline void aq_q_hexagon_split(const int32_t h[6], int i, int32_t q0[4], int32_t q1[4]) {
  for (int k = 0; k < 4; k++) {
    q0[k] = h[(i + k) % 6];
    q1[k] = h[(i + 3 + k) % 6];
  }
}

/* A copy of a mesh's nodes and elements, to go back to (the driver's
 * second try when its repair rounds end with a folded quad).  Owns its
 * arrays; zero-initialise. */
typedef struct aq_q_mesh_copy {
  aq_mesh2d m; /* counts and arrays of the copy (capacities = counts) */
} aq_q_mesh_copy;
/* Copy m's nodes and elements into c.  AQ_ERR_NOMEM (c then empty). */
aq_status aq_q_mesh_save(aq_q_mesh_copy *c, const aq_mesh2d *m);
/* Put c's nodes and elements back into m.  AQ_ERR_NOMEM. */
aq_status aq_q_mesh_restore(const aq_q_mesh_copy *c, aq_mesh2d *m);
void aq_q_mesh_copy_free(aq_q_mesh_copy *c);

/* The split of a narrow model corner by a chord: v a model point (below
 * m->nbnodes, AQ_NODE_FIXED) whose corner (nx, v, pv), counter-clockwise
 * from nx, is over 0 and under AQ_QUAD_TIP_MAX_ANGLE (the tip step keeps
 * such a corner in one quad), cut by the chord from v to dg.  Returns 1
 * then, with the smaller part's angle in *lo and the larger's in *hi
 * (radians); else 0.  The clean-up's swaps and the residual movement's
 * flips refuse a chord that leaves a part under AQ_QUAD_FLOOR_ANGLE,
 * which no step mends (model points do not move). */
int aq_q_narrow_split(const aq_mesh2d *m, int32_t v, int32_t nx, int32_t dg, int32_t pv, double *lo,
                      double *hi);

#endif /* AQ_QUAD_MESH_INTERNAL_H */
