/* aq_quad_internal.h -- shared state of the quad conversion stages
 * (aq_quad*.c only; not part of the public contract).
 *
 * Stage 1 (aq_quad_front.c) and stage 2 (aq_quad_residual.c) work on the
 * triangle mesh and a matching: mate[t] is the triangle t is paired with
 * (the two form one quad), -1 for a residual triangle.  Stage 3 builds
 * the mixed mesh (quads + leftover triangles) and removes the leftovers
 * with node-adding templates; stages 4-5 (clean-up, smoothing) work on
 * the all-quad mesh.
 */
#ifndef AQ_QUAD_INTERNAL_H
#define AQ_QUAD_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "aq_alloc.h"
#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_quad_tuning.h"
#include "aq_types.h"

/* Pair quality of a quad that must never be formed (a boundary corner
 * that is straight or reflex). */
#define AQ_QUAD_INVALID (-5.0)

/* Triangle-stage context.  All arrays owned by the context
 * (aq_qt_free); m and bnd are borrowed. */
typedef struct aq_qt {
  aq_mesh2d *m;            /* In/Out: the mesh (triangles)               */
  const aq_boundary *bnd;  /* In: may be NULL                            */
  int32_t nt;              /* triangles = m->nelems                       */
  int32_t *nbr;            /* [3nt] triangle across edge j, -1 none       */
  uint8_t *open;           /* [3nt] 1: edge j may be removed by pairing   */
  uint8_t *bnode;          /* [nt] 1: a corner is not an interior node    */
  int32_t *mate;           /* [nt] partner triangle, -1 residual          */
  int32_t *stamp;          /* [nt] visit marks (stamp == cur: visited)    */
  int32_t cur;
  int32_t *prev;           /* [nt] BFS parent position                   */
  int32_t *via;            /* [nt] BFS: neighbour crossed into a position */
  int32_t *queue;          /* [nt]                                        */
  double *pq;              /* [3nt] cached aq_qt_pair_quality, NAN: unknown */
  int32_t *bstart, *blist; /* CSR boundary node -> boundary edges (bnd)   */
  int32_t moves_total;
  int32_t *moves;          /* [ndomains] residual-movement steps          */
} aq_qt;

aq_status aq_qt_init(aq_qt *c, aq_mesh2d *m, const aq_boundary *bnd);
void aq_qt_free(aq_qt *c);

/* CSR boundary node -> boundary edges of bnd (both NULL if bnd is NULL
 * or has no edges); caller frees.  AQ_ERR_NOMEM. */
aq_status aq_q_bnd_csr(const aq_boundary *bnd, int32_t **bstart, int32_t **blist);

/* Index of the boundary edge joining mesh nodes a, b, or -1. */
int32_t aq_q_bnd_edge(const aq_boundary *bnd, const int32_t *bstart,
                      const int32_t *blist, int32_t nbnodes, int32_t a, int32_t b);

/* Scaled Jacobian of the quad formed by triangle t and its neighbour
 * across edge j (negative if the quad is not convex; AQ_QUAD_INVALID if
 * a corner at a boundary node is nearly straight or reflex).  Cached in
 * c->pq; whoever changes a triangle calls aq_qt_forget. */
double aq_qt_pair_quality(const aq_qt *c, int32_t t, int j);

/* Set c->bnode[t] from t's corners (whoever changes t's nodes calls it). */
void aq_qt_mark_bnode(aq_qt *c, int32_t t);

/* Drop the cached pair qualities of triangle t and of its neighbours
 * towards t (t's nodes or neighbours changed). */
void aq_qt_forget(aq_qt *c, int32_t t);

/* Stage 1: advancing-front initial combination (fills mate). */
void aq_quad_front_combine(aq_qt *c);

/* Stage 2: residual movement and recombination inside every domain.
 * Leaves at most the residuals it could not pair; moves counted. */
void aq_quad_residual_move(aq_qt *c);

/* Move the single residual r of its domain next to an outer boundary
 * edge; returns the triangle that now is residual and has an outer edge
 * (its edge index in *edge), or -1 if the domain has none reachable. */
int32_t aq_quad_residual_to_outer(aq_qt *c, int32_t r, int *edge);

/* --- mixed-mesh stage -------------------------------------------------- */

/* Element adjacency of a mixed mesh: nbr[4e+j] element across edge j
 * (edge j joins corner j and j+1 mod k), -1 none; the neighbours of an
 * aq_q_topo (aq_quad_topo.c).  nbr allocated here (caller frees).
 * AQ_ERR_NOMEM. */
aq_status aq_q_adjacency(const aq_mesh2d *m, int32_t **nbr);

/* Remove the triangles left in the mixed mesh (quads + triangles), and
 * repair quads with a straight corner at a boundary node.  An odd domain
 * gets the single-residual template on an outer edge (one new boundary
 * node on the edge's segment, plus interior nodes if the hexagon needs
 * them); remaining pairs of triangles are joined along a shortest path of
 * quads, the path's quads re-split with new nodes on interior edges only,
 * unless both triangles of the pair can take an outer-edge template of
 * their own (on one of their edges, or at the end of a short path of
 * quads) for fewer new nodes than the path would add.
 * tpts[dom] counts the points added.  AQ_ERR_QUAD names the domain. */
aq_status aq_quad_remove_triangles(aq_mesh2d *m, const aq_boundary *bnd,
                                   int32_t *tpts, aq_diag *d);

/* Parameter of boundary node v on segment s: its u if it lies inside s.
 * Else, uref being the parameter of a node beside v on s (NAN if none):
 * on a curved s, the parameter next to uref at which the curve passes
 * through v (a closed spline passes through its seam at two); otherwise
 * the end's parameter (aq_boundary_seg_end_u) if v is an end node of s
 * (on a closed segment the end nearer uref), else that of the end
 * nearer v. */
double aq_q_node_u_on_seg(const aq_mesh2d *m, const aq_boundary *bnd,
                          int32_t v, int32_t s, double uref);

/* Topology of a mixed mesh shared by the clean-up and the smoothing
 * (aq_quad_topo.c).  Zero-initialise; aq_q_topo_build fills it (reusing
 * the arrays' capacity) and sets valid; whoever changes the connectivity
 * or the node numbering sets valid = 0.  Owns its arrays. */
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

/* Narrow tips (aq_quad_tip.c): where a domain's only triangle at a model
 * point spans under 40 degrees and the triangle across from it has no
 * interior node, an edge of that triangle is split at its middle, so the
 * pairing can keep the whole tip angle in one quad.  *added: tips opened
 * (one interior node and two triangles each), also counted per domain in
 * tpts ([ndomains], may be NULL).  Needs bnd (nothing is done without). */
aq_status aq_quad_open_tips(aq_mesh2d *m, const aq_boundary *bnd, int32_t *tpts,
                            int32_t *added);

/* Quads at each node (val, [nnodes]) and the ideal count (ideal:
 * interior 4, other nodes the angle sum of their quads in units of 90
 * degrees, rounded, 1..6).  Dead element slots (conn[4e] < 0) are
 * skipped.  aq_quad_topo.c. */
void aq_q_valences(const aq_mesh2d *m, int32_t *val, int8_t *ideal);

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

/* Stage 4: topological clean-up of an all-quad mesh.  t: built here if
 * not valid; left valid if the last pass changed nothing.  o: see
 * aq_q_clean_opts.  near (if not NULL): In/Out, owned by the caller, a
 * flag per node or NULL; on return NULL if no move was made and none
 * came in, else the flags that came in (renumbered with the nodes) plus
 * the nodes of the quads the moves changed. */
typedef struct aq_q_clean_opts {
  /* In: a swap (other than a repair) may not make a quad with a scaled
   * Jacobian below this at the current node positions (0.15 before any
   * smoothing; lower once smoothing follows and has already settled the
   * mesh) */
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
aq_status aq_quad_cleanup(aq_mesh2d *m, const aq_boundary *bnd, aq_q_topo *t,
                          const aq_q_clean_opts *o, uint8_t **near);

/* Node splits (aq_quad_split.c): at most budget interior nodes of five
 * or more quads are split in two with a new quad between them, each where
 * that lowers the valence cost by at least two irregular nodes.  t: built
 * if not valid, invalid after a split.  near (if not NULL): *near is a
 * node flag array (NULL or [old nnodes], owned by the caller), grown to
 * the new node count with the nodes of the changed quads flagged.
 * *nsplit: splits made.  AQ_ERR_NOMEM. */
aq_status aq_quad_split_nodes(aq_mesh2d *m, aq_q_topo *t, int32_t budget, uint8_t **near,
                              int32_t *nsplit);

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

/* Swap sequences (aq_quad_swapseq.c): from each irregular interior node,
 * the best sequence of up to max_len (at most AQ_QUAD_SEQ_MAX) diagonal
 * swaps, each on a quad at a node whose valence the swap before changed,
 * that lowers the valence cost, if the quads around stay at sj 0.4 or
 * more, with a mean of 0.8 or more, once the interior nodes of the
 * changed quads sit at the mean of their neighbours (those positions are
 * kept).  Not next to a model point.  t: built if not valid, patched
 * after each pass that changed something.  near: In/Out as in
 * aq_quad_cleanup (numbering does not change).  *made: sequences made.
 * AQ_ERR_NOMEM. */
aq_status aq_quad_swap_sequences(aq_mesh2d *m, const aq_boundary *bnd, aq_q_topo *t,
                                 int max_len, uint8_t **near, int32_t *made);

/* Stage 5: smoothing of an all-quad mesh (never inverts an element).
 * t: built here if not valid; the connectivity is not changed.  seed:
 * NULL to smooth every node, else a flag per node: the first pass visits
 * the flagged nodes and the nodes of their quads (later passes the nodes
 * near those that moved), and the poor-quad search only the quads with
 * one of those nodes or a node that moved. */
aq_status aq_quad_smooth(aq_mesh2d *m, const aq_boundary *bnd, int passes, aq_q_topo *t,
                         const uint8_t *seed);

/* Ring split of every quad with a straight or reflex corner at a
 * non-interior node: the quad becomes four ring quads and an inner quad
 * (four new interior nodes, counted in tpts[dom] if tpts is not NULL;
 * *nsplit quads split).  Conforming: no edge changes.  AQ_ERR_NOMEM. */
aq_status aq_quad_ring_repair(aq_mesh2d *m, int32_t *tpts, int *nsplit);

/* Drop the elements marked dead (conn[4e] == -2), keeping the order of
 * the others; nodes are untouched. */
void aq_q_compact_elems(aq_mesh2d *m);

/* Drop the nodes v < n with gone[v] set (boundary nodes, v < nbnodes,
 * always stay), renumbering the others and the connectivity; no element
 * may still use a dropped node.  carry: NULL, or a byte per node that is
 * renumbered the same way.  AQ_ERR_NOMEM. */
aq_status aq_q_drop_nodes(aq_mesh2d *m, const uint8_t *gone, int32_t n, uint8_t *carry);

/* --- mixed-mesh state and hexagon plans (aq_quad_mixed.c, aq_quad_hex.c) */

/* Corners of element e: 3 or 4, 0 for a dead slot (conn[4e] == -2). */
static inline int aq_q_nverts(const aq_mesh2d *m, int32_t e) {
  return m->conn[4 * e] < 0 ? 0 : m->conn[4 * e + 3] < 0 ? 3 : 4;
}

/* State of the mixed-mesh stage.  All arrays owned (freed at the end of
 * aq_quad_remove_triangles).  Elements are never renumbered during the
 * stage: removed ones become dead slots, new ones are appended, and nbr
 * is updated locally after each change (aq_quad_mixed.c). */
typedef struct aq_q_rm {
  aq_mesh2d *m;
  const aq_boundary *bnd;
  int32_t *bstart, *blist;
  int32_t *nbr;                 /* [4 cap] element across edge j, -1 none  */
  int32_t *stamp, *prev, *queue; /* [cap] search work arrays            */
  int32_t cur, cap;
  /* node -> elements when the index was built (nn0 nodes, ne0 elements),
   * and linked lists node -> elements written since (lhead[v] first
   * entry, lnext, lelem); lfail: an allocation failed, look-ups scan */
  int32_t *estart, *elist, nn0, ne0;
  int32_t *lhead, *lnext, *lelem, lcapn, lcap, nl, lfail;
  /* the change being made: old elements (rewritten or removed), their
   * neighbours, and the element count before it */
  int32_t *chg, nchg, capchg, nold, ne_before;
} aq_q_rm;

/* New node / element (replace >= 0: rewrite that slot).  AQ_ERR_NOMEM. */
aq_status aq_q_add_node(aq_mesh2d *m, const double xy[2], int kind, int32_t seg,
                        double u, double spacing, int32_t *out);
aq_status aq_q_add_elem(aq_mesh2d *m, int32_t dom, const int32_t q[4], int32_t replace);
/* Polygon of element e with node mid[j] (-1 none) inserted on edge j;
 * flat[i] = 1 for an inserted node.  Returns the node count. */
int aq_q_elem_poly(const aq_mesh2d *m, int32_t e, const int32_t mid[4], int32_t *poly, int *flat);
/* 1 if the n nodes of p are all different. */
int aq_q_poly_simple(const int32_t *p, int n);
/* Union of CCW polygons p, q sharing edge a-b (a->b in p); node count
 * (0 if they do not share it). */
int aq_q_merge_poly(const int32_t *p, const int *fp, int np, const int32_t *q, const int *fq,
                    int nq, int32_t a, int32_t b, int32_t *out, int *fout);
/* 1 if a and b are joined by an edge of some element (r may be NULL: a
 * full scan). */
int aq_q_nodes_joined(const aq_mesh2d *m, const aq_q_rm *r, int32_t a, int32_t b);
/* Best plan for hexagon p (flat_in marks inserted nodes): a chord
 * (*chord), a centre fan (*fan) or two new nodes (*dbl), -1 when unused;
 * returns its worst scaled Jacobian (-INFINITY if none is valid). */
double aq_q_hex_plan(const aq_mesh2d *m, const aq_q_rm *r, const int32_t *p,
                     const int *flat_in, int *chord, int *fan, int *dbl);
/* Element e was written: add it to the look-up of its nodes. */
void aq_q_index_elem(aq_q_rm *r, int32_t e);
/* Split hexagon p into quads of domain dom by its plan; the first quad
 * goes to slot `replace`; new nodes counted in *added. */
aq_status aq_q_split_hex(aq_mesh2d *m, aq_q_rm *r, int32_t dom, const int32_t *p,
                         const int *flat, int32_t replace, int32_t *added);

/* Geometry helpers (inline: the smoothing and the searches call them
 * millions of times). */

/* Cross product of the unit edge vectors at corner b of a-b-c (edges to
 * c, next, and a, previous); -1 for a zero-length edge. */
static inline double aq_q_corner_sj(const double *a, const double *b, const double *c) {
  double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
  double lu = sqrt(ux * ux + uy * uy), lv = sqrt(vx * vx + vy * vy);
  if (lu <= 0.0 || lv <= 0.0) return -1.0;
  return (ux * vy - uy * vx) / (lu * lv);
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

/* Scaled Jacobian of quad q (node ids into xy). */
static inline double aq_q_quad_sj(const double *xy, const int32_t *q) {
  double r = 1.0;
  for (int i = 0; i < 4; i++) {
    double v = aq_q_corner_sj(xy + 2 * q[(i + 3) & 3], xy + 2 * q[i], xy + 2 * q[(i + 1) & 3]);
    if (v < r) r = v;
  }
  return r;
}

#endif /* AQ_QUAD_INTERNAL_H */
